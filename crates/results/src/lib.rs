//! The contract between the runner, which writes a results folder, and the report (or any other
//! reader): the column names of `poses.parquet` and `summary.parquet`, and the typed
//! [`Manifest`] of `manifest.json`. Both sides use these definitions; the Parquet files
//! themselves carry the types.
//!
//! # `poses.parquet`: one row per pose × method
//! | column | type | meaning |
//! |---|---|---|
//! | `pose_id` | UInt32 | index of the pose in its pose set |
//! | `robot`, `pose_set` | String | robot id, pose set name |
//! | `x`, `y`, `z` | Float64 | position of P (robot's length unit) |
//! | `roll`, `pitch`, `yaw` | Float64 | orientation, radians (Z-Y-X convention) |
//! | `t`, `vx` … `alpha_z` | Float64, nullable | only in runs with a trajectory pose set: a sample's time (s) and motion ([`poses::MOTION`]), null on other pose sets' rows |
//! | `method` | String | method id (see [`MethodRecord::id`]) |
//! | `status` | String | how the solve ended (see [`Manifest::statuses`]) |
//! | `admissible` | Boolean | tensions within the limits ± tolerance and `W f = w` (workspace rows: the pose is inside) |
//! | `mu` | Float64, nullable | ‖f − f_mid‖_∞; null when the row has no tensions |
//! | `residual` | Float64, nullable | ‖W f − w‖; null when the row has no tensions |
//! | `iterations` | UInt32 | iterations of the solve |
//! | `time_ns` | UInt64 | wall time of the solve, with the first computation of what it reused |
//! | `tension_1` … `tension_n` | Float64, nullable | tensions; null when the row has none or the robot has fewer cables |
//! | one column per declared output | Float64, nullable | see [`OutputRecord`]; null on rows of methods that do not declare it |
//!
//! # `summary.parquet`: one row per robot × pose set × method
//! `robot`, `pose_set`, `method`, `family` and `label` (String); one nullable column per
//! parameter name of the families present ([`FamilyRecord::params`]: numbers Float64, words
//! String; null for methods without that parameter); then the columns of [`summary`]; then, for
//! each declared per-pose output `o` of the families present, `o_min`, `o_median` and `o_max`
//! (Float64, nullable; [`summary::output_statistic`]): the exact minimum, median (the mean of
//! the two middle values for an even count) and maximum of `o` over the poses where it is not
//! null, null for methods that do not declare `o` or where it is null at every pose. Medians
//! and percentiles (of outputs and of μ, [`summary::MU_STATISTICS`]) are exact up to
//! [`EXACT_QUANTILE_LIMIT`] values, sketched beyond ([`summary::EXACT_QUANTILES`]).
//!
//! # Files chosen by the experiment's `outputs:` ([`Outputs`])
//! `poses.parquet` may keep only admissible rows, or drop its tension or `time_ns` columns, or
//! be absent; [`ADMISSIBILITY_FILE`] holds one bit per pose × method; [`PROFILE_FILE`], the
//! coverage per z level of the grid pose sets, is written by every run with a grid.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Column names of `poses.parquet`.
pub mod poses {
    /// Index of the pose in its pose set.
    pub const POSE_ID: &str = "pose_id";
    /// Robot id.
    pub const ROBOT: &str = "robot";
    /// Pose set name.
    pub const POSE_SET: &str = "pose_set";
    /// Position and orientation columns, in file order.
    pub const COORDINATES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
    /// Time (s) and motion of a trajectory sample, world frame: velocity of P, angular velocity,
    /// acceleration of P, angular acceleration. Present when the run has a trajectory pose
    /// set, null on the rows of other pose sets.
    pub const MOTION: [&str; 13] = [
        "t", "vx", "vy", "vz", "wx", "wy", "wz", "ax", "ay", "az", "alpha_x", "alpha_y", "alpha_z",
    ];
    /// Time of a trajectory sample, seconds.
    pub const T: &str = "t";
    /// x of P.
    pub const X: &str = "x";
    /// y of P.
    pub const Y: &str = "y";
    /// z of P.
    pub const Z: &str = "z";
    /// Method id.
    pub const METHOD: &str = "method";
    /// Status name.
    pub const STATUS: &str = "status";
    /// Admissibility.
    pub const ADMISSIBLE: &str = "admissible";
    /// μ = ‖f − f_mid‖_∞.
    pub const MU: &str = "mu";
    /// ‖W f − w‖.
    pub const RESIDUAL: &str = "residual";
    /// Iterations.
    pub const ITERATIONS: &str = "iterations";
    /// Wall time per solve.
    pub const TIME_NS: &str = "time_ns";

