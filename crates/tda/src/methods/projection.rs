//! Projection methods: Dykstra's algorithm and plain alternating projection between the
//! equilibrium set `A = {f : W f = w}` and the box `B = [f_min, f_max]`, after Hassan &
//! Khajepour, "Optimization of actuator forces in cable-based parallel manipulators using
//! convex analysis", *IEEE Transactions on Robotics* 24(3), 2008.
//!
//! With `P_A(x) = x − W⁺(W x − w)` (computed as `f_p + N Nᵀ (x − f_p)` on the pose's
//! factorization) and `P_B` the clip to the box, from `x₀ = c` (`reference`: 0 or f_m):
//!
//! ```text
//!   dykstra:                 y_k = P_A(x_k),  x_{k+1} = P_B(y_k + q_k),  q_{k+1} = y_k + q_k − x_{k+1}
//!   alternating-projection:  x_{k+1} = P_B(P_A(x_k))
//! ```
//!
//! Dykstra (Boyle & Dykstra 1986) converges to the projection of c on A ∩ B, i.e.
//! `argmin ‖f − c‖₂` over the admissible tensions: the `pnorm` p = 2, `box` answer with the
//! same reference, which the conformance suite checks pose by pose. Its correction term for A
//! is omitted because it is identically without effect: it lies in the row space of W, which
//! `P_A` annihilates (`P_A(x + p) = P_A(x)` for p ∈ range Wᵀ); the box's correction `q` is kept,
//! and it is what makes the limit the projection. Alternating projection (von Neumann, POCS)
//! converges to *some* point of A ∩ B, not the projection; its per-pose output
//! `distance_to_projection` says how far (a diagnostic whose cost is not counted in its time).
//!
//! Stopping: both iterates move by at most `tolerance` (relative to the largest tension limit)
//! and `P_A(x)` is within it of the box, and within the problem's admissibility tolerance when
//! that is smaller; the answer is `P_A(x)`, which satisfies `W f = w` to rounding and the
//! limits to both tolerances. The pose is first tested exactly (the
//! static-workspace test without its slack), so poses where the two sets do not meet are
//! `infeasible` at once rather than after the iteration limit. Iterative, unique (Dykstra), not
//! continuous in the pose to better than the tolerance.
//!
//! Peers get this wrong, which is why the claims above are tested against an independent
//! computation and not against this code: cdpyr's Dykstra projects the previous iterate instead
//! of the corrected one and so stops after one iteration, and WireX's carries no correction
//! terms, so it is alternating projection and does not compute the projection its name says.

