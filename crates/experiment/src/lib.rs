//! Versioned YAML experiment files: schema, validation and expansion into a [`Plan`].
//!
//! An experiment (`version: 1`) declares robots (by file or inline), pose sets (box grids,
//! 2-D slices, explicit lists), method families whose list-valued parameters expand to a
//! cartesian product, the admissibility tolerance and optional published reference values.
//! Every error names the file, the line and column, and what was expected; unknown fields
//! are errors. The YAML crate is used only in [`load`] and [`schema`] so it can be swapped.

mod error;
mod grid;
pub mod hull;
mod plan;
mod pose_set_fields;
mod poses;
mod schema;
mod shard;
mod starter;
pub mod trajectory;

pub use error::ExperimentError;
pub use grid::{axis_values, Convention};
pub use hull::Hull;
pub use plan::{
    load, Plan, PlannedRobot, PoseSet, PoseSetKind, Published, PublishedValue, TrajectoryInfo,
    MAX_FILE_BYTES, MAX_POSES, MAX_STORED_BYTES, MAX_STORED_POSES,
};
pub use poses::Poses;
pub use schema::{json_schema, read_robot, ExperimentFile, RobotFile};
pub use shard::{Shard, ShardError};
pub use starter::{load_robot, starter_experiment};
