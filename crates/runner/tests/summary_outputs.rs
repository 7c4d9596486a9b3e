//! The summary's statistics of each per-pose output (`o_min`, `o_median`, `o_max`) against the
//! same statistics computed independently from `poses.parquet` with polars, for every method ×
//! output of a small run; null exactly where the output never has a value. The same for the
//! balance columns (limit margin, tension spread), recomputed from the per-pose tensions and
//! the robot's limits.

use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// The tiny fixture's plan, run into a temporary folder: (folder guard, output dir, plan).
fn tiny_run() -> (
    tempfile::TempDir,
    std::path::PathBuf,
    cablebench_experiment::Plan,
) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tiny");
    let plan =
        cablebench_experiment::load(Path::new("../../tests/fixtures/good/tiny.yaml")).unwrap();
    run(
        &plan,
        &RunOptions {
            out_dir: out.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: 7,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    (tmp, out, plan)
}

#[test]
fn output_statistics_equal_those_of_the_per_pose_file() {
    let (_tmp, out, _) = tiny_run();
    let poses = read(&out.join("poses.parquet"));
    let summary = read(&out.join("summary.parquet"));
    let outputs = ["feasible_vertices", "feasible_measure"];
    let methods = summary.column("method").unwrap().str().unwrap().clone();
    let mut checked = 0;
    for o in outputs {
        for (row, method) in methods.iter().enumerate() {
            let method = method.unwrap();
            let mask = poses.column("method").unwrap().str().unwrap().equal(method);
            let mut values: Vec<f64> = poses
                .filter(&mask)
                .unwrap()
                .column(o)
                .unwrap()
                .f64()
                .unwrap()
                .iter()
                .flatten()
                .collect::<Vec<_>>();
            values.retain(|v| v.is_finite());
            let stat = |s: &str| {
                summary
                    .column(&format!("{o}_{s}"))
                    .unwrap()
                    .f64()
                    .unwrap()
                    .get(row)
            };
            if values.is_empty() {
                assert_eq!(stat("min"), None, "{method} {o}");
                assert_eq!(stat("median"), None, "{method} {o}");
                continue;
            }
            values.sort_by(f64::total_cmp);
            let n = values.len();
            let median = if n % 2 == 1 {
                values[n / 2]
            } else {
                (values[n / 2 - 1] + values[n / 2]) / 2.0
            };
            // Exact statistics: equal to the bit (the median of two values to rounding).
            assert_eq!(stat("min"), Some(values[0]), "{method} {o}");
            assert_eq!(stat("max"), Some(values[n - 1]), "{method} {o}");
            assert!((stat("median").unwrap() - median).abs() <= 1e-12 * median.abs().max(1.0));
            checked += 1;
        }
    }
    assert!(checked >= 2, "no method with outputs checked");
}

#[test]
fn balance_statistics_equal_those_of_the_per_pose_tensions() {
    let (_tmp, out, plan) = tiny_run();
    let robot = &plan.robots[0].robot;
    let (lo, hi) = (robot.tension_min(), robot.tension_max());
    let n = robot.cable_count();
    let poses = read(&out.join("poses.parquet"));
    let summary = read(&out.join("summary.parquet"));
    let methods = summary.column("method").unwrap().str().unwrap().clone();
    let mut checked = 0;
    for (row, method) in methods.iter().enumerate() {
        let method = method.unwrap();
        let mask = poses.column("method").unwrap().str().unwrap().equal(method)
            & poses.column("admissible").unwrap().bool().unwrap().clone();
        let mine = poses.filter(&mask).unwrap();
        let tensions: Vec<Vec<Option<f64>>> = (0..n)
            .map(|i| {
                let name = cablebench_results::poses::tension(i + 1);
                match mine.column(&name) {
                    Ok(c) => c.f64().unwrap().iter().collect(),
                    Err(_) => vec![None; mine.height()],
                }
            })
            .collect();
        // Margin min_i min(f_i − lo_i, hi_i − f_i) and spread max − min, pose by pose.
        let (mut margins, mut spreads) = (Vec::new(), Vec::new());
        for r in 0..mine.height() {
            let f: Option<Vec<f64>> = tensions.iter().map(|c| c[r]).collect();
            let Some(f) = f.filter(|f| f.iter().all(|v| v.is_finite())) else {
                continue;
            };
            let margin = (0..n)
                .map(|i| (f[i] - lo[i]).min(hi[i] - f[i]))
                .fold(f64::INFINITY, f64::min);
            let most = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let least = f.iter().copied().fold(f64::INFINITY, f64::min);
            margins.push(margin);
            spreads.push(most - least);
        }
        let stat = |name: &str| summary.column(name).unwrap().f64().unwrap().get(row);
        if margins.is_empty() {
            for name in cablebench_results::summary::BALANCE {
                assert_eq!(stat(name), None, "{method} {name}");
            }
            continue;
        }
        margins.sort_by(f64::total_cmp);
        spreads.sort_by(f64::total_cmp);
        let k = margins.len();
        let median = |v: &[f64]| {
            if k % 2 == 1 {
                v[k / 2]
            } else {
                (v[k / 2 - 1] + v[k / 2]) / 2.0
            }
        };
        // Exact statistics (a handful of poses): equal to the bit, a median of two values to
        // rounding.
        let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert_eq!(stat("limit_margin_min"), Some(margins[0]), "{method}");
        let p5 = margins[(0.05 * (k - 1) as f64).floor() as usize];
        assert_eq!(stat("limit_margin_p5"), Some(p5), "{method}");
        assert!(
            close(stat("limit_margin_median"), median(&margins)),
            "{method}"
        );
        assert!(
            close(stat("tension_spread_median"), median(&spreads)),
            "{method}"
        );
        assert_eq!(stat("tension_spread_max"), Some(spreads[k - 1]), "{method}");
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} methods with tensions checked");
}
