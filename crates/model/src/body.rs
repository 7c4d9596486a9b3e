//! Solid bodies the cables must not pass through: the platform as the convex hull of its
//! vertices (platform frame), and boxes of the environment (world frame, axis-aligned).
//!
//! # The platform's hull
//! A body of at most [`MAX_BODY_VERTICES`] vertices has its facets found once, at validation,
//! by the brute-force definition of a facet plane: a plane through three vertices with every
//! vertex on one side (within `1e-9` of the body's size), coplanar duplicates merged. Each
//! facet is stored as an outward unit normal `n` and offset `h` (`n·x ≤ h` inside). A body
//! without volume (all vertices within the tolerance of one plane) is refused: a flat plate is
//! given a thickness.
//!
//! # A segment and a box
//! The squared distance from `P(s) = p + s d`, `s ∈ [0, 1]`, to the box `[lo, hi]` is
//! `Σ_k max(lo_k − x_k(s), 0, x_k(s) − hi_k)²`: a sum of quadratics in `s` whose active terms
//! change only where a coordinate crosses a face (at most six breakpoints). On each piece
//! between breakpoints it is one quadratic, minimized in closed form and clamped to the
//! piece; the smallest piece minimum is the exact distance (zero when the segment enters the
//! box).
//!
//! # A body and a box
//! The distance from the platform's hull (its vertices moved to the pose) to a box is found by
//! the Gilbert–Johnson–Keerthi iteration on the two support functions
//! ([`crate::convex_distance`]): the hull's is its vertex farthest along a direction, the box's
//! the corner of the direction's signs.

use crate::ModelError;
use nalgebra::Vector3;

/// The largest number of vertices a platform body may have (the hull's brute force is
/// `O(v⁴)` at validation).
pub const MAX_BODY_VERTICES: usize = 64;

/// One facet of a convex body: the points `x` with `normal · x = offset`, the body on the side
/// `normal · x ≤ offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Facet {
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// The plane's offset along the normal.
    pub offset: f64,
}

impl Facet {
    /// Signed distance of `x` from the plane, positive outside the body.
    pub fn signed_distance(&self, x: &Vector3<f64>) -> f64 {
        self.normal.dot(x) - self.offset
    }
}

/// The platform's solid body: the convex hull of its vertices, platform frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PlatformBody {
    vertices: Vec<Vector3<f64>>,
    facets: Vec<Facet>,
    tolerance: f64,
}

impl PlatformBody {
    /// The hull of `vertices` (4 to [`MAX_BODY_VERTICES`] finite points that span a volume).
    pub fn new(vertices: Vec<Vector3<f64>>) -> Result<PlatformBody, ModelError> {
        let bad = |reason: String| Err(ModelError::BadBody(reason));
        if vertices.len() < 4 || vertices.len() > MAX_BODY_VERTICES {
            return bad(format!(
                "{} vertices given; a body has 4 to {MAX_BODY_VERTICES}",
                vertices.len()
            ));
        }
        if let Some(k) = vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return bad(format!("vertex {} is not finite", k + 1));
        }
        let size = vertices
            .iter()
            .flat_map(|a| vertices.iter().map(move |b| (a - b).norm()))
            .fold(0.0, f64::max);
        let tolerance = 1e-9 * size.max(f64::MIN_POSITIVE);
        let facets = hull_facets(&vertices, tolerance);
        if facets.len() < 4 {
            return bad(
                "its vertices lie in one plane (a body without volume): give the plate a thickness"
                    .into(),
            );
        }
        Ok(PlatformBody {
            vertices,
            facets,
            tolerance,
        })
    }

    /// The vertices as given.
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// The hull's facets.
    pub fn facets(&self) -> &[Facet] {
        &self.facets
    }

    /// The distance below which a point counts as on the hull's surface (1e-9 of its size).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest signed facet distance of `x`: ≤ 0 inside, 0 on the surface, > 0 outside
    /// (for a point outside, a lower bound of its distance to the body).
    pub fn outside_by(&self, x: &Vector3<f64>) -> f64 {
        self.facets
            .iter()
            .map(|f| f.signed_distance(x))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The facets whose plane passes through `x` (within the tolerance).
    pub fn facets_at(&self, x: &Vector3<f64>) -> Vec<Facet> {
        self.facets
            .iter()
            .filter(|f| f.signed_distance(x).abs() <= self.tolerance)
            .copied()
            .collect()
    }
}

