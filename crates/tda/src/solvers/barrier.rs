//! `min ‖a + N λ‖_p` within linear limits `g_j λ ≤ h_j`, 2 < p ≤ [`Settings::newton_large_p`],
//! for any redundancy r: the primal log-barrier method (Boyd & Vandenberghe, *Convex
//! Optimization*, 2004, §11.3, Algorithm 11.1).
//!
//! With u = (a + N λ)/s (s: the largest |a + N λ| at the start, so no power overflows) and
//! φ(λ) = Σ|u_i|^p, each centering step minimizes `t φ(λ) − Σ_j log(h_j − g_j λ)` by the damped
//! Newton of [`super::newton`] from the previous centre, and t grows by [`GROWTH`]. The centre
//! λ*(t) is feasible and, as the barrier's multipliers `ν_j = 1/(t (h_j − g_j λ))` make it a
//! dual point, `φ(λ*(t)) − φ* ≤ m/t` (m limit rows, Boyd & Vandenberghe Eq. 11.10). The method
//! stops once that bound is below [`RELATIVE_GAP`] of φ: every answer is strictly inside the
//! limits, satisfies `W f = w` through the nullspace, and is within that relative gap of the
//! optimum. The start is the 2-norm minimizer within the limits ([`nullspace::two_norm`])
//! moved a tenth of the way toward the point of largest margin to them (an LP by the exact
//! simplex): a largest margin below −[`INFEASIBLE_MARGIN`] of the tensions' scale makes the
//! pose infeasible, and a polytope without interior (margin between that and [`MIN_MARGIN`])
//! is not this method's to decide and goes to the general path, as before.
//!
//! This is the path for limits with 2 < p < ∞ on robots whose redundancy is not 1 or 2 (those
//! have exact paths on arrays): before it, Clarabel's power cones took them and stopped on
//! numerical errors at strictly feasible poses of the 12-cable robot. The tests hold it to the
//! exact polygon edge search on 8 cables, to the KKT conditions on 12, and the conformance suite
//! to Clarabel on random robots.

use super::lp::{self, LpOutcome};
use super::newton::{damped_newton, Evaluation, NewtonObjective, TINY};
use super::nullspace::{self, LambdaOutcome, Limits, PNormObjective};
use crate::settings::Settings;
use crate::Status;
use nalgebra::{DMatrix, DVector};

/// Factor by which t grows between centerings (Boyd & Vandenberghe suggest 10 to 20; fewer
/// centerings against a few more Newton steps each).
pub const GROWTH: f64 = 20.0;

/// The method stops when its bound on the suboptimality, m/t, is below this fraction of φ.
pub const RELATIVE_GAP: f64 = 1e-12;

/// The fraction of the centering objective's value below which its decrement is rounding:
/// Newton's quadratic region starts at 1e-8 of the scale, 1e-12 of the value, a hundred times
/// above the value's rounding.
const ROUNDING_SCALE: f64 = 1e-4;

/// A centering that rounding stops leaves the previous centre as an almost-solved answer when
/// its bound is below this fraction of φ.
pub const ALMOST_GAP: f64 = 1e-9;

/// The largest decrement scale: 1e-8 of it is 1/4.
const SAFE_SCALE: f64 = 2.5e7;

/// The smallest margin to the limits, relative to the tensions' scale, of a polytope this
/// method starts in; thinner ones go to the general path.
pub const MIN_MARGIN: f64 = 1e-9;

/// Where the start lies between the 2-norm minimizer (0) and the deepest point (1).
const INWARD: f64 = 0.1;

/// The margin sought for the deepest point, relative to the tensions' scale: a larger one
/// moves it (a vertex of the limits shifted by that margin) far out along one-sided limits.
const DEPTH_CAP: f64 = 0.01;

/// A largest margin below minus this fraction of the tensions' scale makes the pose
/// infeasible; between it and [`MIN_MARGIN`], the general path decides.
pub const INFEASIBLE_MARGIN: f64 = 1e-6;

