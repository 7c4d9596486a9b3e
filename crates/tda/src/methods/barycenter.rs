//! The barycenter of the feasible set `P = {λ : f_min ≤ f_p + N λ ≤ f_max}` (Gouttefarde,
//! Lamaury, Reichert & Bruckmann, "A versatile tension distribution algorithm for n-DOF
//! parallel robots driven by n + 2 cables", *IEEE Transactions on Robotics* 31(6), 2015, for
//! redundancy 2; Lamaury & Gouttefarde, CableCon 2012, for the vertex construction), for any
//! redundancy r from 1 to [`polytope::MAX_REDUNDANCY`] (7 to 12 cables):
//!
//! - `variant: centroid` (default): the centroid of P: for r = 1 P is a segment and this is
//!   its midpoint; for r = 2 P is a convex polygon and this is its area centroid; for r ≥ 3 it
//!   is P's volume centroid.
//! - `variant: vertex-mean`: the mean of P's vertices (Mikelsons, Bruckmann, Hiller & Schramm,
//!   ICRA 2008; WireX's "weightedSum"): the same point for r = 1, another interior point of P
//!   otherwise.
//!
//! Both are exact (no iteration), unique, continuous in the pose where P keeps its vertex
//! count (the vertex mean jumps when a vertex appears or vanishes; the centroid does not),
//! and admissible exactly where the pose is in the static workspace (P non-empty), which the
//! test suite checks against the static-workspace test. Per-pose outputs: P's vertex count and
//! its measure (length for r = 1, area for r = 2, r-volume above).
//!
//! Paths: r = 1 the interval of λ in closed form; r = 2 the clipped polygon of
//! `solvers::planar` on arrays; r ≥ 3 the feasibility simplex for a point of P (or the verdict
//! that P is empty), the exact vertex enumeration by pivoting from it and the cone
//! decomposition of `solvers::polytope`, whose growth with r sets the largest redundancy (its
//! module says why 6); the iterations reported are the bases the pivoting visited. A P of
//! lower dimension than r (a pose on the static workspace's boundary) has measure 0, and its
//! vertex mean is the centre. The tests hold each path to another: the polygon and the segment
//! to the enumeration, the pivoting to the exhaustive enumeration, both to known shapes and
//! the volumes to Monte-Carlo integration.

use crate::method::{
    resolve_params, Choice, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, OutputInfo,
    ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::solvers::{nullspace, planar, polytope};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `barycenter` family (no parameters).
pub struct BarycenterFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "barycenter",
    title: "barycenter",
    summary: "centroid (or vertex mean) of the feasible set f_min <= f_p + N lambda <= f_max: a segment's midpoint for 7 cables, a polygon's area centroid for 8, a polytope's volume centroid for 9 to 12",
    params: &[ParamInfo {
        name: "variant",
        summary: "centroid: the segment's midpoint, the polygon's area centroid or the polytope's volume centroid; vertex-mean: the mean of the vertices",
        kind: ParamKind::Word(&[
            Choice {
                value: "centroid",
                label: "",
            },
            Choice {
                value: "vertex-mean",
                label: "vertex mean",
            },
        ]),
        default: Some("centroid"),
        id_style: IdStyle::ValueUnlessDefault,
        examples: &[],
    }],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: Some("for 7 and 8 cables the feasible set is a segment or a polygon, found in closed form. For 9 to 12 cables it is a polytope of dimension r = n - 6 (up to 6) bounded by 2n limits, and its exact volume centroid needs every vertex (enumerated by pivoting from a point of it) and then a cone decomposition over its whole face lattice (Cohen and Hickey, J. ACM 1979), whose size grows with the vertex count: milliseconds per solve at r = 6. Lasserre's recursion over facets (J. Optim. Theory Appl. 1983) visits the same lattice. Lawrence's signed decomposition (Math. Comp. 1991) sums one term per vertex instead, but needs a simple polytope (on a symmetric robot's planes of symmetry two cables bound the same facet, and P is not simple there) and loses digits to cancellation (Bueler, Enge and Fukuda's comparison, 2000); randomized volume algorithms are only approximate. The vertex mean (variant vertex-mean) needs the vertices alone."),
    outputs: &[
        OutputInfo {
            name: "feasible_vertices",
            unit: "count",
            summary: "vertices of the feasible set P (2 for a segment, 1 when it is a point); null when it is empty",
        },
        OutputInfo {
            name: "feasible_measure",
            unit: "force^r",
            summary: "length (r = 1), area (r = 2) or r-volume of P in the nullspace coordinates λ (an orthonormal basis, so they are those of the set of admissible tensions); null when it is empty",
        },
    ],
};

