//! External methods in a whole run: a plugin's rows equal the built-in method's pose by pose,
//! a lying plugin's rows are `wrong-answer` and never admissible, a crashing plugin's rows
//! are `plugin-error`, and neither disturbs the other methods' rows or the files written.

use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::{Path, PathBuf};

/// The pure-Python plugin's tensions agree with the built-in 2-norm to this (kg; the paper
/// robot's tensions are at most a few hundred kg, both solve in f64).
const AGREEMENT_TOL: f64 = 1e-9;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn experiment(dir: &Path) -> PathBuf {
    let repo = repo();
    let misbehave = repo.join("crates/tda/tests/plugins/misbehave.py");
    let text = format!(
        r#"version: 1
name: external-run
robots:
  - id: cogiro
    file: '{robot}'
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.5, max: 4.5}}
    y: {{min: -1.5, max: 1.5}}
    z: {{min: 0.0, max: 2.5}}
    step: 0.5
    convention: colon
methods:
  - family: pnorm
    p: 2
    constraint: none
    reference: zero
  - family: external
    name: stdlib
    command: python3 '{stdlib}'
    batch: 50
  - family: external
    name: liar
    command: python3 '{misbehave}' lie
  - family: external
    name: crasher
    command: python3 '{misbehave}' crash-at-solve
"#,
        robot = repo.join("experiments/robots/cogiro-scaled.yaml").display(),
        stdlib = repo.join("plugins/python/p2_stdlib.py").display(),
        misbehave = misbehave.display(),
    );
    let path = dir.join("external.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

fn column_f64(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    let c = df.column(name).unwrap().f64().unwrap();
    (0..c.len()).map(|r| c.get(r)).collect()
}

fn column_text(df: &DataFrame, name: &str) -> Vec<String> {
    let c = df.column(name).unwrap().str().unwrap();
    (0..c.len())
        .map(|r| c.get(r).unwrap().to_string())
        .collect()
}

#[test]
fn plugins_run_beside_the_builtin_methods_and_are_checked() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = cablebench_experiment::load(&experiment(tmp.path())).unwrap();
    let out_dir = tmp.path().join("out");
    let options = RunOptions {
        out_dir: out_dir.clone(),
        threads: 2,
        force: false,
        progress: false,
        batch_poses: 300,
        cancel: None,
        shard: None,
    };
    let manifest = run(&plan, &options).unwrap();
    let poses = manifest.poses as usize;
    assert!(poses > 300, "{poses} poses: more than one write batch");
    let df = ParquetReader::new(std::fs::File::open(out_dir.join("poses.parquet")).unwrap())
        .finish()
        .unwrap();
    let (method, status) = (column_text(&df, "method"), column_text(&df, "status"));
    let admissible_column = df.column("admissible").unwrap().bool().unwrap();
    let admissible: Vec<bool> = (0..admissible_column.len())
        .map(|r| admissible_column.get(r).unwrap())
        .collect();
    let tensions: Vec<Vec<Option<f64>>> = (1..=8)
        .map(|i| column_f64(&df, &format!("tension_{i}")))
        .collect();
    let overhead = column_f64(&df, "overhead_ns");
    let rows_of =
        |id: &str| -> Vec<usize> { (0..method.len()).filter(|&r| method[r] == id).collect() };
    let (builtin, stdlib) = (
        rows_of("pnorm-p2-none-zero"),
        rows_of("external-stdlib-batch50"),
    );
    let (liar, crasher) = (rows_of("external-liar"), rows_of("external-crasher"));
    for rows in [&builtin, &stdlib, &liar, &crasher] {
        let ids: std::collections::BTreeSet<&String> = method.iter().collect();
        assert_eq!(rows.len(), poses, "{ids:?}");
    }
    let mut compared = 0;
    for (&b, &s) in builtin.iter().zip(&stdlib) {
        assert_eq!(admissible[b], admissible[s], "row {s}");
        if status[b] == "solved" {
            assert_eq!(status[s], "solved");
            for t in &tensions {
                assert!((t[b].unwrap() - t[s].unwrap()).abs() <= AGREEMENT_TOL);
            }
            compared += 1;
        }
        assert!(overhead[s].is_some_and(|o| o >= 0.0) || status[s] != "solved");
        assert!(overhead[b].is_none());
    }
    assert!(compared > poses / 2, "{compared} of {poses}");
    // The liar claims `solved` with tensions that miss W f = w: wrong, never admissible.
    assert!(liar
        .iter()
        .all(|&r| status[r] == "wrong-answer" && !admissible[r]));
    // The crasher fails every batch (the first by crashing, the rest given up).
    assert!(crasher
        .iter()
        .all(|&r| status[r] == "plugin-error" && !admissible[r]));
    let notes: Vec<String> = plan.methods.iter().flat_map(|m| m.notes()).collect();
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(notes[0].contains("external-crasher") && notes[0].contains("exit status: 4"));
    // The summary counts each status where it occurred.
    let summary = ParquetReader::new(std::fs::File::open(out_dir.join("summary.parquet")).unwrap())
        .finish()
        .unwrap();
    let names: Vec<String> = summary
        .get_column_names()
        .iter()
        .map(|c| c.to_string())
        .collect();
    assert!(
        names.iter().any(|c| c == "status_wrong_answer"),
        "{names:?}"
    );
    assert!(
        names.iter().any(|c| c == "status_plugin_error"),
        "{names:?}"
    );
}
