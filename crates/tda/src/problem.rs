//! One pose's tension-distribution problem and its shared factorization (the types it
//! returns live in the leaf modules `factorization` and `outcome`).

use crate::constraint::Reference;
use crate::factorization::has_full_rank;
pub use crate::factorization::{Nullspace, ProblemError};
pub use crate::outcome::{Solution, Status};
use crate::settings::Settings;
use crate::shared::SharedResults;
use crate::solvers::householder::{self, LANES};
use crate::solvers::planar::{Planar, CABLES};
use crate::solvers::segment::{self, Segment};
use crate::wrench_set::WrenchSet;
use cablebench_model::interference::PoseInterference;
use cablebench_model::{PoseDynamics, Vector6, WrenchMatrix};
use nalgebra::{DMatrix, DVector};
use std::cell::{Cell, OnceCell};

/// One pose's inputs to [`Problem::rebuild_lanes`] besides W (which the caller has written
/// into the problem): the required wrench and the tension limits.
#[derive(Debug, Clone, Copy)]
pub struct PoseInputs<'a> {
    /// The required wrench.
    pub wrench: Vector6<f64>,
    /// Lower tension limits.
    pub f_min: &'a [f64],
    /// Upper tension limits.
    pub f_max: &'a [f64],
}

/// One pose: `W f = w` with `f_min ≤ f ≤ f_max` as limits (which ones a method enforces is its
/// own declaration). Build once per pose; every method reads the same factorization.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The 6 × n wrench matrix.
    pub w: WrenchMatrix,
    /// The required wrench.
    pub wrench: Vector6<f64>,
    /// Lower tension limits.
    pub f_min: DVector<f64>,
    /// Upper tension limits.
    pub f_max: DVector<f64>,
    /// Admissibility tolerance (same unit as the tensions).
    pub tolerance: f64,
    settings: Settings,
    wrench_set: Option<WrenchSet>,
    // Boxed: most runs carry neither, and a problem is built and moved once per pose.
    interference: Option<Box<(PoseInterference, u64)>>,
    dynamics: Option<Box<(PoseDynamics, u64)>>,
    // For 8 cables the factorization is `planar`'s arrays, and this form is made from them
    // on first use (most 8-cable paths read only the arrays); otherwise set at construction.
    nullspace: OnceCell<Option<Nullspace>>,
    // The time that first use took (see `nullspace_build_ns`).
    nullspace_ns: Cell<u64>,
    // Boxed: a problem moves a few times on its way to the methods, and the arrays are most
    // of its size.
    planar: Option<Box<Planar>>,
    segment: Option<Box<Segment>>,
    shared: SharedResults,
}

impl Problem {
    /// [`Problem::with_settings`] with the default [`Settings`].
    pub fn new(
        w: WrenchMatrix,
        wrench: Vector6<f64>,
        f_min: &[f64],
        f_max: &[f64],
        tolerance: f64,
    ) -> Result<Problem, ProblemError> {
        Problem::with_settings(w, wrench, f_min, f_max, tolerance, Settings::default())
    }

    /// Validates the inputs and factorizes W once. A rank-deficient W (by
    /// [`Settings::rank_tolerance`]) is a valid problem without a [`Nullspace`]; methods then
    /// report [`Status::RankDeficient`]. Every method solved on it uses `settings`.
    pub fn with_settings(
        w: WrenchMatrix,
        wrench: Vector6<f64>,
        f_min: &[f64],
        f_max: &[f64],
        tolerance: f64,
        settings: Settings,
    ) -> Result<Problem, ProblemError> {
        validate(&w, &wrench, f_min, f_max, tolerance)?;
        let (nullspace, planar, segment) =
            factorized(&w, &wrench, f_min, f_max, settings.rank_tolerance, None);
        Ok(Problem {
            w,
            wrench,
            f_min: DVector::from_column_slice(f_min),
            f_max: DVector::from_column_slice(f_max),
            tolerance,
            settings,
            wrench_set: None,
            interference: None,
            dynamics: None,
            nullspace,
            nullspace_ns: Cell::new(0),
            planar,
            segment,
            shared: SharedResults::default(),
        })
    }

