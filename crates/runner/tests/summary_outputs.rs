//! The summary's statistics of each per-pose output (`o_min`, `o_median`, `o_max`) against the
//! same statistics computed independently from `poses.parquet` with polars, for every method ×
//! output of a small run; null exactly where the output never has a value.

use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

#[test]
fn output_statistics_equal_those_of_the_per_pose_file() {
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
    let poses = read(&out.join("poses.parquet"));
    let summary = read(&out.join("summary.parquet"));
    let outputs = ["feasible_vertices", "feasible_measure"];
    let methods = summary.column("method").unwrap().str().unwrap().clone();
    let mut checked = 0;
    for o in outputs {
        for (row, method) in methods.iter().enumerate() {
            let method = method.unwrap();
            let mut values: Vec<f64> = poses
                .clone()
                .lazy()
                .filter(col("method").eq(lit(method)))
                .select([col(o)])
                .collect()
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
