//! The streaming writer: results must not depend on how poses are batched.

use cablebench_runner::{run, RunOptions, DEFAULT_BATCH_POSES};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

const TINY: &str = "../../tests/fixtures/good/tiny.yaml";

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// 45 poses in batches of 7 (seven row groups, the last one short) on one thread against one
/// batch on two: the same poses.parquet (timing aside; nulls equal) and the same summary
/// counts and mean μ. A single worker must not deadlock between solving and encoding (the run
/// is given a minute).
#[test]
fn batch_size_and_thread_count_do_not_change_the_results() {
    let tmp = tempfile::tempdir().unwrap();
    let outputs: Vec<_> = [(DEFAULT_BATCH_POSES, 2), (7, 1)]
        .into_iter()
        .map(|(batch_poses, threads)| {
            let out_dir = tmp.path().join(format!("batch-{batch_poses}"));
            let options = RunOptions {
                out_dir: out_dir.clone(),
                threads,
                force: false,
                progress: false,
                batch_poses,
                cancel: None,
                shard: None,
            };
            let (done, finished) = std::sync::mpsc::channel();
            std::thread::spawn(move || {
                let plan = cablebench_experiment::load(Path::new(TINY)).unwrap();
                // The receiver is gone only if the test already failed.
                let _ = done.send(run(&plan, &options).unwrap());
            });
            let manifest = finished
                .recv_timeout(std::time::Duration::from_secs(60))
                .unwrap_or_else(|_| panic!("{threads}-thread run did not finish in a minute"));
            assert_eq!(manifest.rows, 45 * 6);
            (
                read(&out_dir.join("poses.parquet")),
                read(&out_dir.join("summary.parquet")),
            )
        })
        .collect();
    let (poses_one, summary_one) = &outputs[0];
    let (poses_many, summary_many) = &outputs[1];
    let strip = |df: &DataFrame, cols: &[&str]| df.drop_many(cols.iter().copied());
    assert!(strip(poses_one, &["time_ns"]).equals_missing(&strip(poses_many, &["time_ns"])));
    let timing = ["median_ns", "p95_ns", "p99_ns", "max_ns"];
    assert!(strip(summary_one, &timing).equals_missing(&strip(summary_many, &timing)));
    let ids = poses_many.column("pose_id").unwrap().u32().unwrap();
    assert_eq!(ids.max(), Some(44));
}

/// A batch solved on one thread is one chunk, on two it is chunks of a few hundred poses
/// concatenated: 2,541 poses (ten chunks) give the same poses.parquet and summary either way
/// (timing aside).
#[test]
fn one_chunk_and_many_concatenated_give_the_same_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments");
    let text = std::fs::read_to_string(TINY)
        .unwrap()
        .replace("step: 0.5", "step: 0.1")
        .replace("../../../experiments", robots.to_str().unwrap());
    let file = tmp.path().join("chunks.yaml");
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let poses = plan.pose_count();
    assert_eq!(poses, 21 * 11 * 11);
    let outputs: Vec<_> = [1, 2]
        .into_iter()
        .map(|threads| {
            let out_dir = tmp.path().join(format!("threads-{threads}"));
            let options = RunOptions {
                out_dir: out_dir.clone(),
                threads,
                force: false,
                progress: false,
                batch_poses: DEFAULT_BATCH_POSES,
                cancel: None,
                shard: None,
            };
            run(&plan, &options).unwrap();
            (
                read(&out_dir.join("poses.parquet")),
                read(&out_dir.join("summary.parquet")),
            )
        })
        .collect();
    let strip = |df: &DataFrame, cols: &[&str]| df.drop_many(cols.iter().copied());
    let ((poses_one, summary_one), (poses_two, summary_two)) = (&outputs[0], &outputs[1]);
    assert_eq!(poses_one.height(), poses * plan.methods.len());
    assert!(strip(poses_one, &["time_ns"]).equals_missing(&strip(poses_two, &["time_ns"])));
    let timing = ["median_ns", "p95_ns", "p99_ns", "max_ns"];
    assert!(strip(summary_one, &timing).equals_missing(&strip(summary_two, &timing)));
}