use crate::method::{
    resolve_params, Choice, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, OutputInfo,
    ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::static_workspace::{feasible_within, FeasibilityPath};
use crate::{Constraint, Nullspace, Problem, Reference, Solution, Status, TensionDistribution};
use nalgebra::DVector;

const REFERENCE: ParamInfo = ParamInfo {
    name: "reference",
    summary:
        "the start x0 = c and, for Dykstra, the point projected: zero (c = 0) or mid (c = f_mid)",
    kind: ParamKind::Word(&[
        Choice {
            value: "zero",
            label: "from 0",
        },
        Choice {
            value: "mid",
            label: "from f_mid",
        },
    ]),
    default: Some("zero"),
    id_style: IdStyle::Value,
    examples: &[],
};

const TOLERANCE: ParamInfo = ParamInfo {
    name: "tolerance",
    summary: "stop when the iterates move by less than this, relative to the largest tension limit",
    kind: ParamKind::Number,
    default: Some("1e-10"),
    id_style: IdStyle::NameValueUnlessDefault,
    examples: &[],
};

const ITERATION_LIMIT: ParamInfo = ParamInfo {
    name: "iteration_limit",
    summary: "iteration limit (status max-iterations beyond it)",
    kind: ParamKind::Number,
    default: Some("100000"),
    id_style: IdStyle::NameValueUnlessDefault,
    examples: &[],
};

/// The `dykstra` family.
pub struct DykstraFamily;

/// The `alternating-projection` family.
pub struct AlternatingProjectionFamily;

/// The Dykstra family's declared description.
pub static DYKSTRA: FamilySpec = FamilySpec {
    name: "dykstra",
    title: "Dykstra projection",
    summary: "Dykstra's alternating projections between W f = w and the box, with correction terms: converges to argmin ||f - c||_2 over the admissible tensions (Hassan & Khajepour 2008)",
    params: &[REFERENCE, TOLERANCE, ITERATION_LIMIT],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: None,
    outputs: &[],
};

/// The alternating-projection family's declared description.
pub static ALTERNATING: FamilySpec = FamilySpec {
    name: "alternating-projection",
    title: "alternating projection",
    summary: "alternating projections between W f = w and the box without corrections: some admissible point, not the projection",
    params: &[REFERENCE, TOLERANCE, ITERATION_LIMIT],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: None,
    outputs: &[OutputInfo {
        name: "distance_to_projection",
        unit: "force",
        summary: "max_i |f_i - f*_i| from the answer to the projection f* of c on the admissible tensions (Dykstra's limit, computed by the exact p = 2 box path); a diagnostic, its cost not counted in the time; null when there is no answer",
    }],
};

fn build(
    spec: &'static FamilySpec,
    params: &ParamMap,
    dykstra: bool,
) -> Result<Box<dyn TensionDistribution>, ParamError> {
    let mut values = resolve_params(spec, params)?;
    let reference = if values.word("reference") == "mid" {
        Reference::Mid
    } else {
        Reference::Zero
    };
    let tolerance = values
        .number("tolerance")
        .filter(|t| t.is_finite() && *t > 0.0 && *t < 1.0)
        .ok_or_else(|| ParamError::BadValue {
            family: spec.name,
            name: "tolerance",
            message: format!("`{}` must be a number in (0, 1)", values.value("tolerance")),
        })?;
    let max_iterations = values
        .number("iteration_limit")
        .filter(|k| k.fract() == 0.0 && (1.0..=1e9).contains(k))
        .ok_or_else(|| ParamError::BadValue {
            family: spec.name,
            name: "iteration_limit",
            message: format!(
                "`{}` must be an integer from 1 to 1000000000",
                values.value("iteration_limit")
            ),
        })?;
    values.set("tolerance", ParamValue::Number(tolerance));
    values.set("iteration_limit", ParamValue::Number(max_iterations));
    Ok(Box::new(Projection {
        meta: MethodMeta::new(spec, values.into_values()),
        reference,
        tolerance,
        max_iterations: max_iterations as u32,
        dykstra,
    }))
}

fn variants() -> Vec<ParamMap> {
    ["zero", "mid"]
        .into_iter()
        .map(|r| ParamMap::from([("reference".to_string(), ParamValue::Text(r.into()))]))
        .collect()
}

impl MethodFamily for DykstraFamily {
    fn spec(&self) -> &'static FamilySpec {
        &DYKSTRA
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        build(&DYKSTRA, params, true)
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        variants()
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // The projection of c on the admissible set is the box-limited 2-norm minimizer,
        // computed by Clarabel's QP.
        let text = |t: &str| ParamValue::Text(t.into());
        let reference = params.get("reference").cloned().unwrap_or(text("zero"));
        Some((
            "pnorm",
            ParamMap::from([
                ("p".to_string(), ParamValue::Number(2.0)),
                ("constraint".to_string(), text("box")),
                ("reference".to_string(), reference),
                ("solver".to_string(), text("general")),
            ]),
        ))
    }
}

impl MethodFamily for AlternatingProjectionFamily {
    fn spec(&self) -> &'static FamilySpec {
        &ALTERNATING
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        build(&ALTERNATING, params, false)
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        variants()
    }
}

/// One projection variant.
#[derive(Debug, Clone)]
pub struct Projection {
    meta: MethodMeta,
    reference: Reference,
    tolerance: f64,
    max_iterations: u32,
    dykstra: bool,
}

/// `P_A(x) = f_p + N Nᵀ (x − f_p)` into `out`; `basis` is N column-major (n × r).
fn project_equilibrium(particular: &[f64], basis: &[f64], x: &[f64], out: &mut [f64]) {
    let n = particular.len();
    out.copy_from_slice(particular);
    for column in basis.chunks_exact(n) {
        let along: f64 = (0..n).map(|i| column[i] * (x[i] - particular[i])).sum();
        for (o, &c) in out.iter_mut().zip(column) {
            *o += c * along;
        }
    }
}

/// Cables up to which the iteration keeps its vectors on the stack.
const STACK_CABLES: usize = 16;

/// How the iteration ended: the answer `P_A(x)`, the status and the iterations.
pub struct Iterated {
    /// `P_A` of the last box iterate (NaN unless solved).
    pub tensions: DVector<f64>,
    /// `Solved` or `MaxIterations`.
    pub status: Status,
    /// Iterations run.
    pub iterations: u32,
}

