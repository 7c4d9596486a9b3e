//! Swivel pulleys: the cable leaves the frame over a pulley that turns about a swivel axis, so
//! its exit point and direction follow the platform (Pott, "Influence of pulley kinematics on
//! cable-driven parallel robots", *Advances in Robot Kinematics* 2012; the model CASPR calls a
//! rotating pulley attachment).
//!
//! # Geometry
//! A pulley of radius `r` has its swivel axis through the robot's anchor point `A` with unit
//! direction `a` (world frame): the cable comes from the winch along the axis, travelling in
//! `+a`, and meets the pulley at `A`, where the pulley circle touches the axis. The pulley
//! turns about the axis so that its plane holds the platform point `B`: with
//! `v = B − A`, the plane is spanned by `a` and `u = (v − (v·a) a) / ‖v − (v·a) a‖`, and the
//! pulley's centre is `M = A + r u`. In that plane, with coordinates `(x, y)` along `(u, a)`,
//! the circle is `P(θ) = (r − r cos θ, r sin θ)` from `A` (θ = 0), and the cable wraps over
//! `θ ∈ [0, β]`, leaving at `C = P(β)` along the tangent `t(β) = (sin β, cos β)` straight to
//! `B`. With `B − M = d (cos φ, sin φ)`:
//!
//! ```text
//!     L = √(d² − r²)                       (free segment C → B)
//!     β = π − arccos(r / d) − φ   (mod 2π)  (wrap angle: (B − M)·t(β) = L, (B − M) ⟂ t(β) − …)
//!     l = r β + L                          (cable length from A)
//!     e = (C − B) / L = −(sin β u + cos β a)  (unit direction from the platform to the pulley)
//! ```
//!
//! The wrench matrix keeps the form of the fixed-point model, column `[e; (Q M⁰) × e]`, with
//! this `e`: the arc's change of length cancels the exit point's motion, so `−∂l/∂p = e` and
//! `−∂l/∂ω = (Q M⁰) × e` (tested against finite differences of `l`). As `r → 0`, `C → A` and
//! the model is the fixed exit point's.
//!
//! # Validity
//! The model holds while the platform point is off the swivel axis (‖v − (v·a) a‖ > 0: the
//! pulley's plane is defined, and the pulley turns towards the point, so the cable always
//! wraps the right way) and outside the pulley circle (`d > r`). The wrap angle is then any
//! `β ∈ [0, 2π)`: more than half a turn where the point is within `2r` of the axis beyond the
//! pulley (what a pulley's housing allows is the machine's, not the model's). A pose outside
//! the domain is an error ([`crate::ModelError::PulleyDomain`]), which the runner records as
//! `invalid-pose`, never a NaN.

use nalgebra::Vector3;

/// A swivel pulley at a cable's anchor point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulley {
    /// Radius, the robot's length unit (> 0).
    pub radius: f64,
    /// The swivel axis's direction, world frame, the way the cable travels into the pulley
    /// (normalized when the robot is built).
    pub axis: Vector3<f64>,
}

/// Where and how a cable leaves its pulley at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulleyExit {
    /// The exit point `C`, world frame.
    pub exit: Vector3<f64>,
    /// The pulley's centre `M = A + r u` at this pose (its plane turned towards the point).
    pub center: Vector3<f64>,
    /// Unit direction from the platform point to `C`.
    pub direction: Vector3<f64>,
    /// Wrap angle β, radians, in `[0, 2π)`.
    pub wrap: f64,
    /// The free segment's length `L`.
    pub free_length: f64,
    /// The cable's length from the anchor, `r β + L`.
    pub length: f64,
}

/// Why a pose is outside a pulley's validity domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PulleyFault {
    /// The platform point is on the swivel axis: the pulley's plane is undefined.
    OnAxis,
    /// The platform point is inside (or on) the pulley circle.
    InsidePulley,
}

impl Pulley {
    /// The exit of a cable from anchor `anchor` over this pulley to the platform point `point`.
    /// `self.axis` must be a unit vector.
    pub fn exit(
        &self,
        anchor: &Vector3<f64>,
        point: &Vector3<f64>,
    ) -> Result<PulleyExit, PulleyFault> {
        let t = self.tangent(anchor, point)?;
        let (r, a) = (self.radius, self.axis);
        let tau = std::f64::consts::TAU;
        let beta = t.sin.atan2(t.cos).rem_euclid(tau);
        // β a hair below 2π is a tangent leaving straight along +a (β = 0) after rounding.
        let beta = if tau - beta < 1e-12 { 0.0 } else { beta };
        let exit = anchor + r * (1.0 - t.cos) * t.u + r * t.sin * a;
        Ok(PulleyExit {
            exit,
            center: anchor + r * t.u,
            direction: t.direction(a),
            wrap: beta,
            free_length: t.free_length,
            length: r * beta + t.free_length,
        })
    }

    /// The unit direction from the platform point to the exit point and the free segment's
    /// length `L`: [`Pulley::exit`]'s `direction` and `free_length`, bit for bit, without the
    /// wrap angle and the exit point (no arctangent), which is all the wrench matrix needs.
    #[inline]
    pub fn direction(
        &self,
        anchor: &Vector3<f64>,
        point: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, f64), PulleyFault> {
        let t = self.tangent(anchor, point)?;
        Ok((t.direction(self.axis), t.free_length))
    }

