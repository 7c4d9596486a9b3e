//! p-norm tension minimization: `min ‖D (f − c)‖_p s.t. W f = w` with optional limits.
//!
//! Covers all variants of Birglen & Gouttefarde (Tables 3–7): p ∈ [1, ∞], c = 0 ("absolute")
//! or c = f_mid ("relative", Gosselin & Grenier 2011), unconstrained, `f ≥ f_min`
//! ("sign-constrained") or `f_min ≤ f ≤ f_max`; D = diag(weights) is the identity unless
//! `weights` gives one positive weight per cable.
//!
//! Weights are a change of variables, so every path below serves them unchanged: with
//! `g = D f`, the problem is `min ‖g − D c‖_p s.t. (W D⁻¹) g = w, D f_min ≤ g ≤ D f_max`, an
//! unweighted problem of the same kind (D f_mid is its mid-range), whose answer maps back as
//! `f = D⁻¹ g`. The scaled pose's factorization is derived from the pose's own per solve
//! (`D N` orthonormalized, no new QR: on arrays for 8 cables, [`Planar::scaled`], else
//! [`Problem::scaled`]), which is the whole extra cost of weights, besides the sub-results the
//! scaled pose cannot share with unweighted variants. The conformance suite checks weighted variants against
//! Clarabel and a scan of λ, and a dedicated test checks the weighted stationarity
//! `Nᵀ D ∇‖·‖_p(D (f − c)) = 0` on the original W.
//!
//! `solver: auto` picks an exact path per variant: the pseudo-inverse (Eq. 10) for p = 2
//! unconstrained; Cadzow's algorithm for p = ∞ unconstrained (relative included: the shift
//! `x = f − c` turns it into a plain minimum-effort problem for `w − W c`); Newton in the
//! nullspace for 2 ≤ p < ∞ (with limits when the redundancy is 2); the exact simplex in the
//! nullspace for p = 1 and p = ∞ with limits; for p = 2 with limits and a redundancy other
//! than 2, the nearest point of the feasible polytope by a dual active-set method
//! (`solvers::nearest`); for 2 < p ≤ 20 with limits and a redundancy above 2, the log-barrier
//! method (`solvers::barrier`, to a relative suboptimality below 1e-12). For 7 cables
//! (redundancy 1) every variant has an exact
//! one-dimensional path on arrays instead (`solvers::segment`: the free minimizer along the
//! line of solutions clamped to the limits' interval). Anything else, and any rank-deficient
//! pose, falls back to the general Clarabel path, which `solver: general` forces.
//!
//! On a problem built `with_shared_results`, the redundancy-2 paths take the free minimizers and
//! feasible polygons that other variants of the same pose already computed (`crate::shared`).

use crate::method::{
    format_number, other_solver, resolve_params, solver_param, Choice, FamilyRole, FamilySpec,
    IdStyle, MethodFamily, MethodMeta, ParamError, ParamInfo, ParamKind, ParamMap, ParamValue,
};
use crate::shared::{PolygonKey, SharedKey, SharedResults};
use crate::solvers::nullspace::{self, Limits};
use crate::solvers::planar::{self, Planar, PlanarLimits, PlanarOutcome, Power};
use crate::solvers::segment::{self, Segment};
use crate::solvers::{barrier, cadzow, general};
use crate::{Constraint, Problem, Reference, Settings, Solution, Status, TensionDistribution};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// The largest ratio of the largest to the smallest weight `pnorm` accepts. With weights
/// normalized to a smallest of 1, the weighted tensions `D f` reach this ratio times the
/// largest limit; at 1e6 and limits of 1e3, rounding (≈ 1e9 · 2⁻⁵² ≈ 2e-7) stays below the
/// default admissibility tolerance of 1e-6, which larger ratios would not.
pub const MAX_WEIGHT_RATIO: f64 = 1e6;

/// The `pnorm` family.
pub struct PNormFamily;