    /// This problem made again, in place, for another pose: what [`Problem::with_settings`]
    /// builds from `self.w` as it is now (the caller has overwritten it, as
    /// `wrench_matrix_into` does), `wrench` and the limits, keeping this problem's heap storage
    /// (W, the limits, the 8-cable arrays, the shared results' entries) instead of allocating
    /// it again per pose. The wrench set, interference and dynamics are cleared; sharing of
    /// sub-results stays on or off as it was, emptied. On an error the problem holds no
    /// factorization and is not to be solved: rebuild it for a valid pose, or drop it.
    pub fn rebuild(
        &mut self,
        wrench: Vector6<f64>,
        f_min: &[f64],
        f_max: &[f64],
        tolerance: f64,
        settings: Settings,
    ) -> Result<(), ProblemError> {
        let storage = self.reset_for(
            &PoseInputs {
                wrench,
                f_min,
                f_max,
            },
            tolerance,
            settings,
        )?;
        (self.nullspace, self.planar, self.segment) = factorized(
            &self.w,
            &wrench,
            f_min,
            f_max,
            settings.rank_tolerance,
            storage,
        );
        Ok(())
    }

    /// [`Problem::rebuild`] of [`LANES`] problems at once, `inputs[l]` for `problems[l]`: the
    /// 8-cable ones are factorized side by side ([`householder::factorize_lanes`], the same
    /// bits as one by one), the others one by one.
    pub fn rebuild_lanes(
        problems: [&mut Problem; LANES],
        inputs: [PoseInputs; LANES],
        tolerance: f64,
        settings: Settings,
    ) -> [Result<(), ProblemError>; LANES] {
        let mut storage: [Option<Box<Planar>>; LANES] = Default::default();
        let mut results: [Result<(), ProblemError>; LANES] = std::array::from_fn(|_| Ok(()));
        for l in 0..LANES {
            match problems[l].reset_for(&inputs[l], tolerance, settings) {
                Ok(planar) => storage[l] = planar,
                Err(error) => results[l] = Err(error),
            }
        }
        let eight: [bool; LANES] =
            std::array::from_fn(|l| results[l].is_ok() && problems[l].w.ncols() == CABLES);
        // Lanes without an 8-cable pose repeat one that has one (their answers are dropped).
        let filler = (0..LANES).find(|&l| eight[l]);
        let manifolds = filler.map(|f| {
            let lane = |l: usize| if eight[l] { l } else { f };
            householder::factorize_lanes(
                std::array::from_fn(|l| &problems[lane(l)].w),
                std::array::from_fn(|l| &inputs[lane(l)].wrench),
                settings.rank_tolerance,
            )
        });
        for (l, problem) in problems.into_iter().enumerate() {
            if results[l].is_err() {
                continue;
            }
            let PoseInputs {
                wrench,
                f_min,
                f_max,
            } = inputs[l];
            let storage = storage[l].take();
            match manifolds.as_ref().filter(|_| eight[l]) {
                Some(manifolds) => {
                    problem.planar = manifolds[l].map(|m| {
                        Planar::boxed(
                            storage,
                            &m.particular,
                            &m.basis,
                            &problem.w,
                            &wrench,
                            f_min,
                            f_max,
                        )
                    });
                    problem.nullspace = OnceCell::new();
                }
                None => {
                    (problem.nullspace, problem.planar, problem.segment) = factorized(
                        &problem.w,
                        &wrench,
                        f_min,
                        f_max,
                        settings.rank_tolerance,
                        storage,
                    )
                }
            }
        }
        results
    }