/// Most centerings: t starts at m/φ(λ₀) and needs about 13 decades beyond.
const MAX_CENTERINGS: u32 = 40;

/// `t φ(λ) − Σ_j log(h_j − g_j λ)`: the centering objective, +∞ outside the limits.
struct Centering<'a> {
    pnorm: &'a PNormObjective<'a>,
    limits: &'a Limits,
    t: f64,
}

impl Centering<'_> {
    /// The slacks `h_j − g_j λ`, `None` unless all are positive.
    fn slacks(&self, lambda: &DVector<f64>) -> Option<Vec<f64>> {
        let r = lambda.len();
        let slacks: Vec<f64> = (0..self.limits.len())
            .map(|j| {
                let g = self.limits.row(j, r);
                self.limits.h[j] - g.iter().zip(lambda.iter()).map(|(a, b)| a * b).sum::<f64>()
            })
            .collect();
        slacks.iter().all(|&s| s > 0.0).then_some(slacks)
    }
}

impl NewtonObjective for Centering<'_> {
    type Point = DVector<f64>;

    fn evaluate(&self, lambda: &DVector<f64>) -> Evaluation<DVector<f64>> {
        let Some(slacks) = self.slacks(lambda) else {
            return Evaluation::outside();
        };
        let r = lambda.len();
        let (value, grad, hess) = self.pnorm.derivatives(lambda);
        let mut grad = grad * self.t;
        let mut hess = hess * self.t;
        let mut barrier = 0.0;
        for (j, &s) in slacks.iter().enumerate() {
            let g = self.limits.row(j, r);
            barrier -= s.ln();
            for a in 0..r {
                grad[a] += g[a] / s;
                for b in 0..r {
                    hess[(a, b)] += g[a] * g[b] / (s * s);
                }
            }
        }
        Evaluation::from_derivatives(self.t * value + barrier, &grad, hess)
    }

    fn value(&self, lambda: &DVector<f64>) -> f64 {
        match self.slacks(lambda) {
            Some(slacks) => {
                self.t * self.pnorm.value(lambda) - slacks.iter().map(|s| s.ln()).sum::<f64>()
            }
            None => f64::INFINITY,
        }
    }

    fn moved(&self, x: &DVector<f64>, step: &DVector<f64>, t: f64) -> DVector<f64> {
        x + step * t
    }

    /// Self-concordant in its barrier, so the decrement bounds the centering's error
    /// absolutely (scale 1), down to what rounding lets the line search see: with t φ in the
    /// value, rounding moves it by about 1e-14 of itself, so the decrement is compared with at
    /// least [`ROUNDING_SCALE`] of the value. At most [`SAFE_SCALE`]: Newton's full steps
    /// (below 1e-8 of the scale) then have a decrement below 1/4, inside the Dikin ellipsoid
    /// of the barrier, so they never leave the limits.
    fn decrement_scale(&self, value: f64) -> f64 {
        (value.abs() * ROUNDING_SCALE).clamp(1.0, SAFE_SCALE)
    }
}

/// The point of largest margin to `limits` (capped at `cap`, so that the LP is bounded) and that
/// margin, by the exact simplex; `None` when the simplex gives no answer.
fn deepest_point(
    limits: &Limits,
    r: usize,
    cap: f64,
    settings: &Settings,
) -> Option<(Vec<f64>, f64)> {
    let d = r + 1;
    let mut rows = Vec::with_capacity((limits.len() + 1) * d);
    let mut b = limits.h.clone();
    for j in 0..limits.len() {
        rows.extend_from_slice(limits.row(j, r));
        rows.push(1.0);
    }
    rows.extend(std::iter::repeat_n(0.0, r));
    rows.push(1.0);
    b.push(cap);
    let mut c = vec![0.0; d];
    c[r] = -1.0;
    match lp::minimize(&c, &rows, &b, settings) {
        LpOutcome::Optimal { x, .. } => Some((x[..r].to_vec(), x[r])),
        LpOutcome::Infeasible { .. } | LpOutcome::IterationLimit | LpOutcome::Numerical => None,
    }
}

