//! Robots as built, end to end: two robots each solved on its own box only (`pose_sets:` in
//! the robot entry), the geometry the run records for each (exit points over the pulleys), and
//! the report's Robots section (each robot drawn, each box's W_S in 3-D, the robots side by
//! side).

use cablebench_runner::{run, RunOptions, DEFAULT_BATCH_POSES};
use std::path::Path;

#[test]
fn each_robot_runs_on_its_own_box_and_is_drawn() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let plan =
        cablebench_experiment::load(&repo.join("tests/fixtures/good/own-boxes.yaml")).unwrap();
    assert_eq!(plan.pose_count(), 7 * 5 * 4 + 6 * 6 * 5);
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    let manifest = run(
        &plan,
        &RunOptions {
            out_dir: results.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: DEFAULT_BATCH_POSES,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    assert_eq!(manifest.rows, plan.pose_count() * plan.methods.len());
    // Fixed exit points: each cable leaves at its anchor, and is attached at P + m (the
    // reference pose has the identity orientation).
    let paper = &manifest.robots[0];
    let g = paper.geometry.as_ref().unwrap();
    let spec = plan.robots[0].robot.spec();
    for (c, (a, m)) in g
        .cables
        .iter()
        .zip(spec.anchors.iter().zip(&spec.attachments))
    {
        assert_eq!(c.exit, Some([a.x, a.y, a.z]));
        for k in 0..3 {
            assert!((c.attachment[k] - (g.position[k] + m[k])).abs() < 1e-12);
        }
        assert!(c.pulley.is_none());
    }
    assert_eq!(
        paper.pose_sets.as_deref(),
        Some(&["box-paper".to_string()][..])
    );
    // Over a pulley the cable leaves the circle: one radius from its centre, off the anchor.
    let caroca = manifest.robots[1].geometry.as_ref().unwrap();
    for c in &caroca.cables {
        let p = c.pulley.as_ref().unwrap();
        let exit = c.exit.unwrap();
        let dist = |q: &[f64; 3]| {
            (0..3)
                .map(|k| (q[k] - p.center[k]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        assert!((dist(&exit) - 0.045).abs() < 1e-12, "{exit:?}");
        assert!((dist(&c.anchor) - 0.045).abs() < 1e-12);
        assert!(exit != c.anchor);
    }
    assert!(manifest.robots[1]
        .source
        .as_deref()
        .unwrap()
        .contains("CASPR"));
    let report = tmp.path().join("report");
    let written = cablebench_report::generate(&results, &report).unwrap();
    let readme = std::fs::read_to_string(report.join("README.md")).unwrap();
    assert!(readme.contains("## Robots"), "{readme}");
    assert!(readme.contains("### The robots side by side"));
    assert!(readme.contains("| `pnorm-pinf-none-mid` |"));
    for file in [
        "robot-cogiro-scaled.svg",
        "robot-caroca-pulleys.svg",
        "workspace-3d-cogiro-scaled-box-paper.svg",
        "workspace-3d-caroca-pulleys-box-caroca.svg",
    ] {
        assert!(
            written.files.iter().any(|f| f == file),
            "{file} not written"
        );
    }
    // Each robot is compared on its own box, and only there.
    assert!(readme.contains("## Robot `cogiro-scaled`, pose set `box-paper`"));
    assert!(readme.contains("## Robot `caroca-pulleys`, pose set `box-caroca`"));
    assert!(!readme.contains("`cogiro-scaled`, pose set `box-caroca`"));
    assert!(!readme.contains("`caroca-pulleys`, pose set `box-paper`"));
    // The pulleys are drawn: a robot with pulleys has blue circles, one without has none.
    let blue = "stroke=\"#0072B2\"";
    let with = std::fs::read_to_string(report.join("robot-caroca-pulleys.svg")).unwrap();
    let without = std::fs::read_to_string(report.join("robot-cogiro-scaled.svg")).unwrap();
    assert!(
        with.matches(blue).count() >= 8 * 3,
        "pulleys in three views"
    );
    assert_eq!(without.matches(blue).count(), 0);
}