    /// The tension column of cable `cable` (1-based).
    pub fn tension(cable: usize) -> String {
        format!("tension_{cable}")
    }
}

/// Column names of [`PROFILE_FILE`].
pub mod profile {
    /// Robot id.
    pub const ROBOT: &str = "robot";
    /// Pose set name.
    pub const POSE_SET: &str = "pose_set";
    /// Method id.
    pub const METHOD: &str = "method";
    /// The z level (a value of the grid's z axis).
    pub const Z: &str = "z";
    /// Poses at that level (UInt64; orientations included).
    pub const POSES: &str = "poses";
    /// Admissible poses at that level (UInt64).
    pub const ADMISSIBLE_POSES: &str = "admissible_poses";
}

/// Column names of [`HISTOGRAM_FILE`].
pub mod histogram {
    /// Robot id.
    pub const ROBOT: &str = "robot";
    /// Pose set name.
    pub const POSE_SET: &str = "pose_set";
    /// Method id.
    pub const METHOD: &str = "method";
    /// The quantity: [`MU`] or a per-pose output's name.
    pub const QUANTITY: &str = "quantity";
    /// The quantity μ (over admissible poses).
    pub const MU: &str = "mu";
    /// Lower edge of the bucket (Float64; see [`super::HISTOGRAM_FILE`] for which edge is in).
    pub const LOWER: &str = "lower";
    /// Upper edge (Float64).
    pub const UPPER: &str = "upper";
    /// Values in the bucket (UInt64).
    pub const COUNT: &str = "count";
}

/// Column names of `summary.parquet` after the parameter columns.
pub mod summary {
    /// Robot id.
    pub const ROBOT: &str = "robot";
    /// Pose set name.
    pub const POSE_SET: &str = "pose_set";
    /// Method id.
    pub const METHOD: &str = "method";
    /// Family name.
    pub const FAMILY: &str = "family";
    /// Human label of the method.
    pub const LABEL: &str = "label";
    /// Poses (UInt64).
    pub const POSES: &str = "poses";
    /// Admissible poses (UInt64).
    pub const ADMISSIBLE_POSES: &str = "admissible_poses";
    /// 100 · admissible / poses (Float64).
    pub const ADMISSIBLE_PERCENT: &str = "admissible_percent";
    /// Mean μ over admissible poses (Eq. 14 on a uniform grid), null when none or for
    /// workspace rows (Float64).
    pub const MEAN_MU: &str = "mean_mu";
    /// Median time per solve, ns (Float64; from a log-bucket histogram, see
    /// [`super::TIME_QUANTILE_RELATIVE_ERROR`]).
    pub const MEDIAN_NS: &str = "median_ns";
    /// 95th percentile time per solve, ns (Float64, same histogram).
    pub const P95_NS: &str = "p95_ns";
    /// Longest solve, ns (UInt64, exact).
    pub const MAX_NS: &str = "max_ns";
    /// Median iterations (Float64; exact below 64, within [`super::TIME_QUANTILE_RELATIVE_ERROR`] above).
    pub const MEDIAN_ITERATIONS: &str = "median_iterations";
    /// Most iterations (UInt32, exact).
    pub const MAX_ITERATIONS: &str = "max_iterations";
    /// 99th percentile time per solve, ns (Float64, same histogram as [`MEDIAN_NS`]).
    pub const P99_NS: &str = "p99_ns";

