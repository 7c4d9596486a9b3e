//! The closed-form family: the closed-form method, its improved version and the puncture
//! method. Every variant runs on any number of cables n ≥ 7.
//!
//! With `W⁺ = Wᵀ (W Wᵀ)⁻¹` and `f_m = (f_min + f_max) / 2`:
//!
//! - `cf`: Pott, Bruckmann & Mikelsons, "Closed-form force distribution for parallel
//!   wire robots", *Computational Kinematics* 2009: `f = f_m + W⁺ (w − W f_m)`, the tensions
//!   nearest `f_m` in the 2-norm (so it equals `pnorm` p = 2, unconstrained, relative). It
//!   claims nothing about the limits: the pose is admissible iff this `f` is within them.
//! - `icf`: Pott, "An improved force distribution algorithm for over-constrained cable-driven
//!   parallel robots", *Computational Kinematics* (CK 2013, Springer 2014), pp. 139–146: compute
//!   `cf` on the free cables; while a free tension violates a limit, fix the most violating
//!   cable (largest of `f_min,i − f_i` and `f_i − f_max,i`) at that limit, move its
//!   contribution to the right-hand side (`w ← w − w_i f_lim,i`), remove its column and repeat.
//!   A cable once fixed is never released, as published. The pose is reported `infeasible`
//!   when the remaining columns no longer span the wrench space (rank < 6). Claim: an answer
//!   satisfies `W f = w` and `f_min ≤ f ≤ f_max` (within the tolerance); the method may reject
//!   poses of the static workspace, never admit one outside it. Iterations count the cables
//!   fixed.
//! - `puncture`: Müller, Reichert & Bruckmann, "Analysis of a real-time capable cable force
//!   computation method", *Cable-Driven Parallel Robots* 2015: `f₀ = W⁺ w`; if `f₀` is within
//!   the limits return it; otherwise take the `icf` answer `f_c` (when there is one) and return
//!   the point of the segment from `f₀` to `f_c` nearest `f₀` that is within the limits. Every
//!   point of the segment satisfies `W f = w`, and the limits hold from that point to `f_c`
//!   (a box is convex). Same claims as `icf`.
//!
//! With every cable free, the closed form is the projection `f_p + N Nᵀ (c − f_p)` on the
//! pose's shared factorization (`f = f_p + N λ`). Once cables are fixed, it is the projection
//! of that λ onto the fixed cables' equations `N_F λ = β_F` (see [`improved_closed_form`]): an
//! |F| × |F| solve, |F| ≤ r, with no refactorization of W. The tests hold it, step by step, to
//! the published column-removal form on an SVD pseudo-inverse.

use crate::method::{
    resolve_params, Choice, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, ParamError,
    ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::DVector;

/// The `closed-form` family.
pub struct ClosedFormFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "closed-form",
    title: "closed form",
    summary: "closed-form tensions nearest f_mid (cf), its improved version fixing violated cables at their limits (icf), and the puncture method (any n >= 7)",
    params: &[ParamInfo {
        name: "variant",
        summary: "cf: f = f_m + W+(w - W f_m) (Pott 2009); icf: cf with violated cables fixed at their limits one at a time (Pott 2014); puncture: the admissible point of the segment from W+ w to the icf answer nearest W+ w (Mueller 2015)",
        kind: ParamKind::Word(&[
            Choice {
                value: "cf",
                label: "basic (cf)",
            },
            Choice {
                value: "icf",
                label: "improved (icf)",
            },
            Choice {
                value: "puncture",
                label: "puncture",
            },
        ]),
        default: None,
        id_style: IdStyle::Value,
        examples: &[],
    }],
    role: FamilyRole::Distribution,
    sweep: None,
    cost: None,
    outputs: &[],
};

/// Which of the three methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The closed-form method.
    Cf,
    /// The improved closed-form method.
    Icf,
    /// The puncture method.
    Puncture,
}

