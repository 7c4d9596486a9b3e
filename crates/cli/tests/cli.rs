//! End-to-end tests of the `cablebench` binary: bad-input fixtures, a small run, reading the
//! Parquet files back through polars' reader, determinism and refusal to overwrite.

use polars::prelude::*;
use polars_io::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn cablebench(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cablebench"))
        .args(args)
        .current_dir(repo())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn every_bad_fixture_fails_with_its_stated_message_and_location() {
    let dir = repo().join("tests/fixtures/bad");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .expect("first line states the message");
        let rel = format!(
            "tests/fixtures/bad/{}",
            path.file_name().unwrap().to_string_lossy()
        );
        let (code, _, stderr) = cablebench(&["validate", &rel]);
        assert_eq!(code, 2, "{rel}: exit code {code}, stderr {stderr}");
        assert!(
            stderr.contains(expect),
            "{rel}: expected `{expect}` in\n{stderr}"
        );
        // file:line:column: message
        let line = stderr
            .split(".yaml:")
            .nth(1)
            .and_then(|rest| rest.split(':').next())
            .and_then(|l| l.parse::<usize>().ok());
        assert!(line.is_some(), "{rel}: no line number in {stderr}");
        // A fixture may state the line of the wrong value itself (`# line: N`, second line).
        let stated = text.lines().nth(1).and_then(|l| l.strip_prefix("# line: "));
        if let Some(stated) = stated {
            assert_eq!(
                line,
                stated.parse().ok(),
                "{rel}: located at the wrong line in {stderr}"
            );
        }
        assert!(!stderr.contains("panicked"), "{rel}: {stderr}");
        count += 1;
    }
    assert!(count >= 12);
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

#[test]
fn run_writes_three_files_that_read_back_with_the_right_schema() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tiny");
    let out_s = out.to_str().unwrap();
    let (code, stdout, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out_s,
        "--threads",
        "2",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let poses = read(&out.join("poses.parquet"));
    // 5 × 3 × 3 poses, 5 methods + the static-workspace test.
    assert_eq!(poses.height(), 45 * 6);
    let schema = poses.schema();
    assert_eq!(schema.get("pose_id"), Some(&DataType::UInt32));
    assert_eq!(schema.get("admissible"), Some(&DataType::Boolean));
    for c in 1..=8 {
        let name = format!("tension_{c}");
        assert_eq!(
            schema.get(name.as_str()),
            Some(&DataType::Float64),
            "{name}"
        );
    }
    assert!(schema.get("tension_9").is_none());
    assert_eq!(schema.get("time_ns"), Some(&DataType::UInt64));
    // The barycenter family's declared outputs.
    for name in ["feasible_vertices", "feasible_measure"] {
        assert_eq!(schema.get(name), Some(&DataType::Float64), "{name}");
    }
    // Method parameters live once per method in summary.parquet, not on every row.
    for col in ["objective", "p", "constraint", "reference", "solver"] {
        assert!(schema.get(col).is_none(), "unexpected column {col}");
    }
    for col in [
        "robot",
        "pose_set",
        "x",
        "y",
        "z",
        "roll",
        "pitch",
        "yaw",
        "method",
        "status",
        "mu",
        "residual",
        "iterations",
    ] {
        assert!(schema.get(col).is_some(), "missing column {col}");
    }
    // Solved rows carry 8 finite tensions; static-workspace rows carry none (null).
    let method = poses.column("method").unwrap().str().unwrap();
    let status = poses.column("status").unwrap().str().unwrap();
    let t1 = poses.column("tension_1").unwrap().f64().unwrap();
    for r in 0..poses.height() {
        let (m, st, t) = (method.get(r).unwrap(), status.get(r).unwrap(), t1.get(r));
        if m == "static-workspace" {
            assert!(t.is_none(), "row {r}");
        } else if st == "solved" {
            assert!(t.is_some_and(f64::is_finite), "row {r}");
        }
    }
    assert_eq!(
        poses
            .column("mu")
            .unwrap()
            .f64()
            .unwrap()
            .iter()
            .flatten()
            .filter(|v| v.is_nan())
            .count(),
        0
    );
    let summary = read(&out.join("summary.parquet"));
    assert_eq!(summary.height(), 6);
    // Typed parameter columns: numbers Float64, words String, null where a family lacks one.
    let sschema = summary.schema();
    assert_eq!(sschema.get("p"), Some(&DataType::Float64));
    assert_eq!(sschema.get("constraint"), Some(&DataType::String));
    let p = summary.column("p").unwrap().f64().unwrap();
    assert!(p.iter().any(|v| v == Some(f64::INFINITY)));
    let family = summary.column("family").unwrap().str().unwrap();
    let families: Vec<_> = family.iter().flatten().collect();
    assert_eq!(
        families,
        [
            "static-workspace",
            "pnorm",
            "pnorm",
            "pnorm",
            "pnorm",
            "barycenter"
        ]
    );
    assert_eq!(p.get(0), None, "the static-workspace row has no p");
    assert_eq!(p.get(5), None, "the barycenter row has no p");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["poses"], 45);
    assert_eq!(manifest["rows"], 270);
    assert_eq!(manifest["methods"].as_array().unwrap().len(), 6);
    assert_eq!(manifest["families"][1]["sweep"], "p");
    assert_eq!(manifest["experiment_sha256"].as_str().unwrap().len(), 64);

    // Refuses to overwrite without --force.
    let (code, _, stderr) = cablebench(&["run", "tests/fixtures/good/tiny.yaml", "--out", out_s]);
    assert_eq!(code, 1);
    assert!(stderr.contains("--force"), "{stderr}");

    // Same content on a second run (timing aside), with another thread count.
    let (code, _, _) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out_s,
        "--force",
        "--threads",
        "1",
    ]);
    assert_eq!(code, 0);
    let again = read(&out.join("poses.parquet"));
    let strip = |df: &DataFrame| df.drop("time_ns").unwrap();
    assert!(strip(&poses).equals_missing(&strip(&again)));
}

