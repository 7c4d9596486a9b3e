//! Cadzow's minimum-effort algorithm (Cadzow 1971): `min ‖x‖_∞ s.t. A x = b` in finitely
//! many steps, for any number of columns.
//!
//! It works on the dual: `‖x*‖_∞ = 1 / min { ‖Aᵀy‖₁ : bᵀy = 1 }`. The dual objective is convex
//! and piecewise linear; the algorithm first walks to a vertex (m − 1 components of Aᵀy at
//! zero), then moves vertex to vertex along descending edges with exact line searches, like a
//! simplex. At the optimum, the subgradient multipliers give the primal: the components with
//! `(Aᵀy)_i ≠ 0` sit at `±‖x*‖_∞`, the others inside.

use nalgebra::{DMatrix, DVector};

/// Result of [`minimum_effort`].
#[derive(Debug, Clone, PartialEq)]
pub enum CadzowOutcome {
    /// The minimum-∞-norm solution and the number of descent steps.
    Optimal {
        /// The minimizer x.
        x: DVector<f64>,
        /// Descent steps taken.
        steps: u32,
    },
    /// The step limit was reached (degenerate cycling).
    StepLimit,
    /// A must have full row rank.
    RankDeficient,
}

/// Minimizes ‖x‖_∞ subject to `A x = b`, A of size m × n with full row rank m ≤ n. A projected
/// descent direction shorter than `zero` times the gradient counts as zero
/// ([`crate::Settings::cadzow_zero_tolerance`]).
pub(crate) fn minimum_effort(a: &DMatrix<f64>, b: &DVector<f64>, zero: f64) -> CadzowOutcome {
    let (m, n) = a.shape();
    let b_norm2 = b.norm_squared();
    if b_norm2 == 0.0 {
        return CadzowOutcome::Optimal {
            x: DVector::zeros(n),
            steps: 0,
        };
    }
    let mut y = b / b_norm2;
    let mut s = a.tr_mul(&y);
    let mut zero_set: Vec<usize> = Vec::with_capacity(m);
    let max_steps = (20 * n + 50) as u32;
    let mut steps = 0u32;
    loop {
        if steps > max_steps {
            return CadzowOutcome::StepLimit;
        }
        // Constraint matrix of the current face: bᵀ d = 0 and c_kᵀ d = 0 for k in Z.
        let face = face_matrix(a, b, &zero_set);
        let direction = if zero_set.len() + 1 < m {
            // Not yet at a vertex: steepest descent projected on the face.
            let g = smooth_gradient(a, &s, &zero_set);
            let mut d = -project_out(&face, &g);
            if d.norm() <= zero * (1.0 + g.norm()) {
                // Flat on this face: any direction in it reaches a breakpoint without ascent.
                match (0..m).find_map(|k| {
                    let e = project_out(&face, &DVector::from_fn(m, |i, _| f64::from(i == k)));
                    (e.norm() > 1e-8).then_some(e)
                }) {
                    Some(e) => d = e,
                    None => return CadzowOutcome::RankDeficient,
                }
            }
            Some(d)
        } else {
            // At a vertex: test each edge leaving one zero component.
            let Some(inverse) = face.clone().try_inverse() else {
                return CadzowOutcome::RankDeficient;
            };
            let mut best: Option<(usize, f64, DVector<f64>)> = None;
            for (pos, _) in zero_set.iter().enumerate() {
                let edge = inverse.column(pos + 1).into_owned();
                let sigma = edge_slope(a, &s, &zero_set, &edge);
                if sigma.abs() > 1.0 + 1e-12
                    && best
                        .as_ref()
                        .is_none_or(|(_, bs, _)| sigma.abs() > bs.abs())
                {
                    best = Some((pos, sigma, edge));
                }
            }
            match best {
                None => {
                    return CadzowOutcome::Optimal {
                        x: recover_primal(a, b, &s, &zero_set, &inverse),
                        steps,
                    }
                }
                Some((pos, sigma, edge)) => {
                    zero_set.remove(pos);
                    // Descend: the slope along ±edge is 1 ∓ σ.
                    Some(if sigma > 0.0 { -edge } else { edge })
                }
            }
        };
        let Some(d) = direction else { continue };
        let delta = a.tr_mul(&d);
        match line_search(&s, &delta, &zero_set) {
            Some((t, hit)) => {
                y += &d * t;
                s = a.tr_mul(&y);
                for &k in &zero_set {
                    s[k] = 0.0;
                }
                s[hit] = 0.0;
                zero_set.push(hit);
            }
            None => return CadzowOutcome::RankDeficient,
        }
        steps += 1;
    }
}

