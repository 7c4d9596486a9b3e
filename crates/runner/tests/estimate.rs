//! The pre-run estimate: one entry per result column in plan order, each counting every pose
//! it will solve, from a sample no larger than asked for. (Its times are measurements, so only
//! their presence is checked here; their accuracy is a benchmark's business.)

use cablebench_runner::{estimate, method_ids};
use std::path::Path;

#[test]
fn the_estimate_covers_every_method_and_every_pose_from_a_bounded_sample() {
    let plan =
        cablebench_experiment::load(Path::new("../../tests/fixtures/good/tiny.yaml")).unwrap();
    let poses = plan.pose_count();
    for per_set in [1, 10, 1000] {
        let e = estimate(&plan, per_set);
        let ids: Vec<String> = e.methods.iter().map(|m| m.method.clone()).collect();
        assert_eq!(ids, method_ids(&plan));
        assert_eq!(e.sampled_poses, per_set.min(poses));
        for m in &e.methods {
            assert_eq!(m.poses, poses, "{}", m.method);
            assert!(!m.time.is_zero(), "{}: no time measured", m.method);
        }
        assert_eq!(e.total(), e.methods.iter().map(|m| m.time).sum());
        let slowest = e.slowest();
        assert!(slowest.windows(2).all(|w| w[0].time >= w[1].time));
    }
}

/// Methods whose sampled poses iterate to their limit, or far beyond the median, are flagged
/// as heavy-tailed with their iteration counts and time per iteration; closed forms are not.
#[test]
fn iteration_limits_in_the_sample_flag_a_heavy_tail() {
    let robots = std::fs::canonicalize("../../experiments/robots").unwrap();
    let text = format!(
        "version: 1
name: tails
robots:
  - id: cogiro
    file: {}/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.0, max: 4.0}}
    y: {{min: -1.5, max: 1.5}}
    z: {{min: 0.2, max: 2.2}}
    step: 0.5
methods:
  - family: pnorm
    p: 2
    constraint: none
  - family: dykstra
    reference: zero
    iteration_limit: 3
",
        robots.display()
    );
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("tails.yaml");
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let e = estimate(&plan, 24);
    let cost = |id: &str| e.methods.iter().find(|m| m.method == id).unwrap();
    let dykstra = plan
        .methods
        .iter()
        .find(|m| m.meta().family.name == "dykstra")
        .unwrap();
    let dykstra = cost(dykstra.id());
    assert!(dykstra.at_limit > 0, "{dykstra:?}");
    assert!(dykstra.heavy_tailed());
    // At least the limit (infeasible poses report the feasibility test's pivots instead).
    assert!(dykstra.iterations.1 >= 3, "{dykstra:?}");
    assert!(dykstra.per_iteration.is_some());
    let closed = cost("pnorm-p2-none-zero");
    assert!(!closed.heavy_tailed(), "{closed:?}");
    assert_eq!((closed.iterations, closed.at_limit), ((0, 0), 0));
}
