//! Streaming solved batches into Parquet and writing all three files atomically.

use crate::encode::PosesWriter;
use crate::execute::{execute_batches, method_ids, Batch, STATIC_WORKSPACE};
use crate::manifest::{self, Manifest, PoseSetInfo, PublishedInfo};
use crate::RunnerError;
use cablebench_experiment::Plan;
use cablebench_experiment::PoseSetKind;
use polars::prelude::*;
use polars_io::parquet::write::{ParquetCompression, ParquetWriter};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Worker threads (0: all cores).
    pub threads: usize,
    /// Overwrite existing results.
    pub force: bool,
    /// Show a progress line when stderr is a terminal.
    pub progress: bool,
    /// Poses solved and written per batch (one Parquet row group); results do not depend on
    /// it. [`DEFAULT_BATCH_POSES`] unless testing.
    pub batch_poses: usize,
}

/// One row of `summary.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryRow {
    /// Robot id.
    pub robot: String,
    /// Pose set.
    pub pose_set: String,
    /// Method id.
    pub method: String,
    /// Objective (`feasibility` for the static-workspace test).
    pub objective: String,
    /// Norm order, NaN when none.
    pub p: f64,
    /// Declared constraint.
    pub constraint: String,
    /// Norm reference.
    pub reference: String,
    /// Solver path.
    pub solver: String,
    /// Poses.
    pub poses: u64,
    /// Admissible poses.
    pub admissible: u64,
    /// 100 · admissible / poses.
    pub percent: f64,
    /// Mean μ over admissible poses (Eq. 14 on a uniform grid), NaN when none.
    pub mean_mu: f64,
    /// Median time per solve, ns.
    pub median_ns: f64,
    /// 95th percentile time per solve, ns.
    pub p95_ns: f64,
}

/// Poses solved and written per batch (one Parquet row group): bounds memory to a few tens of
/// MB whatever the grid, while keeping row groups large enough to read fast.
pub const DEFAULT_BATCH_POSES: usize = 4096;

const FILES: [&str; 3] = ["poses.parquet", "summary.parquet", "manifest.json"];

/// A rayon pool with `threads` workers (0: one per core).
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, RunnerError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|_| RunnerError::Threads(threads))
}

