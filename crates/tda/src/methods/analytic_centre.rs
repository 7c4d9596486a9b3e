//! The analytic centre of the feasible tensions:
//!
//! ```text
//!     maximize Σ_i log(f_i − f_min,i) + log(f_max,i − f_i)   subject to   W f = w
//! ```
//!
//! The log barrier of the box restricted to the equilibrium set: strictly concave, so the
//! maximizer is unique, lies in the interior of the feasible set, and moves smoothly with the
//! pose (the property trajectory studies cite it for; Ueland, Sauder & Skjetne, "Optimal force
//! allocation for overconstrained cable-driven parallel robots: continuously differentiable
//! solutions with assessment of computational efficiency", *IEEE Transactions on Robotics*
//! 37(2), 2021, use a regularised form of this objective).
//!
//! Algorithm, any redundancy r: in the nullspace f = f_p + N λ, a strictly feasible start is
//! the optimally-safe point of phase one (the simplex on `max s` with `f_min + s ≤ f ≤ f_max −
//! s`); from it, the damped Newton of [`crate::solvers::newton`] on the barrier
//! `φ(λ) = −Σ log(f_i − f_min,i) − Σ log(f_max,i − f_i)`, whose backtracking rejects points
//! outside the box (φ = +∞ there). The barrier is self-concordant, so Newton's squared decrement
//! bounds the suboptimality in absolute terms and is the stopping test. Iterations count the
//! phase-one pivots plus the Newton steps. For 7 cables (redundancy 1) the same steps run on
//! arrays along the line of solutions: the margin in closed form, then Newton safeguarded by
//! bisection on the barrier's derivative.
//!
//! Statuses: `solved` when the phase-one margin s* exceeds the problem's tolerance (an interior
//! exists); `no-interior` when 0 ≤ s* within the tolerance (the feasible set is a face or a
//! point: tensions exist but no interior point, so no centre); `infeasible` when s* < −tolerance
//! (outside the static workspace). Claims, tested against independent computations: every
//! answer is strictly inside the limits and satisfies W f = w; the barrier's gradient in the
//! nullspace vanishes at it (KKT of the equality-constrained problem); for 8 cables, no point
//! of a dense λ scan has a larger barrier value; admissible wherever the margin is positive.

use crate::method::{
    resolve_params, FamilyRole, FamilySpec, MethodFamily, MethodMeta, ParamError, ParamMap,
};
use crate::solvers::newton::{damped_newton, Evaluation, NewtonObjective};
use crate::solvers::{nullspace, segment};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DMatrix, DVector};

/// The `analytic-centre` family (no parameters).
pub struct AnalyticCentreFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "analytic-centre",
    title: "analytic centre",
    summary: "maximize sum log(f - f_min) + log(f_max - f) s.t. W f = w: the unique interior centre, smooth in the pose (any n >= 7)",
    params: &[],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: None,
    outputs: &[],
};

impl MethodFamily for AnalyticCentreFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        Ok(Box::new(AnalyticCentre {
            meta: MethodMeta::new(&SPEC, values.into_values()),
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        vec![ParamMap::new()]
    }
}

/// The analytic-centre method.
#[derive(Debug, Clone)]
pub struct AnalyticCentre {
    meta: MethodMeta,
}

/// The barrier `φ(λ) = −Σ log g_i − Σ log h_i` with `g = f_p + N λ − f_min` and
/// `h = f_max − f_p − N λ`, +∞ outside the box.
struct Barrier<'a> {
    particular: &'a DVector<f64>,
    basis: &'a DMatrix<f64>,
    f_min: &'a DVector<f64>,
    f_max: &'a DVector<f64>,
}

impl Barrier<'_> {
    /// The gaps `(g_i, h_i)` to the lower and upper limits at λ.
    fn gaps(&self, lambda: &DVector<f64>) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        let f = self.particular + self.basis * lambda;
        (0..f.len()).map(move |i| (i, f[i] - self.f_min[i], self.f_max[i] - f[i]))
    }

    /// `Nᵀ ∇_f φ` at λ: the barrier's gradient in the nullspace.
    fn gradient(&self, lambda: &DVector<f64>) -> DVector<f64> {
        let mut grad = DVector::zeros(self.basis.ncols());
        for (i, g, h) in self.gaps(lambda) {
            let d = 1.0 / h - 1.0 / g;
            grad.axpy(d, &self.basis.row(i).transpose(), 1.0);
        }
        grad
    }
}

impl NewtonObjective for Barrier<'_> {
    type Point = DVector<f64>;

    fn evaluate(&self, lambda: &DVector<f64>) -> Evaluation<DVector<f64>> {
        let r = self.basis.ncols();
        let mut value = 0.0;
        let mut grad = DVector::zeros(r);
        let mut hess = DMatrix::zeros(r, r);
        for (i, g, h) in self.gaps(lambda) {
            if !(g > 0.0 && h > 0.0) {
                return Evaluation::outside();
            }
            value -= g.ln() + h.ln();
            let d1 = 1.0 / h - 1.0 / g;
            let d2 = 1.0 / (g * g) + 1.0 / (h * h);
            let row = self.basis.row(i);
            for j in 0..r {
                grad[j] += d1 * row[j];
                for k in 0..r {
                    hess[(j, k)] += d2 * row[j] * row[k];
                }
            }
        }
        Evaluation::from_derivatives(value, &grad, hess)
    }

    fn value(&self, lambda: &DVector<f64>) -> f64 {
        let mut value = 0.0;
        for (_, g, h) in self.gaps(lambda) {
            if !(g > 0.0 && h > 0.0) {
                return f64::INFINITY;
            }
            value -= g.ln() + h.ln();
        }
        value
    }

    fn moved(&self, x: &DVector<f64>, step: &DVector<f64>, t: f64) -> DVector<f64> {
        x + step * t
    }

    fn decrement_scale(&self, _value: f64) -> f64 {
        1.0
    }
}

