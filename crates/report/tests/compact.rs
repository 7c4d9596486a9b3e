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
    // Every row of the compact file, by robot, pose set and pose id: its coordinates and its
    // admissibility per method.
    let keys = |df: &DataFrame| -> Vec<(String, String, u32)> {
        let ids = df.column("pose_id").unwrap().u32().unwrap();
        let (robots, sets) = (text(df, "robot"), text(df, "pose_set"));
        let ids = ids.into_no_null_iter();
        robots
            .into_iter()
            .zip(sets)
            .zip(ids)
            .map(|((r, s), i)| (r, s, i))
            .collect()
    };
    let (wide_keys, row_keys) = (keys(&wide), keys(&rows));
    let (wide_x, wide_yaw) = (numbers(&wide, "x"), numbers(&wide, "yaw"));
    let mut compact = std::collections::HashMap::new();
    for i in 0..wide.height() {
        assert!(compact.insert(&wide_keys[i], i).is_none(), "pose {i} twice");
    }
    let (methods, admissible) = (text(&rows, "method"), flags(&rows, "admissible"));
    let (x, yaw) = (numbers(&rows, "x"), numbers(&rows, "yaw"));
    for m in &manifest.methods {
        let column = flags(&wide, &m.id);
        let mut matched = std::collections::HashSet::new();
        for r in (0..rows.height()).filter(|&r| methods[r] == m.id) {
            let i = compact[&row_keys[r]];
            assert!(matched.insert(i), "{}: pose {i} twice", m.id);
            assert_eq!(admissible[r], column[i], "{} row {r}", m.id);
            let same = |a: Option<f64>, b: Option<f64>| a.map(f64::to_bits) == b.map(f64::to_bits);
            assert!(
                same(x[r], wide_x[i]) && same(yaw[r], wide_yaw[i]),
                "{}",
                m.id
            );
        }
        assert_eq!(matched.len(), wide.height(), "{}", m.id);
    }
}

/// Column `name` of `df` as strings (a missing value fails the test).
fn text(df: &DataFrame, name: &str) -> Vec<String> {
    let column = df.column(name).unwrap().str().unwrap();
    column.iter().map(|v| v.unwrap().to_string()).collect()
}

/// Column `name` of `df` as optional numbers.
fn numbers(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
    df.column(name).unwrap().f64().unwrap().iter().collect()
}

/// Column `name` of `df` as optional Booleans.
fn flags(df: &DataFrame, name: &str) -> Vec<Option<bool>> {
    df.column(name).unwrap().bool().unwrap().iter().collect()
}

/// The height profile and the summary's μ statistics against the full run's rows.
#[test]
fn profile_and_mu_statistics_match_the_rows() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = run_with(tmp.path(), "rows", "");
    let rows = read(&dir.join("poses.parquet"));
    // Per robot × grid pose set × method × z: poses and admissible poses.
    let (robots, sets, methods) = (
        text(&rows, "robot"),
        text(&rows, "pose_set"),
        text(&rows, "method"),
    );
    let (z, admissible) = (numbers(&rows, "z"), flags(&rows, "admissible"));
    let mut by_level = std::collections::HashMap::<_, (u64, u64)>::new();
    for r in 0..rows.height() {
        let level = (&robots[r], &sets[r], &methods[r], z[r].unwrap().to_bits());
        let counts = by_level.entry(level).or_default();
        counts.0 += 1;
        counts.1 += u64::from(admissible[r].unwrap());
    }
    let profile = read(&dir.join("profile.parquet"));
    // Three grid pose sets (the slice has one level) × 2 robots × 9 methods, every level.
    assert!(profile.height() > 2 * 9 * 3);
    let count = |name: &str| -> Vec<u64> {
        let column = profile.column(name).unwrap().u64().unwrap();
        column.into_no_null_iter().collect()
    };
    let (poses, admitted) = (count("poses"), count("admissible_poses"));
    let (p_robots, p_sets, p_methods, p_z) = (
        text(&profile, "robot"),
        text(&profile, "pose_set"),
        text(&profile, "method"),
        numbers(&profile, "z"),
    );
    for i in 0..profile.height() {
        let level = (
            &p_robots[i],
            &p_sets[i],
            &p_methods[i],
            p_z[i].unwrap().to_bits(),
        );
        assert_eq!(
            by_level.get(&level),
            Some(&(poses[i], admitted[i])),
            "level {i}"
        );
    }

    // μ over admissible rows: min, median (mean of the middle two for an even count), p95 at
    // rank ⌊0.95 (k − 1)⌋, max. Exact here (few values), so equal to the bit.
    let summary = read(&dir.join("summary.parquet"));
    let row_mu = numbers(&rows, "mu");
    let (s_robots, s_sets, s_methods) = (
        text(&summary, "robot"),
        text(&summary, "pose_set"),
        text(&summary, "method"),
    );
    let mut checked = 0;
    for i in 0..summary.height() {
        let number = |c: &str| summary.column(c).unwrap().f64().unwrap().get(i);
        let (robot, set, method) = (&s_robots[i], &s_sets[i], &s_methods[i]);
        let mut mu: Vec<f64> = (0..rows.height())
            .filter(|&r| {
                &robots[r] == robot
                    && &sets[r] == set
                    && &methods[r] == method
                    && admissible[r] == Some(true)
            })
            .filter_map(|r| row_mu[r])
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
