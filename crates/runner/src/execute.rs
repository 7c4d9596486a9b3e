//! The parallel solve loop, writing every result straight into column buffers.

use crate::physics::{cable_values, CABLE_OUTPUTS, COMMON_STIFFNESS, ON_COMMON_POSES, STIFFNESS};
use crate::progress::Progress;
use cablebench_experiment::{Plan, PoseSet, Shard};
use cablebench_model::interference::InterferenceModel;
use cablebench_model::{
    dynamic_required_wrench, required_wrench, wrench_matrix, wrench_matrix_into,
    wrench_matrix_lanes, CablePhysics, Motion, Pose, PoseDynamics, Robot,
};
use cablebench_tda::clock;
use cablebench_tda::{
    FamilyRole, OutputInfo, PoseData, PoseInputs, Problem, Solution, Status, WrenchSet, LANES,
};
use nalgebra::{DVector, Vector6};
use rayon::prelude::*;
use std::borrow::Cow;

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
    /// Number of distinct row statuses.
    pub const COUNT: usize = Status::ALL.len() + 1;

    /// Stable lower-case name used in result files.
    pub fn as_str(self) -> &'static str {
        match self {
            RowStatus::Solver(s) => s.as_str(),
            RowStatus::InvalidPose => "invalid-pose",
        }
    }

    /// A dense index in `0..COUNT`: solver statuses in [`Status::ALL`] order, then
    /// `invalid-pose`.
    pub fn index(self) -> usize {
        match self {
            RowStatus::Solver(s) => Status::ALL
                .iter()
                .position(|&a| a == s)
                .expect("ALL lists every status"),
            RowStatus::InvalidPose => Status::ALL.len(),
        }
    }

    /// The status with dense index `index`.
    pub(crate) fn from_index(index: usize) -> Option<RowStatus> {
        match Status::ALL.get(index) {
            Some(&s) => Some(RowStatus::Solver(s)),
            None if index == Status::ALL.len() => Some(RowStatus::InvalidPose),
            None => None,
        }
    }
}

/// Result columns of consecutive poses of one robot × pose set, pose-major: row
/// `pose · methods + k` holds method `k` of the plan (its always-run methods first) at pose
/// `pose`.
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
    /// [`OutputLayout::names`]`.len()` declared outputs per row (NaN where a row has none).
    pub outputs: Vec<f64>,
    /// Along a trajectory with warm starts: the wall time of the row's warm solve (0 where
    /// none was made). Empty when no row has one (every run without warm starts: a batch's
    /// rows then carry no two columns of zeros and NaNs through the fold).
    pub warm_ns: Vec<u64>,
    /// The largest `|f_warm − f_cold|` of that solve (NaN where none was made or neither has
    /// tensions; infinite where only one has); empty exactly when `warm_ns` is.
    pub warm_gap: Vec<f64>,
}

/// The union of the extra per-pose outputs the plan's families declare (one `poses.parquet`
/// column each, by name), and where each method's outputs go in it.
#[derive(Debug, Clone, Default)]
pub struct OutputLayout {
    /// The output columns, in order of first declaration.
    pub names: Vec<&'static OutputInfo>,
    /// Per plan method, the column of each of its family's outputs.
    positions: Vec<Vec<usize>>,
    /// Per plan method, the columns of [`CABLE_OUTPUTS`] (distribution methods of a run with
    /// cable properties only).
    cable_positions: Vec<Option<Vec<usize>>>,
}

impl OutputLayout {
    /// The layout of `plan`'s methods.
    pub fn of(plan: &Plan) -> OutputLayout {
        let mut layout = OutputLayout::default();
        let cables = plan.robots.iter().any(|r| r.robot.cables().is_some());
        for method in &plan.methods {
            let family = method.meta().family;
            let positions = family.outputs.iter().map(|o| layout.column(o)).collect();
            layout.positions.push(positions);
            let with_tensions = family.role != FamilyRole::Workspace;
            let cable = (cables && with_tensions)
                .then(|| CABLE_OUTPUTS.iter().map(|o| layout.column(o)).collect());
            layout.cable_positions.push(cable);
        }
        layout
    }

    /// The column of output `info`, added at the end when new.
    fn column(&mut self, info: &'static OutputInfo) -> usize {
        match self.names.iter().position(|o| o.name == info.name) {
            Some(k) => k,
            None => {
                self.names.push(info);
                self.names.len() - 1
            }
        }
    }

    /// Number of output columns.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the plan declares none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
}

impl Rows {
    pub(crate) fn with_capacity(rows: usize, cables: usize, outputs: usize) -> Rows {
        Rows {
            status: Vec::with_capacity(rows),
            admissible: Vec::with_capacity(rows),
            mu: Vec::with_capacity(rows),
            residual: Vec::with_capacity(rows),
            iterations: Vec::with_capacity(rows),
            time_ns: Vec::with_capacity(rows),
            tensions: Vec::with_capacity(rows * cables),
            outputs: Vec::with_capacity(rows * outputs),
            warm_ns: Vec::new(),
            warm_gap: Vec::new(),
        }
    }

