//! Runs a [`Plan`](cablebench_experiment::Plan): per pose, builds W once, runs the
//! static-workspace test and every method, in parallel over poses (rayon), timing each solve,
//! and writes `poses.parquet`, `summary.parquet` and `manifest.json` atomically.

mod bench;
mod encode;
mod estimate;
mod exact_sum;
mod execute;
mod hull;
mod manifest;
mod merge;
mod pages;
mod physics;
mod progress;
mod quantiles;
mod summary;
mod write;

pub use bench::{bench_label, bench_record, write_bench_record};
pub use cablebench_results::Manifest;
pub use encode::poses_schema;
pub use estimate::{estimate, estimate_with_size, Estimate, MethodCost, OutputSize, SAMPLE_POSES};
pub use execute::{
    execute_batches, execute_shard, method_ids, Batch, OutputLayout, RowStatus, Rows,
};
pub use hull::{solve_hulls, HullRun, RayBracket};
pub use merge::merge;
pub use physics::CABLE_OUTPUTS;
pub use progress::{grouped, PLAIN_INTERVAL};
/// The worker pool a run executes on ([`thread_pool`]).
pub use rayon::ThreadPool;
pub use summary::{LogHistogram, SummaryState};
pub use write::{
    lock_folder, run, run_with, thread_pool, RunOptions, DEFAULT_BATCH_POSES, MAX_THREADS,
};

use std::path::PathBuf;
use thiserror::Error;

/// What can stop a run.
#[derive(Debug, Error)]
pub enum RunnerError {
    /// Another run (or report) holds the folder's lock.
    #[error("{0} is in use by another cablebench run or report; wait for it to finish or choose another folder")]
    Busy(PathBuf),
    /// Results exist and `--force` was not given.
    #[error("{0} already holds results; pass --force to overwrite them")]
    Exists(PathBuf),
    /// A file or folder could not be written.
    #[error("cannot write {path}: {cause}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause (in the message, not as an error source, so that a printed error chain
        /// shows it once).
        cause: std::io::Error,
    },
    /// Building or writing a Parquet table failed.
    #[error("cannot write Parquet file {path}: {message}")]
    Parquet {
        /// The path.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// The run was interrupted (a signal); its temporary files are removed.
    #[error("interrupted: {0} holds no results of this run")]
    Interrupted(PathBuf),
    /// The shards of a run cannot be merged (missing, incomplete or mismatched).
    #[error("cannot merge the shards in {dir}: {message}")]
    Merge {
        /// The results folder.
        dir: PathBuf,
        /// What is wrong, naming the shards.
        message: String,
    },
    /// The thread pool could not be built.
    #[error("cannot start {0} worker threads (at most 1024, and as many as the system allows)")]
    Threads(usize),
}
