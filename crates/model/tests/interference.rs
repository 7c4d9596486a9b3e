//! Cable interference against independent computations: the segment distance against a
//! brute-force sampling of both segments (random pairs, parallel, collinear, crossing and
//! point-like segments), a hand-built crossing of two cables that must collide, and the
//! clearance of the paper's robot against every pair's sampled distance.

use crate::common::Lcg;
use cablebench_model::interference::{
    cable_clearance, cable_segments, segment_distance, CableSegment,
};
use cablebench_model::presets::scaled_cogiro;
use cablebench_model::{Pose, Robot, Vector3};

/// The smallest distance over `k + 1` evenly spaced samples of each segment.
fn sampled(p1: &Vector3<f64>, q1: &Vector3<f64>, p2: &Vector3<f64>, q2: &Vector3<f64>) -> f64 {
    let k = 400;
    let mut best = f64::INFINITY;
    for i in 0..=k {
        let a = p1 + (q1 - p1) * (i as f64 / k as f64);
        for j in 0..=k {
            let b = p2 + (q2 - p2) * (j as f64 / k as f64);
            best = best.min((a - b).norm());
        }
    }
    best
}

/// The largest error of [`sampled`]: each closest point is within half a step of a sample,
/// and the distance moves by at most the points' displacement.
fn sampling_error(
    p1: &Vector3<f64>,
    q1: &Vector3<f64>,
    p2: &Vector3<f64>,
    q2: &Vector3<f64>,
) -> f64 {
    ((q1 - p1).norm() + (q2 - p2).norm()) / (2.0 * 400.0)
}

fn check(p1: Vector3<f64>, q1: Vector3<f64>, p2: Vector3<f64>, q2: Vector3<f64>) {
    let got = segment_distance(&p1, &q1, &p2, &q2);
    let brute = sampled(&p1, &q1, &p2, &q2);
    // The exact minimum is at most any sampled distance, and within the sampling error of
    // the best one; the reported parameters attain the reported distance.
    assert!(
        got.distance <= brute + 1e-12,
        "{got:?} above sampled {brute}"
    );
    assert!(
        brute - got.distance <= sampling_error(&p1, &q1, &p2, &q2) + 1e-12,
        "{got:?} far below sampled {brute}"
    );
    assert!((0.0..=1.0).contains(&got.s) && (0.0..=1.0).contains(&got.t));
    let at = ((p1 + got.s * (q1 - p1)) - (p2 + got.t * (q2 - p2))).norm();
    assert!((at - got.distance).abs() <= 1e-12);
}

#[test]
fn the_segment_distance_agrees_with_sampling_both_segments() {
    let mut rng = Lcg(7);
    for _ in 0..40 {
        // Coordinates in [−2, 2).
        let mut point = || rng.point(Vector3::zeros(), 4.0);
        check(point(), point(), point(), point());
    }
    let v = Vector3::new;
    // Parallel and overlapping, parallel and apart end to end, collinear, a point against a
    // segment, two points, and a segment ending on the other's interior.
    check(v(0., 0., 0.), v(2., 0., 0.), v(1., 1., 0.), v(3., 1., 0.));
    check(v(0., 0., 0.), v(1., 0., 0.), v(2., 0.5, 0.), v(3., 0.5, 0.));
    check(v(0., 0., 0.), v(1., 0., 0.), v(1.5, 0., 0.), v(3., 0., 0.));
    check(
        v(0.3, 0.4, 0.5),
        v(0.3, 0.4, 0.5),
        v(-1., 0., 0.),
        v(1., 1., 1.),
    );
    check(
        v(0.3, 0.4, 0.5),
        v(0.3, 0.4, 0.5),
        v(1., 0., 0.),
        v(1., 0., 0.),
    );
    check(
        v(0., 0., 0.),
        v(1., 1., 0.),
        v(0.5, 0.5, 0.),
        v(0.5, 0.5, 2.),
    );
}