    /// Records the warm solve of the last row (its time and gap), the rows before it without
    /// one given `(0, NaN)`.
    fn set_last_warm(&mut self, ns: u64, gap: f64) {
        self.warm_to(self.len() - 1);
        self.warm_ns.push(ns);
        self.warm_gap.push(gap);
    }

    /// Gives the rows after the last warm solve `(0, NaN)`, so the warm columns are empty or
    /// one entry per row.
    fn pad_warm(&mut self) {
        if !self.warm_ns.is_empty() {
            self.warm_to(self.len());
        }
    }

    /// The warm columns cut or padded with `(0, NaN)` to `rows` entries.
    fn warm_to(&mut self, rows: usize) {
        self.warm_ns.resize(rows, 0);
        self.warm_gap.resize(rows, f64::NAN);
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
        self.outputs.extend_from_slice(&other.outputs);
        if !(self.warm_ns.is_empty() && other.warm_ns.is_empty()) {
            // Rows without warm columns get `(0, NaN)`, so both keep one entry per row.
            self.warm_to(self.len() - other.len());
            self.warm_ns.extend_from_slice(&other.warm_ns);
            self.warm_gap.extend_from_slice(&other.warm_gap);
            self.pad_warm();
        }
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

/// Which methods of `plan` run on `robot` (its cable count and the per-pose data each needs):
/// the others are not called, and their rows say `unsupported`.
pub(crate) fn supported_methods(plan: &Plan, robot: &Robot) -> Vec<bool> {
    plan.methods
        .iter()
        .map(|m| cablebench_tda::runs_on(m.as_ref(), robot).is_ok())
        .collect()
}

/// Everything the solve of one pose of one robot needs besides the pose: the plan, its output
/// layout, which methods run on this robot, and the robot with its wrench set and the per-pose
/// data its methods ask for.
pub(crate) struct PoseSolver<'a> {
    plan: &'a Plan,
    layout: &'a OutputLayout,
    supported: Vec<bool>,
    robot: &'a Robot,
    wrench_set: Option<&'a WrenchSet>,
    /// The interference model, when a supported method reads the pose's measures.
    interference: Option<InterferenceModel>,
    /// Whether a supported method reads the platform's dynamics.
    dynamics: bool,
    /// The supported methods that solve in batches ([`cablebench_tda::TensionDistribution::batch_size`]).
    batched: Vec<usize>,
    /// Poses per parallel work item: [`CHUNK_POSES`], or the largest batch a batched method
    /// takes, so that its batches are as large as it asks.
    chunk_poses: usize,
}

/// A pose's cables as [`PoseSolver::cables_at`] finds them: their geometry and physics (robots
/// with cable properties only) and the lower tension limits they raise, if any.
type Cables = (Option<CablePhysics>, Option<Vec<f64>>);

/// A pose ready to solve (its cables, when the robot models them, and its problem), or the
/// status of its rows when there is no problem to solve.
type Prepared = Result<(Option<CablePhysics>, Problem), RowStatus>;

impl<'a> PoseSolver<'a> {
    /// The solver of `plan`'s methods on robot `r`.
    pub(crate) fn new(
        plan: &'a Plan,
        layout: &'a OutputLayout,
        r: &'a cablebench_experiment::PlannedRobot,
    ) -> Self {
        Self::with_supported(plan, layout, r, supported_methods(plan, &r.robot))
    }

    /// The solver of method `k` alone on robot `r` (a hull's criterion): the other methods are
    /// not called, and only the per-pose data `k` reads is computed.
    pub(crate) fn for_method(
        plan: &'a Plan,
        layout: &'a OutputLayout,
        r: &'a cablebench_experiment::PlannedRobot,
        k: usize,
    ) -> Self {
        let mut supported = supported_methods(plan, &r.robot);
        for (j, runs) in supported.iter_mut().enumerate() {
            *runs &= j == k;
        }
        Self::with_supported(plan, layout, r, supported)
    }

    /// Whether method `k` runs on this solver's robot.
    pub(crate) fn supports(&self, k: usize) -> bool {
        self.supported[k]
    }

    fn with_supported(
        plan: &'a Plan,
        layout: &'a OutputLayout,
        r: &'a cablebench_experiment::PlannedRobot,
        supported: Vec<bool>,
    ) -> Self {
        // What is computed per pose beyond W: only what a method that runs here reads.
        let needs = plan
            .methods
            .iter()
            .zip(&supported)
            .filter(|(_, &runs)| runs)
            .fold(PoseData::default(), |acc, (m, _)| acc.union(m.pose_data()));
        let batched: Vec<usize> = (0..plan.methods.len())
            .filter(|&k| supported[k] && plan.methods[k].batch_size().is_some())
            .collect();
        let chunk_poses = batched
            .iter()
            .filter_map(|&k| plan.methods[k].batch_size())
            .fold(CHUNK_POSES, usize::max);
        PoseSolver {
            plan,
            layout,
            supported,
            robot: &r.robot,
            wrench_set: r.wrench_set.as_ref(),
            interference: needs.interference.then(|| InterferenceModel::new(&r.robot)),
            dynamics: needs.dynamics,
            batched,
            chunk_poses,
        }
    }