    /// The tangent point's coordinates in the pulley's plane: `u`, the wrap angle's sine and
    /// cosine and `L` (see the module's equations).
    #[inline(always)]
    fn tangent(&self, anchor: &Vector3<f64>, point: &Vector3<f64>) -> Result<Tangent, PulleyFault> {
        let r = self.radius;
        let a = self.axis;
        let v = point - anchor;
        let along = v.dot(&a);
        let across = v - along * a;
        let bx2 = across.norm_squared();
        // Off the axis by more than rounding of the coordinates: ‖across‖ > 1e-12 (1 + ‖v‖),
        // compared squared against 2 (1 + ‖v‖²) ≥ (1 + ‖v‖)², so no square root of v is taken.
        if !(bx2 > 2e-24 * (1.0 + v.norm_squared())) {
            return Err(PulleyFault::OnAxis);
        }
        let bx = bx2.sqrt();
        let u = across * (1.0 / bx);
        let (dx, dy) = (bx - r, along);
        let d2 = dx * dx + dy * dy;
        if !(d2 > r * r) {
            return Err(PulleyFault::InsidePulley);
        }
        let free_length = (d2 - r * r).sqrt();
        // β = π − α − φ with cos α = r/d, sin α = L/d, (cos φ, sin φ) = (dx, dy)/d, expanded
        // so that no angle is formed but β itself (one atan2, for the length). Two square roots
        // and two divisions per cable: the wrench matrix's whole cost of a pulley.
        let inv_d2 = 1.0 / d2;
        let cos = (free_length * dy - r * dx) * inv_d2;
        let sin = (free_length * dx + r * dy) * inv_d2;
        Ok(Tangent {
            u,
            sin,
            cos,
            free_length,
        })
    }
}

/// Where the cable leaves a pulley, in the pulley's plane.
struct Tangent {
    /// The in-plane unit vector from the axis towards the platform point.
    u: Vector3<f64>,
    /// sin β.
    sin: f64,
    /// cos β.
    cos: f64,
    /// The free segment's length L.
    free_length: f64,
}

impl Tangent {
    /// `e = −(sin β u + cos β a)`.
    #[inline]
    fn direction(&self, a: Vector3<f64>) -> Vector3<f64> {
        -(self.sin * self.u + self.cos * a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pulley() -> Pulley {
        Pulley {
            radius: 0.1,
            axis: Vector3::new(0.0, 0.0, -1.0),
        }
    }

    /// The tangent condition by brute force: over 2·10⁶ angles θ of the pulley, the one where
    /// the straight line from `P(θ)` to `B` best follows the circle's tangent is β (to the
    /// grid step), and `r θ + |B − P(θ)|` there is the length (to the step's first order).
    #[test]
    fn the_exit_is_where_the_tangent_points_at_the_platform_point() {
        let anchor = Vector3::new(1.0, -2.0, 3.0);
        let p = pulley();
        for point in [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.5, -2.0, 2.0),
            Vector3::new(1.3, -2.1, 2.95),
            Vector3::new(3.0, 1.0, 3.2),
        ] {
            let exit = p.exit(&anchor, &point).unwrap();
            let v = point - anchor;
            let across = v - v.dot(&p.axis) * p.axis;
            let u = across.normalize();
            let steps = 2_000_000;
            let (mut best, mut best_cos) = (0.0, f64::NEG_INFINITY);
            for k in 0..steps {
                let theta = std::f64::consts::TAU * k as f64 / steps as f64;
                let on =
                    anchor + p.radius * (1.0 - theta.cos()) * u + p.radius * theta.sin() * p.axis;
                let tangent = theta.sin() * u + theta.cos() * p.axis;
                let cos = tangent.dot(&(point - on).normalize());
                if cos > best_cos {
                    (best, best_cos) = (theta, cos);
                }
            }
            let step = std::f64::consts::TAU / steps as f64;
            assert!(
                (best - exit.wrap).abs() <= 2.0 * step,
                "{best} vs {}",
                exit.wrap
            );
            let on = anchor + p.radius * (1.0 - best.cos()) * u + p.radius * best.sin() * p.axis;
            let brute = p.radius * best + (point - on).norm();
            assert!(
                (brute - exit.length).abs() < 1e-9,
                "{brute} vs {}",
                exit.length
            );
            // The exit point is on the circle, at distance L from B, along −direction.
            assert!(((exit.exit - anchor - p.radius * u).norm() - p.radius).abs() < 1e-12);
            assert!(((point - exit.exit).norm() - exit.free_length).abs() < 1e-12);
            assert!((exit.exit - point - exit.free_length * exit.direction).norm() < 1e-12);
        }
    }

    #[test]
    fn poses_outside_the_domain_are_refused() {
        let anchor = Vector3::zeros();
        let p = pulley();
        assert_eq!(
            p.exit(&anchor, &Vector3::new(0.0, 0.0, -2.0)),
            Err(PulleyFault::OnAxis)
        );
        assert_eq!(
            p.exit(&anchor, &Vector3::new(0.15, 0.0, -0.02)),
            Err(PulleyFault::InsidePulley)
        );
        // Behind the pulley, against the cable's travel: more than half a turn, still valid.
        let behind = p.exit(&anchor, &Vector3::new(0.05, 0.0, 1.0)).unwrap();
        assert!(behind.wrap > std::f64::consts::PI, "{}", behind.wrap);
        // Level with the anchor, beside it: a quarter turn or so, inside the domain.
        let side = p.exit(&anchor, &Vector3::new(2.0, 0.0, 0.0)).unwrap();
        assert!(side.wrap > 1.0 && side.wrap < 2.0, "{}", side.wrap);
    }
}
