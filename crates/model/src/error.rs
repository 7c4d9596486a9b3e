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
    /// A finite value beyond [`crate::robot::MAX_MAGNITUDE`].
    #[error("{what} = {value:e} is out of range: physical inputs must have magnitude at most 1e9 (choose units that make them so)")]
    OutOfRange {
        /// The offending quantity.
        what: String,
        /// Its value.
        value: f64,
    },
    /// The load is so small against the tension limits that tolerances would decide results.
    #[error("the load (weight plus external wrench, {load:e}) is below 1e-6 of the tension limits ({tensions:e}): solver tolerances, not the robot, would decide the results; use units where the load is larger, or a massless platform (mass 0)")]
    NegligibleLoad {
        /// `mass · |g| + |F_ext| + |M_ext|`.
        load: f64,
        /// The largest tension limit in magnitude.
        tensions: f64,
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
    /// A pose is outside a swivel pulley's validity domain (see `pulley.rs`).
    #[error("cable {cable}: {reason} (outside the pulley model's domain at this pose)")]
    PulleyDomain {
        /// Cable index, 1-based.
        cable: usize,
        /// Which condition fails.
        reason: String,
    },
    /// A pulley's radius or axis cannot describe a pulley.
    #[error("the pulley of cable {cable}: {reason}")]
    BadPulley {
        /// Cable index, 1-based.
        cable: usize,
        /// Why.
        reason: String,
    },
    /// A cable property or bound that no cable has.
    #[error("{what}: {reason}")]
    BadCable {
        /// Which value, e.g. `cables.density of cable 3`.
        what: String,
        /// Why.
        reason: String,
    },
    /// Cable physics over swivel pulleys, which its equations do not model.
    #[error(
        "cable properties (sag, stiffness) take fixed exit points; cable {0} leaves over a pulley"
    )]
    CablesOverPulleys(usize),
    /// The platform body cannot be a convex solid.
    #[error("platform_body: {0}")]
    BadBody(String),
    /// An attachment point is not on the platform body's surface.
    #[error("attachment {cable} lies {side} the platform body by {distance:.3e}: attachment points must be on its surface (among its vertices or on its faces)")]
    AttachmentOffBody {
        /// Cable index, 1-based.
        cable: usize,
        /// `inside` or `outside`.
        side: &'static str,
        /// How far from the surface (a lower bound outside).
        distance: f64,
    },
    /// An environment box that is not one.
    #[error("obstacles[{obstacle}]: {reason}")]
    BadObstacle {
        /// Obstacle index, 1-based.
        obstacle: usize,
        /// Why.
        reason: String,
    },
    /// The inertia data are not those of a rigid body.
    #[error("inertia: {0}")]
    BadInertia(String),
    /// A pose coordinate is not finite.
    #[error("pose {what} is not finite")]
    NonFinitePose {
        /// `position` or `orientation`.
        what: &'static str,
    },
}
