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
