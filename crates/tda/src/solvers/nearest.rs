//! The nearest point of a polytope, `min ½‖x − x₀‖² s.t. G x ≤ h`, exactly: the dual
//! active-set method of Goldfarb & Idnani ("A numerically stable dual method for solving
//! strictly convex quadratic programs", *Mathematical Programming* 27, 1983) with the identity
//! Hessian. It starts at the unconstrained minimizer x₀ and keeps the multipliers of an active
//! set of independent rows non-negative while it adds the most violated row: a full step makes
//! that row active; a partial step first releases the active row whose multiplier reaches zero.
//! Every iterate is the minimizer on its active set, so the method ends after finitely many
//! steps at the unique minimizer, with the KKT certificate `x − x₀ + Gᵀu = 0, u ≥ 0, u ⊥ (h −
//! G x)`; a violated row in the span of active rows whose multipliers can all grow proves the
//! limits infeasible.
//!
//! For the 2-norm with limits, `‖a + N λ‖₂²` with an orthonormal N is `‖λ + Nᵀa‖² + const`, so
//! the p = 2 problem with tension limits is this one in λ for any redundancy (the exact path
//! beside the redundancy-2 polygon search and Clarabel).

use crate::settings::Settings;

/// How a nearest-point solve ended.
#[derive(Debug, Clone, PartialEq)]
pub enum NearestOutcome {
    /// The minimizer and the steps taken (full and partial).
    Solved {
        /// The nearest point.
        x: Vec<f64>,
        /// Its multipliers, one per row of G (zero off the active set).
        multipliers: Vec<f64>,
        /// Steps taken.
        steps: u32,
    },
    /// The rows admit no point (a violated row the active rows cannot make room for).
    Infeasible {
        /// Steps taken.
        steps: u32,
    },
    /// The step limit was reached, or rounding made a step inconsistent.
    Failed,
}

