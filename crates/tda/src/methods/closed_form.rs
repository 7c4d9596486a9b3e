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
//! pose's shared factorization (`f = f_p + N λ`). Once cables are fixed, it is computed from a
//! QR factorization of the transposed reduced matrix `Aᵀ = Q R` (`A⁺ = Q R⁻ᵀ`), with the same
//! relative rank threshold on R as the pose's factorization.

use crate::method::{
    resolve_params, Choice, FamilyRole, FamilySpec, IdStyle, MethodFamily, MethodMeta, ParamError,
    ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::problem::has_full_rank;
use crate::{Constraint, Problem, Solution, Status, TensionDistribution};
use nalgebra::{DMatrix, DVector};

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
    }],
    role: FamilyRole::Distribution,
    sweep: None,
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
        let variant = match values[0].to_string().as_str() {
            "cf" => Variant::Cf,
            "icf" => Variant::Icf,
            _ => Variant::Puncture,
        };
        Ok(Box::new(ClosedForm {
            meta: MethodMeta::new(&SPEC, values),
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

/// `c + A⁺ (b − A c)` for the columns `free` of W (A = W[:, free]), or `None` when they do
/// not span the wrench space.
fn closed_form_on(
    problem: &Problem,
    free: &[usize],
    b: &DVector<f64>,
    c: &DVector<f64>,
) -> Option<DVector<f64>> {
    let k = free.len();
    if k < 6 {
        return None;
    }
    let at = DMatrix::from_fn(k, 6, |i, r| problem.w[(r, free[i])]);
    let qr = at.qr();
    let r = qr.r();
    // The same rank test as the pose's own factorization.
    if !has_full_rank(|d| r[(d, d)], problem.settings().rank_tolerance) {
        return None;
    }
    // b − A c, then Rᵀ z = (b − A c) and x = c + Q z.
    let mut rhs = b.clone();
    for (i, &j) in free.iter().enumerate() {
        for row in 0..6 {
            rhs[row] -= problem.w[(row, j)] * c[i];
        }
    }
    let z = r.transpose().solve_lower_triangular(&rhs)?;
    Some(c + qr.q() * z)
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
pub fn improved_closed_form(problem: &Problem) -> IcfOutcome {
    let n = problem.cable_count();
    let tol = problem.tolerance;
    let f_mid = problem.f_mid();
    let mut f = DVector::from_element(n, f64::NAN);
    let mut free: Vec<usize> = (0..n).collect();
    let mut b = DVector::from_column_slice(problem.wrench.as_slice());
    let mut fixed = Vec::new();
    loop {
        let c = DVector::from_iterator(free.len(), free.iter().map(|&j| f_mid[j]));
        let x = if fixed.is_empty() {
            closed_form_all(problem, &c)
        } else {
            closed_form_on(problem, &free, &b, &c)
        };
        let Some(x) = x else {
            return IcfOutcome {
                tensions: None,
                fixed,
            };
        };
        // The most violating free cable, if any violation exceeds the tolerance. Violations
        // equal to rounding (symmetric robots and poses tie exactly in exact arithmetic) go to
        // the lowest cable index, so the choice does not depend on rounding noise.
        let violation = |i: usize| {
            let j = free[i];
            let (below, above) = (problem.f_min[j] - x[i], x[i] - problem.f_max[j]);
            if above > below {
                (above, true)
            } else {
                (below, false)
            }
        };
        let largest = (0..free.len())
            .map(|i| violation(i).0)
            .fold(f64::NEG_INFINITY, f64::max);
        let worst = (largest > tol)
            .then(|| {
                let tie = problem.settings().tie_tolerance;
                let cutoff = largest - tie * largest.abs().max(1.0);
                (0..free.len()).find(|&i| violation(i).0 >= cutoff)
            })
            .flatten()
            .map(|i| (i, violation(i).1, violation(i).0));
        let Some((i, upper, _)) = worst else {
            for (i, &j) in free.iter().enumerate() {
                f[j] = x[i];
            }
            return IcfOutcome {
                tensions: Some(f),
                fixed,
            };
        };
        let j = free.remove(i);
        let limit = if upper {
            problem.f_max[j]
        } else {
            problem.f_min[j]
        };
        f[j] = limit;
        for row in 0..6 {
            b[row] -= problem.w[(row, j)] * limit;
        }
        fixed.push((j, upper));
    }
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
