//! An exact dense simplex for small LPs `min cᵀx s.t. A x ≤ b` with free x.
//!
//! Used where the number of variables is tiny (λ ∈ R^r plus a bound t), so a tableau is
//! cheaper than an interior-point solver and the answer is a vertex, exact to rounding. The
//! primal is solved through its standard-form dual `min bᵀu s.t. Aᵀu = −c, u ≥ 0`, two-phase
//! with Dantzig's rule, then Bland's rule (no cycling); the primal x is read off the dual's
//! simplex multipliers.

use crate::settings::Settings;

/// Outcome of [`minimize`].
#[derive(Debug, Clone, PartialEq)]
pub enum LpOutcome {
    /// An optimal vertex and the number of pivots.
    Optimal {
        /// The minimizer.
        x: Vec<f64>,
        /// Simplex pivots used.
        pivots: u32,
    },
    /// `A x ≤ b` has no solution (or, for an objective unbounded below, no finite optimum).
    Infeasible {
        /// Simplex pivots used.
        pivots: u32,
    },
    /// The pivot limit was reached.
    IterationLimit,
    /// Rounding made the answer inconsistent.
    Numerical,
}

/// How [`minimize_in`] ended; the minimizer is in its `x` argument when `Optimal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LpStatus {
    /// `x` holds an optimal vertex.
    Optimal {
        /// Simplex pivots used.
        pivots: u32,
    },
    /// See [`LpOutcome::Infeasible`].
    Infeasible {
        /// Simplex pivots used.
        pivots: u32,
    },
    /// The pivot limit was reached.
    IterationLimit,
    /// Rounding made the answer inconsistent.
    Numerical,
}

/// Length of the `work` buffer [`minimize_in`] needs for `m` constraints in `d` variables.
pub const fn work_len(m: usize, d: usize) -> usize {
    // Tableau d × (m + d + 1), cost row, scaled b, row flips.
    d * (m + d + 1) + (m + d + 1) + m + d
}

/// Minimizes `cᵀx` subject to `A x ≤ b`; `a` is row-major `m × d`.
pub(crate) fn minimize(c: &[f64], a: &[f64], b: &[f64], settings: &Settings) -> LpOutcome {
    let (m, d) = (b.len(), c.len());
    let mut work = vec![0.0; work_len(m, d)];
    let mut basis = vec![0usize; d];
    let mut x = vec![0.0; d];
    match minimize_in(c, a, b, &mut work, &mut basis, &mut x, settings) {
        LpStatus::Optimal { pivots } => LpOutcome::Optimal { x, pivots },
        LpStatus::Infeasible { pivots } => LpOutcome::Infeasible { pivots },
        LpStatus::IterationLimit => LpOutcome::IterationLimit,
        LpStatus::Numerical => LpOutcome::Numerical,
    }
}