/// Minimizes `½‖x − x₀‖²` subject to `G x ≤ h` (`g` row-major m × r, `h` of length m). Rows
/// violated by at most the simplex's feasibility tolerance (relative to max |h|, at least 1)
/// count as met.
pub fn nearest_point(x0: &[f64], g: &[f64], h: &[f64], settings: &Settings) -> NearestOutcome {
    let r = x0.len();
    let m = h.len();
    if r == 0 || g.len() != m * r {
        return NearestOutcome::Failed;
    }
    let scale = h.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    let feasibility = settings.simplex_feasibility_tolerance * scale;
    let zero = settings.simplex_pivot_tolerance;
    let row = |i: usize| &g[i * r..(i + 1) * r];
    let dot = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
    let mut x = x0.to_vec();
    let mut u = vec![0.0; m];
    // The active rows, and an orthonormal basis `q` of their span with `R` (upper triangular,
    // column k the coefficients of active row k on q): G_Aᵀ = Q R.
    let mut active: Vec<usize> = Vec::with_capacity(r);
    let mut q: Vec<Vec<f64>> = Vec::with_capacity(r);
    let mut big_r: Vec<Vec<f64>> = Vec::with_capacity(r);
    let rebuild = |active: &[usize], q: &mut Vec<Vec<f64>>, big_r: &mut Vec<Vec<f64>>| {
        q.clear();
        big_r.clear();
        for &i in active {
            let mut v = row(i).to_vec();
            let mut coef = vec![0.0; active.len()];
            for _ in 0..2 {
                for (k, e) in q.iter().enumerate() {
                    let along = dot(&v, e);
                    coef[k] += along;
                    for (a, b) in v.iter_mut().zip(e) {
                        *a -= along * b;
                    }
                }
            }
            let norm = dot(&v, &v).sqrt();
            coef[q.len()] = norm;
            for a in &mut v {
                *a /= norm;
            }
            q.push(v);
            big_r.push(coef);
        }
    };
    let limit = 50 * (m + r) as u32;
    let mut steps = 0u32;
    loop {
        // The most violated row.
        let Some((p, violation)) = (0..m)
            .filter(|i| !active.contains(i))
            .map(|i| (i, dot(row(i), &x) - h[i]))
            .filter(|&(_, s)| s > feasibility)
            .max_by(|a, b| a.1.total_cmp(&b.1))
        else {
            return NearestOutcome::Solved {
                x,
                multipliers: u,
                steps,
            };
        };
        let mut violation = violation;
        loop {
            steps += 1;
            if steps > limit {
                return NearestOutcome::Failed;
            }
            let gp = row(p);
            // z: g_p's part off the active span; dual direction `dual` = R⁻¹ Qᵀ g_p.
            let along: Vec<f64> = q.iter().map(|e| dot(e, gp)).collect();
            let mut z = gp.to_vec();
            for (e, c) in q.iter().zip(&along) {
                for (a, b) in z.iter_mut().zip(e) {
                    *a -= c * b;
                }
            }
            let k_active = active.len();
            let mut dual = vec![0.0; k_active];
            for k in (0..k_active).rev() {
                let mut s = along[k];
                for j in k + 1..k_active {
                    s -= big_r[j][k] * dual[j];
                }
                dual[k] = s / big_r[k][k];
            }
            // The longest step keeping the active multipliers non-negative.
            let mut partial: Option<(f64, usize)> = None;
            for (k, &d) in dual.iter().enumerate() {
                if d > zero {
                    let t = u[active[k]] / d;
                    if partial.is_none_or(|(best, _)| t < best) {
                        partial = Some((t, k));
                    }
                }
            }
            let zz = dot(&z, &z);
            let full = (zz.sqrt() > zero * dot(gp, gp).sqrt().max(1.0)).then(|| violation / zz);
            let (t, release) = match (full, partial) {
                (None, None) => return NearestOutcome::Infeasible { steps },
                (None, Some((t, k))) => (t, Some(k)),
                (Some(t2), Some((t1, k))) if t1 < t2 => (t1, Some(k)),
                (Some(t2), _) => (t2, None),
            };
            if !t.is_finite() || t < 0.0 {
                return NearestOutcome::Failed;
            }
            for (a, b) in x.iter_mut().zip(&z) {
                *a -= t * b;
            }
            for (k, d) in dual.iter().enumerate() {
                u[active[k]] = (u[active[k]] - t * d).max(0.0);
            }
            u[p] += t;
            match release {
                None => {
                    active.push(p);
                    rebuild(&active, &mut q, &mut big_r);
                    break;
                }
                Some(k) => {
                    u[active[k]] = 0.0;
                    active.remove(k);
                    rebuild(&active, &mut q, &mut big_r);
                    // Still violated (a partial step stops short of the row), unless by
                    // rounding: then the next full step is of length 0.
                    violation = (dot(row(p), &x) - h[p]).max(0.0);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square |x|, |y| ≤ 1: the nearest point to (3, 0.5) is (1, 0.5) with multiplier 2 on
    /// x ≤ 1; to (3, 3) the corner with multipliers 2 and 2; an interior point is itself;
    /// x ≤ −1 with x ≥ 1 is infeasible. Exact arithmetic on small integers.
    #[test]
    fn a_square_s_nearest_points_and_an_empty_set() {
        let s = Settings::default();
        let g = [1.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0];
        let h = [1.0; 4];
        let NearestOutcome::Solved { x, multipliers, .. } = nearest_point(&[3.0, 0.5], &g, &h, &s)
        else {
            panic!()
        };
        assert_eq!((x, multipliers), (vec![1.0, 0.5], vec![2.0, 0.0, 0.0, 0.0]));
        let NearestOutcome::Solved { x, multipliers, .. } = nearest_point(&[3.0, 3.0], &g, &h, &s)
        else {
            panic!()
        };
        assert_eq!((x, multipliers), (vec![1.0, 1.0], vec![2.0, 0.0, 2.0, 0.0]));
        let NearestOutcome::Solved { x, .. } = nearest_point(&[0.2, -0.3], &g, &h, &s) else {
            panic!()
        };
        assert_eq!(x, vec![0.2, -0.3]);
        let empty = nearest_point(&[0.0, 0.0], &[1.0, 0.0, -1.0, 0.0], &[-1.0, -1.0], &s);
        assert!(
            matches!(empty, NearestOutcome::Infeasible { .. }),
            "{empty:?}"
        );
    }
}
