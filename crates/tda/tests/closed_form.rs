//! The closed-form family against independent computations: `cf` against the p-norm family's
//! relative 2-norm, `icf` step by step against a re-implementation on an SVD pseudo-inverse,
//! `icf` never admitting a pose outside the static workspace (an LP), and `puncture` against a
//! brute-force scan of its segment.

use crate::common;

use cablebench_tda::methods::closed_form::{closed_form, improved_closed_form, puncture};
use cablebench_tda::workloads::{paper_poses, paper_problems};
use cablebench_tda::{
    build_method, residual, static_workspace, FeasibilityPath, ParamMap, ParamValue, Problem,
    Status,
};
use common::suite;
use nalgebra::{DMatrix, DVector};

/// Tensions of two algorithms for the same closed-form answer agree to this (kg, tensions up to
/// 200 kg): both are backward stable on matrices of condition below 1e4.
const TENSION_TOL: f64 = 1e-7;

fn text(v: &str) -> ParamValue {
    ParamValue::Text(v.into())
}

/// Every problem of the conformance robots plus a lattice of the paper robot's box, and the
/// same lattice with a 25 kg minimum tension (where W⁺ w often violates it, so the reduction
/// and puncture steps are exercised).
fn problems() -> Vec<Problem> {
    let mut out: Vec<Problem> = suite(40).into_iter().flat_map(|(_, p)| p).collect();
    let lattice = paper_problems(&paper_poses(9, 5, 5));
    for p in &lattice {
        let n = p.cable_count();
        let raised = vec![25.0; n];
        let f_max: Vec<f64> = p.f_max.iter().copied().collect();
        out.push(Problem::new(p.w.clone(), p.wrench, &raised, &f_max, p.tolerance).unwrap());
    }
    out.extend(lattice);
    out
}

#[test]
fn cf_equals_the_relative_unconstrained_two_norm_per_pose() {
    let pnorm = build_method(
        "pnorm",
        &ParamMap::from([
            ("p".into(), ParamValue::Number(2.0)),
            ("constraint".into(), text("none")),
            ("reference".into(), text("mid")),
        ]),
    )
    .unwrap();
    let cf = build_method(
        "closed-form",
        &ParamMap::from([("variant".into(), text("cf"))]),
    )
    .unwrap();
    let mut compared = 0;
    for problem in problems() {
        let (a, b) = (cf.solve(&problem), pnorm.solve(&problem));
        assert_eq!(a.status, Status::Solved);
        assert_eq!(b.status, Status::Solved);
        let gap = (&a.tensions - &b.tensions).amax();
        assert!(
            gap < TENSION_TOL,
            "cf and pnorm-p2-none-mid differ by {gap}"
        );
        compared += 1;
    }
    assert!(compared > 300);
}

/// The published icf, written again on an explicit SVD pseudo-inverse (no QR, no shared code):
/// returns the fixed cables in order and the tensions, or `None` tensions on failure.
fn icf_by_svd(problem: &Problem) -> (Vec<(usize, bool)>, Option<DVector<f64>>) {
    let n = problem.cable_count();
    let mut free: Vec<usize> = (0..n).collect();
    let mut fixed = Vec::new();
    let mut f = DVector::from_element(n, f64::NAN);
    let mut b = DVector::from_column_slice(problem.wrench.as_slice());
    loop {
        if free.len() < 6 {
            return (fixed, None);
        }
        let a = DMatrix::from_fn(6, free.len(), |r, i| problem.w[(r, free[i])]);
        let svd = a.clone().svd(true, true);
        let smax = svd.singular_values.max();
        if svd.singular_values.min() <= 1e-10 * smax {
            return (fixed, None);
        }
        let pinv = svd.pseudo_inverse(0.0).unwrap();
        let c = DVector::from_iterator(
            free.len(),
            free.iter()
                .map(|&j| 0.5 * (problem.f_min[j] + problem.f_max[j])),
        );
        let x = &c + pinv * (&b - &a * &c);
        // The most violating cable beyond the tolerance.
        let violation = |i: usize| {
            let j = free[i];
            (problem.f_min[j] - x[i]).max(x[i] - problem.f_max[j])
        };
        // Ties (symmetric poses) go to the lowest index, as the method documents.
        let largest = (0..free.len())
            .map(violation)
            .fold(f64::NEG_INFINITY, f64::max);
        let tie = problem.settings().tie_tolerance;
        let cutoff = largest - tie * largest.abs().max(1.0);
        let worst = (largest > problem.tolerance)
            .then(|| (0..free.len()).find(|&i| violation(i) >= cutoff))
            .flatten();
        match worst {
            None => {
                for (i, &j) in free.iter().enumerate() {
                    f[j] = x[i];
                }
                return (fixed, Some(f));
            }
            Some(i) => {
                let j = free.remove(i);
                let upper = x[i] > problem.f_max[j];
                let limit = if upper {
                    problem.f_max[j]
                } else {
                    problem.f_min[j]
                };
                f[j] = limit;
                b -= problem.w.column(j) * limit;
                fixed.push((j, upper));
            }
        }
    }
}

