//! The 8-cable box ∞-norm solved through its lower-limit relaxation (`planar::inf_norm_box`)
//! against the box LP solved in full (`planar::inf_norm` with every limit, itself held to
//! Clarabel by the conformance suite), on the paper robot with upper limits lowered until they bind,
//! so that both branches (relaxation kept, relaxation rejected) are exercised.

use cablebench_tda::solvers::planar::{inf_norm, inf_norm_box, CABLES};
use cablebench_tda::workloads::{paper_poses, paper_problems};
use cablebench_tda::{Problem, Settings, Status};

#[test]
fn the_relaxed_box_infinity_norm_has_the_full_optimum() {
    let settings = Settings::default();
    let (mut kept, mut rejected, mut infeasible) = (0, 0, 0);
    // The paper robot's lattice (where 200 kg never binds) with one cable's upper limit lowered
    // to 10 to 60 kg. With equal upper limits a relaxed optimum above them would prove the box
    // infeasible, so unequal ones are what can reject a relaxation of a feasible box.
    for (k, base) in paper_problems(&paper_poses(12, 6, 5)).iter().enumerate() {
        let mut f_max = vec![200.0; CABLES];
        f_max[k % CABLES] = 10.0 + (k % 6) as f64 * 10.0;
        let f_min: Vec<f64> = base.f_min.iter().copied().collect();
        let p = Problem::new(base.w.clone(), base.wrench, &f_min, &f_max, base.tolerance).unwrap();
        let Some(pl) = p.planar() else { continue };
        for mid in [false, true] {
            let a = pl.offset(mid.then_some(&pl.f_mid));
            let full = inf_norm(&a, &pl.basis, &pl.limits(true, 0.0), &settings);
            let relaxed = inf_norm(&a, &pl.basis, &pl.limits(false, 0.0), &settings);
            let ours = inf_norm_box(pl, &a, &pl.limits(true, 0.0), &settings);
            assert_eq!(ours.status, full.status, "pose {k}");
            if full.status != Status::Solved {
                infeasible += 1;
                continue;
            }
            let value = |l: [f64; 2]| {
                (0..CABLES)
                    .map(|i| (a[i] + pl.basis[i][0] * l[0] + pl.basis[i][1] * l[1]).abs())
                    .fold(0.0f64, f64::max)
            };
            // Optimal values agree to the LPs' rounding (tensions of order 100).
            let (v_ours, v_full) = (value(ours.lambda), value(full.lambda));
            assert!(
                (v_ours - v_full).abs() <= 1e-7 * v_full.max(1.0),
                "pose {k}: {v_ours} vs {v_full}"
            );
            // Within every limit.
            let f = pl.tensions(ours.lambda);
            assert!((0..CABLES).all(|i| f[i] >= pl.f_min[i] - 1e-6 && f[i] <= pl.f_max[i] + 1e-6));
            if relaxed.status == Status::Solved && ours.lambda == relaxed.lambda {
                kept += 1;
            } else {
                rejected += 1;
            }
        }
    }
    assert!(
        kept > 50 && rejected > 50,
        "kept {kept}, rejected {rejected}, infeasible {infeasible}"
    );
}