    /// Continuity along a trajectory (Float64 or UInt64, null for other pose sets and for rows
    /// without tensions): a *step* is `‖f_k − f_{k−1}‖_∞` between consecutive samples that both
    /// have tensions (steps are not measured across a sample without). The largest step.
    pub const STEP_MAX: &str = "step_max";
    /// The median step.
    pub const STEP_MEDIAN: &str = "step_median";
    /// The largest tension rate, `max ‖f_k − f_{k−1}‖_∞ / Δt` (tension units per second).
    pub const RATE_MAX: &str = "rate_max";
    /// The total variation `Σ_k ‖f_k − f_{k−1}‖_1` over the measured steps.
    pub const TOTAL_VARIATION: &str = "total_variation";
    /// Steps larger than [`JUMP_FACTOR`] times the median step (UInt64).
    pub const JUMPS: &str = "jumps";
    /// The longest run of consecutive samples that are not admissible (UInt64).
    pub const INADMISSIBLE_LONGEST: &str = "inadmissible_longest";
    /// Along a trajectory with warm starts, for the methods that warm-start: median, p99 and
    /// largest time of the warm solves, ns (Float64; null elsewhere), beside the cold ones.
    pub const WARM_MEDIAN_NS: &str = "warm_median_ns";
    /// p99 of the warm solves, ns.
    pub const WARM_P99_NS: &str = "warm_p99_ns";
    /// Longest warm solve, ns.
    pub const WARM_MAX_NS: &str = "warm_max_ns";
    /// The largest `|f_warm − f_cold|` over the samples (infinite where one had tensions and
    /// the other not).
    pub const WARM_GAP_MAX: &str = "warm_gap_max";
    /// A step is a jump when it exceeds this multiple of the method's median step on the
    /// trajectory (and 1e-9 tension units).
    pub const JUMP_FACTOR: f64 = 10.0;
    /// The continuity columns, in file order.
    pub const CONTINUITY: [&str; 6] = [
        STEP_MAX,
        STEP_MEDIAN,
        RATE_MAX,
        TOTAL_VARIATION,
        JUMPS,
        INADMISSIBLE_LONGEST,
    ];

    /// The fixed columns: no family parameter may take one of these names (nor start with
    /// `status_`), since parameters are summary columns too.
    pub const RESERVED: [&str; 30] = [
        MU_MIN,
        MU_MEDIAN,
        MU_P95,
        MU_MAX,
        EXACT_QUANTILES,
        ROBOT,
        POSE_SET,
        METHOD,
        FAMILY,
        LABEL,
        POSES,
        ADMISSIBLE_POSES,
        ADMISSIBLE_PERCENT,
        MEAN_MU,
        MEDIAN_NS,
        P95_NS,
        MAX_NS,
        MEDIAN_ITERATIONS,
        MAX_ITERATIONS,
        P99_NS,
        STEP_MAX,
        STEP_MEDIAN,
        RATE_MAX,
        TOTAL_VARIATION,
        JUMPS,
        INADMISSIBLE_LONGEST,
        WARM_MEDIAN_NS,
        WARM_P99_NS,
        WARM_MAX_NS,
        WARM_GAP_MAX,
    ];

    /// Whether `name` is a fixed column or a status count.
    pub fn is_reserved(name: &str) -> bool {
        RESERVED.contains(&name) || name.starts_with("status_")
    }

    /// μ over the admissible rows where it is defined (Float64, nullable): the smallest.
    pub const MU_MIN: &str = "mu_min";
    /// The median μ ([`EXACT_QUANTILES`] says whether exact).
    pub const MU_MEDIAN: &str = "mu_median";
    /// The 95th percentile of μ (rank `⌊0.95 (k − 1)⌋`, 0-based, of the k values).
    pub const MU_P95: &str = "mu_p95";
    /// The largest μ.
    pub const MU_MAX: &str = "mu_max";
    /// Whether the row's medians and percentiles (μ and the per-pose outputs) are exact
    /// (Boolean): they are while a row has at most [`super::EXACT_QUANTILE_LIMIT`] values of a
    /// quantity, and within [`super::SKETCH_RELATIVE_ERROR`] (relative) beyond. Minima,
    /// maxima and the mean are always exact.
    pub const EXACT_QUANTILES: &str = "exact_quantiles";
    /// The μ columns, in file order (after the timing columns).
    pub const MU_STATISTICS: [&str; 4] = [MU_MIN, MU_MEDIAN, MU_P95, MU_MAX];

    /// The statistics of each per-pose output, in column order.
    pub const OUTPUT_STATISTICS: [&str; 3] = ["min", "median", "max"];

    /// The summary column of statistic `statistic` (one of [`OUTPUT_STATISTICS`]) of the
    /// per-pose output `output`, e.g. `capacity_margin_median`.
    pub fn output_statistic(output: &str, statistic: &str) -> String {
        format!("{output}_{statistic}")
    }

    /// The column counting rows with status `status` (UInt64): `status_` and the status name
    /// with `-` as `_`, e.g. `status_numerical_error`.
    pub fn status_count(status: &str) -> String {
        format!("status_{}", status.replace('-', "_"))
    }
}

