//! Every integration test of this crate, in one binary: one link instead of one per file
//! (`autotests = false` in Cargo.toml). `crates/cli/tests/test_binaries.rs` fails when a file
//! of `tests/` is not declared here, so that no test file is silently left out of the run.

mod batches;
mod cables;
mod common;
mod estimate;
mod external;
mod hostile_documents;
mod hull;
mod neighbours;
mod pose_workspaces;
mod pulleys;
mod shards;
mod summary_outputs;
mod trajectory;
