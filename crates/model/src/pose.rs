//! Platform poses: position of the reference point P and orientation Q.

use nalgebra::{UnitQuaternion, Vector3};

/// A platform pose: `position` of P in the world frame and orientation `Q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position p of the platform reference point P (world frame).
    pub position: Vector3<f64>,
    /// Orientation Q of the platform frame relative to the world frame.
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// A pose at `position` with the identity orientation (the paper's constant orientation).
    pub fn at(position: Vector3<f64>) -> Self {
        Pose {
            position,
            orientation: UnitQuaternion::identity(),
        }
    }

    /// A pose from roll, pitch and yaw in radians: Q = Rz(yaw) · Ry(pitch) · Rx(roll).
    pub fn from_rpy(position: Vector3<f64>, roll: f64, pitch: f64, yaw: f64) -> Self {
        Pose {
            position,
            orientation: UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        }
    }

    /// Roll, pitch and yaw in radians (inverse of [`Pose::from_rpy`]).
    pub fn rpy(&self) -> (f64, f64, f64) {
        self.orientation.euler_angles()
    }

    /// Whether every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|v| v.is_finite())
            && self.orientation.coords.iter().all(|v| v.is_finite())
    }
}
