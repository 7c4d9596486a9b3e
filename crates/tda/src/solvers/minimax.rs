//! A primal simplex for LPs in three variables, `min cᵀx s.t. a_i·x ≤ b_i`, walking from a
//! feasible point along edges of the feasible polyhedron, for the redundancy-2 (8-cable) LPs in
//! `(λ₁, λ₂, τ)`: the ∞-norm `min τ s.t. ±(a_i + N_i λ) ≤ τ` and the optimally-safe margin
//! `max s s.t. s ≤ f_i − f_min,i, α s ≤ f_max,i − f_i`, both minimizations of the largest of
//! some affine functions of λ (`pieces`), with linear limits on λ (`walls`).
//!
//! Why not the dual simplex of [`super::lp`]: that one starts from nothing (two phases with
//! artificials) and prices every column of a tableau per pivot. Here a feasible start is free (λ
//! anywhere, τ the largest piece there), so the walk needs no first phase, and a start near the
//! optimum (the 2-norm answer) leaves a few edges to walk. Each step costs one ratio test over the
//! rows and a 3 × 3 solve by cross products.
//!
//! The walk: with fewer than three rows active, move along the projection of −c on their common
//! nullspace; with three (a vertex), solve `Σ y_i a_i = −c` for the multipliers: all ≥ 0 is
//! optimal (KKT), otherwise leave the row of the lowest index with a negative multiplier along
//! the edge of the other two. The row entering is the first hit, ties to the lowest index (Bland's
//! rule, so degenerate vertices, as at symmetric poses, cannot cycle). The answer is returned only
//! with its certificate checked: every row satisfied and nonnegative multipliers of the active
//! rows reproducing −c; anything else is [`Walk::Stalled`], and the caller falls back to
//! [`super::lp`].

/// How a walk ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Walk {
    /// An optimal point with its certificate checked, and the edges walked.
    Optimal {
        /// The minimizer.
        x: [f64; 3],
        /// Steps taken (one per row entering the active set).
        steps: u32,
    },
    /// The objective decreases without bound along a feasible ray.
    Unbounded,
    /// No certified answer (step limit, or rounding broke the certificate).
    Stalled,
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Relative size below which a dot product of unit-scale vectors is zero.
const EPS: f64 = 1e-12;

