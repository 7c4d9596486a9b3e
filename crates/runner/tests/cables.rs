//! The cable outputs of a run, end to end: the paper robot with CoGiRo's steel cable on a coarse
//! grid. Each admissible row's stiffness and sag are recomputed here from its stored tensions
//! (through the model's `CablePhysics`, and the stiffness eigenvalues through `stiffness_matrix`
//! and nalgebra's iterative eigensolver); inadmissible rows have none; the summary's mean of
//! `sag_within_bound` is the share counted from the rows; with a sag floor every admissible
//! tension is at or above its cable's floor and a pose whose floor exceeds the upper limit is
//! `infeasible` for every method. The stiffness workspace's indicator follows the stored
//! stiffnesses and the bound; the common-pose columns hold the stiffness exactly on the poses
//! where every distribution method is admissible (found here by grouping rows by pose), so
//! every method's count of them is the same. Without cable properties no cable column exists.

use crate::common::run_and_read_poses;
use cablebench_model::stiffness::stiffness_matrix;
use cablebench_model::{CablePhysics, Pose, Vector3};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::{Path, PathBuf};

fn experiment(dir: &Path, cables: &str) -> PathBuf {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let text = format!(
        "version: 1
name: cables
robots:
  - id: steel
    file: {}/cogiro-scaled.yaml
{cables}
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.6, max: 4.6}}
    y: {{min: -1.8, max: 1.8}}
    z: {{min: 0.0, max: 2.5}}
    step: 0.6
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
    reference: [zero, mid]
  - family: barycenter
",
        robots.display()
    );
    let file = dir.join("cables.yaml");
    std::fs::write(&file, text).unwrap();
    file
}

fn run_to(file: &Path, out: &Path) -> (cablebench_experiment::Plan, DataFrame) {
    let plan = cablebench_experiment::load(file).unwrap();
    let df = run_and_read_poses(&plan, out, 50);
    (plan, df)
}

/// The floats of column `name`, NaN for null.
fn floats(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name)
        .unwrap()
        .f64()
        .unwrap()
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect()
}

const STEEL: &str = "    cables:
      density: 0.064
      axial_stiffness: 85342
      sag_bound: 0.02";

#[test]
fn cable_outputs_follow_each_rows_tensions() {
    let tmp = tempfile::tempdir().unwrap();
    let (plan, df) = run_to(&experiment(tmp.path(), STEEL), &tmp.path().join("out"));
    let robot = &plan.robots[0].robot;
    let n = robot.cable_count();
    let (x, y, z) = (floats(&df, "x"), floats(&df, "y"), floats(&df, "z"));
    let tensions: Vec<Vec<f64>> = (1..=n)
        .map(|c| floats(&df, &format!("tension_{c}")))
        .collect();
    let (kt, kr) = (
        floats(&df, "stiffness_translation"),
        floats(&df, "stiffness_rotation"),
    );
    let (sag, slack) = (floats(&df, "max_sag"), floats(&df, "slack_cables"));
    let within = floats(&df, "sag_within_bound");
    let admissible: Vec<bool> = df
        .column("admissible")
        .unwrap()
        .bool()
        .unwrap()
        .iter()
        .map(|v| v.unwrap())
        .collect();
    let methods: Vec<String> = df
        .column("method")
        .unwrap()
        .str()
        .unwrap()
        .iter()
        .map(|v| v.unwrap().to_string())
        .collect();
    let ea = vec![85342.0; n];
    let mut checked = 0;
    for r in 0..df.height() {
        let is_workspace = methods[r] == cablebench_results::STATIC_WORKSPACE_ID;
        if !admissible[r] || is_workspace {
            assert!(
                kt[r].is_nan() && sag[r].is_nan() && within[r].is_nan(),
                "row {r}"
            );
            continue;
        }
        let pose = Pose::at(Vector3::new(x[r], y[r], z[r]));
        let f: Vec<f64> = tensions.iter().map(|t| t[r]).collect();
        let k = stiffness_matrix(robot, &pose, &f, &ea).unwrap();
        let smallest = |i: usize| {
            let b = k.fixed_view::<3, 3>(i, i).into_owned();
            (0.5 * (b + b.transpose())).symmetric_eigenvalues().min()
        };
        // Within 1e-9 of each eigenvalue's size (closed form against iteration).
        assert!((kt[r] - smallest(0)).abs() <= 1e-9 * smallest(0).abs().max(1.0));
        assert!((kr[r] - smallest(3)).abs() <= 1e-9 * smallest(3).abs().max(1.0));
        let physics = CablePhysics::at(robot, &pose).unwrap().unwrap().outputs(&f);
        assert_eq!(slack[r], f64::from(physics.slack_cables));
        match physics.max_sag {
            Some(s) => {
                assert_eq!(sag[r], s);
                assert_eq!(within[r], f64::from(u8::from(s <= 0.02 * (1.0 + 1e-3))));
            }
            None => assert!(sag[r].is_nan() && within[r] == 0.0),
        }
        checked += 1;
    }
    assert!(checked > 100, "only {checked} admissible rows checked");
    // The summary's mean of the 0/1 output is the share of admissible rows within the bound.
    let file = std::fs::File::open(tmp.path().join("out/summary.parquet")).unwrap();
    let summary = ParquetReader::new(file).finish().unwrap();
    let means = floats(&summary, "sag_within_bound_mean");
    let summary_methods = summary.column("method").unwrap().str().unwrap().clone();
    let mut compared = 0;
    for (k, method) in summary_methods.iter().enumerate() {
        let method = method.unwrap();
        let (mut count, mut total) = (0.0, 0.0);
        for r in 0..df.height() {
            if methods[r] == method && admissible[r] {
                total += 1.0;
                count += within[r];
            }
        }
        if method != cablebench_results::STATIC_WORKSPACE_ID && total > 0.0 {
            // Exact sums: the mean is the count over the total, rounded once.
            assert_eq!(means[k], count / total, "{method}");
            compared += 1;
        }
    }
    assert!(compared >= 8);
}

