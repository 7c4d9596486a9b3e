//! Trajectories sampled at a fixed rate: poses with their velocities and accelerations.
//!
//! Positions through timed waypoints follow one of three laws:
//! - `linear`: straight segments at constant velocity (the acceleration is zero inside a
//!   segment; the velocity jumps at a waypoint, an impulse that is not sampled);
//! - `quintic`: rest-to-rest per segment, `p = p_k + Δp · s(τ)` with `s = 10τ³ − 15τ⁴ + 6τ⁵`,
//!   `τ = (t − t_k)/T`: zero velocity and acceleration at every waypoint;
//! - `cubic-spline`: the clamped cubic spline through the waypoints (zero velocity at the ends),
//!   continuous in acceleration, not stopping at inner waypoints.
//!
//! Orientations interpolate by slerp per segment, `Q(t) = exp(s θ u) Q_k` with `θ u` the
//! rotation from `Q_k` to `Q_{k+1}` (shortest way, world frame), so `ω = θ ṡ u` and `α = θ s̈ u`,
//! with `s = τ` for `linear` and the quintic law otherwise (rest at every waypoint).
//!
//! The parametric paths: `circle` and `helix` at constant angular speed `2π / period` from
//! their start angle (a steady motion: the velocity at t = 0 is not zero), and `line`, two
//! waypoints. Samples are at `t_0 + j / rate` up to the last time (inclusive when it falls on
//! the grid, to 1e-9 of a sample).

use cablebench_model::{Motion, Pose, UnitQuaternion, Vector3};

/// How positions move between waypoints (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Constant velocity per segment.
    Linear,
    /// Rest-to-rest quintic per segment.
    Quintic,
    /// Clamped cubic spline through all waypoints.
    CubicSpline,
}

/// One timed waypoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// Time, seconds, strictly increasing along the list.
    pub t: f64,
    /// Position of P.
    pub position: Vector3<f64>,
    /// Orientation.
    pub orientation: UnitQuaternion<f64>,
}

/// A sampled trajectory: poses and their motions, one per sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sampled {
    /// The poses.
    pub poses: Vec<Pose>,
    /// Their motions (time, velocities, accelerations).
    pub motions: Vec<Motion>,
}

/// The number of samples of `[t0, t1]` at `rate` per second.
pub(crate) fn sample_count(t0: f64, t1: f64, rate: f64) -> u64 {
    let span = ((t1 - t0) * rate + 1e-9).floor();
    if span.is_finite() && span >= 0.0 {
        span as u64 + 1
    } else {
        0
    }
}

/// The quintic rest-to-rest law `s(τ)` with its first and second derivatives in τ.
fn quintic(tau: f64) -> (f64, f64, f64) {
    let (t2, t3) = (tau * tau, tau * tau * tau);
    (
        10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * tau - 180.0 * t2 + 120.0 * t3,
    )
}

/// The clamped cubic spline through `(t_k, y_k)` (zero slope at both ends): the slopes at the
/// knots, from the tridiagonal system of C² continuity (Thomas algorithm).
fn clamped_slopes(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut slopes = vec![0.0; n];
    if n < 3 {
        return slopes;
    }
    // Unknowns m_1..m_{n-2} (m_0 = m_{n-1} = 0): for inner knot k,
    // m_{k-1}/h_{k-1} + 2 m_k (1/h_{k-1} + 1/h_k) + m_{k+1}/h_k
    //   = 3 (Δ_{k-1}/h_{k-1}² + Δ_k/h_k²), Δ_k = y_{k+1} − y_k.
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1)
        .map(|k| (y[k + 1] - y[k]) / (h[k] * h[k]))
        .collect();
    let m = n - 2;
    let (mut diag, mut rhs) = (vec![0.0; m], vec![0.0; m]);
    let mut upper = vec![0.0; m];
    for i in 0..m {
        let k = i + 1;
        diag[i] = 2.0 * (1.0 / h[k - 1] + 1.0 / h[k]);
        upper[i] = 1.0 / h[k];
        rhs[i] = 3.0 * (d[k - 1] + d[k]);
    }
    // Forward sweep: the sub-diagonal of row i is 1/h_i (= upper of row i − 1).
    for i in 1..m {
        let factor = (1.0 / h[i]) / diag[i - 1];
        diag[i] -= factor * upper[i - 1];
        rhs[i] -= factor * rhs[i - 1];
    }
    for i in (0..m).rev() {
        let next = if i + 1 < m { slopes[i + 2] } else { 0.0 };
        slopes[i + 1] = (rhs[i] - upper[i] * next) / diag[i];
    }
    slopes
}

