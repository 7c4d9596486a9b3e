//! The factorization every 8-cable pose pays before any method runs, on stack arrays: the
//! Householder QR of Wᵀ (8 × 6), its rank test, the minimum-norm particular solution and an
//! orthonormal basis of ker W, for one pose ([`factorize`]) or eight side by side in vector
//! lanes ([`factorize_lanes`], the same bits).
//!
//! With `Wᵀ = Q R` (Q = H₀ H₁ … H₅, each `H_k = I − β_k v_k v_kᵀ` zeroing column k below the
//! diagonal, R upper triangular 6 × 6):
//! - `W f = w` reads `Rᵀ Q₁ᵀ f = w`, so `f_p = Q [z; 0]` with `Rᵀ z = w` (forward
//!   substitution) is the solution orthogonal to ker W, the minimum-norm one `W⁺ w`;
//! - the last two columns of Q, `Q e₆` and `Q e₇`, are an orthonormal basis of ker W.
//!
//! Only these three vectors are formed (the reflectors applied to them, last first), not the
//! whole Q: about a tenth of the work of forming Q and a matrix product, and no allocation. The
//! sign convention is LAPACK's (`v = x − α e₁` with `α = −sign(x₀) ‖x‖`, so no cancellation).
//! Any orthonormal basis of ker W is a valid one: the manifold, not its coordinates, defines
//! every method's problem (the tests hold `N Nᵀ`, not N). Where an optimum is not unique (the
//! ∞-norm's can be), which optimal point a method returns may depend on the basis.
//! Reference: Golub & Van Loan, *Matrix Computations*, 4th ed., §5.1–5.2 (Householder QR) and
//! §5.3.5 (least squares and the minimum-norm solution by QR of Aᵀ).

use crate::factorization::has_full_rank;
use crate::solvers::planar::CABLES;
use cablebench_model::{Vector6, WrenchMatrix};

/// The solution manifold `f = f_p + N λ` of an 8-cable pose on arrays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manifold8 {
    /// The minimum-norm particular solution `f_p`.
    pub particular: [f64; CABLES],
    /// Rows `N_i` of the orthonormal kernel basis (8 × 2).
    pub basis: [[f64; 2]; CABLES],
}

super::avx2_dispatch! {
    /// The QR of Wᵀ, `W` 6 × 8, and from it [`Manifold8`]; `None` when W has rank below 6 by
    /// [`has_full_rank`] with `rank_tolerance` (relative to the largest diagonal entry of R).
    ///
    /// On a CPU with AVX2 the same operations are compiled for its 4-wide registers (the 8-entry
    /// columns are two of them, and each dot's four partial sums one): without fused
    /// multiply-adds and with the order of every sum written out, the answer is the same bits as
    /// the portable build's (a test holds this), in about a quarter fewer instructions.
    pub fn factorize(
        w: &WrenchMatrix,
        wrench: &Vector6<f64>,
        rank_tolerance: f64,
    ) -> Option<Manifold8> = factorize_avx2 => factorize_in_registers;
}

/// The body of [`factorize`], inlined into each build of it.
#[inline(always)]
fn factorize_in_registers(
    w: &WrenchMatrix,
    wrench: &Vector6<f64>,
    rank_tolerance: f64,
) -> Option<Manifold8> {
    debug_assert_eq!(w.ncols(), CABLES);
    // a[k] is column k of Wᵀ (row k of W); it becomes v_k below the diagonal and R above.
    let mut a = [[0.0; CABLES]; 6];
    for (i, cable) in w.as_slice().chunks_exact(6).enumerate() {
        for k in 0..6 {
            a[k][i] = cable[k];
        }
    }
    let mut diag = [0.0; 6];
    let mut beta = [0.0; 6];
    // Each step with its row offset a constant, so every loop has fixed bounds and unrolls.
    column_step::<0>(&mut a, &mut diag, &mut beta);
    column_step::<1>(&mut a, &mut diag, &mut beta);
    column_step::<2>(&mut a, &mut diag, &mut beta);
    column_step::<3>(&mut a, &mut diag, &mut beta);
    column_step::<4>(&mut a, &mut diag, &mut beta);
    column_step::<5>(&mut a, &mut diag, &mut beta);
    if !has_full_rank(|k| diag[k], rank_tolerance) {
        return None;
    }
    // Rᵀ z = w: R's row i, column k (i < k) is a[k][i]. The sum is written out (from −0, as
    // the standard library's float sum starts) so that the lanes can repeat it exactly.
    let mut z = [0.0; CABLES];
    for k in 0..6 {
        let mut above = -0.0;
        for i in 0..k {
            above += a[k][i] * z[i];
        }
        z[k] = (wrench[k] - above) / diag[k];
    }
    let mut kernel = [[0.0; CABLES]; 2];
    kernel[0][6] = 1.0;
    kernel[1][7] = 1.0;
    // Q y = H₀ (H₁ (… H₅ y)).
    apply_step::<5>(&a, &beta, &mut z, &mut kernel);
    apply_step::<4>(&a, &beta, &mut z, &mut kernel);
    apply_step::<3>(&a, &beta, &mut z, &mut kernel);
    apply_step::<2>(&a, &beta, &mut z, &mut kernel);
    apply_step::<1>(&a, &beta, &mut z, &mut kernel);
    apply_step::<0>(&a, &beta, &mut z, &mut kernel);
    Some(Manifold8 {
        particular: z,
        basis: std::array::from_fn(|i| [kernel[0][i], kernel[1][i]]),
    })
}

