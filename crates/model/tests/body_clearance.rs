//! The platform body against a box of the environment (the Gilbert–Johnson–Keerthi distance
//! of `Obstacle::squared_distance_to_hull`), held to bounds computed another way on random
//! hulls and boxes:
//! - an upper bound: the least segment-to-box distance over the segments joining any two of
//!   the hull's points (each segment is inside the hull; the segment-to-box distance is the
//!   piecewise-quadratic one, tested against sampling in `interference.rs`);
//! - a lower bound: the largest separation of the two bodies' projections over the
//!   separating-axis candidates (the hull's facet normals, the box's axes and the cross
//!   products of every hull segment with an axis).
//!
//! Where the closest point of the hull is on one of its edges or vertices the upper bound is
//! exact, and where it is inside a facet the direction of closest approach is that facet's
//! normal, so the lower bound is exact: the distance must equal one of them. The bodies
//! meet iff no candidate axis separates them (the separating-axis theorem for polytopes), and
//! then the distance must be 0. Tolerance: 1e-9 of the bodies' size (about 1), against the
//! iteration's stopping rule of 1e-12 relative on the squared distance.

use crate::common::Lcg;
use cablebench_model::{Obstacle, PlatformBody, Pose, Robot, Vector3};

fn corners(b: &Obstacle) -> Vec<Vector3<f64>> {
    (0..8)
        .map(|m| {
            Vector3::from_fn(|k, _| {
                if m & (1 << k) != 0 {
                    b.max[k]
                } else {
                    b.min[k]
                }
            })
        })
        .collect()
}

/// The separation of the projections of `a` and `b` on `axis` (positive: a gap).
fn separation(axis: &Vector3<f64>, a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    let n = axis.normalize();
    let range = |s: &[Vector3<f64>]| {
        s.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(n.dot(p)), hi.max(n.dot(p)))
            })
    };
    let ((alo, ahi), (blo, bhi)) = (range(a), range(b));
    (alo - bhi).max(blo - ahi)
}

fn bounds(hull: &[Vector3<f64>], facets: &[Vector3<f64>], obstacle: &Obstacle) -> (f64, f64) {
    let mut upper = f64::INFINITY;
    let mut axes: Vec<Vector3<f64>> = vec![Vector3::x(), Vector3::y(), Vector3::z()];
    axes.extend_from_slice(facets);
    for (i, p) in hull.iter().enumerate() {
        for q in &hull[i..] {
            upper = upper.min(obstacle.squared_distance_to_segment(p, q).sqrt());
            for k in 0..3 {
                let c = (q - p).cross(&Vector3::ith(k, 1.0));
                if c.norm() > 1e-9 {
                    axes.push(c);
                }
            }
        }
    }
    let box_corners = corners(obstacle);
    let lower = axes
        .iter()
        .map(|a| separation(a, hull, &box_corners))
        .fold(f64::NEG_INFINITY, f64::max);
    (lower, upper)
}

#[test]
fn the_body_box_distance_is_one_of_two_independent_bounds() {
    let mut g = Lcg(0x1234_5678_9abc_def1);
    let (mut apart, mut meeting, mut by_facet, mut by_edge) = (0, 0, 0, 0);
    for case in 0..400 {
        let count = 4 + case % 9;
        let centre = Vector3::new(0.0, 0.0, 0.0);
        let hull: Vec<Vector3<f64>> = (0..count).map(|_| g.point(centre, 1.0)).collect();
        let Ok(body) = PlatformBody::new(hull.clone()) else {
            continue;
        };
        let facets: Vec<Vector3<f64>> = body.facets().iter().map(|f| f.normal).collect();
        let (a, b) = (
            g.point(Vector3::zeros(), 3.0),
            g.point(Vector3::zeros(), 3.0),
        );
        let obstacle = Obstacle {
            min: a.inf(&b),
            max: a.sup(&b),
        };
        let d = obstacle.squared_distance_to_hull(&hull).sqrt();
        let (lower, upper) = bounds(&hull, &facets, &obstacle);
        let tol = 1e-9;
        if lower > tol {
            apart += 1;
            assert!(
                d >= lower - tol && d <= upper + tol,
                "case {case}: {lower} ≤ {d} ≤ {upper}"
            );
            let exact = (d - lower).abs().min((upper - d).abs());
            assert!(
                exact <= tol,
                "case {case}: {d} is neither {lower} nor {upper}"
            );
            if (d - lower).abs() <= tol && (upper - d).abs() > tol {
                by_facet += 1;
            }
            if (upper - d).abs() <= tol {
                by_edge += 1;
            }
        } else if lower < -tol {
            meeting += 1;
            assert_eq!(d, 0.0, "case {case}: no axis separates the bodies");
        }
    }
    // Both kinds of closest approach, and meeting bodies, occur among the cases.
    assert!(
        apart > 100 && meeting > 50,
        "{apart} apart, {meeting} meeting"
    );
    assert!(
        by_facet > 10 && by_edge > 10,
        "{by_facet} by a facet, {by_edge} by an edge"
    );
}