/// The facet planes of the hull of `vertices` by their definition (module documentation).
fn hull_facets(vertices: &[Vector3<f64>], tolerance: f64) -> Vec<Facet> {
    let mut facets: Vec<Facet> = Vec::new();
    let n = vertices.len();
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let normal = (vertices[j] - vertices[i]).cross(&(vertices[k] - vertices[i]));
                let length = normal.norm();
                // Three (nearly) collinear vertices define no plane.
                if !(length > tolerance * (vertices[j] - vertices[i]).norm()) {
                    continue;
                }
                let mut facet = Facet {
                    normal: normal / length,
                    offset: (normal / length).dot(&vertices[i]),
                };
                let distances = vertices.iter().map(|v| facet.signed_distance(v));
                let (low, high) =
                    distances.fold((0.0f64, 0.0f64), |(lo, hi), d| (lo.min(d), hi.max(d)));
                if high > tolerance && low < -tolerance {
                    continue;
                }
                if high > tolerance {
                    facet = Facet {
                        normal: -facet.normal,
                        offset: -facet.offset,
                    };
                } else if low >= -tolerance {
                    // Every vertex on the plane: a flat body, which has no facets.
                    return Vec::new();
                }
                let duplicate = facets.iter().any(|f| {
                    (f.normal - facet.normal).norm() <= 1e-9
                        && (f.offset - facet.offset).abs() <= tolerance
                });
                if !duplicate {
                    facets.push(facet);
                }
            }
        }
    }
    facets
}

/// An axis-aligned box of the environment, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// The corner of smallest coordinates.
    pub min: Vector3<f64>,
    /// The corner of largest coordinates.
    pub max: Vector3<f64>,
}

