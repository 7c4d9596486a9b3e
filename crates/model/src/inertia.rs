//! The platform's inertia, part of a robot's description (its use, the Newton–Euler wrench of
//! a motion, is in `dynamics`). A leaf module: the robot holds it and `dynamics` reads it,
//! neither importing the other through it.

use crate::ModelError;
use nalgebra::Matrix3;

/// The standard acceleration of gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The platform's inertia, for the dynamic wrench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Inertia tensor about the centre of mass, platform frame (mass × length²).
    pub tensor: Matrix3<f64>,
    /// The physical acceleration of gravity in length/s² (see the module documentation).
    pub gravity_acceleration: f64,
}

impl Inertia {
    /// Checks the tensor is a physical one: finite, symmetric (to 1e-9 of its largest entry),
    /// positive semi-definite, and its principal moments satisfy the triangle inequality
    /// `I₁ + I₂ ≥ I₃` (to the same tolerance); and `gravity_acceleration` positive.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |reason: String| Err(ModelError::BadInertia(reason));
        if !self.tensor.iter().all(|v| v.is_finite()) {
            return bad("the inertia tensor has a non-finite entry".into());
        }
        let scale = self.tensor.amax();
        let tol = 1e-9 * scale;
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if (self.tensor[(i, j)] - self.tensor[(j, i)]).abs() > tol {
                return bad(format!(
                    "the inertia tensor is not symmetric: entry ({}, {}) is {} but ({}, {}) is {}",
                    i + 1,
                    j + 1,
                    self.tensor[(i, j)],
                    j + 1,
                    i + 1,
                    self.tensor[(j, i)]
                ));
            }
        }
        let mut moments: Vec<f64> = self
            .tensor
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect();
        moments.sort_by(f64::total_cmp);
        if moments[0] < -tol {
            return bad(format!(
                "the inertia tensor is not positive semi-definite (principal moment {:e})",
                moments[0]
            ));
        }
        if moments[0] + moments[1] < moments[2] - tol {
            return bad(format!(
                "principal moments {:e}, {:e}, {:e} violate I1 + I2 >= I3: no rigid body has them",
                moments[0], moments[1], moments[2]
            ));
        }
        if !(self.gravity_acceleration.is_finite() && self.gravity_acceleration > 0.0) {
            return bad(format!(
                "gravity_acceleration must be a positive number, not {}",
                self.gravity_acceleration
            ));
        }
        Ok(())
    }
}
