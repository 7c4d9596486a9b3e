//! The shipped experiment and robot files: the paper's setup exactly, and the robot file equal
//! to the model's preset (Tables 1–2).

use cablebench_experiment::{load, PoseSetKind};
use cablebench_model::presets::scaled_cogiro;
use std::path::Path;

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

#[test]
fn paper_experiment_is_the_papers_setup() {
    let plan = load(&repo("experiments/paper.yaml")).unwrap();
    assert_eq!(plan.name, "paper");
    assert_eq!(plan.robots.len(), 1);
    assert_eq!(
        plan.robots[0].robot.spec(),
        scaled_cogiro()
            .spec_with_name(plan.robots[0].robot.name())
            .spec()
    );
    let grid = &plan.pose_sets[0];
    assert_eq!(
        (grid.name.as_str(), grid.kind, grid.poses.len()),
        ("grid", PoseSetKind::Box, 204_918)
    );
    let slices: Vec<f64> = plan
        .pose_sets
        .iter()
        .filter_map(|s| match s.kind {
            PoseSetKind::Slice { z } => Some(z),
            _ => None,
        })
        .collect();
    assert_eq!(slices, vec![0.25, 1.25, 2.25]);
    // 11 norms × {none, lower} × {zero, mid}.
    // 44 p-norm variants after the static-workspace test, which every plan starts with.
    assert_eq!(plan.methods.len(), 45);
    assert_eq!(plan.methods[0].id(), "static-workspace");
    let published = plan.published.unwrap();
    assert_eq!(published.static_workspace, Some(71.9));
    assert_eq!(published.methods.len(), 40);
    assert_eq!(published.methods["pnorm-p2-none-zero"].percent, Some(60.3));
    assert_eq!(published.methods["pnorm-pinf-lower-zero"].mu, Some(94.8));
    assert_eq!(plan.tolerance, 1e-6);
}