/// Its declared description.
pub static SPEC: FamilySpec = FamilySpec {
    name: "pnorm",
    title: "p-norm",
    summary: "minimize ||f - c||_p subject to W f = w (c = 0 or f_mid), optionally f >= f_min or f_min <= f <= f_max",
    params: &[
        ParamInfo {
            name: "p",
            summary: "norm order, a number >= 1 or `inf`",
            kind: ParamKind::Number,
            default: None,
            id_style: IdStyle::NameValue,
            examples: &["2", "4", "inf"],
        },
        ParamInfo {
            name: "constraint",
            summary: "limits the answer must satisfy: none (paper: unconstrained), lower (f >= f_min, paper: sign-constrained), box (f_min <= f <= f_max)",
            kind: ParamKind::Word(&[
                Choice { value: "none", label: "unconstrained" },
                Choice { value: "lower", label: "f ≥ f_min" },
                Choice { value: "box", label: "f_min ≤ f ≤ f_max" },
            ]),
            default: Some("none"),
            id_style: IdStyle::Value,
            examples: &[],
        },
        ParamInfo {
            name: "reference",
            summary: "zero minimizes ||f||_p (absolute); mid minimizes ||f - f_mid||_p (relative)",
            kind: ParamKind::Word(&[
                Choice { value: "zero", label: "absolute" },
                Choice { value: "mid", label: "relative to f_mid" },
            ]),
            default: Some("zero"),
            id_style: IdStyle::Value,
            examples: &[],
        },
        ParamInfo {
            name: "weights",
            summary: "per-cable weights D > 0 of ||D (f - c)||_p, one per cable (a list); uniform is D = I",
            kind: ParamKind::Numbers,
            default: Some("uniform"),
            id_style: IdStyle::NameValueUnlessDefault,
            examples: &[],
        },
        solver_param("auto uses exact fast paths where they apply; general always uses Clarabel"),
    ],
    role: FamilyRole::Distribution,
    sweep: Some("p"),
    cost: None,
    outputs: &[],
};