/// Minimizes `cᵀx` subject to `rows[i]·x ≤ rhs[i]` from `start`, which must satisfy every row
/// within `feasibility` (absolute, in the rows' right-hand-side unit). Every row must have unit
/// norm (the ratio test's threshold for a row parallel to the direction assumes it).
pub(crate) fn minimize_from(
    c: &[f64; 3],
    rows: &[[f64; 3]],
    rhs: &[f64],
    start: [f64; 3],
    feasibility: f64,
) -> Walk {
    let m = rows.len();
    debug_assert_eq!(rhs.len(), m);
    let mut x = start;
    let mut active: [usize; 3] = [usize::MAX; 3];
    let mut count = 0usize;
    let max_steps = 20 + 10 * m as u32;
    let mut steps = 0u32;
    let c_norm = norm(c).max(f64::MIN_POSITIVE);
    loop {
        // The direction: descent within the active rows' nullspace, or away from a dropped row.
        let d = match count {
            0 => [-c[0], -c[1], -c[2]],
            1 => {
                let a = &rows[active[0]];
                let s = dot(a, c) / dot(a, a);
                let d = [s * a[0] - c[0], s * a[1] - c[1], s * a[2] - c[2]];
                if norm(&d) <= EPS * c_norm {
                    // c = −y a with y = −s: optimal iff y ≥ 0.
                    return certify(c, rows, rhs, x, &active[..1], &[-s], steps, feasibility);
                }
                d
            }
            2 => {
                let (a1, a2) = (&rows[active[0]], &rows[active[1]]);
                let mut d = cross(a1, a2);
                let cd = dot(c, &d);
                if cd.abs() <= EPS * c_norm * norm(&d) {
                    // c lies in the span of the two rows: optimal if their multipliers are
                    // nonnegative, else leave the one that is negative.
                    match two_multipliers(c, a1, a2) {
                        Some([y1, y2]) if y1 >= -EPS && y2 >= -EPS => {
                            return certify(
                                c,
                                rows,
                                rhs,
                                x,
                                &active[..2],
                                &[y1, y2],
                                steps,
                                feasibility,
                            )
                        }
                        Some([y1, _]) => {
                            if y1 < -EPS {
                                active[0] = active[1];
                            }
                            count = 1;
                            continue;
                        }
                        None => return Walk::Stalled,
                    }
                }
                if cd > 0.0 {
                    d = [-d[0], -d[1], -d[2]];
                }
                d
            }
            _ => {
                let [i, j, k] = active;
                let (a1, a2, a3) = (&rows[i], &rows[j], &rows[k]);
                let det = dot(a1, &cross(a2, a3));
                if det.abs() <= EPS {
                    return Walk::Stalled;
                }
                // Σ y_i a_i = −c by Cramer's rule.
                let minus_c = [-c[0], -c[1], -c[2]];
                let y = [
                    dot(&minus_c, &cross(a2, a3)) / det,
                    dot(a1, &cross(&minus_c, a3)) / det,
                    dot(a1, &cross(a2, &minus_c)) / det,
                ];
                let y_scale = y.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1.0);
                // Bland: the lowest row index among negative multipliers leaves.
                let leave = (0..3)
                    .filter(|&q| y[q] < -EPS * y_scale)
                    .min_by_key(|&q| active[q]);
                let Some(q) = leave else {
                    return certify(c, rows, rhs, x, &active, &y, steps, feasibility);
                };
                let kept: [usize; 2] = match q {
                    0 => [j, k],
                    1 => [i, k],
                    _ => [i, j],
                };
                let mut d = cross(&rows[kept[0]], &rows[kept[1]]);
                if dot(&rows[active[q]], &d) > 0.0 {
                    d = [-d[0], -d[1], -d[2]];
                }
                active = [kept[0], kept[1], usize::MAX];
                count = 2;
                d
            }
        };
        // Ratio test: the first row the ray x + t d meets; ties to the lowest index.
        let d_norm = norm(&d);
        let mut entering: Option<(usize, f64)> = None;
        // Active rows have a·d = 0 (d is in their nullspace) or a·d < 0 (the row left), so the
        // threshold skips them with the rows parallel to d.
        let threshold = EPS * d_norm;
        for (i, (a, &b)) in rows.iter().zip(rhs).enumerate() {
            let ad = dot(a, &d);
            if ad <= threshold {
                continue;
            }
            let t = ((b - dot(a, &x)) / ad).max(0.0);
            let closer = match entering {
                None => true,
                Some((_, best)) => t < best * (1.0 - 1e-12) - f64::MIN_POSITIVE,
            };
            if closer {
                entering = Some((i, t));
            }
        }
        let Some((i, t)) = entering else {
            return Walk::Unbounded;
        };
        steps += 1;
        if steps > max_steps {
            return Walk::Stalled;
        }
        for (xk, dk) in x.iter_mut().zip(d) {
            *xk += t * dk;
        }
        active[count] = i;
        count += 1;
        if count == 3 {
            // The vertex from its three rows, so rounding does not accumulate along the walk.
            if let Some(v) = vertex(rows, rhs, &active) {
                x = v;
            }
        }
    }
}

/// The point where three rows are tight, by Cramer's rule; `None` when they are dependent.
fn vertex(rows: &[[f64; 3]], rhs: &[f64], active: &[usize; 3]) -> Option<[f64; 3]> {
    let (a1, a2, a3) = (&rows[active[0]], &rows[active[1]], &rows[active[2]]);
    let (c23, c31, c12) = (cross(a2, a3), cross(a3, a1), cross(a1, a2));
    let det = dot(a1, &c23);
    if det.abs() <= EPS {
        return None;
    }
    let (b1, b2, b3) = (rhs[active[0]], rhs[active[1]], rhs[active[2]]);
    Some(std::array::from_fn(|k| {
        (b1 * c23[k] + b2 * c31[k] + b3 * c12[k]) / det
    }))
}

/// `y` with `y₁ a₁ + y₂ a₂ = −c` in the least-squares sense (exact when c is in their span).
fn two_multipliers(c: &[f64; 3], a1: &[f64; 3], a2: &[f64; 3]) -> Option<[f64; 2]> {
    let (g11, g12, g22) = (dot(a1, a1), dot(a1, a2), dot(a2, a2));
    let det = g11 * g22 - g12 * g12;
    if det <= EPS * g11 * g22 {
        return None;
    }
    let (r1, r2) = (-dot(a1, c), -dot(a2, c));
    Some([(r1 * g22 - r2 * g12) / det, (g11 * r2 - g12 * r1) / det])
}

