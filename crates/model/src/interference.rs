//! Interference between cables: the straight segment each cable spans at a pose (from its
//! platform attachment point to its exit point: the anchor, or the tangent point on its swivel
//! pulley), the shortest distance between two segments, and the smallest clearance over the
//! cable pairs of a pose, with the pair that attains it.
//!
//! # Equations
//! For segments `P(s) = p₁ + s d₁` and `Q(t) = p₂ + t d₂`, `s, t ∈ [0, 1]`, the squared
//! distance `‖P(s) − Q(t)‖²` is a convex quadratic in `(s, t)`. Its unconstrained minimum
//! solves `[a −b; b −e] (s, t)ᵀ = (−c, f)` with `a = d₁·d₁`, `b = d₁·d₂`, `e = d₂·d₂`,
//! `c = d₁·r`, `f = d₂·r`, `r = p₁ − p₂`; on the square it is found by clamping `s`, then
//! solving for `t` and clamping it, and, when `t` was clamped, solving again for `s` (Ericson,
//! *Real-Time Collision Detection*, Morgan Kaufmann 2005, §5.1.9). Parallel segments
//! (`a e − b² ≤ 1e-14 a e`) take `s = 0` first, which the same clamping turns into a closest
//! pair; a segment of zero length is a point.
//!
//! # Pairs that meet by design
//! Two cables that share an endpoint (an anchor or an attachment point, within 1e-12 of the
//! robot's size) touch there at every pose; such a pair is left out of the clearance, as
//! interference means cables touching where they were not built to.

use crate::{ModelError, Pose, Robot};
use nalgebra::Vector3;

/// The closest points of two segments and their distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentDistance {
    /// The shortest distance between the segments.
    pub distance: f64,
    /// The closest point's parameter on the first segment, in [0, 1].
    pub s: f64,
    /// The closest point's parameter on the second segment, in [0, 1].
    pub t: f64,
}

/// The shortest distance between the segments `p1 → q1` and `p2 → q2`.
pub fn segment_distance(
    p1: &Vector3<f64>,
    q1: &Vector3<f64>,
    p2: &Vector3<f64>,
    q2: &Vector3<f64>,
) -> SegmentDistance {
    let (squared, s, t) = closest(p1, q1, p2, q2);
    SegmentDistance {
        distance: squared.sqrt(),
        s,
        t,
    }
}

/// The squared shortest distance between two segments and the closest points' parameters
/// (the module's equations); squared, so that a minimum over pairs takes one square root.
fn closest(
    p1: &Vector3<f64>,
    q1: &Vector3<f64>,
    p2: &Vector3<f64>,
    q2: &Vector3<f64>,
) -> (f64, f64, f64) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (s, t) = if a == 0.0 && e == 0.0 {
        (0.0, 0.0)
    } else if a == 0.0 {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denominator = a * e - b * b;
            let s = if denominator > 1e-14 * a * e {
                ((b * f - c * e) / denominator).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) / e;
            if t < 0.0 {
                ((-c / a).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) / a).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    (((p1 + s * d1) - (p2 + t * d2)).norm_squared(), s, t)
}

/// One cable's straight segment at a pose, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSegment {
    /// The platform attachment point.
    pub start: Vector3<f64>,
    /// The exit point: the anchor, or the tangent point on the cable's swivel pulley.
    pub end: Vector3<f64>,
}

/// The cables' segments at `pose`.
pub fn cable_segments(robot: &Robot, pose: &Pose) -> Result<Vec<CableSegment>, ModelError> {
    crate::statics::check_pose(pose)?;
    let spec = robot.spec();
    let rotation = pose.orientation.to_rotation_matrix();
    (0..robot.cable_count())
        .map(|i| {
            let start = pose.position + rotation * spec.attachments[i];
            let end = match crate::statics::pulley(robot, i) {
                Some(p) => crate::statics::pulley_exit(p, &spec.anchors[i], &start, i)?.exit,
                None => spec.anchors[i],
            };
            Ok(CableSegment { start, end })
        })
        .collect()
}

/// The smallest distance between two cables at a pose and the pair (0-based, first < second)
/// that attains it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// The distance (length unit).
    pub distance: f64,
    /// The two cables.
    pub cables: (usize, usize),
}

/// The smallest distance over the pairs of `segments`, leaving out pairs that share an
/// endpoint (within `1e-12 · scale`); `None` when no pair is left. On ties the first pair in
/// order `(0, 1), (0, 2), …` is reported.
pub fn cable_clearance(segments: &[CableSegment], scale: f64) -> Option<Clearance> {
    // Squared throughout: one square root for the pose, none per pair.
    let tolerance = (1e-12 * scale).powi(2);
    let same = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm_squared() <= tolerance;
    let mut best: Option<(f64, (usize, usize))> = None;
    for (i, a) in segments.iter().enumerate() {
        for (j, b) in segments.iter().enumerate().skip(i + 1) {
            let shared = same(&a.start, &b.start)
                || same(&a.start, &b.end)
                || same(&a.end, &b.start)
                || same(&a.end, &b.end);
            if shared {
                continue;
            }
            let (d, _, _) = closest(&a.start, &a.end, &b.start, &b.end);
            if best.is_none_or(|(c, _)| d < c) {
                best = Some((d, (i, j)));
            }
        }
    }
    best.map(|(d, cables)| Clearance {
        distance: d.sqrt(),
        cables,
    })
}

