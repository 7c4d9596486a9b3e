//! Box pose sets crossed with an orientation grid: the poses are every position at every
//! combination of roll, pitch and yaw, in the documented order, each orientation the rotation
//! Rz(yaw) Ry(pitch) Rx(roll) built here from its three elementary rotations (not from the code
//! under test), and bad ranges are refused with the pose set named.

use cablebench_experiment::load;
use cablebench_model::{UnitQuaternion, Vector3};
use std::path::Path;

fn plan_with(pose_set: &str) -> Result<cablebench_experiment::Plan, String> {
    let dir = tempfile::tempdir().unwrap();
    let robot =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots/cogiro-scaled.yaml");
    let file = dir.path().join("o.yaml");
    std::fs::write(
        &file,
        format!(
            "version: 1\nname: o\nrobots:\n  - id: r\n    file: {}\npose_sets:\n{pose_set}methods:\n  - family: pnorm\n    p: 2\n",
            robot.display()
        ),
    )
    .unwrap();
    load(&file).map_err(|e| e.to_string())
}

const BOX: &str = "  - name: sweep\n    kind: box\n    x: {min: 0.0, max: 0.1}\n    y: {min: 0.0, max: 0.0}\n    z: {min: 1.0, max: 1.1}\n    step: 0.1\n";

#[test]
fn every_position_is_solved_at_every_orientation_in_order() {
    let plan = plan_with(&format!(
        "{BOX}    orientations:\n      roll: {{min: -10, max: 10, step: 10}}\n      pitch: {{min: 0, max: 5, count: 2}}\n      yaw: {{min: 30, max: 30}}\n"
    ))
    .unwrap();
    let poses = &plan.pose_sets[0].poses;
    // 2 x-values × 1 y × 2 z × (3 rolls × 2 pitches × 1 yaw).
    assert_eq!(poses.len(), 2 * 2 * 6);
    let mut k = 0;
    for x in [0.0, 0.1] {
        for z in [1.0, 1.1] {
            for roll in [-10.0f64, 0.0, 10.0] {
                for pitch in [0.0f64, 5.0] {
                    let pose = &poses.get(k);
                    assert!(
                        (pose.position - Vector3::new(x, 0.0, z)).norm() < 1e-12,
                        "pose {k}"
                    );
                    let want =
                        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians())
                            * UnitQuaternion::from_axis_angle(
                                &Vector3::y_axis(),
                                pitch.to_radians(),
                            )
                            * UnitQuaternion::from_axis_angle(
                                &Vector3::x_axis(),
                                roll.to_radians(),
                            );
                    let (got, want) = (
                        pose.orientation.to_rotation_matrix().into_inner(),
                        want.to_rotation_matrix().into_inner(),
                    );
                    // Rotation matrices agree to rounding of a few products of cosines.
                    assert!((got - want).amax() < 1e-12, "pose {k}");
                    k += 1;
                }
            }
        }
    }
}

#[test]
fn bad_orientation_grids_are_refused_with_the_pose_set_named() {
    for (grid, expected) in [
        (
            "      roll: {min: 10, max: -10, step: 5}\n",
            "orientations.roll.min = 10 exceeds",
        ),
        (
            "      yaw: {min: 0, max: 90, step: 10, count: 3}\n",
            "both `step` and `count`",
        ),
        (
            "      pitch: {min: 0, max: 90, count: 0}\n",
            "orientations.pitch.count must be at least 1",
        ),
        ("      yaw: {min: 0, max: 90}\n", "needs `step` or `count`"),
        (
            "      yaw: {min: 0, max: 90, step: -5}\n",
            "expected a finite number > 0",
        ),
        (
            "      spin: {min: 0, max: 90, step: 5}\n",
            "unknown field `spin`",
        ),
    ] {
        let err = plan_with(&format!("{BOX}    orientations:\n{grid}")).unwrap_err();
        assert!(err.contains(expected), "{grid}: {err}");
        assert!(err.contains("o.yaml"), "{grid}: the file is named: {err}");
    }
    let both = format!(
        "{BOX}    orientation: {{rpy_deg: [0, 0, 10]}}\n    orientations:\n      yaw: {{min: 0, max: 10, step: 10}}\n"
    );
    let err = plan_with(&both).unwrap_err();
    assert!(
        err.contains("gives `orientation` and `orientations`"),
        "{err}"
    );
}

#[test]
fn an_orientation_sweep_of_the_paper_s_grid_loads_without_building_its_poses() {
    // 123 × 49 × 34 positions (the paper's grid) × 9³ orientations ≈ 149 M poses: a grid is
    // computed from the pose index, so the plan loads at once (a second is a hang; storing
    // the poses would take 8 GB and many seconds).
    let paper = "  - name: sweep\n    kind: box\n    x: {min: -4.6, max: 4.6}\n    y: {min: -1.8, max: 1.8}\n    z: {min: 0.0, max: 2.5}\n    step: 0.075\n";
    let angles = "{min: -20, max: 20, step: 5}";
    let clock = std::time::Instant::now();
    let plan = plan_with(&format!(
        "{paper}    orientations:\n      roll: {angles}\n      pitch: {angles}\n      yaw: {angles}\n"
    ))
    .unwrap();
    assert!(clock.elapsed() < std::time::Duration::from_secs(1));
    let poses = &plan.pose_sets[0].poses;
    // 204,918 positions × 729 orientations.
    assert_eq!(poses.len(), 149_385_222);
    let last = poses.get(poses.len() - 1);
    // The colon convention's last values: min + (count − 1) · step on each axis.
    let expected = Vector3::new(-4.6 + 122.0 * 0.075, -1.8 + 48.0 * 0.075, 33.0 * 0.075);
    assert!(
        (last.position - expected).norm() < 1e-9,
        "{}",
        last.position
    );
    let (roll, pitch, yaw) = last.rpy();
    for angle in [roll, pitch, yaw] {
        assert!((angle - 20f64.to_radians()).abs() < 1e-12);
    }
    // Past the limit: 17³ orientations per position, about 1.0e9 poses, refused from the
    // counts alone.
    let wide = "{min: -40, max: 40, step: 5}";
    let err = plan_with(&format!(
        "{paper}    orientations:\n      roll: {wide}\n      pitch: {wide}\n      yaw: {wide}\n"
    ))
    .unwrap_err();
    assert!(err.contains("1006762134 poses"), "{err}");
}
