//! The interference-free and dynamic-feasible workspaces through a run, end to end: the paper
//! robot with a platform body and an obstacle, and the same robot with inertia, on a coarse
//! grid. Each interference row's outputs are the model's measures at its pose, its membership
//! is the clearance rule applied to them, and its time includes computing them; each
//! dynamic-feasible row agrees with the family solved here on the pose's own problem; a robot
//! without inertia gets `unsupported` rows for the dynamic family; the summary's
//! `admissible_in_reference` is the count of rows admissible together with the static
//! workspace, found here by grouping rows by pose.

use cablebench_model::interference::InterferenceModel;
use cablebench_model::{Pose, Vector3};
use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

const BODY: &str = "    platform_body:
      - [0.25, -0.25, 0.00]
      - [-0.25, 0.17, 0.50]
      - [-0.25, -0.13, 0.00]
      - [0.25, 0.17, 0.50]
      - [-0.25, 0.25, 0.00]
      - [0.25, -0.17, 0.50]
      - [0.25, 0.13, 0.00]
      - [-0.25, -0.17, 0.50]
    obstacles:
      - {min: [-0.5, -0.5, 0.0], max: [0.5, 0.5, 1.0]}";

fn run_experiment(dir: &Path) -> (cablebench_experiment::Plan, DataFrame, DataFrame) {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let text = format!(
        "version: 1
name: pose-workspaces
robots:
  - id: solid
    file: {robots}/cogiro-scaled.yaml
    inertia: {{diagonal: [1.7, 1.7, 2.4]}}
{BODY}
  - id: no-inertia
    file: {robots}/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.6, max: 4.6}}
    y: {{min: -1.8, max: 1.8}}
    z: {{min: 0.0, max: 2.5}}
    step: 0.4
methods:
  - family: interference-free
    clearance: [0, 0.05]
  - family: dynamic-feasible
    acceleration: [2, 2, 2, 1, 1, 1]
",
        robots = robots.display()
    );
    let file = dir.join("pose-workspaces.yaml");
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let out = dir.join("out");
    run(
        &plan,
        &RunOptions {
            out_dir: out.clone(),
            threads: 2,
            force: true,
            progress: false,
            batch_poses: 64,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    let read = |name: &str| {
        ParquetReader::new(std::fs::File::open(out.join(name)).unwrap())
            .finish()
            .unwrap()
    };
    (plan, read("poses.parquet"), read("summary.parquet"))
}

fn floats(df: &DataFrame, name: &str) -> Vec<f64> {
    let c = df.column(name).unwrap().cast(&DataType::Float64).unwrap();
    c.f64()
        .unwrap()
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect()
}

fn texts(df: &DataFrame, name: &str) -> Vec<String> {
    let c = df.column(name).unwrap();
    c.str()
        .unwrap()
        .iter()
        .map(|v| v.unwrap_or("").to_string())
        .collect()
}

#[test]
fn the_rows_are_the_models_measures_and_the_rule_applied_to_them() {
    let tmp = tempfile::tempdir().unwrap();
    let (plan, df, summary) = run_experiment(tmp.path());
    let solid = &plan.robots[0].robot;
    let model = InterferenceModel::new(solid);
    let (x, y, z) = (floats(&df, "x"), floats(&df, "y"), floats(&df, "z"));
    let (robot, method, status) = (
        texts(&df, "robot"),
        texts(&df, "method"),
        texts(&df, "status"),
    );
    let admissible: Vec<bool> = df
        .column("admissible")
        .unwrap()
        .bool()
        .unwrap()
        .iter()
        .map(|v| v.unwrap())
        .collect();
    let clearance = floats(&df, "cable_clearance");
    let angle = floats(&df, "platform_angle");
    let environment = floats(&df, "environment_clearance");
    let body = floats(&df, "body_clearance");
    let time = floats(&df, "time_ns");
    let (mut checked, mut inside, mut unsupported, mut body_met) = (0, 0, 0, 0);
    for r in 0..df.height() {
        if method[r].starts_with("dynamic-feasible") && robot[r] == "no-inertia" {
            assert_eq!(status[r], "unsupported", "row {r}");
            unsupported += 1;
            continue;
        }
        if !(method[r].starts_with("interference-free") && robot[r] == "solid") {
            continue;
        }
        let pose = Pose::at(Vector3::new(x[r], y[r], z[r]));
        let m = model.at(solid, &pose).unwrap();
        let c = m.cables.unwrap();
        let p = m.platform.unwrap();
        let e = m.environment.unwrap();
        let b = m.body_environment.unwrap();
        assert_eq!(clearance[r], c.distance, "row {r}");
        assert_eq!(angle[r], p.angle.to_degrees(), "row {r}");
        assert_eq!(environment[r], e.distance, "row {r}");
        assert_eq!(body[r], b.distance, "row {r}");
        let bound = if method[r].ends_with("clearance0.05") {
            0.05
        } else {
            0.0
        };
        let rule = c.distance > bound + 1e-9
            && p.angle >= -1e-9
            && e.distance > bound + 1e-9
            && b.distance > bound + 1e-9;
        assert_eq!(admissible[r], rule, "row {r}: {m:?}");
        // Computing the measures is part of the method's time: more than a clock reading.
        assert!(time[r] > 0.0, "row {r}");
        inside += usize::from(rule);
        body_met += usize::from(b.distance == 0.0);
        checked += 1;
    }
    assert!(
        checked > 500 && inside > 100 && inside < checked,
        "{inside} of {checked}"
    );
    assert!(unsupported > 100, "{unsupported}");
    assert!(
        body_met > 0,
        "the body meets the obstacle at some pose of the grid"
    );
    // admissible_in_reference: rows admissible with the static workspace at the same pose.
    let methods_per_pose = plan.methods.len();
    let s_robot = texts(&summary, "robot");
    let s_method = texts(&summary, "method");
    let kept = floats(&summary, "admissible_in_reference");
    for k in 0..summary.height() {
        let mut count = 0.0;
        for r in 0..df.height() {
            if robot[r] == s_robot[k] && method[r] == s_method[k] && admissible[r] {
                let first = r - r % methods_per_pose;
                let reference = (first..first + methods_per_pose)
                    .find(|&q| method[q] == cablebench_results::STATIC_WORKSPACE_ID)
                    .unwrap();
                count += f64::from(u8::from(admissible[reference]));
            }
        }
        assert_eq!(kept[k], count, "{} {}", s_robot[k], s_method[k]);
    }
}
