//! Records the commit this crate is built from, for the manifest's `build_commit` (absent when
//! the source is not a git checkout), with `-dirty` appended when the workspace's sources
//! differ from that commit: such a binary is not what the commit would build.

use std::process::Command;

fn git(args: &[&str]) -> Option<std::process::Output> {
    Command::new("git").args(args).output().ok()
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"])
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if let Some(commit) = commit {
        // Exit status 1 means the sources differ from HEAD.
        let dirty = git(&[
            "diff",
            "--quiet",
            "HEAD",
            "--",
            "../../crates",
            "../../Cargo.toml",
            "../../Cargo.lock",
        ])
        .is_some_and(|o| o.status.code() == Some(1));
        let suffix = if dirty { "-dirty" } else { "" };
        println!("cargo:rustc-env=CABLEBENCH_BUILD_COMMIT={commit}{suffix}");
    }
    // A new commit moves HEAD or the branch it names; an edit anywhere in the sources may make
    // the build dirty or clean again (cargo scans directories recursively).
    for path in [
        "../../.git/HEAD",
        "../../.git/refs/heads",
        "../../.git/packed-refs",
        "../../crates",
        "../../Cargo.toml",
        "../../Cargo.lock",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
