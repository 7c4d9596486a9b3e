//! Sub-results that several methods of one pose compute identically, kept once per pose.
//!
//! A sign-constrained p-norm solve starts with the unconstrained minimizer of the same norm and
//! reference and searches the same feasible polygon for every p, and p = 1000 starts from the
//! unconstrained ∞-norm minimizer; an experiment that also runs those methods would otherwise
//! compute each of them several times. Every entry is a
//! deterministic function of the pose and its key, so taking it from here or recomputing it
//! gives bit-identical answers: sharing changes what a run costs, never what it reports.
//!
//! Each entry keeps the wall time and iterations it took when first computed. A method that
//! reuses it adds both to its own (see [`crate::Solution::reused_ns`]), so per-method timings
//! and iteration counts stay those of the method solved on its own.

use crate::constraint::{Constraint, Reference};
use crate::solvers::planar::{PlanarOutcome, PlanarPolygon};
use std::cell::RefCell;

/// More distinct sub-results than a pose of any sensible experiment needs (the paper's needs
/// 22); beyond it nothing more is kept and solves simply recompute.
const CAPACITY: usize = 32;

/// What a shared sub-result is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SharedKey {
    /// The redundancy-2 damped Newton minimizer of `‖f − c‖_p` without limits, from its
    /// standard start (`p` as raw bits, 2 ≤ p < ∞).
    FreePNorm {
        /// `p.to_bits()`.
        p_bits: u64,
        /// The norm reference c.
        reference: Reference,
    },
    /// The redundancy-2 simplex minimizer of `‖f − c‖_∞` without limits.
    FreeInf {
        /// The norm reference c.
        reference: Reference,
    },
}

/// A shared feasible polygon: the limits of `constraint` (never `None`) clipped inside the
/// bounding square of the reference's offset, as the sign- and box-constrained p-norm edge
/// searches build it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PolygonKey {
    /// Which limits.
    pub constraint: Constraint,
    /// The norm reference (the bounding square depends on it).
    pub reference: Reference,
}

/// Kept values of one kind: each with its key and the wall time its first computation took
/// (sub-results it reused included).
/// A disabled store (capacity 0) keeps nothing and reads no clock.
#[derive(Debug, Clone)]
struct Store<K, V> {
    entries: RefCell<Vec<(K, V, u64)>>,
    capacity: usize,
}

impl<K: Copy + PartialEq, V: Copy> Store<K, V> {
    fn new(capacity: usize) -> Self {
        Store {
            entries: RefCell::new(Vec::new()),
            capacity,
        }
    }

    fn get_or_compute(&self, key: K, compute: impl FnOnce() -> (V, u64)) -> (V, u64) {
        if self.capacity == 0 {
            return compute();
        }
        if let Some(&(_, value, nanos)) = self.entries.borrow().iter().find(|e| e.0 == key) {
            return (value, nanos);
        }
        // No borrow is held while computing: `compute` may look up other keys.
        let start = crate::clock::now();
        let (value, inner_reused) = compute();
        let nanos = start.elapsed_ns() + inner_reused;
        let mut entries = self.entries.borrow_mut();
        if entries.len() < self.capacity {
            if entries.capacity() == 0 {
                entries.reserve_exact(self.capacity);
            }
            entries.push((key, value, nanos));
        }
        (value, inner_reused)
    }

    fn clear(&self) {
        self.entries.borrow_mut().clear();
    }

    fn len(&self) -> usize {
        self.entries.borrow().len()
    }
}

/// The shared sub-results of one pose (interior mutability: methods see the problem by `&`).
/// Off by default, since a single method per pose gains nothing from it and would pay for the
/// bookkeeping and clock readings; [`crate::Problem::with_shared_results`] turns it on.
#[derive(Debug, Clone)]
pub struct SharedResults {
    outcomes: Store<SharedKey, PlanarOutcome>,
    polygons: Store<PolygonKey, Option<PlanarPolygon>>,
}

impl Default for SharedResults {
    /// Disabled: every lookup computes.
    fn default() -> Self {
        SharedResults {
            outcomes: Store::new(0),
            polygons: Store::new(0),
        }
    }
}

impl SharedResults {
    /// Storage that keeps what it computes.
    pub(crate) fn enabled() -> Self {
        SharedResults {
            outcomes: Store::new(CAPACITY),
            // Two constraints with limits × two references.
            polygons: Store::new(4),
        }
    }

    /// Whether results are kept (otherwise every lookup computes).
    pub fn is_enabled(&self) -> bool {
        self.outcomes.capacity > 0
    }

    /// The outcome for `key`, computed by `compute` unless already known, with the time to
    /// charge to the caller for it: 0 when computed now (the caller's own clock saw it), the
    /// stored time when reused. `compute` returns its outcome and the reused time inside it.
    pub(crate) fn get_or_compute(
        &self,
        key: SharedKey,
        compute: impl FnOnce() -> (PlanarOutcome, u64),
    ) -> (PlanarOutcome, u64) {
        self.outcomes.get_or_compute(key, compute)
    }

    /// The polygon for `key` (`None`: empty), built by `build` unless already known, with the
    /// time to charge as in [`SharedResults::get_or_compute`].
    pub fn polygon(
        &self,
        key: PolygonKey,
        build: impl FnOnce() -> Option<PlanarPolygon>,
    ) -> (Option<PlanarPolygon>, u64) {
        self.polygons.get_or_compute(key, || (build(), 0))
    }

    /// Forgets every entry: the next solve of each method pays for everything again.
    pub fn clear(&self) {
        self.outcomes.clear();
        self.polygons.clear();
    }

    /// Number of entries kept.
    pub fn len(&self) -> usize {
        self.outcomes.len() + self.polygons.len()
    }

    /// Whether nothing is kept.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Status;

    fn outcome(x: f64) -> PlanarOutcome {
        PlanarOutcome {
            lambda: [x, -x],
            status: Status::Solved,
            iterations: 3,
        }
    }

    #[test]
    fn a_key_is_computed_once_and_reuse_reports_the_stored_time() {
        let shared = SharedResults::enabled();
        let key = SharedKey::FreeInf {
            reference: Reference::Mid,
        };
        let mut calls = 0;
        let (first, charged) = shared.get_or_compute(key, || {
            calls += 1;
            std::thread::sleep(std::time::Duration::from_millis(2));
            (outcome(1.0), 5)
        });
        assert_eq!((first, charged), (outcome(1.0), 5));
        let (again, reused) = shared.get_or_compute(key, || panic!("recomputed"));
        assert_eq!(again, first);
        // At least the 2 ms sleep plus the 5 ns reused inside the first computation.
        assert!(reused >= 2_000_005, "stored time {reused} ns");
        assert_eq!(calls, 1);
        let other = SharedKey::FreeInf {
            reference: Reference::Zero,
        };
        assert_eq!(
            shared.get_or_compute(other, || (outcome(2.0), 0)).0,
            outcome(2.0)
        );
        assert_eq!(shared.len(), 2);
        shared.clear();
        assert!(shared.is_empty());
    }

    #[test]
    fn disabled_storage_computes_every_time_and_keeps_nothing() {
        let shared = SharedResults::default();
        let key = SharedKey::FreeInf {
            reference: Reference::Zero,
        };
        let mut calls = 0;
        for _ in 0..3 {
            let (value, charged) = shared.get_or_compute(key, || {
                calls += 1;
                (outcome(1.0), 0)
            });
            assert_eq!((value, charged), (outcome(1.0), 0));
        }
        assert_eq!(calls, 3);
        assert!(shared.is_empty());
    }
}
