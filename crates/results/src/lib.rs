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
//! coverage per z level of the grid pose sets, is written by every run with a grid;
//! [`HULL_FILE`], the hulls by ray bisection, by every run with a pose set of kind `hull`.

pub mod bench;
pub mod columns;
pub mod digest;
pub mod files;
#[cfg(feature = "frame")]
pub mod frame;
pub mod histogram;
pub mod hull;
pub mod lock;
pub mod manifest;
pub mod numbers;
pub mod poses;
pub mod profile;
pub mod summary;

pub use bench::{median, BenchRecord};
pub use digest::{FileDigest, FileHasher};
pub use files::{
    is_safe_name, parse_shard_folder_name, shard_folder_name, ADMISSIBILITY_FILE, BENCH_FOLDER,
    HISTOGRAM_FILE, HULL_FILE, LOCK_FILE, MANIFEST_FILE, POSES_FILE, PROFILE_FILE, SHARDS_FOLDER,
    SUMMARY_FILE, TALLIES_FILE,
};
pub use lock::{lock_folder, LockError, LOCK_RETRY};
pub use manifest::{
    CableGeometry, CablePropertiesRecord, FamilyRecord, FileRecord, Manifest, MethodRecord,
    OutputRecord, Outputs, ParamRecord, ParamSpecRecord, PerPose, PoseSetInfo, PublishedInfo,
    PulleyGeometry, RobotGeometry, RobotRecord, Role, SeriesLabel, SettingRecord, ShardRecord,
    StageSeconds, Timing, STATIC_WORKSPACE_ID,
};
pub use numbers::format_number;
pub use summary::{EXACT_QUANTILE_LIMIT, SKETCH_RELATIVE_ERROR, TIME_QUANTILE_RELATIVE_ERROR};
