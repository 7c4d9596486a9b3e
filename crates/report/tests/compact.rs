//! Compact outputs against full ones on a small experiment (a box crossed with orientations, a
//! slice, a box; methods with per-pose outputs): one experiment run twice, once keeping every
//! row of `poses.parquet` and once keeping no per-pose rows but the compact
//! `admissibility.parquet`. The report's coverage, μ, slices, orientation workspaces and height
//! profile must be equal, and the compact file, the profile and the new μ statistics are
//! checked against the full run's rows, computed here with polars.

use cablebench_runner::{run, RunOptions};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::{Path, PathBuf};

const EXPERIMENT: &str = r#"
version: 1
name: compact
robots:
  - id: cogiro
    file: ROBOTS/cogiro-scaled.yaml
  - id: cogiro-7
    file: ROBOTS/cogiro-scaled-7.yaml
pose_sets:
  - name: tilted
    kind: box
    x: {min: -3.0, max: 3.0}
    y: {min: -1.0, max: 1.0}
    z: {min: 0.5, max: 2.0}
    step: 0.5
    orientations:
      roll: {min: -10, max: 10, step: 10}
      yaw: {min: -15, max: 15, step: 15}
  - name: floor
    kind: slice
    z: 1.0
    x: {min: -4.0, max: 4.0}
    y: {min: -1.6, max: 1.6}
    step: 0.4
  - name: grid
    kind: box
    x: {min: -4.0, max: 4.0}
    y: {min: -1.5, max: 1.5}
    z: {min: 0.0, max: 2.5}
    step: 0.5
  - name: crossing
    kind: line
    from: [-1.75, -1.7, 1.3]
    to: [-1.75, 1.7, 1.3]
    duration: 1
    rate: 50
methods:
  - family: pnorm
    p: [2, 4, inf]
    constraint: [none, box]
  - family: barycenter
  - family: optimally-safe
  - family: capacity-margin
OUTPUTS"#;

fn robots() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots")
}