    /// The first half of [`Problem::rebuild`]: the per-pose data cleared, the inputs checked
    /// and taken, and no factorization yet (so a problem whose inputs are refused has none).
    /// Returns the 8-cable arrays' storage for the factorization to fill.
    fn reset_for(
        &mut self,
        inputs: &PoseInputs,
        tolerance: f64,
        settings: Settings,
    ) -> Result<Option<Box<Planar>>, ProblemError> {
        self.wrench_set = None;
        self.interference = None;
        self.dynamics = None;
        self.nullspace_ns.set(0);
        self.shared.clear();
        let storage = self.planar.take();
        self.nullspace = OnceCell::from(None);
        self.segment = None;
        validate(
            &self.w,
            &inputs.wrench,
            inputs.f_min,
            inputs.f_max,
            tolerance,
        )?;
        self.wrench = inputs.wrench;
        self.tolerance = tolerance;
        self.settings = settings;
        copy_into(&mut self.f_min, inputs.f_min);
        copy_into(&mut self.f_max, inputs.f_max);
        Ok(storage)
    }

    /// Number of cables n.
    pub fn cable_count(&self) -> usize {
        self.w.ncols()
    }

    /// This problem with a set of required wrenches (each member as `wrench` is: what `W f`
    /// must equal), for the workspace analyses that test a set. Tension-distribution methods
    /// ignore it.
    pub fn with_wrench_set(mut self, wrenches: WrenchSet) -> Problem {
        self.set_wrench_set(wrenches);
        self
    }

    /// [`Problem::with_wrench_set`] in place.
    pub fn set_wrench_set(&mut self, wrenches: WrenchSet) {
        self.wrench_set = Some(wrenches);
    }

    /// The vertices of the required wrench set the pose must hold: those of
    /// [`Problem::with_wrench_set`], or the single `wrench`.
    pub fn wrench_set(&self) -> &[Vector6<f64>] {
        match &self.wrench_set {
            Some(set) => set.vertices(),
            None => std::slice::from_ref(&self.wrench),
        }
    }

    /// This problem with the pose's interference measures, for the methods whose
    /// [`crate::PoseData`] asks for them (the caller computes them only then), and what they
    /// cost to compute in ns: a method that reads them counts that time as its own (as it
    /// does for shared sub-results).
    pub fn with_interference(mut self, measures: PoseInterference, cost_ns: u64) -> Problem {
        self.set_interference(measures, cost_ns);
        self
    }

    /// [`Problem::with_interference`] in place.
    pub fn set_interference(&mut self, measures: PoseInterference, cost_ns: u64) {
        self.interference = Some(Box::new((measures, cost_ns)));
    }

    /// The interference measures given by [`Problem::with_interference`] and their cost (ns).
    pub fn interference(&self) -> Option<(&PoseInterference, u64)> {
        self.interference.as_deref().map(|(m, ns)| (m, *ns))
    }

    /// This problem with the platform's dynamics at the pose, for the methods whose
    /// [`crate::PoseData`] asks for them, and their cost (ns), as for the interference.
    pub fn with_dynamics(mut self, dynamics: PoseDynamics, cost_ns: u64) -> Problem {
        self.set_dynamics(dynamics, cost_ns);
        self
    }

    /// [`Problem::with_dynamics`] in place.
    pub fn set_dynamics(&mut self, dynamics: PoseDynamics, cost_ns: u64) {
        self.dynamics = Some(Box::new((dynamics, cost_ns)));
    }

    /// The dynamics given by [`Problem::with_dynamics`] and their cost (ns).
    pub fn dynamics(&self) -> Option<(&PoseDynamics, u64)> {
        self.dynamics.as_deref().map(|(d, ns)| (d, *ns))
    }

    /// The required wrench set given by [`Problem::with_wrench_set`], if any.
    pub(crate) fn required_wrench_set(&self) -> Option<&WrenchSet> {
        self.wrench_set.as_ref()
    }

    /// The solver settings every method uses on this pose.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The shared factorization, `None` when W does not have rank 6.
    pub fn nullspace(&self) -> Option<&Nullspace> {
        self.nullspace
            .get_or_init(|| {
                let start = crate::clock::now();
                let nullspace = self.planar.as_deref().map(Planar::nullspace);
                self.nullspace_ns.set(start.elapsed_ns().max(1));
                nullspace
            })
            .as_ref()
    }