impl MethodFamily for PNormFamily {
    fn spec(&self) -> &'static FamilySpec {
        &SPEC
    }

    fn build(&self, params: &ParamMap) -> Result<Box<dyn TensionDistribution>, ParamError> {
        let family = SPEC.name;
        let values = resolve_params(&SPEC, params)?;
        let p = match values.number("p") {
            Some(v) => v,
            None => {
                return Err(ParamError::BadValue {
                    family,
                    name: "p",
                    message: format!("`{}` is not a number >= 1 or `inf`", values.value("p")),
                })
            }
        };
        if !(p >= 1.0) {
            return Err(ParamError::BadValue {
                family,
                name: "p",
                message: format!("{p} is not a norm order: p must be >= 1 (or `inf`)"),
            });
        }
        let constraint = Constraint::parse(&values.word("constraint"))
            .expect("resolve_params checked the choices");
        let reference = Reference::parse(&values.word("reference"))
            .expect("resolve_params checked the choices");
        let general = values.word("solver") == "general";
        let method = PNorm::new(p, constraint, reference, general);
        Ok(Box::new(match values.value("weights") {
            ParamValue::Numbers(weights) => {
                if let Some(bad) = weights.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
                    return Err(ParamError::BadValue {
                        family,
                        name: "weights",
                        message: format!(
                            "weight {} is not a finite number > 0",
                            format_number(*bad)
                        ),
                    });
                }
                let (lo, hi) = weights
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(lo, hi), &w| {
                        (lo.min(w), hi.max(w))
                    });
                if hi / lo > MAX_WEIGHT_RATIO {
                    return Err(ParamError::BadValue {
                        family,
                        name: "weights",
                        message: format!(
                            "the largest weight is {} times the smallest; at most {} is resolved (beyond, the weighted tensions span more than a double resolves to the admissibility tolerance)",
                            format_number(hi / lo),
                            format_number(MAX_WEIGHT_RATIO)
                        ),
                    });
                }
                method.with_weights(weights.clone())
            }
            _ => method,
        }))
    }

    fn counterpart(&self, params: &ParamMap) -> Option<(&'static str, ParamMap)> {
        // The fast path against Clarabel (and back).
        other_solver(SPEC.name, params)
    }

    fn conformance_variants(&self) -> Vec<ParamMap> {
        let mut out = Vec::new();
        let ps: [ParamValue; 13] = [
            ParamValue::Number(1.0),
            ParamValue::Number(1.5),
            ParamValue::Number(2.0),
            ParamValue::Number(3.0),
            ParamValue::Number(4.0),
            ParamValue::Number(5.0),
            ParamValue::Number(6.0),
            ParamValue::Number(7.0),
            ParamValue::Number(8.0),
            ParamValue::Number(9.0),
            ParamValue::Number(10.0),
            ParamValue::Number(1000.0),
            ParamValue::Text("inf".into()),
        ];
        for p in &ps {
            for constraint in ["none", "lower", "box"] {
                for reference in ["zero", "mid"] {
                    for solver in ["auto", "general"] {
                        let mut m = ParamMap::new();
                        m.insert("p".into(), p.clone());
                        m.insert("constraint".into(), ParamValue::Text(constraint.into()));
                        m.insert("reference".into(), ParamValue::Text(reference.into()));
                        m.insert("solver".into(), ParamValue::Text(solver.into()));
                        // Weighted variants for the 8-cable robots of the suite, on the paths
                        // of p = 2, a Newton p and the ∞-norm.
                        if matches!(p.as_number(), Some(v) if v == 2.0 || v == 4.0 || v.is_infinite())
                        {
                            let mut weighted = m.clone();
                            weighted.insert(
                                "weights".into(),
                                ParamValue::Numbers(vec![1.0, 2.0, 0.5, 1.0, 3.0, 1.0, 1.5, 0.8]),
                            );
                            out.push(weighted);
                        }
                        out.push(m);
                    }
                }
            }
        }
        out
    }
}

/// One p-norm variant.
#[derive(Debug, Clone)]
pub struct PNorm {
    meta: MethodMeta,
    p: f64,
    constraint: Constraint,
    reference: Reference,
    general: bool,
    /// `|u|^(p−2)` for the redundancy-2 Newton paths, when 2 ≤ p < ∞.
    power: Option<Power>,
    /// The diagonal of D divided by its smallest entry, one weight per cable, which the
    /// solve uses; `None` for D = I (or equal weights).
    weights: Option<DVector<f64>>,
    /// The weights as written, for the objective's value and the robot's cable count;
    /// `None` without weights.
    written: Option<DVector<f64>>,
}

impl PNorm {
    /// A variant; `general` forces the Clarabel path.
    pub fn new(p: f64, constraint: Constraint, reference: Reference, general: bool) -> PNorm {
        let text = |t: &str| ParamValue::Text(t.into());
        let p_value = if p.is_infinite() {
            text("inf")
        } else {
            ParamValue::Number(p)
        };
        let meta = MethodMeta::new(
            &SPEC,
            vec![
                p_value,
                text(constraint.as_str()),
                text(reference.as_str()),
                text("uniform"),
                text(if general { "general" } else { "auto" }),
            ],
        );
        PNorm {
            meta,
            p,
            constraint,
            reference,
            general,
            power: (p >= 2.0 && p.is_finite()).then(|| Power::new(p)),
            weights: None,
            written: None,
        }
    }