/// Runs `plan` and writes its results into `options.out_dir`.
pub fn run(plan: &Plan, options: &RunOptions) -> Result<Manifest, RunnerError> {
    let out = &options.out_dir;
    if !options.force {
        if let Some(existing) = FILES.iter().map(|f| out.join(f)).find(|p| p.exists()) {
            return Err(RunnerError::Exists(
                existing.parent().unwrap_or(out).to_path_buf(),
            ));
        }
    }
    std::fs::create_dir_all(out).map_err(|source| RunnerError::Io {
        path: out.clone(),
        source,
    })?;
    // Probe writability before spending minutes solving.
    let probe = out.join(format!(".write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|source| RunnerError::Io {
        path: out.clone(),
        source,
    })?;
    let _ = std::fs::remove_file(&probe);
    // The manifest marks a complete run: remove the old one first so an interrupted overwrite
    // never looks complete.
    let old_manifest = out.join("manifest.json");
    if old_manifest.exists() {
        std::fs::remove_file(&old_manifest).map_err(|source| RunnerError::Io {
            path: old_manifest.clone(),
            source,
        })?;
    }
    let started = manifest::now_rfc3339();
    let pool = thread_pool(options.threads)?;
    let threads = pool.current_num_threads();
    let ids = method_ids(plan);
    let width = plan
        .robots
        .iter()
        .map(|r| r.robot.cable_count())
        .max()
        .unwrap_or(0);
    let mut summary = SummaryBuilder::new(plan);
    let mut rows = 0usize;
    let poses_path = out.join("poses.parquet");
    let t0 = Instant::now();
    let mut solve_seconds = 0.0;
    write_atomic(&poses_path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        let mut writer = PosesWriter::new(std::io::BufWriter::new(file), width, &ids)?;
        // Encoding batch k overlaps solving batch k + 1: a writer thread takes solved batches
        // through a one-slot channel (at most three batches are alive at a time) and encodes
        // their columns as tasks on the same pool, so the cores stay busy with whichever work
        // is ready.
        std::thread::scope(|scope| {
            let (send, receive) = std::sync::mpsc::sync_channel::<Batch<'_>>(1);
            let pool = &pool;
            let encoder = scope.spawn(move || -> Result<_, String> {
                for batch in receive {
                    let group = pool.install(|| writer.encode(batch))?;
                    writer.write(group)?;
                }
                Ok(writer)
            });
            // This thread is no pool worker: while it waits for the writer to take a batch,
            // every worker can encode.
            let solved =
                execute_batches(plan, pool, options.progress, options.batch_poses, |batch| {
                    summary.add(&batch);
                    rows += batch.rows.len();
                    // A closed channel means the writer failed; its error is reported below.
                    send.send(batch).map_err(|_| ())
                });
            drop(send);
            solve_seconds = t0.elapsed().as_secs_f64();
            let writer = encoder
                .join()
                .map_err(|_| "the Parquet writer thread panicked".to_string())??;
            solved.map_err(|()| "the Parquet writer stopped".to_string())?;
            let mut file = writer.finish()?;
            file.flush().map_err(|e| e.to_string())?;
            Ok(())
        })
    })?;
    let mut summary_df =
        summary_frame(&summary.finish()).map_err(|e| parquet_err(out, "summary.parquet", e))?;
    write_parquet(&mut summary_df, &out.join("summary.parquet"))?;
    let write_seconds = t0.elapsed().as_secs_f64() - solve_seconds;
    let manifest = Manifest {
        experiment: plan.name.clone(),
        experiment_file: plan.source_path.display().to_string(),
        experiment_sha256: manifest::sha256_hex(plan.source_text.as_bytes()),
        experiment_text: plan.source_text.clone(),
        git_commit: manifest::git_commit(),
        cablebench_version: env!("CARGO_PKG_VERSION").to_string(),
        host: manifest::host(),
        cpu: manifest::cpu(),
        threads,
        started,
        finished: manifest::now_rfc3339(),
        solve_seconds,
        write_seconds,
        poses: plan.pose_count(),
        methods: ids.len(),
        rows,
        tolerance: plan.tolerance,
        pose_sets: plan
            .pose_sets
            .iter()
            .map(|s| PoseSetInfo {
                name: s.name.clone(),
                kind: match s.kind {
                    PoseSetKind::Box => "box",
                    PoseSetKind::Slice { .. } => "slice",
                    PoseSetKind::List => "list",
                }
                .into(),
                z: match s.kind {
                    PoseSetKind::Slice { z } => Some(z),
                    _ => None,
                },
                step: s.step,
                convention: s.convention.map(|c| c.as_str().to_string()),
                poses: s.poses.len(),
            })
            .collect(),
        published: plan.published.as_ref().map(|p| PublishedInfo {
            source: p.source.clone(),
            pose_set: p.pose_set.clone(),
            static_workspace: p.static_workspace,
            methods: p
                .methods
                .iter()
                .map(|(k, v)| (k.clone(), (v.percent, v.mu)))
                .collect(),
        }),
        discussion: plan.discussion.clone(),
    };
    let json = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    write_atomic(&out.join("manifest.json"), |path| {
        std::fs::write(path, json.as_bytes()).map_err(|e| e.to_string())
    })?;
    Ok(manifest)
}

fn parquet_err(out: &Path, file: &str, e: PolarsError) -> RunnerError {
    RunnerError::Parquet {
        path: out.join(file),
        message: e.to_string(),
    }
}

/// Writes through a temporary sibling and renames, so a failure leaves no complete-looking file.
fn write_atomic(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), RunnerError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    if let Err(message) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(RunnerError::Parquet {
            path: path.to_path_buf(),
            message,
        });
    }
    std::fs::rename(&tmp, path).map_err(|source| RunnerError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn write_parquet(df: &mut DataFrame, path: &Path) -> Result<(), RunnerError> {
    write_atomic(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
        ParquetWriter::new(file)
            .with_compression(ParquetCompression::Lz4Raw)
            .finish(df)
            .map(|_| ())
            .map_err(|e| e.to_string())
    })
}

fn percentile(sorted: &[u64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    // Linear interpolation between closest ranks.
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] as f64 + (sorted[hi] as f64 - sorted[lo] as f64) * (pos - lo as f64)
}

/// Accumulates `summary.parquet` batch by batch: per robot × pose set × method, counts,
/// percentage, mean μ over admissible poses (summed in pose order), timing percentiles.
struct SummaryBuilder {
    /// objective, p, constraint, reference, solver per method column.
    params: Vec<(String, f64, String, String, String)>,
    ids: Vec<String>,
    /// (robot, pose set, per method: poses, admissible, Σμ, times).
    blocks: Vec<(String, String, Vec<MethodTally>)>,
}

#[derive(Default, Clone)]
struct MethodTally {
    poses: u64,
    admissible: u64,
    mu_sum: f64,
    times: Vec<u64>,
}