/// Runs the experiment with the `outputs:` block `outputs` into `dir/name`, small batches so
/// that pose sets span several row groups.
fn run_with(dir: &Path, name: &str, outputs: &str) -> PathBuf {
    let file = dir.join(format!("{name}.yaml"));
    let text = EXPERIMENT
        .replace("ROBOTS", &robots().display().to_string())
        .replace("OUTPUTS", outputs);
    std::fs::write(&file, text).unwrap();
    let plan = cablebench_experiment::load(&file).unwrap();
    let out = dir.join(name);
    run(
        &plan,
        &RunOptions {
            out_dir: out.clone(),
            threads: 2,
            force: false,
            progress: false,
            batch_poses: 97,
            cancel: None,
            shard: None,
        },
    )
    .unwrap();
    out
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

/// The summary without its measured columns (times differ between two runs).
fn summary_without_times(dir: &Path) -> DataFrame {
    let df = read(&dir.join("summary.parquet"));
    let timing = ["median_ns", "p95_ns", "p99_ns", "max_ns"];
    let keep: Vec<String> = df
        .get_column_names()
        .into_iter()
        .map(|n| n.to_string())
        .filter(|n| !timing.contains(&n.as_str()) && !n.starts_with("warm_"))
        .collect();
    df.select(keep).unwrap()
}

#[test]
fn compact_outputs_give_the_report_of_full_outputs() {
    let tmp = tempfile::tempdir().unwrap();
    let full = run_with(tmp.path(), "full", "");
    let compact = run_with(
        tmp.path(),
        "compact",
        "outputs:\n  per_pose: none\n  admissibility: true\n",
    );
    assert!(!compact.join("poses.parquet").exists());
    assert!(!full.join("admissibility.parquet").exists());

    // The summary (coverage, mean μ, the μ and output statistics, statuses) is the same table.
    let (a, b) = (
        summary_without_times(&full),
        summary_without_times(&compact),
    );
    assert!(a.equals_missing(&b), "{a}\n{b}");
    // So are the height profile and the histograms.
    for file in ["profile.parquet", "histograms.parquet"] {
        let (a, b) = (read(&full.join(file)), read(&compact.join(file)));
        assert!(a.equals_missing(&b), "{file}");
    }

    // What the report draws: slices (admissibility per cell and W_S), orientation workspaces.
    let f = cablebench_report::load(&full, false).unwrap();
    let c = cablebench_report::load(&compact, false).unwrap();
    assert_eq!(f.slices.len(), 2, "a slice per robot");
    assert_eq!(f.slices.len(), c.slices.len());
    for (x, y) in f.slices.iter().zip(&c.slices) {
        assert_eq!(
            (&x.name, &x.robot, &x.xs, &x.ys),
            (&y.name, &y.robot, &y.xs, &y.ys)
        );
        assert_eq!(x.inside, y.inside);
        assert_eq!(x.admissible, y.admissible);
        assert!(x.inside.iter().any(|&i| i) && x.inside.iter().any(|&i| !i));
    }
    assert_eq!(f.orientation_workspaces.len(), 2);
    assert_eq!(f.orientation_workspaces, c.orientation_workspaces);
    assert_eq!(f.profile, c.profile);

    // The report itself is written from the compact folder, slices included. What needs every
    // row (the capacity margin's value maps, the trajectory's tension-time figure) is drawn
    // from the full folder and, from the compact one, left out with a sentence saying why.
    let report = tmp.path().join("report");
    let files = cablebench_report::generate(&compact, &report).unwrap();
    assert!(
        files.files.iter().any(|f| f.contains("floor")),
        "{:?}",
        files.files
    );
    let full_report = tmp.path().join("full-report");
    let full_files = cablebench_report::generate(&full, &full_report).unwrap();
    let drawn = |files: &[String], what: &str| files.iter().any(|f| f.contains(what));
    let (map, trace) = ("capacity_margin", "trajectory-");
    assert!(drawn(&full_files.files, map), "{:?}", full_files.files);
    assert!(drawn(&full_files.files, trace), "{:?}", full_files.files);
    assert!(!drawn(&files.files, map) && !drawn(&files.files, trace));
    let text = std::fs::read_to_string(report.join("README.md")).unwrap();
    let full_text = std::fs::read_to_string(full_report.join("README.md")).unwrap();
    for sentence in [
        "per-pose outputs (`capacity_margin`",
        "The tension-time figure is left out",
    ] {
        assert!(text.contains(sentence), "{sentence}");
        assert!(!full_text.contains(sentence), "{sentence}");
    }
}

/// The compact file against the full run's rows: every pose × method's admissibility, by
/// robot, pose set and pose id.
#[test]
fn the_admissibility_file_holds_every_rows_admissibility() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_with(tmp.path(), "both", "outputs:\n  admissibility: true\n");
    let rows = read(&dir.join("poses.parquet"));
    let wide = read(&dir.join("admissibility.parquet"));
    let manifest: cablebench_results::Manifest =
        serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(wide.height() * manifest.methods.len(), rows.height());
    assert_eq!(wide.height(), manifest.poses);
    let keys = ["robot", "pose_set", "pose_id"];
    for m in &manifest.methods {
        let one = rows
            .clone()
            .lazy()
            .filter(col("method").eq(lit(m.id.as_str())))
            .select([
                col("robot"),
                col("pose_set"),
                col("pose_id"),
                col("x"),
                col("yaw"),
                col("admissible"),
            ])
            .collect()
            .unwrap();
        let joined = one
            .lazy()
            .join(
                wide.clone().lazy().select([
                    col("robot"),
                    col("pose_set"),
                    col("pose_id"),
                    col("x").alias("x_compact"),
                    col("yaw").alias("yaw_compact"),
                    col(m.id.as_str()).alias("compact"),
                ]),
                keys.map(col),
                keys.map(col),
                JoinArgs::new(JoinType::Inner),
            )
            .collect()
            .unwrap();
        assert_eq!(joined.height(), wide.height(), "{}", m.id);
        let same = |a: &str, b: &str| {
            joined
                .column(a)
                .unwrap()
                .as_materialized_series()
                .equal_missing(joined.column(b).unwrap().as_materialized_series())
                .unwrap()
                .all()
        };
        assert!(same("admissible", "compact"), "{}", m.id);
        assert!(
            same("x", "x_compact") && same("yaw", "yaw_compact"),
            "{}",
            m.id
        );
    }
}