    /// This variant minimizing `‖D (f − c)‖_p` with `D = diag(weights)` (each finite and > 0;
    /// the family's `build` checks it, and that their ratio is at most [`MAX_WEIGHT_RATIO`]).
    ///
    /// The minimizer does not change when D is scaled, so D is solved divided by its smallest
    /// weight: the scaled problem's tensions and tolerance stay those of the robot, whatever
    /// the scale of the weights the user wrote (1e-14 or 1e80 times uniform weights used to
    /// underflow or overflow the tolerance). Weights that are all equal are D = I, solved as
    /// the unweighted variant, bit for bit. The method's id and parameters keep the weights
    /// as written.
    pub(crate) fn with_weights(mut self, weights: Vec<f64>) -> PNorm {
        let mut values = self.meta.params();
        values.set("weights", ParamValue::Numbers(weights.clone()));
        self.meta = MethodMeta::new(&SPEC, values.into_values());
        let smallest = weights.iter().fold(f64::INFINITY, |a, &w| a.min(w));
        let written = DVector::from_vec(weights);
        self.weights = if written.iter().all(|&w| w == smallest) {
            None
        } else {
            Some(written.map(|w| w / smallest))
        };
        self.written = Some(written);
        self
    }

    /// Solves the weighted problem through its unweighted form in `g = D f` (see the module).
    /// Kept out of line, so that the unweighted path (the paper's) inlines as before.
    #[inline(never)]
    fn solve_weighted(
        &self,
        problem: &Problem,
        d: &DVector<f64>,
        previous: Option<&DVector<f64>>,
    ) -> Solution {
        let n = problem.cable_count();
        if d.len() != n {
            return Solution::failed(n, Status::Unsupported, 0);
        }
        if let (Some(pl), false) = (problem.planar(), self.general) {
            // 8 cables: the scaled pose on arrays. Its sub-results are not the unweighted
            // variants', so nothing is shared (a disabled store computes every lookup).
            let mut scales = [0.0; planar::CABLES];
            scales.copy_from_slice(d.as_slice());
            let scaled = pl.scaled(&scales);
            let warm = previous.map(|f| {
                let g: [f64; planar::CABLES] = std::array::from_fn(|i| f[i] * scales[i]);
                nullspace_coordinates(&scaled, &g)
            });
            let disabled = SharedResults::default();
            if let Some(mut solution) =
                self.solve_planar(&scaled, &disabled, problem.settings(), warm)
            {
                // As in `solve_warm`: a numerical failure goes on to the general path below.
                if !matches!(
                    solution.status,
                    Status::NumericalError | Status::MaxIterations
                ) {
                    solution.tensions = solution.tensions.component_div(d);
                    return solution;
                }
            }
        }
        let Some(scaled) = problem.scaled(d.as_slice()) else {
            return Solution::failed(n, Status::NumericalError, 0);
        };
        let previous = previous.map(|f| f.component_mul(d));
        let mut solution = self.solve_warm(&scaled, previous.as_ref());
        solution.tensions = solution.tensions.component_div(d);
        solution
    }

