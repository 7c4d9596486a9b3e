//! The general path: every p-norm variant and the feasibility test as conic programs solved
//! by Clarabel, for any number of cables.
//!
//! Tensions are scaled by s = max(|f_min|, |f_max|, |w|) so that the solver sees O(1) data
//! (this is what lets p = 1000 converge). p = 2 is a QP, p = 1 and p = ∞ are LPs, any other
//! p ≥ 1 uses n power cones: `(r_i, t, f_i − c_i) ∈ K_pow(1/p)` with `Σ r_i = t`, which
//! encodes `‖f − c‖_p ≤ t`.

use crate::settings::Settings;
use crate::{Constraint, Problem, Solution, Status};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
    SupportedConeT::{NonnegativeConeT, PowerConeT, ZeroConeT},
};
use nalgebra::DVector;

/// Triplet builder for Clarabel's `A x + s = b` form.
struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Rows {
    fn new() -> Self {
        Rows {
            i: vec![],
            j: vec![],
            v: vec![],
            b: vec![],
            cones: vec![],
        }
    }
    /// Adds one row `Σ coeffs · x + s = rhs`.
    fn row(&mut self, coeffs: &[(usize, f64)], rhs: f64) {
        let r = self.b.len();
        for &(j, v) in coeffs {
            if v != 0.0 {
                self.i.push(r);
                self.j.push(j);
                self.v.push(v);
            }
        }
        self.b.push(rhs);
    }
}

fn scale_of(problem: &Problem) -> f64 {
    problem
        .f_min
        .iter()
        .chain(problem.f_max.iter())
        .chain(problem.wrench.iter())
        .fold(0.0f64, |acc, v| acc.max(v.abs()))
        .max(1e-12)
}

/// Equality rows `W f̃ = w̃` followed by the declared limit rows (each relaxed by `slack`, scaled).
fn equilibrium_and_limits(
    rows: &mut Rows,
    problem: &Problem,
    s: f64,
    constraint: Constraint,
    slack: f64,
) {
    let n = problem.cable_count();
    for k in 0..6 {
        let coeffs: Vec<(usize, f64)> = (0..n).map(|j| (j, problem.w[(k, j)])).collect();
        rows.row(&coeffs, problem.wrench[k] / s);
    }
    rows.cones.push(ZeroConeT(6));
    if constraint != Constraint::None {
        for j in 0..n {
            rows.row(&[(j, -1.0)], (slack - problem.f_min[j]) / s);
        }
        rows.cones.push(NonnegativeConeT(n));
    }
    if constraint == Constraint::Box {
        for j in 0..n {
            rows.row(&[(j, 1.0)], (problem.f_max[j] + slack) / s);
        }
        rows.cones.push(NonnegativeConeT(n));
    }
}

/// Clarabel's settings from ours ([`Settings::clarabel_max_iterations`] and
/// [`Settings::clarabel_tolerance`]).
fn clarabel_settings(settings: &Settings) -> DefaultSettings<f64> {
    let tol = settings.clarabel_tolerance;
    DefaultSettings {
        verbose: false,
        max_iter: settings.clarabel_max_iterations,
        tol_gap_abs: tol,
        tol_gap_rel: tol,
        tol_feas: tol,
        ..DefaultSettings::default()
    }
}

/// Outcome of a Clarabel solve, unscaled.
struct ConicOutcome {
    x: Vec<f64>,
    status: Status,
    iterations: u32,
}

fn solve_conic(
    nvars: usize,
    p_diag: Option<usize>,
    q: Vec<f64>,
    rows: Rows,
    settings: &Settings,
) -> ConicOutcome {
    let p = match p_diag {
        Some(k) => {
            let (i, j, v): (Vec<usize>, Vec<usize>, Vec<f64>) =
                (0..k)
                    .map(|d| (d, d, 1.0))
                    .fold((vec![], vec![], vec![]), |mut acc, (a, b, c)| {
                        acc.0.push(a);
                        acc.1.push(b);
                        acc.2.push(c);
                        acc
                    });
            CscMatrix::new_from_triplets(nvars, nvars, i, j, v)
        }
        None => CscMatrix::zeros((nvars, nvars)),
    };
    let m = rows.b.len();
    let a = CscMatrix::new_from_triplets(m, nvars, rows.i, rows.j, rows.v);
    let Ok(mut solver) = DefaultSolver::new(
        &p,
        &q,
        &a,
        &rows.b,
        &rows.cones,
        clarabel_settings(settings),
    ) else {
        return ConicOutcome {
            x: vec![f64::NAN; nvars],
            status: Status::NumericalError,
            iterations: 0,
        };
    };
    solver.solve();
    let status = match solver.solution.status {
        SolverStatus::Solved => Status::Solved,
        SolverStatus::AlmostSolved => Status::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Status::Infeasible,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => Status::MaxIterations,
        _ => Status::NumericalError,
    };
    ConicOutcome {
        x: solver.solution.x.clone(),
        status,
        iterations: solver.solution.iterations,
    }
}

