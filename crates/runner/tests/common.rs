//! What several of these tests share: a plan run into a folder on two threads, its
//! `poses.parquet` read back.

use cablebench_experiment::Plan;
use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

/// Runs `plan` into `out` (replacing what is there) in batches of `batch_poses` on two
/// threads, and reads its `poses.parquet`.
pub fn run_and_read_poses(plan: &Plan, out: &Path, batch_poses: usize) -> DataFrame {
    run(
        plan,
        &RunOptions {
            out_dir: out.to_path_buf(),
            threads: 2,
            force: true,
            progress: false,
            batch_poses,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    ParquetReader::new(std::fs::File::open(out.join("poses.parquet")).unwrap())
        .finish()
        .unwrap()
}
