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

/// Every shipped robot file names where its numbers come from, and loads.
#[test]
fn every_shipped_robot_has_a_source_and_loads() {
    let dir = repo("experiments/robots");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let robot = cablebench_experiment::read_robot(serde_yaml::Deserializer::from_str(&text))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let source = robot.source.unwrap_or_default();
        assert!(
            source.trim().len() > 20,
            "{}: no `source:` naming where its numbers come from",
            path.display()
        );
        count += 1;
    }
    assert!(count >= 12, "{count} robot files");
}

/// The published robots: six or more machines besides the paper's robot, each solved on its
/// own box only, every family on every robot; the values transcribed from CASPR's files hold
/// (spot checks against the source, by cable).
#[test]
fn published_robots_each_run_on_their_own_box() {
    let plan = load(&repo("experiments/published-robots.yaml")).unwrap();
    assert!(plan.robots.len() >= 7, "{} robots", plan.robots.len());
    let blocks: Vec<(String, String)> = plan
        .blocks()
        .map(|(r, s)| (r.id.clone(), s.name.clone()))
        .collect();
    assert_eq!(blocks.len(), plan.robots.len());
    for (robot, set) in &blocks {
        assert_eq!(set, &format!("box-{robot}"));
    }
    assert_eq!(
        plan.pose_count(),
        plan.robots.len() * 20 * 20 * 16,
        "each robot on its own 20 x 20 x 16 box"
    );
    let families: std::collections::BTreeSet<&str> =
        plan.methods.iter().map(|m| m.meta().family.name).collect();
    // `external` runs a program the user brings: experiments/external-methods.yaml has it.
    for family in cablebench_tda::REGISTRY
        .iter()
        .filter(|f| f.name() != "external")
    {
        assert!(
            families.contains(family.name()),
            "{} missing",
            family.name()
        );
    }
    let robot = |id: &str| &plan.robots.iter().find(|r| r.id == id).unwrap().robot;
    let cogiro = robot("cogiro").spec();
    assert_eq!(cogiro.anchors[5].as_slice(), &[7.5208, 5.0851, 5.42]);
    assert_eq!(cogiro.attachments[1].as_slice(), &[-0.5097, 0.3508, 0.9976]);
    assert_eq!((cogiro.mass, cogiro.tension_max[0]), (91.058, 5000.0));
    let caroca = robot("caroca-pulleys").spec();
    assert!(caroca
        .pulleys
        .iter()
        .all(|p| p.is_some_and(|p| p.radius == 0.045)));
    assert_eq!(caroca.anchors[6].as_slice(), &[1.359, 3.159, 3.221]);
    assert_eq!(robot("segesta").cable_count(), 10);
    assert_eq!(
        robot("nist-robocrane").tension_max(),
        &[1000.0, 5000.0, 1000.0, 5000.0, 5000.0, 5000.0]
    );
}

/// The README names every published robot of `published-robots.yaml` and says how many there
/// are: a robot added to the experiment without the README fails here.
#[test]
fn the_readme_lists_the_published_robots() {
    let plan = load(&repo("experiments/published-robots.yaml")).unwrap();
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let text = std::fs::read_to_string(repo("experiments/published-robots.yaml")).unwrap();
    let files: Vec<&str> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("file: robots/"))
        .filter(|f| !f.starts_with("cogiro-scaled"))
        .collect();
    assert_eq!(files.len() + 1, plan.robots.len());
    for file in &files {
        assert!(
            readme.contains(&format!("`{file}`")),
            "README lacks `{file}`"
        );
    }
    let words = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    let said = format!("on {} published machines", words[files.len()]);
    assert!(readme.contains(&said), "README lacks \"{said}\"");
}
