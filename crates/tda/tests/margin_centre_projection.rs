//! The optimally-safe method, the analytic centre and the projection methods, each held to a
//! relation with an independent computation: the static-workspace test, the barrier's
//! stationarity, and Clarabel's box-limited 2-norm minimizer.

use crate::common;

use cablebench_tda::methods::analytic_centre::nullspace_gradient;
use cablebench_tda::static_workspace::{static_workspace, FeasibilityPath};
use cablebench_tda::{
    build_method, is_admissible, residual, ParamMap, ParamValue, Problem, Status,
};
use common::suite;
use nalgebra::DVector;

fn params(pairs: &[(&str, ParamValue)]) -> ParamMap {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

fn text(t: &str) -> ParamValue {
    ParamValue::Text(t.into())
}

fn inside_limits(problem: &Problem, f: &DVector<f64>, slack: f64) -> bool {
    (0..f.len()).all(|i| f[i] >= problem.f_min[i] - slack && f[i] <= problem.f_max[i] + slack)
}

#[test]
fn the_optimal_margin_is_nonnegative_exactly_on_the_static_workspace() {
    // With α = 1, some f has f_min − tol ≤ f ≤ f_max + tol iff s* ≥ −tol: the static-workspace
    // test (polygon or simplex on the limits alone) decides the same thing without any margin.
    // The margin the method reports is also recomputed from its tensions (at an optimum the
    // tightest limit is at distance s*); tolerance 1e-7 kg, rounding of the simplex.
    let method = build_method(
        "optimally-safe",
        &params(&[("alpha", ParamValue::Number(1.0))]),
    )
    .unwrap();
    let mut compared = (0, 0);
    for (robot, problems) in suite(60) {
        for problem in &problems {
            let s = method.solve(problem);
            assert_eq!(s.status, Status::Solved, "{}", robot.name());
            assert!(residual(problem, &s.tensions) < 1e-6);
            let margin = s.outputs[0];
            let recomputed = (0..s.tensions.len())
                .map(|i| (s.tensions[i] - problem.f_min[i]).min(problem.f_max[i] - s.tensions[i]))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (margin - recomputed).abs() < 1e-7,
                "{margin} vs {recomputed}"
            );
            let tol = problem.tolerance;
            if (margin + tol).abs() < 1e-9 {
                continue; // on the boundary of the relaxed set: either answer is rounding
            }
            let ws = static_workspace(problem, FeasibilityPath::General).feasible();
            assert_eq!(margin >= -tol, ws, "{}: margin {margin}", robot.name());
            assert_eq!(is_admissible(problem, &s), margin >= -tol);
            if ws {
                compared.0 += 1;
            } else {
                compared.1 += 1;
            }
        }
    }
    assert!(
        compared.0 > 50 && compared.1 > 20,
        "{compared:?} poses in / out"
    );
}

#[test]
fn a_larger_alpha_never_increases_the_margin() {
    // s*(α) is non-increasing in α where s* ≥ 0 (a larger weight on the upper margin only
    // tightens f ≤ f_max − α s), and every α gives the same sign of s*.
    let build = |a: f64| {
        build_method(
            "optimally-safe",
            &params(&[("alpha", ParamValue::Number(a))]),
        )
    };
    let (a0, a1, a2) = (
        build(0.0).unwrap(),
        build(1.0).unwrap(),
        build(2.0).unwrap(),
    );
    for (_, problems) in suite(30) {
        for problem in &problems {
            let m: Vec<f64> = [&a0, &a1, &a2]
                .iter()
                .map(|m| m.solve(problem).outputs[0])
                .collect();
            if m[1] >= 1e-9 {
                assert!(m[0] >= m[1] - 1e-7 && m[1] >= m[2] - 1e-7, "{m:?}");
            }
            assert_eq!(m[0] >= -1e-9, m[2] >= -1e-9, "{m:?}");
        }
    }
}