/// Bound on the relative error of the timing quantiles of `summary.parquet`: times are kept in
/// a log-bucket histogram (64 buckets per power of two), not one by one, so memory stays
/// bounded whatever the number of poses.
pub const TIME_QUANTILE_RELATIVE_ERROR: f64 = 0.0079;

/// A summary row keeps the values of a quantity (μ, a per-pose output) one by one, for exact
/// medians, up to this many; beyond, it keeps a log-bucket sketch (counts per bucket), whose
/// quantiles are within [`SKETCH_RELATIVE_ERROR`]. Which one a row has depends only on how
/// many values it has, so shards merge to the one-machine answer either way.
pub const EXACT_QUANTILE_LIMIT: usize = 65_536;

/// Bound on the relative error of a sketched quantile: `|q̂ − q| ≤ 0.001 |q|`.
pub const SKETCH_RELATIVE_ERROR: f64 = 0.001;

/// What a method row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// A tension-distribution method: rows carry tensions.
    Distribution,
    /// A workspace analysis (the static-workspace test): `admissible` says whether the pose is
    /// in the workspace; no tensions.
    Workspace,
}

/// A parameter value in the manifest (`inf` as the text `"inf"`: JSON has no infinity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamRecord {
    /// A finite number.
    Number(f64),
    /// A word, or `inf`.
    Text(String),
}

impl ParamRecord {
    /// The number (`inf` included).
    pub fn as_number(&self) -> Option<f64> {
        match self {
            ParamRecord::Number(v) => Some(*v),
            ParamRecord::Text(t) if t == "inf" => Some(f64::INFINITY),
            ParamRecord::Text(_) => None,
        }
    }
}

/// One method of the run (the workspace analysis included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MethodRecord {
    /// Id: the `method` column.
    pub id: String,
    /// Family name (a [`FamilyRecord::name`]).
    pub family: String,
    /// Human label with every parameter.
    pub label: String,
    /// Label without the sweep parameter: the series in charts along the sweep axis.
    pub series: String,
    /// What its rows are.
    pub role: Role,
    /// Its parameter values by name.
    pub params: BTreeMap<String, ParamRecord>,
    /// One-line description.
    pub describe: String,
}

/// One parameter of a family.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamSpecRecord {
    /// Name (the summary column).
    pub name: String,
    /// `number`, `word` or `numbers` (one list of numbers, written as text `[1, 2]`).
    pub kind: String,
    /// Meaning.
    pub summary: String,
    /// Default, if optional.
    pub default: Option<String>,
    /// Allowed words (empty for numbers).
    pub choices: Vec<String>,
}

/// An extra per-pose output column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputRecord {
    /// Column name in `poses.parquet`.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Meaning and when it is null.
    pub summary: String,
}

/// A family present in the run, as it describes itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilyRecord {
    /// Name.
    pub name: String,
    /// Human name.
    pub title: String,
    /// One-line description.
    pub summary: String,
    /// Its parameters.
    pub params: Vec<ParamSpecRecord>,
    /// The numeric parameter to chart along, if any.
    pub sweep: Option<String>,
    /// Its extra per-pose outputs.
    pub outputs: Vec<OutputRecord>,
}

/// A robot as run (overrides applied).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    /// Its id in result files.
    pub id: String,
    /// Display name.
    pub name: String,
    /// Cables.
    pub cables: usize,
    /// Lower tension limits.
    pub tension_min: Vec<f64>,
    /// Upper tension limits.
    pub tension_max: Vec<f64>,
    /// Whether it has inertia data (trajectories with `newton-euler` dynamics then add the
    /// motion's wrench).
    pub inertia: bool,
}

/// A pose set as recorded in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseSetInfo {
    /// Name.
    pub name: String,
    /// `box`, `slice`, `list` or `trajectory`.
    pub kind: String,
    /// Height of a slice.
    pub z: Option<f64>,
    /// Grid step.
    pub step: Option<f64>,
    /// Grid convention.
    pub convention: Option<String>,
    /// Number of poses.
    pub poses: usize,
    /// For a box crossed with an orientation grid: orientations per position (poses are then
    /// positions × orientations, not grid cells).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientations: Option<usize>,
    /// For a trajectory: its name in the experiment file (shared by the pose sets of its rates).
    #[serde(default)]
    pub trajectory: Option<String>,
    /// For a trajectory: samples per second.
    #[serde(default)]
    pub rate: Option<f64>,
    /// For a trajectory: `newton-euler` (the motion's wrench added, for robots with inertia
    /// data) or `static`.
    #[serde(default)]
    pub dynamics: Option<String>,
}