    /// Solves every method at `pose` and appends its rows to `out`; `solved` is scratch space
    /// reused across poses, and so is `slot`, the problem (rebuilt in place per pose, so its
    /// storage is allocated once). With `warm`, each warm-starting method also solves from its
    /// previous warm answer (updated here).
    pub(crate) fn solve(
        &self,
        pose: &Pose,
        motion: Option<&Motion>,
        warm: Option<&mut [Option<DVector<f64>>]>,
        out: &mut Rows,
        solved: &mut Vec<(Solution, u64)>,
        slot: &mut Option<Problem>,
    ) {
        match (self.prepare_into(pose, motion, slot), slot.as_ref()) {
            (Ok(physics), Some(problem)) => {
                self.solve_problem(physics.as_ref(), problem, warm, out, solved, &mut [])
            }
            (Ok(_), None) => self.empty_rows(RowStatus::InvalidPose, out),
            (Err(status), _) => self.empty_rows(status, out),
        }
    }

    /// The pose's cables and problem, or the status of its rows when there is no problem.
    fn prepare(&self, pose: &Pose, motion: Option<&Motion>) -> Prepared {
        let mut slot = None;
        let physics = self.prepare_into(pose, motion, &mut slot)?;
        slot.map(|problem| (physics, problem))
            .ok_or(RowStatus::InvalidPose)
    }

    /// The pose's cables, its problem put in `slot` ([`PoseSolver::build_problem`]), or the
    /// status of its rows when there is no problem (`slot` then holds none).
    fn prepare_into(
        &self,
        pose: &Pose,
        motion: Option<&Motion>,
        slot: &mut Option<Problem>,
    ) -> Result<Option<CablePhysics>, RowStatus> {
        let Some((physics, floor)) = self.cables_at(pose) else {
            // No tension within the limits meets the cables' bounds: nothing can be solved.
            return Err(RowStatus::Solver(Status::Infeasible));
        };
        if !self.build_problem(pose, motion, floor.as_deref(), slot) {
            return Err(RowStatus::InvalidPose);
        }
        Ok(physics)
    }

    /// [`PoseSolver::solve`] of a prepared pose; `answered` holds, per method, an answer
    /// computed beforehand in a batch (taken from it; empty when none was).
    fn solve_prepared(
        &self,
        prepared: &Prepared,
        warm: Option<&mut [Option<DVector<f64>>]>,
        out: &mut Rows,
        solved: &mut Vec<(Solution, u64)>,
        answered: &mut [Option<(Solution, u64)>],
    ) {
        match prepared {
            Ok((physics, problem)) => {
                self.solve_problem(physics.as_ref(), problem, warm, out, solved, answered)
            }
            Err(status) => self.empty_rows(*status, out),
        }
    }

    /// Every method's rows at the pose of `problem` (its cables `physics`, when modelled).
    fn solve_problem(
        &self,
        physics: Option<&CablePhysics>,
        problem: &Problem,
        warm: Option<&mut [Option<DVector<f64>>]>,
        out: &mut Rows,
        solved: &mut Vec<(Solution, u64)>,
        answered: &mut [Option<(Solution, u64)>],
    ) {
        self.cold_solves(problem, solved, answered);
        // Warm solves after all cold ones (so no cold time includes them).
        let warm_rows = warm.map(|previous| self.warm_solves(problem, solved, previous));
        for (k, (s, time_ns)) in solved.drain(..).enumerate() {
            let warm = warm_rows.as_ref().and_then(|w| w.get(k).copied());
            self.store_row(problem, k, s, time_ns, warm, out);
            if let Some(physics) = physics {
                self.store_cable_outputs(physics, k, out);
            }
        }
        if physics.is_some() {
            self.store_common_stiffness(out);
        }
    }

    /// Whether method `k` admits `pose` (admissible tensions, or inside its workspace), judged
    /// exactly as a row of the run is: the hull's criterion.
    pub(crate) fn admits(&self, pose: &Pose, k: usize) -> bool {
        let Some((_, floor)) = self.cables_at(pose) else {
            return false;
        };
        let mut slot = None;
        if !self.build_problem(pose, None, floor.as_deref(), &mut slot) {
            return false;
        }
        let Some(problem) = slot else {
            return false;
        };
        let mut s = self.plan.methods[k].solve(&problem);
        self.assessed(&problem, k, &mut s).admissible
    }

    /// The cables as they are at `pose` (robots with cable properties only): the pose's
    /// geometry for every method's stiffness and sag, and the lower limits its cables impose;
    /// `None` when no tension within the upper limits meets those lower ones.
    fn cables_at(&self, pose: &Pose) -> Option<Cables> {
        let physics = match self.robot.cables() {
            Some(_) => CablePhysics::at(self.robot, pose).ok().flatten(),
            None => None,
        };
        let floor = self.tension_floor(physics.as_ref());
        let unreachable = floor.as_ref().is_some_and(|f| {
            f.iter()
                .zip(self.robot.tension_max())
                .any(|(lo, hi)| lo > hi)
        });
        (!unreachable).then_some((physics, floor))
    }