    /// The time (ns) it took to make the n-cable [`Nullspace`] from an 8-cable problem's arrays
    /// on its first use ([`Problem::nullspace`]): 0 until then, and for every other problem.
    /// It is part of the factorization, which belongs to no method, so a solve's own time
    /// leaves it out ([`Problem::own_time_ns`]) whichever method happened to read it first.
    pub fn nullspace_build_ns(&self) -> u64 {
        self.nullspace_ns.get()
    }

    /// A method's own time for solution `s` on this problem: `elapsed_ns` on the caller's clock
    /// plus the sub-results it reused (counted as if recomputed), less its diagnostics and less
    /// the n-cable factorization made during the solve (`built_before`: the
    /// [`Problem::nullspace_build_ns`] read before it).
    pub fn own_time_ns(&self, elapsed_ns: u64, s: &Solution, built_before: u64) -> u64 {
        let made_now = self.nullspace_build_ns().saturating_sub(built_before);
        (elapsed_ns + s.reused_ns).saturating_sub(s.diagnostic_ns + made_now)
    }

    /// The shared factorization as fixed-size arrays when the redundancy is 2 (8 cables), for
    /// the allocation-free fast paths; `None` otherwise or when W does not have rank 6.
    pub fn planar(&self) -> Option<&Planar> {
        self.planar.as_deref()
    }

    /// The shared factorization as fixed-size arrays when the redundancy is 1 (7 cables), for
    /// the exact one-dimensional paths; `None` otherwise or when W does not have rank 6.
    pub fn segment(&self) -> Option<&Segment> {
        self.segment.as_deref()
    }

    /// This problem with sharing of sub-results between the methods solved on it turned on
    /// (see [`crate::shared`]): for running many methods per pose. Answers are unchanged.
    pub fn with_shared_results(mut self) -> Problem {
        self.share_results();
        self
    }

    /// [`Problem::with_shared_results`] in place (a problem is large: a move is a copy).
    /// Already sharing, it keeps its entries (and their storage): they are this pose's.
    pub fn share_results(&mut self) {
        if !self.shared.is_enabled() {
            self.shared = SharedResults::enabled();
        }
    }

    /// Sub-results the methods of this pose share (see [`crate::shared`]).
    pub fn shared(&self) -> &SharedResults {
        &self.shared
    }