/// A published label for the variants whose parameters match, e.g. the paper's "Table 3" for
/// the unconstrained absolute p-norms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesLabel {
    /// The publication's name for it.
    pub label: String,
    /// The family.
    pub family: String,
    /// Parameter values every matching variant has.
    pub params: BTreeMap<String, ParamRecord>,
}

/// Published values as recorded in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PublishedInfo {
    /// Source.
    pub source: String,
    /// Pose set the values refer to.
    pub pose_set: String,
    /// Workspace percentage.
    pub static_workspace: Option<f64>,
    /// Method id → (percent, mu).
    pub methods: BTreeMap<String, (Option<f64>, Option<f64>)>,
    /// The publication's names for groups of variants.
    #[serde(default)]
    pub series: Vec<SeriesLabel>,
    /// The publication's names for the report's figures and tables: keys `coverage`
    /// (percentages along the sweep axis), `mu` and `slices`.
    #[serde(default)]
    pub figures: BTreeMap<String, String>,
}

/// A file the manifest vouches for: readers refuse a folder whose files do not match.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileRecord {
    /// File name in the results folder.
    pub name: String,
    /// Size in bytes.
    pub bytes: u64,
    /// SHA-256 of its bytes, lower-case hex.
    pub sha256: String,
}

/// Name of the lock file a run (or a report) holds in its output folder for its whole
/// duration, so that two cannot write one folder at once.
pub const LOCK_FILE: &str = ".cablebench.lock";

/// Whether `name` (an experiment name, robot id or pose set name) is safe as a file or folder
/// name component: 1 to 100 ASCII letters, digits, `-`, `_` or `.`, not starting with `.`. Result
/// and report files are named after these, so anything else could write outside its folder.
pub fn is_safe_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// Why a folder's lock could not be taken.
#[derive(Debug)]
pub enum LockError {
    /// Another process holds it.
    Busy,
    /// Creating the folder or the lock file failed.
    Io(std::path::PathBuf, std::io::Error),
}

/// Creates `dir` and takes the exclusive lock of its [`LOCK_FILE`], held until the returned file
/// is dropped (or the process ends, however it ends); another holder is an error, not a wait.
///
/// A lock found taken is tried again for [`LOCK_RETRY`]: the lock belongs to the open file,
/// which a child process forked by another thread shares until it executes its program (the
/// descriptor is close-on-exec), so a folder just released by this process can look busy for
/// that moment. A run that really holds the folder holds it for far longer.
pub fn lock_folder(dir: &std::path::Path) -> Result<std::fs::File, LockError> {
    std::fs::create_dir_all(dir).map_err(|e| LockError::Io(dir.to_path_buf(), e))?;
    let path = dir.join(LOCK_FILE);
    // A lock file planted as a symbolic link (or anything but a regular file) is refused, not
    // followed: opening it would create or lock a file wherever it points.
    let not_regular = || {
        LockError::Io(
            path.clone(),
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the lock file is not a regular file (a symbolic link?); remove it",
            ),
        )
    };
    if let Ok(meta) = std::fs::symlink_metadata(&path) {
        if !meta.file_type().is_file() {
            return Err(not_regular());
        }
    }
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(|e| LockError::Io(path.clone(), e))?;
    // The file opened is the one the folder holds: a link planted between the check and the
    // open is caught here (it was followed, but nothing is written through it).
    {
        use std::os::unix::fs::MetadataExt;
        let opened = file
            .metadata()
            .map_err(|e| LockError::Io(path.clone(), e))?;
        match std::fs::symlink_metadata(&path) {
            Ok(m)
                if m.file_type().is_file()
                    && m.ino() == opened.ino()
                    && m.dev() == opened.dev() => {}
            _ => return Err(not_regular()),
        }
    }
    let deadline = std::time::Instant::now() + LOCK_RETRY;
    loop {
        match file.try_lock() {
            Ok(()) => return Ok(file),
            Err(std::fs::TryLockError::WouldBlock) if std::time::Instant::now() < deadline => {
                std::thread::sleep(std::time::Duration::from_millis(10));
            }
            Err(std::fs::TryLockError::WouldBlock) => return Err(LockError::Busy),
            Err(std::fs::TryLockError::Error(e)) => return Err(LockError::Io(path, e)),
        }
    }
}

