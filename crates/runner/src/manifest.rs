//! `manifest.json`: what was run, on what, by which code.

use serde::Serialize;
use sha2::{Digest, Sha256};
use std::time::{SystemTime, UNIX_EPOCH};

/// The provenance record written next to the Parquet files.
#[derive(Debug, Clone, Serialize)]
pub struct Manifest {
    /// Experiment name.
    pub experiment: String,
    /// Path of the experiment file as given.
    pub experiment_file: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    /// The experiment file's text.
    pub experiment_text: String,
    /// `git rev-parse HEAD` of the working directory, if any.
    pub git_commit: Option<String>,
    /// cablebench version.
    pub cablebench_version: String,
    /// Host name.
    pub host: String,
    /// CPU model.
    pub cpu: String,
    /// Worker threads.
    pub threads: usize,
    /// Start, UTC, RFC 3339.
    pub started: String,
    /// End, UTC, RFC 3339.
    pub finished: String,
    /// Wall time from the start of solving until the last pose is solved, seconds (Parquet
    /// encoding of earlier batches overlaps it).
    pub solve_seconds: f64,
    /// Wall time from the last solve until `poses.parquet` and `summary.parquet` are written,
    /// seconds: the run stage took `solve_seconds + write_seconds`.
    pub write_seconds: f64,
    /// Total poses.
    pub poses: usize,
    /// Methods including the static-workspace test.
    pub methods: usize,
    /// Rows of poses.parquet.
    pub rows: usize,
    /// Admissibility tolerance.
    pub tolerance: f64,
    /// The pose sets, for reports (slices are drawn as workspace figures).
    pub pose_sets: Vec<PoseSetInfo>,
    /// Published reference values declared by the experiment.
    pub published: Option<PublishedInfo>,
    /// The experiment's discussion text, for the report.
    pub discussion: Option<String>,
}

/// A pose set as recorded in the manifest.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct PoseSetInfo {
    /// Name.
    pub name: String,
    /// `box`, `slice` or `list`.
    pub kind: String,
    /// Height of a slice.
    pub z: Option<f64>,
    /// Grid step.
    pub step: Option<f64>,
    /// Grid convention.
    pub convention: Option<String>,
    /// Number of poses.
    pub poses: usize,
}

/// Published values as recorded in the manifest.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct PublishedInfo {
    /// Source.
    pub source: String,
    /// Pose set the values refer to.
    pub pose_set: String,
    /// Static-workspace percentage.
    pub static_workspace: Option<f64>,
    /// Method id → (percent, mu).
    pub methods: std::collections::BTreeMap<String, (Option<f64>, Option<f64>)>,
}

pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

pub(crate) fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

pub(crate) fn host() -> String {
    std::fs::read_to_string("/etc/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown".into())
}

pub(crate) fn cpu() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string())
}

/// Now as RFC 3339 UTC (civil-from-days, no time-zone database needed).
pub(crate) fn now_rfc3339() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}
