//! The barycenter of the feasible tension polygon, for robots with redundancy 2
//! (in the spirit of Gouttefarde, Lamaury, Reichert & Bruckmann 2015).
//!
//! For n = 8 the admissible tensions `f_min ≤ f_p + N λ ≤ f_max` form a convex polygon in
//! λ ∈ R². This method returns the tensions at its area centroid: the point farthest "on
//! average" from every limit, continuous along trajectories, and admissible wherever the pose
//! is in the static workspace. (The cited paper also proposes vertex-weighted variants; this
//! is the plain area centroid.)

use crate::method::{MethodColumns, MethodFamily, ParamError, ParamInfo, ParamMap};
use crate::solvers::nullspace::{self, Limits};
use crate::{Constraint, Problem, Reference, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `barycenter` family (no parameters).
pub struct BarycenterFamily;

impl MethodFamily for BarycenterFamily {
    fn name(&self) -> &'static str {
        "barycenter"
    }

    fn summary(&self) -> &'static str {
        "centroid of the feasible tension polygon f_min <= f <= f_max (redundancy 2 only)"
    }

    fn params(&self) -> &'static [ParamInfo] {
        &[]
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        if let Some(name) = params.keys().next() {
            return Err(ParamError::UnknownParam {
                family: "barycenter",
                name: name.clone(),
                valid: "(none)".into(),
            });
        }
        Ok(Box::new(Barycenter))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }
}

/// The polygon-centroid method.
#[derive(Debug, Clone, Copy)]
pub struct Barycenter;

impl TensionDistribution for Barycenter {
    fn id(&self) -> &str {
        "barycenter"
    }

    fn describe(&self) -> String {
        "tensions at the area centroid of the feasible polygon (n = 8)".into()
    }

    fn columns(&self) -> MethodColumns {
        MethodColumns {
            objective: "barycenter",
            p: f64::NAN,
            constraint: Constraint::Box,
            reference: Reference::Mid,
            solver: "auto",
        }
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
        let Some(ns) = problem.nullspace() else {
            return Solution::failed(n, Status::RankDeficient, 0);
        };
        if ns.redundancy() != 2 {
            return Solution::failed(n, Status::Unsupported, 0);
        }
        let mut limits = Limits::default();
        limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, 0.0);
        limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, 0.0);
        let zero = DVector::zeros(2);
        let factor = 2.0 * (limits.len() as f64).sqrt();
        match nullspace::polygon(&limits, &zero, factor) {
            None => Solution::failed(n, Status::Infeasible, limits.len() as u32),
            Some(poly) => {
                // A degenerate (zero-area) polygon: its vertex average is the only sensible centre.
                let centre = poly.centroid().unwrap_or_else(|| {
                    let k = poly.vertices.len() as f64;
                    let sx: f64 = poly.vertices.iter().map(|v| v[0]).sum();
                    let sy: f64 = poly.vertices.iter().map(|v| v[1]).sum();
                    [sx / k, sy / k]
                });
                let lambda = DVector::from_column_slice(&centre);
                Solution::solved(ns.tensions(&lambda), limits.len() as u32)
            }
        }
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