/// How long [`lock_folder`] tries again a lock it finds taken before calling the folder busy.
pub const LOCK_RETRY: std::time::Duration = std::time::Duration::from_millis(250);

/// Provenance and description of a run: `manifest.json`, written last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Experiment name.
    pub experiment: String,
    /// Path of the experiment file as given.
    pub experiment_file: String,
    /// SHA-256 of the experiment file's bytes.
    pub experiment_sha256: String,
    /// The experiment file's text.
    pub experiment_text: String,
    /// The commit cablebench was built from, when built from a git checkout.
    pub build_commit: Option<String>,
    /// The commit of the repository holding the experiment file, when it is in one.
    pub experiment_commit: Option<String>,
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
    /// Wall time from the last solve until `poses.parquet` and `summary.parquet` are written.
    pub write_seconds: f64,
    /// Total poses.
    pub poses: usize,
    /// Pose × method rows solved (all of them are in `poses.parquet` unless the experiment's
    /// `outputs:` keeps fewer).
    pub rows: usize,
    /// Admissibility tolerance.
    pub tolerance: f64,
    /// Every solver setting the run used (tolerances and iteration limits), defaults included,
    /// each with its default and meaning. Empty in manifests written before settings were
    /// recorded.
    #[serde(default)]
    pub settings: Vec<SettingRecord>,
    /// The methods, in result order (the workspace analysis first).
    pub methods: Vec<MethodRecord>,
    /// The families of those methods, as they describe themselves.
    pub families: Vec<FamilyRecord>,
    /// Every status name a row can have.
    pub statuses: Vec<String>,
    /// The pose sets.
    pub pose_sets: Vec<PoseSetInfo>,
    /// The robots, as run. Empty in manifests written before robots were recorded.
    #[serde(default)]
    pub robots: Vec<RobotRecord>,
    /// Published reference values declared by the experiment.
    pub published: Option<PublishedInfo>,
    /// The experiment's discussion text, for the report.
    pub discussion: Option<String>,
    /// The result files of this run, with their sizes and SHA-256.
    #[serde(default)]
    pub files: Vec<FileRecord>,
    /// In a shard's folder: which slice of the experiment's poses it holds. Such a folder is
    /// not a complete result: `cablebench merge` combines the shards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<ShardRecord>,
    /// In a merged result: the number of shards it was merged from; its `poses.parquet` stays
    /// in the shards' folders ([`Manifest::poses_files`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_shards: Option<usize>,
    /// What each pose kept (the experiment's `outputs:`; manifests written before the block
    /// existed kept everything).
    #[serde(default)]
    pub outputs: Outputs,
    /// The id of the run's reference workspace, the one coverage is measured against (the
    /// static-workspace test): named here, so no reader finds it by the methods' order or
    /// role (other workspace analyses share the role). Manifests written before the field
    /// existed had [`STATIC_WORKSPACE_ID`].
    #[serde(default = "static_workspace_id")]
    pub reference_workspace: String,
}

/// The id of the static-workspace test (paper Eq. 9), which every run computes for every pose:
/// the method id in result files, and the run's reference workspace.
pub const STATIC_WORKSPACE_ID: &str = "static-workspace";

fn static_workspace_id() -> String {
    STATIC_WORKSPACE_ID.to_string()
}

/// What each pose keeps in a results folder: the experiment's `outputs:` block. The default is
/// every row with its tensions and time (`poses.parquet` in full) and no compact file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Whether `poses.parquet` has the `tension_*` columns.
    pub tensions: bool,
    /// Whether `poses.parquet` has the `time_ns` column (the summary's timing columns are
    /// always there).
    pub timing: Timing,
    /// Which rows `poses.parquet` keeps.
    pub per_pose: PerPose,
    /// Whether the run writes [`ADMISSIBILITY_FILE`]: one row per pose, one Boolean column per
    /// method.
    pub admissibility: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            tensions: true,
            timing: Timing::PerSolve,
            per_pose: PerPose::All,
            admissibility: false,
        }
    }
}

impl Outputs {
    /// Whether `poses.parquet` has every pose × method row (the report's slices, orientation
    /// workspaces and tension-time figures can come from it).
    pub fn all_rows(&self) -> bool {
        self.per_pose == PerPose::All
    }

    /// Whether a run writes `poses.parquet` at all.
    pub fn writes_poses(&self) -> bool {
        self.per_pose != PerPose::None
    }
}