impl MethodFamily for BarycenterFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let vertex_mean = values.word("variant") == "vertex-mean";
        Ok(Box::new(Barycenter {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            vertex_mean,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        ["centroid", "vertex-mean"]
            .into_iter()
            .map(|v| ParamMap::from([("variant".to_string(), ParamValue::Text(v.into()))]))
            .collect()
    }
}

/// The barycenter method.
#[derive(Debug, Clone)]
pub struct Barycenter {
    meta: MethodMeta,
    vertex_mean: bool,
}

/// The polygon's corners: its vertices without the repeats clipping can leave (consecutive
/// vertices closer than 1e-12 of the polygon's size) and without the points on an edge that
/// are no corner (where a limit is repeated, as at a symmetric robot's symmetric poses where
/// two cables have the same row of N, the second cut passes along an edge and can split it;
/// the turn there is below 1e-9 rad), so that counting and averaging see each corner once.
fn distinct(vertices: &[[f64; 2]], out: &mut Vec<[f64; 2]>) {
    let size = vertices
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |acc, c| acc.max(c.abs()))
        .max(f64::MIN_POSITIVE);
    let close =
        |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) <= 1e-12 * size;
    out.clear();
    for v in vertices {
        if out.last().is_none_or(|last| !close(last, v)) {
            out.push(*v);
        }
    }
    if out.len() > 1 && close(&out[0], &out[out.len() - 1]) {
        out.pop();
    }
    let mut k = 0;
    while out.len() > 2 && k < out.len() {
        let n = out.len();
        let (a, b, c) = (out[(k + n - 1) % n], out[k], out[(k + 1) % n]);
        let (u, v) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
        let turn = u[0] * v[1] - u[1] * v[0];
        if turn.abs() <= 1e-9 * u[0].hypot(u[1]) * v[0].hypot(v[1]) {
            out.remove(k);
        } else {
            k += 1;
        }
    }
}

thread_local! {
    /// The distinct vertices of the last polygon, reused across solves: one allocation per
    /// thread instead of one per pose (the per-pose `Vec` cost this method about 7 % of its
    /// instructions).
    static VERTICES: std::cell::RefCell<Vec<[f64; 2]>> = const { std::cell::RefCell::new(Vec::new()) };
}

