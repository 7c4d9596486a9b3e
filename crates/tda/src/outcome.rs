//! How a solve ended and what a method returns: [`Status`] and [`Solution`]. A leaf module:
//! the solvers use it without importing `problem`.

use nalgebra::DVector;

/// How a solve ended. Only [`Status::Solved`] and [`Status::AlmostSolved`] carry tensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// Converged to the method's answer within its stated accuracy.
    Solved,
    /// The general solver stopped at reduced accuracy; tensions are present but less precise.
    AlmostSolved,
    /// The method's constraints cannot be met at this pose.
    Infeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The solver failed numerically.
    NumericalError,
    /// W does not have rank 6 at this pose.
    RankDeficient,
    /// The method does not apply to this robot (e.g. needs redundancy 2).
    Unsupported,
    /// The feasible set is not empty but has no interior (a face or a single point): a
    /// method that needs interior points (the analytic centre) has no answer.
    NoInterior,
    /// A method whose answers are checked, not trusted (an external plugin), claimed tensions
    /// that do not hold its claims: `W f ≠ w`, or a limit it guarantees violated. Stored with
    /// its tensions, never admissible.
    WrongAnswer,
    /// An external plugin failed the batch this pose was in: it crashed, hung past its
    /// timeout, wrote what the protocol does not allow or returned the wrong number of
    /// answers (the run's notes say which).
    PluginError,
}

impl Status {
    /// Every status.
    pub const ALL: [Status; 10] = [
        Status::Solved,
        Status::AlmostSolved,
        Status::Infeasible,
        Status::MaxIterations,
        Status::NumericalError,
        Status::RankDeficient,
        Status::Unsupported,
        Status::NoInterior,
        Status::WrongAnswer,
        Status::PluginError,
    ];

    /// Stable lower-case name used in result files.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::AlmostSolved => "almost-solved",
            Status::Infeasible => "infeasible",
            Status::MaxIterations => "max-iterations",
            Status::NumericalError => "numerical-error",
            Status::RankDeficient => "rank-deficient",
            Status::Unsupported => "unsupported",
            Status::NoInterior => "no-interior",
            Status::WrongAnswer => "wrong-answer",
            Status::PluginError => "plugin-error",
        }
    }

    /// Whether the solution carries usable tensions.
    pub fn has_tensions(self) -> bool {
        matches!(self, Status::Solved | Status::AlmostSolved)
    }
}

/// What a method returns: tensions (NaN when the status has none), a status and an iteration
/// count (0 for closed forms).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Cable tensions, one per cable.
    pub tensions: DVector<f64>,
    /// How the solve ended.
    pub status: Status,
    /// Iterations (Newton steps, simplex pivots, interior-point iterations...), those of
    /// reused sub-results included.
    pub iterations: u32,
    /// Wall time, in ns, that sub-results taken from [`crate::Problem::shared`] cost when they were
    /// first computed: add it to the measured time of this solve for the time the method
    /// takes on its own.
    pub reused_ns: u64,
    /// Wall time, in ns, the method spent on diagnostic outputs that are not part of the method
    /// (e.g. the distance of an answer to a reference answer): subtract it from the measured
    /// time.
    pub diagnostic_ns: u64,
    /// The family's extra per-pose outputs ([`crate::FamilySpec::outputs`] order; NaN where a
    /// value is undefined). Empty for families that declare none.
    pub outputs: Vec<f64>,
}

impl Solution {
    /// A solved answer.
    pub fn solved(tensions: DVector<f64>, iterations: u32) -> Solution {
        Solution {
            tensions,
            status: Status::Solved,
            iterations,
            reused_ns: 0,
            diagnostic_ns: 0,
            outputs: Vec::new(),
        }
    }

    /// [`Solution::solved`] of tensions held in an array (one allocation, one copy: nalgebra's
    /// `from_row_slice` grows its buffer value by value, a third of a closed-form solve).
    pub fn solved_from<const N: usize>(tensions: &[f64; N], iterations: u32) -> Solution {
        // Of a known length, the copy is a few vector moves rather than a call to `memcpy`.
        Solution::solved(DVector::from_vec(tensions.to_vec()), iterations)
    }

    /// A failed answer with NaN tensions.
    pub fn failed(n: usize, status: Status, iterations: u32) -> Solution {
        Solution {
            tensions: DVector::from_element(n, f64::NAN),
            status,
            iterations,
            reused_ns: 0,
            diagnostic_ns: 0,
            outputs: Vec::new(),
        }
    }
}
