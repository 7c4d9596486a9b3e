//! Damped Newton for the smooth convex objectives of the nullspace paths, written once for any
//! point type: the redundancy-2 path runs it on `[f64; 2]` (no heap), the n-cable path on
//! `DVector`. Also the cheap `|u|^(p−2)` both evaluate, and a safeguarded 1-D Newton.

use crate::settings::Settings;
use crate::Status;
use nalgebra::{DMatrix, DVector};

/// Powers and objective values below this are flushed to zero: they are under 1e-300 of the
/// largest term and cannot change an answer, and would otherwise fall into the slow subnormal
/// range.
pub const TINY: f64 = 1e-300;

/// One evaluation of an objective at a point: its value, and the Newton step `−H⁻¹ g` with the
/// squared Newton decrement `−gᵀ step`; `step` is `None` when H is not positive definite.
#[derive(Debug, Clone)]
pub struct Evaluation<P> {
    /// Objective value.
    pub value: f64,
    /// Newton step, when the Hessian is positive definite.
    pub step: Option<P>,
    /// `−gᵀ step` (0 when there is no step).
    pub decrement: f64,
}

impl Evaluation<DVector<f64>> {
    /// The evaluation of a heap-vector objective from its value, gradient and Hessian: the
    /// Newton step by Cholesky, `None` when the Hessian is not positive definite.
    pub fn from_derivatives(value: f64, grad: &DVector<f64>, hess: DMatrix<f64>) -> Self {
        let step = hess.cholesky().map(|chol| -chol.solve(grad));
        let decrement = step.as_ref().map_or(0.0, |s| -grad.dot(s));
        Evaluation {
            value,
            step,
            decrement,
        }
    }

    /// The evaluation outside the objective's domain: an infinite value and no step.
    pub fn outside() -> Self {
        Evaluation {
            value: f64::INFINITY,
            step: None,
            decrement: 0.0,
        }
    }
}

/// A smooth convex objective Newton can minimize.
pub trait NewtonObjective {
    /// A point λ.
    type Point: Clone;
    /// Value, Newton step and decrement at `x`.
    fn evaluate(&self, x: &Self::Point) -> Evaluation<Self::Point>;
    /// The value alone (cheaper, for backtracking).
    fn value(&self, x: &Self::Point) -> f64;
    /// `x + t · step`.
    fn moved(&self, x: &Self::Point, step: &Self::Point, t: f64) -> Self::Point;
    /// What the squared decrement is compared with by the stopping tests: the value itself for
    /// positive objectives whose scale is arbitrary (p-norm sums), 1 for self-concordant ones
    /// (log barriers), whose decrement bounds the suboptimality in absolute terms.
    fn decrement_scale(&self, value: f64) -> f64 {
        value.max(TINY)
    }
}

/// Minimizes `objective` from `start` by Newton with Armijo backtracking; returns the last
/// iterate, the status and the number of Newton steps.
///
/// Stops when the squared decrement falls below `newton_decrement_tolerance` of
/// [`NewtonObjective::decrement_scale`] or after three full steps inside the quadratic region
/// (`newton_quadratic_region` of the same scale), where the objective can no longer show a
/// decrease above rounding. A full step that passes the Armijo
/// test reuses its evaluation for the next iterate. Inlined, so that a caller compiled for
/// wider registers (`planar::pnorm_free`) runs the loop and its objective in them.
#[inline(always)]
pub(crate) fn damped_newton<O: NewtonObjective>(
    objective: &O,
    start: O::Point,
    settings: &Settings,
) -> (O::Point, Status, u32) {
    let mut x = start;
    let mut eval = objective.evaluate(&x);
    let mut polishing = 0;
    for it in 0..settings.newton_max_iterations {
        let value = eval.value;
        let Some(step) = eval.step.take() else {
            // Singular Hessian: y = 0 on every cable with curvature, i.e. the minimum 0 is hit.
            let status = if value <= TINY {
                Status::Solved
            } else {
                Status::NumericalError
            };
            return (x, status, it);
        };
        let decrement = eval.decrement;
        if !decrement.is_finite() {
            return (x, Status::NumericalError, it);
        }
        let scale = objective.decrement_scale(value);
        if decrement <= settings.newton_decrement_tolerance * scale || polishing >= 3 {
            return (x, Status::Solved, it);
        }
        if decrement <= settings.newton_quadratic_region * scale {
            x = objective.moved(&x, &step, 1.0);
            eval = objective.evaluate(&x);
            polishing += 1;
            continue;
        }
        let armijo =
            |v: f64, t: f64| v.is_finite() && v < value && v <= value - 0.25 * t * decrement;
        let full = objective.moved(&x, &step, 1.0);
        let at_full = objective.evaluate(&full);
        if armijo(at_full.value, 1.0) {
            (x, eval) = (full, at_full);
            continue;
        }
        let mut t = 0.5;
        let mut accepted = false;
        for _ in 1..60 {
            let trial = objective.moved(&x, &step, t);
            if armijo(objective.value(&trial), t) {
                x = trial;
                eval = objective.evaluate(&x);
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            return (x, Status::NumericalError, it + 1);
        }
    }
    (x, Status::MaxIterations, settings.newton_max_iterations)
}

/// `|u|^(p−2)` for a fixed norm order p ≥ 2, cheap for integer p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Power {
    /// The norm order.
    pub p: f64,
    /// `p − 2` when it is an integer up to 4096.
    integer: Option<u32>,
    /// Below this `|u|`, `|u|^(p−2) < 1e-300`: flushed to 0.
    cutoff: f64,
}