/// The barrier's gradient in the nullspace at tensions `f` (`Nᵀ ∇_f φ`), for checking
/// stationarity; `None` when `f` is not strictly inside the limits or W has rank < 6.
pub fn nullspace_gradient(problem: &Problem, f: &DVector<f64>) -> Option<DVector<f64>> {
    let ns = problem.nullspace()?;
    let barrier = Barrier {
        particular: &ns.particular,
        basis: &ns.basis,
        f_min: &problem.f_min,
        f_max: &problem.f_max,
    };
    let lambda = ns.basis.tr_mul(&(f - &ns.particular));
    let inside = barrier.gaps(&lambda).all(|(_, g, h)| g > 0.0 && h > 0.0);
    inside.then(|| barrier.gradient(&lambda))
}

impl TensionDistribution for AnalyticCentre {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        "maximize sum log(f - f_min) + log(f_max - f) s.t. W f = w (analytic centre, damped Newton from a phase-one LP)".into()
    }

    fn guarantees(&self) -> Constraint {
        Constraint::Box
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 7 {
            Ok(())
        } else {
            Err(format!(
                "the analytic centre needs a redundant robot (at least 7 cables), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        self.solve_warm(problem, None)
    }

    fn warm_starts(&self) -> bool {
        true
    }

    fn solve_from(&self, problem: &Problem, previous: &DVector<f64>) -> Solution {
        self.solve_warm(problem, Some(previous))
    }

    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        self.barrier_value(problem, f)
    }
}

impl AnalyticCentre {
    /// [`TensionDistribution::solve`]; with `previous`, Newton starts at its projection onto
    /// this pose's `W f = w` when that point is strictly inside the limits (by more than the
    /// tolerance), skipping phase one: the barrier's minimizer is unique, so the answer is the
    /// same to Newton's stopping rule. Otherwise the cold path.
    fn solve_warm(&self, problem: &Problem, previous: Option<&DVector<f64>>) -> Solution {
        let n = problem.cable_count();
        let Some(ns) = problem.nullspace() else {
            return Solution::failed(n, Status::RankDeficient, 0);
        };
        // Seven cables: exact margin and 1-D Newton on arrays (a warm start buys nothing).
        if let Some(seg) = problem.segment() {
            return Self::solve_segment(seg, problem.tolerance);
        }
        let settings = problem.settings();
        let (f_min, f_max) = (&problem.f_min, &problem.f_max);
        let tol = problem.tolerance;
        let warm = previous
            .filter(|f| f.len() == n && f.iter().all(|v| v.is_finite()))
            .map(|f| ns.basis.tr_mul(&(f - &ns.particular)))
            .filter(|lambda| {
                let f = ns.tensions(lambda);
                (0..n).all(|i| f[i] - f_min[i] > tol && f_max[i] - f[i] > tol)
            });
        if let Some(start) = warm {
            let barrier = Barrier {
                particular: &ns.particular,
                basis: &ns.basis,
                f_min,
                f_max,
            };
            if let (lambda, Status::Solved, steps) = damped_newton(&barrier, start, settings) {
                return Solution::solved(ns.tensions(&lambda), steps);
            }
        }
        let Some((start, margin, pivots)) =
            nullspace::max_margin(&ns.particular, &ns.basis, f_min, f_max, 1.0, settings)
        else {
            return Solution::failed(n, Status::NumericalError, 0);
        };
        let tol = problem.tolerance;
        if margin < -tol {
            return Solution::failed(n, Status::Infeasible, pivots);
        }
        if margin <= tol {
            return Solution::failed(n, Status::NoInterior, pivots);
        }
        let barrier = Barrier {
            particular: &ns.particular,
            basis: &ns.basis,
            f_min,
            f_max,
        };
        match damped_newton(&barrier, start, settings) {
            (lambda, Status::Solved, steps) => {
                Solution::solved(ns.tensions(&lambda), pivots + steps)
            }
            (_, status, steps) => Solution::failed(n, status, pivots + steps),
        }
    }

    /// Redundancy 1 on arrays: the margin in closed form (`segment::max_margin`) decides the
    /// status as phase one does, then Newton on the barrier along the line of solutions.
    fn solve_segment(seg: &segment::Segment, tol: f64) -> Solution {
        let n = segment::CABLES;
        let Some((_, margin)) = segment::max_margin(seg, 1.0) else {
            return Solution::failed(n, Status::NumericalError, 0);
        };
        if margin < -tol {
            return Solution::failed(n, Status::Infeasible, 0);
        }
        if margin <= tol {
            return Solution::failed(n, Status::NoInterior, 0);
        }
        match segment::analytic_centre(seg) {
            Some((lambda, evaluations)) => {
                Solution::solved_from(&seg.tensions(lambda), evaluations)
            }
            None => Solution::failed(n, Status::NoInterior, 0),
        }
    }

    /// The barrier at `f` (to minimize); +∞ outside the open box.
    fn barrier_value(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        // The barrier (to minimize); +∞ outside the open box.
        let mut value = 0.0;
        for i in 0..f.len() {
            let (g, h) = (f[i] - problem.f_min[i], problem.f_max[i] - f[i]);
            if !(g > 0.0 && h > 0.0) {
                return Some(f64::INFINITY);
            }
            value -= g.ln() + h.ln();
        }
        Some(value)
    }
}
