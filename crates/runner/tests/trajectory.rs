//! Trajectories through the runner: the Newton–Euler wrench reaches the solvers (checked by a
//! hand-derived scaling, not by the model's code), the motion columns of `poses.parquet`, and
//! the summary's continuity columns against the same quantities computed independently from
//! the per-pose file.

use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::{Path, PathBuf};

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// Runs `pose_sets` and `methods` on the paper robot with an inertia, returning the folder.
fn run_experiment(dir: &Path, pose_sets: &str, methods: &str) -> PathBuf {
    let robot = std::fs::canonicalize("../../experiments/robots/cogiro-scaled.yaml").unwrap();
    let text = format!(
        "version: 1\nname: t\nrobots:\n  - id: r\n    file: {}\n    inertia: {{diagonal: [1.7, 1.7, 2.4]}}\npose_sets:\n{pose_sets}\nmethods:\n{methods}\n",
        robot.display()
    );
    let file = dir.join("t.yaml");
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let out = dir.join("out");
    run(
        &plan,
        &RunOptions {
            out_dir: out.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: 37,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    out
}

fn column(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name)
        .unwrap()
        .cast(&DataType::Float64)
        .unwrap()
        .f64()
        .unwrap()
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect()
}

fn rows(df: &DataFrame, set: &str, method: &str) -> DataFrame {
    let equal = |name: &str, value: &str| df.column(name).unwrap().str().unwrap().equal(value);
    let mask = equal("pose_set", set) & equal("method", method);
    df.filter(&mask)
        .unwrap()
        .sort(["pose_id"], Default::default())
        .unwrap()
}

#[test]
fn a_vertical_acceleration_scales_the_least_squares_tensions() {
    // Moving straight up without rotating, the required wrench is the static one times
    // (1 + a_z / g₀) (kilogram-force units): the 2-norm tensions, linear in the wrench, scale
    // by the same factor sample by sample. Tolerance 1e-9 relative.
    let tmp = tempfile::tempdir().unwrap();
    let line = |name: &str, dynamics: &str| {
        format!("  - {{name: {name}, kind: line, from: [0.3, 0.2, 0.6], to: [0.3, 0.2, 1.8], duration: 1.5, rate: 40, dynamics: {dynamics}}}")
    };
    let out = run_experiment(
        tmp.path(),
        &format!(
            "{}\n{}",
            line("lift", "newton-euler"),
            line("still", "static")
        ),
        "  - {family: pnorm, p: 2, constraint: none, reference: zero}",
    );
    let poses = read(&out.join("poses.parquet"));
    let method = "pnorm-p2-none-zero";
    let (dynamic, still) = (rows(&poses, "lift", method), rows(&poses, "still", method));
    let az = column(&dynamic, "az");
    assert_eq!(az.len(), 61);
    assert!(az.iter().any(|a| a.abs() > 0.5), "the quintic accelerates");
    for c in 1..=8 {
        let name = format!("tension_{c}");
        let (fd, fs) = (column(&dynamic, &name), column(&still, &name));
        for k in 0..az.len() {
            let want = fs[k] * (1.0 + az[k] / cablebench_model::STANDARD_GRAVITY);
            assert!(
                (fd[k] - want).abs() <= 1e-9 * want.abs().max(1.0),
                "cable {c}, sample {k}: {} vs {want}",
                fd[k]
            );
        }
    }
}

#[test]
fn motion_columns_and_continuity_match_the_per_pose_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = run_experiment(
        tmp.path(),
        "  - {name: loop, kind: circle, center: [0, 0, 1.2], radius: 3.8, period: 5, rate: [20, 40]}\n  - {name: fixed, kind: list, poses: [{position: [0, 0, 1]}]}",
        "  - family: pnorm\n    p: [2, inf]\n    constraint: [none, lower]\n    reference: mid\n  - family: barycenter\n    variant: [centroid, vertex-mean]",
    );
    let poses = read(&out.join("poses.parquet"));
    let summary = read(&out.join("summary.parquet"));
    // Times are pose_id / rate; the list pose's motion columns are null.
    let sample = rows(&poses, "loop-40hz", "barycenter");
    let (ids, t) = (column(&sample, "pose_id"), column(&sample, "t"));
    assert_eq!(ids.len(), 201);
    for (id, t) in ids.iter().zip(&t) {
        assert!((t - id / 40.0).abs() < 1e-12);
    }
    let fixed = rows(&poses, "fixed", "barycenter");
    assert!(column(&fixed, "t")[0].is_nan() && column(&fixed, "ax")[0].is_nan());
    // Continuity recomputed from the tensions, in pose order.
    let methods: Vec<String> = summary
        .column("method")
        .unwrap()
        .str()
        .unwrap()
        .iter()
        .map(|m| m.unwrap().to_string())
        .collect();
    let sets = column(&summary, "poses");
    let mut checked = 0;
    for (row, method) in methods.iter().enumerate() {
        let set = summary
            .column("pose_set")
            .unwrap()
            .str()
            .unwrap()
            .get(row)
            .unwrap()
            .to_string();
        let get = |name: &str| column(&summary, name)[row];
        if set == "fixed" || method == "static-workspace" {
            assert!(get("step_max").is_nan(), "{set} {method}: no steps");
            continue;
        }
        let rate = if set.ends_with("40hz") { 40.0 } else { 20.0 };
        let r = rows(&poses, &set, method);
        let tensions: Vec<Vec<f64>> = (1..=8)
            .map(|c| column(&r, &format!("tension_{c}")))
            .collect();
        let admissible: Vec<bool> = r
            .column("admissible")
            .unwrap()
            .bool()
            .unwrap()
            .iter()
            .map(|v| v.unwrap())
            .collect();
        let n = admissible.len();
        assert_eq!(n as f64, sets[row]);
        let has = |k: usize| tensions.iter().all(|c| c[k].is_finite());
        let mut steps = Vec::new();
        let mut variation = 0.0;
        for k in 1..n {
            if has(k) && has(k - 1) {
                let d: Vec<f64> = tensions.iter().map(|c| (c[k] - c[k - 1]).abs()).collect();
                steps.push(d.iter().cloned().fold(0.0, f64::max));
                variation += d.iter().sum::<f64>();
            }
        }
        let (mut longest, mut run) = (0, 0);
        for &a in &admissible {
            run = if a { 0 } else { run + 1 };
            longest = longest.max(run);
        }
        assert_eq!(
            get("inadmissible_longest"),
            longest as f64,
            "{set} {method}"
        );
        if steps.is_empty() {
            assert!(get("step_max").is_nan());
            continue;
        }
        let max = steps.iter().cloned().fold(0.0, f64::max);
        let mut sorted = steps.clone();
        sorted.sort_by(f64::total_cmp);
        let m = sorted.len();
        let median = if m % 2 == 1 {
            sorted[m / 2]
        } else {
            0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
        };
        let jumps = steps
            .iter()
            .filter(|&&s| s > (10.0 * median).max(1e-9))
            .count();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(get("step_max"), max), "{set} {method}");
        assert!(close(get("step_median"), median), "{set} {method}");
        assert!(close(get("rate_max"), max * rate), "{set} {method}");
        assert!(close(get("total_variation"), variation), "{set} {method}");
        assert_eq!(get("jumps"), jumps as f64, "{set} {method}");
        checked += 1;
    }
    assert!(checked >= 8, "{checked} rows checked");
}