#[test]
fn the_analytic_centre_is_a_stationary_interior_point() {
    // KKT of max Σ log(f − f_min) + log(f_max − f) s.t. W f = w: the barrier's gradient has no
    // component in ker W. Measured relative to Σ (1/g + 1/h), the size its terms can have;
    // 1e-9 is far above Newton's final decrement and far below any non-stationary point.
    let centre = build_method("analytic-centre", &ParamMap::new()).unwrap();
    let safe = build_method("optimally-safe", &ParamMap::new()).unwrap();
    let mut solved = 0;
    for (robot, problems) in suite(60) {
        for problem in &problems {
            let s = centre.solve(problem);
            let margin = safe.solve(problem).outputs[0];
            let tol = problem.tolerance;
            // Statuses follow the phase-one margin, computed here by the optimally-safe method.
            let expected = if margin > tol {
                Status::Solved
            } else if margin >= -tol {
                Status::NoInterior
            } else {
                Status::Infeasible
            };
            assert_eq!(s.status, expected, "{}: margin {margin}", robot.name());
            if s.status != Status::Solved {
                continue;
            }
            assert!(residual(problem, &s.tensions) < 1e-6);
            assert!(inside_limits(problem, &s.tensions, -1e-12), "not interior");
            let grad = nullspace_gradient(problem, &s.tensions).unwrap();
            let size: f64 = (0..s.tensions.len())
                .map(|i| {
                    1.0 / (s.tensions[i] - problem.f_min[i])
                        + 1.0 / (problem.f_max[i] - s.tensions[i])
                })
                .sum();
            assert!(
                grad.amax() <= 1e-9 * size,
                "{}: stationarity residual {} of {size}",
                robot.name(),
                grad.amax()
            );
            solved += 1;
        }
    }
    assert!(solved > 50, "{solved} solved");
}

#[test]
fn dykstra_computes_the_projection_and_alternating_projection_does_not() {
    // The projection of c on the admissible set is the box-limited 2-norm minimizer, here by
    // Clarabel's QP (tensions accurate to ~1e-6 of the 200 kg scale): Dykstra must land on it
    // to 1e-4 kg. Plain alternating projection ends on an admissible point that is, on some
    // poses, clearly elsewhere; and Dykstra needs more than one pass wherever P_B(P_A(c)) is
    // not already the answer (the one-step defect of a peer's implementation).
    let mut far = 0;
    let mut many_steps = 0;
    for reference in ["zero", "mid"] {
        let qp = build_method(
            "pnorm",
            &params(&[
                ("p", ParamValue::Number(2.0)),
                ("constraint", text("box")),
                ("reference", text(reference)),
                ("solver", text("general")),
            ]),
        )
        .unwrap();
        let dykstra = build_method("dykstra", &params(&[("reference", text(reference))])).unwrap();
        let alternating = build_method(
            "alternating-projection",
            &params(&[("reference", text(reference))]),
        )
        .unwrap();
        for (robot, problems) in suite(30) {
            for problem in &problems {
                let (d, a, q) = (
                    dykstra.solve(problem),
                    alternating.solve(problem),
                    qp.solve(problem),
                );
                assert_eq!(
                    d.status.has_tensions(),
                    q.status.has_tensions(),
                    "{}",
                    robot.name()
                );
                assert_eq!(d.status.has_tensions(), a.status.has_tensions());
                if !d.status.has_tensions() {
                    continue;
                }
                for s in [&d, &a] {
                    assert!(residual(problem, &s.tensions) < 1e-6);
                    assert!(inside_limits(problem, &s.tensions, 1e-6));
                }
                let gap = (&d.tensions - &q.tensions).amax();
                assert!(
                    gap < 1e-4,
                    "{} {reference}: Dykstra is {gap} kg from the QP",
                    robot.name()
                );
                let distance = (&a.tensions - &q.tensions).amax();
                // The reported diagnostic is that distance (to the exact fast path's answer).
                assert!(
                    (a.outputs[0] - distance).abs() < 1e-4,
                    "{} vs {distance}",
                    a.outputs[0]
                );
                if distance > 1e-2 {
                    far += 1;
                }
                if d.iterations > 2 {
                    many_steps += 1;
                }
            }
        }
    }
    assert!(
        far >= 5,
        "alternating projection was far from the projection on {far} poses"
    );
    assert!(many_steps > 10, "Dykstra iterated on {many_steps} poses");
}

