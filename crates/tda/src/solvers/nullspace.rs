//! Exact fast paths in the nullspace parameterization `f = f_p + N λ`.
//!
//! With `y = f − c = a + N λ` (a = f_p − c), a p-norm problem becomes a problem in λ ∈ R^r:
//! - unconstrained, 2 ≤ p < ∞: damped Newton on Σ|y_i/s|^p (scaled so that p = 1000 neither
//!   overflows nor underflows), any r;
//! - with linear limits, 2 ≤ p < ∞, r = 2: the unconstrained minimizer if it is feasible,
//!   otherwise the best point on the edges of the feasible polygon that lie on constraints the
//!   unconstrained minimizer violates (at the optimum at least one active constraint is
//!   violated by it), then snapped exactly onto its active line(s);
//! - p = ∞ and p = 1: small LPs solved by the exact simplex of [`super::lp`], any r.

use super::lp::{self, LpOutcome};
use super::polygon::{HalfPlane, Polygon};
use crate::Status;
use nalgebra::{DMatrix, DVector};

/// Newton stops when the squared Newton decrement falls below this fraction of the objective.
const NEWTON_DECREMENT_TOL: f64 = 1e-24;
/// Below this squared decrement (relative), Newton takes full steps without a line search.
const QUADRATIC_REGION: f64 = 1e-8;
/// Newton iteration limit (p = 1000 from a good start needs a few dozen).
const NEWTON_MAX_ITER: u32 = 400;

/// Linear limits on λ: rows `g_i λ ≤ h_i`.
#[derive(Debug, Clone, Default)]
pub struct Limits {
    /// Row-major m × r.
    pub g: Vec<f64>,
    /// Right-hand sides.
    pub h: Vec<f64>,
}

impl Limits {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.h.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }

    /// Appends `f_p + N λ ≥ lo` (as `−N_i λ ≤ f_p,i − lo_i`) for every cable, relaxed by `slack`.
    pub fn push_lower(
        &mut self,
        particular: &DVector<f64>,
        basis: &DMatrix<f64>,
        lo: &DVector<f64>,
        slack: f64,
    ) {
        for i in 0..basis.nrows() {
            self.g.extend(basis.row(i).iter().map(|v| -v));
            self.h.push(particular[i] - lo[i] + slack);
        }
    }

    /// Appends `f_p + N λ ≤ hi` for every cable, relaxed by `slack`.
    pub fn push_upper(
        &mut self,
        particular: &DVector<f64>,
        basis: &DMatrix<f64>,
        hi: &DVector<f64>,
        slack: f64,
    ) {
        for i in 0..basis.nrows() {
            self.g.extend(basis.row(i).iter().copied());
            self.h.push(hi[i] - particular[i] + slack);
        }
    }

    fn row(&self, i: usize, r: usize) -> &[f64] {
        &self.g[i * r..(i + 1) * r]
    }

    fn violation(&self, i: usize, lambda: &DVector<f64>) -> f64 {
        let r = lambda.len();
        self.row(i, r)
            .iter()
            .zip(lambda.iter())
            .map(|(g, l)| g * l)
            .sum::<f64>()
            - self.h[i]
    }
}

/// A fast-path answer in λ coordinates.
#[derive(Debug, Clone)]
pub struct LambdaOutcome {
    /// The minimizer (NaN when the status carries none).
    pub lambda: DVector<f64>,
    /// How it ended.
    pub status: Status,
    /// Newton steps, 1-D steps or simplex pivots.
    pub iterations: u32,
}

impl LambdaOutcome {
    fn failed(r: usize, status: Status, iterations: u32) -> Self {
        LambdaOutcome {
            lambda: DVector::from_element(r, f64::NAN),
            status,
            iterations,
        }
    }
}

/// ‖y‖_p computed without overflow, p ∈ [1, ∞].
pub fn pnorm(y: &DVector<f64>, p: f64) -> f64 {
    let s = y.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    if p.is_infinite() || s == 0.0 {
        return s;
    }
    s * y
        .iter()
        .map(|v| (v.abs() / s).powf(p))
        .sum::<f64>()
        .powf(1.0 / p)
}