/// The height profile and the summary's μ statistics against the full run's rows.
#[test]
fn profile_and_mu_statistics_match_the_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_with(tmp.path(), "rows", "");
    let rows = read(&dir.join("poses.parquet"));
    // Per robot × grid pose set × method × z: poses and admissible poses.
    let by_level = rows
        .clone()
        .lazy()
        .group_by([col("robot"), col("pose_set"), col("method"), col("z")])
        .agg([
            len().cast(DataType::UInt64).alias("poses_rows"),
            col("admissible")
                .cast(DataType::UInt64)
                .sum()
                .alias("admissible_rows"),
        ]);
    let profile = read(&dir.join("profile.parquet"));
    // Three grid pose sets (the slice has one level) × 2 robots × 9 methods, every level.
    assert!(profile.height() > 2 * 9 * 3);
    let keys = ["robot", "pose_set", "method", "z"];
    let joined = profile
        .clone()
        .lazy()
        .join(
            by_level,
            keys.map(col),
            keys.map(col),
            JoinArgs::new(JoinType::Inner),
        )
        .collect()
        .unwrap();
    assert_eq!(joined.height(), profile.height());
    for (a, b) in [
        ("poses", "poses_rows"),
        ("admissible_poses", "admissible_rows"),
    ] {
        let (a, b) = (joined.column(a).unwrap(), joined.column(b).unwrap());
        assert!(a
            .as_materialized_series()
            .equals(b.as_materialized_series()));
    }

    // μ over admissible rows: min, median (mean of the middle two for an even count), p95 at
    // rank ⌊0.95 (k − 1)⌋, max. Exact here (few values), so equal to the bit.
    let summary = read(&dir.join("summary.parquet"));
    let mut checked = 0;
    for i in 0..summary.height() {
        let text = |c: &str| {
            summary
                .column(c)
                .unwrap()
                .str()
                .unwrap()
                .get(i)
                .unwrap()
                .to_string()
        };
        let number = |c: &str| summary.column(c).unwrap().f64().unwrap().get(i);
        let (robot, set, method) = (text("robot"), text("pose_set"), text("method"));
        let mut mu: Vec<f64> = rows
            .clone()
            .lazy()
            .filter(
                col("robot")
                    .eq(lit(robot.as_str()))
                    .and(col("pose_set").eq(lit(set.as_str())))
                    .and(col("method").eq(lit(method.as_str())))
                    .and(col("admissible"))
                    .and(col("mu").is_not_null()),
            )
            .select([col("mu")])
            .collect()
            .unwrap()
            .column("mu")
            .unwrap()
            .f64()
            .unwrap()
            .into_no_null_iter()
            .collect();
        if mu.is_empty() || method == "static-workspace" {
            assert_eq!(number("mu_median"), None, "{robot} {set} {method}");
            continue;
        }
        mu.sort_by(f64::total_cmp);
        let k = mu.len();
        let median = if k % 2 == 1 {
            mu[k / 2]
        } else {
            0.5 * (mu[k / 2 - 1] + mu[k / 2])
        };
        let p95 = mu[(0.95 * (k - 1) as f64).floor() as usize];
        assert_eq!(number("mu_min"), Some(mu[0]));
        assert_eq!(number("mu_median"), Some(median));
        assert_eq!(number("mu_p95"), Some(p95));
        assert_eq!(number("mu_max"), Some(mu[k - 1]));
        assert_eq!(
            summary
                .column("exact_quantiles")
                .unwrap()
                .bool()
                .unwrap()
                .get(i),
            Some(true)
        );
        checked += 1;
    }
    assert!(checked > 20, "{checked}");
}