impl MethodFamily for ClosedFormFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let values = resolve_params(&SPEC, params)?;
        let variant = match values.word("variant").as_str() {
            "cf" => Variant::Cf,
            "icf" => Variant::Icf,
            _ => Variant::Puncture,
        };
        Ok(Box::new(ClosedForm {
            meta: MethodMeta::new(&SPEC, values.into_values()),
            variant,
        }))
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        ["cf", "icf", "puncture"]
            .into_iter()
            .map(|v| ParamMap::from([("variant".to_string(), ParamValue::Text(v.into()))]))
            .collect()
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // cf is the relative, unconstrained 2-norm minimizer: Clarabel's QP computes it too.
        let cf = matches!(params.get("variant"), Some(ParamValue::Text(t)) if t == "cf");
        cf.then(|| {
            let text = |t: &str| ParamValue::Text(t.into());
            (
                "pnorm",
                ParamMap::from([
                    ("p".to_string(), ParamValue::Number(2.0)),
                    ("constraint".to_string(), text("none")),
                    ("reference".to_string(), text("mid")),
                    ("solver".to_string(), text("general")),
                ]),
            )
        })
    }
}

/// One variant of the family.
#[derive(Debug, Clone)]
pub struct ClosedForm {
    meta: MethodMeta,
    variant: Variant,
}

/// How the improved closed form ended.
#[derive(Debug, Clone, PartialEq)]
pub struct IcfOutcome {
    /// Tensions within the limits, `None` when the method failed.
    pub tensions: Option<DVector<f64>>,
    /// The cables fixed, in order, with whether each was fixed at its upper limit.
    pub fixed: Vec<(usize, bool)>,
}

/// `c + W⁺ (w − W c)` with every cable free, from the pose's shared factorization: the point
/// of the solution set `f_p + N λ` nearest `c` is `f_p + N Nᵀ (c − f_p)` (the same point, as
/// `W⁺` projects onto the row space and `N` spans its complement).
fn closed_form_all(problem: &Problem, c: &DVector<f64>) -> Option<DVector<f64>> {
    let ns = problem.nullspace()?;
    let lambda = ns.basis.tr_mul(&(c - &ns.particular));
    Some(ns.tensions(&lambda))
}

/// The closed-form method: `f_m + W⁺ (w − W f_m)`, `None` when W has rank < 6.
pub fn closed_form(problem: &Problem) -> Option<DVector<f64>> {
    closed_form_all(problem, &problem.f_mid())
}

