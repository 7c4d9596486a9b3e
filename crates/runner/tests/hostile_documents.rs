//! Property test of hostile input: random experiment documents, valid ones and mutations of
//! them (lines dropped, duplicated or swapped, values replaced by extreme numbers, junk or
//! other types), must never make `load` panic or hang, and every document `load` accepts must
//! run on a few poses without a panic, some of them also as two shards that merge. The
//! template has every section of the format: robot files and inline robots, grids, lists,
//! a trajectory at two rates with warm starts, weights, a wrench set, settings and `outputs:`. Fixed seed and a bounded number of cases, so CI is
//! reproducible.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::Path;
use std::time::{Duration, Instant};

/// The valid document the mutations start from: every section of the format.
fn template(robot: &Path) -> Vec<String> {
    format!(
        "version: 1
name: hostile
robots:
  - id: r
    file: {}
    mass: 40
    tension_min: 0
    tension_max: 200
  - id: inline
    inline:
      version: 1
      name: inline robot
      anchors: [[-4, -2, 3], [4, -2, 3], [4, 2, 3], [-4, 2, 3], [-4, -2, 3.2], [4, -2, 3.2], [4, 2, 3.2], [-4, 2, 3.2]]
      attachments: [[-0.2, -0.2, 0], [0.2, -0.2, 0], [0.2, 0.2, 0], [-0.2, 0.2, 0], [-0.2, -0.2, 0.3], [0.2, -0.2, 0.3], [0.2, 0.2, 0.3], [-0.2, 0.2, 0.3]]
      mass: 40
      tension_min: 0
      tension_max: 200
pose_sets:
  - name: grid
    kind: box
    x: {{min: -1.0, max: 1.0}}
    y: {{min: -0.5, max: 0.5}}
    z: {{min: 0.5, max: 1.5}}
    step: 0.5
    convention: colon
  - name: slice
    kind: slice
    x: {{min: -1.0, max: 1.0}}
    y: {{min: -0.5, max: 0.5}}
    z: 1.0
    step: 0.5
  - name: few
    kind: list
    poses:
      - position: [0, 0, 1]
        rpy_deg: [0, 0, 10]
      - position: [0.5, 0, 1]
        quaternion: [1, 0, 0.1, 0]
  - name: move
    kind: trajectory
    interpolation: quintic
    rate: [20, 40]
    warm_start: true
    waypoints:
      - {{t: 0.0, position: [-0.5, 0.0, 1.0]}}
      - {{t: 0.2, position: [0.5, 0.2, 1.2], rpy_deg: [0, 0, 5]}}
methods:
  - family: pnorm
    p: [2, inf]
    constraint: [none, lower]
  - family: pnorm
    p: 4
    constraint: box
    weights: [1, 2, 1, 2, 1, 2, 1, 2]
  - family: closed-form
    variant: [cf, icf]
  - family: optimally-safe
  - family: barycenter
  - family: wrench-feasible
wrench_set:
  kind: box
  half_widths: [1, 1, 1, 0.1, 0.1, 0.1]
settings:
  newton_max_iterations: 50
tolerance: 1.0e-6
outputs:
  per_pose: all
  admissibility: true
",
        robot.display()
    )
    .lines()
    .map(String::from)
    .collect()
}

/// Values a hostile user puts where a number or a word is expected.
const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-300",
    ".nan",
    ".inf",
    "-.inf",
    "1e9",
    "1.0e10",
    "~",
    "[]",
    "{}",
    "[1, 2]",
    "\"\"",
    "yes",
    "pnorm",
    "inf",
    "999999999999999999999",
    "-0",
    "0.0001",
    "\"../../etc\"",
    "a/b",
    "[[0, 0, 0]]",
    "&a 1",
    "*a",
    "!!binary aGVsbG8=",
    "'\u{feff}x'",
];

#[derive(Debug, Clone)]
enum Mutation {
    Drop(usize),
    Duplicate(usize),
    Swap(usize, usize),
    /// Replace the value after the first `:` of a line.
    Value(usize, usize),
    /// Insert a junk line.
    Junk(usize, String),
    Indent(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Drop),
        any::<usize>().prop_map(Mutation::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
        (any::<usize>(), 0..VALUES.len()).prop_map(|(a, v)| Mutation::Value(a, v)),
        (any::<usize>(), "[ -~]{0,40}").prop_map(|(a, s)| Mutation::Junk(a, s)),
        (any::<usize>(), 0usize..6).prop_map(|(a, k)| Mutation::Indent(a, k)),
    ]
}