    /// Method `k`'s solution `s` assessed, its status corrected where its claim does not hold
    /// ([`cablebench_tda::judge`]).
    fn assessed(
        &self,
        problem: &Problem,
        k: usize,
        s: &mut Solution,
    ) -> cablebench_tda::Assessment {
        cablebench_tda::judge(self.plan.methods[k].as_ref(), problem, s)
    }

    /// On a pose where every supported method with cable outputs is admissible, copies each
    /// one's stiffnesses to the common columns, so that their statistics are over the same
    /// poses for every method.
    fn store_common_stiffness(&self, out: &mut Rows) {
        let methods = self.plan.methods.len();
        let first = out.len() - methods;
        let with_cables = || {
            (0..methods).filter_map(|k| {
                let columns = self.layout.cable_positions[k].as_ref()?;
                self.supported[k].then_some((first + k, columns))
            })
        };
        if !with_cables().all(|(row, _)| out.admissible[row]) {
            return;
        }
        let width = self.layout.len();
        for (row, columns) in with_cables() {
            let start = row * width;
            for (from, to) in STIFFNESS.into_iter().zip(COMMON_STIFFNESS) {
                out.outputs[start + columns[to]] = out.outputs[start + columns[from]];
            }
            out.outputs[start + columns[ON_COMMON_POSES]] = 1.0;
        }
    }

    /// One row per method with `status` and no answer.
    fn empty_rows(&self, status: RowStatus, out: &mut Rows) {
        let (n, width) = (self.robot.cable_count(), self.layout.len());
        for _ in 0..self.plan.methods.len() {
            out.push(status, false, f64::NAN, f64::NAN, 0, 0);
            out.tensions.extend(std::iter::repeat_n(f64::NAN, n));
            out.outputs.extend(std::iter::repeat_n(f64::NAN, width));
        }
    }

    /// The pose's lower tension limits when the robot's cables raise them: each cable's
    /// `tension_min` or its floor, whichever is higher (infinite where no tension up to
    /// `tension_max` meets the sag bound).
    fn tension_floor(&self, physics: Option<&CablePhysics>) -> Option<Vec<f64>> {
        let props = self.robot.cables()?;
        if !props.tension_floor.is_set() {
            return None;
        }
        let floor = physics?.tension_floor(props, self.robot);
        Some(
            floor
                .iter()
                .zip(self.robot.tension_min())
                .map(|(f, lo)| f.max(*lo))
                .collect(),
        )
    }

    /// The cable outputs of the row just stored for method `k`, on an admissible row of a
    /// method with cable columns.
    fn store_cable_outputs(&self, physics: &CablePhysics, k: usize, out: &mut Rows) {
        let Some(columns) = &self.layout.cable_positions[k] else {
            return;
        };
        let row = out.len() - 1;
        if !out.admissible[row] {
            return;
        }
        let Some(props) = self.robot.cables() else {
            return;
        };
        let (n, width) = (self.robot.cable_count(), self.layout.len());
        let start = row * width;
        // Methods of one pose often agree to the bit (a constraint that is not active, two
        // formulations of one optimum): their cable outputs are then the same, taken from the
        // earlier row instead of eight catenaries again.
        if let Some(earlier) = self.same_tensions_earlier(k, out) {
            let from = earlier * width;
            for &column in columns {
                out.outputs[start + column] = out.outputs[from + column];
            }
            return;
        }
        let tensions = &out.tensions[row * n..(row + 1) * n];
        let values = cable_values(physics, props, tensions);
        for (&column, value) in columns.iter().zip(values) {
            out.outputs[start + column] = value;
        }
    }

    /// An earlier admissible row of this pose, of a method with cable columns, whose tensions
    /// equal those of the row just stored for method `k` bit for bit.
    fn same_tensions_earlier(&self, k: usize, out: &Rows) -> Option<usize> {
        let n = self.robot.cable_count();
        let row = out.len() - 1;
        let tensions = &out.tensions[row * n..(row + 1) * n];
        let first = row - k;
        (0..k)
            .filter(|&j| self.layout.cable_positions[j].is_some())
            .map(|j| first + j)
            .find(|&r| {
                out.admissible[r]
                    && out.tensions[r * n..(r + 1) * n]
                        .iter()
                        .zip(tensions)
                        .all(|(a, b)| a.to_bits() == b.to_bits())
            })
    }