/// The improved closed-form method, with the sequence of cables it fixed.
///
/// Computed in the nullspace: with `f = f_p + N λ` and N orthonormal,
/// `‖f − f_m‖² = ‖λ − λ_cf‖² + const` where `λ_cf = Nᵀ (f_m − f_p)`, so the closed form of the
/// cables left free once the set F is fixed at its limits (the published `c + A⁺ (b − A c)` on
/// the remaining columns A) is the projection of `λ_cf` onto `{λ : N_F λ = β_F}`, `β_F` the
/// limits minus `f_p` on F: `λ = λ_cf + N_Fᵀ G⁻¹ (β_F − N_F λ_cf)` with `G = N_F N_Fᵀ`, an
/// |F| × |F| system instead of a QR of the n − |F| remaining columns. The remaining columns
/// span the wrench space iff N_F has full row rank (rank A = 6 − |F| + rank N_F), so more than
/// r fixed cables, or a Cholesky pivot of G at or below `rank_tolerance²` (N's rows have norm
/// at most 1), is the published failure.
pub fn improved_closed_form(problem: &Problem) -> IcfOutcome {
    let Some(ns) = problem.nullspace() else {
        return IcfOutcome {
            tensions: None,
            fixed: Vec::new(),
        };
    };
    let n = problem.cable_count();
    let r = ns.redundancy();
    // Column-major n × r: N_ik at k n + i.
    let (basis, particular) = (ns.basis.as_slice(), ns.particular.as_slice());
    let tol = problem.tolerance;
    let tie = problem.settings().tie_tolerance;
    let rank_floor = problem.settings().rank_tolerance.powi(2);
    let (f_min, f_max) = (problem.f_min.as_slice(), problem.f_max.as_slice());
    let limit_of = |j: usize, upper: bool| if upper { f_max[j] } else { f_min[j] };
    // One scratch buffer: λ_cf, λ, the Cholesky factor (r × r at most) and μ.
    let mut scratch = vec![0.0; 3 * r + r * r];
    let (lambda_cf, rest) = scratch.split_at_mut(r);
    let (lambda, rest) = rest.split_at_mut(r);
    let (factor, mu) = rest.split_at_mut(r * r);
    for k in 0..r {
        let column = &basis[k * n..(k + 1) * n];
        lambda_cf[k] = (0..n)
            .map(|i| column[i] * (0.5 * (f_min[i] + f_max[i]) - particular[i]))
            .sum();
    }
    lambda.copy_from_slice(lambda_cf);
    let mut f = vec![0.0; n];
    let mut fixed: Vec<(usize, bool)> = Vec::with_capacity(r + 1);
    loop {
        f.copy_from_slice(particular);
        for (k, &l) in lambda.iter().enumerate() {
            for (fi, &b) in f.iter_mut().zip(&basis[k * n..(k + 1) * n]) {
                *fi += b * l;
            }
        }
        // The most violating free cable, if any violation exceeds the tolerance. Violations
        // equal to rounding (symmetric robots and poses tie exactly in exact arithmetic) go to
        // the lowest cable index, so the choice does not depend on rounding noise.
        let violation = |j: usize| {
            let (below, above) = (f_min[j] - f[j], f[j] - f_max[j]);
            if above > below {
                (above, true)
            } else {
                (below, false)
            }
        };
        let is_free = |j: &usize| !fixed.iter().any(|&(k, _)| k == *j);
        let largest = (0..n)
            .filter(is_free)
            .map(|j| violation(j).0)
            .fold(f64::NEG_INFINITY, f64::max);
        let worst = (largest > tol)
            .then(|| {
                let cutoff = largest - tie * largest.abs().max(1.0);
                (0..n).filter(is_free).find(|&j| violation(j).0 >= cutoff)
            })
            .flatten();
        let Some(j) = worst else {
            for &(j, upper) in &fixed {
                f[j] = limit_of(j, upper);
            }
            return IcfOutcome {
                tensions: Some(DVector::from_vec(f)),
                fixed,
            };
        };
        fixed.push((j, violation(j).1));
        let projected = fixed.len() <= r
            && project_onto_fixed(
                basis, particular, &fixed, lambda_cf, rank_floor, &limit_of, factor, mu, lambda,
            );
        if !projected {
            return IcfOutcome {
                tensions: None,
                fixed,
            };
        }
    }
}

/// Writes `λ_cf + N_Fᵀ G⁻¹ (β_F − N_F λ_cf)` to `lambda`, with `G = N_F N_Fᵀ` factorized by
/// Cholesky into `factor` (k × k, k = |F|) and `μ = G⁻¹ (…)` in `mu`; false when a pivot of G
/// is at or below `rank_floor` (the fixed rows of N are dependent). `basis` is column-major.
#[allow(clippy::too_many_arguments)]
fn project_onto_fixed(
    basis: &[f64],
    particular: &[f64],
    fixed: &[(usize, bool)],
    lambda_cf: &[f64],
    rank_floor: f64,
    limit_of: &impl Fn(usize, bool) -> f64,
    factor: &mut [f64],
    mu: &mut [f64],
    lambda: &mut [f64],
) -> bool {
    let (k, r) = (fixed.len(), lambda_cf.len());
    let n = particular.len();
    let row = |a: usize, c: usize| basis[c * n + fixed[a].0];
    for a in 0..k {
        for b in 0..=a {
            let mut g: f64 = (0..r).map(|c| row(a, c) * row(b, c)).sum();
            g -= (0..b)
                .map(|c| factor[a * k + c] * factor[b * k + c])
                .sum::<f64>();
            if a == b {
                if g <= rank_floor {
                    return false;
                }
                factor[a * k + a] = g.sqrt();
            } else {
                factor[a * k + b] = g / factor[b * k + b];
            }
        }
    }
    // μ = G⁻¹ (β_F − N_F λ_cf) by the two triangular solves.
    for a in 0..k {
        let (j, upper) = fixed[a];
        let on_row: f64 = (0..r).map(|c| row(a, c) * lambda_cf[c]).sum();
        mu[a] = limit_of(j, upper) - particular[j] - on_row;
    }
    for a in 0..k {
        let s: f64 = (0..a).map(|c| factor[a * k + c] * mu[c]).sum();
        mu[a] = (mu[a] - s) / factor[a * k + a];
    }
    for a in (0..k).rev() {
        let s: f64 = (a + 1..k).map(|c| factor[c * k + a] * mu[c]).sum();
        mu[a] = (mu[a] - s) / factor[a * k + a];
    }
    for c in 0..r {
        lambda[c] = lambda_cf[c] + (0..k).map(|a| row(a, c) * mu[a]).sum::<f64>();
    }
    true
}

