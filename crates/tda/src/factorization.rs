//! The leaf types of a problem's factorization and construction: the solution manifold
//! [`Nullspace`] and [`ProblemError`]. A leaf: the solvers and the wrench sets use them
//! without importing `problem`, which imports them.

use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Inputs that cannot form a problem at all (as opposed to a problem a solver fails on).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProblemError {
    /// Tension limit vectors must have one entry per column of W.
    #[error("tension limits have {got} entries but W has {expected} columns")]
    LimitLength {
        /// Entries given.
        got: usize,
        /// Columns of W.
        expected: usize,
    },
    /// W, w or a limit holds a NaN or an infinity.
    #[error("{0} contains a non-finite value")]
    NotFinite(&'static str),
    /// The admissibility tolerance must be finite and non-negative.
    #[error("tolerance {0} must be finite and >= 0")]
    BadTolerance(f64),
    /// A required wrench set of points needs at least one.
    #[error("a required wrench set needs at least one wrench")]
    EmptyWrenchSet,
    /// A box of wrenches has a negative half-width.
    #[error("half-width {component} of a box of wrenches is {value}, it must be >= 0")]
    NegativeHalfWidth {
        /// Component index, 0-based.
        component: usize,
        /// The value given.
        value: f64,
    },
}

/// The solution manifold `f = f_p + N λ` of `W f = w`, from one QR factorization of Wᵀ.
#[derive(Debug, Clone)]
pub struct Nullspace {
    /// The minimum-norm particular solution W⁺ w.
    pub particular: DVector<f64>,
    /// An orthonormal basis of ker W, n × (n − 6).
    pub basis: DMatrix<f64>,
}

impl Nullspace {
    /// Redundancy r = n − 6.
    pub fn redundancy(&self) -> usize {
        self.basis.ncols()
    }

    /// `f_p + N λ`.
    pub fn tensions(&self, lambda: &DVector<f64>) -> DVector<f64> {
        &self.particular + &self.basis * lambda
    }
}

/// Whether R of the QR of Wᵀ (diagonal entry k given by `diag(k)`) has rank 6: every diagonal
/// entry above `tolerance` times the largest.
pub(crate) fn has_full_rank(diag: impl Fn(usize) -> f64, tolerance: f64) -> bool {
    let scale = (0..6).map(|k| diag(k).abs()).fold(0.0, f64::max);
    scale > 0.0 && (0..6).all(|k| diag(k).abs() > tolerance * scale)
}