impl TensionDistribution for Barycenter {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        if self.vertex_mean {
            "tensions at the mean of the feasible set's vertices (7 to 12 cables)".into()
        } else {
            "tensions at the centroid of the feasible set: segment midpoint, polygon area centroid or polytope volume centroid (7 to 12 cables)".into()
        }
    }

    fn guarantees(&self) -> Constraint {
        Constraint::Box
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        let most = 6 + polytope::MAX_REDUNDANCY;
        if (7..=most).contains(&cables) {
            Ok(())
        } else {
            Err(format!(
                "the barycenter needs redundancy 1 to {} (7 to {most} cables), this robot has {cables}",
                polytope::MAX_REDUNDANCY
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let Some(ns) = problem.nullspace() else {
            return Solution::failed(n, Status::RankDeficient, 0);
        };
        // Redundancy 1 is exactly the 7-cable case, which always has the array form.
        if let Some(seg) = problem.segment() {
            return match seg.interval(true, 0.0) {
                None => {
                    let mut s = Solution::failed(n, Status::Infeasible, n as u32);
                    s.outputs = vec![f64::NAN, f64::NAN];
                    s
                }
                Some((lo, hi)) => {
                    let mut s = Solution::solved_from(&seg.tensions(0.5 * (lo + hi)), n as u32);
                    let vertices = if hi > lo { 2.0 } else { 1.0 };
                    s.outputs = vec![vertices, hi - lo];
                    s
                }
            };
        }
        if ns.redundancy() > 2 {
            return self.solve_polytope(problem, ns);
        }
        // Redundancy 2 is exactly the 8-cable case, which always has the array form.
        let Some(pl) = problem.planar() else {
            return Solution::failed(n, Status::Unsupported, 0);
        };
        let limits = pl.limits(true, 0.0);
        // A box-limited λ satisfies ‖λ‖ = ‖f − f_p‖ ≤ √m · max|h|: the square contains it.
        let factor = 2.0 * (limits.len() as f64).sqrt();
        let clipped = limits.len() as u32;
        match planar::polygon(&limits, &[0.0; planar::CABLES], factor) {
            None => {
                let mut s = Solution::failed(n, Status::Infeasible, clipped);
                s.outputs = vec![f64::NAN, f64::NAN];
                s
            }
            Some(poly) => VERTICES.with_borrow_mut(|buffer| {
                distinct(poly.vertices(), buffer);
                let vertices = buffer.as_slice();
                let mean = || {
                    let k = vertices.len() as f64;
                    let sx: f64 = vertices.iter().map(|v| v[0]).sum();
                    let sy: f64 = vertices.iter().map(|v| v[1]).sum();
                    [sx / k, sy / k]
                };
                // A degenerate (zero-area) polygon: its vertex mean is the only sensible centre.
                let centre = if self.vertex_mean {
                    mean()
                } else {
                    poly.centroid().unwrap_or_else(mean)
                };
                let mut s = Solution::solved_from(&pl.tensions(centre), clipped);
                s.outputs = vec![vertices.len() as f64, shoelace_area(vertices)];
                s
            }),
        }
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}

impl Barycenter {
    /// Redundancy 3 and above: the explicit polytope's volume centroid or vertex mean.
    fn solve_polytope(&self, problem: &Problem, ns: &crate::Nullspace) -> Solution {
        let n = problem.cable_count();
        // A point of P from the exact feasibility simplex (microseconds): an empty P is
        // settled there, and the vertex enumeration pivots from that point along P's edges.
        // Should the simplex or the pivoting not conclude, the exhaustive enumeration decides.
        let mut limits = nullspace::Limits::default();
        limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, 0.0);
        limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, 0.0);
        let (a, b) = (ns.particular.as_slice(), &ns.basis);
        let (lo, hi) = (problem.f_min.as_slice(), problem.f_max.as_slice());
        let polytope = match nullspace::feasible_point(&limits, ns.redundancy(), problem.settings())
        {
            Some(Err(pivots)) => {
                let mut s = Solution::failed(n, Status::Infeasible, pivots);
                s.outputs = vec![f64::NAN, f64::NAN];
                return s;
            }
            Some(Ok((start, _))) => match polytope::Polytope::from_point(a, b, lo, hi, &start) {
                Ok(p) => Ok(Some(p)),
                Err(_) => polytope::Polytope::new(a, b, lo, hi),
            },
            None => polytope::Polytope::new(a, b, lo, hi),
        };
        match polytope {
            Err(_) => Solution::failed(n, Status::Unsupported, 0),
            Ok(None) => {
                let mut s = Solution::failed(n, Status::Infeasible, 0);
                s.outputs = vec![f64::NAN, f64::NAN];
                s
            }
            Ok(Some(p)) => {
                let (volume, centroid) = p.volume_and_centroid();
                let centre = if self.vertex_mean {
                    p.vertex_mean()
                } else {
                    centroid
                };
                let lambda = DVector::from_vec(centre);
                let iterations = u32::try_from(p.candidates_examined()).unwrap_or(u32::MAX);
                let mut s = Solution::solved(ns.tensions(&lambda), iterations);
                s.outputs = vec![p.vertex_count() as f64, volume];
                s
            }
        }
    }
}

/// The area of a simple polygon by the shoelace formula (vertices in order, either sense).
fn shoelace_area(vertices: &[[f64; 2]]) -> f64 {
    let k = vertices.len();
    let twice: f64 = (0..k)
        .map(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % k]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    0.5 * twice.abs()
}

#[cfg(test)]
mod tests {
    use super::shoelace_area;

    #[test]
    fn shoelace_area_of_known_shapes() {
        // A 2 × 3 rectangle and a right triangle with legs 4 and 5, both senses.
        let rect = [[0.0, 0.0], [2.0, 0.0], [2.0, 3.0], [0.0, 3.0]];
        assert_eq!(shoelace_area(&rect), 6.0);
        let tri = [[1.0, 1.0], [1.0, 6.0], [5.0, 1.0]];
        assert_eq!(shoelace_area(&tri), 10.0);
        assert_eq!(shoelace_area(&[[0.0, 0.0], [1.0, 1.0]]), 0.0);
    }
}