/// The puncture method: the admissible point of the segment from `W⁺ w` to the `icf` answer
/// nearest `W⁺ w`; also returns the number of cables `icf` fixed.
pub fn puncture(problem: &Problem) -> (Option<DVector<f64>>, u32) {
    let n = problem.cable_count();
    // W⁺ w is the particular solution of the pose's factorization.
    let Some(f0) = problem.nullspace().map(|ns| ns.particular.clone()) else {
        return (None, 0);
    };
    let tol = problem.tolerance;
    let inside = |f: &DVector<f64>| {
        (0..n).all(|i| f[i] >= problem.f_min[i] - tol && f[i] <= problem.f_max[i] + tol)
    };
    if inside(&f0) {
        return (Some(f0), 0);
    }
    let icf = improved_closed_form(problem);
    let steps = icf.fixed.len() as u32;
    let Some(fc) = icf.tensions else {
        return (None, steps);
    };
    // f(t) = f0 + t (fc − f0) is within limit i for t ≥ t_i; the answer is t* = max t_i.
    let mut t_star: f64 = 0.0;
    for i in 0..n {
        let d = fc[i] - f0[i];
        for (bound, violated) in [
            (problem.f_min[i], f0[i] < problem.f_min[i]),
            (problem.f_max[i], f0[i] > problem.f_max[i]),
        ] {
            if violated && d != 0.0 {
                t_star = t_star.max((bound - f0[i]) / d);
            }
        }
    }
    let t = t_star.clamp(0.0, 1.0);
    (Some(&f0 + (&fc - &f0) * t), steps)
}

impl TensionDistribution for ClosedForm {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        match self.variant {
            Variant::Cf => "f = f_m + W+(w - W f_m) (closed form, Pott 2009)".into(),
            Variant::Icf => {
                "closed form with violated cables fixed at their limits one at a time (improved closed form, Pott 2014)".into()
            }
            Variant::Puncture => {
                "the admissible point of the segment from W+ w to the icf answer nearest W+ w (puncture, Mueller 2015)".into()
            }
        }
    }

    fn guarantees(&self) -> Constraint {
        match self.variant {
            Variant::Cf => Constraint::None,
            Variant::Icf | Variant::Puncture => Constraint::Box,
        }
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if cables >= 7 {
            Ok(())
        } else {
            Err(format!(
                "the closed-form methods need a redundant robot (at least 7 cables), this one has {cables}"
            ))
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        let n = problem.cable_count();
        if problem.nullspace().is_none() {
            return Solution::failed(n, Status::RankDeficient, 0);
        }
        let (tensions, steps) = match self.variant {
            Variant::Cf => (closed_form(problem), 0),
            Variant::Icf => {
                let icf = improved_closed_form(problem);
                (icf.tensions, icf.fixed.len() as u32)
            }
            Variant::Puncture => puncture(problem),
        };
        match tensions {
            Some(f) => Solution::solved(f, steps),
            None => Solution::failed(n, Status::Infeasible, steps),
        }
    }

    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        // Only cf minimizes something: the 2-norm of f − f_m.
        (self.variant == Variant::Cf).then(|| (f - problem.f_mid()).norm())
    }
}
