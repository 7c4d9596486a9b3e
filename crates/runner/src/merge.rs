//! Merging the shards of a sharded run (`results/<name>/shards/K-of-N/`) into the ordinary
//! `summary.parquet` and `manifest.json` of `results/<name>/`.
//!
//! The merged summary is computed from the shards' mergeable state (`tallies.json`: counts,
//! exact μ sums, timing histograms, output values), never from their finished summaries, so
//! it equals the summary of the same experiment run on one machine (timings aside, which are
//! measured). `poses.parquet` stays in the shards' folders; the merged manifest vouches for
//! each of them by size and digest (as its shard recorded it), in pose order.

use crate::manifest::{self, sha256_hex};
use crate::summary::{SummaryBuilder, SummaryState};
use crate::write::{describe_run, lock_folder, prepare_output, remove_if_present, write_atomic};
use crate::RunnerError;
use cablebench_experiment::{Plan, Shard};
use cablebench_results::{
    parse_shard_folder_name, FileRecord, Manifest, ADMISSIBILITY_FILE, HISTOGRAM_FILE, HULL_FILE,
    MANIFEST_FILE, POSES_FILE, PROFILE_FILE, SHARDS_FOLDER, TALLIES_FILE,
};
use std::path::{Path, PathBuf};

/// The shards found in `dir/shards/`: `(K, N, folder)` of every `K-of-N` folder, sorted.
fn shard_folders(dir: &Path) -> Result<Vec<(usize, usize, PathBuf)>, RunnerError> {
    let shards = dir.join(SHARDS_FOLDER);
    let entries = std::fs::read_dir(&shards).map_err(|cause| RunnerError::Merge {
        dir: dir.to_path_buf(),
        message: format!(
            "no shards: cannot read {} ({cause}); run `cablebench run FILE --shard K/N` first",
            shards.display()
        ),
    })?;
    let mut found = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        if let Some((k, n)) = parse_shard_folder_name(&name) {
            found.push((k, n, entry.path()));
        }
    }
    found.sort();
    Ok(found)
}

/// Reads `path`, and whether it is the file `expected` vouches for: its size, and its digest by
/// the record's own algorithm (so a shard of any age is checked as it was written).
fn read_vouched(path: &Path, expected: Option<&FileRecord>) -> Result<(Vec<u8>, bool), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let vouched = expected.is_some_and(|record| {
        record.bytes == bytes.len() as u64 && record.digest.of_like(&bytes) == record.digest
    });
    Ok((bytes, vouched))
}

/// The (robot, pose set, poses) blocks a run of `shard` of `plan` (every pose for `None`)
/// folds into its summary, in plan order: those where it solves at least one pose.
fn block_counts(plan: &Plan, shard: Option<Shard>) -> Vec<(String, String, u64)> {
    plan.blocks()
        .zip(plan.shard_ranges(shard))
        .filter(|(_, range)| !range.is_empty())
        .map(|((robot, set), range)| (robot.id.clone(), set.name.clone(), range.len() as u64))
        .collect()
}

