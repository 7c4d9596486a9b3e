//! The wrench-feasible workspace: Bosscher, Riechel & Ebert-Uphoff, "Wrench-feasible
//! workspace generation for cable-driven robots", *IEEE Transactions on Robotics* 22(5), 2006;
//! Gouttefarde, Daney & Merlet, "Interval-analysis-based determination of the wrench-feasible
//! workspace of parallel cable-driven robots", *IEEE Transactions on Robotics* 27(1), 2011.
//!
//! A pose is in it iff every wrench w of the required set is feasible: some f with
//! `f_min ≤ f ≤ f_max` (relaxed by the tolerance, as the static-workspace test) has `W f = w`.
//! The feasible wrenches `W·[f_min, f_max]` form a convex set (a zonotope), so a convex
//! required set is inside it iff its vertices are: the test runs one exact feasibility test per
//! vertex of the experiment's `wrench_set` (64 for a 6-D box), stopping at the first that
//! fails. Without a wrench set the set is the single required wrench and this is the static
//! workspace (paper Eq. 9), which the test suite checks pose by pose.
//!
//! `solver: auto`: per vertex, the particular solution `W⁺ w` from one Cholesky factorization
//! of `W Wᵀ` per pose, then the feasible polygon of the nullspace (8 cables, on the stack) or
//! the exact simplex (other redundancy); `solver: general` (and rank-deficient poses): a
//! Clarabel LP per vertex. A workspace analysis: rows carry no tensions; `admissible` is
//! membership, and iterations count the vertices tested.

use crate::method::{
    resolve_params, solver_param, FamilyRole, FamilySpec, MethodFamily, MethodMeta, OutputInfo,
    ParamError, ParamMap, ParamValue,
};
use crate::solvers::{general, nullspace, planar};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DVector, Matrix6, Vector6};

/// The `wrench-feasible` family.
pub struct WrenchFeasibleFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "wrench-feasible",
    title: "wrench-feasible workspace",
    summary: "is every wrench of the experiment's wrench_set (its vertices) feasible with f_min <= f <= f_max? Without a set, the static workspace",
    params: &[solver_param("auto: polygon (8 cables) or exact simplex per vertex; general: a Clarabel LP per vertex")],
    role: FamilyRole::Workspace,
    sweep: None,
    cost: None,
    outputs: &[OutputInfo {
        name: "feasible_wrench_vertices",
        unit: "count",
        summary: "vertices of the required wrench set found feasible before the first that is not (all of them inside the workspace); null when the pose has no wrench matrix",
    }],
};

impl MethodFamily for WrenchFeasibleFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let general = values.word("solver") == "general";
        Ok(Box::new(WrenchFeasible {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            general,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        ["auto", "general"]
            .into_iter()
            .map(|v| ParamMap::from([("solver".to_string(), ParamValue::Text(v.into()))]))
            .collect()
    }
}

/// One variant of the test.
#[derive(Debug, Clone)]
pub struct WrenchFeasible {
    meta: MethodMeta,
    general: bool,
}

/// Whether wrench `w` is feasible at this pose, with the work done; `None` when the fast path
/// has no verdict (the caller then asks Clarabel).
fn fast(
    problem: &Problem,
    chol: &nalgebra::Cholesky<f64, nalgebra::U6>,
    w: &nalgebra::Vector6<f64>,
) -> Option<(bool, u32)> {
    let ns = problem.nullspace()?;
    // W⁺ w = Wᵀ (W Wᵀ)⁻¹ w: the particular solution of this wrench (the basis is shared).
    let particular = problem.w.tr_mul(&chol.solve(w));
    let tol = problem.tolerance;
    if let Some(pl) = problem.planar() {
        let mut p = [0.0; planar::CABLES];
        p.copy_from_slice(particular.as_slice());
        return Some(planar::strips_feasible(&pl.strips_about(&p, tol)));
    }
    let mut limits = nullspace::Limits::default();
    limits.push_lower(&particular, &ns.basis, &problem.f_min, tol);
    limits.push_upper(&particular, &ns.basis, &problem.f_max, tol);
    nullspace::feasible(&limits, ns.redundancy(), problem.settings())
}

/// The test of every wrench of `vertices` at `problem`'s pose (each as `W f` must equal it),
/// stopping at the first that is not feasible: `solved` (inside, no tensions) or `infeasible`,
/// with the vertices found feasible as the one output and the work done as iterations.
/// `general` takes the Clarabel path for every vertex.
pub(crate) fn all_feasible(
    problem: &Problem,
    vertices: &[Vector6<f64>],
    general: bool,
) -> Solution {
    let n = problem.cable_count();
    // One factorization of W Wᵀ per pose, shared by every vertex (not per vertex).
    let gram: Matrix6<f64> = &problem.w * problem.w.transpose();
    let chol = (!general).then(|| gram.cholesky()).flatten();
    let mut work = 0u32;
    for (k, w) in vertices.iter().enumerate() {
        let verdict = chol.as_ref().and_then(|c| fast(problem, c, w));
        let (feasible, steps) = match verdict {
            Some(verdict) => verdict,
            None => {
                let mut one = problem.clone();
                one.wrench = *w;
                let (status, steps) = general::feasibility(&one, problem.tolerance);
                match status {
                    Status::Solved | Status::AlmostSolved => (true, steps),
                    Status::Infeasible => (false, steps),
                    other => {
                        let mut s = Solution::failed(n, other, work + steps);
                        s.outputs = vec![k as f64];
                        return s;
                    }
                }
            }
        };
        work += steps;
        if !feasible {
            let mut s = Solution::failed(n, Status::Infeasible, work);
            s.outputs = vec![k as f64];
            return s;
        }
    }
    // Inside: `solved`, with no tensions (a workspace analysis).
    let mut s = Solution::failed(n, Status::Solved, work);
    s.outputs = vec![vertices.len() as f64];
    s
}

impl TensionDistribution for WrenchFeasible {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!(
            "is every vertex of the required wrench set feasible with the limits ({} path)?",
            if self.general { "Clarabel" } else { "auto" }
        )
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 6 {
            Ok(())
        } else {
            Err(format!("{cables} cables cannot balance a 6-D wrench"))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        all_feasible(problem, problem.wrench_set(), self.general)
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