/// [`minimize`] in caller-provided storage (no allocation): `work` has at least
/// [`work_len`]`(m, d)` entries, `basis` and `x` have `d`; the minimizer is written to `x`.
/// Pivots and feasibility use [`Settings::simplex_pivot_tolerance`] and
/// [`Settings::simplex_feasibility_tolerance`].
pub(crate) fn minimize_in(
    c: &[f64],
    a: &[f64],
    b: &[f64],
    work: &mut [f64],
    basis: &mut [usize],
    x: &mut [f64],
    settings: &Settings,
) -> LpStatus {
    let pivot_eps = settings.simplex_pivot_tolerance;
    let feasibility = settings.simplex_feasibility_tolerance;
    let d = c.len();
    let m = b.len();
    debug_assert_eq!(a.len(), m * d);
    let scale = b.iter().fold(0.0f64, |acc, v| acc.max(v.abs())).max(1e-300);
    // Tableau: d rows × (m + d + 1) columns (u, artificials, rhs); cost row separate.
    let cols = m + d + 1;
    let rhs = m + d;
    let work = &mut work[..work_len(m, d)];
    work.fill(0.0);
    let (t, rest) = work.split_at_mut(d * cols);
    let (z, rest) = rest.split_at_mut(cols);
    let (cost_b, flip) = rest.split_at_mut(m);
    let basis = &mut basis[..d];
    for k in 0..d {
        let q = -c[k];
        flip[k] = if q < 0.0 { -1.0 } else { 1.0 };
        for i in 0..m {
            t[k * cols + i] = flip[k] * a[i * d + k];
        }
        t[k * cols + m + k] = 1.0;
        t[k * cols + rhs] = flip[k] * q;
        basis[k] = m + k;
    }
    for (cb, v) in cost_b.iter_mut().zip(b) {
        *cb = v / scale;
    }
    let max_pivots = 50 * (m + d) as u32;
    let mut pivots = 0u32;

    // Phase 1: minimize the sum of artificials.
    for k in 0..d {
        for j in 0..m {
            z[j] -= t[k * cols + j];
        }
        z[rhs] -= t[k * cols + rhs];
    }
    match run(t, z, basis, d, cols, m, &mut pivots, max_pivots, pivot_eps) {
        Run::Optimal => {}
        Run::Unbounded => return LpStatus::Numerical,
        Run::Limit => return LpStatus::IterationLimit,
    }
    let c_scale = c.iter().fold(1.0f64, |acc, v| acc.max(v.abs()));
    if -z[rhs] > feasibility * c_scale {
        // The dual is infeasible: the primal is infeasible or unbounded below.
        return LpStatus::Infeasible { pivots };
    }
    // Drive zero-level artificials out of the basis where possible.
    for k in 0..d {
        if basis[k] >= m {
            if let Some(j) = (0..m).find(|&j| t[k * cols + j].abs() > pivot_eps) {
                pivot(t, z, basis, d, cols, k, j);
                pivots += 1;
            }
        }
    }
    // Phase 2: minimize bᵀu (scaled).
    z.fill(0.0);
    z[..m].copy_from_slice(cost_b);
    for k in 0..d {
        let cb = if basis[k] < m { cost_b[basis[k]] } else { 0.0 };
        if cb != 0.0 {
            for j in 0..cols {
                z[j] -= cb * t[k * cols + j];
            }
        }
    }
    match run(t, z, basis, d, cols, m, &mut pivots, max_pivots, pivot_eps) {
        Run::Optimal => {}
        Run::Unbounded => return LpStatus::Infeasible { pivots },
        Run::Limit => return LpStatus::IterationLimit,
    }
    // Simplex multipliers π = c_Bᵀ B⁻¹ live in the artificial columns; x = π, un-flipped.
    for k in 0..d {
        let mut pi = 0.0;
        for row in 0..d {
            if basis[row] < m {
                pi += cost_b[basis[row]] * t[row * cols + m + k];
            }
        }
        x[k] = pi * flip[k] * scale;
    }
    for i in 0..m {
        let lhs: f64 = (0..d).map(|k| a[i * d + k] * x[k]).sum();
        if lhs > b[i] + feasibility * scale.max(1.0) {
            return LpStatus::Numerical;
        }
    }
    LpStatus::Optimal { pivots }
}

enum Run {
    Optimal,
    Unbounded,
    Limit,
}

fn run(
    t: &mut [f64],
    z: &mut [f64],
    basis: &mut [usize],
    d: usize,
    cols: usize,
    m: usize,
    pivots: &mut u32,
    max_pivots: u32,
    pivot_eps: f64,
) -> Run {
    let rhs = cols - 1;
    // Dantzig's rule (most negative reduced cost) takes fewer pivots; after `m + d` pivots in
    // this phase Bland's rule (lowest improving index) takes over, which cannot cycle.
    let dantzig_until = *pivots + (m + d) as u32;
    loop {
        let entering = if *pivots < dantzig_until {
            let mut best: Option<(usize, f64)> = None;
            for (j, &zj) in z[..m].iter().enumerate() {
                if zj < -pivot_eps && best.is_none_or(|(_, bz)| zj < bz) {
                    best = Some((j, zj));
                }
            }
            best.map(|(j, _)| j)
        } else {
            (0..m).find(|&j| z[j] < -pivot_eps)
        };
        let Some(j) = entering else {
            return Run::Optimal;
        };
        let mut best: Option<(usize, f64)> = None;
        for k in 0..d {
            let akj = t[k * cols + j];
            if akj > pivot_eps {
                let ratio = t[k * cols + rhs] / akj;
                best = match best {
                    None => Some((k, ratio)),
                    Some((bk, br)) => {
                        if ratio < br - 1e-15 || (ratio <= br + 1e-15 && basis[k] < basis[bk]) {
                            Some((k, ratio))
                        } else {
                            Some((bk, br))
                        }
                    }
                };
            }
        }
        let Some((k, _)) = best else {
            return Run::Unbounded;
        };
        if *pivots >= max_pivots {
            return Run::Limit;
        }
        pivot(t, z, basis, d, cols, k, j);
        *pivots += 1;
    }
}

