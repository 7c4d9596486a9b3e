//! The platform's motion along a trajectory and the Newton–Euler wrench it requires.
//!
//! With the platform's inertia given, the cables must produce at P (world frame, moments about
//! P) what holds gravity and the external wrench *and* accelerates the platform:
//!
//! ```text
//!     a_C = a_P + α × c + ω × (ω × c)                     (c = Q c⁰, the centre of mass from P)
//!     w   = w_static + s · [ m a_C ;  I α + ω × (I ω) + c × m a_C ] ,   I = Q I⁰ Qᵀ
//! ```
//!
//! (Σ F = m a_C; Σ M_P = Ḣ_C + c × m a_C for moments about the accelerating point P.) Motion
//! is in the robot's length unit per second (squared) and radians per second (squared); `s =
//! ‖g‖ / g₀` turns mass × acceleration into the robot's force unit, with `g` the robot's
//! `gravity` (weight per unit mass) and `g₀` the physical acceleration of gravity
//! ([`crate::Inertia::gravity_acceleration`], 9.80665 by default): accelerating at `g₀` weighs what
//! gravity does. In kilogram-force (`g = [0, 0, −1]`), s = 1/9.80665.

use crate::{required_wrench, Pose, Robot};
use nalgebra::{Vector3, Vector6};

/// The motion of the platform at one sample of a trajectory, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Time, seconds.
    pub t: f64,
    /// Velocity of P.
    pub velocity: Vector3<f64>,
    /// Angular velocity ω.
    pub angular_velocity: Vector3<f64>,
    /// Acceleration of P.
    pub acceleration: Vector3<f64>,
    /// Angular acceleration α.
    pub angular_acceleration: Vector3<f64>,
}

/// The inertial part of the required wrench, `s · [m a_C ; I α + ω × (I ω) + c × m a_C]`
/// (module documentation), zero without inertia data.
pub fn inertial_wrench(robot: &Robot, pose: &Pose, motion: &Motion) -> Vector6<f64> {
    let spec = robot.spec();
    let Some(inertia) = &spec.inertia else {
        return Vector6::zeros();
    };
    let scale = spec.gravity.norm() / inertia.gravity_acceleration;
    let rotation = pose.orientation.to_rotation_matrix();
    let c = rotation * spec.center_of_mass;
    let (omega, alpha) = (motion.angular_velocity, motion.angular_acceleration);
    let a_c = motion.acceleration + alpha.cross(&c) + omega.cross(&omega.cross(&c));
    let world_inertia = rotation.matrix() * inertia.tensor * rotation.matrix().transpose();
    let force = a_c * spec.mass;
    let moment = world_inertia * alpha + omega.cross(&(world_inertia * omega)) + c.cross(&force);
    let mut w = Vector6::zeros();
    w.fixed_rows_mut::<3>(0).copy_from(&(force * scale));
    w.fixed_rows_mut::<3>(3).copy_from(&(moment * scale));
    w
}

/// The wrench the cables must produce at P during `motion`: [`required_wrench`] plus
/// [`inertial_wrench`].
pub fn dynamic_required_wrench(robot: &Robot, pose: &Pose, motion: &Motion) -> Vector6<f64> {
    required_wrench(robot, pose) + inertial_wrench(robot, pose, motion)
}

/// The platform's dynamics at one pose as an affine map of its acceleration: the inertial
/// wrench is `M(x) [a; α] + C(x, ω)` with the spatial inertia about P (scaled by `s`)
///
/// ```text
///     M = s · [ m 1₃      −m [c]×
///               m [c]×     I − m [c]×[c]× ] ,   C = s · [ m ω×(ω×c) ;  ω×(I ω) + m c×(ω×(ω×c)) ]
/// ```
///
/// (the module's equations, expanded with `α × c = −[c]× α`). The velocity of P does not enter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseDynamics {
    mass_matrix: nalgebra::Matrix6<f64>,
    com: Vector3<f64>,
    world_inertia: nalgebra::Matrix3<f64>,
    mass: f64,
    scale: f64,
}