/// Minimizes ‖a + N λ‖_p within `limits` (non-empty), 2 < p ≤ [`Settings::newton_large_p`]:
/// `None` when this method does not decide the pose (p out of its range, no interior, the
/// simplex without an answer), else its answer; Newton steps summed over the centerings.
pub(crate) fn pnorm_limited(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    p: f64,
    limits: &Limits,
    settings: &Settings,
) -> Option<LambdaOutcome> {
    let r = n.ncols();
    let m = limits.len();
    if !(p > 2.0 && p <= settings.newton_large_p) || m == 0 {
        return None;
    }
    // The tensions' scale: the limits' offsets and the free term.
    let scale = limits
        .h
        .iter()
        .chain(a.iter())
        .fold(1.0f64, |acc, v| acc.max(v.abs()));
    let (deepest, margin) = deepest_point(limits, r, DEPTH_CAP * scale, settings)?;
    if margin < -INFEASIBLE_MARGIN * scale {
        // Every λ violates some limit by more than a millionth of the scale: far beyond the
        // simplex's rounding, so no answer exists (Clarabel would certify the same by an LP).
        return Some(LambdaOutcome::failed(r, Status::Infeasible, 0));
    }
    if !(margin > MIN_MARGIN * scale) {
        return None;
    }
    let deepest = DVector::from_vec(deepest);
    // Near the 2-norm minimizer within the limits (on their boundary), a step toward the
    // deepest point: every margin at least INWARD of the deepest one, and few centerings
    // from there (the deepest point itself, far from any p-norm minimizer when the limits
    // are one-sided, costs a dozen).
    let nearest = nullspace::two_norm(a, n, limits, settings);
    let start = if nearest.status == Status::Solved {
        &nearest.lambda + (&deepest - &nearest.lambda) * INWARD
    } else {
        deepest
    };
    let pnorm = PNormObjective::new(a, n, p, &start);
    let Some(pnorm) = pnorm else {
        // a + N λ₀ = 0: the optimum 0, inside the limits.
        return Some(LambdaOutcome {
            lambda: start,
            status: Status::Solved,
            iterations: 0,
        });
    };
    let mut t = m as f64 / pnorm.value(&start).max(TINY);
    let (mut lambda, mut steps) = (start, 0u32);
    for _ in 0..MAX_CENTERINGS {
        let centering = Centering {
            pnorm: &pnorm,
            limits,
            t,
        };
        let (centre, status, it) = damped_newton(&centering, lambda.clone(), settings);
        steps += it;
        if status != Status::Solved {
            // Rounding stopped the centering: the last centre stands if its bound is near
            // the target (an almost-solved answer), else the general path decides.
            let gap = m as f64 / (t / GROWTH);
            return Some(if gap <= ALMOST_GAP * pnorm.value(&lambda) {
                LambdaOutcome {
                    lambda,
                    status: Status::AlmostSolved,
                    iterations: steps,
                }
            } else {
                LambdaOutcome::failed(r, status, steps)
            });
        }
        lambda = centre;
        let value = pnorm.value(&lambda);
        if m as f64 / t <= RELATIVE_GAP * value || value <= TINY {
            return Some(LambdaOutcome {
                lambda,
                status: Status::Solved,
                iterations: steps,
            });
        }
        t *= GROWTH;
    }
    Some(LambdaOutcome::failed(r, Status::MaxIterations, steps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::pnorm::PNorm;
    use crate::workloads::{cogiro_variant, paper_poses, paper_problems, problems_of};
    use crate::{Constraint, Problem, Reference, TensionDistribution};
    use cablebench_model::{Pose, Vector3};

    /// The orders the barrier takes, from just above 2 to its limit.
    const ORDERS: [f64; 4] = [2.5, 3.0, 4.0, 10.0];

    /// The method's limits on λ at `problem` (as `PNorm` builds them) and a = f_p − c.
    fn setup(
        problem: &Problem,
        constraint: Constraint,
        reference: Reference,
    ) -> (DVector<f64>, Limits) {
        let ns = problem.nullspace().expect("full rank");
        let mut limits = Limits::default();
        limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, 0.0);
        if constraint == Constraint::Box {
            limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, 0.0);
        }
        (&ns.particular - reference.vector(problem), limits)
    }

    /// The barrier's tensions at `problem`, when it decides the pose with tensions.
    fn barrier_tensions(
        problem: &Problem,
        p: f64,
        constraint: Constraint,
        reference: Reference,
    ) -> Option<DVector<f64>> {
        let ns = problem.nullspace()?;
        let (a, limits) = setup(problem, constraint, reference);
        let outcome = pnorm_limited(&a, &ns.basis, p, &limits, problem.settings())?;
        outcome
            .status
            .has_tensions()
            .then(|| ns.tensions(&outcome.lambda))
    }

    /// Whether the barrier declares the pose infeasible.
    fn barrier_infeasible(
        problem: &Problem,
        p: f64,
        constraint: Constraint,
        reference: Reference,
    ) -> bool {
        let ns = problem.nullspace().unwrap();
        let (a, limits) = setup(problem, constraint, reference);
        pnorm_limited(&a, &ns.basis, p, &limits, problem.settings())
            .is_some_and(|o| o.status == Status::Infeasible)
    }

    /// On 8 cables the exact polygon edge search (an active-set walk on the feasible polygon,
    /// sharing no code with this method) solves the same problems: the tensions agree to
    /// 1e-6 kg wherever it finds a solution; where it finds none the barrier gives none, and
    /// says infeasible on most of those poses.
    #[test]
    fn agrees_with_the_polygon_edge_search_on_eight_cables() {
        let problems = paper_problems(&paper_poses(9, 5, 6));
        let (mut compared, mut infeasible, mut decided) = (0, 0, 0);
        for p in ORDERS {
            for constraint in [Constraint::Lower, Constraint::Box] {
                for reference in Reference::ALL {
                    let exact = PNorm::new(p, constraint, reference, false);
                    for (k, problem) in problems.iter().enumerate() {
                        let edge = exact.solve(problem);
                        let mine = barrier_tensions(problem, p, constraint, reference);
                        match (edge.status.has_tensions(), mine) {
                            (true, Some(f)) => {
                                let gap = (&f - &edge.tensions).amax();
                                assert!(
                                    gap <= 1e-6,
                                    "{} pose {k}: tensions differ by {gap} kg",
                                    exact.id()
                                );
                                compared += 1;
                            }
                            (false, Some(_)) => {
                                panic!("{} pose {k}: an answer where there is none", exact.id())
                            }
                            (true, None) => assert!(
                                !barrier_infeasible(problem, p, constraint, reference),
                                "{} pose {k}: infeasible, but the edge search solved it",
                                exact.id()
                            ),
                            // Thin polygons (margin below 1e-9 of the scale) go to Clarabel.
                            (false, None) => {
                                if edge.status == Status::Infeasible {
                                    infeasible += 1;
                                    decided += usize::from(barrier_infeasible(
                                        problem, p, constraint, reference,
                                    ));
                                }
                            }
                        }
                    }
                }
            }
        }
        assert!(compared > 1500, "compared {compared}");
        // Infeasible poses are decided here (Clarabel only takes the thin margins' few).
        assert!(
            infeasible > 50 && decided * 10 >= infeasible * 9,
            "{decided} of {infeasible} infeasible poses decided"
        );
    }

    /// KKT conditions of `min Σ|f − c|^p s.t. W f = w, limits` at `f`, computed from the
    /// answer alone: within the limits to 1e-9 kg, and the nullspace gradient `Nᵀ∇ψ(f)` a
    /// nonnegative combination of the active limits' normals (least squares on the active set,
    /// residual and negative multipliers below 1e-7 of the gradient).
    fn assert_kkt(
        problem: &Problem,
        f: &DVector<f64>,
        p: f64,
        constraint: Constraint,
        c: &DVector<f64>,
    ) {
        let ns = problem.nullspace().unwrap();
        assert!((&problem.w * f - problem.wrench).amax() <= 1e-9);
        let y = f - c;
        let s = y.amax();
        let grad_f = y.map(|v| p * (v / s).abs().powf(p - 1.0) * v.signum());
        let g = ns.basis.tr_mul(&grad_f);
        let scale = g.norm().max(1e-300);
        // Active limits: outward normals in λ are −N_i for a lower limit, N_i for an upper one;
        // KKT needs −g = Σ ν_i (outward normal), ν ≥ 0.
        let mut normals = Vec::new();
        for i in 0..f.len() {
            assert!(
                f[i] >= problem.f_min[i] - 1e-9,
                "f[{i}] = {} below the limit",
                f[i]
            );
            if f[i] - problem.f_min[i] <= 1e-6 {
                normals.push(-ns.basis.row(i).transpose());
            }
            if constraint == Constraint::Box {
                assert!(
                    f[i] <= problem.f_max[i] + 1e-9,
                    "f[{i}] = {} above the limit",
                    f[i]
                );
                if problem.f_max[i] - f[i] <= 1e-6 {
                    normals.push(ns.basis.row(i).transpose());
                }
            }
        }
        if normals.is_empty() {
            assert!(
                g.norm() <= 1e-7 * grad_f.norm().max(1e-300),
                "not stationary: {g}"
            );
            return;
        }
        let a = DMatrix::from_columns(&normals);
        let nu = a.clone().svd(true, true).solve(&(-&g), 1e-12).unwrap();
        let residual = (&a * &nu + &g).norm();
        assert!(
            residual <= 1e-7 * scale,
            "stationarity residual {residual} of {scale}"
        );
        assert!(
            nu.iter().all(|&v| v >= -1e-7 * scale),
            "a negative multiplier: {nu}"
        );
    }

    /// On 12 cables (redundancy 6) no exact path exists: every answer satisfies the KKT
    /// conditions, at a lattice of poses and at the two poses of the `methods` experiment
    /// (x = ∓4.2, y = ∓0.2, z = 1.25) where Clarabel stopped on a numerical error although the
    /// limits have an interior (the analytic centre exists there).
    #[test]
    fn the_twelve_cable_answers_satisfy_kkt() {
        let robot = cogiro_variant(12);
        let mut poses = paper_poses(7, 5, 5);
        poses.push(Pose::at(Vector3::new(-4.2, -0.2, 1.25)));
        poses.push(Pose::at(Vector3::new(4.2, 0.2, 1.25)));
        let problems = problems_of(&robot, &poses);
        let hard = &problems[problems.len() - 2..];
        let mut checked = 0;
        for p in ORDERS {
            for constraint in [Constraint::Lower, Constraint::Box] {
                for reference in Reference::ALL {
                    for problem in &problems {
                        if let Some(f) = barrier_tensions(problem, p, constraint, reference) {
                            assert_kkt(problem, &f, p, constraint, &reference.vector(problem));
                            checked += 1;
                        }
                    }
                }
            }
        }
        for problem in hard {
            let f = barrier_tensions(problem, 4.0, Constraint::Lower, Reference::Mid)
                .expect("the hard poses are solved");
            assert!(crate::is_admissible(
                problem,
                &crate::Solution::solved(f, 0)
            ));
        }
        assert!(checked > 400, "checked {checked}");
    }
}