/// Σ|u_i|^p, its gradient and Hessian in λ, with u = (a + N λ)/s.
fn derivatives(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    lambda: &DVector<f64>,
    p: f64,
    s: f64,
) -> (f64, DVector<f64>, DMatrix<f64>) {
    let y = a + n * lambda;
    let r = n.ncols();
    let mut value = 0.0;
    let mut gu = DVector::zeros(y.len());
    let mut hu = DVector::zeros(y.len());
    for i in 0..y.len() {
        let u = y[i] / s;
        let au = u.abs();
        let pm2 = if p == 2.0 { 1.0 } else { au.powf(p - 2.0) };
        value += pm2 * au * au;
        gu[i] = p * pm2 * u / s;
        hu[i] = p * (p - 1.0) * pm2 / (s * s);
    }
    let grad = n.tr_mul(&gu);
    let mut hess = DMatrix::zeros(r, r);
    for i in 0..y.len() {
        for j in 0..r {
            for k in j..r {
                hess[(j, k)] += hu[i] * n[(i, j)] * n[(i, k)];
            }
        }
    }
    for j in 0..r {
        for k in 0..j {
            hess[(j, k)] = hess[(k, j)];
        }
    }
    (value, grad, hess)
}

fn objective(a: &DVector<f64>, n: &DMatrix<f64>, lambda: &DVector<f64>, p: f64, s: f64) -> f64 {
    (a + n * lambda).iter().map(|v| (v.abs() / s).powf(p)).sum()
}