/// Samples the trajectory through `waypoints` (at least two, times strictly increasing: the
/// caller checks) at `rate` samples per second.
pub(crate) fn sample_waypoints(
    waypoints: &[Waypoint],
    interpolation: Interpolation,
    rate: f64,
) -> Sampled {
    let (t0, t1) = (waypoints[0].t, waypoints[waypoints.len() - 1].t);
    let count = sample_count(t0, t1, rate) as usize;
    let times: Vec<f64> = waypoints.iter().map(|w| w.t).collect();
    let slopes: Vec<Vec<f64>> = (0..3)
        .map(|axis| {
            let y: Vec<f64> = waypoints.iter().map(|w| w.position[axis]).collect();
            clamped_slopes(&times, &y)
        })
        .collect();
    let mut out = Sampled {
        poses: Vec::with_capacity(count),
        motions: Vec::with_capacity(count),
    };
    let mut segment = 0;
    for j in 0..count {
        let t = (t0 + j as f64 / rate).min(t1);
        while segment + 2 < waypoints.len() && t > waypoints[segment + 1].t {
            segment += 1;
        }
        let (a, b) = (&waypoints[segment], &waypoints[segment + 1]);
        let span = b.t - a.t;
        let tau = ((t - a.t) / span).clamp(0.0, 1.0);
        let delta = b.position - a.position;
        let (position, velocity, acceleration) = match interpolation {
            Interpolation::Linear => (a.position + delta * tau, delta / span, Vector3::zeros()),
            Interpolation::Quintic => {
                let (s, ds, dds) = quintic(tau);
                (
                    a.position + delta * s,
                    delta * (ds / span),
                    delta * (dds / (span * span)),
                )
            }
            Interpolation::CubicSpline => hermite(
                a,
                b,
                [0, 1, 2].map(|k| (slopes[k][segment], slopes[k][segment + 1])),
                tau,
            ),
        };
        let (s, ds, dds) = match interpolation {
            Interpolation::Linear => (tau, 1.0 / span, 0.0),
            _ => {
                let (s, ds, dds) = quintic(tau);
                (s, ds / span, dds / (span * span))
            }
        };
        let relative = b.orientation * a.orientation.inverse();
        let (axis, angle) = relative
            .axis_angle()
            .map_or((Vector3::zeros(), 0.0), |(u, theta)| {
                (u.into_inner(), theta)
            });
        let orientation = UnitQuaternion::from_scaled_axis(axis * (angle * s)) * a.orientation;
        out.poses.push(Pose {
            position,
            orientation,
        });
        out.motions.push(Motion {
            t,
            velocity,
            angular_velocity: axis * (angle * ds),
            acceleration,
            angular_acceleration: axis * (angle * dds),
        });
    }
    out
}

/// The cubic Hermite segment from waypoint `a` to `b` with the spline's knot slopes (per axis,
/// at `a` and at `b`, per second) at `tau ∈ [0, 1]`: position, velocity and acceleration.
fn hermite(
    a: &Waypoint,
    b: &Waypoint,
    slopes: [(f64, f64); 3],
    tau: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let span = b.t - a.t;
    let mut p = Vector3::zeros();
    let mut v = Vector3::zeros();
    let mut acc = Vector3::zeros();
    let (t2, t3) = (tau * tau, tau * tau * tau);
    for axis in 0..3 {
        let (y0, y1) = (a.position[axis], b.position[axis]);
        let (m0, m1) = (slopes[axis].0 * span, slopes[axis].1 * span);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + tau;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        p[axis] = h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
        let d00 = 6.0 * t2 - 6.0 * tau;
        let d10 = 3.0 * t2 - 4.0 * tau + 1.0;
        let d01 = -6.0 * t2 + 6.0 * tau;
        let d11 = 3.0 * t2 - 2.0 * tau;
        v[axis] = (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / span;
        let e00 = 12.0 * tau - 6.0;
        let e10 = 6.0 * tau - 4.0;
        let e01 = -12.0 * tau + 6.0;
        let e11 = 6.0 * tau - 2.0;
        acc[axis] = (e00 * y0 + e10 * m0 + e01 * y1 + e11 * m1) / (span * span);
    }
    (p, v, acc)
}

/// The plane of a circle: its two in-plane axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// x then y.
    Xy,
    /// x then z.
    Xz,
    /// y then z.
    Yz,
}

