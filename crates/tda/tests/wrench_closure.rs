//! The wrench-closure workspace against independent computations:
//! - a suspended robot (every cable pulls the platform up) has none: no positive combination
//!   of upward forces vanishes, so every pose is outside, with margin 0;
//! - a wrench matrix whose columns sum to zero admits the uniform tensions ½ in its kernel, so
//!   its margin is the largest possible, exactly ½ (s ≤ f ≤ 1 − s forces s ≤ ½);
//! - for 8 cables (a 2-D kernel) the margin is a brute-force scan of the kernel's directions:
//!   for a direction f = N (cos θ, sin θ) with min f > 0 the best scale gives
//!   s = min f / (min f + max f), so s* is the maximum of that over θ;
//! - the tension factor (Pham et al. 2009) is, by its definition, the maximum of min h / max h
//!   over the same scan;
//! - the exact simplex and the Clarabel LP agree on the margin.

use crate::common;

use cablebench_tda::{build_method, ParamMap, ParamValue, Problem, Status, TensionDistribution};
use common::{suite, Rng};
use nalgebra::{DMatrix, Vector6};

fn variant(solver: &str) -> Box<dyn TensionDistribution> {
    build_method(
        "wrench-closure",
        &ParamMap::from([("solver".to_string(), ParamValue::Text(solver.into()))]),
    )
    .unwrap()
}

/// The problem of a bare wrench matrix (limits and wrench play no part in wrench closure).
fn bare(w: DMatrix<f64>) -> Problem {
    let n = w.ncols();
    let w = nalgebra::Matrix6xX::from_column_slice(w.as_slice());
    Problem::new(w, Vector6::zeros(), &vec![0.0; n], &vec![1.0; n], 1e-6).unwrap()
}

/// A random 6 × n matrix whose columns sum to zero (the last is minus the sum of the others).
fn balanced(n: usize, rng: &mut Rng) -> DMatrix<f64> {
    let mut w = DMatrix::from_fn(6, n, |_, _| rng.uniform(-1.0, 1.0));
    let sum: Vec<f64> = (0..6)
        .map(|i| (0..n - 1).map(|j| w[(i, j)]).sum())
        .collect();
    for i in 0..6 {
        w[(i, n - 1)] = -sum[i];
    }
    w
}

/// s* and the tension factor by a scan of the kernel's directions, for a 2-D kernel (8 cables).
fn scanned_margin(problem: &Problem) -> (f64, f64) {
    let ns = problem.nullspace().expect("rank 6");
    assert_eq!(ns.basis.ncols(), 2);
    let steps = 400_000;
    let (mut best, mut factor) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let theta = 2.0 * std::f64::consts::PI * k as f64 / steps as f64;
        let f = &ns.basis * nalgebra::DVector::from_vec(vec![theta.cos(), theta.sin()]);
        let (lo, hi) = (f.min(), f.max());
        if lo > 0.0 {
            best = best.max(lo / (lo + hi));
            factor = factor.max(lo / hi);
        }
    }
    (best, factor)
}

#[test]
fn a_suspended_robot_has_no_wrench_closure_pose() {
    let (auto, general) = (variant("auto"), variant("general"));
    let mut poses = 0;
    for (robot, problems) in suite(30) {
        for problem in &problems {
            for m in [&auto, &general] {
                let s = m.solve(problem);
                assert_eq!(
                    s.status,
                    Status::Infeasible,
                    "{} on {}",
                    m.id(),
                    robot.name()
                );
                // Margin 0 within the LP tolerances (Clarabel's interior point stops near it).
                assert!(
                    s.outputs[0].abs() < 1e-6,
                    "{}: margin {}",
                    m.id(),
                    s.outputs[0]
                );
            }
            poses += 1;
        }
    }
    assert!(poses >= 100);
}

#[test]
fn balanced_columns_give_the_largest_margin_one_half() {
    let mut rng = Rng(7);
    let (auto, general) = (variant("auto"), variant("general"));
    for n in [7, 8, 10, 12] {
        for _ in 0..20 {
            let problem = bare(balanced(n, &mut rng));
            let a = auto.solve(&problem);
            let g = general.solve(&problem);
            assert_eq!(a.status, Status::Solved, "{n} cables");
            assert_eq!(g.status, Status::Solved, "{n} cables");
            // Exact simplex: to rounding; Clarabel: to its tolerance.
            assert!((a.outputs[0] - 0.5).abs() < 1e-9, "{n}: {}", a.outputs[0]);
            assert!((g.outputs[0] - 0.5).abs() < 1e-6, "{n}: {}", g.outputs[0]);
        }
    }
}

#[test]
fn for_eight_cables_the_margin_is_the_scan_of_the_kernel_directions() {
    let mut rng = Rng(11);
    let (auto, general) = (variant("auto"), variant("general"));
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..60 {
        // Random 6 × 8 matrices: some have a positive kernel vector, some do not.
        let w = DMatrix::from_fn(6, 8, |_, _| rng.uniform(-1.0, 1.0));
        let problem = bare(w);
        let (scan, scan_factor) = scanned_margin(&problem);
        let a = auto.solve(&problem);
        let g = general.solve(&problem);
        // The scan approaches s* from below; 4e5 directions resolve it to about 1e-6 here.
        assert!(
            scan <= a.outputs[0] + 1e-12,
            "scan {scan} above {}",
            a.outputs[0]
        );
        assert!(
            (a.outputs[0] - scan).abs() < 1e-5,
            "auto {} scan {scan}",
            a.outputs[0]
        );
        assert!(
            (g.outputs[0] - a.outputs[0]).abs() < 1e-6,
            "general {} auto {}",
            g.outputs[0],
            a.outputs[0]
        );
        // The tension factor by its own definition, min h / max h over the scanned directions.
        assert!(
            (a.outputs[1] - scan_factor).abs() < 1e-4,
            "tension factor {} scan {scan_factor}",
            a.outputs[1]
        );
        if scan > 1e-6 {
            assert_eq!(a.status, Status::Solved);
            inside += 1;
        } else {
            assert_eq!(a.status, Status::Infeasible);
            outside += 1;
        }
    }
    // Both verdicts are exercised.
    assert!(
        inside >= 5 && outside >= 5,
        "inside {inside}, outside {outside}"
    );
}