fn apply(lines: &mut Vec<String>, m: &Mutation) {
    let n = lines.len().max(1);
    match m {
        Mutation::Drop(i) if !lines.is_empty() => {
            lines.remove(i % n);
        }
        Mutation::Duplicate(i) if !lines.is_empty() => {
            let line = lines[i % n].clone();
            lines.insert(i % n, line);
        }
        Mutation::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
        Mutation::Value(i, v) if !lines.is_empty() => {
            let line = &mut lines[i % n];
            if let Some(k) = line.find(": ") {
                line.truncate(k + 2);
                line.push_str(VALUES[*v]);
            }
        }
        Mutation::Junk(i, s) => lines.insert(i % (lines.len() + 1), s.clone()),
        Mutation::Indent(i, k) if !lines.is_empty() => {
            let line = &mut lines[i % n];
            *line = format!("{}{}", " ".repeat(*k), line.trim_start());
        }
        _ => {}
    }
}

#[test]
fn random_documents_never_panic_and_accepted_ones_run() {
    let robot =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots/cogiro-scaled.yaml");
    let base = template(&robot);
    let tmp = tempfile::tempdir().unwrap();
    // The template itself is valid: the mutations start from a document that runs.
    let template_file = tmp.path().join("template.yaml");
    std::fs::write(&template_file, base.join("\n")).unwrap();
    if let Err(e) = cablebench_experiment::load(&template_file) {
        panic!("the template does not load: {e}");
    }
    let config = Config {
        cases: 300,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let accepted = std::cell::Cell::new(0u32);
    let case = std::cell::Cell::new(0u32);
    runner
        .run(&proptest::collection::vec(mutation(), 0..6), |mutations| {
            let mut lines = base.clone();
            for m in &mutations {
                apply(&mut lines, m);
            }
            let k = case.get();
            case.set(k + 1);
            let file = tmp.path().join(format!("case-{k}.yaml"));
            std::fs::write(&file, lines.join("\n")).unwrap();
            let clock = Instant::now();
            let loaded = cablebench_experiment::load(&file);
            // Loading is arithmetic on a small document: a second is a hang.
            prop_assert!(
                clock.elapsed() < Duration::from_secs(2),
                "load took {:?}",
                clock.elapsed()
            );
            if let Ok(mut plan) = loaded {
                accepted.set(accepted.get() + 1);
                for set in &mut plan.pose_sets {
                    set.poses.truncate(3);
                }
                let options = cablebench_runner::RunOptions {
                    out_dir: tmp.path().join(format!("out-{k}")),
                    threads: 1,
                    force: false,
                    progress: false,
                    batch_poses: 2,
                    cancel: None,
                    shard: None,
                };
                cablebench_runner::run(&plan, &options).map_err(|e| {
                    TestCaseError::fail(format!("an accepted document failed to run: {e}"))
                })?;
                // Every fourth accepted document also runs as two shards and merges.
                if accepted.get() % 4 == 1 && plan.pose_count() >= 2 {
                    let dir = tmp.path().join(format!("sharded-{k}"));
                    for index in 1..=2 {
                        let shard = cablebench_experiment::Shard::new(index, 2).unwrap();
                        let shard_options = cablebench_runner::RunOptions {
                            out_dir: dir.join("shards").join(shard.folder_name()),
                            shard: Some(shard),
                            ..options.clone()
                        };
                        cablebench_runner::run(&plan, &shard_options).map_err(|e| {
                            TestCaseError::fail(format!(
                                "a shard of an accepted document failed: {e}"
                            ))
                        })?;
                    }
                    cablebench_runner::merge(&plan, &dir, false).map_err(|e| {
                        TestCaseError::fail(format!("its shards did not merge: {e}"))
                    })?;
                }
            }
            Ok(())
        })
        .unwrap();
    // The mutations keep a fair share of documents valid, so the run half is exercised too.
    assert!(
        accepted.get() > 20,
        "only {} documents were accepted",
        accepted.get()
    );
}