#[test]
fn an_unwritable_output_folder_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("not-a-folder");
    std::fs::write(&file, b"x").unwrap();
    let out = file.join("results");
    let (code, _, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("cannot write") && stderr.contains("not-a-folder"),
        "{stderr}"
    );
    // The operating system's reason, once.
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
}

#[test]
fn list_methods_and_schema_describe_the_registry() {
    let (code, stdout, _) = cablebench(&["list-methods"]);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("pnorm")
            && stdout.contains("barycenter")
            && stdout.contains("static-workspace")
            && stdout.contains("closed-form")
    );
    let (code, stdout, _) = cablebench(&["schema"]);
    assert_eq!(code, 0);
    let schema: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(schema.to_string().contains("pose_sets"));
}

#[test]
fn the_shipped_experiments_validate() {
    let (code, stdout, stderr) = cablebench(&["validate", "experiments/paper.yaml"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("44 methods") || stdout.contains("44"),
        "{stdout}"
    );
}

#[test]
fn a_folder_in_use_is_refused_and_mixed_files_are_not_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tiny");
    let out_s = out.to_str().unwrap();
    // A run holding the folder (here: its lock, taken by this test) makes a second run fail
    // at once, writing nothing.
    let lock = cablebench_results::lock_folder(&out).unwrap();
    let (code, _, stderr) = cablebench(&["run", "tests/fixtures/good/tiny.yaml", "--out", out_s]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("in use by another cablebench run"),
        "{stderr}"
    );
    assert!(!out.join("manifest.json").exists() && !out.join("poses.parquet").exists());
    drop(lock);
    let (code, _, stderr) = cablebench(&["run", "tests/fixtures/good/tiny.yaml", "--out", out_s]);
    assert_eq!(code, 0, "{stderr}");
    // The manifest vouches for the exact files: sizes and BLAKE3 digests (computed here by the
    // reference crate over the whole file, not by the runner's streaming hasher).
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let files = manifest["files"].as_array().unwrap();
    let names: Vec<&str> = files.iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "poses.parquet",
            "profile.parquet",
            "histograms.parquet",
            "summary.parquet"
        ]
    );
    for f in files {
        let path = out.join(f["name"].as_str().unwrap());
        assert_eq!(f["bytes"], std::fs::metadata(&path).unwrap().len());
        let digest = blake3::hash(&std::fs::read(&path).unwrap())
            .to_hex()
            .to_string();
        assert_eq!(f["blake3"].as_str(), Some(digest.as_str()), "{path:?}");
        assert!(f.get("sha256").is_none());
    }
    let report = tmp.path().join("report");
    let report_s = report.to_str().unwrap();
    let (code, _, stderr) = cablebench(&["report", out_s, "--out", report_s]);
    assert_eq!(code, 0, "{stderr}");
    // Another run's poses.parquet in this folder: the report refuses it.
    let other = tmp.path().join("other");
    let (code, _, _) = cablebench(&[
        "run",
        "tests/fixtures/good/report-fixture.yaml",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    std::fs::copy(other.join("poses.parquet"), out.join("poses.parquet")).unwrap();
    let (code, _, stderr) = cablebench(&["report", out_s, "--out", report_s]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stderr.contains("poses.parquet") && stderr.contains("does not match manifest.json"),
        "{stderr}"
    );
}

#[test]
fn a_tampered_manifest_cannot_send_the_report_outside_its_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tiny");
    let out_s = out.to_str().unwrap();
    let (code, _, _) = cablebench(&["run", "tests/fixtures/good/tiny.yaml", "--out", out_s]);
    assert_eq!(code, 0);
    let path = out.join("manifest.json");
    let mut manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for (field, value) in [("experiment", "../../../escaped"), ("experiment", "a/b")] {
        manifest[field] = serde_json::Value::String(value.into());
        std::fs::write(&path, manifest.to_string()).unwrap();
        // The default report folder would be reports/<experiment>: refused.
        let (code, _, stderr) = cablebench(&["report", out_s]);
        assert_eq!(code, 1, "{stderr}");
        assert!(stderr.contains("not a safe"), "{stderr}");
        // With an explicit folder, the names inside still may not become paths.
        let report = tmp.path().join("report");
        let (code, _, stderr) = cablebench(&["report", out_s, "--out", report.to_str().unwrap()]);
        assert_eq!(code, 1, "{stderr}");
    }
    assert!(!repo().join("../escaped").exists() && !repo().join("reports/a").exists());
}