/// The strings of column `name`.
fn strings(df: &DataFrame, name: &str) -> Vec<String> {
    df.column(name)
        .unwrap()
        .str()
        .unwrap()
        .iter()
        .map(|v| v.unwrap().to_string())
        .collect()
}

#[test]
fn the_stiffness_workspace_and_the_common_poses_follow_the_rows() {
    // Bounds near the methods' median stiffnesses on this robot, so both sides are populated.
    let (bt, br) = (13_000.0, 3_100.0);
    let cables = format!("{STEEL}\n      stiffness_bound: {{translation: {bt}, rotation: {br}}}");
    let tmp = tempfile::tempdir().unwrap();
    let (_, df) = run_to(&experiment(tmp.path(), &cables), &tmp.path().join("out"));
    let (kt, kr) = (
        floats(&df, "stiffness_translation"),
        floats(&df, "stiffness_rotation"),
    );
    let within = floats(&df, "stiffness_within_bound");
    let (common_t, common_r) = (
        floats(&df, "common_stiffness_translation"),
        floats(&df, "common_stiffness_rotation"),
    );
    let on_common = floats(&df, "on_common_poses");
    let methods = strings(&df, "method");
    let admissible = df.column("admissible").unwrap().bool().unwrap().clone();
    let (x, y, z) = (floats(&df, "x"), floats(&df, "y"), floats(&df, "z"));
    // Every distribution method's rows, by pose.
    let mut by_pose: std::collections::BTreeMap<[u64; 3], Vec<usize>> = Default::default();
    let (mut inside, mut outside) = (0, 0);
    for r in 0..df.height() {
        if methods[r] == cablebench_results::STATIC_WORKSPACE_ID {
            continue;
        }
        by_pose
            .entry([x[r].to_bits(), y[r].to_bits(), z[r].to_bits()])
            .or_default()
            .push(r);
        if admissible.get(r) == Some(true) {
            let expected = kt[r] >= bt && kr[r] >= br;
            assert_eq!(within[r], f64::from(u8::from(expected)), "row {r}");
            if expected {
                inside += 1;
            } else {
                outside += 1;
            }
        } else {
            assert!(within[r].is_nan() && on_common[r].is_nan(), "row {r}");
        }
    }
    assert!(
        inside > 20 && outside > 20,
        "{inside} inside, {outside} outside"
    );
    let mut common = 0;
    for rows in by_pose.values() {
        assert_eq!(
            rows.len(),
            9,
            "8 p-norm variants and the barycenter per pose"
        );
        let all = rows.iter().all(|&r| admissible.get(r) == Some(true));
        common += usize::from(all);
        for &r in rows {
            if all {
                assert_eq!(
                    (common_t[r], common_r[r], on_common[r]),
                    (kt[r], kr[r], 1.0)
                );
            } else {
                assert!(common_t[r].is_nan() && common_r[r].is_nan(), "row {r}");
                if admissible.get(r) == Some(true) {
                    assert_eq!(on_common[r], 0.0);
                }
            }
        }
    }
    assert!(common > 20, "only {common} common poses");
    // In the summary, every method's share of common poses times its admissible poses is
    // that count (exact sums: the share is the count over the admissible poses, rounded once).
    let file = std::fs::File::open(tmp.path().join("out/summary.parquet")).unwrap();
    let summary = ParquetReader::new(file).finish().unwrap();
    let share = floats(&summary, "on_common_poses_mean");
    let admissible_poses = summary
        .column("admissible_poses")
        .unwrap()
        .u64()
        .unwrap()
        .clone();
    for (k, method) in strings(&summary, "method").iter().enumerate() {
        if method == cablebench_results::STATIC_WORKSPACE_ID {
            continue;
        }
        let count = share[k] * admissible_poses.get(k).unwrap() as f64;
        assert!((count - common as f64).abs() < 1e-9, "{method}: {count}");
    }
}