#[test]
fn projection_answers_meet_the_limits_to_the_problems_tolerance_at_any_force_scale() {
    // The suite scaled by 70 (limits up to 14,000, as the CableRobot Simulator's in newtons):
    // the methods' own tolerance is relative to the largest limit (1e-10 of it, 1.4e-6 here),
    // but a solved answer must be within the limits to the problem's absolute tolerance
    // (1e-6), as the run's assessment checks; before the stop test took the smaller of the
    // two, answers 1.4e-6 outside were stored as almost-solved.
    let mut solved = 0;
    for family in ["dykstra", "alternating-projection"] {
        for reference in ["zero", "mid"] {
            let method = build_method(family, &params(&[("reference", text(reference))])).unwrap();
            for (_, problems) in suite(30) {
                for p in &problems {
                    let f_max: Vec<f64> = p.f_max.iter().map(|v| 70.0 * v).collect();
                    let scaled = Problem::new(
                        p.w.clone(),
                        p.wrench * 70.0,
                        p.f_min.as_slice(),
                        &f_max,
                        p.tolerance,
                    )
                    .unwrap();
                    let s = method.solve(&scaled);
                    if s.status == Status::Solved {
                        assert!(
                            inside_limits(&scaled, &s.tensions, scaled.tolerance),
                            "{family} {reference}: outside the limits by more than {}",
                            scaled.tolerance
                        );
                        solved += 1;
                    }
                }
            }
        }
    }
    assert!(solved > 100, "{solved} solved");
}

#[test]
fn the_barycenters_are_admissible_exactly_on_the_static_workspace_and_centred() {
    // For 7, 8, 10 and 12 cables the feasible set P is a segment, a polygon or a polytope of
    // dimension 4 or 6; both variants return a point of P whenever P is non-empty, which the
    // static-workspace test (run on the general path, Clarabel's LP) decides independently. For 7 cables the answer is P's midpoint:
    // from it, the distance to the nearest limit along +N and along −N, measured on the
    // tensions by ratio tests, is the same (to 1e-9 relative).
    let variants: Vec<_> = ["centroid", "vertex-mean"]
        .iter()
        .map(|v| build_method("barycenter", &params(&[("variant", text(v))])).unwrap())
        .collect();
    let mut checked = [0usize; 4];
    for (robot, problems) in suite(60) {
        let n = robot.cable_count();
        for problem in &problems {
            let ws = static_workspace(problem, FeasibilityPath::General).feasible();
            for m in &variants {
                let s = m.solve(problem);
                assert_eq!(
                    is_admissible(problem, &s),
                    ws,
                    "{} on {}",
                    m.id(),
                    robot.name()
                );
                if !ws || n != 7 {
                    continue;
                }
                let ns = problem.nullspace().unwrap();
                let d = ns.basis.column(0);
                let reach = |sign: f64| {
                    (0..n)
                        .filter_map(|i| {
                            let di = sign * d[i];
                            if di > 1e-14 {
                                Some((problem.f_max[i] - s.tensions[i]) / di)
                            } else if di < -1e-14 {
                                Some((problem.f_min[i] - s.tensions[i]) / di)
                            } else {
                                None
                            }
                        })
                        .fold(f64::INFINITY, f64::min)
                };
                let (up, down) = (reach(1.0), reach(-1.0));
                assert!(
                    (up - down).abs() <= 1e-9 * (1.0 + up.abs()),
                    "{}: {up} vs {down}",
                    m.id()
                );
                assert!((s.outputs[1] - (up + down)).abs() <= 1e-9 * (1.0 + up + down));
            }
            checked[[7, 8, 10, 12].iter().position(|&c| c == n).unwrap()] += 1;
        }
    }
    assert!(checked.iter().all(|&c| c > 20), "{checked:?}");
}
