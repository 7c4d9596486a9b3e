//! The nearest point of a polytope (the p = 2 path with limits for any redundancy) against its
//! KKT certificate and against the simplex's feasibility verdict: on the feasible sets (lower
//! limits alone, or both) of random 8-, 9-, 10- and 12-cable robots, from the p = 2 problem's
//! own start and from random far-away starts.

use crate::common;

use cablebench_tda::solvers::nearest::{nearest_point, NearestOutcome};
use cablebench_tda::solvers::nullspace::{self, Limits};
use cablebench_tda::Settings;
use common::{problem, random_pose, random_robot, Rng};

/// KKT of `min ½‖x − x₀‖² s.t. G x ≤ h` at `(x, u)`: primal feasibility, `u ≥ 0`, stationarity
/// `x − x₀ + Gᵀu = 0` and complementarity `u_i (h_i − g_i·x) = 0`, each to `tol` (relative to
/// the scale of h and x₀).
fn assert_kkt(x0: &[f64], limits: &Limits, x: &[f64], u: &[f64], tol: f64, what: &str) {
    let r = x0.len();
    let m = limits.h.len();
    let scale = limits
        .h
        .iter()
        .chain(x0)
        .fold(1.0f64, |s, v| s.max(v.abs()));
    let mut stationarity: Vec<f64> = (0..r).map(|j| x[j] - x0[j]).collect();
    for i in 0..m {
        let g = &limits.g[i * r..(i + 1) * r];
        let slack = limits.h[i] - g.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        assert!(
            slack >= -tol * scale,
            "{what}: row {i} violated by {}",
            -slack
        );
        assert!(u[i] >= 0.0, "{what}: multiplier {i} = {}", u[i]);
        assert!(
            (u[i] * slack).abs() <= tol * scale * scale,
            "{what}: row {i}: multiplier {} with slack {slack}",
            u[i]
        );
        for j in 0..r {
            stationarity[j] += g[j] * u[i];
        }
    }
    let worst = stationarity.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    assert!(worst <= tol * scale, "{what}: stationarity off by {worst}");
}

#[test]
fn nearest_points_satisfy_kkt_and_agree_with_the_feasibility_simplex() {
    // Tolerance 1e-9 relative: the method is exact; rounding of a few Gram–Schmidt passes on
    // O(100) numbers.
    let settings = Settings::default();
    let mut rng = Rng(77);
    let (mut solved, mut infeasible) = (0, 0);
    for n in [8, 9, 10, 12] {
        let robot = random_robot(n, &mut rng);
        for k in 0..100 {
            let problem = problem(&robot, &random_pose(&mut rng, k % 5 == 0));
            let ns = problem.nullspace().unwrap();
            let mut limits = Limits::default();
            limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, 0.0);
            if k % 3 != 0 {
                limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, 0.0);
            }
            let r = ns.redundancy();
            let verdict = nullspace::feasible(&limits, r, &settings).unwrap().0;
            let own: Vec<f64> = (-ns.basis.tr_mul(&ns.particular)).iter().copied().collect();
            let far: Vec<f64> = (0..r).map(|_| rng.uniform(-2000.0, 2000.0)).collect();
            for x0 in [own, far] {
                let what = format!("{} pose {k}", robot.name());
                match nearest_point(&x0, &limits.g, &limits.h, &settings) {
                    NearestOutcome::Solved { x, multipliers, .. } => {
                        assert!(verdict, "{what}: a point where the simplex finds none");
                        assert_kkt(&x0, &limits, &x, &multipliers, 1e-9, &what);
                        solved += 1;
                    }
                    NearestOutcome::Infeasible { .. } => {
                        assert!(
                            !verdict,
                            "{what}: infeasible where the simplex finds a point"
                        );
                        infeasible += 1;
                    }
                    NearestOutcome::Failed => panic!("{what}: failed"),
                }
            }
        }
    }
    assert!(
        solved > 100 && infeasible > 50,
        "{solved} solved, {infeasible} infeasible"
    );
}
