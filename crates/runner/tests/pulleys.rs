//! Every registered family runs on a robot with swivel pulleys: the shipped pulley robot on a
//! coarse grid, every variant each family's conformance suite uses. Each row is judged against
//! the pulley model's wrench matrix computed here (an admissible row's tensions balance the
//! required wrench with that W, within the tolerance), and the poses outside the pulley model
//! are `invalid-pose` for every method alike.

use crate::common::run_and_read_poses;
use cablebench_model::{required_wrench, wrench_matrix, Pose, UnitQuaternion, Vector3};
use polars::prelude::*;
use std::path::Path;

#[test]
fn every_family_runs_on_a_robot_with_pulleys() {
    let tmp = tempfile::tempdir().unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let text = format!(
        "version: 1
name: pulley-families
robots:
  - id: pulleys
    file: {}/cogiro-scaled-pulleys.yaml
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.6, max: 4.6}}
    y: {{min: -1.8, max: 1.8}}
    z: {{min: 0.0, max: 2.5}}
    step: 0.75
methods:
  - family: pnorm
    p: 2
",
        robots.display()
    );
    let file = tmp.path().join("pulley-families.yaml");
    std::fs::write(&file, text).unwrap();
    let mut plan = cablebench_experiment::load(&file).unwrap();
    plan.methods.clear();
    for family in cablebench_tda::REGISTRY {
        for params in family.conformance_variants() {
            let m = family.build(&params).unwrap();
            if !plan.methods.iter().any(|x| x.id() == m.id()) {
                plan.methods.push(m);
            }
        }
    }
    let families: std::collections::BTreeSet<&str> =
        plan.methods.iter().map(|m| m.meta().family.name).collect();
    assert_eq!(families.len(), cablebench_tda::REGISTRY.len());
    let out = tmp.path().join("out");
    let df = run_and_read_poses(&plan, &out, 64);
    let robot = &plan.robots[0].robot;
    let n = robot.cable_count();
    let col = |name: &str| df.column(name).unwrap().clone();
    let (x, y, z) = (col("x"), col("y"), col("z"));
    let (status, admissible, method) = (col("status"), col("admissible"), col("method"));
    let tensions: Vec<Column> = (1..=n).map(|c| col(&format!("tension_{c}"))).collect();
    let mut checked = 0;
    for r in 0..df.height() {
        let position = Vector3::new(
            x.f64().unwrap().get(r).unwrap(),
            y.f64().unwrap().get(r).unwrap(),
            z.f64().unwrap().get(r).unwrap(),
        );
        let pose = Pose {
            position,
            orientation: UnitQuaternion::identity(),
        };
        let status = status.str().unwrap().get(r).unwrap();
        let Ok(w) = wrench_matrix(robot, &pose) else {
            // Outside the pulley model: every method's row says so.
            assert_eq!(status, "invalid-pose", "row {r}");
            continue;
        };
        assert_ne!(status, "invalid-pose", "row {r}");
        let is_distribution = plan
            .methods
            .iter()
            .find(|m| Some(m.id()) == method.str().unwrap().get(r))
            .is_some_and(|m| m.meta().family.role == cablebench_tda::FamilyRole::Distribution);
        if is_distribution && admissible.bool().unwrap().get(r) == Some(true) {
            let f = nalgebra::DVector::from_iterator(
                n,
                tensions.iter().map(|c| c.f64().unwrap().get(r).unwrap()),
            );
            let residual = (&w * f - required_wrench(robot, &pose)).norm();
            // The runner's admissibility tolerance is 1e-6 (relative to the load, 40).
            assert!(residual < 1e-4, "row {r}: residual {residual}");
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} admissible rows checked");
}
