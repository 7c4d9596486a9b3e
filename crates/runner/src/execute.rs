//! The parallel solve loop, writing every result straight into column buffers.

use crate::progress::Progress;
use cablebench_experiment::Plan;
use cablebench_model::{required_wrench, wrench_matrix, Pose, Robot};
use cablebench_tda::{assess, static_workspace, FeasibilityPath, Problem, Status};
use rayon::prelude::*;
use std::time::Instant;

/// Method id of the static-workspace test in result files.
pub const STATIC_WORKSPACE: &str = "static-workspace";

/// Poses per parallel work item: large enough that concatenating the chunks is negligible,
/// small enough to balance two to a few dozen threads.
const CHUNK_POSES: usize = 256;

/// The status of one result row: a solver status, or a pose whose W could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowStatus {
    /// What the method (or the static-workspace test) reported.
    Solver(Status),
    /// A cable has zero length or the inputs are not finite: no problem to solve.
    InvalidPose,
}

impl RowStatus {
    /// Stable lower-case name used in result files.
    pub fn as_str(self) -> &'static str {
        match self {
            RowStatus::Solver(s) => s.as_str(),
            RowStatus::InvalidPose => "invalid-pose",
        }
    }
}

/// Result columns of one robot × pose set, pose-major: row `pose · methods + k` holds method
/// `k` (0 = the static-workspace test) at pose `pose`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rows {
    /// Status per row.
    pub status: Vec<RowStatus>,
    /// Admissible (for the static-workspace test: inside W_S).
    pub admissible: Vec<bool>,
    /// μ = ‖f − f_mid‖_∞, NaN without tensions.
    pub mu: Vec<f64>,
    /// ‖W f − w‖, NaN without tensions.
    pub residual: Vec<f64>,
    /// Iterations.
    pub iterations: Vec<u32>,
    /// Wall time of the solve.
    pub time_ns: Vec<u64>,
    /// `cables` tensions per row (NaN where a row has none).
    pub tensions: Vec<f64>,
}

impl Rows {
    fn with_capacity(rows: usize, cables: usize) -> Rows {
        Rows {
            status: Vec::with_capacity(rows),
            admissible: Vec::with_capacity(rows),
            mu: Vec::with_capacity(rows),
            residual: Vec::with_capacity(rows),
            iterations: Vec::with_capacity(rows),
            time_ns: Vec::with_capacity(rows),
            tensions: Vec::with_capacity(rows * cables),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.status.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.status.is_empty()
    }

    fn append(&mut self, other: Rows) {
        self.status.extend_from_slice(&other.status);
        self.admissible.extend_from_slice(&other.admissible);
        self.mu.extend_from_slice(&other.mu);
        self.residual.extend_from_slice(&other.residual);
        self.iterations.extend_from_slice(&other.iterations);
        self.time_ns.extend_from_slice(&other.time_ns);
        self.tensions.extend_from_slice(&other.tensions);
    }

    fn push(
        &mut self,
        status: RowStatus,
        admissible: bool,
        mu: f64,
        residual: f64,
        iterations: u32,
        time_ns: u64,
    ) {
        self.status.push(status);
        self.admissible.push(admissible);
        self.mu.push(mu);
        self.residual.push(residual);
        self.iterations.push(iterations);
        self.time_ns.push(time_ns);
    }
}

/// All results of one robot × pose set.
#[derive(Debug, Clone)]
pub struct Block {
    /// Robot id.
    pub robot: String,
    /// Pose set name.
    pub pose_set: String,
    /// Cables of the robot (tensions per row).
    pub cables: usize,
    /// The poses, in plan order.
    pub poses: Vec<Pose>,
    /// The result columns.
    pub rows: Rows,
}

impl Block {
    /// Row index of method `k` at pose `pose`, for `methods` methods per pose.
    pub fn row(&self, pose: usize, k: usize, methods: usize) -> usize {
        pose * methods + k
    }
}

/// Results of a run, one block per robot × pose set.
#[derive(Debug)]
pub struct RunOutput {
    /// Blocks in plan order (robots outer, pose sets inner).
    pub blocks: Vec<Block>,
    /// Method ids, static-workspace first.
    pub method_ids: Vec<String>,
}

impl RunOutput {
    /// Poses over all blocks.
    pub fn pose_count(&self) -> usize {
        self.blocks.iter().map(|b| b.poses.len()).sum()
    }

