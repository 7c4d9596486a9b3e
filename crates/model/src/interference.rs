//! Interference between cables: the straight segment each cable spans at a pose (from its
//! platform attachment point to its exit point: the anchor, or the tangent point on its swivel
//! pulley), the shortest distance between two segments, and the smallest clearance over the
//! cable pairs of a pose, with the pair that attains it; and, in [`InterferenceModel`], the
//! cables against the platform body and the environment's boxes, and the body (its vertices
//! placed at the pose) against the boxes.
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

/// How close the platform body comes to the environment's boxes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyClearance {
    /// The smallest distance between the body and an obstacle (0 when they meet).
    pub distance: f64,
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
    /// The platform body against the environment (`None` without a body or obstacles).
    pub body_environment: Option<BodyClearance>,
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
    /// The body's vertices, platform frame (empty without a body).
    body: Vec<Vector3<f64>>,
    /// The middle of the body's bounding box and its largest extent, platform frame.
    body_middle: Vector3<f64>,
    body_size: f64,
    obstacles: Vec<crate::Obstacle>,
    /// The cable pairs that can meet: without pulleys, those that share no attachment point
    /// and no anchor (found once; `None` with pulleys, whose exit points move: then per pose).
    pairs: Option<Vec<(usize, usize)>>,
    scale: f64,
}

/// The most cables whose segments are kept on the stack.
const STACK_CABLES: usize = 16;

