//! The static-workspace test as a registered family (paper Eq. 9): is there any f with
//! `f_min ≤ f ≤ f_max` (relaxed by the tolerance) and `W f = w`? The run's reference
//! workspace: every run computes it at every pose, first, and coverage is measured against it.
//!
//! A workspace analysis: rows carry no tensions; `solved` means inside (an LP that ends
//! almost solved counts as inside, as in `wrench-feasible`), `infeasible` outside. The test
//! itself is [`crate::static_workspace`]; the conformance suite checks it pose by pose against
//! every tension-distribution method (none may be admissible outside it) and against
//! `wrench-feasible` without a wrench set, which computes the same set another way.

use crate::method::{FamilyRole, FamilySpec, MethodFamily, MethodMeta, ParamError, ParamMap};
use crate::{
    resolve_params, static_workspace, Constraint, FeasibilityPath, Problem, Solution, Status,
    TensionDistribution,
};
use nalgebra::DVector;

/// The `static-workspace` family: no parameters, one variant, always run.
pub struct StaticWorkspaceFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "static-workspace",
    title: "static workspace",
    summary: "poses where some tensions within the limits balance the required wrench",
    params: &[],
    role: FamilyRole::Workspace,
    sweep: None,
    cost: None,
    outputs: &[],
};

impl MethodFamily for StaticWorkspaceFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        Ok(Box::new(StaticWorkspaceTest {
            meta: MethodMeta::new(&SPEC, values.into_values()),
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }

    fn counterpart(&self, _params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        Some(("wrench-feasible", ParamMap::new()))
    }

    fn always_runs(&self) -> bool {
        true
    }
}

/// The test.
#[derive(Debug, Clone)]
pub struct StaticWorkspaceTest {
    meta: MethodMeta,
}

impl TensionDistribution for StaticWorkspaceTest {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        "is there any f with f_min <= f <= f_max and W f = w? (static workspace)".into()
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, _cables: usize) -> Result<(), String> {
        Ok(())
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let ws = static_workspace(problem, FeasibilityPath::Auto);
        let status = match ws.status {
            Status::AlmostSolved => Status::Solved,
            other => other,
        };
        Solution::failed(problem.cable_count(), status, ws.iterations)
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
