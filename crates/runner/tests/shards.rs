//! Sharded runs: N shards merged give the one-machine results (timings aside, which are
//! measured), whatever N and the batch size; merging refuses incomplete or mismatched shards,
//! naming them.

use cablebench_experiment::{Plan, Shard};
use cablebench_runner::{merge, run, RunOptions, RunnerError};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::{Path, PathBuf};

const SHARDED: &str = "../../tests/fixtures/good/sharded.yaml";

/// Columns that hold measured times: different in every run.
const TIMING_POSES: [&str; 2] = ["time_ns", "warm_ns"];
const TIMING_SUMMARY: [&str; 7] = [
    "median_ns",
    "p95_ns",
    "p99_ns",
    "max_ns",
    "warm_median_ns",
    "warm_p99_ns",
    "warm_max_ns",
];

fn plan() -> Plan {
    cablebench_experiment::load(Path::new(SHARDED)).unwrap()
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

fn options(out_dir: PathBuf, batch_poses: usize, shard: Option<Shard>) -> RunOptions {
    RunOptions {
        out_dir,
        threads: 2,
        force: false,
        progress: false,
        batch_poses,
        cancel: None,
        shard,
    }
}

/// Runs the `count` shards of the fixture into `dir/shards/`.
fn run_shards(plan: &Plan, dir: &Path, count: usize, batch_poses: usize) {
    for k in 1..=count {
        let shard = Shard::new(k, count).unwrap();
        let out = dir.join("shards").join(shard.folder_name());
        let m = run(plan, &options(out, batch_poses, Some(shard))).unwrap();
        assert_eq!(m.shard.as_ref().unwrap().index, k);
        assert_eq!(m.poses, plan.shard_pose_count(Some(shard)));
    }
}

fn strip(df: &DataFrame, cols: &[&str]) -> DataFrame {
    let present: Vec<&str> = cols
        .iter()
        .copied()
        .filter(|c| df.column(c).is_ok())
        .collect();
    df.drop_many(present)
}

#[test]
fn merged_shards_equal_the_one_machine_run() {
    let plan = plan();
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("one");
    run(&plan, &options(one.clone(), 4096, None)).unwrap();
    let summary_one = strip(&read(&one.join("summary.parquet")), &TIMING_SUMMARY);
    let poses_one = strip(&read(&one.join("poses.parquet")), &TIMING_POSES);
    // One shard, a few, and more shards than some pose sets have poses; odd batch sizes.
    for (count, batch) in [(1, 4096), (3, 7), (7, 5), (40, 3)] {
        let dir = tmp.path().join(format!("n{count}"));
        run_shards(&plan, &dir, count, batch);
        let manifest = merge(&plan, &dir, false).unwrap();
        assert_eq!(manifest.merged_shards, Some(count));
        assert_eq!(manifest.poses, plan.pose_count());
        let summary = strip(&read(&dir.join("summary.parquet")), &TIMING_SUMMARY);
        assert!(
            summary.equals_missing(&summary_one),
            "{count} shards:\n{summary}\n{summary_one}"
        );
        // The shards' poses, concatenated in shard order, are the run's rows in plan order.
        let files = manifest.poses_files();
        assert_eq!(files.len(), count);
        let mut poses = read(&dir.join(&files[0]));
        for f in &files[1..] {
            poses.vstack_mut(&read(&dir.join(f))).unwrap();
        }
        assert!(
            strip(&poses, &TIMING_POSES).equals_missing(&poses_one),
            "{count} shards"
        );
    }
}

#[test]
fn shards_split_pose_sets_but_never_a_trajectory() {
    let plan = plan();
    let total = plan.pose_count();
    for count in [2usize, 3, 5, 16] {
        let mut seen = vec![0usize; plan.robots.len() * plan.pose_sets.len()];
        for k in 1..=count {
            let ranges = plan.shard_ranges(Some(Shard::new(k, count).unwrap()));
            for (b, r) in ranges.iter().enumerate() {
                let set = &plan.pose_sets[b % plan.pose_sets.len()];
                if set.trajectory.is_some() {
                    assert!(r.is_empty() || *r == (0..set.poses.len()), "{count}: {r:?}");
                }
                // Ranges of one block follow each other over the shards.
                assert!(
                    r.is_empty() || r.start == seen[b],
                    "{count} shards, block {b}"
                );
                seen[b] += r.len();
            }
        }
        let covered: usize = seen.iter().sum();
        assert_eq!(covered, total, "{count} shards cover every pose once");
    }
}

#[test]
fn merge_refuses_missing_mixed_and_foreign_shards_naming_them() {
    let plan = plan();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("r");
    let message = |e: RunnerError| e.to_string();
    // No shards at all.
    std::fs::create_dir_all(&dir).unwrap();
    assert!(message(merge(&plan, &dir, false).unwrap_err()).contains("no shards"));
    run_shards(&plan, &dir, 4, 4096);
    // A killed task: no manifest.
    let third = dir.join("shards/3-of-4");
    std::fs::rename(third.join("manifest.json"), tmp.path().join("m3")).unwrap();
    let e = message(merge(&plan, &dir, false).unwrap_err());
    assert!(
        e.contains("3-of-4") && e.contains("missing or incomplete"),
        "{e}"
    );
    std::fs::rename(tmp.path().join("m3"), third.join("manifest.json")).unwrap();
    // A stray shard of another count.
    let stray = dir.join("shards/1-of-2");
    std::fs::create_dir_all(&stray).unwrap();
    let e = message(merge(&plan, &dir, false).unwrap_err());
    assert!(e.contains("N = 2") && e.contains("N = 4"), "{e}");
    std::fs::remove_dir_all(&stray).unwrap();
    // Tallies that are not the ones the manifest vouches for.
    let tallies = dir.join("shards/2-of-4/tallies.json");
    let original = std::fs::read(&tallies).unwrap();
    let mut tampered = original.clone();
    tampered.push(b' ');
    std::fs::write(&tallies, &tampered).unwrap();
    let e = message(merge(&plan, &dir, false).unwrap_err());
    assert!(e.contains("2-of-4") && e.contains("does not match"), "{e}");
    std::fs::write(&tallies, &original).unwrap();
    // Another experiment file (one changed character: another SHA-256), its robot files
    // named by absolute paths.
    let robots = std::fs::canonicalize("../../experiments/robots").unwrap();
    let text = std::fs::read_to_string(SHARDED)
        .unwrap()
        .replace("sharded runs", "sharded  runs")
        .replace("../../../experiments/robots", &robots.display().to_string());
    let edited = tmp.path().join("edited.yaml");
    std::fs::write(&edited, text).unwrap();
    let other = cablebench_experiment::load(&edited).unwrap();
    let e = message(merge(&other, &dir, false).unwrap_err());
    assert!(e.contains("another experiment file"), "{e}");
    // All well: merged; a second merge needs --force.
    merge(&plan, &dir, false).unwrap();
    let e = message(merge(&plan, &dir, false).unwrap_err());
    assert!(e.contains("already holds results"), "{e}");
    merge(&plan, &dir, true).unwrap();
}

/// Compact outputs (no per-pose rows, the admissibility file) through shards: the merged
/// summary and profile equal the one-machine ones, and the shards' admissibility files,
/// concatenated in shard order, are the one-machine file.
#[test]
fn merged_compact_shards_equal_the_one_machine_run() {
    let mut plan = plan();
    plan.outputs = cablebench_results::Outputs {
        per_pose: cablebench_results::PerPose::None,
        admissibility: true,
        ..cablebench_results::Outputs::default()
    };
    let tmp = tempfile::tempdir().unwrap();
    let one = tmp.path().join("one");
    run(&plan, &options(one.clone(), 4096, None)).unwrap();
    assert!(!one.join("poses.parquet").exists());
    let dir = tmp.path().join("n3");
    run_shards(&plan, &dir, 3, 7);
    let manifest = merge(&plan, &dir, false).unwrap();
    assert!(manifest.poses_files().iter().all(|f| !dir.join(f).exists()));
    for file in ["summary.parquet", "profile.parquet"] {
        let (merged, single) = (read(&dir.join(file)), read(&one.join(file)));
        let (merged, single) = (
            strip(&merged, &TIMING_SUMMARY),
            strip(&single, &TIMING_SUMMARY),
        );
        assert!(merged.equals_missing(&single), "{file}");
    }
    let files = manifest.admissibility_files();
    assert_eq!(files.len(), 3);
    let mut compact = read(&dir.join(&files[0]));
    for f in &files[1..] {
        compact.vstack_mut(&read(&dir.join(f))).unwrap();
    }
    let single = read(&one.join("admissibility.parquet"));
    assert_eq!(single.height(), plan.pose_count());
    assert!(compact.equals_missing(&single));
}

/// Writes `value` as the shard's `tallies.json` and recomputes the size and digest its
/// manifest vouches for, as an editor covering their tracks would.
fn forge_tallies(shard: &Path, value: &serde_json::Value) {
    let bytes = serde_json::to_vec(value).unwrap();
    std::fs::write(shard.join("tallies.json"), &bytes).unwrap();
    let manifest_path = shard.join("manifest.json");
    let mut manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&manifest_path).unwrap()).unwrap();
    let digest = cablebench_results::FileDigest::of(&bytes);
    for file in manifest["files"].as_array_mut().unwrap() {
        if file["name"] == "tallies.json" {
            file["bytes"] = serde_json::json!(bytes.len());
            file["blake3"] = serde_json::json!(digest.hex());
        }
    }
    std::fs::write(&manifest_path, serde_json::to_vec(&manifest).unwrap()).unwrap();
}