/// The most body vertices placed on the stack at a pose.
const PLACED_VERTICES: usize = 16;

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
        let tolerance = (1e-12 * scale).powi(2);
        let n = robot.cable_count();
        let pairs = spec.pulleys.iter().all(Option::is_none).then(|| {
            let same = |a: &Vector3<f64>, b: &Vector3<f64>| (a - b).norm_squared() <= tolerance;
            (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .filter(|&(i, j)| {
                    !same(&spec.attachments[i], &spec.attachments[j])
                        && !same(&spec.anchors[i], &spec.anchors[j])
                })
                .collect()
        });
        let body = spec
            .body
            .as_ref()
            .map_or_else(Vec::new, |b| b.vertices().to_vec());
        // The body's bounding box (a point at the origin without a body, then unused).
        let first = body.first().copied().unwrap_or_else(Vector3::zeros);
        let (lo, hi) = body
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        InterferenceModel {
            faces,
            has_body: spec.body.is_some(),
            body,
            body_middle: 0.5 * (lo + hi),
            body_size: (hi - lo).amax(),
            obstacles: spec.obstacles.clone(),
            pairs,
            scale,
        }
    }

    /// The measures at `pose`; an error when the pose is not finite or outside a pulley's
    /// domain.
    pub fn at(&self, robot: &Robot, pose: &Pose) -> Result<PoseInterference, ModelError> {
        let n = robot.cable_count();
        let rotation = pose.orientation.to_rotation_matrix();
        if n > STACK_CABLES || self.pairs.is_none() {
            let segments = cable_segments(robot, pose)?;
            return Ok(self.measures(&segments, &rotation, &pose.position));
        }
        crate::statics::check_pose(pose)?;
        let spec = robot.spec();
        let mut stack = [CableSegment {
            start: Vector3::zeros(),
            end: Vector3::zeros(),
        }; STACK_CABLES];
        for (segment, (a, g)) in stack
            .iter_mut()
            .zip(spec.attachments.iter().zip(&spec.anchors))
        {
            segment.start = pose.position + rotation * a;
            segment.end = *g;
        }
        Ok(self.measures(&stack[..n], &rotation, &pose.position))
    }

    /// The four measures from the pose's segments and the platform's placement.
    fn measures(
        &self,
        segments: &[CableSegment],
        rotation: &nalgebra::Rotation3<f64>,
        position: &Vector3<f64>,
    ) -> PoseInterference {
        let cables = match &self.pairs {
            Some(pairs) => closest_pair(segments, pairs),
            None => cable_clearance(segments, self.scale),
        };
        PoseInterference {
            cables,
            platform: self.platform_margin(segments, rotation),
            environment: self.environment(segments),
            body_environment: self.body_environment(rotation, position),
        }
    }

    /// The body's smallest distance to an obstacle (`None` without a body or obstacles).
    fn body_environment(
        &self,
        rotation: &nalgebra::Rotation3<f64>,
        position: &Vector3<f64>,
    ) -> Option<BodyClearance> {
        if self.body.is_empty() || self.obstacles.is_empty() {
            return None;
        }
        // A body of few vertices is placed on the stack and measured by its vertices first;
        // a larger one by its support, no vertex moved but the ones found.
        let mut stack = [Vector3::zeros(); PLACED_VERTICES];
        let placed = (self.body.len() <= PLACED_VERTICES).then(|| {
            let placed = &mut stack[..self.body.len()];
            for (world, local) in placed.iter_mut().zip(&self.body) {
                *world = position + rotation * local;
            }
            &*placed
        });
        let support = |u: &Vector3<f64>| {
            let local = rotation.inverse_transform_vector(u);
            position + rotation * self.body[crate::body::farthest_along(&self.body, &local)]
        };
        let mut best: Option<BodyClearance> = None;
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            let d = match placed {
                Some(points) => obstacle.squared_distance_to_hull(points),
                None => {
                    let middle = position + rotation * self.body_middle;
                    obstacle.squared_distance_to_convex(support, &middle, self.body_size)
                }
            };
            if best.is_none_or(|b| d < b.distance) {
                best = Some(BodyClearance {
                    distance: d,
                    obstacle: k,
                });
            }
        }
        best.map(|b| BodyClearance {
            distance: b.distance.sqrt(),
            ..b
        })
    }

    /// The smallest angle by which a cable leaves the body (`None` without a body).
    fn platform_margin(
        &self,
        segments: &[CableSegment],
        rotation: &nalgebra::Rotation3<f64>,
    ) -> Option<PlatformMargin> {
        if !self.has_body {
            return None;
        }
        // The smallest sine over the cables; one arcsine for the pose (it is monotonic).
        let mut best: Option<(f64, usize)> = None;
        for (i, (segment, faces)) in segments.iter().zip(&self.faces).enumerate() {
            let along = rotation.inverse_transform_vector(&(segment.end - segment.start));
            let length = along.norm();
            if faces.is_empty() || !(length > 0.0) {
                continue;
            }
            let outward = faces
                .iter()
                .map(|f| f.normal.dot(&along))
                .fold(f64::NEG_INFINITY, f64::max)
                / length;
            if best.is_none_or(|(b, _)| outward < b) {
                best = Some((outward, i));
            }
        }
        best.map(|(sine, cable)| PlatformMargin {
            angle: sine.clamp(-1.0, 1.0).asin(),
            cable,
        })
    }

    /// The cables' smallest distance to an obstacle (`None` without obstacles). The gap
    /// between a cable's bounding box and the obstacle is a lower bound of their distance:
    /// the cable of the smallest gap is measured first, and every cable whose gap is already
    /// above the best distance found (or equal to it, for a later cable) is skipped.
    fn environment(&self, segments: &[CableSegment]) -> Option<EnvironmentClearance> {
        let mut best: Option<EnvironmentClearance> = None;
        let mut gaps = [0.0; STACK_CABLES];
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            let gap = |s: &CableSegment| {
                let (lo, hi) = (s.start.inf(&s.end), s.start.sup(&s.end));
                (obstacle.min - hi)
                    .sup(&(lo - obstacle.max))
                    .sup(&Vector3::zeros())
                    .norm_squared()
            };
            // Ties go to the first (obstacle, cable) in order, as a plain scan has them.
            let before = |i: usize, b: &EnvironmentClearance| (k, i) < (b.obstacle, b.cable);
            let mut consider = |i: usize, gap: f64| {
                if best.is_some_and(|b| gap > b.distance || (gap == b.distance && !before(i, &b))) {
                    return;
                }
                let s = &segments[i];
                let d = obstacle.squared_distance_to_segment(&s.start, &s.end);
                if best.is_none_or(|b| d < b.distance || (d == b.distance && before(i, &b))) {
                    best = Some(EnvironmentClearance {
                        distance: d,
                        cable: i,
                        obstacle: k,
                    });
                }
            };
            if segments.len() > STACK_CABLES {
                for (i, s) in segments.iter().enumerate() {
                    consider(i, gap(s));
                }
                continue;
            }
            let mut first = 0;
            for (i, s) in segments.iter().enumerate() {
                gaps[i] = gap(s);
                if gaps[i] < gaps[first] {
                    first = i;
                }
            }
            consider(first, gaps[first]);
            for (i, &g) in gaps[..segments.len()].iter().enumerate() {
                if i != first {
                    consider(i, g);
                }
            }
        }
        best.map(|e| EnvironmentClearance {
            distance: e.distance.sqrt(),
            ..e
        })
    }
}