impl Obstacle {
    /// Checks that the corners are finite and ordered (`min ≤ max` on every axis).
    pub fn validate(&self, index: usize) -> Result<(), ModelError> {
        for k in 0..3 {
            let (lo, hi) = (self.min[k], self.max[k]);
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(ModelError::BadObstacle {
                    obstacle: index + 1,
                    reason: "a corner is not finite".into(),
                });
            }
            if lo > hi {
                return Err(ModelError::BadObstacle {
                    obstacle: index + 1,
                    reason: format!(
                        "min.{} = {lo} is above max.{} = {hi}",
                        ['x', 'y', 'z'][k],
                        ['x', 'y', 'z'][k]
                    ),
                });
            }
        }
        Ok(())
    }

    /// A corner of the box farthest along `u` (its support point).
    pub fn support(&self, u: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|k, _| if u[k] > 0.0 { self.max[k] } else { self.min[k] })
    }

    /// The squared distance from the convex hull of `points` (world frame, at least one) to
    /// this box, zero when they meet (module documentation). First the vertex nearest the
    /// box, `a`, with `b` its projection on the box: if no point lies below `a` along
    /// `n = a − b` (`n·p ≥ n·a`, to 1e-12 of the sizes), the plane through `b` normal to `n`
    /// separates the bodies at `‖n‖`, which is then the distance (the pair `a, b` meets the
    /// optimality conditions of both sets); otherwise the iteration decides.
    pub fn squared_distance_to_hull(&self, points: &[Vector3<f64>]) -> f64 {
        let project = |p: &Vector3<f64>| p.sup(&self.min).inf(&self.max);
        let (mut nearest, mut at) = (f64::INFINITY, 0);
        for (i, p) in points.iter().enumerate() {
            let d = (p - project(p)).norm_squared();
            if d < nearest {
                (nearest, at) = (d, i);
            }
        }
        if nearest == 0.0 {
            return 0.0;
        }
        let (lo, hi) = points
            .iter()
            .fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let size = (hi - lo).amax();
        let a = points[at];
        let n = a - project(&a);
        let level = n.dot(&a) - 1e-12 * size.max((self.max - self.min).amax()) * n.norm();
        if points.iter().all(|p| n.dot(p) >= level) {
            return nearest;
        }
        self.squared_distance_to_convex(
            |u| points[farthest_along(points, u)],
            &(0.5 * (lo + hi)),
            size,
        )
    }

    /// The squared distance from a convex body given by its support function (a point of it
    /// farthest along a direction), a point near its middle and its size, to this box; zero
    /// when they meet.
    pub fn squared_distance_to_convex(
        &self,
        support: impl Fn(&Vector3<f64>) -> Vector3<f64>,
        middle: &Vector3<f64>,
        size: f64,
    ) -> f64 {
        // The size that scales "touching": the larger of the box's and the body's.
        let scale = (self.max - self.min).amax().max(size);
        let towards = middle - 0.5 * (self.min + self.max);
        crate::convex_distance::squared_distance(support, |u| self.support(u), &towards, scale)
    }

    /// The squared distance from the segment `p → q` to this box (module documentation).
    pub fn squared_distance_to_segment(&self, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
        let d = q - p;
        // Breakpoints: where a coordinate crosses a face, strictly inside (0, 1).
        let mut cuts = [0.0f64; 8];
        let mut count = 1;
        for k in 0..3 {
            if d[k] != 0.0 {
                for face in [self.min[k], self.max[k]] {
                    let s = (face - p[k]) / d[k];
                    if s > 0.0 && s < 1.0 {
                        cuts[count] = s;
                        count += 1;
                    }
                }
            }
        }
        cuts[count] = 1.0;
        count += 1;
        let cuts = &mut cuts[..count];
        // Insertion sort: at most eight values, already sorted at both ends.
        for k in 1..cuts.len() {
            let mut j = k;
            while j > 0 && cuts[j - 1] > cuts[j] {
                cuts.swap(j - 1, j);
                j -= 1;
            }
        }
        let mut best = f64::INFINITY;
        for piece in cuts.windows(2) {
            let (a, b) = (piece[0], piece[1]);
            let middle = 0.5 * (a + b);
            // The piece's quadratic A s² + B s + C: each axis outside the box at the piece's
            // middle contributes (x_k(s) − face)².
            let (mut qa, mut qb, mut qc) = (0.0, 0.0, 0.0);
            for k in 0..3 {
                let x = p[k] + middle * d[k];
                let face = if x < self.min[k] {
                    self.min[k]
                } else if x > self.max[k] {
                    self.max[k]
                } else {
                    continue;
                };
                let r = p[k] - face;
                qa += d[k] * d[k];
                qb += 2.0 * r * d[k];
                qc += r * r;
            }
            let s = if qa > 0.0 {
                (-qb / (2.0 * qa)).clamp(a, b)
            } else {
                a
            };
            let value = (qa * s * s + qb * s + qc).max(0.0);
            // The distance is convex in s: once a piece's minimum rises, the rest rise too.
            if value > best {
                break;
            }
            best = value;
        }
        best
    }
}