/// Checks the optimality certificate at `x`: primal feasibility within `feasibility`, and the
/// multipliers `y` of the `active` rows (as the walk solved for them) nonnegative with
/// `c + Σ y_i a_i = 0` (within rounding), recomputed here from the rows.
#[allow(clippy::too_many_arguments)]
fn certify(
    c: &[f64; 3],
    rows: &[[f64; 3]],
    rhs: &[f64],
    x: [f64; 3],
    active: &[usize],
    y: &[f64],
    steps: u32,
    feasibility: f64,
) -> Walk {
    if rows
        .iter()
        .zip(rhs)
        .any(|(a, &b)| dot(a, &x) > b + feasibility)
    {
        return Walk::Stalled;
    }
    let y_scale = y.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    if y.iter().any(|&v| v < -1e-9 * y_scale) {
        return Walk::Stalled;
    }
    // Stationarity: c + Σ y_i a_i = 0.
    let mut residual = *c;
    for (&q, &yq) in active.iter().zip(y) {
        for (r, a) in residual.iter_mut().zip(&rows[q]) {
            *r += yq * a;
        }
    }
    let a_scale = active
        .iter()
        .fold(norm(c), |s, &q| s.max(norm(&rows[q]) * y_scale));
    if norm(&residual) > 1e-9 * a_scale {
        return Walk::Stalled;
    }
    Walk::Optimal { x, steps }
}