    /// The same pose in the scaled tensions `g = D f`, `D = diag(scales)` (each finite and
    /// positive): `W D⁻¹`, the same wrench, limits `D f_min` and `D f_max`, and the tolerance times
    /// the smallest scale (no looser on f). Its factorization comes from this one's without a
    /// new QR: `ker(W D⁻¹) = D ker W`, so the basis is `D N` orthonormalized (modified
    /// Gram–Schmidt, twice), and the minimum-norm solution is `D f_p` minus its part in that
    /// kernel. `None` when `scales` has the wrong length or a bad entry.
    pub fn scaled(&self, scales: &[f64]) -> Option<Problem> {
        let n = self.cable_count();
        if scales.len() != n || !scales.iter().all(|d| d.is_finite() && *d > 0.0) {
            return None;
        }
        let mut w = self.w.clone();
        for (mut column, d) in w.column_iter_mut().zip(scales) {
            column /= *d;
        }
        let f_min: Vec<f64> = self.f_min.iter().zip(scales).map(|(f, d)| f * d).collect();
        let f_max: Vec<f64> = self.f_max.iter().zip(scales).map(|(f, d)| f * d).collect();
        let smallest = scales.iter().fold(f64::INFINITY, |a, &d| a.min(d));
        let nullspace = self.nullspace().map(|ns| {
            let r = ns.basis.ncols();
            let mut basis = ns.basis.clone();
            // Column-major: column k is values[k n..(k + 1) n].
            let values = basis.as_mut_slice();
            for column in values.chunks_exact_mut(n) {
                for (v, d) in column.iter_mut().zip(scales) {
                    *v *= d;
                }
            }
            for k in 0..r {
                let (done, rest) = values.split_at_mut(k * n);
                let column = &mut rest[..n];
                for _ in 0..2 {
                    for previous in done.chunks_exact(n) {
                        let along: f64 = previous.iter().zip(&*column).map(|(a, b)| a * b).sum();
                        for (c, p) in column.iter_mut().zip(previous) {
                            *c -= along * p;
                        }
                    }
                }
                let length = column.iter().map(|c| c * c).sum::<f64>().sqrt();
                for c in column.iter_mut() {
                    *c /= length;
                }
            }
            let mut particular = ns.particular.clone();
            for (p, d) in particular.iter_mut().zip(scales) {
                *p *= d;
            }
            for column in basis.as_slice().chunks_exact(n) {
                let along: f64 = column
                    .iter()
                    .zip(particular.iter())
                    .map(|(a, b)| a * b)
                    .sum();
                for (p, c) in particular.iter_mut().zip(column) {
                    *p -= along * c;
                }
            }
            Nullspace { particular, basis }
        });
        let (planar, segment) = array_forms(nullspace.as_ref(), &w, &self.wrench, &f_min, &f_max);
        let nullspace = OnceCell::from(nullspace);
        Some(Problem {
            w,
            wrench: self.wrench,
            f_min: DVector::from_vec(f_min),
            f_max: DVector::from_vec(f_max),
            tolerance: self.tolerance * smallest,
            settings: self.settings,
            wrench_set: None,
            interference: self.interference.clone(),
            dynamics: self.dynamics.clone(),
            nullspace,
            nullspace_ns: Cell::new(0),
            planar,
            segment,
            shared: SharedResults::default(),
        })
    }

    /// Mid-range tensions `(f_min + f_max) / 2`.
    pub fn f_mid(&self) -> DVector<f64> {
        (&self.f_min + &self.f_max) * 0.5
    }
}

/// The checks [`Problem::with_settings`] makes of its inputs.
fn validate(
    w: &WrenchMatrix,
    wrench: &Vector6<f64>,
    f_min: &[f64],
    f_max: &[f64],
    tolerance: f64,
) -> Result<(), ProblemError> {
    let n = w.ncols();
    for len in [f_min.len(), f_max.len()] {
        if len != n {
            return Err(ProblemError::LimitLength {
                got: len,
                expected: n,
            });
        }
    }
    if !all_finite(w.as_slice()) {
        return Err(ProblemError::NotFinite("the wrench matrix"));
    }
    if !all_finite(wrench.as_slice()) {
        return Err(ProblemError::NotFinite("the required wrench"));
    }
    if !(all_finite(f_min) && all_finite(f_max)) {
        return Err(ProblemError::NotFinite("the tension limits"));
    }
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(ProblemError::BadTolerance(tolerance));
    }
    Ok(())
}

/// `values` into `vector`, reusing its storage when the lengths match.
fn copy_into(vector: &mut DVector<f64>, values: &[f64]) {
    if vector.len() == values.len() {
        vector.as_mut_slice().copy_from_slice(values);
    } else {
        *vector = DVector::from_column_slice(values);
    }
}

/// Whether every value is finite, without a branch per value: `v − v` is +0 (all bits zero)
/// for a finite `v` and NaN for ±∞ and NaN, so the bitwise or of those differences is zero
/// exactly when every value is finite. An integer or is associative, so the loop runs in
/// vector registers with independent accumulators (a floating-point sum of `v · 0` is one
/// chain of dependent additions, which took most of the check's time); a problem checks its
/// 70-odd inputs once per pose.
#[allow(clippy::eq_op)] // `v − v` is the point: zero exactly for finite `v`.
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(0u64, |bits, v| bits | (v - v).to_bits()) == 0
}