/// Householder step K: the reflector zeroing column K below the diagonal, stored in `a[K]`
/// (its diagonal entry of R in `diag[K]`), applied to the columns after it.
#[inline(always)]
fn column_step<const K: usize>(
    a: &mut [[f64; CABLES]; 6],
    diag: &mut [f64; 6],
    beta: &mut [f64; 6],
) {
    let (done, rest) = a.split_at_mut(K + 1);
    let v = &mut done[K];
    let norm = dot::<K>(v, v).sqrt();
    if norm == 0.0 {
        // A zero column: the rank test fails, nothing to reflect.
        return;
    }
    let alpha = -norm.copysign(v[K]);
    diag[K] = alpha;
    v[K] -= alpha;
    // ‖v‖² = 2 ‖x‖ (‖x‖ + |x₀|) = 2 ‖x‖ |v₀| for v = x − α e₁, so β = 2 / ‖v‖².
    beta[K] = 1.0 / (norm * v[K].abs());
    for column in rest.iter_mut() {
        reflect::<K>(v, beta[K], column);
    }
}

/// Reflector K applied to the particular solution and both kernel columns.
#[inline(always)]
fn apply_step<const K: usize>(
    a: &[[f64; CABLES]; 6],
    beta: &[f64; 6],
    z: &mut [f64; CABLES],
    kernel: &mut [[f64; CABLES]; 2],
) {
    reflect::<K>(&a[K], beta[K], z);
    reflect::<K>(&a[K], beta[K], &mut kernel[0]);
    reflect::<K>(&a[K], beta[K], &mut kernel[1]);
}

/// `Σ_{i ≥ FROM} x_i y_i` in four interleaved partial sums: a left-to-right sum is a chain of
/// dependent additions, and the factorization is one chain of such dots, so its latency is the
/// pose's.
#[inline(always)]
fn dot<const FROM: usize>(x: &[f64; CABLES], y: &[f64; CABLES]) -> f64 {
    let mut part = [0.0; 4];
    for i in FROM..CABLES {
        part[i % 4] += x[i] * y[i];
    }
    (part[0] + part[1]) + (part[2] + part[3])
}

/// `y ← (I − β v vᵀ) y` on entries `FROM..` (where `v` is stored).
#[inline(always)]
fn reflect<const FROM: usize>(v: &[f64; CABLES], beta: f64, y: &mut [f64; CABLES]) {
    let s = beta * dot::<FROM>(v, y);
    for i in FROM..CABLES {
        y[i] -= s * v[i];
    }
}

/// Poses [`factorize_lanes`] factorizes side by side: one entry of each fills one AVX-512
/// register, or two AVX2 registers (two independent chains of operations, which overlap).
pub const LANES: usize = 8;

super::avx2_dispatch! {
    /// [`factorize`] of `LANES` poses at once, each lane with the operations of `factorize` in the
    /// same order (so the same bits; a test holds this): the six Householder steps of one pose are
    /// a chain of dependent dot products, and eight independent chains side by side fill the
    /// vector units that one leaves idle. Entry `l` is `factorize(ws[l], wrenches[l], ...)`.
    pub fn factorize_lanes(
        ws: [&WrenchMatrix; LANES],
        wrenches: [&Vector6<f64>; LANES],
        rank_tolerance: f64,
    ) -> [Option<Manifold8>; LANES]
        = factorize_lanes_avx2 | factorize_lanes_avx512 => factorize_lanes_in_registers;
}