/// Merges the shards of `plan` in `dir` (`dir/shards/K-of-N/`) into `dir/summary.parquet`
/// and `dir/manifest.json`. Refuses, naming them, missing or incomplete shards, shards of
/// another shard count, of another experiment file or of another cablebench build; refuses
/// existing results in `dir` without `force`.
pub fn merge(plan: &Plan, dir: &Path, force: bool) -> Result<Manifest, RunnerError> {
    let fail = |message: String| RunnerError::Merge {
        dir: dir.to_path_buf(),
        message,
    };
    let found = shard_folders(dir)?;
    let count = complete_shard_count(dir, &found).map_err(&fail)?;
    let expected_origin = Origin {
        experiment_sha: sha256_hex(plan.source_text.as_bytes()),
        build: (
            manifest::build_commit(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
    };
    let _lock = lock_folder(dir)?;
    let mut summary = SummaryBuilder::new(plan);
    let mut shard_manifests = Vec::with_capacity(count);
    let mut poses_files = Vec::with_capacity(count);
    for (k, _, folder) in &found {
        let shard = Shard::new(*k, count).map_err(|e| fail(e.to_string()))?;
        let m = read_shard(
            plan,
            folder,
            shard,
            &expected_origin,
            &mut summary,
            &mut poses_files,
        )
        .map_err(&fail)?;
        shard_manifests.push(m);
    }
    // Every pose of every robot × pose set, exactly once.
    let counts = |blocks: Vec<(String, String, u64)>| -> Vec<u64> {
        blocks.into_iter().map(|b| b.2).collect()
    };
    let expected = block_counts(plan, None);
    if summary.block_poses() != expected {
        let (merged, expected) = (counts(summary.block_poses()), counts(expected));
        return Err(fail(format!(
            "the shards hold {merged:?} poses per robot × pose set where the experiment has {expected:?}: they are not the shards of one run"
        )));
    }
    prepare_output(dir, force)?;
    // Per-pose files of an earlier one-machine run would be vouched for by nothing.
    for file in [
        POSES_FILE,
        ADMISSIBILITY_FILE,
        PROFILE_FILE,
        HISTOGRAM_FILE,
        HULL_FILE,
    ] {
        remove_if_present(&dir.join(file))?;
    }
    let mut files = crate::write::write_summary(summary, dir)?;
    files.extend(poses_files);
    files.extend(merged_hulls(plan, dir, &found, &shard_manifests).map_err(&fail)?);
    let merged = merged_manifest(plan, &shard_manifests, count, files);
    // Serialized inside the write: a failure is an error, never an empty manifest.
    write_atomic(&dir.join(MANIFEST_FILE), |path| {
        let json = serde_json::to_string_pretty(&merged).map_err(|e| e.to_string())?;
        std::fs::write(path, json.as_bytes()).map_err(|e| e.to_string())
    })?;
    Ok(merged)
}

/// The hull file of a plan with hulls: the first shard's (it alone solves them), checked
/// against that shard's manifest and copied into `dir`.
fn merged_hulls(
    plan: &Plan,
    dir: &Path,
    found: &[(usize, usize, PathBuf)],
    manifests: &[Manifest],
) -> Result<Option<FileRecord>, String> {
    if plan.hulls.is_empty() {
        return Ok(None);
    }
    let (Some((_, _, folder)), Some(first)) = (found.first(), manifests.first()) else {
        return Ok(None);
    };
    let Some(expected) = first.files.iter().find(|f| f.name == HULL_FILE) else {
        return Err(format!(
            "shard 1 ({}) has no {HULL_FILE}, though the experiment has hulls",
            folder.display()
        ));
    };
    let (bytes, vouched) = read_vouched(&folder.join(HULL_FILE), Some(expected))?;
    if !vouched {
        return Err(format!(
            "{} does not match its shard's manifest (changed after the run)",
            folder.join(HULL_FILE).display()
        ));
    }
    crate::write::write_bytes(&dir.join(HULL_FILE), &bytes)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// The shard count N of the shard folders found, once every one of the N shards has finished
/// (has its manifest); otherwise why the set cannot be merged.
fn complete_shard_count(dir: &Path, found: &[(usize, usize, PathBuf)]) -> Result<usize, String> {
    let Some(&(_, count, _)) = found.first() else {
        return Err(format!(
            "no shards in {}: run `cablebench run FILE --shard K/N` first",
            dir.join(SHARDS_FOLDER).display()
        ));
    };
    let counts: std::collections::BTreeSet<usize> = found.iter().map(|f| f.1).collect();
    if counts.len() > 1 {
        return Err(format!(
            "shards of {} different shard counts ({}): remove the folders of the runs you do not want to merge",
            counts.len(),
            counts.iter().map(|n| format!("N = {n}")).collect::<Vec<_>>().join(", ")
        ));
    }
    let missing: Vec<String> = (1..=count)
        .filter(|k| {
            !found
                .iter()
                .any(|(i, _, folder)| i == k && folder.join(MANIFEST_FILE).is_file())
        })
        .map(|k| cablebench_results::shard_folder_name(k, count))
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "{} of {count} shards missing or incomplete (no manifest.json: not run, still running, or killed): {}; rerun them with `cablebench run FILE --shard K/{count} --force`",
            missing.len(),
            missing.join(", ")
        ));
    }
    Ok(count)
}

/// What every shard of one run shares: the experiment file's digest and the build.
struct Origin {
    experiment_sha: String,
    build: (Option<String>, String),
}

fn describe_build(b: &(Option<String>, String)) -> String {
    format!(
        "cablebench {} built from {}",
        b.1,
        b.0.as_deref().unwrap_or("an unknown commit")
    )
}

/// Reads shard `shard` from `folder`: checks its manifest against the folder name, `origin`
/// and the plan, adds its tallies to `summary` and its per-pose files (vouched for by size)
/// to `poses_files`; returns its manifest.
fn read_shard(
    plan: &Plan,
    folder: &Path,
    shard: Shard,
    origin: &Origin,
    summary: &mut SummaryBuilder,
    poses_files: &mut Vec<FileRecord>,
) -> Result<Manifest, String> {
    let name = shard.folder_name();
    let manifest_path = folder.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&manifest_path)
        .map_err(|e| format!("cannot read {}: {e}", manifest_path.display()))?;
    let m: Manifest = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not a manifest: {e}", manifest_path.display()))?;
    let record = m.shard.as_ref().ok_or_else(|| {
        format!(
            "{}: not a shard's manifest (no shard record)",
            manifest_path.display()
        )
    })?;
    if (record.index, record.count) != (shard.index, shard.count) {
        return Err(format!(
            "{}: the folder is shard {name} but its manifest says {}/{}",
            manifest_path.display(),
            record.index,
            record.count
        ));
    }
    if m.experiment_sha256 != origin.experiment_sha {
        return Err(format!(
            "shard {name} ran another experiment file (SHA-256 {}, {} has {}): rerun it from this file",
            m.experiment_sha256,
            plan.source_path.display(),
            origin.experiment_sha
        ));
    }
    let theirs = (m.build_commit.clone(), m.cablebench_version.clone());
    if theirs != origin.build {
        return Err(format!(
            "shard {name} was run by {}, this merge is {}: run every shard and the merge with one build",
            describe_build(&theirs),
            describe_build(&origin.build)
        ));
    }
    let expected = plan.shard_pose_count(Some(shard));
    if record.poses != expected || m.poses != expected {
        return Err(format!(
            "shard {name} holds {} poses, shard {shard} of this experiment has {expected}",
            record.poses
        ));
    }
    merge_tallies(plan, folder, shard, &m, summary)?;
    poses_files.extend(vouched_pose_files(folder, shard, &m)?);
    Ok(m)
}