impl Power {
    /// The power for norm order `p` (2 ≤ p < ∞).
    pub fn new(p: f64) -> Power {
        let e = p - 2.0;
        let integer = (e.fract() == 0.0 && e <= 4096.0).then_some(e as u32);
        let cutoff = if e > 0.0 { TINY.powf(1.0 / e) } else { 0.0 };
        Power { p, integer, cutoff }
    }

    /// `|u|^(p−2)` of `au = |u|`.
    #[inline(always)]
    pub(crate) fn pm2(&self, au: f64) -> f64 {
        match self.integer {
            Some(0) => 1.0,
            _ if au < self.cutoff => 0.0,
            Some(k) => integer_power(au, k),
            None => au.powf(self.p - 2.0),
        }
    }

    /// [`Power::pm2`] of `N` values at once, branch-free per value so that the compiler
    /// vectorizes it. Bases below the cutoff are raised as the cutoff (and the result then set
    /// to 0), so no product ever falls into the slow subnormal range.
    #[inline(always)]
    pub(crate) fn pm2_all<const N: usize>(&self, au: &[f64; N]) -> [f64; N] {
        match self.integer {
            Some(0) => [1.0; N],
            Some(mut k) => {
                let mut x = [0.0; N];
                for i in 0..N {
                    x[i] = au[i].max(self.cutoff);
                }
                let mut acc = [1.0; N];
                while k > 0 {
                    if k & 1 == 1 {
                        for i in 0..N {
                            acc[i] *= x[i];
                        }
                    }
                    k >>= 1;
                    if k > 0 {
                        for i in 0..N {
                            x[i] *= x[i];
                        }
                    }
                }
                for i in 0..N {
                    if au[i] < self.cutoff {
                        acc[i] = 0.0;
                    }
                }
                acc
            }
            None => au.map(|a| self.pm2(a)),
        }
    }
}

/// `x^k` by binary exponentiation, inlined (the libm `powi` is an out-of-line call that costs
/// more than the few multiplications small norm orders need).
#[inline(always)]
fn integer_power(mut x: f64, mut k: u32) -> f64 {
    let mut acc = 1.0;
    // No squaring past the highest bit: x^(2^j) ≥ x^k for |x| < 1, so nothing underflows
    // into subnormals (slow on x86) unless the result itself does.
    while k > 0 {
        if k & 1 == 1 {
            acc *= x;
        }
        k >>= 1;
        if k > 0 {
            x *= x;
        }
    }
    acc
}

/// The first two derivatives `(φ′(t), φ″(t))` of a function of one variable: a closure, or a
/// type whose evaluation is inlined where the search is (a closure's body is a function of its
/// own, compiled for the baseline CPU even where the search runs in wider registers).
pub(crate) trait Derivatives {
    /// `(φ′(t), φ″(t))`.
    fn at(&self, t: f64) -> (f64, f64);
}

impl<F: Fn(f64) -> (f64, f64)> Derivatives for F {
    #[inline(always)]
    fn at(&self, t: f64) -> (f64, f64) {
        self(t)
    }
}

/// Minimizes a convex φ on t ∈ [0, 1] from `derivs(t) = (φ′(t), φ″(t))`: an end where φ′ does
/// not change sign, else [`minimize_on_bracket`]; returns t and the derivative evaluations.
#[inline(always)]
pub(crate) fn minimize_on_unit_interval(derivs: impl Derivatives) -> (f64, u32) {
    let (g0, _) = derivs.at(0.0);
    if g0 >= 0.0 {
        return (0.0, 1);
    }
    let (g1, _) = derivs.at(1.0);
    if g1 <= 0.0 {
        return (1.0, 2);
    }
    let (t, evaluations) = minimize_on_bracket(derivs, 0.0, 1.0);
    (t, evaluations + 2)
}