/// The index of the point of `points` (at least one) farthest along `u` (the first on ties).
pub fn farthest_along(points: &[Vector3<f64>], u: &Vector3<f64>) -> usize {
    let mut best = (points[0].dot(u), 0);
    for (i, p) in points.iter().enumerate().skip(1) {
        let along = p.dot(u);
        if along > best.0 {
            best = (along, i);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> PlatformBody {
        let mut v = Vec::new();
        for mask in 0..8 {
            v.push(Vector3::new(
                if mask & 1 == 0 { -1.0 } else { 1.0 },
                if mask & 2 == 0 { -2.0 } else { 2.0 },
                if mask & 4 == 0 { -0.5 } else { 0.5 },
            ));
        }
        PlatformBody::new(v).unwrap()
    }

    #[test]
    fn a_box_has_its_six_faces() {
        let body = cube();
        assert_eq!(body.facets().len(), 6, "{:?}", body.facets());
        for (axis, half) in [(0, 1.0), (1, 2.0), (2, 0.5)] {
            for sign in [-1.0, 1.0] {
                let mut normal = Vector3::zeros();
                normal[axis] = sign;
                assert!(
                    body.facets()
                        .iter()
                        .any(|f| (f.normal - normal).norm() < 1e-12
                            && (f.offset - half).abs() < 1e-12),
                    "face {normal} missing"
                );
            }
        }
        // A corner lies on three faces, the middle of an edge on two.
        assert_eq!(body.facets_at(&Vector3::new(1.0, 2.0, 0.5)).len(), 3);
        assert_eq!(body.facets_at(&Vector3::new(0.0, 2.0, 0.5)).len(), 2);
        assert!(body.outside_by(&Vector3::zeros()) < 0.0);
        assert!((body.outside_by(&Vector3::new(3.0, 0.0, 0.0)) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn flat_and_degenerate_bodies_are_refused() {
        let flat: Vec<Vector3<f64>> = (0..6)
            .map(|k| {
                let a = k as f64;
                Vector3::new(a.cos(), a.sin(), 0.3)
            })
            .collect();
        let err = PlatformBody::new(flat).unwrap_err().to_string();
        assert!(err.contains("one plane"), "{err}");
        assert!(PlatformBody::new(vec![Vector3::zeros(); 3]).is_err());
        let mut nan = cube().vertices().to_vec();
        nan[2].x = f64::NAN;
        assert!(PlatformBody::new(nan)
            .unwrap_err()
            .to_string()
            .contains("vertex 3"));
    }

    #[test]
    fn segment_box_distances_match_dense_sampling() {
        // The exact piecewise minimum against 20,001 samples of the segment: sampling can only
        // overestimate, by at most |d|·step (first order), so the tolerance is that bound.
        let obstacle = Obstacle {
            min: Vector3::new(-1.0, 0.0, 2.0),
            max: Vector3::new(0.5, 1.0, 3.0),
        };
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0
        };
        for _ in 0..300 {
            let p = Vector3::new(next(), next(), next() + 2.5);
            let q = Vector3::new(next(), next(), next() + 2.5);
            let exact = obstacle.squared_distance_to_segment(&p, &q).sqrt();
            let steps = 20_000;
            let sampled = (0..=steps)
                .map(|i| {
                    let x = p + (q - p) * (i as f64 / steps as f64);
                    let c =
                        x.zip_zip_map(&obstacle.min, &obstacle.max, |v, lo, hi| v.clamp(lo, hi));
                    (x - c).norm()
                })
                .fold(f64::INFINITY, f64::min);
            let bound = (q - p).norm() / steps as f64;
            assert!(
                exact <= sampled + 1e-12,
                "{exact} above the sampled {sampled}"
            );
            assert!(
                sampled - exact <= bound + 1e-12,
                "{exact} vs sampled {sampled}"
            );
        }
        // A segment through the box touches it; one along a face is at zero distance too.
        let through = obstacle.squared_distance_to_segment(
            &Vector3::new(-3.0, 0.5, 2.5),
            &Vector3::new(3.0, 0.5, 2.5),
        );
        assert_eq!(through, 0.0);
        let above = obstacle.squared_distance_to_segment(
            &Vector3::new(-3.0, 0.5, 4.0),
            &Vector3::new(3.0, 0.5, 4.0),
        );
        assert!((above - 1.0).abs() < 1e-12, "{above}");
    }
}
