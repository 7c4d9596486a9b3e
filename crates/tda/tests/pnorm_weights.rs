//! Per-cable weights of the p-norm family, `min ‖D (f − c)‖_p`, against computations that do not
//! go through the method's change of variables: the weighted pseudo-inverse in closed form, the
//! weighted stationarity condition on the original W, and two properties of weighted least
//! squares.

use crate::common;

use cablebench_tda::{build_method, ParamMap, ParamValue, Problem, Status, TensionDistribution};
use common::{problem, random_pose, random_robot, Rng};
use nalgebra::{DMatrix, DVector};

fn weighted(
    p: ParamValue,
    constraint: &str,
    reference: &str,
    weights: &[f64],
) -> Box<dyn TensionDistribution> {
    let params = ParamMap::from([
        ("p".to_string(), p),
        (
            "constraint".to_string(),
            ParamValue::Text(constraint.into()),
        ),
        ("reference".to_string(), ParamValue::Text(reference.into())),
        ("weights".to_string(), ParamValue::Numbers(weights.to_vec())),
    ]);
    build_method("pnorm", &params).unwrap()
}

/// Random robots of 7, 8, 10 and 12 cables, each with random weights in [0.2, 5] and poses.
fn cases(poses: usize) -> Vec<(Vec<f64>, Vec<Problem>)> {
    let mut rng = Rng(31);
    [7, 8, 10, 12]
        .into_iter()
        .map(|n| {
            let robot = random_robot(n, &mut rng);
            let weights = (0..n).map(|_| rng.uniform(0.2, 5.0)).collect();
            let problems = (0..poses)
                .map(|_| problem(&robot, &random_pose(&mut rng, true)))
                .collect();
            (weights, problems)
        })
        .collect()
}

fn reference(problem: &Problem, mid: bool) -> DVector<f64> {
    if mid {
        problem.f_mid()
    } else {
        DVector::zeros(problem.cable_count())
    }
}

#[test]
fn weighted_two_norm_is_the_weighted_pseudo_inverse() {
    // f = c + D⁻² Wᵀ (W D⁻² Wᵀ)⁻¹ (w − W c), by an LU of the 6 × 6 system (the method goes
    // through a QR of (W D⁻¹)ᵀ instead). Tolerance 1e-8 kg.
    for (weights, problems) in cases(20) {
        let d = DVector::from_column_slice(&weights);
        let d_inv2 = d.map(|x| 1.0 / (x * x));
        for mid in [false, true] {
            let method = weighted(
                ParamValue::Number(2.0),
                "none",
                if mid { "mid" } else { "zero" },
                &weights,
            );
            for problem in &problems {
                let n = problem.cable_count();
                let w = DMatrix::from_column_slice(6, n, problem.w.as_slice());
                let scaled = &w * DMatrix::from_diagonal(&d_inv2);
                let gram = &scaled * w.transpose();
                let c = reference(problem, mid);
                let rhs = DVector::from_column_slice(problem.wrench.as_slice()) - &w * &c;
                let mu = gram.lu().solve(&rhs).unwrap();
                let expected = &c + scaled.transpose() * mu;
                let s = method.solve(problem);
                assert_eq!(s.status, Status::Solved);
                let gap = (&s.tensions - &expected).amax();
                assert!(gap < 1e-8, "{} on {n} cables: {gap}", method.id());
            }
        }
    }
}

