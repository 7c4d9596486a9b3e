//! Careless and hostile use of the binary, end to end: each test reproduces one way a
//! newcomer or a hostile input broke a command, lost work or misled, and holds the fix.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Runs the binary in `dir` with `env` set; (exit code, stdout, stderr).
fn cablebench_in(dir: &Path, env: &[(&str, &str)], args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cablebench"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn tiny() -> String {
    repo()
        .join("tests/fixtures/good/tiny.yaml")
        .display()
        .to_string()
}

/// An experiment in `dir` from `text` with the robot paths made absolute.
fn experiment(dir: &Path, name: &str, text: &str) -> String {
    let text = text.replace(
        "../../../experiments/robots/",
        &format!("{}/", repo().join("experiments/robots").display()),
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn the_default_report_folder_follows_the_results_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    for out in ["results/tiny", "results/tiny-sharded"] {
        let (code, _, stderr) = cablebench_in(dir, &[], &["run", &tiny(), "--out", out]);
        assert_eq!(code, 0, "{stderr}");
    }
    let (code, stdout, stderr) = cablebench_in(dir, &[], &["report", "results/tiny"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("reports/tiny"), "{stdout}");
    let first = std::fs::read_to_string(dir.join("reports/tiny/README.md")).unwrap();
    // The second results folder of the same experiment gets its own report folder.
    let (code, stdout, stderr) = cablebench_in(dir, &[], &["report", "results/tiny-sharded"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("reports/tiny-sharded"), "{stdout}");
    assert!(dir.join("reports/tiny-sharded/README.md").is_file());
    let after = std::fs::read_to_string(dir.join("reports/tiny/README.md")).unwrap();
    assert_eq!(first, after, "the first report was replaced");
    // A results folder named `.` falls back to the experiment's name.
    let (code, stdout, stderr) = cablebench_in(&dir.join("results/tiny"), &[], &["report", "."]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("reports/tiny"), "{stdout}");
}

#[test]
fn a_reader_that_closes_the_pipe_ends_every_command_quietly() {
    for args in [
        &["list-methods"][..],
        &["schema"],
        &["list-settings"],
        &["validate", &tiny()],
    ] {
        // The pipe's reading end is closed before the command writes: every write fails.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_cablebench"))
            .args(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[test]
fn shard_auto_names_every_missing_variable_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let env = [
        ("SLURM_ARRAY_TASK_ID", "1"),
        ("SLURM_ARRAY_TASK_COUNT", "2"),
    ];
    let (code, _, stderr) = cablebench_in(tmp.path(), &env, &["run", &tiny(), "--shard", "auto"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX not set"),
        "{stderr}"
    );
    assert!(!tmp.path().join("results").exists());
}

#[test]
fn more_shards_than_poses_are_refused_by_run_as_by_slurm() {
    let tmp = tempfile::tempdir().unwrap();
    let (code, _, stderr) =
        cablebench_in(tmp.path(), &[], &["run", &tiny(), "--shard", "1/1000000"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("at most one shard per pose"), "{stderr}");
    assert!(!tmp.path().join("results").exists());
}

#[test]
fn slurm_refuses_control_characters_and_malformed_times_and_quotes_what_it_prints() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let tiny = tiny();
    let hostile = "short\ntouch pwned\n#";
    for args in [
        vec!["--partition", hostile],
        vec!["--out", "o\nut"],
        vec!["--time", "+1:00:00"],
        vec!["--time", "1:00:00\n#"],
    ] {
        let mut all = vec!["slurm", tiny.as_str(), "--shards", "2"];
        all.extend(args.iter().copied());
        let (code, _, stderr) = cablebench_in(dir, &[], &all);
        assert_ne!(code, 0, "{args:?}");
        assert!(
            stderr.contains("control character") || stderr.contains("expected HH:MM:SS"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    // Nothing was written by any refused call.
    let written: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
    assert!(written.is_empty(), "{written:?}");
    // A results folder with shell metacharacters: the printed commands quote it.
    let out = "o u$(touch x)t";
    let (code, stdout, stderr) = cablebench_in(
        dir,
        &[],
        &[
            "slurm",
            tiny.as_str(),
            "--shards",
            "2",
            "--out",
            out,
            "--time",
            "90:00",
        ],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("jobid=$(sbatch --parsable 'o u$(touch x)t/slurm/run.sbatch')"),
        "{stdout}"
    );
    assert!(
        stdout.contains("sbatch --dependency=afterok:${jobid} 'o u$(touch x)t/slurm/merge.sbatch'"),
        "{stdout}"
    );
    // The time is written in its canonical form.
    let script = std::fs::read_to_string(dir.join(out).join("slurm/run.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --time=01:30:00\n"), "{script}");
    assert!(!dir.join("x").exists());
}

#[test]
fn estimate_quotes_the_slurm_command_it_suggests() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join("tests/fixtures/good/tiny.yaml")).unwrap();
    let file = experiment(tmp.path(), "my sweep $(x).yaml", &text);
    let (code, stdout, stderr) = cablebench_in(
        tmp.path(),
        &[],
        &["estimate", &file, "--task-time", "00:10:00"],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains(&format!("cablebench slurm '{file}' --shards")),
        "{stdout}"
    );
}

#[test]
fn run_checks_its_folder_before_it_prints_an_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("locked");
    // Another process's run holds the folder (this test holds its lock).
    let _lock = cablebench_results::lock_folder(&out).unwrap();
    let paper = repo().join("experiments/paper.yaml").display().to_string();
    let out_s = out.display().to_string();
    let (code, _, stderr) = cablebench_in(tmp.path(), &[], &["run", &paper, "--out", &out_s]);
    assert_ne!(code, 0);
    assert!(stderr.contains("in use"), "{stderr}");
    assert!(!stderr.contains("estimate"), "{stderr}");
}

#[test]
fn perf_report_outside_the_repository_finds_its_history() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("perf").display().to_string();
    let (code, stdout, stderr) = cablebench_in(tmp.path(), &[], &["perf-report", "--out", &out]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(tmp.path().join("perf/README.md").is_file());
    // A history that exists nowhere names what to pass.
    let (code, _, stderr) = cablebench_in(tmp.path(), &[], &["perf-report", "no-such.tsv"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("no-such.tsv"), "{stderr}");
}

#[test]
fn list_methods_marks_required_parameters() {
    let (code, stdout, _) = cablebench_in(&repo(), &[], &["list-methods"]);
    assert_eq!(code, 0);
    let closed_form = stdout
        .split("\nclosed-form\n")
        .nth(1)
        .expect("closed-form is listed");
    let variant = closed_form
        .lines()
        .find(|l| l.trim_start().starts_with("variant:"))
        .unwrap();
    assert!(variant.ends_with("(required)"), "{variant}");
    let pnorm = stdout.split("pnorm\n").nth(1).unwrap();
    let p = pnorm
        .lines()
        .find(|l| l.trim_start().starts_with("p:"))
        .unwrap();
    assert!(p.ends_with("(required)"), "{p}");
}

#[test]
fn a_report_removes_the_staging_folders_an_interrupted_one_left() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (code, _, stderr) = cablebench_in(dir, &[], &["run", &tiny(), "--out", "results/tiny"]);
    assert_eq!(code, 0, "{stderr}");
    let stale = dir.join("reports/tiny/.report.tmp-999999");
    std::fs::create_dir_all(&stale).unwrap();
    std::fs::write(stale.join("README.md"), "stale").unwrap();
    let (code, _, stderr) = cablebench_in(dir, &[], &["report", "results/tiny"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stale.exists(), "the stale staging folder was kept");
}

#[test]
fn an_interrupted_report_leaves_no_staging_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let (code, _, stderr) = cablebench_in(dir, &[], &["run", &tiny(), "--out", "results/tiny"]);
    assert_eq!(code, 0, "{stderr}");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cablebench"))
        .args(["report", "results/tiny"])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // SIGTERM once the report has begun (its staging folder exists), or after it ended.
    let reports = dir.join("reports/tiny");
    let started = std::time::Instant::now();
    while started.elapsed() < std::time::Duration::from_secs(20) {
        let staging = std::fs::read_dir(&reports).ok().is_some_and(|entries| {
            entries
                .flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with(".report.tmp-"))
        });
        if staging || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let _ = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status();
    let _ = child.wait().unwrap();
    let left: Vec<_> = std::fs::read_dir(&reports)
        .map(|entries| {
            entries
                .flatten()
                .filter(|e| e.file_name().to_string_lossy().starts_with(".report.tmp-"))
                .map(|e| e.file_name())
                .collect()
        })
        .unwrap_or_default();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn huge_and_tiny_numbers_are_printed_short_and_ids_are_bounded() {
    let tmp = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(repo().join("tests/fixtures/good/tiny.yaml")).unwrap();
    let tolerance = experiment(
        tmp.path(),
        "tolerance.yaml",
        &format!("{base}tolerance: 8.0e307\n"),
    );
    let (code, _, stderr) = cablebench_in(tmp.path(), &[], &["validate", &tolerance]);
    assert_eq!(code, 2);
    assert!(stderr.contains("found 8e307"), "{stderr}");
    assert!(stderr.len() < 400, "{stderr}");
    // p = 1e308 and twelve long weights: ids short enough to name files.
    let weights = (0..8)
        .map(|i| format!("{}.123456789012345e200", i + 1))
        .collect::<Vec<_>>()
        .join(", ");
    let methods = format!(
        "{base}  - family: pnorm\n    p: 1.0e308\n    constraint: none\n  - family: pnorm\n    p: 2\n    weights: [{weights}]\n"
    );
    let methods = experiment(tmp.path(), "ids.yaml", &methods);
    let (code, _, stderr) = cablebench_in(tmp.path(), &[], &["run", &methods, "--out", "ids"]);
    assert_eq!(code, 0, "{stderr}");
    let manifest = std::fs::read_to_string(tmp.path().join("ids/manifest.json")).unwrap();
    let manifest: serde_json::Value = serde_json::from_str(&manifest).unwrap();
    let ids: Vec<&str> = manifest["methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["id"].as_str().unwrap())
        .collect();
    assert!(ids.contains(&"pnorm-p1e308-none-zero"), "{ids:?}");
    assert!(ids.iter().all(|id| id.len() <= 96), "{ids:?}");
}

#[test]
fn a_byte_order_mark_before_the_first_key_or_in_a_robot_file_is_ignored() {
    let tmp = tempfile::tempdir().unwrap();
    let robot =
        std::fs::read_to_string(repo().join("experiments/robots/cogiro-scaled.yaml")).unwrap();
    let robot_file = tmp.path().join("robot.yaml");
    std::fs::write(&robot_file, format!("\u{feff}{robot}")).unwrap();
    // The first key right after the mark (no comment line first), and the robot with one.
    let text = format!(
        "\u{feff}version: 1\nname: bom\nrobots:\n  - id: r\n    file: {}\npose_sets:\n  - name: few\n    kind: list\n    poses:\n      - {{position: [0, 0, 1]}}\nmethods:\n  - family: pnorm\n    p: 2\n    constraint: lower\n",
        robot_file.display()
    );
    let file = tmp.path().join("bom.yaml");
    std::fs::write(&file, text).unwrap();
    let (code, stdout, stderr) =
        cablebench_in(tmp.path(), &[], &["validate", &file.display().to_string()]);
    assert_eq!(code, 0, "{stdout}{stderr}");
}