    /// The problem at `pose` put in `slot`: the problem there rebuilt in place (its storage
    /// reused), or a new one. False when W cannot be built (an invalid pose); `slot` then holds
    /// none.
    fn build_problem(
        &self,
        pose: &Pose,
        motion: Option<&Motion>,
        tension_min: Option<&[f64]>,
        slot: &mut Option<Problem>,
    ) -> bool {
        let robot = self.robot;
        let required = self.required_at(pose, motion);
        let (lo, hi) = (
            tension_min.unwrap_or(robot.tension_min()),
            robot.tension_max(),
        );
        let (tolerance, settings) = (self.plan.tolerance, self.plan.settings);
        let built = match slot {
            Some(problem) => {
                wrench_matrix_into(robot, pose, &mut problem.w).is_ok()
                    && problem
                        .rebuild(required, lo, hi, tolerance, settings)
                        .is_ok()
            }
            None => {
                *slot = wrench_matrix(robot, pose).ok().and_then(|w| {
                    Problem::with_settings(w, required, lo, hi, tolerance, settings).ok()
                });
                slot.is_some()
            }
        };
        let Some(problem) = slot.as_mut().filter(|_| built) else {
            *slot = None;
            return false;
        };
        self.add_pose_data(problem, pose, required);
        true
    }

    /// The wrench the cables must produce at `pose`: along a trajectory with dynamics, the
    /// Newton–Euler wrench of the motion is part of it (zero for a robot without inertia data).
    fn required_at(&self, pose: &Pose, motion: Option<&Motion>) -> Vector6<f64> {
        match motion {
            Some(motion) => dynamic_required_wrench(self.robot, pose, motion),
            None => required_wrench(self.robot, pose),
        }
    }

    /// What a built problem gets besides W and its factorization: sharing of sub-results, and
    /// the per-pose data only some methods read (none of it, and no clock reading, otherwise),
    /// timed so that each such method counts it. Set in place: a problem is large enough that
    /// every move shows in a pose's cost.
    fn add_pose_data(&self, problem: &mut Problem, pose: &Pose, required: Vector6<f64>) {
        let robot = self.robot;
        problem.share_results();
        if let Some(model) = &self.interference {
            let start = clock::now();
            if let Ok(measures) = model.at(robot, pose) {
                problem.set_interference(measures, start.elapsed_ns());
            }
        }
        if self.dynamics {
            let start = clock::now();
            if let Some(dynamics) = PoseDynamics::at(robot, pose) {
                problem.set_dynamics(dynamics, start.elapsed_ns());
            }
        }
        if let Some(set) = self.wrench_set {
            // Each external wrench of the set replaces the robot's own.
            let gravity = required + robot.spec().external_wrench;
            problem.set_wrench_set(set.reflected(&gravity));
        }
    }

    /// Every method's cold solve, with its time, into `solved`; a method answered in a batch
    /// beforehand (`answered`) is taken from there.
    fn cold_solves(
        &self,
        problem: &Problem,
        solved: &mut Vec<(Solution, u64)>,
        answered: &mut [Option<(Solution, u64)>],
    ) {
        let n = self.robot.cable_count();
        // One clock reading between consecutive solves (assessment comes after all of them):
        // the clock costs about as much as the cheapest solve.
        let mut last = clock::now();
        let mut lap = || {
            let now = clock::now();
            let ns = now.nanos_since(last);
            last = now;
            ns
        };
        solved.clear();
        for (k, (method, &runs)) in self.plan.methods.iter().zip(&self.supported).enumerate() {
            if !runs {
                // Restart the clock so the next method's time excludes this row.
                lap();
                solved.push((Solution::failed(n, Status::Unsupported, 0), 0));
                continue;
            }
            if let Some(answer) = answered.get_mut(k).and_then(Option::take) {
                lap();
                solved.push(answer);
                continue;
            }
            let built_before = problem.nullspace_build_ns();
            let s = method.solve(problem);
            // Sub-results reused from an earlier method of this pose count as if recomputed,
            // and diagnostic outputs and the factorization do not count, so the time is that
            // of the method on its own.
            let time_ns = problem.own_time_ns(lap(), &s, built_before);
            solved.push((s, time_ns));
        }
    }

    /// Per method, the warm solve's time and its largest tension gap to the cold answer
    /// `(0, NaN)` for a method that does not warm-start), each from the method's previous
    /// warm answer in `previous`; the chain restarts cold after a sample without tensions.
    fn warm_solves(
        &self,
        problem: &Problem,
        solved: &[(Solution, u64)],
        previous: &mut [Option<DVector<f64>>],
    ) -> Vec<(u64, f64)> {
        let mut warm_rows = Vec::with_capacity(solved.len());
        for (k, method) in self.plan.methods.iter().enumerate() {
            if !(self.supported[k] && method.warm_starts()) {
                warm_rows.push((0, f64::NAN));
                continue;
            }
            let built_before = problem.nullspace_build_ns();
            let start = clock::now();
            let w = match &previous[k] {
                Some(f) => method.solve_from(problem, f),
                None => method.solve(problem),
            };
            let ns = problem.own_time_ns(start.elapsed_ns(), &w, built_before);
            let cold = &solved[k].0;
            let gap = match (w.status.has_tensions(), cold.status.has_tensions()) {
                (true, true) => (&w.tensions - &cold.tensions).amax(),
                (false, false) => f64::NAN,
                _ => f64::INFINITY,
            };
            previous[k] = w.status.has_tensions().then_some(w.tensions);
            warm_rows.push((ns, gap));
        }
        warm_rows
    }

