//! Every integration test of this crate, in one binary: one link instead of one per file
//! (`autotests = false` in Cargo.toml). [`every_test_file_is_a_module`] fails when a file of
//! `tests/` is not declared here, so that no test file is silently left out of the run.

mod capacity_margin;
mod closed_form;
mod common;
mod conformance;
mod external;
mod factorization_time;
mod margin_centre_projection;
mod nearest;
mod paper_poses;
mod pnorm_weights;
mod polytope;
mod pose_workspaces;
mod relaxation;
mod static_workspace;
mod warm_start;
mod wrench_closure;
mod wrench_feasible;

/// Each `tests/NAME.rs` and `tests/NAME/mod.rs` is declared above as `mod NAME;`.
#[test]
fn every_test_file_is_a_module() {
    let declared: Vec<&str> = include_str!("main.rs")
        .lines()
        .filter_map(|line| line.strip_prefix("mod ")?.strip_suffix(';'))
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let mut missing = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("the tests folder") {
        let path = entry.expect("an entry of the tests folder").path();
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        let is_module = match path.is_dir() {
            true => path.join("mod.rs").is_file(),
            false => path.extension().is_some_and(|e| e == "rs") && name != "main",
        };
        if is_module && !declared.contains(&name) {
            missing.push(name.to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "test files not declared in tests/main.rs: {missing:?}"
    );
}