/// Minimizes ‖a + N λ‖_p, 2 ≤ p < ∞, from `start` by damped Newton.
pub fn pnorm_unconstrained(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    p: f64,
    start: &DVector<f64>,
) -> LambdaOutcome {
    let r = n.ncols();
    let mut lambda = start.clone();
    let s = (a + n * &lambda)
        .iter()
        .fold(0.0f64, |acc, v| acc.max(v.abs()));
    if s == 0.0 {
        return LambdaOutcome {
            lambda,
            status: Status::Solved,
            iterations: 0,
        };
    }
    let mut polishing = 0;
    for it in 0..NEWTON_MAX_ITER {
        let (value, grad, hess) = derivatives(a, n, &lambda, p, s);
        let Some(chol) = hess.cholesky() else {
            // Singular Hessian: y = 0 on every cable with curvature, i.e. the minimum 0 is hit.
            return if value <= 1e-300 {
                LambdaOutcome {
                    lambda,
                    status: Status::Solved,
                    iterations: it,
                }
            } else {
                LambdaOutcome::failed(r, Status::NumericalError, it)
            };
        };
        let step = -chol.solve(&grad);
        let decrement = -grad.dot(&step);
        if !decrement.is_finite() {
            return LambdaOutcome::failed(r, Status::NumericalError, it);
        }
        if decrement <= NEWTON_DECREMENT_TOL * value.max(1e-300) || polishing >= 3 {
            return LambdaOutcome {
                lambda,
                status: Status::Solved,
                iterations: it,
            };
        }
        if decrement <= QUADRATIC_REGION * value {
            // Inside the quadratic region the full step is right; the objective can no longer
            // show a decrease above rounding, so no line search.
            lambda += step;
            polishing += 1;
            continue;
        }
        // Armijo backtracking.
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..60 {
            let trial = &lambda + &step * t;
            let v = objective(a, n, &trial, p, s);
            if v.is_finite() && v < value && v <= value - 0.25 * t * decrement {
                lambda = trial;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted {
            return LambdaOutcome::failed(r, Status::NumericalError, it + 1);
        }
    }
    LambdaOutcome::failed(r, Status::MaxIterations, NEWTON_MAX_ITER)
}

/// Minimizes ‖a + N λ‖_p, 2 ≤ p < ∞, over the polygon `limits` (requires r = 2).
pub fn pnorm_polygon(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    p: f64,
    limits: &Limits,
    start: &DVector<f64>,
) -> LambdaOutcome {
    debug_assert_eq!(n.ncols(), 2);
    let free = pnorm_unconstrained(a, n, p, start);
    if free.status != Status::Solved {
        return free;
    }
    let mut iterations = free.iterations;
    let violated: Vec<usize> = (0..limits.len())
        .filter(|&i| limits.violation(i, &free.lambda) > 0.0)
        .collect();
    if violated.is_empty() {
        return free;
    }
    let Some(poly) = polygon(limits, a, 1e4) else {
        return LambdaOutcome::failed(2, Status::Infeasible, iterations);
    };
    let s = (a + n * &free.lambda)
        .iter()
        .fold(0.0f64, |acc, v| acc.max(v.abs()))
        .max(1e-300);
    let k = poly.vertices.len();
    let mut best: Option<(f64, DVector<f64>, usize, f64)> = None;
    for pass in 0..2 {
        for e in 0..k {
            let on_violated = poly.labels[e].is_some_and(|l| violated.contains(&l));
            if (pass == 0 && !on_violated) || (pass == 1 && best.is_some()) {
                continue;
            }
            let p0 = DVector::from_column_slice(&poly.vertices[e]);
            let p1 = DVector::from_column_slice(&poly.vertices[(e + 1) % k]);
            let (t, steps) = minimize_on_segment(a, n, p, s, &p0, &p1);
            iterations += steps;
            let point = &p0 + (&p1 - &p0) * t;
            let value = objective(a, n, &point, p, s);
            if best.as_ref().is_none_or(|b| value < b.0) {
                best = Some((value, point, e, t));
            }
        }
    }
    let Some((_, mut lambda, e, t)) = best else {
        return LambdaOutcome::failed(2, Status::NumericalError, iterations);
    };
    // Snap exactly onto the active constraint line(s); the polygon's vertices carry the rounding
    // of its bounding box.
    let prev = (e + k - 1) % k;
    let next = (e + 1) % k;
    let active: Vec<usize> = if t <= 1e-12 {
        [poly.labels[prev], poly.labels[e]]
            .into_iter()
            .flatten()
            .collect()
    } else if t >= 1.0 - 1e-12 {
        [poly.labels[e], poly.labels[next]]
            .into_iter()
            .flatten()
            .collect()
    } else {
        poly.labels[e].into_iter().collect()
    };
    snap(&mut lambda, limits, &active);
    LambdaOutcome {
        lambda,
        status: Status::Solved,
        iterations,
    }
}

/// The polygon `limits` inside a square of half-width `box_factor · (1 + ‖a‖_∞ + ‖h‖_∞)`;
/// `None` when empty.
pub fn polygon(limits: &Limits, a: &DVector<f64>, box_factor: f64) -> Option<Polygon> {
    let hmax = limits.h.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    let amax = a.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    let mut poly = Polygon::square([0.0, 0.0], box_factor * (1.0 + amax + hmax));
    for i in 0..limits.len() {
        let row = limits.row(i, 2);
        if row[0].abs() + row[1].abs() < 1e-14 {
            if limits.h[i] < 0.0 {
                return None;
            }
            continue;
        }
        poly.clip(
            &HalfPlane {
                a: [row[0], row[1]],
                b: limits.h[i],
            },
            i,
        );
        if poly.is_empty() {
            return None;
        }
    }
    Some(poly)
}

fn snap(lambda: &mut DVector<f64>, limits: &Limits, active: &[usize]) {
    match active {
        [i] => {
            let g = limits.row(*i, 2);
            let v = limits.violation(*i, lambda);
            let gg = g[0] * g[0] + g[1] * g[1];
            lambda[0] -= v * g[0] / gg;
            lambda[1] -= v * g[1] / gg;
        }
        [i, j] if i != j => {
            let (gi, gj) = (limits.row(*i, 2), limits.row(*j, 2));
            let det = gi[0] * gj[1] - gi[1] * gj[0];
            if det.abs() > 1e-12 {
                let (hi, hj) = (limits.h[*i], limits.h[*j]);
                lambda[0] = (hi * gj[1] - gi[1] * hj) / det;
                lambda[1] = (gi[0] * hj - hi * gj[0]) / det;
            } else {
                snap(lambda, limits, &[*i]);
            }
        }
        _ => {}
    }
}

/// Minimizes the convex φ(t) = Σ|u(t)|^p on t ∈ [0, 1] along p0 → p1 (safeguarded Newton).
fn minimize_on_segment(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    p: f64,
    s: f64,
    p0: &DVector<f64>,
    p1: &DVector<f64>,
) -> (f64, u32) {
    let y0 = (a + n * p0) / s;
    let dy = (n * (p1 - p0)) / s;
    let derivs = |t: f64| -> (f64, f64) {
        let (mut d1, mut d2) = (0.0, 0.0);
        for i in 0..y0.len() {
            let u = y0[i] + t * dy[i];
            let au = u.abs();
            let pm2 = if p == 2.0 { 1.0 } else { au.powf(p - 2.0) };
            d1 += pm2 * u * dy[i];
            d2 += (p - 1.0) * pm2 * dy[i] * dy[i];
        }
        (d1, d2)
    };
    minimize_on_unit_interval(derivs)
}

/// Minimizes a convex φ on t ∈ [0, 1] from `derivs(t) = (φ′(t), φ″(t))` by Newton safeguarded
/// with bisection; returns t and the number of derivative evaluations.
pub(crate) fn minimize_on_unit_interval(derivs: impl Fn(f64) -> (f64, f64)) -> (f64, u32) {
    let (g0, _) = derivs(0.0);
    if g0 >= 0.0 {
        return (0.0, 1);
    }
    let (g1, _) = derivs(1.0);
    if g1 <= 0.0 {
        return (1.0, 2);
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut t = 0.5;
    for it in 0..200u32 {
        let (g, h) = derivs(t);
        if g == 0.0 {
            return (t, it + 3);
        }
        if g < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        if hi - lo <= 1e-15 {
            return (0.5 * (lo + hi), it + 3);
        }
        let newton = t - g / h;
        t = if h > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        // Newton converged when the step is at rounding level.
        if (newton - t).abs() < f64::EPSILON && (g / h).abs() <= 1e-15 * (1.0 + t.abs()) {
            return (t, it + 3);
        }
    }
    (t, 203)
}

/// Minimizes ‖a + N λ‖_∞ subject to `limits`, as the LP `min τ s.t. |a + Nλ| ≤ τ, limits`.
pub fn inf_norm(a: &DVector<f64>, n: &DMatrix<f64>, limits: &Limits) -> LambdaOutcome {
    let (m, r) = (n.nrows(), n.ncols());
    let d = r + 1;
    let mut rows = Vec::with_capacity((2 * m + limits.len()) * d);
    let mut b = Vec::with_capacity(2 * m + limits.len());
    for i in 0..m {
        for sign in [1.0, -1.0] {
            rows.extend(n.row(i).iter().map(|v| sign * v));
            rows.push(-1.0);
            b.push(-sign * a[i]);
        }
    }
    for i in 0..limits.len() {
        rows.extend_from_slice(limits.row(i, r));
        rows.push(0.0);
        b.push(limits.h[i]);
    }
    let mut c = vec![0.0; d];
    c[r] = 1.0;
    from_lp(lp::minimize(&c, &rows, &b), r)
}

/// Minimizes ‖a + N λ‖₁ subject to `limits`, as the LP `min Σ τ_i s.t. |a + Nλ| ≤ τ, limits`.
pub fn one_norm(a: &DVector<f64>, n: &DMatrix<f64>, limits: &Limits) -> LambdaOutcome {
    let (m, r) = (n.nrows(), n.ncols());
    let d = r + m;
    let mut rows = Vec::with_capacity((2 * m + limits.len()) * d);
    let mut b = Vec::new();
    for i in 0..m {
        for sign in [1.0, -1.0] {
            rows.extend(n.row(i).iter().map(|v| sign * v));
            rows.extend((0..m).map(|k| if k == i { -1.0 } else { 0.0 }));
            b.push(-sign * a[i]);
        }
    }
    for i in 0..limits.len() {
        rows.extend_from_slice(limits.row(i, r));
        rows.extend(std::iter::repeat_n(0.0, m));
        b.push(limits.h[i]);
    }
    let c: Vec<f64> = (0..d).map(|k| if k < r { 0.0 } else { 1.0 }).collect();
    from_lp(lp::minimize(&c, &rows, &b), r)
}

/// Whether `limits` admits some λ (r = 2 through the polygon, otherwise through the simplex),
/// with the work done; `None` when the simplex stopped without a verdict (pivot limit or a
/// numerical failure), which must not be read as "infeasible".
pub fn feasible(limits: &Limits, r: usize) -> Option<(bool, u32)> {
    if r == 2 {
        let zero = DVector::zeros(2);
        // A box-limited λ satisfies ‖λ‖ = ‖f − f_p‖ ≤ √m · max|h|: the square contains it.
        let factor = 2.0 * (limits.len() as f64).sqrt();
        Some((
            polygon(limits, &zero, factor).is_some(),
            limits.len() as u32,
        ))
    } else {
        match lp::minimize(&vec![0.0; r], &limits.g, &limits.h) {
            LpOutcome::Optimal { pivots, .. } => Some((true, pivots)),
            LpOutcome::Infeasible { pivots } => Some((false, pivots)),
            LpOutcome::IterationLimit | LpOutcome::Numerical => None,
        }
    }
}

fn from_lp(outcome: LpOutcome, r: usize) -> LambdaOutcome {
    match outcome {
        LpOutcome::Optimal { x, pivots } => LambdaOutcome {
            lambda: DVector::from_column_slice(&x[..r]),
            status: Status::Solved,
            iterations: pivots,
        },
        LpOutcome::Infeasible { pivots } => LambdaOutcome::failed(r, Status::Infeasible, pivots),
        LpOutcome::IterationLimit => LambdaOutcome::failed(r, Status::MaxIterations, 0),
        LpOutcome::Numerical => LambdaOutcome::failed(r, Status::NumericalError, 0),
    }
}
