//! Warm starts: every registered method variant that says it warm-starts gives, started from
//! its previous answer along a path, the answer of a cold solve: same status, and tensions
//! within 1e-7 times the tension limits' scale (Newton's stopping rule leaves ~1e-10 here; a
//! warm start that converged elsewhere, or stopped early, would differ by far more). On the
//! paper robot and random robots of 7, 8, 10 and 12 cables, along paths of small steps (the
//! rate of a controller) and of large ones (where the previous answer is a poor start).

use crate::common;

use cablebench_tda::{build_method, Status, REGISTRY};
use common::{problem, suite, Rng};
use nalgebra::Vector3;

#[test]
fn a_warm_start_gives_the_cold_answer() {
    let mut rng = Rng(5);
    let mut compared = 0usize;
    let mut warm_families = Vec::new();
    for family in REGISTRY {
        for params in family.conformance_variants() {
            let method = build_method(family.name(), &params).unwrap();
            if !method.warm_starts() {
                continue;
            }
            warm_families.push(method.id().to_string());
            for (robot, starts) in suite(1) {
                if method.supports(robot.cable_count()).is_err() {
                    continue;
                }
                let scale = robot.tension_scale();
                for start in &starts {
                    let _ = start;
                    for step in [0.002, 0.05] {
                        let mut pose = common::random_pose(&mut rng, robot.cable_count() != 8);
                        let direction = Vector3::new(
                            rng.uniform(-1.0, 1.0),
                            rng.uniform(-1.0, 1.0),
                            rng.uniform(-0.3, 0.3),
                        )
                        .normalize();
                        let mut previous = method.solve(&problem(&robot, &pose)).tensions;
                        for _ in 0..12 {
                            pose.position += direction * step;
                            let p = problem(&robot, &pose);
                            let cold = method.solve(&p);
                            let warm = method.solve_from(&p, &previous);
                            assert_eq!(
                                warm.status,
                                cold.status,
                                "{} on {}",
                                method.id(),
                                robot.name()
                            );
                            if cold.status == Status::Solved {
                                let gap = (&warm.tensions - &cold.tensions).amax();
                                assert!(
                                    gap <= 1e-7 * scale,
                                    "{} on {}: warm and cold differ by {gap}",
                                    method.id(),
                                    robot.name()
                                );
                                compared += 1;
                            }
                            previous = warm.tensions;
                        }
                    }
                }
            }
        }
    }
    assert!(
        warm_families.iter().any(|m| m.starts_with("pnorm"))
            && warm_families
                .iter()
                .any(|m| m.starts_with("analytic-centre")),
        "{warm_families:?}"
    );
    assert!(compared > 200, "{compared} warm solves compared");
}
