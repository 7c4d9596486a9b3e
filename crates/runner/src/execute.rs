//! The parallel solve loop.

use crate::progress::Progress;
use cablebench_experiment::Plan;
use cablebench_model::{required_wrench, wrench_matrix, Pose};
use cablebench_tda::{assess, static_workspace, FeasibilityPath, Problem};
use rayon::prelude::*;
use std::time::Instant;

/// Method id of the static-workspace test in result files.
pub const STATIC_WORKSPACE: &str = "static-workspace";

/// One method's result at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRow {
    /// Status name.
    pub status: &'static str,
    /// Admissible (for the static-workspace test: inside W_S).
    pub admissible: bool,
    /// Tensions (empty for the static-workspace test and invalid poses).
    pub tensions: Vec<f64>,
    /// μ = ‖f − f_mid‖_∞, NaN without tensions.
    pub mu: f64,
    /// ‖W f − w‖, NaN without tensions.
    pub residual: f64,
    /// Iterations.
    pub iterations: u32,
    /// Wall time of the solve.
    pub time_ns: u64,
}

/// All results of one pose: the static-workspace test first, then the plan's methods.
#[derive(Debug, Clone)]
pub struct PoseOutcome {
    /// Pose.
    pub pose: Pose,
    /// One row per method, static-workspace first.
    pub rows: Vec<MethodRow>,
}

/// Results of a run, grouped by robot and pose set, poses in plan order.
#[derive(Debug)]
pub struct RunOutput {
    /// (robot id, pose set name, outcomes).
    pub blocks: Vec<(String, String, Vec<PoseOutcome>)>,
    /// Method ids, static-workspace first.
    pub method_ids: Vec<String>,
}

fn invalid(status: &'static str, count: usize) -> Vec<MethodRow> {
    (0..count)
        .map(|_| MethodRow {
            status,
            admissible: false,
            tensions: vec![],
            mu: f64::NAN,
            residual: f64::NAN,
            iterations: 0,
            time_ns: 0,
        })
        .collect()
}

fn solve_pose(plan: &Plan, robot: &cablebench_model::Robot, pose: &Pose) -> Vec<MethodRow> {
    let count = plan.methods.len() + 1;
    let Ok(w) = wrench_matrix(robot, pose) else {
        return invalid("invalid-pose", count);
    };
    let Ok(problem) = Problem::new(
        w,
        required_wrench(robot, pose),
        robot.tension_min(),
        robot.tension_max(),
        plan.tolerance,
    ) else {
        return invalid("invalid-pose", count);
    };
    let mut rows = Vec::with_capacity(count);
    let start = Instant::now();
    let ws = static_workspace(&problem, FeasibilityPath::Auto);
    let time_ns = start.elapsed().as_nanos() as u64;
    rows.push(MethodRow {
        status: ws.status.as_str(),
        admissible: ws.feasible(),
        tensions: vec![],
        mu: f64::NAN,
        residual: f64::NAN,
        iterations: ws.iterations,
        time_ns,
    });
    for method in &plan.methods {
        let start = Instant::now();
        let s = method.solve(&problem);
        let time_ns = start.elapsed().as_nanos() as u64;
        let quality = assess(&problem, &s);
        rows.push(MethodRow {
            status: s.status.as_str(),
            admissible: quality.admissible,
            mu: quality.mu,
            residual: quality.residual,
            tensions: s.tensions.iter().copied().collect(),
            iterations: s.iterations,
            time_ns,
        });
    }
    rows
}

/// Runs every robot × pose set × method of `plan` on the current rayon pool.
pub fn execute(plan: &Plan, show_progress: bool) -> RunOutput {
    let progress = Progress::start(plan.pose_count(), show_progress);
    let mut blocks = Vec::new();
    for r in &plan.robots {
        for set in &plan.pose_sets {
            let outcomes: Vec<PoseOutcome> = set
                .poses
                .par_iter()
                .with_min_len(64)
                .map(|pose| {
                    let rows = solve_pose(plan, &r.robot, pose);
                    progress.tick();
                    PoseOutcome { pose: *pose, rows }
                })
                .collect();
            blocks.push((r.id.clone(), set.name.clone(), outcomes));
        }
    }
    progress.finish();
    let mut method_ids = vec![STATIC_WORKSPACE.to_string()];
    method_ids.extend(plan.methods.iter().map(|m| m.id().to_string()));
    RunOutput { blocks, method_ids }
}
