//! One fixed workload per method family, for instruction counting under valgrind (the CI
//! performance gate, `.ci/perf-gate`). `workload NAME` runs it once; `workload --list` names them.
//! `CABLEBENCH_WORKLOAD_REPEAT=k` runs it k times: a deliberate slowdown, with which the gate's
//! self-test (`.ci/perf-gate-selftest`) checks that the gate fails.

use cablebench_tda::workloads::{is_general, paper_poses, run, workload_problems, WORKLOADS};

fn main() -> std::process::ExitCode {
    let name = std::env::args().nth(1).unwrap_or_default();
    if name == "--list" || name.is_empty() {
        // Written, not `println!`ed: a reader that stops early (`| grep -q`) closes the pipe,
        // and the list must end quietly then instead of panicking.
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        for (w, _) in WORKLOADS {
            if writeln!(out, "{w}").is_err() {
                break;
            }
        }
        return std::process::ExitCode::SUCCESS;
    }
    // 12 × 6 × 5 = 360 poses; 4 × 3 × 2 = 24 for the general path.
    let poses = if is_general(&name) {
        paper_poses(4, 3, 2)
    } else {
        paper_poses(12, 6, 5)
    };
    let problems = workload_problems(&name, &poses);
    // The factorization in its n-cable form too, made before counting: as a run's per-solve
    // timing leaves the factorization out of every method, a workload counts the method alone.
    for problem in &problems {
        let _ = problem.nullspace();
    }
    let repeat: usize = std::env::var("CABLEBENCH_WORKLOAD_REPEAT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    for _ in 1..repeat {
        let _ = run(&name, &poses, &problems);
    }
    match run(&name, &poses, &problems) {
        Some(checksum) => {
            println!("{name}: {} poses, checksum {checksum}", poses.len());
            std::process::ExitCode::SUCCESS
        }
        None => {
            eprintln!("unknown workload `{name}`; try --list");
            std::process::ExitCode::from(2)
        }
    }
}
