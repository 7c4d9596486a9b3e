//! A run's cost, estimated before it starts from a short timed sample of its own poses: every
//! method solves up to [`SAMPLE_POSES`] evenly spaced poses of each robot × pose set, exactly as
//! the run will (same problem, same clock), and its mean time is scaled to the set's size. The
//! CLI uses it to say, before a long run, which methods will take the time.

use crate::execute::{method_ids, set_motions, solve_pose, supported_methods, OutputLayout, Rows};
use cablebench_experiment::Plan;
use std::time::Duration;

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
}

impl Estimate {
    /// Total estimated CPU time of the solves.
    pub fn total(&self) -> Duration {
        self.methods.iter().map(|m| m.time).sum()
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
    let ids = method_ids(plan);
    let layout = OutputLayout::of(plan);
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
            for i in 0..take {
                // Evenly spaced, so a grid's sample spans its whole box.
                let pose = &set.poses[i * n / take];
                solve_pose(
                    plan,
                    &layout,
                    &supported,
                    &r.robot,
                    r.wrench_set.as_ref(),
                    pose,
                    set_motions(set).map(|m| &m[i * n / take]),
                    None,
                    &mut rows,
                    &mut solved,
                );
            }
            sampled += take;
            for (k, cost) in costs.iter_mut().enumerate() {
                let ns: u64 = (0..take).map(|i| rows.time_ns[i * count + k]).sum();
                let mean = ns as f64 / take as f64;
                cost.poses += n;
                cost.time += Duration::from_secs_f64(mean * n as f64 * 1e-9);
            }
        }
    }
    Estimate {
        sampled_poses: sampled,
        methods: costs,
    }
}
