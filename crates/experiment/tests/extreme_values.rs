//! Extreme but valid inputs give the right answer, not a silent substitute: a quaternion with
//! huge or tiny components is the rotation it denotes (it once overflowed to the identity),
//! and one beyond the physical range is refused.

use cablebench_experiment::load;
use std::path::Path;

fn plan_with_quaternion(
    q: &str,
) -> Result<cablebench_experiment::Plan, cablebench_experiment::ExperimentError> {
    let dir = tempfile::tempdir().unwrap();
    let robot =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots/cogiro-scaled.yaml");
    let file = dir.path().join("q.yaml");
    std::fs::write(
        &file,
        format!(
            "version: 1\nname: q\nrobots:\n  - id: r\n    file: {}\npose_sets:\n  - name: one\n    kind: list\n    poses:\n      - position: [0.0, 0.0, 1.0]\n        quaternion: {q}\nmethods:\n  - family: pnorm\n    p: 2\n",
            robot.display()
        ),
    )
    .unwrap();
    load(&file)
}

#[test]
fn a_quaternion_with_huge_components_is_the_rotation_it_denotes() {
    // [1, 1, 0, 0] normalized is a rotation of 90° about x; scaling every component by 1e9
    // (the largest magnitude accepted) or by 1e-300 denotes the same rotation. Checked on the
    // axis-angle form: 90°, about x, to rounding.
    for q in [
        "[1.0e9, 1.0e9, 0, 0]",
        "[1.0e-300, 1.0e-300, 0, 0]",
        "[1, 1, 0, 0]",
    ] {
        let plan = plan_with_quaternion(q).unwrap();
        let rotation = plan.pose_sets[0].poses.get(0).orientation;
        let (axis, angle) = rotation.axis_angle().expect("not the identity");
        assert!(
            (angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
            "{q}: angle {angle}"
        );
        assert!((axis.x - 1.0).abs() < 1e-12, "{q}: axis {axis:?}");
    }
}

#[test]
fn components_beyond_the_physical_range_are_refused_not_replaced() {
    let err = plan_with_quaternion("[1.0e308, 1.0e308, 0, 0]")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("magnitude at most 1e9") && err.contains("1e308"),
        "{err}"
    );
    let err = plan_with_quaternion("[0, 0, 0, 0]")
        .unwrap_err()
        .to_string();
    assert!(err.contains("the quaternion is zero"), "{err}");
}
