//! `cablebench init` on every shipped robot: the starter experiment loads, names every family
//! the robot runs (the others with the reason they are left out), and, on a small grid, runs
//! and reports with a recommendation, a slice and a trajectory section. A second `init` to the
//! same file is refused without `--force`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn cablebench(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cablebench"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn every_shipped_robot_gets_a_starter_that_loads_and_names_every_family() {
    let dir = tempfile::tempdir().unwrap();
    let robots = repo().join("experiments/robots");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&robots)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10);
    for robot in files {
        let out = dir.path().join(format!(
            "{}.yaml",
            robot.file_stem().unwrap().to_string_lossy()
        ));
        let (ok, _, err) = cablebench(&[
            "init",
            robot.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--poses",
            "2000",
        ]);
        assert!(ok, "{}: {err}", robot.display());
        let text = std::fs::read_to_string(&out).unwrap();
        // Every registered family but the always-run test is either run or said to be left out.
        for family in cablebench_tda::REGISTRY.iter().map(|f| f.name()) {
            if family == "static-workspace" {
                continue;
            }
            assert!(
                text.contains(&format!("family: {family}"))
                    || text.contains(&format!("# {family}: left out")),
                "{}: {family} missing from\n{text}",
                robot.display()
            );
        }
        let (ok, _, err) = cablebench(&["validate", out.to_str().unwrap()]);
        assert!(ok, "{}: {err}", robot.display());
    }
}

#[test]
fn a_starter_runs_and_reports_every_section() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("starter.yaml");
    let robot = repo().join("experiments/robots/cogiro-scaled.yaml");
    let (ok, said, err) = cablebench(&[
        "init",
        robot.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--poses",
        "300",
    ]);
    assert!(ok, "{err}");
    assert!(said.contains("next: cablebench run"), "{said}");
    // A second init would overwrite it: refused.
    let (again, _, err) = cablebench(&[
        "init",
        robot.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!again && err.contains("--force"), "{err}");
    let results = dir.path().join("results");
    let (ok, _, err) = cablebench(&[
        "run",
        out.to_str().unwrap(),
        "--out",
        results.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert!(ok, "{err}");
    let report = dir.path().join("report");
    let (ok, _, err) = cablebench(&[
        "report",
        results.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(report.join("README.md")).unwrap();
    for section in [
        "## Which method to run",
        "continuity (tension jumps)",
        "## Workspace slices",
        "Trajectories",
    ] {
        assert!(text.contains(section), "the report lacks `{section}`");
    }
}

#[test]
fn the_readme_states_the_defaults() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let (ok, help, _) = cablebench(&["init", "--help"]);
    assert!(ok && help.contains("[default: 50000]"), "{help}");
    assert!(readme.contains("(about 50,000 poses, `--poses N`)"));
    // The move's rates, as the starter writes them.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.yaml");
    let robot = repo().join("experiments/robots/cogiro.yaml");
    let (ok, _, err) = cablebench(&[
        "init",
        robot.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .contains("rate: [250, 500]"));
    assert!(readme.contains("a straight move at 250 and 500 Hz"));
}