/// The smallest distance over the given `pairs` of `segments` (ties: the first pair in
/// `pairs`), with each segment's direction and inverse squared length computed once per pose
/// rather than once per pair (the divisions dominate a pair's cost).
fn closest_pair(segments: &[CableSegment], pairs: &[(usize, usize)]) -> Option<Clearance> {
    let mut stack = [Prepared::default(); STACK_CABLES];
    let mut heap = Vec::new();
    let prepared: &mut [Prepared] = if segments.len() <= STACK_CABLES {
        &mut stack[..segments.len()]
    } else {
        heap.resize(segments.len(), Prepared::default());
        &mut heap
    };
    for (p, s) in prepared.iter_mut().zip(segments) {
        *p = Prepared::of(s);
    }
    let mut best: Option<(f64, (usize, usize))> = None;
    if prepared.iter().all(|p| p.squared > 0.0) {
        // Four pairs at a time, branch-free, in lanes the compiler vectorizes.
        for chunk in pairs.chunks(LANES) {
            let d = lane_distances(prepared, chunk);
            for (&pair, &d) in chunk.iter().zip(&d) {
                if best.is_none_or(|(c, _)| d < c) {
                    best = Some((d, pair));
                }
            }
        }
    } else {
        for &(i, j) in pairs {
            let d = prepared_distance(&prepared[i], &prepared[j]);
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

/// Pairs measured together by [`lane_distances`].
const LANES: usize = 4;

/// [`prepared_distance`] of up to [`LANES`] pairs of segments of nonzero length at once (a
/// short chunk repeats its last pair), as lanes of arrays with no branch: Ericson's clamping
/// written as selects. With `t` clamped to `t_c ∈ {0, 1}`, `(b t_c − c) / a` is exactly the
/// `−c / a` or `(b − c) / a` of the branching form, and each lane does the same operations in
/// the same order, so both give the same bits (held by a test). A branch here is
/// mispredicted about every other pair (where `t` falls is data-dependent); lanes trade
/// those stalls for computing both sides.
#[inline(always)]
fn lane_distances(prepared: &[Prepared], chunk: &[(usize, usize)]) -> [f64; LANES] {
    let lane = |k: usize| chunk[k.min(chunk.len() - 1)];
    let mut r = [[0.0; LANES]; 3];
    let mut d1 = [[0.0; LANES]; 3];
    let mut d2 = [[0.0; LANES]; 3];
    let (mut a, mut e, mut inv_a, mut inv_e) =
        ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for k in 0..LANES {
        let (i, j) = lane(k);
        let (one, two) = (&prepared[i], &prepared[j]);
        for x in 0..3 {
            r[x][k] = one.start[x] - two.start[x];
            d1[x][k] = one.direction[x];
            d2[x][k] = two.direction[x];
        }
        (a[k], e[k], inv_a[k], inv_e[k]) = (one.squared, two.squared, one.inverse, two.inverse);
    }
    let dot = |u: &[[f64; LANES]; 3], v: &[[f64; LANES]; 3], k: usize| {
        u[0][k] * v[0][k] + u[1][k] * v[1][k] + u[2][k] * v[2][k]
    };
    let mut out = [0.0; LANES];
    for k in 0..LANES {
        let (b, c, f) = (dot(&d1, &d2, k), dot(&d1, &r, k), dot(&d2, &r, k));
        let denominator = a[k] * e[k] - b * b;
        let free = unit_clamp((b * f - c * e[k]) / denominator);
        let s = if denominator > 1e-14 * a[k] * e[k] {
            free
        } else {
            0.0
        };
        let t = (b * s + f) * inv_e[k];
        let clamped = unit_clamp(t);
        let again = unit_clamp((b * clamped - c) * inv_a[k]);
        let s = if t == clamped { s } else { again };
        let gap = [
            r[0][k] + d1[0][k] * s - d2[0][k] * clamped,
            r[1][k] + d1[1][k] * s - d2[1][k] * clamped,
            r[2][k] + d1[2][k] * s - d2[2][k] * clamped,
        ];
        out[k] = gap[0] * gap[0] + gap[1] * gap[1] + gap[2] * gap[2];
    }
    out
}

/// A segment as the pair distance reads it: start, direction, its squared length and that
/// length's inverse (0 for a point).
#[derive(Debug, Clone, Copy, Default)]
struct Prepared {
    start: Vector3<f64>,
    direction: Vector3<f64>,
    squared: f64,
    inverse: f64,
}

impl Prepared {
    fn of(s: &CableSegment) -> Prepared {
        let direction = s.end - s.start;
        let squared = direction.norm_squared();
        Prepared {
            start: s.start,
            direction,
            squared,
            inverse: if squared > 0.0 { 1.0 / squared } else { 0.0 },
        }
    }
}

/// [`closest`]'s squared distance with the per-segment quantities given (the same clamping,
/// divisions by a segment's squared length replaced by its inverse).
fn prepared_distance(one: &Prepared, two: &Prepared) -> f64 {
    let (d1, d2) = (&one.direction, &two.direction);
    let r = one.start - two.start;
    let (a, e, f) = (one.squared, two.squared, d2.dot(&r));
    let (s, t) = if a == 0.0 && e == 0.0 {
        (0.0, 0.0)
    } else if a == 0.0 {
        (0.0, (f * two.inverse).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e == 0.0 {
            ((-c * one.inverse).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(d2);
            let denominator = a * e - b * b;
            let s = if denominator > 1e-14 * a * e {
                ((b * f - c * e) / denominator).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = (b * s + f) * two.inverse;
            if t < 0.0 {
                ((-c * one.inverse).clamp(0.0, 1.0), 0.0)
            } else if t > 1.0 {
                (((b - c) * one.inverse).clamp(0.0, 1.0), 1.0)
            } else {
                (s, t)
            }
        }
    };
    (r + d1 * s - d2 * t).norm_squared()
}

/// `x` clamped to [0, 1] by two comparisons, which compile to `maxsd`/`minsd` in the lanes
/// (`f64::clamp` also carries a NaN through, at the price of extra instructions). A NaN
/// becomes 0: one arises only from a zero denominator, whose value the lanes' select drops;
/// for every other value it is `f64::clamp`.
#[inline(always)]
fn unit_clamp(x: f64) -> f64 {
    let x = if x > 0.0 { x } else { 0.0 };
    if x < 1.0 {
        x
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prepared_distance_is_the_plain_one() {
        // Multiplying by an inverse instead of dividing changes the last bits only: 1e-12 of
        // the segments' size, on random segments, parallel ones and points.
        let mut state = 0x51_7cc1_b727_220au64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let mut cases = Vec::new();
        for _ in 0..2000 {
            let v = |next: &mut dyn FnMut() -> f64| Vector3::new(next(), next(), next());
            cases.push((v(&mut next), v(&mut next), v(&mut next), v(&mut next)));
        }
        let (p, q) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0));
        cases.push((p, q, p + Vector3::z(), q + Vector3::z()));
        cases.push((p, p, q, q));
        cases.push((p, p, q, q * 3.0));
        for (p1, q1, p2, q2) in cases {
            let plain = closest(&p1, &q1, &p2, &q2).0;
            let one = Prepared::of(&CableSegment { start: p1, end: q1 });
            let two = Prepared::of(&CableSegment { start: p2, end: q2 });
            let fast = prepared_distance(&one, &two);
            if one.squared > 0.0 && two.squared > 0.0 {
                // The lanes are the branching form written as selects: the same bits, in
                // every lane of a chunk.
                let both = [one, two];
                let lanes = lane_distances(&both, &[(0, 1), (0, 1), (0, 1)]);
                assert!(
                    lanes.iter().all(|d| d.to_bits() == fast.to_bits()),
                    "{lanes:?} vs {fast}"
                );
            }
            assert!(
                (plain.sqrt() - fast.sqrt()).abs() <= 1e-12 * 8.0,
                "{plain} vs {fast}"
            );
        }
    }
}