/// The file holds what the solvers computed: its schema is `poses_schema`, and every row's
/// pose, method, status, iterations, tensions and declared outputs equal an independent solve
/// of that method on a fresh problem of that pose (bit for bit: sharing sub-results between
/// methods changes nothing, and the encoding is lossless); values a row lacks are nulls.
#[test]
fn poses_parquet_holds_the_solver_outputs_row_by_row() {
    use cablebench_model::{required_wrench, wrench_matrix};
    use cablebench_runner::{method_ids, poses_schema};
    use cablebench_tda::{static_workspace, FeasibilityPath, Problem};
    let plan = cablebench_experiment::load(Path::new(TINY)).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out_dir: tmp.path().to_path_buf(),
        threads: 2,
        force: false,
        progress: false,
        batch_poses: 10,
        cancel: None,
        shard: None,
    };
    run(&plan, &options).unwrap();
    let df = read(&tmp.path().join("poses.parquet"));
    let robot = &plan.robots[0].robot;
    let n = robot.cable_count();
    let layout = cablebench_runner::OutputLayout::of(&plan);
    let output_names: Vec<&str> = layout.names.iter().map(|o| o.name).collect();
    assert_eq!(output_names, ["feasible_vertices", "feasible_measure"]);
    let expected = poses_schema(
        n,
        &output_names,
        false,
        &cablebench_results::Outputs::default(),
    );
    let got: Vec<_> = df
        .schema()
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    let want: Vec<_> = expected
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    assert_eq!(got, want);
    let ids = method_ids(&plan);
    let poses = &plan.pose_sets[0].poses;
    assert_eq!(df.height(), poses.len() * ids.len());
    let column = |name: &str| df.column(name).unwrap().as_materialized_series().clone();
    let (pose_id, x, z) = (column("pose_id"), column("x"), column("z"));
    let (method, status, iterations) = (column("method"), column("status"), column("iterations"));
    let (robot_col, set_col) = (column("robot"), column("pose_set"));
    let tensions: Vec<_> = (1..=n).map(|c| column(&format!("tension_{c}"))).collect();
    let outputs: Vec<_> = output_names.iter().map(|name| column(name)).collect();
    for (r, (pose_index, k)) in (0..poses.len())
        .flat_map(|i| (0..ids.len()).map(move |k| (i, k)))
        .enumerate()
    {
        let pose = &poses.get(pose_index);
        assert_eq!(pose_id.u32().unwrap().get(r), Some(pose_index as u32));
        assert_eq!(
            robot_col.str().unwrap().get(r),
            Some(plan.robots[0].id.as_str())
        );
        assert_eq!(
            set_col.str().unwrap().get(r),
            Some(plan.pose_sets[0].name.as_str())
        );
        assert_eq!(x.f64().unwrap().get(r), Some(pose.position.x));
        assert_eq!(z.f64().unwrap().get(r), Some(pose.position.z));
        assert_eq!(method.str().unwrap().get(r), Some(ids[k].as_str()));
        let problem = Problem::new(
            wrench_matrix(robot, pose).unwrap(),
            required_wrench(robot, pose),
            robot.tension_min(),
            robot.tension_max(),
            plan.tolerance,
        )
        .unwrap();
        let (want_status, want_iterations, want_tensions, want_outputs) = if k == 0 {
            let ws = static_workspace(&problem, FeasibilityPath::Auto);
            (ws.status.as_str(), ws.iterations, vec![f64::NAN; n], vec![])
        } else {
            let s = plan.methods[k].solve(&problem);
            (
                s.status.as_str(),
                s.iterations,
                s.tensions.as_slice().to_vec(),
                s.outputs.clone(),
            )
        };
        assert_eq!(status.str().unwrap().get(r), Some(want_status), "row {r}");
        assert_eq!(
            iterations.u32().unwrap().get(r),
            Some(want_iterations),
            "row {r}"
        );
        // NaN (no value) is written as a null.
        let bits = |v: f64| (!v.is_nan()).then(|| v.to_bits());
        for (c, want) in want_tensions.iter().enumerate() {
            let got = tensions[c].f64().unwrap().get(r);
            assert_eq!(
                got.map(f64::to_bits),
                bits(*want),
                "row {r} tension {}",
                c + 1
            );
        }
        // Barycenter rows carry its two outputs; every other row has nulls there.
        let method_outputs = plan
            .methods
            .get(k)
            .map_or(0, |m| m.meta().family.outputs.len());
        for (c, column) in outputs.iter().enumerate() {
            let got = column.f64().unwrap().get(r);
            let want = if method_outputs > 0 {
                want_outputs[c]
            } else {
                f64::NAN
            };
            assert_eq!(got.map(f64::to_bits), bits(want), "row {r} output {c}");
        }
    }
}

