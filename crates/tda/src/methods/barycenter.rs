//! The barycenter of the feasible tension polygon, for robots with redundancy 2
//! (in the spirit of Gouttefarde, Lamaury, Reichert & Bruckmann 2015).
//!
//! For n = 8 the admissible tensions `f_min ≤ f_p + N λ ≤ f_max` form a convex polygon in
//! λ ∈ R². This method returns the tensions at its area centroid: the point farthest "on
//! average" from every limit, continuous along trajectories, and admissible wherever the pose
//! is in the static workspace. (The cited paper also proposes vertex-weighted variants; this
//! is the plain area centroid.)

use crate::method::{
    resolve_params, FamilySpec, MethodFamily, MethodMeta, OutputInfo, ParamError, ParamMap,
};
use crate::solvers::planar;
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `barycenter` family (no parameters).
pub struct BarycenterFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "barycenter",
    title: "barycenter",
    summary: "centroid of the feasible tension polygon f_min <= f <= f_max (redundancy 2 only)",
    params: &[],
    sweep: None,
    outputs: &[
        OutputInfo {
            name: "polygon_vertices",
            unit: "1",
            summary: "vertices of the feasible tension polygon; null when it is empty",
        },
        OutputInfo {
            name: "polygon_area",
            unit: "force^2",
            summary: "area of the feasible tension polygon in the nullspace coordinates λ (an orthonormal basis, so areas are those of the tension plane); null when it is empty",
        },
    ],
};

impl MethodFamily for BarycenterFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        Ok(Box::new(Barycenter {
            meta: MethodMeta::new(&SPEC, values),
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }
}

/// The polygon-centroid method.
#[derive(Debug, Clone)]
pub struct Barycenter {
    meta: MethodMeta,
}

impl TensionDistribution for Barycenter {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        "tensions at the area centroid of the feasible polygon (n = 8)".into()
    }

    fn guarantees(&self) -> Constraint {
        Constraint::Box
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables == 8 {
            Ok(())
        } else {
            Err(format!(
                "the barycenter needs redundancy 2 (8 cables), this robot has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        if problem.nullspace().is_none() {
            return Solution::failed(n, Status::RankDeficient, 0);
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
            Some(poly) => {
                let vertices = poly.vertices();
                // A degenerate (zero-area) polygon: its vertex average is the only sensible centre.
                let centre = poly.centroid().unwrap_or_else(|| {
                    let k = vertices.len() as f64;
                    let sx: f64 = vertices.iter().map(|v| v[0]).sum();
                    let sy: f64 = vertices.iter().map(|v| v[1]).sum();
                    [sx / k, sy / k]
                });
                let tensions = DVector::from_row_slice(&pl.tensions(centre));
                let mut s = Solution::solved(tensions, clipped);
                s.outputs = vec![vertices.len() as f64, shoelace_area(vertices)];
                s
            }
        }
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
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