    /// Assesses method `k`'s solution `s` and appends its row (with its warm solve, if any).
    fn store_row(
        &self,
        problem: &Problem,
        k: usize,
        mut s: Solution,
        time_ns: u64,
        warm: Option<(u64, f64)>,
        out: &mut Rows,
    ) {
        let n = self.robot.cable_count();
        let quality = self.assessed(problem, k, &mut s);
        out.push(
            RowStatus::Solver(s.status),
            quality.admissible,
            quality.mu,
            quality.residual,
            s.iterations,
            time_ns,
        );
        if let Some((ns, gap)) = warm {
            out.set_last_warm(ns, gap);
        }
        if s.tensions.len() == n {
            out.tensions.extend_from_slice(s.tensions.as_slice());
        } else {
            out.tensions.extend(std::iter::repeat_n(f64::NAN, n));
        }
        let start = out.outputs.len();
        out.outputs
            .extend(std::iter::repeat_n(f64::NAN, self.layout.len()));
        for (&column, &value) in self.layout.positions[k].iter().zip(&s.outputs) {
            out.outputs[start + column] = value;
        }
    }
}

/// Consecutive poses of one robot × pose set, solved: what [`execute_batches`] hands over.
#[derive(Debug, Clone)]
pub struct Batch<'a> {
    /// Robot id.
    pub robot: &'a str,
    /// Pose set name.
    pub pose_set: &'a str,
    /// Cables of the robot (tensions per row).
    pub cables: usize,
    /// Index of the first pose of the batch in its pose set.
    pub first_pose: usize,
    /// The poses of the batch (borrowed from a stored pose set, computed for a grid).
    pub poses: Cow<'a, [Pose]>,
    /// Their motions, when the pose set is a trajectory.
    pub motions: Option<&'a [Motion]>,
    /// Their result columns.
    pub rows: Rows,
}

/// The motions whose Newton–Euler wrench a pose set's samples require: a trajectory's with
/// `dynamics: newton-euler`, else none.
pub(crate) fn set_motions(set: &PoseSet) -> Option<&[Motion]> {
    set.trajectory
        .as_ref()
        .filter(|t| t.newton_euler && set.motions.len() == set.poses.len())
        .map(|_| set.motions.as_slice())
}

/// Method ids of `plan` as they appear in result files (the always-run methods first).
pub fn method_ids(plan: &Plan) -> Vec<String> {
    plan.methods.iter().map(|m| m.id().to_string()).collect()
}

/// Runs every robot × pose set × method of `plan` on `pool`, `batch_poses` poses at a time,
/// handing each solved batch to `sink` in plan order (so results can be written while memory
/// stays bounded). Stops at the first error of `sink`.
///
/// `sink` runs on the calling thread, outside the pool: it may block (e.g. on a full channel)
/// while other work, such as encoding the previous batch, uses every worker.
pub fn execute_batches<'p, E>(
    plan: &'p Plan,
    pool: &rayon::ThreadPool,
    show_progress: bool,
    batch_poses: usize,
    sink: impl FnMut(Batch<'p>) -> Result<(), E>,
) -> Result<(), E> {
    execute_shard(plan, None, pool, show_progress, batch_poses, sink)
}

/// [`execute_batches`] on the poses of one shard of `plan` only ([`Plan::shard_ranges`];
/// `None`: every pose). Batches start at the shard's first pose of each pose set.
pub fn execute_shard<'p, E>(
    plan: &'p Plan,
    shard: Option<Shard>,
    pool: &rayon::ThreadPool,
    show_progress: bool,
    batch_poses: usize,
    mut sink: impl FnMut(Batch<'p>) -> Result<(), E>,
) -> Result<(), E> {
    let ranges = plan.shard_ranges(shard);
    let progress = Progress::start(ranges.iter().map(|r| r.len()).sum(), show_progress);
    let layout = &OutputLayout::of(plan);
    let mut ranges = ranges.into_iter();
    for r in &plan.robots {
        let solver = PoseSolver::new(plan, layout, r);
        for set in plan.pose_sets.iter().filter(|set| r.runs(set)) {
            let range = ranges.next().unwrap_or(0..0);
            // Warm starts chain sample to sample: such a set is solved in order, one pose after
            // another, carrying each method's previous warm answer across batches.
            let sequential = set.trajectory.as_ref().is_some_and(|t| t.warm_start)
                && plan.methods.iter().any(|m| m.warm_starts());
            let mut warm: Vec<Option<DVector<f64>>> = vec![None; plan.methods.len()];
            let step = batch_poses.max(1);
            for first in range.clone().step_by(step) {
                // A grid's poses are computed here, a batch at a time.
                let last = (first + step).min(range.end);
                let poses = set.poses.slice(first..last);
                let rows = if sequential {
                    pool.install(|| {
                        solver.solve_run(&poses, set, first, Some(&mut warm), &progress)
                    })
                } else {
                    pool.install(|| solver.solve_parallel(&poses, set, first, &progress))
                };
                sink(Batch {
                    robot: &r.id,
                    pose_set: &set.name,
                    cables: r.robot.cable_count(),
                    first_pose: first,
                    poses,
                    motions: (set.motions.len() == set.poses.len())
                        .then(|| &set.motions[first..last]),
                    rows,
                })?;
            }
        }
    }
    progress.finish();
    Ok(())
}