fn pivot(
    t: &mut [f64],
    z: &mut [f64],
    basis: &mut [usize],
    d: usize,
    cols: usize,
    k: usize,
    j: usize,
) {
    let t = &mut t[..d * cols];
    let (before, rest) = t.split_at_mut(k * cols);
    let (row, after) = rest.split_at_mut(cols);
    let p = row[j];
    for v in row.iter_mut() {
        *v /= p;
    }
    let eliminate = |other: &mut [f64]| {
        let f = other[j];
        if f != 0.0 {
            for (x, &r) in other.iter_mut().zip(row.iter()) {
                *x -= f * r;
            }
        }
    };
    before.chunks_exact_mut(cols).for_each(eliminate);
    after.chunks_exact_mut(cols).for_each(eliminate);
    eliminate(&mut z[..cols]);
    basis[k] = j;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(c: &[f64], a: &[f64], b: &[f64], expected: Option<&[f64]>) {
        match (minimize(c, a, b, &Settings::default()), expected) {
            (LpOutcome::Optimal { x, .. }, Some(e)) => {
                // The lengths first: a zip alone would pass a too-short answer.
                assert_eq!(x.len(), e.len(), "x = {x:?}, expected {e:?}");
                for (xi, ei) in x.iter().zip(e) {
                    assert!((xi - ei).abs() < 1e-9, "x = {x:?}, expected {e:?}");
                }
            }
            (LpOutcome::Infeasible { .. }, None) => {}
            (other, e) => panic!("got {other:?}, expected {e:?}"),
        }
    }

    #[test]
    fn small_lps_have_their_textbook_answers() {
        // min -x - y s.t. x + 2y ≤ 4, 3x + y ≤ 6, x ≥ 0, y ≥ 0  →  (1.6, 1.2).
        check(
            &[-1.0, -1.0],
            &[1.0, 2.0, 3.0, 1.0, -1.0, 0.0, 0.0, -1.0],
            &[4.0, 6.0, 0.0, 0.0],
            Some(&[1.6, 1.2]),
        );
        // min t s.t. |x - 3| ≤ t, |x + 1| ≤ t  →  x = 1, t = 2.
        check(
            &[0.0, 1.0],
            &[1.0, -1.0, -1.0, -1.0, 1.0, -1.0, -1.0, -1.0],
            &[3.0, -3.0, -1.0, 1.0],
            Some(&[1.0, 2.0]),
        );
        // x ≤ 1 and x ≥ 2: infeasible.
        check(&[1.0], &[1.0, -1.0], &[1.0, -2.0], None);
        // min x with x ≥ 5 → 5 (negative c component exercises the row flip).
        check(&[1.0], &[-1.0], &[-5.0], Some(&[5.0]));
        check(&[-1.0], &[1.0], &[-5.0], Some(&[-5.0]));
    }

    #[test]
    fn matches_brute_force_vertex_enumeration() {
        // Random bounded 2-D LPs against enumerating all constraint-pair intersections.
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..200 {
            let m = 6;
            let mut a = Vec::new();
            let mut b = Vec::new();
            for _ in 0..m {
                a.push(rnd());
                a.push(rnd());
                b.push(rnd() + 0.5);
            }
            // A bounding box keeps every instance bounded.
            for (ax, ay) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
                a.push(ax);
                a.push(ay);
                b.push(10.0);
            }
            let c = [rnd(), rnd()];
            let rows = b.len();
            let mut best: Option<f64> = None;
            for i in 0..rows {
                for j in i + 1..rows {
                    let det = a[2 * i] * a[2 * j + 1] - a[2 * i + 1] * a[2 * j];
                    if det.abs() < 1e-12 {
                        continue;
                    }
                    let x = (b[i] * a[2 * j + 1] - a[2 * i + 1] * b[j]) / det;
                    let y = (a[2 * i] * b[j] - b[i] * a[2 * j]) / det;
                    if (0..rows).all(|k| a[2 * k] * x + a[2 * k + 1] * y <= b[k] + 1e-9) {
                        let v = c[0] * x + c[1] * y;
                        best = Some(best.map_or(v, |bv: f64| bv.min(v)));
                    }
                }
            }
            match (minimize(&c, &a, &b, &Settings::default()), best) {
                (LpOutcome::Optimal { x, .. }, Some(v)) => {
                    assert!((c[0] * x[0] + c[1] * x[1] - v).abs() < 1e-9);
                }
                (LpOutcome::Infeasible { .. }, None) => {}
                (got, want) => panic!("simplex {got:?} vs brute force {want:?}"),
            }
        }
    }
}
