//! Geometry and statics of cable-driven parallel robots, with no IO and no clock.
//!
//! A [`Robot`] holds anchor points, platform attachment points, the platform's mass and
//! centre of mass, per-cable tension limits, gravity and an optional external wrench. A
//! [`Pose`] places the platform. [`wrench_matrix`] builds W(p, Q) of Birglen & Gouttefarde,
//! Eqs. (2)–(5), with moments about the platform reference point P, and
//! [`required_wrench`] the wrench the cables must produce, so that `W f = w`.
//!
//! Units are the caller's: the paper works in kilogram-force with gravity `[0, 0, -1]`.

pub mod body;
mod cable;
pub mod catenary;
pub mod convex_distance;
mod dynamics;
mod error;
mod inertia;
pub mod interference;
pub mod physics;
mod pose;
pub mod presets;
pub mod pulley;
mod robot;
mod statics;
pub mod stiffness;

pub use body::{Facet, Obstacle, PlatformBody};
pub use cable::{CableProperties, StiffnessBound, TensionFloor};
pub use dynamics::{dynamic_required_wrench, inertial_wrench, Motion, PoseDynamics};
pub use error::ModelError;
pub use inertia::{Inertia, STANDARD_GRAVITY};
pub use physics::{CablePhysics, PhysicsOutputs};
pub use pose::Pose;
pub use pulley::Pulley;
pub use robot::{Robot, RobotSpec, MAX_MAGNITUDE, MIN_RELATIVE_LOAD};
pub use statics::{
    cable_lengths, required_wrench, wrench_matrix, wrench_matrix_into, wrench_matrix_lanes,
    WrenchMatrix,
};

/// Re-exported so that downstream crates name the same vector types.
pub use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3, Vector6};