    /// The redundancy-2 fast paths on fixed-size arrays; `None` where none applies (p < 2
    /// except p = 1 is left to the n-cable paths). Inlined into both callers: called from two
    /// places it was no longer inlined into the unweighted path, which cost that path 5 % of
    /// its instructions (the performance gate's `projection-p2`).
    #[inline(always)]
    fn solve_planar(
        &self,
        pl: &Planar,
        shared: &SharedResults,
        settings: &Settings,
        warm: Option<[f64; 2]>,
    ) -> Option<Solution> {
        let a = pl.offset(match self.reference {
            Reference::Zero => None,
            Reference::Mid => Some(&pl.f_mid),
        });
        // `None` without limits: the unconstrained variants clear no 16-row table, and the
        // table is borrowed, never moved.
        let table;
        let limits = match self.constraint {
            Constraint::None => None,
            Constraint::Lower | Constraint::Box => {
                table = pl.limits(self.constraint == Constraint::Box, 0.0);
                Some(&table).filter(|l| !l.is_empty())
            }
        };
        let p = self.p;
        let reference = self.reference;
        // The unconstrained ∞-norm minimizer: the p = ∞ answer and the start for large p.
        let free_inf = || {
            shared.get_or_compute(SharedKey::FreeInf { reference }, || {
                (
                    planar::inf_norm(&a, &pl.basis, &PlanarLimits::default(), settings),
                    0,
                )
            })
        };
        let (outcome, reused_ns) = if p == 2.0 && limits.is_none() {
            let lambda = pl.least_squares(&a);
            (PlanarOutcome::solved(lambda, 0), 0)
        } else if p.is_infinite() {
            match limits {
                None => free_inf(),
                Some(limits) if self.constraint == Constraint::Box => {
                    (planar::inf_norm_box(pl, &a, limits, settings), 0)
                }
                Some(limits) => (planar::inf_norm(&a, &pl.basis, limits, settings), 0),
            }
        } else if let Some(power) = &self.power {
            let key = SharedKey::FreePNorm {
                p_bits: p.to_bits(),
                reference,
            };
            let cold = || {
                shared.get_or_compute(key, || {
                    let (start, reused_ns) = if p > settings.newton_large_p {
                        let (inf, reused_ns) = free_inf();
                        if inf.status != Status::Solved {
                            // No start: a numerical failure, which hands the pose to Clarabel.
                            let failed = PlanarOutcome::failed(Status::NumericalError, 0);
                            return (failed, reused_ns);
                        }
                        (inf.lambda, reused_ns)
                    } else {
                        // The 2-norm minimizer, as the paper's initial estimate.
                        (pl.least_squares(&a), 0)
                    };
                    (
                        planar::pnorm_free(&a, &pl.basis, power, start, settings),
                        reused_ns,
                    )
                })
            };
            // A warm start replaces the start, not the answer: Newton converges to the same
            // unique minimizer (and its own result is not shared with other methods).
            let (free, reused_ns) = match warm {
                Some(start) => match planar::pnorm_free(&a, &pl.basis, power, start, settings) {
                    outcome if outcome.status == Status::Solved => (outcome, 0),
                    _ => cold(),
                },
                None => cold(),
            };
            if let Some(limits) = limits {
                let mut polygon_ns = 0;
                let key = PolygonKey {
                    constraint: self.constraint,
                    reference,
                };
                let outcome = planar::pnorm_polygon(&a, &pl.basis, power, limits, free, || {
                    let (polygon, reused_ns) = shared
                        .polygon(key, || planar::polygon(limits, &a, planar::EDGE_SEARCH_BOX));
                    polygon_ns = reused_ns;
                    polygon
                });
                (outcome, reused_ns + polygon_ns)
            } else {
                (free, reused_ns)
            }
        } else {
            return None;
        };
        let mut solution = if outcome.status == Status::Solved {
            Solution::solved_from(&pl.tensions(outcome.lambda), outcome.iterations)
        } else {
            Solution::failed(planar::CABLES, outcome.status, outcome.iterations)
        };
        solution.reused_ns = reused_ns;
        Some(solution)
    }

    /// The redundancy-1 paths (7 cables): the free minimizer along the line of solutions in
    /// closed form (p = 1, 2, ∞) or by safeguarded Newton, clamped to the limits' interval.
    /// Out of line: inlined, it enlarged the 8-cable path's frame.
    #[inline(never)]
    fn solve_segment(&self, seg: &Segment) -> Solution {
        let a = seg.offset(self.reference == Reference::Mid);
        let d = &seg.direction;
        let p = self.p;
        let (free, iterations) = if p == 2.0 {
            (segment::least_squares(&a, d), 0)
        } else if p.is_infinite() {
            (segment::inf_norm_free(&a, d), 0)
        } else if p == 1.0 {
            (segment::one_norm_free(&a, d), 0)
        } else {
            segment::pnorm_free(&a, d, p)
        };
        let interval = match self.constraint {
            Constraint::None => Some((f64::NEG_INFINITY, f64::INFINITY)),
            Constraint::Lower => seg.interval(false, 0.0),
            Constraint::Box => seg.interval(true, 0.0),
        };
        match interval {
            None => Solution::failed(segment::CABLES, Status::Infeasible, iterations),
            Some((lo, hi)) => {
                // The minimizer of a convex function of λ on [lo, hi].
                let lambda = free.max(lo).min(hi);
                Solution::solved_from(&seg.tensions(lambda), iterations)
            }
        }
    }

