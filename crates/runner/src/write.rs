//! Turning a [`RunOutput`] into Parquet tables and writing all three files atomically.

use crate::execute::{execute, RunOutput, STATIC_WORKSPACE};
use crate::manifest::{self, Manifest, PoseSetInfo, PublishedInfo};
use crate::RunnerError;
use cablebench_experiment::Plan;
use cablebench_experiment::PoseSetKind;
use polars::prelude::*;
use polars_io::parquet::write::ParquetWriter;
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
    let t0 = Instant::now();
    let output = pool.install(|| execute(plan, options.progress));
    let solve_seconds = t0.elapsed().as_secs_f64();
    let mut poses = poses_frame(plan, &output).map_err(|e| parquet_err(out, "poses.parquet", e))?;
    let rows = poses.height();
    write_parquet(&mut poses, &out.join("poses.parquet"))?;
    drop(poses);
    let summary = summarize(plan, &output);
    let mut summary_df =
        summary_frame(&summary).map_err(|e| parquet_err(out, "summary.parquet", e))?;
    write_parquet(&mut summary_df, &out.join("summary.parquet"))?;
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
        poses: plan.pose_count(),
        methods: output.method_ids.len(),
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
            .finish(df)
            .map(|_| ())
            .map_err(|e| e.to_string())
    })
}

fn poses_frame(plan: &Plan, output: &RunOutput) -> PolarsResult<DataFrame> {
    let methods: Vec<Option<cablebench_tda::MethodColumns>> = std::iter::once(None)
        .chain(plan.methods.iter().map(|m| Some(m.columns())))
        .collect();
    let rows: usize = output.blocks.iter().map(|b| b.2.len()).sum::<usize>() * methods.len();
    let mut pose_id = Vec::with_capacity(rows);
    let mut robot = Vec::with_capacity(rows);
    let mut pose_set = Vec::with_capacity(rows);
    let (mut x, mut y, mut z) = (
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
    );
    let (mut roll, mut pitch, mut yaw) = (
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
        Vec::with_capacity(rows),
    );
    let mut method = Vec::with_capacity(rows);
    let mut objective = Vec::with_capacity(rows);
    let mut p = Vec::with_capacity(rows);
    let mut constraint = Vec::with_capacity(rows);
    let mut reference = Vec::with_capacity(rows);
    let mut solver = Vec::with_capacity(rows);
    let mut status = Vec::with_capacity(rows);
    let mut admissible = Vec::with_capacity(rows);
    let mut mu = Vec::with_capacity(rows);
    let mut residual = Vec::with_capacity(rows);
    let mut iterations = Vec::with_capacity(rows);
    let mut time_ns = Vec::with_capacity(rows);
    let n_values: usize = output
        .blocks
        .iter()
        .flat_map(|b| b.2.iter())
        .flat_map(|o| o.rows.iter())
        .map(|r| r.tensions.len())
        .sum();
    let mut tensions = ListPrimitiveChunkedBuilder::<Float64Type>::new(
        "tensions".into(),
        rows,
        n_values,
        DataType::Float64,
    );
    for (robot_id, set_name, outcomes) in &output.blocks {
        for (i, outcome) in outcomes.iter().enumerate() {
            let (r, pi, ya) = outcome.pose.rpy();
            for (k, row) in outcome.rows.iter().enumerate() {
                pose_id.push(i as u32);
                robot.push(robot_id.as_str());
                pose_set.push(set_name.as_str());
                x.push(outcome.pose.position.x);
                y.push(outcome.pose.position.y);
                z.push(outcome.pose.position.z);
                roll.push(r);
                pitch.push(pi);
                yaw.push(ya);
                method.push(output.method_ids[k].as_str());
                match &methods[k] {
                    None => {
                        objective.push("feasibility");
                        p.push(f64::NAN);
                        constraint.push("box");
                        reference.push("zero");
                        solver.push("auto");
                    }
                    Some(c) => {
                        objective.push(c.objective);
                        p.push(c.p);
                        constraint.push(c.constraint.as_str());
                        reference.push(c.reference.as_str());
                        solver.push(c.solver);
                    }
                }
                status.push(row.status);
                admissible.push(row.admissible);
                tensions.append_slice(&row.tensions);
                mu.push(row.mu);
                residual.push(row.residual);
                iterations.push(row.iterations);
                time_ns.push(row.time_ns);
            }
        }
    }
    DataFrame::new_infer_height(vec![
        Column::new("pose_id".into(), pose_id),
        Column::new("robot".into(), robot),
        Column::new("pose_set".into(), pose_set),
        Column::new("x".into(), x),
        Column::new("y".into(), y),
        Column::new("z".into(), z),
        Column::new("roll".into(), roll),
        Column::new("pitch".into(), pitch),
        Column::new("yaw".into(), yaw),
        Column::new("method".into(), method),
        Column::new("objective".into(), objective),
        Column::new("p".into(), p),
        Column::new("constraint".into(), constraint),
        Column::new("reference".into(), reference),
        Column::new("solver".into(), solver),
        Column::new("status".into(), status),
        Column::new("admissible".into(), admissible),
        tensions.finish().into_series().into_column(),
        Column::new("mu".into(), mu),
        Column::new("residual".into(), residual),
        Column::new("iterations".into(), iterations),
        Column::new("time_ns".into(), time_ns),
    ])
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

/// Per robot × pose set × method: counts, percentage, mean μ over admissible poses, timing.
pub fn summarize(plan: &Plan, output: &RunOutput) -> Vec<SummaryRow> {
    let columns: Vec<(String, f64, String, String, String)> = std::iter::once((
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
    let mut out = Vec::new();
    for (robot, set, outcomes) in &output.blocks {
        for (k, id) in output.method_ids.iter().enumerate() {
            let rows = outcomes.iter().map(|o| &o.rows[k]);
            let admissible: Vec<_> = rows.clone().filter(|r| r.admissible).collect();
            let mut times: Vec<u64> = rows.map(|r| r.time_ns).collect();
            times.sort_unstable();
            let mean_mu = if id == STATIC_WORKSPACE || admissible.is_empty() {
                f64::NAN
            } else {
                admissible.iter().map(|r| r.mu).sum::<f64>() / admissible.len() as f64
            };
            out.push(SummaryRow {
                robot: robot.clone(),
                pose_set: set.clone(),
                method: id.clone(),
                objective: columns[k].0.clone(),
                p: columns[k].1,
                constraint: columns[k].2.clone(),
                reference: columns[k].3.clone(),
                solver: columns[k].4.clone(),
                poses: outcomes.len() as u64,
                admissible: admissible.len() as u64,
                percent: 100.0 * admissible.len() as f64 / outcomes.len().max(1) as f64,
                mean_mu,
                median_ns: percentile(&times, 0.5),
                p95_ns: percentile(&times, 0.95),
            });
        }
    }
    out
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