impl SummaryBuilder {
    fn new(plan: &Plan) -> Self {
        let params = std::iter::once((
            "feasibility".to_string(),
            f64::NAN,
            "box".to_string(),
            "zero".to_string(),
            "auto".to_string(),
        ))
        .chain(plan.methods.iter().map(|m| {
            let c = m.columns();
            (
                c.objective.to_string(),
                c.p,
                c.constraint.as_str().to_string(),
                c.reference.as_str().to_string(),
                c.solver.to_string(),
            )
        }))
        .collect();
        SummaryBuilder {
            params,
            ids: method_ids(plan),
            blocks: Vec::new(),
        }
    }

    fn add(&mut self, batch: &Batch<'_>) {
        let count = self.ids.len();
        // Batches of a robot × pose set arrive in order; the first starts at pose 0.
        if batch.first_pose == 0 || self.blocks.is_empty() {
            self.blocks.push((
                batch.robot.to_string(),
                batch.pose_set.to_string(),
                vec![MethodTally::default(); count],
            ));
        }
        let tallies = &mut self.blocks.last_mut().expect("pushed above").2;
        for (r, &admissible) in batch.rows.admissible.iter().enumerate() {
            let t = &mut tallies[r % count];
            t.poses += 1;
            if admissible {
                t.admissible += 1;
                t.mu_sum += batch.rows.mu[r];
            }
            t.times.push(batch.rows.time_ns[r]);
        }
    }

    fn finish(self) -> Vec<SummaryRow> {
        let mut out = Vec::new();
        for (robot, pose_set, tallies) in self.blocks {
            for (k, mut t) in tallies.into_iter().enumerate() {
                t.times.sort_unstable();
                let mean_mu = if self.ids[k] == STATIC_WORKSPACE || t.admissible == 0 {
                    f64::NAN
                } else {
                    t.mu_sum / t.admissible as f64
                };
                let p = &self.params[k];
                out.push(SummaryRow {
                    robot: robot.clone(),
                    pose_set: pose_set.clone(),
                    method: self.ids[k].clone(),
                    objective: p.0.clone(),
                    p: p.1,
                    constraint: p.2.clone(),
                    reference: p.3.clone(),
                    solver: p.4.clone(),
                    poses: t.poses,
                    admissible: t.admissible,
                    percent: 100.0 * t.admissible as f64 / t.poses.max(1) as f64,
                    mean_mu,
                    median_ns: percentile(&t.times, 0.5),
                    p95_ns: percentile(&t.times, 0.95),
                });
            }
        }
        out
    }
}

fn summary_frame(rows: &[SummaryRow]) -> PolarsResult<DataFrame> {
    DataFrame::new_infer_height(vec![
        Column::new(
            "robot".into(),
            rows.iter().map(|r| r.robot.as_str()).collect::<Vec<_>>(),
        ),
        Column::new(
            "pose_set".into(),
            rows.iter().map(|r| r.pose_set.as_str()).collect::<Vec<_>>(),
        ),
        Column::new(
            "method".into(),
            rows.iter().map(|r| r.method.as_str()).collect::<Vec<_>>(),
        ),
        Column::new(
            "objective".into(),
            rows.iter()
                .map(|r| r.objective.as_str())
                .collect::<Vec<_>>(),
        ),
        Column::new("p".into(), rows.iter().map(|r| r.p).collect::<Vec<_>>()),
        Column::new(
            "constraint".into(),
            rows.iter()
                .map(|r| r.constraint.as_str())
                .collect::<Vec<_>>(),
        ),
        Column::new(
            "reference".into(),
            rows.iter()
                .map(|r| r.reference.as_str())
                .collect::<Vec<_>>(),
        ),
        Column::new(
            "solver".into(),
            rows.iter().map(|r| r.solver.as_str()).collect::<Vec<_>>(),
        ),
        Column::new(
            "poses".into(),
            rows.iter().map(|r| r.poses).collect::<Vec<_>>(),
        ),
        Column::new(
            "admissible".into(),
            rows.iter().map(|r| r.admissible).collect::<Vec<_>>(),
        ),
        Column::new(
            "percent".into(),
            rows.iter().map(|r| r.percent).collect::<Vec<_>>(),
        ),
        Column::new(
            "mean_mu".into(),
            rows.iter().map(|r| r.mean_mu).collect::<Vec<_>>(),
        ),
        Column::new(
            "median_ns".into(),
            rows.iter().map(|r| r.median_ns).collect::<Vec<_>>(),
        ),
        Column::new(
            "p95_ns".into(),
            rows.iter().map(|r| r.p95_ns).collect::<Vec<_>>(),
        ),
    ])
}