impl Plane {
    fn axes(self) -> (Vector3<f64>, Vector3<f64>) {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        match self {
            Plane::Xy => (x, y),
            Plane::Xz => (x, z),
            Plane::Yz => (y, z),
        }
    }
}

/// A circle (or, with `rise_per_turn ≠ 0`, a helix along the plane's normal
/// `u × v`) of `radius` about `center` in `plane`, one turn per `period` seconds from
/// `start_angle` (radians, from the plane's first axis), for `turns` turns, at a fixed
/// orientation, sampled at `rate`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_circle(
    center: Vector3<f64>,
    radius: f64,
    plane: Plane,
    period: f64,
    turns: f64,
    start_angle: f64,
    rise_per_turn: f64,
    orientation: UnitQuaternion<f64>,
    rate: f64,
) -> Sampled {
    let (u, v) = plane.axes();
    let normal = u.cross(&v);
    let speed = 2.0 * std::f64::consts::PI / period;
    let duration = turns * period;
    let count = sample_count(0.0, duration, rate) as usize;
    let mut out = Sampled {
        poses: Vec::with_capacity(count),
        motions: Vec::with_capacity(count),
    };
    for j in 0..count {
        let t = (j as f64 / rate).min(duration);
        let phi = start_angle + speed * t;
        let (c, s) = (phi.cos(), phi.sin());
        let radial = u * c + v * s;
        let tangent = v * c - u * s;
        out.poses.push(Pose {
            position: center + radial * radius + normal * (rise_per_turn * t / period),
            orientation,
        });
        out.motions.push(Motion {
            t,
            velocity: tangent * (radius * speed) + normal * (rise_per_turn / period),
            angular_velocity: Vector3::zeros(),
            acceleration: -radial * (radius * speed * speed),
            angular_acceleration: Vector3::zeros(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn waypoint(t: f64, p: [f64; 3], yaw_deg: f64) -> Waypoint {
        Waypoint {
            t,
            position: Vector3::new(p[0], p[1], p[2]),
            orientation: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_deg.to_radians()),
        }
    }

    /// Central differences of the sampled positions (and rotation angles) against the sampled
    /// velocities and accelerations, at a fine rate: an independent check of every law's
    /// derivatives. Tolerance: the differences' error, O(h²) × the third derivative, here below
    /// 1e-4 of the motion's size at h = 1e-4 s.
    fn check_derivatives(sampled: &Sampled, rate: f64, skip_knots: &[f64]) {
        let h = 1.0 / rate;
        let n = sampled.poses.len();
        let mut checked = 0;
        for j in 1..n - 1 {
            let t = sampled.motions[j].t;
            if skip_knots.iter().any(|k| (t - k).abs() < 2.5 * h) {
                continue;
            }
            let (p0, p1, p2) = (
                sampled.poses[j - 1].position,
                sampled.poses[j].position,
                sampled.poses[j + 1].position,
            );
            let v = (p2 - p0) / (2.0 * h);
            let a = (p2 - 2.0 * p1 + p0) / (h * h);
            let m = &sampled.motions[j];
            assert!(
                (v - m.velocity).norm() < 1e-4 * (1.0 + m.velocity.norm()),
                "v at {t}"
            );
            assert!(
                (a - m.acceleration).norm() < 1e-3 * (1.0 + m.acceleration.norm()),
                "a at {t}: {a} vs {}",
                m.acceleration
            );
            // ω from the rotation between neighbours: Q_{j+1} Q_{j-1}⁻¹ = exp(2h ω).
            let q0 = sampled.poses[j - 1].orientation;
            let q2 = sampled.poses[j + 1].orientation;
            let w = (q2 * q0.inverse()).scaled_axis() / (2.0 * h);
            assert!(
                (w - m.angular_velocity).norm() < 1e-4 * (1.0 + w.norm()),
                "ω at {t}"
            );
            checked += 1;
        }
        assert!(checked > n / 2, "{checked} of {n} checked");
    }

    #[test]
    fn every_law_has_the_derivatives_of_its_positions() {
        let points = [
            waypoint(0.0, [-1.0, 0.0, 1.0], 0.0),
            waypoint(1.5, [0.5, 0.4, 1.5], 30.0),
            waypoint(2.5, [1.0, -0.3, 0.8], -10.0),
        ];
        let rate = 1e4;
        for law in [
            Interpolation::Quintic,
            Interpolation::CubicSpline,
            Interpolation::Linear,
        ] {
            let s = sample_waypoints(&points, law, rate);
            assert_eq!(s.poses.len(), 25_001);
            // Linear and the slerp law jump in derivative at the inner knot: not compared there.
            check_derivatives(&s, rate, &[1.5]);
            // Waypoints are passed through exactly.
            for w in &points {
                let j = (w.t * rate).round() as usize;
                assert!((s.poses[j].position - w.position).norm() < 1e-12, "{law:?}");
                assert!(s.poses[j].orientation.angle_to(&w.orientation) < 1e-12);
            }
        }
        let quintic = sample_waypoints(&points, Interpolation::Quintic, 100.0);
        // Rest at every waypoint.
        for j in [0, 150, 250] {
            assert!(quintic.motions[j].velocity.norm() < 1e-12, "{j}");
            assert!(quintic.motions[j].angular_velocity.norm() < 1e-12);
        }
        // The spline is clamped at the ends, moving through the inner knot.
        let spline = sample_waypoints(&points, Interpolation::CubicSpline, 100.0);
        assert!(spline.motions[0].velocity.norm() < 1e-12);
        assert!(spline.motions[250].velocity.norm() < 1e-12);
        assert!(spline.motions[150].velocity.norm() > 0.1);
    }

    #[test]
    fn the_spline_is_continuous_in_acceleration_at_inner_knots() {
        let points = [
            waypoint(0.0, [0.0, 0.0, 0.0], 0.0),
            waypoint(1.0, [1.0, 2.0, 0.0], 0.0),
            waypoint(3.0, [2.0, -1.0, 1.0], 0.0),
            waypoint(4.0, [0.0, 0.0, 0.5], 0.0),
        ];
        let s = sample_waypoints(&points, Interpolation::CubicSpline, 1000.0);
        for knot in [1000usize, 3000] {
            let jump = (s.motions[knot + 1].acceleration - s.motions[knot].acceleration).norm();
            // One sample apart, the jerk times 1 ms: small; a discontinuity would be O(1).
            assert!(jump < 0.05, "knot {knot}: {jump}");
        }
    }

    #[test]
    fn circles_and_helices_have_their_analytic_derivatives() {
        let rate = 1e4;
        let s = sample_circle(
            Vector3::new(0.0, 0.0, 1.0),
            0.8,
            Plane::Xz,
            4.0,
            1.0,
            0.3,
            0.0,
            UnitQuaternion::identity(),
            rate,
        );
        assert_eq!(s.poses.len(), 40_001);
        check_derivatives(&s, rate, &[]);
        // Radius kept, centripetal acceleration r ω².
        let speed = 2.0 * std::f64::consts::PI / 4.0;
        for (p, m) in s.poses.iter().zip(&s.motions).step_by(997) {
            assert!(((p.position - Vector3::new(0.0, 0.0, 1.0)).norm() - 0.8).abs() < 1e-12);
            assert!((m.acceleration.norm() - 0.8 * speed * speed).abs() < 1e-12);
        }
        let helix = sample_circle(
            Vector3::zeros(),
            1.0,
            Plane::Xy,
            2.0,
            1.5,
            0.0,
            0.4,
            UnitQuaternion::identity(),
            rate,
        );
        check_derivatives(&helix, rate, &[]);
        let last = helix.poses.last().unwrap().position;
        assert!((last.z - 0.6).abs() < 1e-12, "1.5 turns of 0.4: {last}");
    }

    #[test]
    fn sample_counts_include_the_last_time_on_the_grid() {
        assert_eq!(sample_count(0.0, 6.0, 500.0), 3001);
        assert_eq!(sample_count(0.0, 1.0, 3.0), 4);
        assert_eq!(sample_count(0.0, 1.0, 2.5), 3);
    }
}
