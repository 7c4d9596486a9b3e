//! Every integration test of this crate, in one binary: one link instead of one per file
//! (`autotests = false` in Cargo.toml). `crates/cli/tests/test_binaries.rs` fails when a file
//! of `tests/` is not declared here, so that no test file is silently left out of the run.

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
mod rebuild;
mod relaxation;
mod static_workspace;
mod warm_start;
mod wrench_closure;
mod wrench_feasible;