#[test]
fn crossing_segments_are_at_distance_zero() {
    let v = Vector3::new;
    let d = segment_distance(
        &v(-1., 0., 0.),
        &v(1., 0., 0.),
        &v(0., -1., 0.),
        &v(0., 1., 0.),
    );
    assert!(d.distance <= 1e-15 && (d.s - 0.5).abs() < 1e-15 && (d.t - 0.5).abs() < 1e-15);
    // Skew by 0.25 in z: the distance is exactly that offset.
    let d = segment_distance(
        &v(-1., 0., 0.),
        &v(1., 0., 0.),
        &v(0., -1., 0.25),
        &v(0., 1., 0.25),
    );
    assert!((d.distance - 0.25).abs() <= 1e-15);
}

/// Cable 1's anchor moved so that, at the centre pose, its segment runs through the middle of
/// cable 3's: the clearance is zero at that pair.
#[test]
fn a_hand_built_crossing_collides() {
    let paper = scaled_cogiro();
    let pose = Pose::at(Vector3::new(0.0, 0.0, 1.0));
    let before = cable_segments(&paper, &pose).unwrap();
    let middle = 0.5 * (before[2].start + before[2].end);
    let mut spec = paper.spec().clone();
    spec.anchors[0] = before[0].start + 2.0 * (middle - before[0].start);
    let robot = Robot::new(spec).unwrap();
    let segments = cable_segments(&robot, &pose).unwrap();
    let clearance = cable_clearance(&segments, 10.0).unwrap();
    assert!(clearance.distance < 1e-12, "{clearance:?}");
    assert_eq!(clearance.cables, (0, 2));
}

#[test]
fn the_paper_robots_clearance_is_its_closest_sampled_pair() {
    let robot = scaled_cogiro();
    for pose in [
        Pose::at(Vector3::new(0.0, 0.0, 1.0)),
        Pose::from_rpy(Vector3::new(2.5, -1.0, 0.4), 0.2, -0.1, 0.6),
        Pose::from_rpy(Vector3::new(-3.9, 1.5, 2.2), -0.3, 0.25, -0.4),
    ] {
        let segments = cable_segments(&robot, &pose).unwrap();
        assert_eq!(segments.len(), 8);
        let clearance = cable_clearance(&segments, 10.0).unwrap();
        let (mut best, mut pair) = (f64::INFINITY, (0, 0));
        for i in 0..8 {
            for j in i + 1..8 {
                let (a, b): (&CableSegment, &CableSegment) = (&segments[i], &segments[j]);
                let d = sampled(&a.start, &a.end, &b.start, &b.end);
                if d < best {
                    (best, pair) = (d, (i, j));
                }
            }
        }
        // Within the sampling error of the closest pair (about 10 m of cable, 400 steps).
        assert!(
            clearance.distance <= best + 1e-12,
            "{clearance:?} against {best}"
        );
        assert!(
            best - clearance.distance <= 0.03,
            "{clearance:?} against {best}"
        );
        let d = segment_distance(
            &segments[pair.0].start,
            &segments[pair.0].end,
            &segments[pair.1].start,
            &segments[pair.1].end,
        );
        assert!(clearance.distance <= d.distance);
    }
}

/// A pair sharing an anchor meets there by design and is left out.
#[test]
fn pairs_sharing_an_endpoint_are_left_out() {
    let v = Vector3::new;
    let shared = [
        CableSegment {
            start: v(0., 0., 0.),
            end: v(0., 0., 3.),
        },
        CableSegment {
            start: v(1., 0., 0.),
            end: v(0., 0., 3.),
        },
    ];
    assert_eq!(cable_clearance(&shared, 3.0), None);
    let mut three = shared.to_vec();
    three.push(CableSegment {
        start: v(5., 0., 0.),
        end: v(5., 0., 3.),
    });
    let c = cable_clearance(&three, 5.0).unwrap();
    assert_eq!(c.cables, (1, 2));
    assert!((c.distance - 4.0).abs() < 1e-12);
}
