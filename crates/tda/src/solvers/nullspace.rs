//! Exact fast paths in the nullspace parameterization `f = f_p + N λ`.
//!
//! With `y = f − c = a + N λ` (a = f_p − c), a p-norm problem becomes a problem in λ ∈ R^r:
//! - unconstrained, 2 ≤ p < ∞: the damped Newton of [`super::newton`] on Σ|y_i/s|^p (scaled
//!   so that p = 1000 neither overflows nor underflows), any r;
//! - p = ∞ and p = 1, with or without linear limits: small LPs solved by the exact simplex of
//!   [`super::lp`], any r;
//! - the feasibility of linear limits on λ, by the same simplex.
//!
//! - p = 2 with limits: the nearest point of the feasible polytope to `−Nᵀa` by the dual
//!   active-set method of [`super::nearest`], any r.
//!
//! With limits and 2 < p < ∞ an exact path exists for r = 2 only, the feasible polygon's edge
//! search; it lives in [`super::planar`], since r = 2 is exactly the 8-cable case, which always
//! has the array form. Other r take the log-barrier method of [`super::barrier`], built on the
//! objective here.

use super::lp::{self, LpOutcome};
use super::newton::{damped_newton, Evaluation, NewtonObjective, Power};
use crate::settings::Settings;
use crate::Status;
use nalgebra::{DMatrix, DVector};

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

    /// Row `i` of G, for `r` columns.
    pub(crate) fn row(&self, i: usize, r: usize) -> &[f64] {
        &self.g[i * r..(i + 1) * r]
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
    /// No minimizer, with `status`.
    pub(crate) fn failed(r: usize, status: Status, iterations: u32) -> Self {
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

/// Σ|u_i|^p with u = (a + N λ)/s, as a [`NewtonObjective`] in λ ∈ R^r.
pub(crate) struct PNormObjective<'a> {
    a: &'a DVector<f64>,
    n: &'a DMatrix<f64>,
    power: Power,
    inv_s: f64,
}

impl<'a> PNormObjective<'a> {
    /// The objective of order `p` scaled by s = max |a + N start| (so that no power of a value
    /// at `start` overflows), `None` when that is 0 (`start` is then a minimizer).
    pub(crate) fn new(
        a: &'a DVector<f64>,
        n: &'a DMatrix<f64>,
        p: f64,
        start: &DVector<f64>,
    ) -> Option<Self> {
        let s = (a + n * start)
            .iter()
            .fold(0.0f64, |acc, v| acc.max(v.abs()));
        (s != 0.0).then(|| PNormObjective {
            a,
            n,
            power: Power::new(p),
            inv_s: 1.0 / s,
        })
    }

    /// Value, gradient and Hessian at λ.
    pub(crate) fn derivatives(&self, lambda: &DVector<f64>) -> (f64, DVector<f64>, DMatrix<f64>) {
        let (n, p, inv_s) = (self.n, self.power.p, self.inv_s);
        let y = self.a + n * lambda;
        let r = n.ncols();
        let mut value = 0.0;
        let mut gu = DVector::zeros(y.len());
        let mut hu = DVector::zeros(y.len());
        for i in 0..y.len() {
            let u = y[i] * inv_s;
            let au = u.abs();
            let pm2 = self.power.pm2(au);
            value += pm2 * au * au;
            gu[i] = p * pm2 * u * inv_s;
            hu[i] = p * (p - 1.0) * pm2 * inv_s * inv_s;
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
}

impl NewtonObjective for PNormObjective<'_> {
    type Point = DVector<f64>;

    fn evaluate(&self, lambda: &DVector<f64>) -> Evaluation<DVector<f64>> {
        let (value, grad, hess) = self.derivatives(lambda);
        Evaluation::from_derivatives(value, &grad, hess)
    }

    fn value(&self, lambda: &DVector<f64>) -> f64 {
        (self.a + self.n * lambda)
            .iter()
            .map(|v| {
                let au = (v * self.inv_s).abs();
                self.power.pm2(au) * au * au
            })
            .sum()
    }

    fn moved(&self, x: &DVector<f64>, step: &DVector<f64>, t: f64) -> DVector<f64> {
        x + step * t
    }
}

/// Minimizes ‖a + N λ‖_p, 2 ≤ p < ∞, from `start` by damped Newton, any r.
pub(crate) fn pnorm_unconstrained(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    p: f64,
    start: &DVector<f64>,
    settings: &Settings,
) -> LambdaOutcome {
    let r = n.ncols();
    let Some(objective) = PNormObjective::new(a, n, p, start) else {
        return LambdaOutcome {
            lambda: start.clone(),
            status: Status::Solved,
            iterations: 0,
        };
    };
    match damped_newton(&objective, start.clone(), settings) {
        (lambda, Status::Solved, iterations) => LambdaOutcome {
            lambda,
            status: Status::Solved,
            iterations,
        },
        (_, status, iterations) => LambdaOutcome::failed(r, status, iterations),
    }
}

/// Minimizes ‖a + N λ‖_∞ subject to `limits`, as the LP `min τ s.t. |a + Nλ| ≤ τ, limits`.
pub fn inf_norm(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    limits: &Limits,
    settings: &Settings,
) -> LambdaOutcome {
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
    from_lp(lp::minimize(&c, &rows, &b, settings), r)
}

/// Minimizes ‖a + N λ‖₁ subject to `limits`, as the LP `min Σ τ_i s.t. |a + Nλ| ≤ τ, limits`.
pub(crate) fn one_norm(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    limits: &Limits,
    settings: &Settings,
) -> LambdaOutcome {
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
    from_lp(lp::minimize(&c, &rows, &b, settings), r)
}

/// The largest margin `s` with `f_min + s ≤ f_p + N λ ≤ f_max − α s` (the LP in (λ, s) of the
/// optimally-safe method), by the exact simplex: `(λ, s, pivots)`, `None` when the simplex
/// stopped without an answer (pivot limit, numerical failure, or an unbounded margin, which
/// needs every cable free of both limits: impossible with `f_min ≤ f_max`).
pub(crate) fn max_margin(
    particular: &DVector<f64>,
    basis: &DMatrix<f64>,
    f_min: &DVector<f64>,
    f_max: &DVector<f64>,
    alpha: f64,
    settings: &Settings,
) -> Option<(DVector<f64>, f64, u32)> {
    let (m, r) = (basis.nrows(), basis.ncols());
    let d = r + 1;
    let mut rows = Vec::with_capacity(2 * m * d);
    let mut b = Vec::with_capacity(2 * m);
    for i in 0..m {
        // −N_i λ + s ≤ f_p,i − f_min,i
        rows.extend(basis.row(i).iter().map(|v| -v));
        rows.push(1.0);
        b.push(particular[i] - f_min[i]);
    }
    for i in 0..m {
        // N_i λ + α s ≤ f_max,i − f_p,i
        rows.extend(basis.row(i).iter().copied());
        rows.push(alpha);
        b.push(f_max[i] - particular[i]);
    }
    let mut c = vec![0.0; d];
    c[r] = -1.0;
    match lp::minimize(&c, &rows, &b, settings) {
        LpOutcome::Optimal { x, pivots } => {
            Some((DVector::from_column_slice(&x[..r]), x[r], pivots))
        }
        _ => None,
    }
}

/// Whether `limits` on λ ∈ R^r admit some λ, by the simplex, with its pivots; `None` when the
/// simplex stopped without a verdict (pivot limit or a numerical failure), which must not be
/// read as "infeasible".
pub fn feasible(limits: &Limits, r: usize, settings: &Settings) -> Option<(bool, u32)> {
    match lp::minimize(&vec![0.0; r], &limits.g, &limits.h, settings) {
        LpOutcome::Optimal { pivots, .. } => Some((true, pivots)),
        LpOutcome::Infeasible { pivots } => Some((false, pivots)),
        LpOutcome::IterationLimit | LpOutcome::Numerical => None,
    }
}

/// `min ‖a + N λ‖₂` within `limits` for an orthonormal N: since `‖a + N λ‖² = ‖λ + Nᵀa‖² +
/// ‖a − N Nᵀa‖²`, the nearest point of the limits' polytope to `−Nᵀa`
/// ([`super::nearest::nearest_point`]); the steps are its active-set changes.
pub(crate) fn two_norm(
    a: &DVector<f64>,
    n: &DMatrix<f64>,
    limits: &Limits,
    settings: &Settings,
) -> LambdaOutcome {
    let r = n.ncols();
    let start: Vec<f64> = (-n.tr_mul(a)).iter().copied().collect();
    match super::nearest::nearest_point(&start, &limits.g, &limits.h, settings) {
        super::nearest::NearestOutcome::Solved { x, steps, .. } => LambdaOutcome {
            lambda: DVector::from_vec(x),
            status: Status::Solved,
            iterations: steps,
        },
        super::nearest::NearestOutcome::Infeasible { steps } => {
            LambdaOutcome::failed(r, Status::Infeasible, steps)
        }
        super::nearest::NearestOutcome::Failed => {
            LambdaOutcome::failed(r, Status::NumericalError, 0)
        }
    }
}

/// [`feasible`] with its point: `Some(Ok((λ, pivots)))` with λ within `limits` (up to the
/// simplex's feasibility slack), `Some(Err(pivots))` when they admit none, `None` when the
/// simplex stopped without a verdict.
pub(crate) fn feasible_point(
    limits: &Limits,
    r: usize,
    settings: &Settings,
) -> Option<Result<(Vec<f64>, u32), u32>> {
    match lp::minimize(&vec![0.0; r], &limits.g, &limits.h, settings) {
        LpOutcome::Optimal { x, pivots } => Some(Ok((x, pivots))),
        LpOutcome::Infeasible { pivots } => Some(Err(pivots)),
        LpOutcome::IterationLimit | LpOutcome::Numerical => None,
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