    /// Result rows over all blocks.
    pub fn row_count(&self) -> usize {
        self.blocks.iter().map(|b| b.rows.len()).sum()
    }
}

fn solve_pose(plan: &Plan, robot: &Robot, pose: &Pose, out: &mut Rows) {
    let n = robot.cable_count();
    let count = plan.methods.len() + 1;
    let nan_tensions = |out: &mut Rows| out.tensions.extend(std::iter::repeat_n(f64::NAN, n));
    let problem = wrench_matrix(robot, pose).ok().and_then(|w| {
        Problem::new(
            w,
            required_wrench(robot, pose),
            robot.tension_min(),
            robot.tension_max(),
            plan.tolerance,
        )
        .ok()
    });
    let Some(problem) = problem else {
        for _ in 0..count {
            out.push(RowStatus::InvalidPose, false, f64::NAN, f64::NAN, 0, 0);
            nan_tensions(out);
        }
        return;
    };
    let start = Instant::now();
    let ws = static_workspace(&problem, FeasibilityPath::Auto);
    let time_ns = start.elapsed().as_nanos() as u64;
    out.push(
        RowStatus::Solver(ws.status),
        ws.feasible(),
        f64::NAN,
        f64::NAN,
        ws.iterations,
        time_ns,
    );
    nan_tensions(out);
    for method in &plan.methods {
        let start = Instant::now();
        let s = method.solve(&problem);
        let time_ns = start.elapsed().as_nanos() as u64;
        let quality = assess(&problem, &s);
        out.push(
            RowStatus::Solver(s.status),
            quality.admissible,
            quality.mu,
            quality.residual,
            s.iterations,
            time_ns,
        );
        if s.tensions.len() == n {
            out.tensions.extend_from_slice(s.tensions.as_slice());
        } else {
            nan_tensions(out);
        }
    }
}

/// Consecutive poses of one robot × pose set, solved: what [`execute_batches`] hands over.
#[derive(Debug)]
pub struct Batch<'a> {
    /// Robot id.
    pub robot: &'a str,
    /// Pose set name.
    pub pose_set: &'a str,
    /// Cables of the robot (tensions per row).
    pub cables: usize,
    /// Index of the first pose of the batch in its pose set.
    pub first_pose: usize,
    /// The poses of the batch.
    pub poses: &'a [Pose],
    /// Their result columns, pose-major as in [`Block`].
    pub rows: Rows,
}

/// Method ids of `plan` as they appear in result files, static-workspace first.
pub fn method_ids(plan: &Plan) -> Vec<String> {
    let mut ids = vec![STATIC_WORKSPACE.to_string()];
    ids.extend(plan.methods.iter().map(|m| m.id().to_string()));
    ids
}

/// Runs every robot × pose set × method of `plan` on the current rayon pool, `batch_poses`
/// poses at a time, handing each solved batch to `sink` in plan order (so results can be
/// written while memory stays bounded). Stops at the first error of `sink`.
pub fn execute_batches<'p, E>(
    plan: &'p Plan,
    show_progress: bool,
    batch_poses: usize,
    mut sink: impl FnMut(Batch<'p>) -> Result<(), E>,
) -> Result<(), E> {
    let progress = Progress::start(plan.pose_count(), show_progress);
    let count = plan.methods.len() + 1;
    for r in &plan.robots {
        let cables = r.robot.cable_count();
        for set in &plan.pose_sets {
            for (b, poses) in set.poses.chunks(batch_poses.max(1)).enumerate() {
                let chunks: Vec<Rows> = poses
                    .par_chunks(CHUNK_POSES)
                    .map(|poses| {
                        let mut rows = Rows::with_capacity(poses.len() * count, cables);
                        for pose in poses {
                            solve_pose(plan, &r.robot, pose, &mut rows);
                            progress.tick();
                        }
                        rows
                    })
                    .collect();
                let mut rows = Rows::with_capacity(poses.len() * count, cables);
                for chunk in chunks {
                    rows.append(chunk);
                }
                sink(Batch {
                    robot: &r.id,
                    pose_set: &set.name,
                    cables,
                    first_pose: b * batch_poses.max(1),
                    poses,
                    rows,
                })?;
            }
        }
    }
    progress.finish();
    Ok(())
}

/// Runs every robot × pose set × method of `plan` on the current rayon pool and keeps all
/// results in memory.
pub fn execute(plan: &Plan, show_progress: bool) -> RunOutput {
    let mut blocks: Vec<Block> = Vec::new();
    let result: Result<(), std::convert::Infallible> =
        execute_batches(plan, show_progress, usize::MAX, |batch| {
            blocks.push(Block {
                robot: batch.robot.to_string(),
                pose_set: batch.pose_set.to_string(),
                cables: batch.cables,
                poses: batch.poses.to_vec(),
                rows: batch.rows,
            });
            Ok(())
        });
    let Ok(()) = result;
    RunOutput {
        blocks,
        method_ids: method_ids(plan),
    }
}
