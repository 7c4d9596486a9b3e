//! Admissibility of a tension vector and the force-distribution value μ (paper Eq. 14).

use crate::solvers::planar::{self, Planar};
use crate::{Problem, Solution};
use nalgebra::DVector;

/// Default admissibility tolerance, in the tension unit (1e-6 kg for the paper).
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// Euclidean equilibrium residual ‖W f − w‖.
pub fn residual(problem: &Problem, f: &DVector<f64>) -> f64 {
    if let Some(pl) = problem.planar().filter(|_| f.len() == planar::CABLES) {
        return pl.residual(f.as_slice());
    }
    let wf = &problem.w * f;
    (0..6)
        .map(|k| (wf[k] - problem.wrench[k]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The quality figures of one solve, computed in one pass: what the runner stores per row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assessment {
    /// See [`is_admissible`].
    pub admissible: bool,
    /// ‖W f − w‖, NaN when the status carries no tensions.
    pub residual: f64,
    /// μ = ‖f − f_mid‖_∞, NaN when the status carries no tensions.
    pub mu: f64,
}

/// No tensions to assess: not admissible, residual and μ NaN.
const NO_ANSWER: Assessment = Assessment {
    admissible: false,
    residual: f64::NAN,
    mu: f64::NAN,
};

/// Residual, μ and admissibility of `solution`, the residual computed once.
pub fn assess(problem: &Problem, solution: &Solution) -> Assessment {
    if !solution.status.has_tensions() || solution.tensions.len() != problem.cable_count() {
        return NO_ANSWER;
    }
    measured(problem, &solution.tensions).unwrap_or(NO_ANSWER)
}

/// [`assess`] of tensions `f` of the problem's length: `None` when one is not finite. One pass
/// over the cables for finiteness, the limits and μ (this runs once per solve).
fn measured(problem: &Problem, f: &DVector<f64>) -> Option<Assessment> {
    let tol = problem.tolerance;
    let (lo, hi) = (problem.f_min.as_slice(), problem.f_max.as_slice());
    // 8 cables (most rows): the same pass on arrays, unrolled without bounds checks.
    if let (Some(pl), Ok(f), Ok(lo), Ok(hi)) = (
        problem.planar(),
        <&[f64; planar::CABLES]>::try_from(f.as_slice()),
        <&[f64; planar::CABLES]>::try_from(lo),
        <&[f64; planar::CABLES]>::try_from(hi),
    ) {
        return measured_8(pl, f, lo, hi, tol);
    }
    let (finite, within, mu) = limits_pass(f.as_slice(), lo, hi, tol);
    finite.then(|| assessment(within, residual(problem, f), mu, tol))
}

crate::solvers::avx2_dispatch! {
    /// [`measured`] of 8 tensions on the factorization's arrays: a pass over the cables and
    /// the residual on the columns of W. It runs once per solve, so it has an AVX2 build
    /// (the same bits; a test holds this).
    fn measured_8(
        pl: &Planar,
        f: &[f64; planar::CABLES],
        lo: &[f64; planar::CABLES],
        hi: &[f64; planar::CABLES],
        tol: f64,
    ) -> Option<Assessment> = measured_8_avx2 => measured_8_body;
}

/// The body of [`measured_8`], inlined into each build of it.
#[inline(always)]
fn measured_8_body(
    pl: &Planar,
    f: &[f64; planar::CABLES],
    lo: &[f64; planar::CABLES],
    hi: &[f64; planar::CABLES],
    tol: f64,
) -> Option<Assessment> {
    let (finite, within, mu) = limits_pass(f, lo, hi, tol);
    finite.then(|| assessment(within, pl.residual(f), mu, tol))
}

/// One pass over the cables: whether every tension is finite, whether every one lies within
/// its limits (to `tol`), and μ. Generic so that the 8-cable call takes arrays (its loop
/// unrolled, without bounds checks) and any other count slices; the same operations in the
/// same order either way.
#[inline(always)]
fn limits_pass<T: AsRef<[f64]> + ?Sized>(f: &T, lo: &T, hi: &T, tol: f64) -> (bool, bool, f64) {
    let (mut finite, mut within, mut mu) = (true, true, 0.0f64);
    for ((&fi, &lo), &hi) in f.as_ref().iter().zip(lo.as_ref()).zip(hi.as_ref()) {
        finite &= fi.is_finite();
        within &= fi >= lo - tol && fi <= hi + tol;
        mu = mu.max((fi - 0.5 * (lo + hi)).abs());
    }
    (finite, within, mu)
}

/// The assessment of finite tensions from their pass and residual.
#[inline(always)]
fn assessment(within: bool, residual: f64, mu: f64, tol: f64) -> Assessment {
    Assessment {
        admissible: within && residual <= tol,
        residual,
        mu,
    }
}

/// The status a row is stored with: `solved` is a claim that the tensions meet the method's
/// own guarantees (`W f = w` within the tolerance, and the limits it `guarantees`), and a
/// claim the tensions do not hold is stored as `broken` (`almost-solved` for the built-in
/// methods, `wrong-answer` for a plugin's; tensions kept, never admissible, since
/// admissibility checks the same conditions). Any other status is kept.
/// `assessment` is [`assess`] of the same solution.
pub fn checked_status(
    problem: &Problem,
    guarantees: crate::Constraint,
    broken: crate::Status,
    solution: &Solution,
    assessment: &Assessment,
) -> crate::Status {
    use crate::{Constraint, Status};
    // An admissible row (most solved rows) meets every guarantee already: nothing to recheck.
    if solution.status != Status::Solved || assessment.admissible {
        return solution.status;
    }
    let tol = problem.tolerance;
    // NaN (no tensions of the right length) fails both comparisons: not a held claim.
    let balanced = assessment.residual <= tol;
    let f = &solution.tensions;
    let within = f.len() == problem.cable_count()
        && match guarantees {
            Constraint::None => true,
            Constraint::Lower => with_limits(problem, f).all(|(fi, lo, _)| fi >= lo - tol),
            Constraint::Box => {
                with_limits(problem, f).all(|(fi, lo, hi)| fi >= lo - tol && fi <= hi + tol)
            }
        };
    if balanced && within {
        Status::Solved
    } else {
        broken
    }
}

/// Admissible: the status carries tensions, `f_min − tol ≤ f ≤ f_max + tol` and
/// `‖W f − w‖ ≤ tol`, with `tol = problem.tolerance`.
pub fn is_admissible(problem: &Problem, solution: &Solution) -> bool {
    assess(problem, solution).admissible
}

/// μ = ‖f − f_mid‖_∞, the integrand of Eq. (14).
pub fn force_distribution(problem: &Problem, f: &DVector<f64>) -> f64 {
    with_limits(problem, f)
        .map(|(fi, lo, hi)| (fi - 0.5 * (lo + hi)).abs())
        .fold(0.0, f64::max)
}

/// `(f_i, f_min,i, f_max,i)` per cable, over slices rather than nalgebra's strided matrix
/// iterators (this runs once per solve).
fn with_limits<'a>(
    problem: &'a Problem,
    f: &'a DVector<f64>,
) -> impl Iterator<Item = (f64, f64, f64)> + 'a {
    f.as_slice()
        .iter()
        .zip(
            problem
                .f_min
                .as_slice()
                .iter()
                .zip(problem.f_max.as_slice()),
        )
        .map(|(&fi, (&lo, &hi))| (fi, lo, hi))
}

/// `method`'s solution `s` at `problem` judged as a result row is, its status corrected
/// where its claim does not hold: a distribution method claiming tensions with a non-finite
/// one has failed (`numerical-error`), and a `solved` claim its tensions do not hold is
/// stored with [`crate::TensionDistribution::broken_claim_status`] ([`checked_status`]); a
/// workspace analysis (rows without tensions) is admissible iff it says `solved` (inside).
pub fn judge(
    method: &dyn crate::TensionDistribution,
    problem: &Problem,
    s: &mut Solution,
) -> Assessment {
    use crate::{FamilyRole, Status};
    if method.meta().family.role == FamilyRole::Workspace {
        return Assessment {
            admissible: s.status == Status::Solved,
            ..NO_ANSWER
        };
    }
    // Finiteness comes from the assessment's own pass over the tensions, not a second one.
    let quality = if !s.status.has_tensions() {
        NO_ANSWER
    } else {
        let quality = if s.tensions.len() == problem.cable_count() {
            measured(problem, &s.tensions)
        } else {
            s.tensions
                .iter()
                .all(|v| v.is_finite())
                .then_some(NO_ANSWER)
        };
        quality.unwrap_or_else(|| {
            s.status = Status::NumericalError;
            NO_ANSWER
        })
    };
    s.status = checked_status(
        problem,
        method.guarantees(),
        method.broken_claim_status(),
        s,
        &quality,
    );
    quality
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workloads::{paper_poses, paper_problems};

    /// The AVX2 build of the 8-cable assessment gives the portable build's bits (residual, μ,
    /// admissibility) on tensions inside the limits, outside them, far from `W f = w` and not
    /// finite. Skipped on a CPU without AVX2, where only one build runs.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn the_avx2_assessment_gives_the_portable_bits() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut compared = 0;
        for problem in paper_problems(&paper_poses(6, 4, 4)) {
            let Some(pl) = problem.planar() else { continue };
            let lo: [f64; planar::CABLES] = problem.f_min.as_slice().try_into().unwrap();
            let hi: [f64; planar::CABLES] = problem.f_max.as_slice().try_into().unwrap();
            let fp = pl.particular;
            let candidates = [
                fp,
                std::array::from_fn(|i| fp[i] + 30.0 * pl.basis[i][0] - 7.0 * pl.basis[i][1]),
                std::array::from_fn(|i| fp[i] + 1.0 + i as f64),
                std::array::from_fn(|i| if i == 3 { f64::NAN } else { fp[i] }),
            ];
            for f in candidates {
                let portable = measured_8_body(pl, &f, &lo, &hi, problem.tolerance);
                #[allow(unsafe_code)]
                // SAFETY: AVX2 is detected above.
                let avx2 = unsafe { measured_8_avx2(pl, &f, &lo, &hi, problem.tolerance) };
                let bits = |a: Option<Assessment>| {
                    a.map(|a| (a.admissible, a.residual.to_bits(), a.mu.to_bits()))
                };
                assert_eq!(bits(portable), bits(avx2), "tensions {f:?}");
                compared += 1;
            }
        }
        assert!(compared > 300, "{compared} assessments compared");
    }
}