/// `min ‖f − c‖_p s.t. W f = w` and the declared limits, for any p ≥ 1 (including ∞).
pub fn pnorm(problem: &Problem, p: f64, constraint: Constraint, c: &DVector<f64>) -> Solution {
    let n = problem.cable_count();
    let s = scale_of(problem);
    let mut rows = Rows::new();
    equilibrium_and_limits(&mut rows, problem, s, constraint, 0.0);
    let cs: Vec<f64> = c.iter().map(|v| v / s).collect();
    let (nvars, p_diag, q) = if p == 2.0 {
        // ½‖f̃ − c̃‖² = ½ f̃ᵀf̃ − c̃ᵀ f̃ + const.
        (n, Some(n), cs.iter().map(|v| -v).collect::<Vec<_>>())
    } else if p.is_infinite() {
        // Variables [f̃, t]: |f̃_i − c̃_i| ≤ t.
        let t = n;
        for i in 0..n {
            rows.row(&[(i, 1.0), (t, -1.0)], cs[i]);
            rows.row(&[(i, -1.0), (t, -1.0)], -cs[i]);
        }
        rows.cones.push(NonnegativeConeT(2 * n));
        let mut q = vec![0.0; n + 1];
        q[t] = 1.0;
        (n + 1, None, q)
    } else if p == 1.0 {
        // Variables [f̃, τ]: |f̃_i − c̃_i| ≤ τ_i.
        for i in 0..n {
            rows.row(&[(i, 1.0), (n + i, -1.0)], cs[i]);
            rows.row(&[(i, -1.0), (n + i, -1.0)], -cs[i]);
        }
        rows.cones.push(NonnegativeConeT(2 * n));
        let q = (0..2 * n).map(|k| if k < n { 0.0 } else { 1.0 }).collect();
        (2 * n, None, q)
    } else {
        // Variables [f̃, t, r]: Σ r_i = t and (r_i, t, f̃_i − c̃_i) ∈ K_pow(1/p).
        let t = n;
        let r0 = n + 1;
        let mut sum: Vec<(usize, f64)> = (0..n).map(|i| (r0 + i, 1.0)).collect();
        sum.push((t, -1.0));
        rows.row(&sum, 0.0);
        rows.cones.push(ZeroConeT(1));
        for i in 0..n {
            rows.row(&[(r0 + i, -1.0)], 0.0);
            rows.row(&[(t, -1.0)], 0.0);
            rows.row(&[(i, -1.0)], -cs[i]);
            rows.cones.push(PowerConeT(1.0 / p));
        }
        let mut q = vec![0.0; 2 * n + 1];
        q[t] = 1.0;
        (2 * n + 1, None, q)
    };
    let mut out = solve_conic(nvars, p_diag, q, rows, problem.settings());
    if constraint != Constraint::None
        && matches!(out.status, Status::NumericalError | Status::MaxIterations)
    {
        // Interior-point methods can stall on infeasible conic problems; an LP on the same
        // limits is the reliable infeasibility certificate.
        let mut rows = Rows::new();
        equilibrium_and_limits(&mut rows, problem, s, constraint, 0.0);
        let lp = solve_conic(n, None, vec![0.0; n], rows, problem.settings());
        if lp.status == Status::Infeasible {
            out.status = Status::Infeasible;
        }
    }
    finish(out, n, s)
}

/// `max s s.t. W f = w, f ≥ f_min + s·1, f ≤ f_max − α s·1` (an LP in (f, s)), for any W:
/// the tensions, the margin s and the status.
pub(crate) fn max_margin(problem: &Problem, alpha: f64) -> (Solution, f64) {
    let n = problem.cable_count();
    let scale = scale_of(problem);
    let mut rows = Rows::new();
    for k in 0..6 {
        let coeffs: Vec<(usize, f64)> = (0..n).map(|j| (j, problem.w[(k, j)])).collect();
        rows.row(&coeffs, problem.wrench[k] / scale);
    }
    rows.cones.push(ZeroConeT(6));
    let s = n;
    for j in 0..n {
        // f_j − s − f_min,j ≥ 0
        rows.row(&[(j, -1.0), (s, 1.0)], -problem.f_min[j] / scale);
    }
    for j in 0..n {
        // f_max,j − f_j − α s ≥ 0
        rows.row(&[(j, 1.0), (s, alpha)], problem.f_max[j] / scale);
    }
    rows.cones.push(NonnegativeConeT(2 * n));
    let mut q = vec![0.0; n + 1];
    q[s] = -1.0;
    let out = solve_conic(n + 1, None, q, rows, problem.settings());
    let margin = if out.status.has_tensions() {
        out.x[s] * scale
    } else {
        f64::NAN
    };
    (finish(out, n, scale), margin)
}

/// Whether some f with `f_min − slack ≤ f ≤ f_max + slack` satisfies `W f = w` (an LP).
pub fn feasibility(problem: &Problem, slack: f64) -> (Status, u32) {
    let n = problem.cable_count();
    let s = scale_of(problem);
    let mut rows = Rows::new();
    equilibrium_and_limits(&mut rows, problem, s, Constraint::Box, slack);
    let out = solve_conic(n, None, vec![0.0; n], rows, problem.settings());
    (out.status, out.iterations)
}

fn finish(out: ConicOutcome, n: usize, s: f64) -> Solution {
    if out.status.has_tensions() && out.x[..n].iter().all(|v| v.is_finite()) {
        Solution {
            tensions: DVector::from_iterator(n, out.x[..n].iter().map(|v| v * s)),
            status: out.status,
            iterations: out.iterations,
            reused_ns: 0,
            diagnostic_ns: 0,
            outputs: Vec::new(),
        }
    } else {
        let status = if out.status.has_tensions() {
            Status::NumericalError
        } else {
            out.status
        };
        Solution::failed(n, status, out.iterations)
    }
}