/// Runs a two-method experiment on the paper robot's 3 × 2 × 2 central grid with `settings`
/// (YAML lines under `settings:`), returning the status counts per method and the manifest.
fn run_with_settings(settings: &str) -> (BTreeMap<(String, String), u32>, serde_json::Value) {
    let tmp = tempfile::tempdir().unwrap();
    let robot = repo().join("experiments/robots/cogiro-scaled.yaml");
    let file = tmp.path().join("settings.yaml");
    std::fs::write(
        &file,
        format!(
            "version: 1\nname: settings\nrobots:\n  - id: cogiro\n    file: {}\npose_sets:\n  - name: grid\n    kind: box\n    x: {{min: -1.0, max: 1.0}}\n    y: {{min: -0.5, max: 0.5}}\n    z: {{min: 0.5, max: 1.5}}\n    step: 1.0\nmethods:\n  - family: pnorm\n    p: 3\n    constraint: lower\n    solver: general\n  - family: closed-form\n    variant: cf\n{settings}",
            robot.display()
        ),
    )
    .unwrap();
    let out = tmp.path().join("out");
    let (code, stdout, stderr) = cablebench(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let poses = read(&out.join("poses.parquet"));
    let (methods, statuses) = (
        poses.column("method").unwrap().str().unwrap().clone(),
        poses.column("status").unwrap().str().unwrap().clone(),
    );
    let mut counts = BTreeMap::new();
    for (m, s) in methods.iter().zip(statuses.iter()) {
        *counts
            .entry((m.unwrap().to_string(), s.unwrap().to_string()))
            .or_insert(0) += 1;
    }
    let manifest =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    (counts, manifest)
}

#[test]
fn experiment_settings_reach_the_solvers_and_the_manifest() {
    let key = |m: &str, s: &str| (m.to_string(), s.to_string());
    // Defaults: of the 3 × 2 × 2 poses Clarabel solves or proves infeasible every one, and the
    // closed form, which exists wherever W has rank 6, solves all.
    let (counts, manifest) = run_with_settings("");
    let general = "pnorm-p3-lower-zero-general";
    let solved = counts.get(&key(general, "solved")).copied().unwrap_or(0);
    let infeasible = counts
        .get(&key(general, "infeasible"))
        .copied()
        .unwrap_or(0);
    assert!(solved > 0 && solved + infeasible == 12, "{counts:?}");
    assert_eq!(counts.get(&key("closed-form-cf", "solved")), Some(&12));
    let setting = |manifest: &serde_json::Value, name: &str| {
        let all = manifest["settings"].as_array().unwrap();
        let s = all.iter().find(|s| s["name"] == name).unwrap();
        (s["value"].as_f64().unwrap(), s["default"].as_f64().unwrap())
    };
    assert_eq!(
        setting(&manifest, "clarabel_max_iterations"),
        (200.0, 200.0)
    );
    assert_eq!(setting(&manifest, "rank_tolerance"), (1e-10, 1e-10));
    assert_eq!(
        manifest["settings"].as_array().unwrap().len(),
        cablebench_tda::Settings::FIELDS.len()
    );
    // One Clarabel iteration cannot converge; a rank threshold of 1 (every diagonal entry of R
    // equal to the largest) declares every pose rank-deficient, for every method.
    let (counts, manifest) =
        run_with_settings("settings:\n  clarabel_max_iterations: 1\n  rank_tolerance: 1.0\n");
    assert_eq!(setting(&manifest, "clarabel_max_iterations"), (1.0, 200.0));
    assert_eq!(
        counts.get(&key("closed-form-cf", "rank-deficient")),
        Some(&12)
    );
    assert_eq!(counts.get(&key(general, "solved")), None, "{counts:?}");
    assert!(
        counts.contains_key(&key(general, "max-iterations")),
        "{counts:?}"
    );
}

/// An experiment in `dir` whose robot entry reads `robot_file`.
fn experiment_reading(dir: &Path, robot_file: &Path) -> PathBuf {
    let file = dir.join("e.yaml");
    std::fs::write(
        &file,
        format!(
            "version: 1\nname: e\nrobots:\n  - id: r\n    file: {}\npose_sets:\n  - name: one\n    kind: list\n    poses:\n      - position: [0.0, 0.0, 1.0]\nmethods:\n  - family: pnorm\n    p: 2\n",
            robot_file.display()
        ),
    )
    .unwrap();
    file
}

#[test]
fn devices_fifos_and_huge_files_are_refused_without_reading_them() {
    let tmp = tempfile::tempdir().unwrap();
    // A character device (endless) and a FIFO (blocks on open): refused from their metadata.
    let fifo = tmp.path().join("fifo.yaml");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    for robot in [Path::new("/dev/zero"), fifo.as_path()] {
        let file = experiment_reading(tmp.path(), robot);
        let (code, _, stderr) = cablebench(&["validate", file.to_str().unwrap()]);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
    // A 17 MB file: refused by size; a 2 MB one-line file: parsed, and the error quoting it
    // is cut to a readable length.
    let huge = tmp.path().join("huge.yaml");
    std::fs::write(&huge, "x".repeat(17 * 1024 * 1024)).unwrap();
    let file = experiment_reading(tmp.path(), &huge);
    let (code, _, stderr) = cablebench(&["validate", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("more than the 16777216"),
        "{}",
        &stderr[..stderr.len().min(500)]
    );
    let line = tmp.path().join("line.yaml");
    std::fs::write(
        &line,
        format!("version: 1\nname: {}\n", "y".repeat(2_000_000)),
    )
    .unwrap();
    let file = experiment_reading(tmp.path(), &line);
    let (code, _, stderr) = cablebench(&["validate", file.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.len() < 2_000, "{} bytes of error", stderr.len());
}

#[test]
fn too_many_threads_is_refused_before_any_folder_is_made() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let (code, _, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "100000",
    ]);
    assert_ne!(code, 0);
    assert!(stderr.contains("at most 1024"), "{stderr}");
    assert!(!out.exists(), "an empty folder was left behind");
}

#[test]
fn a_report_without_poses_parquet_fails_unless_summary_only_is_asked() {
    // The committed report fixture has slice pose sets, drawn from poses.parquet.
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    std::fs::create_dir(&results).unwrap();
    for f in ["manifest.json", "summary.parquet"] {
        std::fs::copy(
            repo().join("tests/fixtures/results/report-fixture").join(f),
            results.join(f),
        )
        .unwrap();
    }
    let out = tmp.path().join("report");
    let args = [
        "report",
        results.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, _, stderr) = cablebench(&args);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("poses.parquet") && stderr.contains("missing"),
        "{stderr}"
    );
    assert!(stderr.contains("--summary-only"), "{stderr}");
    let mut summary_only = args.to_vec();
    summary_only.push("--summary-only");
    let (code, stdout, stderr) = cablebench(&summary_only);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    assert!(
        readme.contains("summary-only report"),
        "the report says what it left out"
    );
    assert!(!std::fs::read_dir(&out).unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with("slice-")));
}

