//! Swivel pulleys against independent computations: the wrench matrix against central finite
//! differences of the cable lengths (W = −∂l/∂x, translations and small rotations), and a
//! vanishing radius against the fixed-exit-point model.

use cablebench_model::presets::scaled_cogiro;
use cablebench_model::{
    cable_lengths, wrench_matrix, ModelError, Pose, Pulley, Robot, UnitQuaternion, Vector3,
};

/// The paper robot with a pulley at every anchor: swivel axes vertical, cables travelling
/// down into them (anchors at the frame's top), radius `r`.
fn with_pulleys(r: f64) -> Robot {
    let mut spec = scaled_cogiro().spec().clone();
    spec.pulleys = vec![
        Some(Pulley {
            radius: r,
            axis: Vector3::new(0.0, 0.0, -1.0),
        });
        8
    ];
    Robot::new(spec).unwrap()
}

/// Tilted axes and unequal radii too: the model must not depend on a vertical axis.
fn with_tilted_pulleys() -> Robot {
    let mut spec = scaled_cogiro().spec().clone();
    spec.pulleys = (0..8)
        .map(|i| {
            let s = if i < 4 { 1.0 } else { -1.0 };
            Some(Pulley {
                radius: 0.1 + 0.02 * i as f64,
                axis: Vector3::new(0.3 * s, 0.1, -1.0),
            })
        })
        .collect();
    Robot::new(spec).unwrap()
}

fn poses() -> Vec<Pose> {
    vec![
        Pose::from_rpy(Vector3::new(0.0, 0.0, 1.0), 0.0, 0.0, 0.0),
        Pose::from_rpy(Vector3::new(0.3, -0.2, 1.1), 0.1, -0.2, 0.3),
        Pose::from_rpy(Vector3::new(-2.5, 0.8, 0.6), -0.15, 0.05, -0.4),
        Pose::from_rpy(Vector3::new(3.1, -1.1, 2.0), 0.0, 0.3, 0.0),
    ]
}

/// Central differences with step 1e-6 (length unit, radians): truncation error O(h²) ≈ 1e-12
/// and rounding ≈ 1e-16 · 10 / 1e-6 = 1e-9, so entries must agree within 1e-7.
#[test]
fn the_wrench_matrix_is_minus_the_gradient_of_the_cable_lengths() {
    let h = 1e-6;
    for robot in [with_pulleys(0.1), with_tilted_pulleys()] {
        for pose in poses() {
            let w = wrench_matrix(&robot, &pose).unwrap();
            for k in 0..6 {
                let moved = |s: f64| {
                    let mut p = pose;
                    if k < 3 {
                        p.position[k] += s * h;
                    } else {
                        let mut axis = Vector3::zeros();
                        axis[k - 3] = s * h;
                        // A small rotation about world axis k applied after Q: the angular
                        // velocity ω of W's moment rows.
                        p.orientation = UnitQuaternion::from_scaled_axis(axis) * pose.orientation;
                    }
                    cable_lengths(&robot, &p).unwrap()
                };
                let (plus, minus) = (moved(1.0), moved(-1.0));
                for i in 0..robot.cable_count() {
                    let derivative = (plus[i] - minus[i]) / (2.0 * h);
                    assert!(
                        (w[(k, i)] + derivative).abs() < 1e-7,
                        "cable {i} row {k}: W {} vs −∂l {}",
                        w[(k, i)],
                        -derivative
                    );
                }
            }
        }
    }
}

/// As the radius vanishes, W tends to the fixed-point model's: the exit point is within about
/// 2r of the anchor, so entries differ by O(r / length), below 1e-9 at r = 1e-10.
#[test]
fn a_vanishing_radius_is_the_fixed_exit_point_model() {
    let fixed = scaled_cogiro();
    let tiny = with_pulleys(1e-10);
    for pose in poses() {
        let (a, b) = (
            wrench_matrix(&fixed, &pose).unwrap(),
            wrench_matrix(&tiny, &pose).unwrap(),
        );
        let gap = (&a - &b).amax();
        assert!(gap < 1e-9, "{gap}");
        let (la, lb) = (
            cable_lengths(&fixed, &pose).unwrap(),
            cable_lengths(&tiny, &pose).unwrap(),
        );
        for (x, y) in la.iter().zip(&lb) {
            assert!((x - y).abs() < 1e-9, "{x} vs {y}");
        }
    }
}

/// A real radius moves W: with CoGiRo's 100 mm pulleys on the paper robot the columns change
/// by far more than rounding (the point of modelling them).
#[test]
fn a_real_radius_changes_the_wrench_matrix() {
    let pose = poses()[1];
    let (a, b) = (
        wrench_matrix(&scaled_cogiro(), &pose).unwrap(),
        wrench_matrix(&with_pulleys(0.1), &pose).unwrap(),
    );
    let gap = (&a - &b).amax();
    assert!(gap > 1e-3, "{gap}");
}