/// How close a cable comes to entering the platform body at its attachment point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatformMargin {
    /// The angle (radians) between the cable and the nearest face of the body through its
    /// attachment point, positive when the cable leaves the body (module documentation of
    /// [`InterferenceModel`]); the smallest over the cables.
    pub angle: f64,
    /// The cable that attains it (0-based).
    pub cable: usize,
}

/// How close the cables come to the environment's boxes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvironmentClearance {
    /// The smallest distance between a cable and an obstacle (0 when one crosses a box).
    pub distance: f64,
    /// The cable (0-based).
    pub cable: usize,
    /// The obstacle (0-based).
    pub obstacle: usize,
}

/// One pose's interference measures; each `None` when it does not apply (no cable pair that
/// can meet, no platform body, no obstacle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseInterference {
    /// Cable against cable.
    pub cables: Option<Clearance>,
    /// Cable against the platform body.
    pub platform: Option<PlatformMargin>,
    /// Cable against the environment.
    pub environment: Option<EnvironmentClearance>,
}

/// The robot's interference model, built once per robot: the body's faces through each
/// attachment point, the obstacles, and the size that scales the tolerances.
///
/// # Cable against platform
/// A cable leaves its attachment point `a` (on the body's surface) along `u`. The body is
/// convex, so the segment `a + t u` meets its interior at all only if it does so for every
/// small `t`: iff `u` points into the tangent cone of the body at `a`, that is `n_k · u < 0`
/// for every face `k` through `a`. The margin is `asin(max_k n_k · û)` over those faces: for a
/// cable entering the body, minus its exact angle to the cone's boundary (the nearest face
/// plane); for a cable leaving it, the angle to the nearest face it is outside of (a lower
/// bound of its angle to the body). A cable grazing a face has margin 0 and does not enter.
#[derive(Debug, Clone)]
pub struct InterferenceModel {
    /// Per cable, the body's faces through its attachment point (empty without a body).
    faces: Vec<Vec<crate::Facet>>,
    has_body: bool,
    obstacles: Vec<crate::Obstacle>,
    scale: f64,
}

impl InterferenceModel {
    /// The model of `robot` (validated: every attachment is on the body's surface).
    pub fn new(robot: &Robot) -> InterferenceModel {
        let spec = robot.spec();
        let faces = match &spec.body {
            Some(body) => spec.attachments.iter().map(|a| body.facets_at(a)).collect(),
            None => vec![Vec::new(); robot.cable_count()],
        };
        let scale = spec
            .anchors
            .iter()
            .flat_map(|a| spec.anchors.iter().map(move |b| (a - b).norm()))
            .fold(0.0, f64::max);
        InterferenceModel {
            faces,
            has_body: spec.body.is_some(),
            obstacles: spec.obstacles.clone(),
            scale,
        }
    }

    /// The measures at `pose`; an error when the pose is not finite or outside a pulley's
    /// domain.
    pub fn at(&self, robot: &Robot, pose: &Pose) -> Result<PoseInterference, ModelError> {
        let segments = cable_segments(robot, pose)?;
        let rotation = pose.orientation.to_rotation_matrix();
        let platform = self.has_body.then(|| {
            let mut best = PlatformMargin {
                angle: f64::INFINITY,
                cable: 0,
            };
            for (i, (segment, faces)) in segments.iter().zip(&self.faces).enumerate() {
                let along = rotation.inverse_transform_vector(&(segment.end - segment.start));
                let length = along.norm();
                if faces.is_empty() || !(length > 0.0) {
                    continue;
                }
                let outward = faces
                    .iter()
                    .map(|f| f.normal.dot(&along) / length)
                    .fold(f64::NEG_INFINITY, f64::max);
                let angle = outward.clamp(-1.0, 1.0).asin();
                if angle < best.angle {
                    best = PlatformMargin { angle, cable: i };
                }
            }
            best
        });
        let mut environment: Option<EnvironmentClearance> = None;
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            for (i, s) in segments.iter().enumerate() {
                let d = obstacle.squared_distance_to_segment(&s.start, &s.end);
                if environment.is_none_or(|e| d < e.distance) {
                    environment = Some(EnvironmentClearance {
                        distance: d,
                        cable: i,
                        obstacle: k,
                    });
                }
            }
        }
        Ok(PoseInterference {
            cables: cable_clearance(&segments, self.scale),
            platform: platform.filter(|p| p.angle.is_finite()),
            environment: environment.map(|e| EnvironmentClearance {
                distance: e.distance.sqrt(),
                ..e
            }),
        })
    }
}