    fn limits(&self, problem: &Problem, ns: &crate::Nullspace) -> Limits {
        let mut limits = Limits::default();
        if self.constraint != Constraint::None {
            limits.push_lower(&ns.particular, &ns.basis, &problem.f_min, 0.0);
        }
        if self.constraint == Constraint::Box {
            limits.push_upper(&ns.particular, &ns.basis, &problem.f_max, 0.0);
        }
        limits
    }

    fn solve_fast(
        &self,
        problem: &Problem,
        ns: &crate::Nullspace,
        c: &DVector<f64>,
        warm: Option<&DVector<f64>>,
    ) -> Option<Solution> {
        let p = self.p;
        let n = problem.cable_count();
        if self.constraint == Constraint::None && p == 2.0 {
            return Some(pseudo_inverse(problem, c));
        }
        if self.constraint == Constraint::None && p.is_infinite() {
            let b = DVector::from_column_slice((problem.wrench - &problem.w * c).as_slice());
            let a = DMatrix::from_column_slice(6, n, problem.w.as_slice());
            let zero = problem.settings().cadzow_zero_tolerance;
            return Some(match cadzow::minimum_effort(&a, &b, zero) {
                cadzow::CadzowOutcome::Optimal { x, steps } => Solution::solved(c + x, steps),
                cadzow::CadzowOutcome::StepLimit => Solution::failed(n, Status::MaxIterations, 0),
                cadzow::CadzowOutcome::RankDeficient => {
                    Solution::failed(n, Status::RankDeficient, 0)
                }
            });
        }
        let a = &ns.particular - c;
        let limits = self.limits(problem, ns);
        let settings = problem.settings();
        let outcome = if p.is_infinite() {
            nullspace::inf_norm(&a, &ns.basis, &limits, settings)
        } else if p == 1.0 {
            nullspace::one_norm(&a, &ns.basis, &limits, settings)
        } else if p >= 2.0 && limits.is_empty() {
            let start = if let Some(start) = warm {
                start.clone()
            } else if p > settings.newton_large_p {
                let inf = nullspace::inf_norm(&a, &ns.basis, &Limits::default(), settings);
                if inf.status != Status::Solved {
                    return None;
                }
                inf.lambda
            } else {
                // The 2-norm minimizer, as the paper's initial estimate.
                -ns.basis.tr_mul(&a)
            };
            nullspace::pnorm_unconstrained(&a, &ns.basis, p, &start, settings)
        } else if p == 2.0 {
            // The nearest point of the feasible polytope, any r.
            nullspace::two_norm(&a, &ns.basis, &limits, settings)
        } else {
            // Limits with 2 < p < ∞: the planar edge search (r = 2) and the segment (r = 1) were
            // tried before this; other r take the barrier method, and what it does not decide
            // (large p, a polytope without interior) goes to Clarabel.
            barrier::pnorm_limited(&a, &ns.basis, p, &limits, settings)?
        };
        Some(if outcome.status.has_tensions() {
            Solution {
                status: outcome.status,
                ..Solution::solved(ns.tensions(&outcome.lambda), outcome.iterations)
            }
        } else {
            Solution::failed(n, outcome.status, outcome.iterations)
        })
    }
}

