//! A run's cost, estimated before it starts from a short timed sample of its own poses: every
//! method solves up to [`SAMPLE_POSES`] evenly spaced poses of each robot × pose set, exactly as
//! the run will (same problem, same clock), and its mean time is scaled to the set's size. The
//! CLI uses it to say, before a long run, which methods will take the time, and `estimate`
//! prints it with the size of `poses.parquet`: the sampled rows are encoded by the run's own
//! writer ([`PosesWriter`]), and their bytes per row (beyond an empty file's) scaled to the run's
//! rows.

use crate::encode::PosesWriter;
use crate::execute::{
    method_ids, set_motions, solve_pose, supported_methods, Batch, OutputLayout, Rows,
};
use cablebench_experiment::Plan;
use cablebench_model::{Motion, Pose};
use cablebench_results::Outputs;
use std::time::{Duration, Instant};

/// Poses timed per robot × pose set: enough for a mean within tens of percent on these
/// workloads, few enough that even milliseconds-per-solve methods sample in well under a second.
pub const SAMPLE_POSES: usize = 24;

/// The estimated single-thread cost of one method over the whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodCost {
    /// Method id (the static-workspace test is `static-workspace`).
    pub method: String,
    /// Poses it will solve (over every robot and pose set).
    pub poses: usize,
    /// Estimated CPU time of those solves.
    pub time: Duration,
}

/// The estimated cost of a run, per method.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// Poses timed in all.
    pub sampled_poses: usize,
    /// One entry per result column of the run, in plan order (static-workspace first).
    pub methods: Vec<MethodCost>,
    /// Estimated CPU time of the whole per-pose work (W and its factorization, every method,
    /// the admissibility of every row), scaled from the sample's wall time: what a run's
    /// solving stage costs, beyond the methods' own clocks in [`MethodCost::time`].
    pub per_pose_work: Duration,
    /// Rows of the run's `poses.parquet` (poses × methods, every robot and pose set).
    pub rows: u64,
    /// Bytes per row of the sampled rows as the run's writer encodes them (the file's fixed
    /// part, footer and schema, taken out); `None` unless the size was asked for.
    pub bytes_per_row: Option<f64>,
    /// Bytes of an empty `poses.parquet` of this run (schema and footer); `None` likewise.
    pub fixed_bytes: Option<u64>,
}

impl Estimate {
    /// Total estimated CPU time of the solves.
    pub fn total(&self) -> Duration {
        self.methods.iter().map(|m| m.time).sum()
    }

    /// The estimated size of `poses.parquet`, bytes, when the size was measured. The sample's
    /// row groups are small, which compresses less well than the run's, so this errs high.
    pub fn poses_parquet_bytes(&self) -> Option<f64> {
        Some(self.fixed_bytes? as f64 + self.bytes_per_row? * self.rows as f64)
    }

    /// Methods sorted by decreasing estimated time.
    pub fn slowest(&self) -> Vec<&MethodCost> {
        let mut v: Vec<&MethodCost> = self.methods.iter().collect();
        v.sort_by_key(|m| std::cmp::Reverse(m.time));
        v
    }
}

/// Times up to `per_set` evenly spaced poses of every robot × pose set with every method, on
/// the calling thread, and scales each method's mean to the run's pose counts.
pub fn estimate(plan: &Plan, per_set: usize) -> Estimate {
    sample(plan, per_set, false).expect("no encoding, no error")
}

/// [`estimate`], and the size of `poses.parquet` from the sampled rows encoded by the run's
/// writer; an error only when encoding fails.
pub fn estimate_with_size(plan: &Plan, per_set: usize) -> Result<Estimate, String> {
    sample(plan, per_set, true)
}

fn sample(plan: &Plan, per_set: usize, size: bool) -> Result<Estimate, String> {
    let ids = method_ids(plan);
    let layout = OutputLayout::of(plan);
    let output_names: Vec<&str> = layout.names.iter().map(|o| o.name).collect();
    let width = plan
        .robots
        .iter()
        .map(|r| r.robot.cable_count())
        .max()
        .unwrap_or(0);
    let motion = plan.pose_sets.iter().any(|s| s.trajectory.is_some());
    let writer = || {
        PosesWriter::new(
            Vec::new(),
            width,
            &ids,
            &output_names,
            motion,
            Outputs::default(),
        )
    };
    let fixed_bytes = if size {
        Some(writer()?.finish()?.len() as u64)
    } else {
        None
    };
    let mut encoder = if size { Some(writer()?) } else { None };
    let mut sampled_rows = 0u64;
    let mut per_pose_work = Duration::ZERO;
    let mut costs: Vec<MethodCost> = ids
        .iter()
        .map(|id| MethodCost {
            method: id.clone(),
            poses: 0,
            time: Duration::ZERO,
        })
        .collect();
    let count = ids.len();
    let mut sampled = 0;
    let mut solved = Vec::new();
    for r in &plan.robots {
        let cables = r.robot.cable_count();
        let supported = supported_methods(plan, cables);
        for set in &plan.pose_sets {
            let n = set.poses.len();
            let take = per_set.min(n);
            if take == 0 {
                continue;
            }
            let mut rows = Rows::with_capacity(take * count, cables, layout.len());
            // Evenly spaced, so a grid's sample spans its whole box.
            let picked: Vec<usize> = (0..take).map(|i| i * n / take).collect();
            let started = Instant::now();
            for &k in &picked {
                solve_pose(
                    plan,
                    &layout,
                    &supported,
                    &r.robot,
                    r.wrench_set.as_ref(),
                    &set.poses.get(k),
                    set_motions(set).map(|m| &m[k]),
                    None,
                    &mut rows,
                    &mut solved,
                );
            }
            per_pose_work += started.elapsed().mul_f64(n as f64 / take as f64);
            sampled += take;
            for (k, cost) in costs.iter_mut().enumerate() {
                let ns: u64 = (0..take).map(|i| rows.time_ns[i * count + k]).sum();
                let mean = ns as f64 / take as f64;
                cost.poses += n;
                cost.time += Duration::from_secs_f64(mean * n as f64 * 1e-9);
            }
            if let Some(encoder) = encoder.as_mut() {
                let poses: Vec<Pose> = picked.iter().map(|&k| set.poses.get(k)).collect();
                let motions: Option<Vec<Motion>> = (set.motions.len() == set.poses.len()
                    && !set.motions.is_empty())
                .then(|| picked.iter().map(|&k| set.motions[k]).collect());
                sampled_rows += (take * count) as u64;
                let group = encoder.encode(Batch {
                    robot: &r.id,
                    pose_set: &set.name,
                    cables,
                    first_pose: 0,
                    poses: std::borrow::Cow::Borrowed(&poses),
                    motions: motions.as_deref(),
                    rows,
                })?;
                encoder.write(group)?;
            }
        }
    }
    let rows: u64 = plan
        .pose_sets
        .iter()
        .map(|s| s.poses.len() as u64)
        .sum::<u64>()
        * plan.robots.len() as u64
        * ids.len() as u64;
    let bytes_per_row = match (encoder, fixed_bytes) {
        (Some(encoder), Some(fixed)) if sampled_rows > 0 => {
            let total = encoder.finish()?.len() as u64;
            Some(total.saturating_sub(fixed) as f64 / sampled_rows as f64)
        }
        _ => None,
    };
    Ok(Estimate {
        sampled_poses: sampled,
        methods: costs,
        per_pose_work,
        rows,
        bytes_per_row,
        fixed_bytes,
    })
}
