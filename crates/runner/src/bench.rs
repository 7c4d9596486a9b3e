//! Records of the bench command: a timed experiment (or part of one) saved beside its results,
//! `<results>/bench/<label>.json`, for the report to state measured speed from data.

use crate::manifest::{build_commit, cpu, now_rfc3339, sha256_hex};
use crate::{lock_folder, method_ids, RunnerError};
use cablebench_experiment::Plan;
use cablebench_results::{is_safe_name, median, BenchRecord, BENCH_FOLDER};
use std::path::{Path, PathBuf};

/// The record of `runs_seconds` (one wall time per repetition) of `plan` on `threads` threads.
pub fn bench_record(plan: &Plan, threads: usize, write: bool, runs_seconds: &[f64]) -> BenchRecord {
    let methods = method_ids(plan);
    BenchRecord {
        experiment: plan.name.clone(),
        experiment_sha256: sha256_hex(plan.source_text.as_bytes()),
        robots: plan.robots.iter().map(|r| r.id.clone()).collect(),
        pose_sets: plan.pose_sets.iter().map(|p| p.name.clone()).collect(),
        poses: plan.pose_count(),
        solves: plan.pose_count() * methods.len(),
        methods,
        threads,
        write,
        runs_seconds: runs_seconds.to_vec(),
        median_seconds: median(runs_seconds),
        build_commit: build_commit(),
        cablebench_version: env!("CARGO_PKG_VERSION").to_string(),
        cpu: cpu(),
        recorded: now_rfc3339(),
        written_bytes: Vec::new(),
        stages: Vec::new(),
    }
}

/// The file name of a record: what was timed (`all` for a whole list), the thread count and
/// whether files were written, so that re-measuring the same thing replaces its record.
pub fn bench_label(
    robots: &[String],
    pose_sets: &[String],
    methods: &[String],
    threads: usize,
    write: bool,
) -> String {
    let part = |names: &[String]| {
        if names.is_empty() {
            "all".to_string()
        } else {
            names.join(".")
        }
    };
    let mut label = format!(
        "{}_{}_{}_{threads}t{}",
        part(robots),
        part(pose_sets),
        part(methods),
        if write { "_write" } else { "" }
    );
    if !is_safe_name(&label) {
        // Too long (or an unusual name): a digest keeps it unique and safe.
        label = format!("bench-{}_{threads}t", &sha256_hex(label.as_bytes())[..16]);
    }
    label
}

/// Writes `record` to `<results>/bench/<label>.json` through a temporary file and a rename,
/// holding the folder's lock (a run writing there at the same time is refused). Returns the
/// path written.
pub fn write_bench_record(
    results: &Path,
    label: &str,
    record: &BenchRecord,
) -> Result<PathBuf, RunnerError> {
    let _lock = lock_folder(results)?;
    let dir = results.join(BENCH_FOLDER);
    std::fs::create_dir_all(&dir).map_err(|cause| RunnerError::Io {
        path: dir.clone(),
        cause,
    })?;
    let path = dir.join(format!("{label}.json"));
    let text = serde_json::to_string_pretty(record).map_err(|e| RunnerError::Io {
        path: path.clone(),
        cause: std::io::Error::other(e),
    })?;
    let tmp = dir.join(format!(".{label}.json.tmp-{}", std::process::id()));
    let io = |cause| RunnerError::Io {
        path: path.clone(),
        cause,
    };
    std::fs::write(&tmp, text + "\n").map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })?;
    std::fs::rename(&tmp, &path).map_err(io)?;
    Ok(path)
}
