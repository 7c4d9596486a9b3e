//! Column names of [`HISTOGRAM_FILE`](crate::HISTOGRAM_FILE), the histograms of μ and of the
//! per-pose outputs.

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
