//! The optimally-safe tension distribution: Borgstrom, Jordan, Sukhatme, Batalin & Kaiser,
//! "Rapid computation of optimally safe tension distributions for parallel cable-driven
//! robots", *IEEE Transactions on Robotics* 25(6), 2009.
//!
//! ```text
//!     maximize s   subject to   W f = w,   f ≥ f_min + s·1,   f ≤ f_max − α s·1
//! ```
//!
//! with α ≥ 0 (`alpha`, default 1: the margin to both limits is balanced). The optimum s* is
//! the largest uniform distance to the limits any equilibrium tension vector keeps. The pose is
//! admissible iff s* ≥ 0 (within the tolerance); the method still returns its optimum when
//! s* < 0 (tensions that violate the limits by as little as possible in this sense), so it
//! guarantees only `W f = w`. s* is the per-pose output `margin`.
//!
//! Claims, each tested against an independent computation: s* is the optimum of the LP (the
//! Clarabel LP in (f, s) of the `general` solver, and a dense scan of λ for 8 cables, agree on
//! it); with α = 1 and every cable sharing its limits, s* ≥ 0 exactly on the static workspace.
//! The optimal f is not unique in general (a face of optimal points), so answers are compared by
//! s*, never by tensions. Exact (a finite simplex), any redundancy.
//!
//! `solver: auto` solves the LP in the nullspace, `(λ, s)` with `f = f_p + N λ`, by the exact
//! simplex (for 7 cables, on the line of solutions: the lowest point of an envelope of lines,
//! `solvers::segment::max_margin`; for 8 cables, by the primal edge walk of
//! `solvers::planar::max_margin`, certified by its KKT conditions); rank-deficient poses and a
//! path without a verdict go to Clarabel, which `solver: general` forces.

use crate::method::{
    other_solver, resolve_params, solver_param, FamilyRole, FamilySpec, IdStyle, MethodFamily,
    MethodMeta, OutputInfo, ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::solvers::{general, nullspace, planar, segment};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `optimally-safe` family.
pub struct OptimallySafeFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "optimally-safe",
    title: "optimally safe",
    summary: "maximize the margin s with f >= f_min + s and f <= f_max - alpha s (Borgstrom et al. 2009); admissible iff s >= 0",
    params: &[
        ParamInfo {
            name: "alpha",
            summary: "weight of the margin to the upper limit (>= 0; 1 balances both limits)",
            kind: ParamKind::Number,
            default: Some("1"),
            id_style: IdStyle::NameValue,
            examples: &[],
        },
        solver_param("auto: exact simplex in the nullspace; general: Clarabel LP in (f, s)"),
    ],
    role: FamilyRole::Distribution,
    sweep: Some("alpha"),
    cost: None,
    outputs: &[OutputInfo {
        name: "margin",
        unit: "force",
        summary: "the optimal margin s*: the largest s with f_min + s <= f <= f_max - alpha s for some equilibrium f (negative outside the static workspace); null when the solve failed",
    }],
};

impl MethodFamily for OptimallySafeFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let mut values = resolve_params(&SPEC, params)?;
        let alpha = values
            .number("alpha")
            .filter(|a| a.is_finite() && *a >= 0.0)
            .ok_or_else(|| ParamError::BadValue {
                family: SPEC.name,
                name: "alpha",
                message: format!("`{}` must be a finite number >= 0", values.value("alpha")),
            })?;
        let general = values.word("solver") == "general";
        values.set("alpha", ParamValue::Number(alpha));
        Ok(Box::new(OptimallySafe {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            alpha,
            general,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        [0.0, 0.5, 1.0, 2.0]
            .into_iter()
            .map(|a| ParamMap::from([("alpha".to_string(), ParamValue::Number(a))]))
            .collect()
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // The fast path against Clarabel (and back).
        other_solver(SPEC.name, params)
    }
}

/// One variant: a margin weight α and a solver path.
#[derive(Debug, Clone)]
pub struct OptimallySafe {
    meta: MethodMeta,
    alpha: f64,
    general: bool,
}

impl OptimallySafe {
    /// The margin `s(f)` a tension vector keeps: `min_i min(f_i − f_min,i, (f_max,i − f_i)/α)`
    /// (the lower margins alone when α = 0).
    pub(crate) fn margin_of(&self, problem: &Problem, f: &DVector<f64>) -> f64 {
        (0..f.len())
            .map(|i| {
                let lower = f[i] - problem.f_min[i];
                if self.alpha > 0.0 {
                    lower.min((problem.f_max[i] - f[i]) / self.alpha)
                } else {
                    lower
                }
            })
            .fold(f64::INFINITY, f64::min)
    }
}

impl TensionDistribution for OptimallySafe {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!(
            "maximize s s.t. W f = w, f >= f_min + s, f <= f_max - {} s ({} solver)",
            self.alpha,
            if self.general { "Clarabel" } else { "auto" }
        )
    }

    fn guarantees(&self) -> Constraint {
        Constraint::None
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 7 {
            Ok(())
        } else {
            Err(format!(
                "the optimally-safe method needs a redundant robot (at least 7 cables), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        if !self.general {
            if let Some(seg) = problem.segment() {
                if let Some((lambda, s)) = segment::max_margin(seg, self.alpha) {
                    let mut solution = Solution::solved_from(&seg.tensions(lambda), 0);
                    solution.outputs = vec![s];
                    return solution;
                }
            }
            if let Some(pl) = problem.planar() {
                if let Some((lambda, s, steps)) =
                    planar::max_margin(pl, self.alpha, problem.settings())
                {
                    let mut solution = Solution::solved_from(&pl.tensions(lambda), steps);
                    solution.outputs = vec![s];
                    return solution;
                }
            }
            if let Some(ns) = problem.nullspace() {
                let settings = problem.settings();
                let (f_min, f_max) = (&problem.f_min, &problem.f_max);
                if let Some((lambda, s, pivots)) = nullspace::max_margin(
                    &ns.particular,
                    &ns.basis,
                    f_min,
                    f_max,
                    self.alpha,
                    settings,
                ) {
                    let mut solution = Solution::solved(ns.tensions(&lambda), pivots);
                    solution.outputs = vec![s];
                    return solution;
                }
            }
        }
        let (mut solution, margin) = general::max_margin(problem, self.alpha);
        solution.outputs = vec![margin];
        if solution.status == Status::Infeasible {
            // The LP in (f, s) is infeasible only when W f = w has no solution at all.
            solution.status = Status::RankDeficient;
        }
        solution
    }

    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        Some(-self.margin_of(problem, f))
    }
}