/// Adds the tallies of shard `shard` (manifest `m`) to `summary`, once they are checked to be
/// the file its manifest vouches for and to count exactly this shard's poses.
fn merge_tallies(
    plan: &Plan,
    folder: &Path,
    shard: Shard,
    m: &Manifest,
    summary: &mut SummaryBuilder,
) -> Result<(), String> {
    let name = shard.folder_name();
    let tallies_path = folder.join(TALLIES_FILE);
    let expected = m.files.iter().find(|f| f.name == TALLIES_FILE);
    let (bytes, vouched) = read_vouched(&tallies_path, expected)?;
    if !vouched {
        return Err(format!(
            "{} does not match its manifest: the shard folder holds files of different runs; rerun shard {name} with --force",
            tallies_path.display()
        ));
    }
    let state: SummaryState =
        serde_json::from_slice(&bytes).map_err(|e| format!("{}: {e}", tallies_path.display()))?;
    // The tallies count exactly the poses of this shard, block by block (so no count can
    // exceed the experiment's, nor a sum overflow).
    if state.block_poses() != block_counts(plan, Some(shard)) {
        return Err(format!(
            "{}: its counts are not those of shard {name} of this experiment (the tallies are corrupt or edited): rerun shard {name} with --force",
            tallies_path.display()
        ));
    }
    summary
        .merge(state)
        .map_err(|e| format!("shard {name}: {e}"))
}

/// The per-pose files of a shard, which stay in the shard's folder, each checked to have the
/// size its manifest vouches for and recorded under its path from the merged folder.
fn vouched_pose_files(
    folder: &Path,
    shard: Shard,
    m: &Manifest,
) -> Result<Vec<FileRecord>, String> {
    let name = shard.folder_name();
    let mut records = Vec::new();
    for file in [POSES_FILE, ADMISSIBILITY_FILE] {
        let Some(record) = m.files.iter().find(|f| f.name == file) else {
            continue;
        };
        let path = folder.join(file);
        let size = std::fs::metadata(&path).map(|m| m.len()).ok();
        if size != Some(record.bytes) {
            return Err(format!(
                "{} is missing or not the file its manifest vouches for ({} bytes expected): rerun shard {name} with --force",
                path.display(),
                record.bytes
            ));
        }
        records.push(FileRecord {
            name: format!("{SHARDS_FOLDER}/{name}/{file}"),
            ..record.clone()
        });
    }
    Ok(records)
}

/// The merged run's manifest: the shards' hosts and CPUs joined, their times summed, the
/// earliest start and the first shard's experiment record.
fn merged_manifest(
    plan: &Plan,
    shard_manifests: &[Manifest],
    count: usize,
    files: Vec<FileRecord>,
) -> Manifest {
    let first = &shard_manifests[0];
    let joined = |f: &dyn Fn(&Manifest) -> &str| {
        let mut seen: Vec<&str> = Vec::new();
        for m in shard_manifests {
            if !seen.contains(&f(m)) {
                seen.push(f(m));
            }
        }
        seen.join(", ")
    };
    let started = shard_manifests
        .iter()
        .map(|m| m.started.clone())
        .min()
        .unwrap_or_default();
    let mut merged = describe_run(
        plan,
        shard_manifests.iter().map(|m| m.threads).max().unwrap_or(1),
        started,
        (
            shard_manifests.iter().map(|m| m.solve_seconds).sum(),
            shard_manifests.iter().map(|m| m.write_seconds).sum(),
        ),
        shard_manifests.iter().map(|m| m.rows).sum(),
        files,
    );
    merged.host = joined(&|m| m.host.as_str());
    merged.cpu = joined(&|m| m.cpu.as_str());
    merged.experiment_file = first.experiment_file.clone();
    merged.experiment_commit = first.experiment_commit.clone();
    merged.merged_shards = Some(count);
    merged
}