/// The manifest splits the writing side's time into its stages: every stage recorded, each a
/// finite non-negative number of seconds, the hashing part of the writing, the fold and the
/// encoding non-zero (each batch is folded and encoded), and the stages of one thread (the
/// fold runs on the thread that hands batches over) within the run's wall time.
#[test]
fn the_manifest_states_where_the_writing_time_went() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("tiny");
    let plan = cablebench_experiment::load(Path::new(TINY)).unwrap();
    let options = RunOptions {
        out_dir: out.clone(),
        threads: 2,
        force: false,
        progress: false,
        batch_poses: 7,
        cancel: None,
        shard: None,
    };
    let manifest = run(&plan, &options).unwrap();
    let stages = manifest.stages.expect("a run records its stages");
    let all = [
        stages.summary_fold,
        stages.encode,
        stages.write,
        stages.hash,
        stages.summary_files,
    ];
    assert!(all.iter().all(|s| s.is_finite() && *s >= 0.0), "{stages:?}");
    assert!(
        stages.summary_fold > 0.0 && stages.encode > 0.0,
        "{stages:?}"
    );
    assert!(stages.hash <= stages.write + 1e-3, "{stages:?}");
    let wall = manifest.solve_seconds + manifest.write_seconds;
    assert!(
        stages.summary_fold <= wall && stages.summary_files <= wall,
        "{stages:?} in {wall} s"
    );
    // The manifest on disk says the same.
    let text = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    let read: cablebench_results::Manifest = serde_json::from_str(&text).unwrap();
    assert_eq!(read.stages, Some(stages));
}

/// The output choices write the full run's rows and columns, nothing else: with `per_pose:
/// admissible-only` the file is the full file's admissible rows in order (every column,
/// nulls included, equal; timing aside), in batches of 37 poses so that kept rows start and
/// end row groups anywhere; `tensions: false` drops exactly the tension columns and
/// `timing: summary-only` the `time_ns` column. On the interoperability experiment: two
/// robot widths (a null `tension_8`), methods that fail and rows that are not admissible.
#[test]
fn output_choices_keep_the_full_runs_rows_and_columns() {
    use cablebench_results::{Outputs, PerPose, Timing};
    let tmp = tempfile::tempdir().unwrap();
    let run_with = |name: &str, outputs: Outputs| {
        let path = Path::new("../../tests/fixtures/good/interop.yaml");
        let mut plan = cablebench_experiment::load(path).unwrap();
        plan.outputs = outputs;
        let out_dir = tmp.path().join(name);
        let options = RunOptions {
            out_dir: out_dir.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: 37,
            cancel: None,
            shard: None,
        };
        run(&plan, &options).unwrap();
        read(&out_dir.join("poses.parquet"))
    };
    let all = Outputs::default();
    let full = run_with("full", all).drop("time_ns").unwrap();
    let kept = run_with(
        "kept",
        Outputs {
            per_pose: PerPose::AdmissibleOnly,
            ..all
        },
    )
    .drop("time_ns")
    .unwrap();
    let admissible = full.column("admissible").unwrap().bool().unwrap().clone();
    assert!(admissible.sum().unwrap() > 0 && admissible.sum().unwrap() < full.height() as u32);
    let expected = full.filter(&admissible).unwrap();
    assert_eq!(kept.height(), expected.height());
    assert!(kept.equals_missing(&expected), "{kept}\n{expected}");
    let lean = run_with(
        "lean",
        Outputs {
            tensions: false,
            timing: Timing::SummaryOnly,
            ..all
        },
    );
    let tension_columns: Vec<String> = full
        .get_column_names()
        .iter()
        .filter(|n| n.starts_with("tension_"))
        .map(|n| n.to_string())
        .collect();
    assert!(!tension_columns.is_empty());
    assert!(lean.column("time_ns").is_err());
    let without = full.drop_many(tension_columns.iter().map(String::as_str));
    assert!(lean.equals_missing(&without), "{lean}\n{without}");
}