impl PoseDynamics {
    /// The dynamics of `robot`'s platform at `pose`; `None` when the robot has no inertia data.
    pub fn at(robot: &Robot, pose: &Pose) -> Option<PoseDynamics> {
        let spec = robot.spec();
        let inertia = spec.inertia.as_ref()?;
        let scale = spec.gravity.norm() / inertia.gravity_acceleration;
        let rotation = pose.orientation.to_rotation_matrix();
        let com = rotation * spec.center_of_mass;
        let world_inertia = rotation.matrix() * inertia.tensor * rotation.matrix().transpose();
        let m = spec.mass;
        let cross = com.cross_matrix();
        let mut mass_matrix = nalgebra::Matrix6::zeros();
        mass_matrix
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(nalgebra::Matrix3::identity() * m));
        mass_matrix
            .fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-cross * m));
        mass_matrix
            .fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(cross * m));
        mass_matrix
            .fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(world_inertia - cross * cross * m));
        Some(PoseDynamics {
            mass_matrix: mass_matrix * scale,
            com,
            world_inertia,
            mass: m,
            scale,
        })
    }

    /// `M(x)`, in the robot's force unit per (length/s², rad/s²).
    pub fn mass_matrix(&self) -> &nalgebra::Matrix6<f64> {
        &self.mass_matrix
    }

    /// `C(x, ω)`: the wrench of rotating at `omega` without accelerating.
    pub fn velocity_wrench(&self, omega: &Vector3<f64>) -> Vector6<f64> {
        let centripetal = omega.cross(&omega.cross(&self.com)) * self.mass;
        let moment = omega.cross(&(self.world_inertia * omega)) + self.com.cross(&centripetal);
        let mut w = Vector6::zeros();
        w.fixed_rows_mut::<3>(0)
            .copy_from(&(centripetal * self.scale));
        w.fixed_rows_mut::<3>(3).copy_from(&(moment * self.scale));
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::scaled_cogiro;
    use crate::{Inertia, RobotSpec, STANDARD_GRAVITY};
    use nalgebra::Matrix3;
    use nalgebra::UnitQuaternion;

    fn with_inertia(tensor: Matrix3<f64>, com: Vector3<f64>) -> Robot {
        let mut spec: RobotSpec = scaled_cogiro().spec().clone();
        spec.center_of_mass = com;
        spec.inertia = Some(Inertia {
            tensor,
            gravity_acceleration: STANDARD_GRAVITY,
        });
        Robot::new(spec).unwrap()
    }

    #[test]
    fn a_vertical_acceleration_adds_weight_as_gravity_does() {
        // Hand-derived: accelerating upwards at a_z is gravity larger by a_z / g₀ (kgf units):
        // the force is m (1 + a_z/g₀) kgf up, the moment that weight's about P.
        let com = Vector3::new(0.1, -0.05, 0.2);
        let robot = with_inertia(Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)), com);
        let pose = Pose::from_rpy(Vector3::new(0.5, 0.2, 1.0), 0.1, -0.2, 0.3);
        let a_z = 3.0;
        let motion = Motion {
            acceleration: Vector3::new(0.0, 0.0, a_z),
            ..Motion::default()
        };
        let w = dynamic_required_wrench(&robot, &pose, &motion);
        let factor = 1.0 + a_z / STANDARD_GRAVITY;
        let c = pose.orientation * com;
        let force = Vector3::new(0.0, 0.0, 40.0 * factor);
        let moment = c.cross(&force);
        for k in 0..3 {
            assert!((w[k] - force[k]).abs() < 1e-12, "{w}");
            assert!((w[3 + k] - moment[k]).abs() < 1e-12, "{w}");
        }
    }

    #[test]
    fn a_rotation_about_a_principal_axis_needs_only_its_moment() {
        // Centre of mass at P, identity orientation, ω and α along the principal axis z:
        // ω × Iω = 0, so the inertial wrench is [0; I_zz α] (scaled), whatever ω.
        let robot = with_inertia(
            Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)),
            Vector3::zeros(),
        );
        let pose = Pose::at(Vector3::new(0.0, 0.0, 1.0));
        let motion = Motion {
            angular_velocity: Vector3::new(0.0, 0.0, 5.0),
            angular_acceleration: Vector3::new(0.0, 0.0, 2.0),
            ..Motion::default()
        };
        let w = inertial_wrench(&robot, &pose, &motion);
        let expected = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 4.0 * 2.0 / STANDARD_GRAVITY);
        assert!((w - expected).norm() < 1e-14, "{w}");
        // About a non-principal axis the gyroscopic term appears: ω × Iω ≠ 0.
        let motion = Motion {
            angular_velocity: Vector3::new(1.0, 0.0, 1.0),
            ..Motion::default()
        };
        let w = inertial_wrench(&robot, &pose, &motion);
        // I ω = (2, 0, 4); ω × I ω = (0·4 − 1·0, 1·2 − 1·4, 1·0 − 0·2) = (0, −2, 0).
        assert!((w[4] - (-2.0 / STANDARD_GRAVITY)).abs() < 1e-14, "{w}");
    }

    #[test]
    fn it_is_the_rate_of_change_of_momentum_by_finite_differences() {
        // An independent computation: linear momentum m v_C and angular momentum about the
        // fixed world origin H_O = I ω + r_C × m v_C along an analytic motion, differentiated
        // by central differences (h = 1e-5 s, error O(h²) ≈ 1e-9 relative); the moment about P
        // is then Ḣ_O − p × F. Tolerance 1e-6 of the wrench's size.
        let com = Vector3::new(0.15, -0.1, 0.25);
        let tensor = Matrix3::new(2.0, 0.3, -0.2, 0.3, 3.0, 0.1, -0.2, 0.1, 4.0);
        let robot = with_inertia(tensor, com);
        let spec = robot.spec();
        // p(t), and Q(t) = exp(t ω₀ × ...) composed: Q(t) = Rz(0.7 t²) · Rx(0.4 t).
        let position = |t: f64| Vector3::new(0.3 * t * t, (1.5 * t).sin(), 1.0 + 0.2 * t.powi(3));
        let orientation = |t: f64| {
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7 * t * t)
                * UnitQuaternion::from_euler_angles(0.4 * t, 0.0, 0.0)
        };
        let t = 0.8;
        let h = 1e-5;
        let diff = |f: &dyn Fn(f64) -> Vector3<f64>| (f(t + h) - f(t - h)) / (2.0 * h);
        let diff2 = |f: &dyn Fn(f64) -> Vector3<f64>| (f(t + h) - 2.0 * f(t) + f(t - h)) / (h * h);
        // ω from Q̇ Qᵀ (skew part), α by differentiating ω.
        let omega_at = |t: f64| {
            let dq = (orientation(t + h).to_rotation_matrix().matrix()
                - orientation(t - h).to_rotation_matrix().matrix())
                / (2.0 * h);
            let s = dq * orientation(t).to_rotation_matrix().matrix().transpose();
            Vector3::new(
                s[(2, 1)] - s[(1, 2)],
                s[(0, 2)] - s[(2, 0)],
                s[(1, 0)] - s[(0, 1)],
            ) * 0.5
        };
        let motion = Motion {
            t,
            velocity: diff(&position),
            angular_velocity: omega_at(t),
            acceleration: diff2(&position),
            angular_acceleration: (omega_at(t + 1e-4) - omega_at(t - 1e-4)) / 2e-4,
        };
        let pose = Pose {
            position: position(t),
            orientation: orientation(t),
        };
        let w = inertial_wrench(&robot, &pose, &motion);
        let scale = spec.gravity.norm() / STANDARD_GRAVITY;
        let m = spec.mass;
        let r_c = |t: f64| position(t) + orientation(t) * com;
        let momentum = |t: f64| {
            let v_c = (r_c(t + h) - r_c(t - h)) / (2.0 * h);
            v_c * m
        };
        let angular = |t: f64| {
            let rot = orientation(t).to_rotation_matrix();
            let world = rot.matrix() * tensor * rot.matrix().transpose();
            world * omega_at(t) + r_c(t).cross(&momentum(t))
        };
        let big = 1e-3;
        let force = (momentum(t + big) - momentum(t - big)) / (2.0 * big) * scale;
        let moment_o = (angular(t + big) - angular(t - big)) / (2.0 * big) * scale;
        let moment_p = moment_o - position(t).cross(&force);
        let size = w.norm();
        for k in 0..3 {
            assert!(
                (w[k] - force[k]).abs() < 1e-6 * size,
                "force {k}: {} vs {}",
                w[k],
                force[k]
            );
            assert!(
                (w[3 + k] - moment_p[k]).abs() < 1e-6 * size,
                "moment {k}: {} vs {}",
                w[3 + k],
                moment_p[k]
            );
        }
    }

    #[test]
    fn the_affine_form_equals_the_newton_euler_wrench() {
        // M a + C(ω) against `inertial_wrench` (the equations written term by term) on random
        // motions and orientations; tolerance 1e-12 of the wrench's size.
        let tensor = Matrix3::new(2.0, 0.3, -0.2, 0.3, 3.0, 0.1, -0.2, 0.1, 4.0);
        let robot = with_inertia(tensor, Vector3::new(0.15, -0.1, 0.25));
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..50 {
            let pose = Pose::from_rpy(Vector3::new(next(), next(), next()), next(), next(), next());
            let motion = Motion {
                t: 0.0,
                velocity: Vector3::new(next(), next(), next()),
                angular_velocity: Vector3::new(next(), next(), next()),
                acceleration: Vector3::new(next(), next(), next()),
                angular_acceleration: Vector3::new(next(), next(), next()),
            };
            let d = PoseDynamics::at(&robot, &pose).unwrap();
            let mut a = Vector6::zeros();
            a.fixed_rows_mut::<3>(0).copy_from(&motion.acceleration);
            a.fixed_rows_mut::<3>(3)
                .copy_from(&motion.angular_acceleration);
            let affine = d.mass_matrix() * a + d.velocity_wrench(&motion.angular_velocity);
            let direct = inertial_wrench(&robot, &pose, &motion);
            assert!(
                (affine - direct).norm() <= 1e-12 * direct.norm().max(1.0),
                "{affine} vs {direct}"
            );
        }
        assert!(PoseDynamics::at(&scaled_cogiro(), &Pose::at(Vector3::zeros())).is_none());
    }
}