/// The nullspace coordinates `λ = Nᵀ (f − f_p)` of tensions `f` (their projection onto the
/// pose's solutions of `W f = w`): where a warm start enters the redundancy-2 paths.
fn nullspace_coordinates(pl: &Planar, f: &[f64]) -> [f64; 2] {
    let mut lambda = [0.0; 2];
    for i in 0..planar::CABLES {
        let d = f[i] - pl.particular[i];
        lambda[0] += pl.basis[i][0] * d;
        lambda[1] += pl.basis[i][1] * d;
    }
    lambda
}

/// Eq. (10) relative to c: `f = c + Wᵀ (W Wᵀ)⁻¹ (w − W c)`, via a Cholesky factorization of
/// the 6 × 6 Gram matrix (independent of the QR used by the nullspace paths).
pub fn pseudo_inverse(problem: &Problem, c: &DVector<f64>) -> Solution {
    let n = problem.cable_count();
    let gram: Matrix6<f64> = &problem.w * problem.w.transpose();
    let Some(chol) = gram.cholesky() else {
        return Solution::failed(n, Status::RankDeficient, 0);
    };
    let rhs: Vector6<f64> = problem.wrench - &problem.w * c;
    let mu = chol.solve(&rhs);
    let f = c + problem.w.tr_mul(&mu);
    Solution::solved(f, 0)
}

impl TensionDistribution for PNorm {
    fn meta(&self) -> &MethodMeta {
        &self.meta
    }

    fn describe(&self) -> String {
        let target = match (self.reference, self.written.is_some()) {
            (Reference::Zero, false) => "f",
            (Reference::Mid, false) => "f - f_mid",
            (Reference::Zero, true) => "D f",
            (Reference::Mid, true) => "D (f - f_mid)",
        };
        let limits = match self.constraint {
            Constraint::None => "",
            Constraint::Lower => ", f >= f_min",
            Constraint::Box => ", f_min <= f <= f_max",
        };
        format!(
            "minimize ||{target}||_{} subject to W f = w{limits} ({} solver)",
            format_number(self.p),
            if self.general {
                "general Clarabel"
            } else {
                "auto"
            }
        )
    }

    fn guarantees(&self) -> Constraint {
        self.constraint
    }

    fn supports(&self, cables: usize) -> Result<(), String> {
        if let Some(d) = &self.written {
            if d.len() != cables {
                return Err(format!(
                    "`weights` has {} entries, one per cable is needed and this robot has {cables}",
                    d.len()
                ));
            }
        }
        if cables < 6 {
            Err(format!(
                "{cables} cables cannot balance a 6-D wrench: at least 6 are needed"
            ))
        } else {
            Ok(())
        }
    }

    fn solve(&self, problem: &Problem) -> Solution {
        match &self.weights {
            None => self.solve_warm(problem, None),
            Some(d) => self.solve_weighted(problem, d, None),
        }
    }

    fn warm_starts(&self) -> bool {
        // Newton's paths from the 2-norm start (2 < p ≤ the large-p threshold); above it Newton
        // starts at the ∞-norm answer, since from elsewhere its stopping rule on a nearly flat
        // objective can stop far from the minimizer. The rest are closed forms or pivots.
        !self.general && self.p > 2.0 && self.p <= Settings::default().newton_large_p
    }

    fn solve_from(&self, problem: &Problem, previous: &DVector<f64>) -> Solution {
        let usable =
            previous.len() == problem.cable_count() && previous.iter().all(|v| v.is_finite());
        if !self.warm_starts() || self.p > problem.settings().newton_large_p || !usable {
            return self.solve(problem);
        }
        match &self.weights {
            None => self.solve_warm(problem, Some(previous)),
            Some(d) => self.solve_weighted(problem, d, Some(previous)),
        }
    }

    fn objective(&self, problem: &Problem, f: &DVector<f64>) -> Option<f64> {
        let deviation = f - self.reference.vector(problem);
        Some(nullspace::pnorm(
            &match &self.written {
                Some(d) => deviation.component_mul(d),
                None => deviation,
            },
            self.p,
        ))
    }
}

