//! Column names of [`PROFILE_FILE`](crate::PROFILE_FILE), the workspace profile by height.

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