#[test]
fn weighted_p_norms_are_stationary_on_the_original_nullspace() {
    // At the unconstrained minimizer of ‖D (f − c)‖_p over W f = w, with u = D (f − c), the
    // gradient D sign(u) |u|^(p−1) is orthogonal to ker W: ‖Nᵀ D sign(u)(|u|/‖u‖_p)^(p−1)‖
    // ≤ 1e-6 (normalized so that it is O(1)), N from an SVD of W (not the method's QR).
    let mut checked = 0;
    for (weights, problems) in cases(12) {
        let d = DVector::from_column_slice(&weights);
        for p in [3.0, 4.0, 7.0] {
            for mid in [false, true] {
                let method = weighted(
                    ParamValue::Number(p),
                    "none",
                    if mid { "mid" } else { "zero" },
                    &weights,
                );
                for problem in &problems {
                    let n = problem.cable_count();
                    let s = method.solve(problem);
                    assert_eq!(s.status, Status::Solved, "{}", method.id());
                    let u = (&s.tensions - reference(problem, mid)).component_mul(&d);
                    let norm = u.iter().map(|x| x.abs().powf(p)).sum::<f64>().powf(1.0 / p);
                    let g = DVector::from_fn(n, |i, _| {
                        d[i] * u[i].signum() * (u[i].abs() / norm).powf(p - 1.0)
                    });
                    let w = DMatrix::from_column_slice(6, n, problem.w.as_slice());
                    let svd = w.transpose().svd(true, false);
                    // U of the thin SVD of Wᵀ spans range Wᵀ, so I − U Uᵀ projects onto ker W.
                    let range = svd.u.unwrap();
                    let projector = DMatrix::identity(n, n) - &range * range.transpose();
                    let residual = (&projector * &g).norm();
                    assert!(residual < 1e-6, "{} on {n} cables: {residual}", method.id());
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 250, "{checked}");
}

#[test]
fn weights_are_scale_free_and_a_heavier_weight_pulls_its_cable_in() {
    // ‖k D x‖ = k ‖D x‖: scaling every weight changes nothing, on every path with limits too. And for weighted least squares, raising cable i's weight never increases
    // |f_i − c_i| (the optimal value is concave in the weights, with derivative (f_i − c_i)² in
    // w_i); checked to 1e-9 kg.
    for (weights, problems) in cases(10) {
        let n = weights.len();
        let scaled: Vec<f64> = weights.iter().map(|w| 7.0 * w).collect();
        for (p, constraint) in [
            (ParamValue::Number(2.0), "box"),
            (ParamValue::Number(4.0), "lower"),
            (ParamValue::Text("inf".into()), "none"),
        ] {
            let a = weighted(p.clone(), constraint, "mid", &weights);
            let b = weighted(p, constraint, "mid", &scaled);
            for problem in &problems {
                let (sa, sb) = (a.solve(problem), b.solve(problem));
                assert_eq!(sa.status, sb.status);
                if sa.status == Status::Solved {
                    // The objective scales by 7 exactly; Clarabel's paths (limits with r ≠ 2)
                    // stop at its relative gap, so they are compared by objective to 1e-6
                    // relative, the exact paths (7 and 8 cables) also by tensions.
                    let (oa, ob) = (
                        a.objective(problem, &sa.tensions).unwrap(),
                        b.objective(problem, &sb.tensions).unwrap(),
                    );
                    assert!(
                        (7.0 * oa - ob).abs() <= 1e-6 * ob.max(1.0),
                        "{}: {oa} vs {ob}",
                        a.id()
                    );
                    if n <= 8 {
                        let gap = (&sa.tensions - &sb.tensions).amax();
                        assert!(gap < 1e-9 * (1.0 + sa.tensions.amax()), "{}: {gap}", a.id());
                    }
                }
            }
        }
        for problem in &problems {
            let base = weighted(ParamValue::Number(2.0), "none", "mid", &weights).solve(problem);
            for i in 0..n {
                let mut heavier = weights.clone();
                heavier[i] *= 4.0;
                let s = weighted(ParamValue::Number(2.0), "none", "mid", &heavier).solve(problem);
                let (before, after) = (
                    (base.tensions[i] - problem.f_mid()[i]).abs(),
                    (s.tensions[i] - problem.f_mid()[i]).abs(),
                );
                assert!(after <= before + 1e-9, "cable {i}: {before} -> {after}");
            }
        }
    }
}

#[test]
fn bad_weights_are_refused_with_the_reason() {
    let build = |weights: Vec<f64>| {
        let params = ParamMap::from([
            ("p".to_string(), ParamValue::Number(2.0)),
            ("weights".to_string(), ParamValue::Numbers(weights)),
        ]);
        build_method("pnorm", &params)
    };
    let err = build(vec![1.0, 0.0, 1.0]).unwrap_err().to_string();
    assert!(err.contains("weights") && err.contains("> 0"), "{err}");
    assert!(build(vec![1.0, f64::NAN]).is_err());
    let method = build(vec![1.0; 7]).unwrap();
    assert!(method.supports(7).is_ok());
    let why = method.supports(8).unwrap_err();
    assert!(why.contains("7 entries") && why.contains('8'), "{why}");
}

#[test]
fn the_scaled_pose_has_the_factorization_of_a_fresh_qr() {
    // Problem::scaled derives the factorization of W D⁻¹ from the pose's own; a fresh QR of
    // W D⁻¹ must give the same minimum-norm solution (unique) and the same kernel (the
    // projector N Nᵀ, basis-independent), with an orthonormal basis. Tolerances: 1e-9 relative
    // on the particular solution (tensions up to hundreds), 1e-10 on projector and NᵀN entries
    // (weights within [0.2, 5] keep D N well conditioned).
    let mut compared = 0;
    for (weights, problems) in cases(10) {
        for original in &problems {
            let scaled = original.scaled(&weights).expect("valid weights");
            let mut w = original.w.clone();
            for (mut column, d) in w.column_iter_mut().zip(&weights) {
                column /= *d;
            }
            let f_min: Vec<f64> = original
                .f_min
                .iter()
                .zip(&weights)
                .map(|(f, d)| f * d)
                .collect();
            let f_max: Vec<f64> = original
                .f_max
                .iter()
                .zip(&weights)
                .map(|(f, d)| f * d)
                .collect();
            let fresh =
                Problem::new(w, original.wrench, &f_min, &f_max, original.tolerance).unwrap();
            let (a, b) = (scaled.nullspace().unwrap(), fresh.nullspace().unwrap());
            let scale = b.particular.amax().max(1.0);
            assert!((&a.particular - &b.particular).amax() < 1e-9 * scale);
            let projector = |n: &DMatrix<f64>| n * n.transpose();
            assert!((projector(&a.basis) - projector(&b.basis)).amax() < 1e-10);
            let r = a.basis.ncols();
            assert!((a.basis.tr_mul(&a.basis) - DMatrix::<f64>::identity(r, r)).amax() < 1e-10);
            assert_eq!(scaled.planar().is_some(), fresh.planar().is_some());
            assert_eq!(scaled.segment().is_some(), fresh.segment().is_some());
            compared += 1;
        }
    }
    assert_eq!(compared, 40);
    // Wrong length and a non-positive scale are refused.
    let (weights, problems) = &cases(1)[0];
    assert!(problems[0].scaled(&weights[1..]).is_none());
    let mut bad = weights.clone();
    bad[0] = 0.0;
    assert!(problems[0].scaled(&bad).is_none());
}

/// The unweighted variant of the same p, constraint and reference.
fn unweighted(p: ParamValue, constraint: &str, reference: &str) -> Box<dyn TensionDistribution> {
    let params = ParamMap::from([
        ("p".to_string(), p),
        (
            "constraint".to_string(),
            ParamValue::Text(constraint.into()),
        ),
        ("reference".to_string(), ParamValue::Text(reference.into())),
    ]);
    build_method("pnorm", &params).unwrap()
}

/// The minimizer of ‖D (f − c)‖_p does not change when D is scaled: uniform weights c·[1 … 1]
/// are no weights, to the bit, at every scale a double holds (1e-14 and 1e80 used to lose
/// poses, 1e300 to return f ≈ 0 marked solved); non-uniform weights scaled by c give the
/// answer of the unscaled ones to rounding (1e-9 kg) on the exact paths (7 and 8 cables), and
/// its objective to Clarabel's accuracy (1e-6 relative) on the others.
#[test]
fn weights_are_scale_invariant_at_every_scale() {
    let scales = [1e-300, 1e-14, 1e-3, 7.0, 1e80, 1e155, 1e300];
    let ps = [
        ParamValue::Number(2.0),
        ParamValue::Number(3.0),
        ParamValue::Text("inf".into()),
    ];
    for (weights, problems) in cases(8) {
        let n = weights.len();
        for p in &ps {
            for constraint in ["none", "lower", "box"] {
                for reference in ["zero", "mid"] {
                    let plain = unweighted(p.clone(), constraint, reference);
                    let base = weighted(p.clone(), constraint, reference, &weights);
                    for c in scales {
                        let uniform = weighted(p.clone(), constraint, reference, &vec![c; n]);
                        let scaled: Vec<f64> = weights.iter().map(|w| w * c).collect();
                        let scaled = weighted(p.clone(), constraint, reference, &scaled);
                        for problem in &problems {
                            let (a, b) = (plain.solve(problem), uniform.solve(problem));
                            assert_eq!(a.status, b.status, "{} ×{c:e}", uniform.id());
                            let same = a
                                .tensions
                                .iter()
                                .zip(b.tensions.iter())
                                .all(|(x, y)| x.to_bits() == y.to_bits());
                            assert!(
                                same,
                                "{} ×{c:e}: {} vs {}",
                                uniform.id(),
                                a.tensions,
                                b.tensions
                            );
                            let (a, b) = (base.solve(problem), scaled.solve(problem));
                            // Clarabel (n > 8) may stop at `solved` or `almost-solved` on
                            // inputs an ulp apart: both carry tensions, compared below.
                            let same_kind = a.status == b.status
                                || (n > 8 && a.status.has_tensions() && b.status.has_tensions());
                            assert!(
                                same_kind,
                                "{} ×{c:e}: {:?} vs {:?}",
                                base.id(),
                                a.status,
                                b.status
                            );
                            if !a.status.has_tensions() {
                                continue;
                            }
                            if n <= 8 {
                                // The exact paths: the same tensions to rounding.
                                let gap = (&a.tensions - &b.tensions).amax();
                                assert!(gap < 1e-9, "{} ×{c:e} on {n} cables: {gap}", base.id());
                            } else {
                                // Clarabel's paths stop at its relative gap: the objectives
                                // (scaled by c) agree to 1e-6 relative.
                                let oa = c * base.objective(problem, &a.tensions).unwrap();
                                let ob = scaled.objective(problem, &b.tensions).unwrap();
                                assert!(
                                    (oa - ob).abs() <= 1e-6 * oa.abs().max(ob.abs()),
                                    "{} ×{c:e} on {n} cables: {oa} vs {ob}",
                                    base.id()
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Weights whose ratio exceeds what a double resolves to the admissibility tolerance are
/// refused when the method is built, naming the ratio and the limit.
#[test]
fn weights_beyond_the_resolvable_ratio_are_refused() {
    let params = |weights: Vec<f64>| {
        ParamMap::from([
            ("p".to_string(), ParamValue::Number(2.0)),
            ("constraint".to_string(), ParamValue::Text("lower".into())),
            ("weights".to_string(), ParamValue::Numbers(weights)),
        ])
    };
    let limit = cablebench_tda::methods::pnorm::MAX_WEIGHT_RATIO;
    assert!(build_method(
        "pnorm",
        &params(vec![1.0, limit, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    )
    .is_ok());
    let Err(e) = build_method(
        "pnorm",
        &params(vec![1.0, 1e7, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]),
    ) else {
        panic!("a ratio of 1e7 was accepted");
    };
    let e = e.to_string();
    assert!(
        e.contains("10000000 times the smallest") && e.contains("1000000"),
        "{e}"
    );
}

/// A `solved` claim is stored as such only when the tensions hold it: the residual within
/// the tolerance and the limits the method guarantees; perturbations just past the tolerance
/// (2e-6 kg against 1e-6) make it `almost-solved`, and limits a method does not guarantee
/// never do.
#[test]
fn a_solved_claim_the_tensions_do_not_hold_is_not_stored_as_solved() {
    use cablebench_tda::{assess, checked_status, Constraint, Solution};
    let robot = cablebench_model::presets::scaled_cogiro();
    let problem = problem(
        &robot,
        &cablebench_model::Pose::at(nalgebra::Vector3::new(0.0, 0.0, 1.0)),
    );
    let good = unweighted(ParamValue::Number(2.0), "box", "mid").solve(&problem);
    assert_eq!(good.status, Status::Solved);
    let check = |s: &Solution, c: Constraint| {
        checked_status(&problem, c, Status::AlmostSolved, s, &assess(&problem, s))
    };
    for c in [Constraint::None, Constraint::Lower, Constraint::Box] {
        assert_eq!(check(&good, c), Status::Solved);
    }
    // Off equilibrium by 2e-6 along the nullspace's complement: a row of W scaled.
    let mut unbalanced = good.clone();
    unbalanced.tensions[0] += 2e-6 * 8.0;
    assert!(cablebench_tda::residual(&problem, &unbalanced.tensions) > 1e-6);
    assert_eq!(check(&unbalanced, Constraint::None), Status::AlmostSolved);
    // Below f_min by 2e-6 (the limits only; equilibrium is not rechecked here).
    let lower = Solution::solved(
        DVector::from_iterator(8, (0..8).map(|i| if i == 3 { -2e-6 } else { 50.0 })),
        0,
    );
    let below = |c| {
        // Only the limits are under test: take the residual as met.
        let q = cablebench_tda::Assessment {
            residual: 0.0,
            ..assess(&problem, &lower)
        };
        checked_status(&problem, c, Status::AlmostSolved, &lower, &q)
    };
    assert_eq!(below(Constraint::None), Status::Solved);
    assert_eq!(below(Constraint::Lower), Status::AlmostSolved);
    assert_eq!(below(Constraint::Box), Status::AlmostSolved);
    // Other statuses are kept.
    let failed = Solution::failed(8, Status::Infeasible, 3);
    assert_eq!(check(&failed, Constraint::Box), Status::Infeasible);
}