/// One value per lane.
type Lanes = [f64; LANES];

/// The body of [`factorize_lanes`]: [`factorize_in_registers`] with every scalar a [`Lanes`].
#[inline(always)]
fn factorize_lanes_in_registers(
    ws: [&WrenchMatrix; LANES],
    wrenches: [&Vector6<f64>; LANES],
    rank_tolerance: f64,
) -> [Option<Manifold8>; LANES] {
    let mut a = [[[0.0; LANES]; CABLES]; 6];
    for (l, w) in ws.iter().enumerate() {
        debug_assert_eq!(w.ncols(), CABLES);
        for (i, cable) in w.as_slice().chunks_exact(6).enumerate() {
            for k in 0..6 {
                a[k][i][l] = cable[k];
            }
        }
    }
    let mut diag = [[0.0; LANES]; 6];
    let mut beta = [[0.0; LANES]; 6];
    // A lane with a zero column has rank below 6: `factorize` stops reflecting there and
    // answers `None`; here its lane goes on (on values no other lane reads) and is dropped.
    let mut zero_column = [false; LANES];
    column_step_lanes::<0>(&mut a, &mut diag, &mut beta, &mut zero_column);
    column_step_lanes::<1>(&mut a, &mut diag, &mut beta, &mut zero_column);
    column_step_lanes::<2>(&mut a, &mut diag, &mut beta, &mut zero_column);
    column_step_lanes::<3>(&mut a, &mut diag, &mut beta, &mut zero_column);
    column_step_lanes::<4>(&mut a, &mut diag, &mut beta, &mut zero_column);
    column_step_lanes::<5>(&mut a, &mut diag, &mut beta, &mut zero_column);
    let full_rank: [bool; LANES] =
        std::array::from_fn(|l| !zero_column[l] && has_full_rank(|k| diag[k][l], rank_tolerance));
    // Rᵀ z = w, every lane at once (one vector division per row instead of one per lane).
    let mut z = [[0.0; LANES]; CABLES];
    for k in 0..6 {
        let mut above = [-0.0; LANES];
        for i in 0..k {
            for l in 0..LANES {
                above[l] += a[k][i][l] * z[i][l];
            }
        }
        for l in 0..LANES {
            z[k][l] = (wrenches[l][k] - above[l]) / diag[k][l];
        }
    }
    let mut kernel = [[[0.0; LANES]; CABLES]; 2];
    kernel[0][6] = [1.0; LANES];
    kernel[1][7] = [1.0; LANES];
    apply_step_lanes::<5>(&a, &beta, &mut z, &mut kernel);
    apply_step_lanes::<4>(&a, &beta, &mut z, &mut kernel);
    apply_step_lanes::<3>(&a, &beta, &mut z, &mut kernel);
    apply_step_lanes::<2>(&a, &beta, &mut z, &mut kernel);
    apply_step_lanes::<1>(&a, &beta, &mut z, &mut kernel);
    apply_step_lanes::<0>(&a, &beta, &mut z, &mut kernel);
    std::array::from_fn(|l| {
        full_rank[l].then(|| Manifold8 {
            particular: std::array::from_fn(|i| z[i][l]),
            basis: std::array::from_fn(|i| [kernel[0][i][l], kernel[1][i][l]]),
        })
    })
}

/// [`column_step`] on every lane; a lane whose column K is zero is marked in `zero_column`.
#[inline(always)]
fn column_step_lanes<const K: usize>(
    a: &mut [[Lanes; CABLES]; 6],
    diag: &mut [Lanes; 6],
    beta: &mut [Lanes; 6],
    zero_column: &mut [bool; LANES],
) {
    let (done, rest) = a.split_at_mut(K + 1);
    let v = &mut done[K];
    let squared = dot_lanes::<K>(v, v);
    for l in 0..LANES {
        let norm = squared[l].sqrt();
        zero_column[l] |= norm == 0.0;
        let alpha = -norm.copysign(v[K][l]);
        diag[K][l] = alpha;
        v[K][l] -= alpha;
        beta[K][l] = 1.0 / (norm * v[K][l].abs());
    }
    for column in rest.iter_mut() {
        reflect_lanes::<K>(v, &beta[K], column);
    }
}