/// Tallies edited with their manifest's hash recomputed: counts beyond the poses (once an
/// admissible share of 740,796 %), counts that would overflow when added (u64::MAX in two
/// shards wrapped to 1.8e19) and poses that are not the shard's are refused, naming the file.
#[test]
fn merge_refuses_edited_tallies_whose_hash_was_recomputed() {
    let plan = plan();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("r");
    run_shards(&plan, &dir, 2, 4096);
    let shard = dir.join("shards/1-of-2");
    let original: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shard.join("tallies.json")).unwrap())
            .unwrap();
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 4] = [
        ("more admissible poses than poses", |t| {
            let poses = t["poses"].as_u64().unwrap();
            t["admissible"] = serde_json::json!(poses * 7408);
        }),
        ("u64::MAX poses", |t| {
            t["poses"] = serde_json::json!(u64::MAX)
        }),
        ("u64::MAX admissible", |t| {
            t["admissible"] = serde_json::json!(u64::MAX)
        }),
        ("a status count changed", |t| {
            t["statuses"][0] = serde_json::json!(t["statuses"][0].as_u64().unwrap() + 1)
        }),
    ];
    for (what, edit) in edits {
        let mut forged = original.clone();
        // The second method's tally of the first block (the first is the workspace test).
        edit(&mut forged["blocks"][0]["tallies"][1]);
        forge_tallies(&shard, &forged);
        let e = merge(&plan, &dir, true).unwrap_err().to_string();
        assert!(
            e.contains("1-of-2") && e.contains("corrupt or edited"),
            "{what}: {e}"
        );
        assert!(
            !dir.join("summary.parquet").exists(),
            "{what}: a summary was written"
        );
    }
    forge_tallies(&shard, &original);
    merge(&plan, &dir, false).unwrap();
}
