//! The wrench-closure workspace: Gouttefarde & Gosselin, "Analysis of the wrench-closure
//! workspace of planar parallel cable-driven mechanisms", *IEEE Transactions on Robotics* 22(3),
//! 2006; the criterion for spatial robots as in Pham, Yeo, Yang, Kurbanhusen & Chen, "Force-
//! closure workspace analysis of cable-driven parallel mechanisms", *Mechanism and Machine
//! Theory* 41(1), 2006.
//!
//! A pose is in the wrench-closure workspace iff the cables can balance *any* wrench with
//! positive tensions (no upper limit), i.e. iff W has rank 6 and its kernel holds a strictly
//! positive vector: `∃ f > 0, W f = 0`. Scaled to the unit box, that is the LP
//!
//! ```text
//!     s* = max s   subject to   W f = 0,   s ≤ f_i ≤ 1 − s
//! ```
//!
//! (the optimally-safe LP with w = 0, f_min = 0, f_max = 1, α = 1): the pose is in the
//! workspace iff s* > 0, beyond the LP's feasibility tolerance. s* ∈ [0, ½] is the per-pose output
//! `closure_margin`, a dimensionless measure of how far the kernel's positive cone is from
//! losing a cable (½ exactly when the uniform tensions `1/2` balance each other).
//!
//! The same LP gives the tension factor of Pham, Yeo, Yang, Kurbanhusen & Chen, "Workspace
//! analysis of fully restrained cable-driven manipulators", *Robotics and Autonomous Systems*
//! 57(9), 2009: `TF = max over h > 0 in ker W of min_i h_i / max_i h_i`. For a kernel direction
//! h the best scale in the LP gives s = min h / (min h + max h) = 1 / (1 + max h / min h), an
//! increasing function of min h / max h, so the same h is optimal for both and
//! `TF = s* / (1 − s*)` (in [0, 1]; 0 outside the workspace), the output `tension_factor`. Tension
//! limits, the payload and the wrench set play no part: the criterion is geometric. A workspace
//! analysis: `solved` inside, `infeasible` outside, `rank-deficient` where W has rank < 6.
//!
//! Claims, each tested against an independent computation (`tests/wrench_closure.rs`): a
//! suspended robot (every cable pulls the platform up) has an empty wrench-closure workspace,
//! since no positive combination of upward forces is zero; a robot symmetric about its centre
//! pose reaches the maximum s* = ½ there (uniform tensions balance); the exact simplex and
//! the Clarabel LP (`solver: general`) agree on s* pose by pose; and for 8 cables both s* and
//! the tension factor equal a brute-force scan of the kernel's directions.

use crate::method::{
    other_solver, resolve_params, solver_param, FamilyRole, FamilySpec, MethodFamily, MethodMeta,
    OutputInfo, ParamError, ParamMap,
};
use crate::solvers::{general, nullspace};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DVector, Vector6};

/// The `wrench-closure` family.
pub struct WrenchClosureFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "wrench-closure",
    title: "wrench-closure workspace",
    summary: "poses where positive tensions balance any wrench: W of rank 6 with a strictly positive kernel vector (max s, W f = 0, s <= f <= 1 - s; inside iff s > 0)",
    params: &[solver_param("auto: exact simplex in the nullspace; general: Clarabel LP in (f, s)")],
    role: FamilyRole::Workspace,
    sweep: None,
    cost: None,
    outputs: &[
        OutputInfo {
            name: "closure_margin",
            unit: "1",
            summary: "s* = max s with s <= f <= 1 - s for some f in the kernel of W: in [0, 1/2], positive inside the wrench-closure workspace; null where W has rank < 6",
        },
        OutputInfo {
            name: "tension_factor",
            unit: "1",
            summary: "max over h > 0 in the kernel of W of min h / max h (Pham et al. 2009), = s* / (1 - s*): in [0, 1], 0 outside the wrench-closure workspace; null where W has rank < 6",
        },
    ],
};

impl MethodFamily for WrenchClosureFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let general = values.word("solver") == "general";
        Ok(Box::new(WrenchClosure {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            general,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // The fast path against Clarabel (and back).
        other_solver(SPEC.name, params)
    }
}

/// One variant: a solver path.
#[derive(Debug, Clone)]
pub struct WrenchClosure {
    meta: MethodMeta,
    general: bool,
}

impl WrenchClosure {
    /// The closure margin s* of the pose of `problem` (its W only), or `None` where W has rank
    /// below 6, with the LP's pivot count or Clarabel's iterations.
    pub fn margin(&self, problem: &Problem) -> Option<(f64, u32)> {
        let ns = problem.nullspace()?;
        let n = problem.cable_count();
        let settings = problem.settings();
        let (zeros, ones) = (DVector::zeros(n), DVector::from_element(n, 1.0));
        if !self.general {
            // The kernel basis is that of W whatever the wrench: with f = N λ (no particular
            // part), the LP is the optimally-safe one in (λ, s).
            if let Some((_, s, pivots)) =
                nullspace::max_margin(&zeros, &ns.basis, &zeros, &ones, 1.0, settings)
            {
                return Some((s, pivots));
            }
        }
        let unit = Problem::with_settings(
            problem.w.clone(),
            Vector6::zeros(),
            zeros.as_slice(),
            ones.as_slice(),
            0.0,
            *settings,
        )
        .ok()?;
        let (solution, s) = general::max_margin(&unit, 1.0);
        (solution.status == Status::Solved && s.is_finite()).then_some((s, solution.iterations))
    }
}

impl TensionDistribution for WrenchClosure {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        format!(
            "wrench closure: max s s.t. W f = 0, s <= f <= 1 - s; inside iff s > 0 ({} solver)",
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
                "wrench closure needs at least 7 cables (a positive kernel vector of the 6 × n W), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let Some((margin, iterations)) = self.margin(problem) else {
            let mut s = Solution::failed(n, Status::RankDeficient, 0);
            s.outputs = vec![f64::NAN, f64::NAN];
            return s;
        };
        // Margins within the LP's own feasibility tolerance cannot be told from zero.
        let inside = margin > problem.settings().simplex_feasibility_tolerance;
        let status = if inside {
            Status::Solved
        } else {
            Status::Infeasible
        };
        // s* ≥ 0 always (f = 0, s = 0 is feasible): a negative value is rounding.
        let margin = margin.max(0.0);
        let tension_factor = if inside { margin / (1.0 - margin) } else { 0.0 };
        let mut s = Solution::failed(n, status, iterations);
        s.outputs = vec![margin, tension_factor];
        s
    }

    fn objective(&self, _problem: &Problem, _f: &DVector<f64>) -> Option<f64> {
        None
    }
}