/// `min_λ max_j (g_j·λ + h_j)` subject to `walls` `c_k·λ ≤ e_k`, as the walk in `(λ, τ)`:
/// `(λ, τ, steps)`, or `Err(walk)` when the walk did not certify an answer. `start` must
/// satisfy the walls within `feasibility`. `rows` and `rhs` are storage for the LP, at least
/// as long as the pieces and walls together. Rows are scaled to unit norm; a wall with a zero
/// normal is a constant, satisfied at the start, and left out.
pub(crate) fn minimize_max_of_affine(
    pieces: impl IntoIterator<Item = ([f64; 2], f64)>,
    walls: impl IntoIterator<Item = ([f64; 2], f64)>,
    start: [f64; 2],
    feasibility: f64,
    rows: &mut [[f64; 3]],
    rhs: &mut [f64],
) -> Result<([f64; 2], f64, u32), Walk> {
    let mut m = 0;
    let mut tau = f64::NEG_INFINITY;
    for (g, h) in pieces {
        let scale = 1.0 / (g[0] * g[0] + g[1] * g[1] + 1.0).sqrt();
        rows[m] = [g[0] * scale, g[1] * scale, -scale];
        rhs[m] = -h * scale;
        tau = tau.max(g[0] * start[0] + g[1] * start[1] + h);
        m += 1;
    }
    for (g, e) in walls {
        let length = (g[0] * g[0] + g[1] * g[1]).sqrt();
        if length == 0.0 {
            continue;
        }
        rows[m] = [g[0] / length, g[1] / length, 0.0];
        rhs[m] = e / length;
        m += 1;
    }
    match minimize_from(
        &[0.0, 0.0, 1.0],
        &rows[..m],
        &rhs[..m],
        [start[0], start[1], tau],
        feasibility,
    ) {
        Walk::Optimal { x, steps } => Ok(([x[0], x[1]], x[2], steps)),
        other => Err(other),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rng(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// The minimum of the largest of affine functions over a polygon, by brute force: every
    /// point where three of the planes `τ = g·λ + h` and walls `c·λ = e` meet, kept if feasible.
    fn brute_force(pieces: &[([f64; 2], f64)], walls: &[([f64; 2], f64)]) -> Option<f64> {
        let mut rows: Vec<[f64; 3]> = pieces.iter().map(|(g, _)| [g[0], g[1], -1.0]).collect();
        let mut rhs: Vec<f64> = pieces.iter().map(|(_, h)| -h).collect();
        rows.extend(walls.iter().map(|(g, _)| [g[0], g[1], 0.0]));
        rhs.extend(walls.iter().map(|(_, e)| *e));
        let m = rows.len();
        let mut best: Option<f64> = None;
        for i in 0..m {
            for j in i + 1..m {
                for k in j + 1..m {
                    let Some(x) = vertex(&rows, &rhs, &[i, j, k]) else {
                        continue;
                    };
                    if (0..m).all(|q| dot(&rows[q], &x) <= rhs[q] + 1e-9) {
                        best = Some(best.map_or(x[2], |b: f64| b.min(x[2])));
                    }
                }
            }
        }
        best
    }

    #[test]
    fn random_minimax_problems_match_brute_force() {
        // 300 random problems: 6 to 16 pieces (sometimes ± pairs, as the ∞-norm), 0 to 6
        // walls around a feasible point, in a box. Tolerance: the optimum value to 1e-9 of its scale.
        let mut seed = 11u64;
        let (mut rows, mut rhs) = ([[0.0; 3]; 64], [0.0; 64]);
        let mut checked = 0;
        for case in 0..300 {
            let n_pieces = 6 + (case % 11);
            let mut pieces = Vec::new();
            for q in 0..n_pieces {
                let g = [rng(&mut seed), rng(&mut seed)];
                let h = 10.0 * rng(&mut seed);
                pieces.push((g, h));
                if case % 2 == 0 && q % 2 == 0 {
                    pieces.push(([-g[0], -g[1]], -h));
                }
            }
            // Walls through points near (1, 1): the start (1, 1) is feasible. Every case is
            // bounded by the box |λ_k| ≤ 20 (brute force cannot see a ray); half the cases use
            // a box of 1e4 instead, where an unbounded problem of the walls alone ends on the box.
            let side = if case % 4 < 2 { 20.0 } else { 1e4 };
            let mut walls = vec![
                ([1.0, 0.0], side),
                ([-1.0, 0.0], side),
                ([0.0, 1.0], side),
                ([0.0, -1.0], side),
            ];
            for _ in 0..(case % 7) {
                let g = [rng(&mut seed), rng(&mut seed)];
                let e = g[0] + g[1] + rng(&mut seed).abs();
                walls.push((g, e));
            }
            let want = brute_force(&pieces, &walls);
            match (
                minimize_max_of_affine(
                    pieces.iter().copied(),
                    walls.iter().copied(),
                    [1.0, 1.0],
                    1e-9,
                    &mut rows,
                    &mut rhs,
                ),
                want,
            ) {
                (Ok((_, tau, _)), Some(v)) => {
                    assert!(
                        (tau - v).abs() <= 1e-9 * v.abs().max(1.0),
                        "case {case}: walk {tau}, brute force {v}"
                    );
                    checked += 1;
                }
                (got, want) => panic!("case {case}: walk {got:?}, brute force {want:?}"),
            }
        }
        assert!(checked > 250, "{checked}");
    }

    #[test]
    fn a_degenerate_vertex_does_not_cycle() {
        // Eight pieces through the origin at τ = 0 (the ∞-norm of a symmetric pose): every
        // vertex is the same point, and the walk must still stop there.
        let mut pieces = Vec::new();
        for k in 0..4 {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            pieces.push(([a.cos(), a.sin()], 0.0));
            pieces.push(([-a.cos(), -a.sin()], 0.0));
        }
        let (lambda, tau, _) = minimize_max_of_affine(
            pieces,
            [],
            [0.3, -0.2],
            1e-12,
            &mut [[0.0; 3]; 8],
            &mut [0.0; 8],
        )
        .unwrap();
        assert!(tau.abs() < 1e-12 && lambda[0].abs() < 1e-12 && lambda[1].abs() < 1e-12);
    }

    #[test]
    fn an_unbounded_problem_is_reported() {
        // Pieces all rising in λ₀: the largest falls forever as λ₀ → −∞.
        let pieces = [([1.0, 0.0], 0.0), ([2.0, 0.0], 1.0), ([1.0, 0.0], -1.0)];
        let got = minimize_max_of_affine(
            pieces,
            [],
            [0.0, 0.0],
            1e-9,
            &mut [[0.0; 3]; 3],
            &mut [0.0; 3],
        );
        assert_eq!(got, Err(Walk::Unbounded));
    }
}