/// A platform point inside a pulley circle is an error naming the cable, never a NaN.
#[test]
fn a_pose_outside_the_pulley_domain_is_an_error() {
    let robot = with_pulleys(0.1);
    let anchor = robot.spec().anchors[0];
    let attachment = robot.spec().attachments[0];
    // M_1 just beside and below its anchor: inside the pulley's circle.
    let position = anchor - attachment + Vector3::new(0.1, 0.0, -0.02);
    let pose = Pose::from_rpy(position, 0.0, 0.0, 0.0);
    let e = wrench_matrix(&robot, &pose).unwrap_err();
    assert!(
        matches!(&e, ModelError::PulleyDomain { cable: 1, reason } if reason.contains("inside")),
        "{e}"
    );
    assert!(cable_lengths(&robot, &pose).is_err());
}

#[test]
fn bad_pulleys_are_refused() {
    let mut spec = scaled_cogiro().spec().clone();
    spec.pulleys = vec![None; 7];
    assert!(matches!(
        Robot::new(spec.clone()),
        Err(ModelError::LengthMismatch {
            what: "pulleys",
            ..
        })
    ));
    for (radius, axis) in [
        (0.0, Vector3::new(0.0, 0.0, 1.0)),
        (-0.1, Vector3::new(0.0, 0.0, 1.0)),
        (0.1, Vector3::zeros()),
        (f64::NAN, Vector3::new(0.0, 0.0, 1.0)),
        // Larger than the frame (9.2 × 3.6 m): a unit mistake (millimetres?).
        (100.0, Vector3::new(0.0, 0.0, 1.0)),
    ] {
        spec.pulleys = vec![None; 8];
        spec.pulleys[3] = Some(Pulley { radius, axis });
        assert!(Robot::new(spec.clone()).is_err(), "{radius} {axis:?}");
    }
}

/// The exit point against a second derivation, the closed form of the tangent point from an
/// external point that CASPR's `BaseRotatingPulleyAttachment` documents (BSD-3-Clause; the
/// formula re-derived here, not its code): with the pulley plane's unit normal
/// n = (a × (B − A)) / ‖·‖, the centre C = A + r (n × a)/‖n × a‖ and ρ = r / ‖B − C‖,
/// the cable leaves at C + ρ² (B − C) − ρ √(1 − ρ²) n × (B − C). The wrap angle against that
/// formula's arc, r · acos(((A − C)·(E − C)) / r²), where the wrap is below π: an arccosine
/// cannot tell a wrap β from 2π − β, so beyond half a turn the peer's arc is 2π r − r β and
/// this model's is r β (tested at a point beyond the pulley, where the wrap exceeds π).
/// Tolerance 1e-12 relative to the lengths involved.
#[test]
fn the_exit_point_matches_the_closed_form_tangent_point() {
    let mut seed = 0x5eed_u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut compared = 0;
    for _ in 0..2000 {
        let anchor = Vector3::new(3.0 * next(), 3.0 * next(), 3.0 + next());
        let axis = Vector3::new(0.4 * next(), 0.4 * next(), 1.0).normalize();
        let point = Vector3::new(3.0 * next(), 3.0 * next(), 1.5 * next());
        let pulley = Pulley {
            radius: 0.05 + 0.1 * (next() + 1.0),
            axis,
        };
        let Ok(exit) = pulley.exit(&anchor, &point) else {
            continue;
        };
        let r = pulley.radius;
        let normal = axis.cross(&(point - anchor)).normalize();
        let towards = normal.cross(&axis).normalize();
        let centre = anchor + r * towards;
        let to_point = point - centre;
        let rho = r / to_point.norm();
        let tangent = centre + rho * rho * to_point
            - rho * (1.0 - rho * rho).sqrt() * normal.cross(&to_point);
        let scale = 1.0 + (point - anchor).norm();
        assert!(
            (exit.exit - tangent).norm() < 1e-12 * scale,
            "exit {:?} against {:?}",
            exit.exit,
            tangent
        );
        let cos = (anchor - centre).dot(&(tangent - centre)) / (r * r);
        let arc = cos.clamp(-1.0, 1.0).acos();
        if exit.wrap < std::f64::consts::PI - 1e-6 {
            assert!(
                (exit.wrap - arc).abs() < 1e-9,
                "wrap {} against {arc}",
                exit.wrap
            );
        } else if exit.wrap > std::f64::consts::PI + 1e-6 {
            let other = std::f64::consts::TAU - arc;
            assert!(
                (exit.wrap - other).abs() < 1e-9,
                "wrap {} against 2π − {arc}",
                exit.wrap
            );
        }
        compared += 1;
    }
    assert!(compared > 1500, "{compared} poses compared");
    // A point below a pulley whose cable comes up into it, inside the far half: the cable wraps
    // over the top and more than half a turn, where the arccosine arc is the short way round.
    let pulley = Pulley {
        radius: 0.1,
        axis: Vector3::new(0.0, 0.0, 1.0),
    };
    let exit = pulley
        .exit(&Vector3::zeros(), &Vector3::new(0.15, 0.0, -0.3))
        .unwrap();
    assert!(exit.wrap > std::f64::consts::PI, "wrap {}", exit.wrap);
}
