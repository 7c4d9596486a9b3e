//! The typed error of the model crate.

use thiserror::Error;

/// What can be wrong with a robot description or a pose.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// Anchors, attachments and tension limits must all have one entry per cable.
    #[error("{what} has {got} entries but the robot has {expected} cables")]
    LengthMismatch {
        /// Which list is of the wrong length.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The number of cables (length of `anchors`).
        expected: usize,
    },
    /// A robot needs at least one cable.
    #[error("the robot has no cables")]
    NoCables,
    /// A coordinate, limit, mass or wrench component is NaN or infinite.
    #[error("{what} is not a finite number ({value})")]
    NotFinite {
        /// The offending quantity, e.g. `anchors[3].z`.
        what: String,
        /// Its value.
        value: f64,
    },
    /// `f_min > f_max` for a cable.
    #[error("cable {cable}: minimum tension {min} exceeds maximum tension {max}")]
    InvertedLimits {
        /// Cable index, 1-based as in the paper.
        cable: usize,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// The mass must be non-negative.
    #[error("platform mass {0} is negative")]
    NegativeMass(f64),
    /// A cable has (numerically) zero length at this pose: its direction is undefined.
    #[error("cable {cable} has zero length at this pose (attachment point on its anchor)")]
    DegenerateCable {
        /// Cable index, 1-based.
        cable: usize,
    },
    /// A pose coordinate is not finite.
    #[error("pose {what} is not finite")]
    NonFinitePose {
        /// `position` or `orientation`.
        what: &'static str,
    },
}