/// [`apply_step`] on every lane.
#[inline(always)]
fn apply_step_lanes<const K: usize>(
    a: &[[Lanes; CABLES]; 6],
    beta: &[Lanes; 6],
    z: &mut [Lanes; CABLES],
    kernel: &mut [[Lanes; CABLES]; 2],
) {
    reflect_lanes::<K>(&a[K], &beta[K], z);
    reflect_lanes::<K>(&a[K], &beta[K], &mut kernel[0]);
    reflect_lanes::<K>(&a[K], &beta[K], &mut kernel[1]);
}

/// [`dot`] on every lane (the same four partial sums, in the same order).
#[inline(always)]
fn dot_lanes<const FROM: usize>(x: &[Lanes; CABLES], y: &[Lanes; CABLES]) -> Lanes {
    let mut part = [[0.0; LANES]; 4];
    for i in FROM..CABLES {
        for l in 0..LANES {
            part[i % 4][l] += x[i][l] * y[i][l];
        }
    }
    std::array::from_fn(|l| (part[0][l] + part[1][l]) + (part[2][l] + part[3][l]))
}

/// [`reflect`] on every lane.
#[inline(always)]
fn reflect_lanes<const FROM: usize>(v: &[Lanes; CABLES], beta: &Lanes, y: &mut [Lanes; CABLES]) {
    let d = dot_lanes::<FROM>(v, y);
    let s: Lanes = std::array::from_fn(|l| beta[l] * d[l]);
    for i in FROM..CABLES {
        for l in 0..LANES {
            y[i][l] -= s[l] * v[i][l];
        }
    }
}

#[cfg(test)]
mod tests {
    //! Held against the normal equations (a different algorithm: an LU of W Wᵀ):
    //! `f_p = Wᵀ (W Wᵀ)⁻¹ w` and the kernel projector `N Nᵀ = I − Wᵀ (W Wᵀ)⁻¹ W`, which does
    //! not depend on the basis chosen. (nalgebra's SVD pseudo-inverse was tried as the
    //! reference and is not one: on one of these 500 matrices its "solution" misses w by 0.24.)
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// A random 6 × 8 W whose rows are scaled by up to 10³ apart (forces and moments in
    /// different units, as a robot's W is).
    fn random_w(state: &mut u64) -> WrenchMatrix {
        let scales: Vec<f64> = (0..6).map(|_| 10f64.powf(1.5 * uniform(state))).collect();
        WrenchMatrix::from_fn(CABLES, |k, _| scales[k] * uniform(state))
    }

    #[test]
    fn the_manifold_is_the_normal_equations_s() {
        let mut state = 7;
        for _ in 0..500 {
            let w = random_w(&mut state);
            let wrench = Vector6::from_fn(|_, _| 100.0 * uniform(&mut state));
            let m = factorize(&w, &wrench, 1e-12).expect("a random W has full rank");
            let wd = DMatrix::from_column_slice(6, CABLES, w.as_slice());
            let gram = (&wd * wd.transpose()).lu();
            let wv = DVector::from_column_slice(wrench.as_slice());
            let expected = wd.transpose() * gram.solve(&wv).unwrap();
            let f_p = DVector::from_column_slice(&m.particular);
            // Tolerance: the normal equations square W's condition (here up to ~10⁴), so they
            // carry ~1e-8 of relative error; 1e-8 of the solution's size holds with room (the
            // largest difference seen is 4e-10 on entries of ~10³).
            let scale = expected.amax().max(1.0);
            assert!(
                (&f_p - &expected).amax() < 1e-8 * scale,
                "{f_p} vs {expected}"
            );
            assert!((&wd * &f_p - &wv).amax() < 1e-11 * scale * wd.amax());
            let n = DMatrix::from_fn(CABLES, 2, |i, k| m.basis[i][k]);
            let projector = DMatrix::<f64>::identity(CABLES, CABLES)
                - wd.transpose() * gram.solve(&wd).unwrap();
            // Orthonormal columns (rounding of O(1) entries), the kernel's projector (the
            // normal equations' error again) and W N = 0 relative to W's size.
            assert!((n.transpose() * &n - DMatrix::<f64>::identity(2, 2)).amax() < 1e-13);
            assert!((&n * n.transpose() - projector).amax() < 1e-8);
            assert!((&wd * &n).amax() < 1e-12 * wd.amax());
        }
    }