#[test]
fn a_cube_beside_a_box_is_at_the_gap_between_them() {
    // A unit cube platform body at x ∈ [2, 3] beside the box [−1, 1]³: 1 apart; raised by 3
    // and moved 2 along y, the nearest points are the edges' ends: √(1 + 1 + 1).
    let cube: Vec<Vector3<f64>> = (0..8)
        .map(|m| Vector3::new((m & 1) as f64, ((m >> 1) & 1) as f64, ((m >> 2) & 1) as f64))
        .collect();
    let obstacle = Obstacle {
        min: Vector3::new(-1.0, -1.0, -1.0),
        max: Vector3::new(1.0, 1.0, 1.0),
    };
    let moved = |v: Vector3<f64>| cube.iter().map(|c| c + v).collect::<Vec<_>>();
    let d = obstacle.squared_distance_to_hull(&moved(Vector3::new(2.0, -0.5, -0.5)));
    assert!((d.sqrt() - 1.0).abs() < 1e-12, "{}", d.sqrt());
    let d = obstacle.squared_distance_to_hull(&moved(Vector3::new(2.0, 2.0, 2.0)));
    assert!((d.sqrt() - 3f64.sqrt()).abs() < 1e-12, "{}", d.sqrt());
    // Overlapping by a sliver: they meet.
    let d = obstacle.squared_distance_to_hull(&moved(Vector3::new(0.999, -0.5, -0.5)));
    assert_eq!(d, 0.0);
}

#[test]
fn the_interference_model_places_the_body_at_the_pose() {
    // The paper robot with its attachments' hull as the body and a box 0.2 m below the
    // body's lowest point at the centre pose: the body clears it by 0.2 m, and lowered by 0.3
    // m it meets it.
    let mut spec = cablebench_model::presets::scaled_cogiro().spec().clone();
    spec.body = Some(PlatformBody::new(spec.attachments.clone()).unwrap());
    let lowest = spec
        .attachments
        .iter()
        .map(|a| a.z)
        .fold(f64::INFINITY, f64::min);
    spec.obstacles = vec![Obstacle {
        min: Vector3::new(-0.5, -0.5, 0.0),
        max: Vector3::new(0.5, 0.5, 1.0 + lowest - 0.2),
    }];
    let robot = Robot::new(spec).unwrap();
    let model = cablebench_model::interference::InterferenceModel::new(&robot);
    let high = model
        .at(&robot, &Pose::at(Vector3::new(0.0, 0.0, 1.0)))
        .unwrap();
    let b = high.body_environment.unwrap();
    assert!((b.distance - 0.2).abs() < 1e-12, "{b:?}");
    assert_eq!(b.obstacle, 0);
    let low = model
        .at(&robot, &Pose::at(Vector3::new(0.0, 0.0, 0.7)))
        .unwrap();
    assert_eq!(low.body_environment.unwrap().distance, 0.0);
}

