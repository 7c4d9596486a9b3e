//! The `external` family against real plugin processes: the two example plugins (pure
//! Python through the helper, and C with no helper) equal the built-in unconstrained 2-norm,
//! and each way a plugin misbehaves (crash, hang, garbage, a short answer, an unknown status,
//! a wrong protocol version, an error frame, a lie) gives a clear status and note, never a
//! panic, a hang or an admissible wrong answer.

use crate::common;

use cablebench_tda::{
    assess, build_method, checked_status, ParamMap, ParamValue, Problem, Status,
    TensionDistribution,
};
use common::suite;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Tensions of a plugin and of the built-in method agree to this, relative to the largest
/// tension of the pose (both solve the same 6 × 6 system in f64, by different algorithms).
const AGREEMENT_RTOL: f64 = 1e-9;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn external(name: &str, command: &str, timeout: f64) -> Box<dyn TensionDistribution> {
    let text = |t: &str| ParamValue::Text(t.into());
    let params = ParamMap::from([
        ("name".to_string(), text(name)),
        ("command".to_string(), text(command)),
        ("timeout".to_string(), ParamValue::Number(timeout)),
    ]);
    build_method("external", &params).unwrap()
}

fn misbehaving(mode: &str, timeout: f64) -> Box<dyn TensionDistribution> {
    let script = repo().join("crates/tda/tests/plugins/misbehave.py");
    external(
        mode,
        &format!("python3 '{}' {mode}", script.display()),
        timeout,
    )
}

fn builtin_p2() -> Box<dyn TensionDistribution> {
    let text = |t: &str| ParamValue::Text(t.into());
    let params = ParamMap::from([
        ("p".to_string(), ParamValue::Number(2.0)),
        ("constraint".to_string(), text("none")),
        ("reference".to_string(), text("zero")),
    ]);
    build_method("pnorm", &params).unwrap()
}

/// A few full-rank problems of the paper robot and of random robots (8, 10, 12 cables).
fn problems() -> Vec<Problem> {
    suite(4)
        .into_iter()
        .flat_map(|(_, problems)| problems)
        .filter(|p| p.nullspace().is_some())
        .collect()
}

fn assert_agrees(method: &dyn TensionDistribution, problems: &[Problem]) {
    let reference = builtin_p2();
    let refs: Vec<&Problem> = problems.iter().collect();
    let ids: Vec<u64> = (0..refs.len() as u64).collect();
    let answers = method.solve_batch(&refs, &ids);
    assert_eq!(answers.len(), problems.len());
    for (problem, (s, _)) in problems.iter().zip(&answers) {
        let expected = reference.solve(problem);
        assert_eq!(s.status, Status::Solved, "{}", method.id());
        let scale = expected.tensions.amax().max(1.0);
        let gap = (&s.tensions - &expected.tensions).amax();
        assert!(gap <= AGREEMENT_RTOL * scale, "{}: gap {gap}", method.id());
        assert!(s.outputs[0] >= 0.0, "overhead {}", s.outputs[0]);
    }
    assert!(method.notes().is_empty(), "{:?}", method.notes());
}

#[test]
fn the_pure_python_plugin_equals_the_builtin_two_norm() {
    let script = repo().join("plugins/python/p2_stdlib.py");
    let m = external(
        "p2-stdlib",
        &format!("python3 '{}'", script.display()),
        60.0,
    );
    let problems = problems();
    assert!(problems.len() >= 12);
    assert_agrees(m.as_ref(), &problems);
    // A second batch reuses the started process; one pose at a time works too.
    assert_agrees(m.as_ref(), &problems[..3]);
    let one = m.solve(&problems[0]);
    assert_eq!(one.status, Status::Solved);
}

