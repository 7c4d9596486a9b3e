//! The capacity margin against computations that share nothing with its kernel-based facets:
//! the definition computed directly (each facet's normal as the eigenvector of `W_S W_Sᵀ` for
//! its zero eigenvalue, the support of the available set as a sum of per-column maxima, every
//! vertex of the required set), and the geometric meaning of the number (a single wrench moved
//! by less than its margin stays feasible, by the vertex-wise feasibility test). On the paper
//! robot and random robots of 7, 8, 10 and 12 cables.

use crate::common;

use cablebench_tda::methods::capacity_margin::capacity_margin;
use cablebench_tda::{build_method, ParamMap, Problem, Status, WrenchSet};
use common::{suite, Rng};
use nalgebra::{Matrix6, Vector6};

/// The margin by its definition, every 5-subset of columns and every vertex of `vertices`.
/// A subset is dependent when the second-smallest eigenvalue of `W_S W_Sᵀ` is below 1e-16 of
/// the largest (its columns span fewer than 5 dimensions).
fn by_definition(problem: &Problem, vertices: &[Vector6<f64>]) -> f64 {
    let n = problem.cable_count();
    let w = &problem.w;
    let mut margin = f64::INFINITY;
    for mask in 0u32..1 << n {
        if mask.count_ones() != 5 {
            continue;
        }
        let mut gram = Matrix6::zeros();
        for i in (0..n).filter(|i| mask & (1 << i) != 0) {
            gram += w.column(i) * w.column(i).transpose();
        }
        let eigen = gram.symmetric_eigen();
        let mut order: Vec<usize> = (0..6).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
        if eigen.eigenvalues[order[1]] <= 1e-16 * eigen.eigenvalues[order[5]] {
            continue;
        }
        let c: Vector6<f64> = eigen.eigenvectors.column(order[0]).into_owned();
        for normal in [c, -c] {
            // Support of {W f : f_min ≤ f ≤ f_max} along the normal: each column at its better end.
            let support: f64 = (0..n)
                .map(|i| {
                    let proj = normal.dot(&w.column(i));
                    (proj * problem.f_min[i]).max(proj * problem.f_max[i])
                })
                .sum();
            for v in vertices {
                margin = margin.min(support - normal.dot(v));
            }
        }
    }
    margin
}

fn boxes() -> [Vector6<f64>; 3] {
    [
        Vector6::zeros(),
        Vector6::new(2.0, 2.0, 2.0, 0.3, 0.3, 0.3),
        Vector6::new(6.0, 0.0, 1.5, 0.0, 0.8, 0.1),
    ]
}

#[test]
fn it_equals_the_definition_for_single_wrenches_boxes_and_points() {
    // Tolerance: both are sums of ~n products of tensions (≤ 250) with unit-scale normals,
    // rounded differently: 1e-9 relative to the largest support (~1e3) is far above rounding
    // (~1e-12) and far below any facet-selection error.
    let mut rng = Rng(7);
    let mut checked = 0;
    for (robot, problems) in suite(12) {
        for problem in &problems {
            for half in boxes() {
                let set = WrenchSet::cuboid(problem.wrench, half).unwrap();
                let expected = by_definition(problem, set.vertices());
                let as_box = problem.clone().with_wrench_set(set.clone());
                let got = capacity_margin(&as_box).unwrap();
                assert!(
                    (got - expected).abs() <= 1e-9 * (1.0 + expected.abs()) * 1e3,
                    "{} box {half:?}: {got} vs {expected}",
                    robot.name()
                );
                // The same box given as its vertices takes the point path: same number.
                let points = WrenchSet::points(set.vertices().to_vec()).unwrap();
                let as_points = capacity_margin(&problem.clone().with_wrench_set(points)).unwrap();
                assert!(
                    (as_points - got).abs() <= 1e-9 * (1.0 + got.abs()),
                    "{}: points {as_points} vs box {got}",
                    robot.name()
                );
                checked += 1;
            }
            // A random cloud of points (not a box).
            let cloud: Vec<Vector6<f64>> = (0..9)
                .map(|_| problem.wrench + Vector6::from_fn(|_, _| rng.uniform(-3.0, 3.0)))
                .collect();
            let expected = by_definition(problem, &cloud);
            let set = WrenchSet::points(cloud).unwrap();
            let got = capacity_margin(&problem.clone().with_wrench_set(set)).unwrap();
            assert!(
                (got - expected).abs() <= 1e-9 * (1.0 + expected.abs()) * 1e3,
                "{} cloud: {got} vs {expected}",
                robot.name()
            );
        }
    }
    assert_eq!(checked, 5 * 12 * 3);
}

#[test]
fn a_wrench_moved_by_less_than_its_margin_stays_feasible() {
    // The margin is a distance: every wrench within 0.98·s of a pose's required wrench is
    // feasible (checked by the vertex-wise feasibility test in tension space, along 4,000
    // random unit directions), and it is not a loose bound: some of those directions leave
    // the available set before 1.5·s (a random direction within 48° of the nearest facet's
    // normal does). Tightness to the last digit is the definition test above.
    let margin = build_method("capacity-margin", &ParamMap::new()).unwrap();
    let feasible = build_method("wrench-feasible", &ParamMap::new()).unwrap();
    let mut rng = Rng(31);
    let mut inside = 0;
    for (robot, problems) in suite(10) {
        for problem in &problems {
            let s = margin.solve(problem).outputs[0];
            if s <= 1e-3 {
                continue;
            }
            inside += 1;
            let moved = |u: &Vector6<f64>, scale: f64| {
                let set = WrenchSet::points(vec![problem.wrench + u * scale]).unwrap();
                feasible.solve(&problem.clone().with_wrench_set(set)).status == Status::Solved
            };
            let mut exits = 0;
            for _ in 0..4000 {
                let u = Vector6::from_fn(|_, _| rng.uniform(-1.0, 1.0)).normalize();
                assert!(moved(&u, 0.98 * s), "{}: margin {s}", robot.name());
                exits += !moved(&u, 1.5 * s) as usize;
            }
            assert!(
                exits > 0,
                "{}: nothing leaves at 1.5 s = {}",
                robot.name(),
                1.5 * s
            );
        }
    }
    assert!(inside >= 10, "{inside} poses inside");
}