/// Where per-solve times are kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Timing {
    /// `poses.parquet` has each solve's `time_ns`.
    PerSolve,
    /// Only the summary's time quantiles.
    SummaryOnly,
}

/// Which rows `poses.parquet` keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PerPose {
    /// Every pose × method.
    All,
    /// Only the rows whose tensions are admissible (workspace rows: poses inside).
    AdmissibleOnly,
    /// None: no `poses.parquet` is written.
    None,
}

/// The compact admissibility file: per robot × pose set, one row per pose (`pose_id`,
/// `robot`, `pose_set`, the six coordinates) and one Boolean column per method, named by its
/// id, true where the method's tensions are admissible (workspace analyses: the pose is
/// inside). Parquet stores Booleans bit-packed: a pose costs one bit per method besides its
/// coordinates, which are dictionary-encoded per batch.
pub const ADMISSIBILITY_FILE: &str = "admissibility.parquet";

/// The workspace profile by height: one row per robot × pose set × method × z level of the
/// grid pose sets (boxes and slices): `robot`, `pose_set`, `method` (String), `z` (Float64),
/// `poses`, `admissible_poses` (UInt64). Counts, so it merges exactly across shards.
pub const PROFILE_FILE: &str = "profile.parquet";

/// The histograms of μ and of each per-pose output: per robot × pose set × method × quantity,
/// the non-empty buckets of the summary's logarithmic sketch (edges ±γⁱ, γ = (1 + α)/(1 − α),
/// α = [`SKETCH_RELATIVE_ERROR`]; positive buckets hold `(lower, upper]`, negative ones
/// `[lower, upper)`, zeros `[0, 0]`), the same whether a row's values were kept exactly or
/// sketched. Counts, so it merges exactly across shards; re-bin with a `GROUP BY`.
pub const HISTOGRAM_FILE: &str = "histograms.parquet";

/// What slice of an experiment a shard's folder holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardRecord {
    /// 1-based position K.
    pub index: usize,
    /// Number of shards N.
    pub count: usize,
    /// Poses of this shard (over all robots and pose sets).
    pub poses: usize,
}

/// Folder of the shards of a sharded run, inside the experiment's results folder.
pub const SHARDS_FOLDER: &str = "shards";

/// File of a shard's mergeable summary state (exact sums, histograms, output values), beside
/// its `summary.parquet`.
pub const TALLIES_FILE: &str = "tallies.json";

/// The folder name of shard `index` of `count`: `K-of-N`.
pub fn shard_folder_name(index: usize, count: usize) -> String {
    format!("{index}-of-{count}")
}

/// The inverse of [`shard_folder_name`]: `(K, N)` of a `K-of-N` folder name.
pub fn parse_shard_folder_name(name: &str) -> Option<(usize, usize)> {
    let (k, n) = name.split_once("-of-")?;
    let digits = |t: &str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    if !(digits(k) && digits(n)) {
        return None;
    }
    let (k, n) = (k.parse().ok()?, n.parse().ok()?);
    (k >= 1 && k <= n).then_some((k, n))
}

/// One solver setting of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettingRecord {
    /// Name, as in the experiment file's `settings:`.
    pub name: String,
    /// The value the run used.
    pub value: f64,
    /// The default of the cablebench that ran.
    pub default: f64,
    /// What it controls.
    pub summary: String,
}

impl Manifest {
    /// The `poses.parquet` files of this result, relative to its folder, in pose order:
    /// `poses.parquet`, or for a merged result each shard's.
    pub fn poses_files(&self) -> Vec<String> {
        self.per_pose_files("poses.parquet")
    }

    /// The [`ADMISSIBILITY_FILE`]s of this result, relative to its folder, in pose order
    /// (empty when the run did not write it).
    pub fn admissibility_files(&self) -> Vec<String> {
        if !self.outputs.admissibility {
            return Vec::new();
        }
        self.per_pose_files(ADMISSIBILITY_FILE)
    }

    /// The per-pose file `name` of this result: `name` itself, or for a merged result each
    /// shard's, in the order the manifest lists them (pose order).
    fn per_pose_files(&self, name: &str) -> Vec<String> {
        match self.merged_shards {
            Some(_) => self
                .files
                .iter()
                .filter(|f| {
                    f.name.starts_with(SHARDS_FOLDER) && f.name.ends_with(&format!("/{name}"))
                })
                .map(|f| f.name.clone())
                .collect(),
            None => vec![name.to_string()],
        }
    }

