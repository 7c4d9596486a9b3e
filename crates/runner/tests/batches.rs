//! The streaming writer: results must not depend on how poses are batched.

use cablebench_runner::{run, RunOptions, DEFAULT_BATCH_POSES};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// 45 poses in batches of 7 (seven row groups, the last one short) against one batch: the same
/// poses.parquet (timing aside; NaN equal to NaN) and the same summary counts and mean μ.
#[test]
fn batch_size_does_not_change_the_results() {
    let plan =
        cablebench_experiment::load(Path::new("../../tests/fixtures/good/tiny.yaml")).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let outputs: Vec<_> = [DEFAULT_BATCH_POSES, 7]
        .into_iter()
        .map(|batch_poses| {
            let out_dir = tmp.path().join(format!("batch-{batch_poses}"));
            let options = RunOptions {
                out_dir: out_dir.clone(),
                threads: 2,
                force: false,
                progress: false,
                batch_poses,
            };
            let manifest = run(&plan, &options).unwrap();
            assert_eq!(manifest.rows, 45 * 5);
            (
                read(&out_dir.join("poses.parquet")),
                read(&out_dir.join("summary.parquet")),
            )
        })
        .collect();
    let (poses_one, summary_one) = &outputs[0];
    let (poses_many, summary_many) = &outputs[1];
    let strip = |df: &DataFrame, cols: &[&str]| df.drop_many(cols.iter().copied());
    assert!(strip(poses_one, &["time_ns"]).equals_missing(&strip(poses_many, &["time_ns"])));
    let timing = ["median_ns", "p95_ns"];
    assert!(strip(summary_one, &timing).equals_missing(&strip(summary_many, &timing)));
    let ids = poses_many.column("pose_id").unwrap().u32().unwrap();
    assert_eq!(ids.max(), Some(44));
}