impl PoseSolver<'_> {
    /// The rows of `poses` (poses `first..` of `set`), solved one after another on this thread.
    fn solve_run(
        &self,
        poses: &[Pose],
        set: &PoseSet,
        first: usize,
        mut warm: Option<&mut [Option<DVector<f64>>]>,
        progress: &Progress,
    ) -> Rows {
        let count = self.plan.methods.len();
        let mut rows = Rows::with_capacity(
            poses.len() * count,
            self.robot.cable_count(),
            self.layout.len(),
        );
        let mut solved = Vec::with_capacity(count);
        let mut slots: [Option<Problem>; LANES] = Default::default();
        let motions = set_motions(set);
        if !self.batched.is_empty() {
            let prepared: Vec<Prepared> = poses
                .iter()
                .enumerate()
                .map(|(i, pose)| self.prepare(pose, motions.map(|m| &m[first + i])))
                .collect();
            let mut answered = self.batch_answers(&prepared, first);
            for (prepared, answered) in prepared.iter().zip(&mut answered) {
                self.solve_prepared(
                    prepared,
                    warm.as_deref_mut(),
                    &mut rows,
                    &mut solved,
                    answered,
                );
                progress.tick();
            }
            rows.pad_warm();
            return rows;
        }
        for (g, group) in poses.chunks(LANES).enumerate() {
            let start = g * LANES;
            let motions = motions.map(|m| &m[first + start..first + start + group.len()]);
            self.solve_group(
                group,
                motions,
                warm.as_deref_mut(),
                &mut rows,
                &mut solved,
                &mut slots,
            );
            for _ in group {
                progress.tick();
            }
        }
        rows.pad_warm();
        rows
    }

    /// [`PoseSolver::solve`] of up to [`LANES`] consecutive poses (their `motions`, if any),
    /// in order, `slots[l]` the problem of pose `l`: a full group whose slots all hold a
    /// problem is built side by side ([`Problem::rebuild_lanes`]: the 8-cable factorizations
    /// share vector registers), any other one pose by pose.
    fn solve_group(
        &self,
        group: &[Pose],
        motions: Option<&[Motion]>,
        mut warm: Option<&mut [Option<DVector<f64>>]>,
        out: &mut Rows,
        solved: &mut Vec<(Solution, u64)>,
        slots: &mut [Option<Problem>; LANES],
    ) {
        let motion = |l: usize| motions.map(|m| &m[l]);
        let full = group.len() == LANES;
        let all_built = slots.iter().all(Option::is_some);
        if !(full && all_built) {
            for (l, pose) in group.iter().enumerate() {
                self.solve(
                    pose,
                    motion(l),
                    warm.as_deref_mut(),
                    out,
                    solved,
                    &mut slots[l],
                );
            }
            return;
        }
        let mut problems = slots
            .each_mut()
            .map(|slot| slot.as_mut().expect("every slot holds a problem"));
        let robot = self.robot;
        // Per pose: W in place (the eight side by side), its cables (or the status of its
        // rows), its required wrench.
        let poses: [&Pose; LANES] = std::array::from_fn(|l| &group[l]);
        let built_w = wrench_matrix_lanes(robot, poses, problems.each_mut().map(|p| &mut p.w));
        let mut cables: [Result<Cables, RowStatus>; LANES] =
            std::array::from_fn(|_| Err(RowStatus::InvalidPose));
        let mut required = [Vector6::zeros(); LANES];
        for (l, pose) in group.iter().enumerate() {
            required[l] = self.required_at(pose, motion(l));
            cables[l] = match self.cables_at(pose) {
                None => Err(RowStatus::Solver(Status::Infeasible)),
                Some(_) if built_w[l].is_err() => Err(RowStatus::InvalidPose),
                Some(found) => Ok(found),
            };
        }
        let inputs: [PoseInputs; LANES] = std::array::from_fn(|l| PoseInputs {
            wrench: required[l],
            f_min: match &cables[l] {
                Ok((_, Some(floor))) => floor,
                _ => robot.tension_min(),
            },
            f_max: robot.tension_max(),
        });
        let built = Problem::rebuild_lanes(
            problems.each_mut().map(|p| &mut **p),
            inputs,
            self.plan.tolerance,
            self.plan.settings,
        );
        // A pose without cables or W was rebuilt from whatever its slot held: its answer is
        // dropped here, and the next rebuild starts afresh.
        for (l, pose) in group.iter().enumerate() {
            match (&cables[l], &built[l]) {
                (Ok((physics, _)), Ok(())) => {
                    self.add_pose_data(problems[l], pose, required[l]);
                    let physics = physics.as_ref();
                    self.solve_problem(
                        physics,
                        problems[l],
                        warm.as_deref_mut(),
                        out,
                        solved,
                        &mut [],
                    );
                }
                (Ok(_), Err(_)) => self.empty_rows(RowStatus::InvalidPose, out),
                (Err(status), _) => self.empty_rows(*status, out),
            }
        }
    }

    /// Per pose of `prepared` (poses `first..` of their set), the answers of the methods that
    /// solve in batches ([`cablebench_tda::TensionDistribution::batch_size`]), each called on its batches of
    /// the poses that have a problem.
    fn batch_answers(
        &self,
        prepared: &[Prepared],
        first: usize,
    ) -> Vec<Vec<Option<(Solution, u64)>>> {
        let count = self.plan.methods.len();
        let mut answered: Vec<Vec<Option<(Solution, u64)>>> =
            vec![vec![None; count]; prepared.len()];
        let ready: Vec<(usize, &Problem)> = prepared
            .iter()
            .enumerate()
            .filter_map(|(i, p)| p.as_ref().ok().map(|(_, problem)| (i, problem)))
            .collect();
        for &k in &self.batched {
            let method = &self.plan.methods[k];
            let size = method.batch_size().unwrap_or(1).max(1);
            for group in ready.chunks(size) {
                let problems: Vec<&Problem> = group.iter().map(|&(_, p)| p).collect();
                let ids: Vec<u64> = group.iter().map(|&(i, _)| (first + i) as u64).collect();
                // A method that answers fewer poses than asked leaves the rest to `solve`.
                for (&(i, _), answer) in group.iter().zip(method.solve_batch(&problems, &ids)) {
                    answered[i][k] = Some(answer);
                }
            }
        }
        answered
    }

    /// The rows of `poses` (poses `first..` of `set`), solved in chunks on the current pool
    /// and concatenated in pose order (on one thread, or for one chunk's poses, as one chunk:
    /// nothing to balance, so no rows are copied into the batch's).
    fn solve_parallel(
        &self,
        poses: &[Pose],
        set: &PoseSet,
        first: usize,
        progress: &Progress,
    ) -> Rows {
        let chunk_poses = self.chunk_poses;
        if rayon::current_num_threads() == 1 || poses.len() <= chunk_poses {
            return self.solve_run(poses, set, first, None, progress);
        }
        let chunks: Vec<Rows> = poses
            .par_chunks(chunk_poses)
            .enumerate()
            .map(|(c, chunk)| self.solve_run(chunk, set, first + c * chunk_poses, None, progress))
            .collect();
        let mut rows = Rows::with_capacity(
            poses.len() * self.plan.methods.len(),
            self.robot.cable_count(),
            self.layout.len(),
        );
        for chunk in chunks {
            rows.append(chunk);
        }
        rows
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `rows` rows without warm solves.
    fn cold_rows(rows: usize) -> Rows {
        let mut out = Rows::with_capacity(rows, 0, 0);
        for _ in 0..rows {
            out.push(RowStatus::InvalidPose, false, f64::NAN, f64::NAN, 0, 1);
        }
        out
    }

    /// The warm columns as `(ns, gap bits)` per row.
    fn warm_of(rows: &Rows) -> Vec<(u64, u64)> {
        rows.warm_ns
            .iter()
            .zip(&rows.warm_gap)
            .map(|(&ns, gap)| (ns, gap.to_bits()))
            .collect()
    }

    #[test]
    fn warm_columns_are_empty_or_one_entry_per_row_in_row_order() {
        let none = (0, f64::NAN.to_bits());
        // Rows without a warm solve carry no warm columns, even appended to each other.
        let mut cold = cold_rows(3);
        cold.pad_warm();
        cold.append(cold_rows(2));
        assert!(cold.warm_ns.is_empty() && cold.warm_gap.is_empty());
        // A warm solve after rows without one (an invalid pose along a trajectory): those
        // rows get (0, NaN), and so do the rows after the last warm solve.
        let mut warm = cold_rows(2);
        warm.push(RowStatus::InvalidPose, false, f64::NAN, f64::NAN, 0, 1);
        warm.set_last_warm(7, 0.5);
        warm.append(cold_rows(1));
        warm.push(RowStatus::InvalidPose, false, f64::NAN, f64::NAN, 0, 1);
        warm.set_last_warm(9, 0.25);
        warm.push(RowStatus::InvalidPose, false, f64::NAN, f64::NAN, 0, 1);
        warm.pad_warm();
        let expected = vec![
            none,
            none,
            (7, 0.5f64.to_bits()),
            none,
            (9, 0.25f64.to_bits()),
            none,
        ];
        assert_eq!(warm_of(&warm), expected);
        // Cold rows before warm ones and after them, by append.
        let mut joined = cold_rows(2);
        joined.append(warm);
        joined.append(cold_rows(1));
        let mut expected_joined = vec![none, none];
        expected_joined.extend(expected);
        expected_joined.push(none);
        assert_eq!(joined.len(), 9);
        assert_eq!(warm_of(&joined), expected_joined);
    }
}