#[test]
fn a_sag_floor_raises_every_lower_limit_and_empties_poses_it_cannot_meet() {
    // A 10 mm bound leaves most poses solvable; at 3 mm the longest cables need more than
    // their 200 kgf limit at many poses.
    for (bound, least_checked, least_emptied) in [(0.01, 20, 0), (0.003, 1, 100)] {
        sag_floor_run(bound, least_checked, least_emptied);
    }
}

fn sag_floor_run(bound: f64, least_checked: usize, least_emptied: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let floor = format!(
        "    cables:
      density: 0.064
      axial_stiffness: 85342
      tension_min_from: {{max_sag: {bound}}}"
    );
    let (plan, df) = run_to(&experiment(tmp.path(), &floor), &tmp.path().join("out"));
    let robot = &plan.robots[0].robot;
    let n = robot.cable_count();
    let (x, y, z) = (floats(&df, "x"), floats(&df, "y"), floats(&df, "z"));
    let tensions: Vec<Vec<f64>> = (1..=n)
        .map(|c| floats(&df, &format!("tension_{c}")))
        .collect();
    let status: Vec<String> = df
        .column("status")
        .unwrap()
        .str()
        .unwrap()
        .iter()
        .map(|v| v.unwrap().to_string())
        .collect();
    let admissible = df.column("admissible").unwrap().bool().unwrap().clone();
    let props = robot.cables().unwrap();
    let (mut above, mut emptied) = (0, 0);
    for r in 0..df.height() {
        let pose = Pose::at(Vector3::new(x[r], y[r], z[r]));
        let physics = CablePhysics::at(robot, &pose).unwrap().unwrap();
        let floor = physics.tension_floor(props, robot);
        if floor.iter().any(|f| *f > 200.0) {
            assert_eq!(status[r], "infeasible", "row {r}: floor {floor:?}");
            emptied += 1;
        } else if admissible.get(r) == Some(true) && !tensions[0][r].is_nan() {
            for c in 0..n {
                // Admissible within the run's tolerance (1e-6 of the limits' scale, 200).
                assert!(tensions[c][r] >= floor[c] - 2e-4, "row {r} cable {c}");
            }
            above += 1;
        }
    }
    assert!(
        above >= least_checked && emptied >= least_emptied,
        "bound {bound}: {above} rows checked, {emptied} emptied"
    );
}

#[test]
fn without_cable_properties_no_cable_column_exists() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, df) = run_to(&experiment(tmp.path(), ""), &tmp.path().join("out"));
    for o in &cablebench_runner::CABLE_OUTPUTS {
        assert!(df.column(o.name).is_err(), "{} present", o.name);
    }
}