/// Rows: bᵀ then c_kᵀ for k in Z (an (|Z|+1) × m matrix).
fn face_matrix(a: &DMatrix<f64>, b: &DVector<f64>, zero_set: &[usize]) -> DMatrix<f64> {
    let m = a.nrows();
    let mut f = DMatrix::zeros(zero_set.len() + 1, m);
    f.row_mut(0).copy_from(&b.transpose());
    for (r, &k) in zero_set.iter().enumerate() {
        f.row_mut(r + 1).copy_from(&a.column(k).transpose());
    }
    f
}

/// Gradient of Σ_{i∉Z} |c_iᵀ y| (smooth away from the zero set).
fn smooth_gradient(a: &DMatrix<f64>, s: &DVector<f64>, zero_set: &[usize]) -> DVector<f64> {
    let mut g = DVector::zeros(a.nrows());
    for i in 0..a.ncols() {
        if !zero_set.contains(&i) && s[i] != 0.0 {
            g += a.column(i) * s[i].signum();
        }
    }
    g
}

/// Removes from v its component in the row space of `face`.
fn project_out(face: &DMatrix<f64>, v: &DVector<f64>) -> DVector<f64> {
    let gram = face * face.transpose();
    match gram.cholesky() {
        Some(ch) => v - face.transpose() * ch.solve(&(face * v)),
        None => DVector::zeros(v.len()),
    }
}

/// σ = Σ_{i∉Z} sign(s_i) c_iᵀ d: the slope of the smooth part along an edge.
fn edge_slope(a: &DMatrix<f64>, s: &DVector<f64>, zero_set: &[usize], d: &DVector<f64>) -> f64 {
    (0..a.ncols())
        .filter(|i| !zero_set.contains(i))
        .map(|i| s[i].signum() * a.column(i).dot(d))
        .sum()
}

/// Exact minimization of t ↦ Σ_i |s_i + t δ_i| for t > 0 (indices in Z stay at zero, except the
/// one just released, which has s = 0 and δ ≠ 0). Returns the step and the component that
/// becomes zero there.
fn line_search(s: &DVector<f64>, delta: &DVector<f64>, zero_set: &[usize]) -> Option<(f64, usize)> {
    let mut slope = 0.0;
    let mut breaks: Vec<(f64, usize)> = Vec::new();
    for i in 0..s.len() {
        if zero_set.contains(&i) {
            continue;
        }
        if s[i] == 0.0 {
            slope += delta[i].abs();
        } else {
            slope += s[i].signum() * delta[i];
            if delta[i] != 0.0 {
                let t = -s[i] / delta[i];
                if t > 0.0 {
                    breaks.push((t, i));
                }
            }
        }
    }
    breaks.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
    for &(t, i) in &breaks {
        slope += 2.0 * delta[i].abs();
        if slope >= -1e-14 {
            return Some((t, i));
        }
    }
    None
}

/// x = θ / ‖Aᵀy‖₁ with θ_i = sign(s_i) off the zero set and θ_k = −σ_k on it.
fn recover_primal(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    s: &DVector<f64>,
    zero_set: &[usize],
    inverse: &DMatrix<f64>,
) -> DVector<f64> {
    let n = a.ncols();
    let g: f64 = s.iter().map(|v| v.abs()).sum();
    let mut theta = DVector::from_fn(n, |i, _| {
        if zero_set.contains(&i) {
            0.0
        } else {
            s[i].signum()
        }
    });
    for (pos, &k) in zero_set.iter().enumerate() {
        let edge = inverse.column(pos + 1).into_owned();
        theta[k] = -edge_slope(a, s, zero_set, &edge);
    }
    let mut x = theta / g;
    // Rounding in the dual walk leaves A x off b by up to 1e-8 of ‖b‖ (1e-4 N on tensions of
    // 2,500 N). The optimum's structure is known here: the components off the zero set at
    // ±t, those on it free, and A x = b is m equations in those |Z| + 1 = m unknowns (t and
    // x_Z). One least-squares correction of all of them, the level t included, puts x back on
    // A x = b (correcting x_Z alone leaves the part of the residual along the saturated
    // components' column).
    let r = b - a * &x;
    let saturated: Vec<usize> = (0..n).filter(|i| !zero_set.contains(i)).collect();
    let mut columns = DMatrix::zeros(a.nrows(), zero_set.len() + 1);
    for &i in &saturated {
        columns.set_column(0, &(columns.column(0) + a.column(i) * s[i].signum()));
    }
    for (j, &k) in zero_set.iter().enumerate() {
        columns.set_column(j + 1, &a.column(k));
    }
    if let Ok(dx) = columns.svd(true, true).solve(&r, 1e-14) {
        for &i in &saturated {
            x[i] += dx[0] * s[i].signum();
        }
        for (j, &k) in zero_set.iter().enumerate() {
            x[k] += dx[j + 1];
        }
    }
    x
}