impl PNorm {
    /// [`TensionDistribution::solve`], Newton started at the nullspace coordinates of
    /// `previous` (its projection onto this pose's `W f = w`) when given.
    fn solve_warm(&self, problem: &Problem, previous: Option<&DVector<f64>>) -> Solution {
        if !self.general {
            // The array paths where they apply (8 cables), else the n-cable paths: the same
            // algorithms, so when the first fails the second is not tried.
            let planar = problem.planar();
            let warm_planar =
                previous.and_then(|f| planar.map(|pl| nullspace_coordinates(pl, f.as_slice())));
            let fast = match planar.and_then(|pl| {
                self.solve_planar(pl, problem.shared(), problem.settings(), warm_planar)
            }) {
                Some(solution) => Some(solution),
                None if problem.segment().is_some() => {
                    problem.segment().map(|s| self.solve_segment(s))
                }
                None => problem.nullspace().and_then(|ns| {
                    let warm = previous.map(|f| ns.basis.tr_mul(&(f - &ns.particular)));
                    self.solve_fast(problem, ns, &self.reference.vector(problem), warm.as_ref())
                }),
            };
            // A fast path that fails numerically (rare degenerate pivots) hands the pose to the
            // general solver rather than reporting a failure.
            if let Some(solution) = fast {
                if !matches!(
                    solution.status,
                    Status::NumericalError | Status::MaxIterations
                ) {
                    return solution;
                }
            }
        }
        general::pnorm(
            problem,
            self.p,
            self.constraint,
            &self.reference.vector(problem),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workloads::{paper_poses, paper_problems};

    /// Where both exist, the redundancy-2 array paths and the n-cable paths run the same
    /// algorithms on different storage (arrays and 2 × 2 closed-form Newton systems, against
    /// heap matrices, a Cholesky and a separately built simplex tableau): on the paper robot,
    /// edges of the workspace included, they must agree on the status and, when solved, on the
    /// tensions to 1e-7 kg and on the objective to 1e-9 relative. With limits and a finite
    /// p ≥ 2 only the array path (the polygon edge search) exists; the conformance suite holds
    /// it to Clarabel.
    #[test]
    fn planar_paths_agree_with_the_n_cable_paths() {
        let problems = paper_problems(&paper_poses(7, 5, 6));
        let mut compared = 0;
        for p in [2.0, 2.5, 3.0, 4.0, 7.0, 10.0, 30.0, 1000.0, f64::INFINITY] {
            for constraint in Constraint::ALL {
                for reference in Reference::ALL {
                    let method = PNorm::new(p, constraint, reference, false);
                    for problem in &problems {
                        let (Some(pl), Some(ns)) = (problem.planar(), problem.nullspace()) else {
                            continue;
                        };
                        let c = reference.vector(problem);
                        let fast = method
                            .solve_planar(pl, problem.shared(), problem.settings(), None)
                            .expect("p >= 2 has one");
                        let Some(generic) = method.solve_fast(problem, ns, &c, None) else {
                            assert!(
                                constraint != Constraint::None && p.is_finite(),
                                "{}: the n-cable path declined",
                                method.id()
                            );
                            continue;
                        };
                        assert_eq!(fast.status, generic.status, "{}", method.id());
                        if fast.status == Status::Solved {
                            let gap = (&fast.tensions - &generic.tensions).amax();
                            assert!(gap < 1e-7, "{}: tensions differ by {gap}", method.id());
                            let (of, og) = (
                                method.objective(problem, &fast.tensions).unwrap(),
                                method.objective(problem, &generic.tensions).unwrap(),
                            );
                            assert!(
                                (of - og).abs() <= 1e-9 * og.max(1.0),
                                "{}: objective {of} vs {og}",
                                method.id()
                            );
                            compared += 1;
                        }
                    }
                }
            }
        }
        assert!(compared > 2000, "only {compared} solved comparisons");
    }
}
