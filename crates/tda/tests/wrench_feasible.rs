//! The wrench-feasible workspace against independent computations: without a wrench set it is
//! the static workspace pose by pose; with a box of wrenches, a pose it accepts holds every
//! wrench sampled inside the box, and a pose it rejects has a vertex that Clarabel's LP (a
//! different algorithm from the polygon and simplex fast path) also finds infeasible.

use crate::common;

use cablebench_tda::solvers::general;
use cablebench_tda::{
    build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue, Problem, Status,
    WrenchSet,
};
use common::{suite, Rng};
use nalgebra::Vector6;

fn variant(solver: &str) -> Box<dyn cablebench_tda::TensionDistribution> {
    build_method(
        "wrench-feasible",
        &ParamMap::from([("solver".to_string(), ParamValue::Text(solver.into()))]),
    )
    .unwrap()
}

/// Feasibility of one wrench by Clarabel's LP.
fn clarabel_feasible(problem: &Problem, w: &Vector6<f64>) -> bool {
    let mut one = problem.clone();
    one.wrench = *w;
    let (status, _) = general::feasibility(&one, problem.tolerance);
    matches!(status, Status::Solved | Status::AlmostSolved)
}

#[test]
fn without_a_wrench_set_it_is_the_static_workspace() {
    let (auto, general) = (variant("auto"), variant("general"));
    for (robot, problems) in suite(40) {
        for problem in &problems {
            let ws = static_workspace(problem, FeasibilityPath::General).feasible();
            for m in [&auto, &general] {
                let s = m.solve(problem);
                assert_eq!(
                    s.status == Status::Solved,
                    ws,
                    "{} on {}",
                    m.id(),
                    robot.name()
                );
                assert_eq!(s.outputs.len(), 1);
            }
        }
    }
}

#[test]
fn with_a_box_of_wrenches_it_holds_every_wrench_inside_and_rejects_with_a_witness() {
    // ±3 force units on each force axis, ±0.5 on each moment axis: 64 vertices.
    let half = [3.0, 3.0, 3.0, 0.5, 0.5, 0.5];
    let mut rng = Rng(99);
    let (auto, general) = (variant("auto"), variant("general"));
    let mut counts = [0usize; 2];
    let mut undecided = 0;
    for (robot, problems) in suite(25) {
        for problem in &problems {
            let vertices: Vec<Vector6<f64>> = (0..64u32)
                .map(|mask| {
                    Vector6::from_fn(|i, _| {
                        let sign = if mask & (1 << i) != 0 { 1.0 } else { -1.0 };
                        problem.wrench[i] + sign * half[i]
                    })
                })
                .collect();
            let boxed = problem
                .clone()
                .with_wrench_set(WrenchSet::points(vertices.clone()).unwrap());
            let s = auto.solve(&boxed);
            let g = general.solve(&boxed);
            // Clarabel's interior point may stop at its iteration limit on an infeasible
            // vertex (statuses `max-iterations`, `numerical-error`): no verdict, counted.
            if matches!(g.status, Status::Solved | Status::Infeasible) {
                assert_eq!(s.status, g.status, "auto and general on {}", robot.name());
            } else {
                undecided += 1;
            }
            if s.status == Status::Solved {
                counts[0] += 1;
                // Inside: random wrenches of the box are feasible (convexity), by Clarabel.
                for _ in 0..5 {
                    let w =
                        Vector6::from_fn(|i, _| problem.wrench[i] + rng.uniform(-half[i], half[i]));
                    assert!(clarabel_feasible(problem, &w), "{}", robot.name());
                }
            } else {
                assert_eq!(s.status, Status::Infeasible);
                counts[1] += 1;
                // Outside: the vertex it stopped at is infeasible for Clarabel too.
                let k = s.outputs[0] as usize;
                assert!(
                    !clarabel_feasible(problem, &vertices[k]),
                    "{}",
                    robot.name()
                );
                // The static workspace contains the wrench-feasible one: the centre may be in.
            }
        }
    }
    assert!(
        counts[0] > 10 && counts[1] > 10,
        "{counts:?} poses in / out"
    );
    assert!(
        undecided * 10 < counts[0] + counts[1],
        "Clarabel undecided on {undecided}"
    );
}

#[test]
fn the_capacity_margins_sign_is_the_wrench_feasible_verdict() {
    // Two algorithms sharing nothing: facets of the available wrench set by hyperplane
    // shifting, against one feasibility test per vertex in tension space. On robots of 7, 8,
    // 10 and 12 cables, with the single required wrench and with a box of wrenches. Ties: the
    // feasibility test relaxes the limits by the tolerance (1e-6), which moves the wrench set by
    // at most Σ|w_i|·1e-6 ≲ 1e-5, so poses with |margin| < 1e-5 are not compared.
    let margin = build_method("capacity-margin", &ParamMap::new()).unwrap();
    let feasible = variant("auto");
    let half = Vector6::new(2.0, 2.0, 2.0, 0.3, 0.3, 0.3);
    let mut compared = [0usize; 2];
    for (robot, problems) in suite(30) {
        for problem in &problems {
            let boxed = WrenchSet::cuboid(problem.wrench, half).unwrap();
            for p in [problem.clone(), problem.clone().with_wrench_set(boxed)] {
                let m = margin.solve(&p);
                let s = m.outputs[0];
                assert!(s.is_finite(), "{}", robot.name());
                if s.abs() < 1e-5 {
                    continue;
                }
                let f = feasible.solve(&p);
                assert_eq!(
                    s > 0.0,
                    f.status == Status::Solved,
                    "{}: margin {s}",
                    robot.name()
                );
                compared[(s > 0.0) as usize] += 1;
            }
        }
    }
    assert!(
        compared[0] > 20 && compared[1] > 20,
        "{compared:?} outside / inside"
    );
}