#[test]
fn every_measure_of_the_model_is_the_plain_scan_of_its_definition() {
    // The model prunes and vectorizes: cable pairs four at a time, cables against a box the
    // smallest bounding-box gap first, the body by its support function. Here each measure
    // is recomputed by the plain scan over every pair, every (obstacle, cable) and every
    // obstacle with the hull of the placed vertices, on tilted poses of the paper robot with
    // two boxes. Distances agree to 1e-12 (the pair distance multiplies by inverse lengths
    // where the plain one divides); the pair, cable or obstacle named is the first attaining
    // the minimum unless another is within that tolerance of it.
    use cablebench_model::interference::{segment_distance, InterferenceModel};
    let mut spec = cablebench_model::presets::scaled_cogiro().spec().clone();
    spec.body = Some(PlatformBody::new(spec.attachments.clone()).unwrap());
    spec.obstacles = vec![
        Obstacle {
            min: Vector3::new(-0.5, -0.5, 0.0),
            max: Vector3::new(0.5, 0.5, 1.0),
        },
        Obstacle {
            min: Vector3::new(2.0, -1.8, 0.0),
            max: Vector3::new(3.0, -1.0, 1.5),
        },
    ];
    let robot = Robot::new(spec.clone()).unwrap();
    let model = InterferenceModel::new(&robot);
    let mut g = Lcg(0xfeed_beef_cafe_f00d);
    let tol = 1e-12;
    let (mut pose_count, mut met) = (0, 0);
    for _ in 0..600 {
        let p = Vector3::new(
            9.0 * (g.next() - 0.5),
            3.4 * (g.next() - 0.5),
            0.1 + 2.3 * g.next(),
        );
        let (r, q, y) = (
            0.3 * (g.next() - 0.5),
            0.3 * (g.next() - 0.5),
            0.6 * (g.next() - 0.5),
        );
        let pose = Pose::from_rpy(p, r, q, y);
        let m = model.at(&robot, &pose).unwrap();
        let rotation = pose.orientation.to_rotation_matrix();
        let starts: Vec<Vector3<f64>> = spec
            .attachments
            .iter()
            .map(|a| pose.position + rotation * a)
            .collect();
        let ends = &spec.anchors;
        // Cable pairs (the paper robot's share no endpoint).
        let mut pairs = Vec::new();
        for i in 0..8 {
            for j in i + 1..8 {
                let d = segment_distance(&starts[i], &ends[i], &starts[j], &ends[j]).distance;
                pairs.push((d, (i, j)));
            }
        }
        let c = m.cables.unwrap();
        assert_first_least(&pairs, c.distance, c.cables, tol);
        // Cables against the boxes, in (obstacle, cable) order.
        let mut cable_box = Vec::new();
        for (k, b) in spec.obstacles.iter().enumerate() {
            for i in 0..8 {
                let d = b.squared_distance_to_segment(&starts[i], &ends[i]).sqrt();
                cable_box.push((d, (k, i)));
            }
        }
        let e = m.environment.unwrap();
        assert_first_least(&cable_box, e.distance, (e.obstacle, e.cable), tol);
        // The body, its vertices placed.
        let placed: Vec<Vector3<f64>> = starts.clone();
        let body: Vec<f64> = spec
            .obstacles
            .iter()
            .map(|b| b.squared_distance_to_hull(&placed).sqrt())
            .collect();
        let least = body.iter().copied().fold(f64::INFINITY, f64::min);
        let b = m.body_environment.unwrap();
        assert!(
            (b.distance - least).abs() <= 1e-9,
            "{} vs {least}",
            b.distance
        );
        met += usize::from(least == 0.0);
        pose_count += 1;
    }
    assert!(
        pose_count == 600 && met > 5,
        "{met} poses with the body in a box"
    );
}

/// `distance` is the least of the `candidates` (distance, what attains it) to `tol`, and
/// `named` the candidate attaining it unless another is within `tol` of it.
fn assert_first_least<T: PartialEq + std::fmt::Debug + Copy>(
    candidates: &[(f64, T)],
    distance: f64,
    named: T,
    tol: f64,
) {
    let least = candidates.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    assert!((distance - least).abs() <= tol, "{distance} vs {least}");
    let near: Vec<_> = candidates.iter().filter(|c| c.0 <= least + tol).collect();
    if near.len() == 1 {
        assert_eq!(named, near[0].1);
    }
}