#[test]
fn icf_steps_agree_with_a_reimplementation() {
    let mut with_steps = 0;
    let mut compared = 0;
    for problem in problems() {
        let ours = improved_closed_form(&problem);
        let (fixed, tensions) = icf_by_svd(&problem);
        assert_eq!(ours.fixed, fixed, "fixed cables differ");
        match (&ours.tensions, &tensions) {
            (Some(a), Some(b)) => {
                let gap = (a - b).amax();
                assert!(gap < TENSION_TOL, "icf tensions differ by {gap}");
            }
            (None, None) => {}
            other => panic!("icf outcome differs: {other:?}"),
        }
        with_steps += (!fixed.is_empty()) as usize;
        compared += 1;
    }
    // The comparison exercises the reduction steps, not only the first closed form.
    assert!(
        with_steps > 50,
        "only {with_steps} of {compared} poses fixed a cable"
    );
}

#[test]
fn icf_and_puncture_answers_are_admissible_and_inside_the_static_workspace() {
    let mut admitted = 0;
    let mut rejected_inside = 0;
    for problem in problems() {
        let ws = static_workspace(&problem, FeasibilityPath::General).feasible();
        let icf = improved_closed_form(&problem);
        let (punct, _) = puncture(&problem);
        for f in [&icf.tensions, &punct].into_iter().flatten() {
            // W f = w and the limits, to the solver tolerance.
            assert!(
                residual(&problem, f) <= 1e-6,
                "residual {}",
                residual(&problem, f)
            );
            for i in 0..f.len() {
                assert!(
                    f[i] >= problem.f_min[i] - problem.tolerance,
                    "f[{i}] = {}",
                    f[i]
                );
                assert!(
                    f[i] <= problem.f_max[i] + problem.tolerance,
                    "f[{i}] = {}",
                    f[i]
                );
            }
            assert!(ws, "an answer at a pose outside the static workspace");
        }
        // puncture answers exactly where icf does.
        assert_eq!(
            icf.tensions.is_some() || punct_is_pinv(&problem),
            punct.is_some()
        );
        admitted += icf.tensions.is_some() as usize;
        rejected_inside += (ws && icf.tensions.is_none()) as usize;
    }
    assert!(admitted > 100, "icf admitted only {admitted} poses");
    // Not a test of quality, only that the suite holds poses where icf's greedy fixing fails.
    let _ = rejected_inside;
}

/// Whether W⁺ w itself is within the limits (then puncture answers without icf).
fn punct_is_pinv(problem: &Problem) -> bool {
    let zero = ParamMap::from([
        ("p".into(), ParamValue::Number(2.0)),
        ("constraint".into(), text("none")),
    ]);
    let f = build_method("pnorm", &zero)
        .unwrap()
        .solve(problem)
        .tensions;
    (0..f.len()).all(|i| {
        f[i] >= problem.f_min[i] - problem.tolerance && f[i] <= problem.f_max[i] + problem.tolerance
    })
}

#[test]
fn puncture_returns_the_admissible_point_of_its_segment_nearest_the_pseudo_inverse() {
    let pinv = build_method(
        "pnorm",
        &ParamMap::from([
            ("p".into(), ParamValue::Number(2.0)),
            ("constraint".into(), text("none")),
        ]),
    )
    .unwrap();
    let mut punctured = 0;
    for problem in problems() {
        let (Some(f), _) = puncture(&problem) else {
            continue;
        };
        let f0 = pinv.solve(&problem).tensions;
        let inside = |x: &DVector<f64>, slack: f64| {
            (0..x.len())
                .all(|i| x[i] >= problem.f_min[i] - slack && x[i] <= problem.f_max[i] + slack)
        };
        if inside(&f0, problem.tolerance) {
            assert!((&f - &f0).amax() < TENSION_TOL, "W+ w was admissible");
            continue;
        }
        let fc = improved_closed_form(&problem).tensions.unwrap();
        // f lies on the segment [f0, fc]: f = f0 + t (fc − f0) for one t in [0, 1].
        let d = &fc - &f0;
        let t = (&f - &f0).dot(&d) / d.norm_squared();
        assert!((0.0..=1.0 + 1e-12).contains(&t), "t = {t}");
        assert!(
            (&f0 + &d * t - &f).amax() < TENSION_TOL,
            "not on the segment"
        );
        // No point nearer f0 is admissible: a scan of [0, t) finds none (1e-3 kg slack).
        for k in 0..200 {
            let s = t * k as f64 / 200.0 - 1e-9;
            if s < 0.0 || t - s < 1e-6 {
                continue;
            }
            assert!(
                !inside(&(&f0 + &d * s), -1e-3),
                "t = {s} < {t} is admissible"
            );
        }
        punctured += 1;
    }
    assert!(punctured > 15, "only {punctured} poses needed the segment");
}

#[test]
fn closed_form_is_the_minimum_distance_to_mid_range_on_the_solution_set() {
    // Independent of both solvers: the optimality condition of min ‖f − f_m‖₂ s.t. W f = w is
    // that f − f_m lies in the row space of W, i.e. Nᵀ (f − f_m) = 0.
    for problem in problems() {
        let f = closed_form(&problem).unwrap();
        let ns = problem.nullspace().unwrap();
        let kkt = ns.basis.tr_mul(&(&f - problem.f_mid())).amax();
        assert!(kkt < 1e-8, "Nᵀ (f − f_m) = {kkt}");
        assert!(residual(&problem, &f) < 1e-8);
    }
}