#[test]
fn warm_starts_are_timed_beside_cold_solves_and_give_their_answers() {
    // Newton p-norms and the analytic centre warm-start; the 2-norm and the barycenter do not.
    // Warm answers equal cold ones within 1e-7 of the 200 kg limits.
    let tmp = tempfile::tempdir().unwrap();
    let out = run_experiment(
        tmp.path(),
        "  - {name: path, kind: line, from: [-2, 0, 1], to: [2, 0.5, 1.5], duration: 2, rate: 50}\n  - {name: cold, kind: line, from: [-2, 0, 1], to: [2, 0.5, 1.5], duration: 2, rate: 50, warm_start: false}",
        "  - family: pnorm\n    p: [2, 4]\n    constraint: [none, lower]\n    reference: mid\n  - family: analytic-centre\n  - family: barycenter",
    );
    let summary = read(&out.join("summary.parquet"));
    let method = summary.column("method").unwrap().str().unwrap().clone();
    let set = summary.column("pose_set").unwrap().str().unwrap().clone();
    let (median, gap) = (
        column(&summary, "warm_median_ns"),
        column(&summary, "warm_gap_max"),
    );
    let mut warm = 0;
    for row in 0..summary.height() {
        let (m, s) = (method.get(row).unwrap(), set.get(row).unwrap());
        let warms = s == "path" && (m.starts_with("pnorm-p4") || m == "analytic-centre");
        assert_eq!(!median[row].is_nan(), warms, "{s} {m}");
        if warms {
            assert!(gap[row] <= 1e-7 * 200.0, "{s} {m}: {}", gap[row]);
            warm += 1;
        }
    }
    assert_eq!(warm, 3);
    // The cold rows are those of the run without warm starts, to the bit.
    let poses = read(&out.join("poses.parquet"));
    for m in ["pnorm-p4-none-mid", "analytic-centre"] {
        let (a, b) = (rows(&poses, "path", m), rows(&poses, "cold", m));
        for c in 1..=8 {
            let name = format!("tension_{c}");
            let (x, y) = (column(&a, &name), column(&b, &name));
            assert!(
                x.iter()
                    .zip(&y)
                    .all(|(p, q)| p == q || (p.is_nan() && q.is_nan())),
                "{m} {name}"
            );
        }
    }
}