#[test]
fn an_interrupted_run_leaves_no_files_and_stale_temporaries_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    // The paper's experiment on one thread takes several seconds: interrupt it after one.
    let child = Command::new(env!("CARGO_BIN_EXE_cablebench"))
        .args(["run", "experiments/paper.yaml", "--threads", "1", "--out"])
        .arg(&out)
        .current_dir(repo())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "the run finished before the signal"
    );
    assert!(stderr.contains("interrupted"), "{stderr}");
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n != ".cablebench.lock")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    // A temporary a killed run left (SIGKILL cannot be caught) goes with the next run.
    let stale = out.join(".poses.parquet.tmp-999999");
    std::fs::write(&stale, b"partial").unwrap();
    let (code, stdout, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(!stale.exists(), "the stale temporary is still there");
}

#[test]
fn a_report_replaces_the_previous_one_whole_and_keeps_other_files() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    std::fs::create_dir(&out).unwrap();
    // A figure only an earlier report had, and a file of the user's.
    std::fs::write(out.join("slice-gone-robot-z9.svg"), "<svg/>").unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let (code, stdout, stderr) = cablebench(&[
        "report",
        "tests/fixtures/results/report-fixture",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert!(
        !names.iter().any(|n| n == "slice-gone-robot-z9.svg"),
        "{names:?}"
    );
    assert!(names.iter().any(|n| n == "notes.txt"));
    assert!(names.iter().any(|n| n == "README.md"));
    assert!(
        !names.iter().any(|n| n.starts_with(".report.tmp")),
        "{names:?}"
    );
}

#[test]
fn a_report_into_an_unwritable_folder_names_the_path_and_the_reason_once() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("not-a-folder");
    std::fs::write(&file, b"x").unwrap();
    let out = file.join("report");
    let (code, _, stderr) = cablebench(&[
        "report",
        "tests/fixtures/results/report-fixture",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert_eq!(stderr.matches("not-a-folder").count(), 1, "{stderr}");
    assert_eq!(stderr.matches("os error").count(), 1, "{stderr}");
}

#[test]
fn a_byte_order_mark_a_truncated_manifest_and_a_manifest_array_are_handled() {
    let tmp = tempfile::tempdir().unwrap();
    // A UTF-8 byte-order mark before a valid experiment: read as the experiment.
    let text = std::fs::read_to_string(repo().join("tests/fixtures/good/tiny.yaml"))
        .unwrap()
        .replace(
            "../../../experiments/robots/",
            &format!("{}/", repo().join("experiments/robots").display()),
        );
    let bom = tmp.path().join("bom.yaml");
    std::fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let (code, stdout, stderr) = cablebench(&["validate", bom.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    // A truncated manifest and one that is a JSON array: errors naming manifest.json, exit ≠ 0,
    // and no report.
    for (name, manifest) in [
        ("truncated", "{\"experiment\": \"x\", \"host"),
        ("array", "[1, 2]"),
    ] {
        let results = tmp.path().join(name);
        std::fs::create_dir(&results).unwrap();
        std::fs::write(results.join("manifest.json"), manifest).unwrap();
        let out = tmp.path().join(format!("{name}-report"));
        let (code, _, stderr) = cablebench(&[
            "report",
            results.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_ne!(code, 0, "{name}");
        assert!(stderr.contains("manifest.json"), "{name}: {stderr}");
        assert!(
            !out.join("README.md").exists(),
            "{name}: a report was written"
        );
    }
}

#[test]
fn perf_report_draws_each_workload_and_tabulates_its_steps() {
    let tmp = tempfile::tempdir().unwrap();
    let history = tmp.path().join("history.tsv");
    // Three commits; `fast` steps down 10 % at the second, `slow` creeps +2 % then +4 %.
    std::fs::write(
        &history,
        "commit\tdate\tsubject\tworkload\tinstructions\n\
         aaaaaaaaaaaa1\t2026-01-01T00:00:00Z\tfirst\tfast\t1000000\n\
         aaaaaaaaaaaa1\t2026-01-01T00:00:00Z\tfirst\tslow\t1000000\n\
         bbbbbbbbbbbb2\t2026-01-02T00:00:00Z\tsecond\tfast\t900000\n\
         bbbbbbbbbbbb2\t2026-01-02T00:00:00Z\tsecond\tslow\t1020000\n\
         cccccccccccc3\t2026-01-03T00:00:00Z\tthird | pipe\tfast\t900000\n\
         cccccccccccc3\t2026-01-03T00:00:00Z\tthird | pipe\tslow\t1060800\n",
    )
    .unwrap();
    let out = tmp.path().join("performance");
    let (code, stdout, stderr) = cablebench(&[
        "perf-report",
        history.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("5 files"), "{stdout}");
    let readme = std::fs::read_to_string(out.join("README.md")).unwrap();
    // The 10 % drop and the +4 % step are steps; the +2 % change is not.
    assert!(
        readme.contains("| `bbbbbbbbbb` | 2026-01-02 | second | `fast` | -10.00 % |"),
        "{readme}"
    );
    assert!(
        readme.contains("| `cccccccccc` | 2026-01-03 | third \\| pipe | `slow` | +4.00 % |"),
        "{readme}"
    );
    assert!(!readme.contains("+2.00 % |\n"), "{readme}");
    // Latest change and change since the first measurement.
    assert!(readme.contains("| `slow` | 1.00 M (`aaaaaaaaaa`) | 1.02 M | 1.06 M (`cccccccccc`) | +4.00 % | +6.08 % |"), "{readme}");
    for w in ["fast", "slow"] {
        let svg = std::fs::read_to_string(out.join(format!("workload-{w}.svg"))).unwrap();
        assert!(svg.contains("bbbbbbb") || w == "slow", "{w}: no step label");
        assert!(out.join(format!("workload-{w}.png")).is_file());
    }
    // A malformed history: an error naming the file and the line, nothing written.
    std::fs::write(
        &history,
        "commit\tdate\tsubject\tworkload\tinstructions\nx\ty\tz\tw\tmany\n",
    )
    .unwrap();
    let bad = tmp.path().join("bad");
    let (code, _, stderr) = cablebench(&[
        "perf-report",
        history.to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("history.tsv") && stderr.contains("line 2"),
        "{stderr}"
    );
    assert!(!bad.join("README.md").exists());
}

#[test]
fn bench_records_what_it_timed_and_the_report_states_it() {
    let tmp = tempfile::tempdir().unwrap();
    let results = tmp.path().join("results");
    let (code, _, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        results.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let bench = |extra: &[&str]| {
        let mut args = vec![
            "bench",
            "tests/fixtures/good/tiny.yaml",
            "--threads",
            "1",
            "--repeat",
            "3",
            "--record",
            results.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        cablebench(&args)
    };
    let (code, stdout, stderr) = bench(&["--method", "barycenter"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("45 poses x 2 methods"), "{stdout}");
    let (code, stdout, stderr) = bench(&["--method", "static-workspace"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("45 poses x 1 methods"), "{stdout}");
    let record: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(results.join("bench/all_all_barycenter_1t.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        record["methods"],
        serde_json::json!(["static-workspace", "barycenter"])
    );
    assert_eq!(record["poses"], 45);
    assert_eq!(record["solves"], 90);
    assert_eq!(record["runs_seconds"].as_array().unwrap().len(), 3);

    // Unknown names are refused, naming the valid ones, and write nothing.
    let (code, _, stderr) = bench(&["--robot", "nobody"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("no robot `nobody`") && stderr.contains("cogiro"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_dir(results.join("bench")).unwrap().count(), 2);

    let report = tmp.path().join("report");
    let (code, _, stderr) = cablebench(&[
        "report",
        results.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let readme = std::fs::read_to_string(report.join("README.md")).unwrap();
    let section = &readme[readme.find("## Measured speed").expect("a speed section")..];
    let rows: Vec<&str> = section
        .lines()
        .filter(|l| l.starts_with("| `") || l.starts_with("| all"))
        .collect();
    assert_eq!(rows.len(), 2, "{section}");
    assert!(
        rows[0].contains("`barycenter`") && rows[0].contains("| 90 |"),
        "{section}"
    );

    // A record that does not parse stops the report, naming the file.
    std::fs::write(results.join("bench/broken.json"), "{").unwrap();
    let (code, _, stderr) = cablebench(&[
        "report",
        results.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("broken.json") && stderr.contains("not a bench record"),
        "{stderr}"
    );
}

#[test]
fn orientation_workspaces_count_the_positions_admissible_at_every_and_some_orientation() {
    // The report groups rows by their exact position; here positions are recovered another way,
    // from the documented pose order (positions outer, the 9 orientations inner: position =
    // pose_id / 9), and counted from the Parquet file read by polars.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let out_s = out.to_str().unwrap();
    let (code, _, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/orientations.yaml",
        "--out",
        out_s,
    ]);
    assert_eq!(code, 0, "{stderr}");
    let results = cablebench_report::load(&out, false).unwrap();
    assert_eq!(results.orientation_workspaces.len(), 1);
    let ow = &results.orientation_workspaces[0];
    assert_eq!((ow.positions, ow.orientations), (20, 9));
    let df = ParquetReader::new(std::fs::File::open(out.join("poses.parquet")).unwrap())
        .finish()
        .unwrap();
    let method = df.column("method").unwrap().str().unwrap().clone();
    let pose = df
        .column("pose_id")
        .unwrap()
        .cast(&DataType::UInt64)
        .unwrap();
    let pose = pose.u64().unwrap().clone();
    let admissible = df.column("admissible").unwrap().bool().unwrap().clone();
    for (id, every, some) in &ow.methods {
        let mut per_position = [0usize; 20];
        for i in 0..df.height() {
            if method.get(i) == Some(id.as_str()) && admissible.get(i) == Some(true) {
                per_position[pose.get(i).unwrap() as usize / 9] += 1;
            }
        }
        let want_every = per_position.iter().filter(|&&k| k == 9).count();
        let want_some = per_position.iter().filter(|&&k| k > 0).count();
        assert_eq!((*every, *some), (want_every, want_some), "{id}");
    }
    // The grid reaches past the workspace: some positions are admissible at some orientations
    // only, so the two counts differ and the test can tell them apart.
    let (_, every, some) = ow
        .methods
        .iter()
        .find(|m| m.0 == "static-workspace")
        .unwrap();
    assert!(every < some && *some < 20, "every {every}, some {some}");
    // The report shows them, and gives no per-cell volume for the pose set as a whole.
    let report = dir.path().join("report");
    let (code, _, stderr) = cablebench(&["report", out_s, "--out", report.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(report.join("README.md")).unwrap();
    assert!(text.contains("### Orientation workspaces"), "{text}");
    assert!(text.contains("20 positions × 9 orientations"), "{text}");
}

#[test]
fn estimate_counts_the_rows_and_sizes_the_file_a_run_writes() {
    let (code, stdout, stderr) = cablebench(&[
        "estimate",
        "tests/fixtures/good/tiny.yaml",
        "--threads",
        "1",
        "--task-time",
        "00:00:01",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let (code, _, stderr) = cablebench(&[
        "run",
        "tests/fixtures/good/tiny.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    // The row count is exact: the run's manifest says how many rows it wrote.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let rows = manifest["rows"].as_u64().unwrap();
    assert!(
        stdout.contains(&format!(
            "rows of poses.parquet (each robot × pose set it runs, × methods): {rows}\n"
        )),
        "{stdout}"
    );
    // The size is an estimate from 24 sampled poses of 45: within a factor of 2 of the file,
    // and not below it by more than a tenth (it is meant to err high).
    let actual = std::fs::metadata(out.join("poses.parquet")).unwrap().len() as f64;
    let line = stdout
        .lines()
        .find(|l| l.starts_with("poses.parquet: about "))
        .unwrap();
    let number: f64 = line["poses.parquet: about ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let estimated = if line.contains(" kB ") {
        number * 1e3
    } else if line.contains(" MB ") {
        number * 1e6
    } else {
        number
    };
    assert!(
        estimated >= 0.9 * actual && estimated <= 2.0 * actual,
        "estimated {estimated} B, written {actual} B"
    );
    assert!(
        stdout.contains("tasks of 1 s wall time on 1 thread(s) each: 1"),
        "{stdout}"
    );
    // A malformed task time is refused before anything runs.
    for bad in ["1:99", "abc", "0", "1:2:3:4"] {
        let (code, _, stderr) = cablebench(&[
            "estimate",
            "tests/fixtures/good/tiny.yaml",
            "--task-time",
            bad,
        ]);
        assert_ne!(code, 0, "{bad}");
        assert!(
            stderr.contains(&format!("--task-time `{bad}`")),
            "{bad}: {stderr}"
        );
    }
}

/// The cluster workflow by hand: four shards, a merge, a report of the merged folder; a
/// shard's folder is not reportable; `--shard auto` outside a job array says what is missing;
/// `slurm` writes the two scripts and prints the sbatch commands.
#[test]
fn shards_merge_and_report_and_slurm_writes_its_scripts() {
    let dir = tempfile::tempdir().unwrap();
    let results = dir.path().join("r");
    let file = "tests/fixtures/good/sharded.yaml";
    for k in 1..=4 {
        let shard = format!("{k}/4");
        let (code, _, stderr) = cablebench(&[
            "run",
            file,
            "--out",
            results.to_str().unwrap(),
            "--shard",
            &shard,
        ]);
        assert_eq!(code, 0, "{stderr}");
        assert!(results
            .join(format!("shards/{k}-of-4/tallies.json"))
            .is_file());
    }
    let shard_folder = results.join("shards/2-of-4");
    let (code, _, stderr) = cablebench(&["report", shard_folder.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("shard 2 of 4") && stderr.contains("cablebench merge"),
        "{stderr}"
    );
    let (code, stdout, stderr) = cablebench(&["merge", results.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("merged 4 shards"), "{stdout}");
    let report = dir.path().join("report");
    let (code, _, stderr) = cablebench(&[
        "report",
        results.to_str().unwrap(),
        "--out",
        report.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(report.join("README.md")).unwrap();
    assert!(text.contains("merged from 4 shards"), "{text}");
    // The slices come from the shards' poses.
    assert!(std::fs::read_dir(&report)
        .unwrap()
        .flatten()
        .any(|e| e.file_name().to_string_lossy().contains("floor")));
    let (code, _, stderr) = cablebench(&["run", file, "--shard", "auto"]);
    assert_eq!(code, 1);
    assert!(
        stderr.contains("SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_MAX not set"),
        "{stderr}"
    );
    let (code, _, stderr) = cablebench(&["run", file, "--shard", "5/4"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("between 1 and N"), "{stderr}");
    let (code, stdout, stderr) = cablebench(&[
        "slurm",
        file,
        "--shards",
        "4",
        "--out",
        results.to_str().unwrap(),
        "--partition",
        "short",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let run = std::fs::read_to_string(results.join("slurm/run.sbatch")).unwrap();
    assert!(
        run.contains("#SBATCH --array=1-4") && run.contains("--partition=short"),
        "{run}"
    );
    let merge = std::fs::read_to_string(results.join("slurm/merge.sbatch")).unwrap();
    assert!(merge.contains(" merge "), "{merge}");
    assert!(stdout.contains("sbatch --dependency=afterok:"), "{stdout}");
    let (code, _, stderr) = cablebench(&["slurm", file, "--shards", "4", "--time", "soon"]);
    assert_eq!(code, 1);
    assert!(stderr.contains("--time"), "{stderr}");
}