/// The root of φ′ on `[lo, hi]` for a convex φ with `φ′(lo) ≤ 0 ≤ φ′(hi)`, from `derivs(λ) =
/// (φ′, φ″)`: Newton's step where it stays in the bracket and at least halves the previous
/// step, bisection otherwise (so the bracket shrinks at least geometrically even where Newton
/// crawls, as it does on the nearly piecewise-linear φ of p = 1000). Stops when the step is at
/// rounding level of the bracket; returns λ and the evaluations.
#[inline(always)]
pub(crate) fn minimize_on_bracket(
    derivs: impl Derivatives,
    mut lo: f64,
    mut hi: f64,
) -> (f64, u32) {
    let mut t = 0.5 * (lo + hi);
    let (mut step, mut previous_step) = (hi - lo, hi - lo);
    for evaluations in 1..=300u32 {
        let (g, h) = derivs.at(t);
        if g == 0.0 {
            return (t, evaluations);
        }
        if g < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - g / h;
        let usable =
            h > 0.0 && newton > lo && newton < hi && (2.0 * g).abs() <= (previous_step * h).abs();
        previous_step = step;
        if usable {
            step = g / h;
            t = newton;
        } else {
            step = 0.5 * (hi - lo);
            t = lo + step;
        }
        let rounding = 4.0 * f64::EPSILON * (lo.abs().max(hi.abs()) + (hi - lo));
        if step.abs() <= rounding || hi - lo <= rounding {
            return (t, evaluations);
        }
    }
    (t, 300)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_and_real_powers_agree() {
        // Independent reference: powf; tolerance 1e-13 relative (binary exponentiation rounds
        // once per multiplication, at most ~12 for p ≤ 1000).
        for p in [2.0, 3.0, 4.0, 7.0, 10.0, 1000.0, 2.5, 13.7] {
            let pw = Power::new(p);
            for au in [0.0, 1e-5, 0.3, 0.999, 1.0] {
                let want = if p == 2.0 {
                    1.0
                } else {
                    f64::powf(au, p - 2.0)
                };
                let got = pw.pm2(au);
                if want < TINY {
                    assert!(got < TINY * 10.0, "p = {p}, |u| = {au}: {got}");
                } else {
                    assert!(
                        (got - want).abs() <= 1e-13 * want,
                        "p = {p}, |u| = {au}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_vectorized_power_equals_the_scalar_one() {
        for p in [2.0, 3.0, 4.0, 10.0, 1000.0, 2.5] {
            let pw = Power::new(p);
            let au = [0.0, 1e-300, 1e-5, 0.2, 0.5, 0.75, 0.999, 1.0];
            let all = pw.pm2_all(&au);
            for i in 0..au.len() {
                assert_eq!(all[i], pw.pm2(au[i]), "p = {p}, |u| = {}", au[i]);
            }
        }
    }

    /// f(x) = (x₀ − 1)⁴ + (x₁ + 2)² + x₀ x₁ / 10 is strictly convex near its minimizer; the
    /// stationarity residual at Newton's answer is checked by finite differences of f itself.
    struct Quartic;

    impl NewtonObjective for Quartic {
        type Point = [f64; 2];
        fn evaluate(&self, x: &[f64; 2]) -> Evaluation<[f64; 2]> {
            let (a, b) = (x[0] - 1.0, x[1] + 2.0);
            let g = [4.0 * a * a * a + x[1] / 10.0, 2.0 * b + x[0] / 10.0];
            let h = [12.0 * a * a, 0.1, 2.0];
            let det = h[0] * h[2] - h[1] * h[1];
            let step = (h[0] > 0.0 && det > 0.0).then(|| {
                [
                    -(h[2] * g[0] - h[1] * g[1]) / det,
                    -(h[0] * g[1] - h[1] * g[0]) / det,
                ]
            });
            let decrement = step.map_or(0.0, |s| -(g[0] * s[0] + g[1] * s[1]));
            Evaluation {
                value: self.value(x),
                step,
                decrement,
            }
        }
        fn value(&self, x: &[f64; 2]) -> f64 {
            (x[0] - 1.0).powi(4) + (x[1] + 2.0).powi(2) + x[0] * x[1] / 10.0 + 10.0
        }
        fn moved(&self, x: &[f64; 2], s: &[f64; 2], t: f64) -> [f64; 2] {
            [x[0] + t * s[0], x[1] + t * s[1]]
        }
    }

    #[test]
    fn damped_newton_reaches_a_stationary_point_from_far_away() {
        let (x, status, its) = damped_newton(&Quartic, [40.0, -30.0], &Settings::default());
        assert_eq!(status, Status::Solved);
        assert!(its > 5 && its < 100, "{its} steps");
        // Central differences of f with h = 1e-5: truncation O(h²) and rounding 1e-11/h, so a
        // gradient below 1e-5 means stationary.
        let h = 1e-5;
        for k in 0..2 {
            let (mut up, mut down) = (x, x);
            up[k] += h;
            down[k] -= h;
            let d = (Quartic.value(&up) - Quartic.value(&down)) / (2.0 * h);
            assert!(d.abs() < 1e-5, "df/dx{k} = {d} at {x:?}");
        }
    }

    #[test]
    fn the_iteration_limit_is_reported() {
        let settings = Settings {
            newton_max_iterations: 2,
            ..Settings::default()
        };
        let (_, status, its) = damped_newton(&Quartic, [40.0, -30.0], &settings);
        assert_eq!((status, its), (Status::MaxIterations, 2));
    }
}