#[test]
fn the_c_plugin_written_without_the_helper_equals_the_builtin_two_norm() {
    let binary = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cablebench-p2-c");
    let source = repo().join("plugins/c/p2.c");
    let built = std::process::Command::new("cc")
        .args(["-O2", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(&binary)
        .arg(&source)
        .arg("-lm")
        .status()
        .expect("a C compiler (cc) is needed to build the example plugin");
    assert!(built.success());
    let m = external("p2-c", &format!("'{}'", binary.display()), 60.0);
    assert_agrees(m.as_ref(), &problems());
}

/// Every pose of a batch from `method` and the note it leaves, with the time it took.
fn failed_batch(method: &dyn TensionDistribution) -> (Vec<Status>, String, Duration) {
    // One robot's poses: the pool of one cable count.
    let problems = problems();
    let n = problems[0].cable_count();
    let refs: Vec<&Problem> = problems
        .iter()
        .filter(|p| p.cable_count() == n)
        .take(3)
        .collect();
    assert_eq!(refs.len(), 3);
    let start = Instant::now();
    let answers = method.solve_batch(&refs, &[0, 1, 2]);
    let took = start.elapsed();
    let notes = method.notes();
    assert_eq!(notes.len(), 1, "{notes:?}");
    (
        answers.into_iter().map(|(s, _)| s.status).collect(),
        notes[0].clone(),
        took,
    )
}

#[test]
fn each_way_a_plugin_fails_is_a_plugin_error_with_a_note_naming_it() {
    for (mode, says) in [
        ("crash-at-hello", "cannot load my model file"),
        ("crash-at-solve", "segmentation fault (pretend)"),
        ("garbage", "magic"),
        ("short", "2 poses"),
        ("bad-status", "status code 42"),
        ("old-version", "protocol version 0"),
        ("error", "licence server is unreachable"),
    ] {
        let m = misbehaving(mode, 20.0);
        let (statuses, note, _) = failed_batch(m.as_ref());
        assert!(
            statuses.iter().all(|&s| s == Status::PluginError),
            "{mode}: {statuses:?}"
        );
        assert!(note.contains(says), "{mode}: {note}");
        assert!(
            note.contains("misbehave.py") && note.contains(m.id()),
            "{note}"
        );
        // The pool gave up: the next batch fails at once, without starting the plugin again.
        let again = Instant::now();
        let (statuses, _, _) = failed_batch(m.as_ref());
        assert!(statuses.iter().all(|&s| s == Status::PluginError));
        assert!(
            again.elapsed() < Duration::from_secs(1),
            "{mode}: {:?}",
            again.elapsed()
        );
    }
}

#[test]
fn a_hanging_plugin_costs_one_timeout_and_is_killed() {
    let m = misbehaving("hang", 1.0);
    let (statuses, note, took) = failed_batch(m.as_ref());
    assert!(statuses.iter().all(|&s| s == Status::PluginError));
    assert!(
        note.contains("within 1 s") && note.contains("killed") && note.contains("3 poses"),
        "{note}"
    );
    // The timeout, then the grace for the killed process (2 s) at most.
    assert!(took < Duration::from_secs(10), "{took:?}");
    let (_, _, again) = failed_batch(m.as_ref());
    assert!(again < Duration::from_secs(1), "{again:?}");
}

#[test]
fn a_lying_plugin_is_a_wrong_answer_never_admissible() {
    let m = misbehaving("lie", 20.0);
    for problem in problems().iter().take(6) {
        let s = m.solve(problem);
        // The plugin claims `solved`; the check of W f = w says otherwise.
        assert_eq!(s.status, Status::Solved);
        let quality = assess(problem, &s);
        assert!(!quality.admissible && quality.residual > 1e-3);
        let stored = checked_status(
            problem,
            m.guarantees(),
            m.broken_claim_status(),
            &s,
            &quality,
        );
        assert_eq!(stored, Status::WrongAnswer);
    }
    assert!(m.notes().is_empty());
}

#[test]
fn a_plugin_printing_on_stdout_through_the_helper_still_works() {
    let m = misbehaving("prints", 20.0);
    assert_agrees(m.as_ref(), &problems()[..4]);
}

#[test]
fn bad_parameters_are_refused_before_anything_starts() {
    let text = |t: &str| ParamValue::Text(t.into());
    let build = |name: &str, command: &str, extra: Option<(&str, ParamValue)>| {
        let mut params = ParamMap::from([
            ("name".to_string(), text(name)),
            ("command".to_string(), text(command)),
        ]);
        if let Some((k, v)) = extra {
            params.insert(k.to_string(), v);
        }
        build_method("external", &params)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    assert!(build("a b", "python3 x.py", None).contains("letters, digits"));
    assert!(build("ok", "no-such-program-xyz --flag", None).contains("not on PATH"));
    assert!(build("ok", "./missing/plugin", None).contains("does not exist"));
    assert!(build("ok", "python3 'unclosed", None).contains("not closed"));
    assert!(build(
        "ok",
        "python3 x.py",
        Some(("timeout", ParamValue::Number(0.0)))
    )
    .contains("seconds > 0"));
    assert!(build(
        "ok",
        "python3 x.py",
        Some(("batch", ParamValue::Number(2.5)))
    )
    .contains("whole number"));
    assert!(build("ok", "  ", None).contains("non-empty"));
}