    #[test]
    fn every_build_gives_the_same_bits() {
        // The dispatching entry (AVX2 where the CPU has it) against the portable build, to the
        // bit: the two compile the same operations in the same order. Includes a zero column
        // and rank-deficient matrices.
        let mut state = 19;
        for trial in 0..2000 {
            let mut w = random_w(&mut state);
            if trial % 50 == 0 {
                w.column_mut(trial % CABLES).fill(0.0);
            }
            if trial % 77 == 0 {
                for i in 0..CABLES {
                    w[(4, i)] = 3.0 * w[(2, i)];
                }
            }
            let wrench = Vector6::from_fn(|_, _| 100.0 * uniform(&mut state));
            let bits = |m: Option<Manifold8>| {
                m.map(|m| {
                    let mut all: Vec<u64> = m.particular.iter().map(|x| x.to_bits()).collect();
                    all.extend(m.basis.iter().flatten().map(|x| x.to_bits()));
                    all
                })
            };
            assert_eq!(
                bits(factorize(&w, &wrench, 1e-12)),
                bits(factorize_in_registers(&w, &wrench, 1e-12)),
                "trial {trial}"
            );
        }
    }

    #[test]
    fn the_lanes_give_each_poses_bits() {
        // `factorize_lanes` (each build: portable, AVX2, AVX-512) against `factorize` lane by
        // lane, to the bit, with rank-deficient and zero-column lanes among full-rank ones (a
        // lane must not leak into another).
        let mut state = 23;
        for trial in 0..1000 {
            let mut ws: Vec<WrenchMatrix> = (0..LANES).map(|_| random_w(&mut state)).collect();
            if trial % 3 == 0 {
                ws[trial % LANES].column_mut(trial % CABLES).fill(0.0);
            }
            if trial % 5 == 0 {
                let w = &mut ws[(trial / 5) % LANES];
                for i in 0..CABLES {
                    w[(3, i)] = w[(1, i)] - 0.5 * w[(0, i)];
                }
            }
            let wrenches: Vec<Vector6<f64>> = (0..LANES)
                .map(|_| Vector6::from_fn(|_, _| 100.0 * uniform(&mut state)))
                .collect();
            let ws = std::array::from_fn(|l| &ws[l]);
            let wrenches_of = std::array::from_fn(|l| &wrenches[l]);
            // Every build this CPU can run, and the dispatching entry.
            let mut builds = vec![
                factorize_lanes(ws, wrenches_of, 1e-12),
                factorize_lanes_in_registers(ws, wrenches_of, 1e-12),
            ];
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            {
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2, detected just above.
                    builds.push(unsafe { factorize_lanes_avx2(ws, wrenches_of, 1e-12) });
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has AVX-512F, detected just above.
                    builds.push(unsafe { factorize_lanes_avx512(ws, wrenches_of, 1e-12) });
                }
            }
            for (l, lanes) in (0..LANES).flat_map(|l| builds.iter().map(move |b| (l, b))) {
                let one = factorize_in_registers(ws[l], &wrenches[l], 1e-12);
                let bits = |m: &Option<Manifold8>| {
                    m.map(|m| {
                        let mut all: Vec<u64> = m.particular.iter().map(|x| x.to_bits()).collect();
                        all.extend(m.basis.iter().flatten().map(|x| x.to_bits()));
                        all
                    })
                };
                assert_eq!(bits(&lanes[l]), bits(&one), "trial {trial}, lane {l}");
            }
        }
    }

    #[test]
    fn a_rank_deficient_w_has_no_manifold() {
        let mut state = 11;
        let mut w = random_w(&mut state);
        // Row 5 a combination of rows 0 and 1: rank 5.
        for i in 0..CABLES {
            w[(5, i)] = 2.0 * w[(0, i)] - 0.5 * w[(1, i)];
        }
        assert!(factorize(&w, &Vector6::zeros(), 1e-9).is_none());
        assert!(factorize(&WrenchMatrix::zeros(CABLES), &Vector6::zeros(), 1e-9).is_none());
        // A zero cable column leaves rank 6 with the other seven: that cable's kernel row is
        // a unit vector's part and the zero wrench's solution is zero.
        let mut w = random_w(&mut state);
        w.column_mut(3).fill(0.0);
        let m = factorize(&w, &Vector6::zeros(), 1e-12).unwrap();
        assert_eq!(m.particular, [0.0; CABLES]);
        let row = m.basis[3];
        assert!((row[0].hypot(row[1]) - 1.0).abs() < 1e-14);
    }
}