impl Projection {
    /// Runs the iteration on a pose with a factorization. Its five vectors (x, q, y, the
    /// previous y and the next x) live on the stack up to 16 cables: no allocation per
    /// iteration, and none per solve but the answer's.
    pub fn iterate(&self, problem: &Problem, ns: &Nullspace) -> Iterated {
        let n = problem.cable_count();
        let mut stack = [0.0; 5 * STACK_CABLES];
        let mut heap = Vec::new();
        let storage: &mut [f64] = if n <= STACK_CABLES {
            &mut stack[..5 * n]
        } else {
            heap.resize(5 * n, 0.0);
            &mut heap
        };
        let (x, rest) = storage.split_at_mut(n);
        let (q, rest) = rest.split_at_mut(n);
        let (y, rest) = rest.split_at_mut(n);
        let (y_previous, next) = rest.split_at_mut(n);
        let (mut x, mut next, mut y, mut y_previous) = (x, next, y, y_previous);
        let (f_min, f_max) = (problem.f_min.as_slice(), problem.f_max.as_slice());
        let (particular, basis) = (ns.particular.as_slice(), ns.basis.as_slice());
        let scale = f_min
            .iter()
            .chain(f_max)
            .fold(0.0f64, |acc, v| acc.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        let tol = self.tolerance * scale;
        // Near the box to the run's admissibility tolerance too, when that is smaller (limits
        // in newtons, 14,000 N: 1e-10 of them is 1.4e-6 N), so that a solved answer holds the
        // limits the method guarantees as the assessment measures them.
        let box_tol = if problem.tolerance > 0.0 {
            tol.min(problem.tolerance)
        } else {
            tol
        };
        x.copy_from_slice(self.reference.vector(problem).as_slice());
        y_previous.fill(f64::INFINITY);
        for it in 1..=self.max_iterations {
            project_equilibrium(particular, basis, x, y);
            let mut moved = 0.0f64;
            for i in 0..n {
                let shifted = if self.dykstra { y[i] + q[i] } else { y[i] };
                next[i] = shifted.clamp(f_min[i], f_max[i]);
                if self.dykstra {
                    // q ← y + q − x_{k+1}
                    q[i] = shifted - next[i];
                }
                moved = moved
                    .max((next[i] - x[i]).abs())
                    .max((y[i] - y_previous[i]).abs());
            }
            std::mem::swap(&mut x, &mut next);
            std::mem::swap(&mut y, &mut y_previous);
            if moved <= tol {
                // x is in the box; its projection on A is the answer once it is near the box
                // (small steps alone are not convergence: Dykstra can crawl).
                project_equilibrium(particular, basis, x, next);
                let outside = (0..n)
                    .map(|i| (f_min[i] - next[i]).max(next[i] - f_max[i]))
                    .fold(0.0f64, f64::max);
                if outside <= box_tol {
                    return Iterated {
                        tensions: DVector::from_column_slice(next),
                        status: Status::Solved,
                        iterations: it,
                    };
                }
            }
        }
        Iterated {
            tensions: DVector::from_element(n, f64::NAN),
            status: Status::MaxIterations,
            iterations: self.max_iterations,
        }
    }
}

impl TensionDistribution for Projection {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        let start = match self.reference {
            Reference::Zero => "0",
            Reference::Mid => "f_mid",
        };
        if self.dykstra {
            format!("Dykstra's projections between W f = w and the box from {start}: argmin ||f - {start}||_2 over the admissible tensions")
        } else {
            format!(
                "alternating projections between W f = w and the box from {start} (no corrections)"
            )
        }
    }

    fn guarantees(&self) -> Constraint {
        Constraint::Box
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 7 {
            Ok(())
        } else {
            Err(format!(
                "the projection methods need a redundant robot (at least 7 cables), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        let width = if self.dykstra { 0 } else { 1 };
        let failed = |status, iterations| {
            let mut s = Solution::failed(n, status, iterations);
            s.outputs = vec![f64::NAN; width];
            s
        };
        let Some(ns) = problem.nullspace() else {
            return failed(Status::RankDeficient, 0);
        };
        // Exactly, without the admissibility slack: the iteration converges only where the
        // box and the equilibrium set meet.
        let ws = feasible_within(problem, FeasibilityPath::Auto, 0.0);
        if ws.status == Status::Infeasible {
            return failed(Status::Infeasible, ws.iterations);
        }
        let run = self.iterate(problem, ns);
        if run.status != Status::Solved {
            return failed(run.status, run.iterations);
        }
        let mut solution = Solution::solved(run.tensions, run.iterations);
        if !self.dykstra {
            let clock = crate::clock::now();
            let projection =
                crate::methods::pnorm::PNorm::new(2.0, Constraint::Box, self.reference, false)
                    .solve(problem);
            solution.outputs = vec![if projection.status.has_tensions() {
                (&solution.tensions - &projection.tensions).amax()
            } else {
                f64::NAN
            }];
            solution.diagnostic_ns = clock.elapsed_ns();
        }
        solution
    }

    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        // Dykstra minimizes ‖f − c‖₂; alternating projection minimizes nothing.
        self.dykstra
            .then(|| (f - self.reference.vector(problem)).norm())
    }
}