/// The factorization in the forms a problem keeps: for 8 cables only the arrays
/// ([`householder::factorize`] into [`Planar`], in `storage` when given), otherwise the
/// [`Nullspace`] and, for 7, its arrays.
#[allow(clippy::type_complexity)]
fn factorized(
    w: &WrenchMatrix,
    wrench: &Vector6<f64>,
    f_min: &[f64],
    f_max: &[f64],
    rank_tolerance: f64,
    storage: Option<Box<Planar>>,
) -> (
    OnceCell<Option<Nullspace>>,
    Option<Box<Planar>>,
    Option<Box<Segment>>,
) {
    if w.ncols() == CABLES {
        let planar = householder::factorize(w, wrench, rank_tolerance)
            .map(|m| Planar::boxed(storage, &m.particular, &m.basis, w, wrench, f_min, f_max));
        return (OnceCell::new(), planar, None);
    }
    let nullspace = factorize(w, wrench, rank_tolerance);
    let (planar, segment) = array_forms(nullspace.as_ref(), w, wrench, f_min, f_max);
    (OnceCell::from(nullspace), planar, segment)
}

fn factorize(w: &WrenchMatrix, wrench: &Vector6<f64>, rank_tolerance: f64) -> Option<Nullspace> {
    let n = w.ncols();
    if n < 6 {
        return None;
    }
    let wt = DMatrix::from_iterator(n, 6, w.transpose().iter().copied());
    let qr = wt.qr();
    let r = qr.r();
    if !has_full_rank(|k| r[(k, k)], rank_tolerance) {
        return None;
    }
    // Full Q from Householder reflectors: Qᵀ I gives every column, range first, kernel after.
    let mut qt = DMatrix::<f64>::identity(n, n);
    qr.q_tr_mul(&mut qt);
    let q = qt.transpose();
    let basis = q.columns(6, n - 6).into_owned();
    // W f = w with W = Rᵀ Q₁ᵀ: f_p = Q₁ R⁻ᵀ w.
    let rt = r.transpose();
    let z = rt.solve_lower_triangular(&DVector::from_column_slice(wrench.as_slice()))?;
    let particular = q.columns(0, 6) * z;
    Some(Nullspace { particular, basis })
}

/// The factorization as fixed-size arrays where the redundancy has them: 8 cables (`Planar`),
/// 7 cables (`Segment`).
fn array_forms(
    nullspace: Option<&Nullspace>,
    w: &WrenchMatrix,
    wrench: &Vector6<f64>,
    f_min: &[f64],
    f_max: &[f64],
) -> (Option<Box<Planar>>, Option<Box<Segment>>) {
    let planar = nullspace
        .filter(|ns| ns.basis.nrows() == CABLES)
        .map(|ns| Planar::from_factorization(ns, w, wrench, f_min, f_max));
    let segment = nullspace
        .filter(|ns| ns.basis.nrows() == segment::CABLES)
        .map(|ns| Box::new(Segment::from_factorization(ns, f_min, f_max)));
    (planar, segment)
}

impl Reference {
    /// The reference vector c for a problem.
    pub fn vector(self, problem: &Problem) -> DVector<f64> {
        match self {
            Reference::Zero => DVector::zeros(problem.cable_count()),
            Reference::Mid => problem.f_mid(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::all_finite;

    /// `all_finite` agrees with `f64::is_finite` value by value (the independent check), for
    /// every length up to 12 and each non-finite value at each position, among extreme finite
    /// values (whose products with 0 must not overflow into NaN).
    #[test]
    fn all_finite_agrees_with_is_finite_everywhere() {
        let finite = [
            0.0,
            -0.0,
            1.0,
            -3.5,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        for len in 0..=12 {
            let values: Vec<f64> = (0..len).map(|i| finite[i % finite.len()]).collect();
            assert!(all_finite(&values), "{values:?}");
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in 0..len {
                    let mut with_bad = values.clone();
                    with_bad[at] = bad;
                    assert_eq!(
                        all_finite(&with_bad),
                        with_bad.iter().all(|v| v.is_finite()),
                        "{with_bad:?}"
                    );
                }
            }
        }
    }
}