    /// The method with id `id`.
    pub fn method(&self, id: &str) -> Option<&MethodRecord> {
        self.methods.iter().find(|m| m.id == id)
    }

    /// The family called `name`.
    pub fn family(&self, name: &str) -> Option<&FamilyRecord> {
        self.families.iter().find(|f| f.name == name)
    }

    /// The run's reference workspace ([`Manifest::reference_workspace`]), if its method is
    /// listed.
    pub fn workspace_method(&self) -> Option<&MethodRecord> {
        self.method(&self.reference_workspace)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference workspace is the one the manifest names, whatever the order of the
    /// methods and however many share its role; an old manifest without the field names the
    /// static-workspace test.
    #[test]
    fn the_reference_workspace_is_named_never_found_by_order() {
        let method = |id: &str| {
            serde_json::json!({
                "id": id, "family": id, "label": id, "series": id, "role": "workspace",
                "params": {}, "describe": ""
            })
        };
        let mut manifest = serde_json::json!({
            "experiment": "x", "experiment_file": "x.yaml", "experiment_sha256": "",
            "experiment_text": "", "build_commit": null, "experiment_commit": null,
            "cablebench_version": "0", "host": "", "cpu": "", "threads": 1, "started": "",
            "finished": "", "solve_seconds": 0.0, "write_seconds": 0.0, "poses": 0, "rows": 0,
            "tolerance": 1e-6, "settings": [], "families": [], "statuses": [],
            "pose_sets": [], "robots": [], "published": null, "discussion": null,
            "methods": [method("wrench-feasible"), method("static-workspace")]
        });
        let read = |v: &serde_json::Value| serde_json::from_value::<Manifest>(v.clone()).unwrap();
        let old = read(&manifest);
        assert_eq!(old.workspace_method().unwrap().id, "static-workspace");
        manifest["reference_workspace"] = serde_json::json!("wrench-feasible");
        assert_eq!(
            read(&manifest).workspace_method().unwrap().id,
            "wrench-feasible"
        );
    }

    #[test]
    fn a_lock_file_planted_as_a_symbolic_link_is_refused_not_followed() {
        let dir = std::env::temp_dir().join(format!("cablebench-lock-link-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("target-file");
        std::os::unix::fs::symlink(&target, dir.join(LOCK_FILE)).unwrap();
        let e = lock_folder(&dir).unwrap_err();
        assert!(
            matches!(&e, LockError::Io(_, cause) if cause.to_string().contains("not a regular file")),
            "{e:?}"
        );
        assert!(!target.exists(), "the link was followed");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_locked_folder_refuses_a_second_lock_until_released() {
        let dir = std::env::temp_dir().join(format!("cablebench-lock-{}", std::process::id()));
        let first = lock_folder(&dir).unwrap();
        assert!(matches!(lock_folder(&dir), Err(LockError::Busy)));
        drop(first);
        assert!(lock_folder(&dir).is_ok());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn only_plain_names_are_safe_path_components() {
        for ok in ["paper", "slice-z0.25", "cogiro_7", "a.b"] {
            assert!(is_safe_name(ok), "{ok}");
        }
        for bad in [
            "",
            ".",
            "..",
            "../x",
            "a/b",
            "a\\b",
            ".hidden",
            "é",
            "a b",
            &"x".repeat(101),
        ] {
            assert!(!is_safe_name(bad), "{bad}");
        }
    }

    #[test]
    fn status_columns_are_identifiers() {
        assert_eq!(
            summary::status_count("numerical-error"),
            "status_numerical_error"
        );
        assert_eq!(summary::status_count("solved"), "status_solved");
    }

    #[test]
    fn parameter_records_keep_infinity_as_text() {
        let inf = ParamRecord::Text("inf".into());
        assert_eq!(inf.as_number(), Some(f64::INFINITY));
        assert_eq!(ParamRecord::Number(3.0).as_number(), Some(3.0));
        assert_eq!(ParamRecord::Text("lower".into()).as_number(), None);
    }
}

/// The folder of a results folder holding the bench command's records (`bench/<label>.json`).
pub const BENCH_FOLDER: &str = "bench";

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
}

/// The median of `values` (the mean of the two middle ones for an even count), NaN when empty.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let k = sorted.len();
    match k {
        0 => f64::NAN,
        _ if k % 2 == 1 => sorted[k / 2],
        _ => 0.5 * (sorted[k / 2 - 1] + sorted[k / 2]),
    }
}
