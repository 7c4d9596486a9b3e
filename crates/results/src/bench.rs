//! The records of `cablebench bench --record`.

use serde::{Deserialize, Serialize};

/// One measurement by `cablebench bench --record`: the wall time of an experiment's solve stage
/// (or, with `write`, of the whole run stage), repeated, on a named subset of its robots, pose
/// sets and methods. The report of the results folder lists every record it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BenchRecord {
    /// Experiment name.
    pub experiment: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    /// Robot ids timed.
    pub robots: Vec<String>,
    /// Pose sets timed.
    pub pose_sets: Vec<String>,
    /// Method ids timed, the static-workspace test first (it always runs).
    pub methods: Vec<String>,
    /// Poses per repetition (robots × poses of the pose sets).
    pub poses: usize,
    /// Solves per repetition (poses × methods).
    pub solves: usize,
    /// Worker threads.
    pub threads: usize,
    /// Whether the Parquet files were built and written too.
    pub write: bool,
    /// Wall time of each repetition, seconds.
    pub runs_seconds: Vec<f64>,
    /// Their median.
    pub median_seconds: f64,
    /// The commit cablebench was built from, when built from a git checkout.
    pub build_commit: Option<String>,
    /// cablebench version.
    pub cablebench_version: String,
    /// CPU model.
    pub cpu: String,
    /// When it was measured, UTC, RFC 3339.
    pub recorded: String,
    /// With `write`: the files the last repetition wrote and their sizes, bytes (the per-pose
    /// files a run's `outputs:` chooses, the summary, the profile, the manifest).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub written_bytes: Vec<(String, u64)>,
    /// With `write`: each repetition's thread time beside solving, stage by stage (what the
    /// manifest's `stages` records for a run).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<crate::manifest::StageSeconds>,
}

/// The median of `values` (the mean of the two middle ones for an even count), NaN when empty.
/// The middle order statistics by selection (linear time), not a full sort.
pub fn median(values: &[f64]) -> f64 {
    let mut values = values.to_vec();
    let k = values.len();
    if k == 0 {
        return f64::NAN;
    }
    let (left, &mut high, _) = values.select_nth_unstable_by(k / 2, f64::total_cmp);
    match left.iter().copied().max_by(f64::total_cmp) {
        Some(low) if k.is_multiple_of(2) => 0.5 * (low + high),
        _ => high,
    }
}
