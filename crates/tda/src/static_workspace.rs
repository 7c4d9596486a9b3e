//! The static-workspace test (paper Eq. 9): does some f with `f_min ≤ f ≤ f_max` and
//! `W f = w` exist?
//!
//! The limits are relaxed by the problem's tolerance, matching the admissibility test of
//! [`crate::is_admissible`], so that "admissible with some method" implies "inside W_S".
//! The fast path intersects the limits' intervals on the line of solutions (redundancy 1),
//! runs Seidel's incremental test on the nullspace's 2-D limits (redundancy 2, on the stack)
//! or the exact simplex (other redundancy); the general path is a Clarabel LP.

use crate::solvers::{general, nullspace, planar, segment};
use crate::{Problem, Status};

/// Which implementation decides feasibility.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeasibilityPath {
    /// Nullspace interval, 2-D test or simplex when W has rank 6, Clarabel otherwise.
    Auto,
    /// Always the Clarabel LP.
    General,
}

/// Outcome of the static-workspace test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FeasibilityResult {
    /// `Solved` (feasible), `Infeasible`, or a failure status.
    pub status: Status,
    /// Limits tested (redundancy 1 and 2), pivots or interior-point iterations.
    pub iterations: u32,
}

impl FeasibilityResult {
    /// Whether the pose is in the static workspace.
    pub fn feasible(&self) -> bool {
        self.status.has_tensions()
    }
}

/// Decides whether the pose of `problem` is in the static workspace (limits relaxed by the
/// problem's tolerance).
pub fn static_workspace(problem: &Problem, path: FeasibilityPath) -> FeasibilityResult {
    feasible_within(problem, path, problem.tolerance)
}

/// Decides whether some f with `f_min − slack ≤ f ≤ f_max + slack` satisfies `W f = w`.
pub(crate) fn feasible_within(
    problem: &Problem,
    path: FeasibilityPath,
    slack: f64,
) -> FeasibilityResult {
    let tol = slack;
    let decided = |feasible: bool, iterations: u32| FeasibilityResult {
        status: if feasible {
            Status::Solved
        } else {
            Status::Infeasible
        },
        iterations,
    };
    if path == FeasibilityPath::Auto {
        if let Some(segment) = problem.segment() {
            // One interval of λ: the limits' seven ratio tests.
            let feasible = segment.interval(true, tol).is_some();
            return decided(feasible, segment::CABLES as u32);
        }
        if let Some(pl) = problem.planar() {
            let (feasible, iterations) =
                planar::strips_feasible(&pl.strips_about(&pl.particular, tol));
            return decided(feasible, iterations);
        }
        if let Some(ns) = problem.nullspace() {
            let mut limits = nullspace::Limits::default();
            limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, tol);
            limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, tol);
            // A simplex that stops without a verdict hands the pose to the LP below.
            if let Some((feasible, iterations)) =
                nullspace::feasible(&limits, ns.redundancy(), problem.settings())
            {
                return decided(feasible, iterations);
            }
        }
    }
    let (status, iterations) = general::feasibility(problem, tol);
    FeasibilityResult { status, iterations }
}
