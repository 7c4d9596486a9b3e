//! Column names of `poses.parquet`: one row per pose × method (the crate documentation
//! has the table of columns).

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

use crate::columns::{column, ColumnSpec, ColumnType};
use ColumnType::{Boolean, Float64, Text, UInt32, UInt64};

/// The columns that name a pose, first in the file.
pub const POSE_COLUMNS: [ColumnSpec; 9] = [
    column(POSE_ID, UInt32, false, ""),
    column(ROBOT, Text, false, ""),
    column(POSE_SET, Text, false, ""),
    column("x", Float64, false, "length"),
    column("y", Float64, false, "length"),
    column("z", Float64, false, "length"),
    column("roll", Float64, false, "rad"),
    column("pitch", Float64, false, "rad"),
    column("yaw", Float64, false, "rad"),
];

/// The columns of a method's answer, after the coordinates (and the motion, in runs with a
/// trajectory).
pub const ANSWER_COLUMNS: [ColumnSpec; 6] = [
    column(METHOD, Text, false, ""),
    column(STATUS, Text, false, ""),
    column(ADMISSIBLE, Boolean, false, ""),
    column(MU, Float64, true, "force"),
    column(RESIDUAL, Float64, true, "force"),
    column(ITERATIONS, UInt32, false, ""),
];

/// The per-solve time, after the answer (absent with `timing: summary-only`).
pub const TIME_COLUMN: ColumnSpec = column(TIME_NS, UInt64, false, "ns");

/// What a run's `poses.parquet` holds besides the fixed columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Layout {
    /// Cables of the widest robot: `tension_1` … `tension_width` (nullable Float64).
    pub width: usize,
    /// Whether the run has a trajectory pose set: the [`MOTION`] columns (nullable Float64).
    pub motion: bool,
    /// Whether the `tension_*` columns are kept.
    pub tensions: bool,
    /// Whether [`TIME_COLUMN`] is kept.
    pub timing: bool,
    /// The families' per-pose outputs (nullable Float64), last.
    pub outputs: Vec<String>,
}

impl Layout {
    /// Every column of a file with this layout, in file order: name, type, nullable.
    pub fn columns(&self) -> Vec<(String, ColumnType, bool)> {
        let spec = |c: &ColumnSpec| (c.name.to_string(), c.kind, c.nullable);
        let mut columns: Vec<_> = POSE_COLUMNS.iter().map(spec).collect();
        if self.motion {
            columns.extend(MOTION.iter().map(|m| (m.to_string(), Float64, true)));
        }
        columns.extend(ANSWER_COLUMNS.iter().map(spec));
        if self.timing {
            columns.push(spec(&TIME_COLUMN));
        }
        if self.tensions {
            columns.extend((1..=self.width).map(|c| (tension(c), Float64, true)));
        }
        columns.extend(self.outputs.iter().map(|o| (o.clone(), Float64, true)));
        columns
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pose columns are the coordinates the rest of the crate names.
    #[test]
    fn the_pose_columns_hold_the_coordinates_in_order() {
        let names: Vec<&str> = POSE_COLUMNS[3..].iter().map(|c| c.name).collect();
        assert_eq!(names, COORDINATES);
    }
}
