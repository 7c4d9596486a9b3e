//! The static-workspace test against an independent computation: on robots of redundancy 1, 2
//! and 6 its fast path (polygon or exact simplex) and its general path (a Clarabel LP) agree,
//! and no method ever admits a pose the test puts outside the static workspace.

use crate::common;

use cablebench_model::{presets, Pose, Robot, RobotSpec, Vector3, Vector6};
use cablebench_tda::{is_admissible, static_workspace, FeasibilityPath, REGISTRY};
use common::problem;

/// The scaled CoGiRo with four lower cables from the floor corners (12 cables, redundancy 6),
/// as `experiments/robots/cogiro-scaled-12.yaml`.
fn twelve_cables() -> Robot {
    let mut anchors: Vec<[f64; 3]> = presets::SCALED_COGIRO_ANCHORS.to_vec();
    anchors.extend([
        [-4.6, -1.8, 0.0],
        [-4.6, 1.8, 0.0],
        [4.6, 1.8, 0.0],
        [4.6, -1.8, 0.0],
    ]);
    let mut attachments: Vec<[f64; 3]> = presets::SCALED_COGIRO_ATTACHMENTS.to_vec();
    attachments.extend([
        [-0.25, -0.25, 0.0],
        [-0.25, 0.25, 0.0],
        [0.25, 0.25, 0.0],
        [0.25, -0.25, 0.0],
    ]);
    let v = |p: &[f64; 3]| Vector3::new(p[0], p[1], p[2]);
    Robot::new(RobotSpec {
        name: "twelve".into(),
        anchors: anchors.iter().map(v).collect(),
        attachments: attachments.iter().map(v).collect(),
        mass: 40.0,
        center_of_mass: Vector3::zeros(),
        tension_min: vec![0.0; 12],
        tension_max: vec![200.0; 12],
        gravity: Vector3::new(0.0, 0.0, -1.0),
        external_wrench: Vector6::zeros(),
        inertia: None,
        pulleys: Vec::new(),
        cables: None,
        body: None,
        obstacles: Vec::new(),
    })
    .unwrap()
}

/// Poses of a 0.15 m lattice of the paper's box, every `stride`-th, plus poses where the exact
/// simplex once gave up (it reported "infeasible" at poses with tensions well inside the limits).
fn poses(stride: usize) -> Vec<Pose> {
    let mut out = vec![
        Pose::at(Vector3::new(-3.85, -0.15, 1.95)),
        Pose::at(Vector3::new(-3.85, 0.45, 0.75)),
        Pose::at(Vector3::new(1.7, -0.15, 0.75)),
    ];
    let axis = |lo: f64, hi: f64| {
        let n = ((hi - lo) / 0.15).round() as usize;
        (0..=n).map(move |i| lo + 0.15 * i as f64)
    };
    let mut k = 0;
    for x in axis(-4.6, 4.6) {
        for y in axis(-1.8, 1.8) {
            for z in axis(0.0, 2.5) {
                if k % stride == 0 {
                    out.push(Pose::at(Vector3::new(x, y, z)));
                }
                k += 1;
            }
        }
    }
    out
}

#[test]
fn the_fast_path_agrees_with_the_lp_and_bounds_every_method() {
    let methods: Vec<_> = REGISTRY
        .iter()
        .flat_map(|f| {
            f.conformance_variants()
                .into_iter()
                .map(move |p| f.build(&p).unwrap())
        })
        .filter(|m| !m.id().ends_with("-general"))
        .collect();
    let mut decided = 0;
    for robot in [twelve_cables(), presets::scaled_cogiro()] {
        for pose in poses(37) {
            let p = problem(&robot, &pose);
            let fast = static_workspace(&p, FeasibilityPath::Auto);
            let lp = static_workspace(&p, FeasibilityPath::General);
            assert!(
                fast.status.has_tensions() || fast.status == cablebench_tda::Status::Infeasible,
                "{:?} at {:?}",
                fast.status,
                pose.position
            );
            // The interior-point LP decides clear cases; its verdict must match.
            if lp.status == cablebench_tda::Status::Solved
                || lp.status == cablebench_tda::Status::Infeasible
            {
                assert_eq!(
                    fast.feasible(),
                    lp.feasible(),
                    "{} at {:?}",
                    robot.name(),
                    pose.position
                );
                decided += 1;
            }
            if !fast.feasible() {
                for m in methods
                    .iter()
                    .filter(|m| m.supports(robot.cable_count()).is_ok())
                {
                    let s = m.solve(&p);
                    assert!(
                        !is_admissible(&p, &s),
                        "{} admits {:?} on {}, outside the static workspace",
                        m.id(),
                        pose.position,
                        robot.name()
                    );
                }
            }
        }
    }
    assert!(decided > 100, "only {decided} poses decided by both");
}
