//! The conformance suite: every variant of every registered family, on seeded poses of the
//! paper robot and of random robots with 7, 8, 10 and 12 cables, is held to the same checks:
//! equilibrium, declared limits, determinism, agreement of its objective value with an
//! independent computation, and no panic on degenerate input.

use crate::common;

use cablebench_model::{Pose, Vector3};
use cablebench_tda::{
    is_admissible, residual, Constraint, Problem, Solution, Status, TensionDistribution, REGISTRY,
};
use common::{problem, suite};
use nalgebra::{DVector, Matrix6xX, Vector6};

/// Equilibrium residual and limit violations accepted on a solved answer (kg).
const FEASIBILITY_TOL: f64 = 1e-6;
/// Objective values of two algorithms must agree to this relative accuracy. Clarabel stops at a
/// relative duality gap of 1e-8; the scan below at ~1e-9 relative.
const OBJECTIVE_RTOL: f64 = 1e-6;

/// Every variant of every tension-distribution family (workspace analyses have their own
/// checks, in `tests/wrench_feasible.rs`).
fn all_variants() -> Vec<Box<dyn TensionDistribution>> {
    REGISTRY
        .iter()
        .filter(|fam| fam.spec().role == cablebench_tda::FamilyRole::Distribution)
        .flat_map(|fam| {
            fam.conformance_variants()
                .into_iter()
                .map(move |p| fam.build(&p).unwrap())
        })
        .collect()
}

fn check_declared_limits(method: &dyn TensionDistribution, problem: &Problem, s: &Solution) {
    let f = &s.tensions;
    assert!(
        residual(problem, f) <= FEASIBILITY_TOL,
        "{}: residual {}",
        method.id(),
        residual(problem, f)
    );
    let constraint = method.guarantees();
    for i in 0..f.len() {
        if constraint != Constraint::None {
            assert!(
                f[i] >= problem.f_min[i] - FEASIBILITY_TOL,
                "{}: f[{i}] = {} < f_min",
                method.id(),
                f[i]
            );
        }
        if constraint == Constraint::Box {
            assert!(
                f[i] <= problem.f_max[i] + FEASIBILITY_TOL,
                "{}: f[{i}] = {} > f_max",
                method.id(),
                f[i]
            );
        }
    }
}

/// The variant the family names as computing the same answer by another algorithm.
fn counterpart(method: &dyn TensionDistribution) -> Option<Box<dyn TensionDistribution>> {
    let meta = method.meta();
    let family = cablebench_tda::family(meta.family.name).ok()?;
    let (other_family, params) = family.counterpart(&meta.param_map())?;
    Some(cablebench_tda::build_method(other_family, &params).expect("counterparts build"))
}

/// A zooming grid scan of λ ∈ R² (redundancy 2): an algorithm sharing nothing with the
/// solvers. Returns the smallest objective over admissible λ.
fn scan_nullspace(
    method: &dyn TensionDistribution,
    problem: &Problem,
    start: &DVector<f64>,
) -> Option<f64> {
    let ns = problem.nullspace()?;
    method.objective(problem, &ns.particular)?;
    let constraint = method.guarantees();
    let value = |l: &[f64; 2]| -> f64 {
        let f = ns.tensions(&DVector::from_column_slice(l));
        let ok = (0..f.len()).all(|i| {
            (constraint == Constraint::None || f[i] >= problem.f_min[i])
                && (constraint != Constraint::Box || f[i] <= problem.f_max[i])
        });
        if ok {
            method.objective(problem, &f).unwrap()
        } else {
            f64::INFINITY
        }
    };
    let mut centre = [start[0], start[1]];
    let mut best = value(&centre);
    let mut width = 400.0;
    for _ in 0..45 {
        let k = 20;
        let mut improved = centre;
        for a in -k..=k {
            for b in -k..=k {
                let l = [
                    centre[0] + width * a as f64 / k as f64,
                    centre[1] + width * b as f64 / k as f64,
                ];
                let v = value(&l);
                if v < best {
                    best = v;
                    improved = l;
                }
            }
        }
        centre = improved;
        width *= 0.5;
    }
    best.is_finite().then_some(best)
}

#[test]
fn every_registered_variant_passes_the_common_checks() {
    let variants = all_variants();
    assert!(
        variants.len() >= 160,
        "all pnorm variants, the barycenter and the closed forms are registered"
    );
    let mut checked = 0usize;
    for (robot, problems) in suite(12) {
        for method in &variants {
            if method.supports(robot.cable_count()).is_err() {
                continue;
            }
            let other = counterpart(method.as_ref());
            for (k, problem) in problems.iter().enumerate() {
                let s = method.solve(problem);
                // Determinism: bit-identical on a second call.
                let again = method.solve(problem);
                assert_eq!(s.status, again.status);
                assert!(s
                    .tensions
                    .iter()
                    .zip(again.tensions.iter())
                    .all(|(a, b)| a.to_bits() == b.to_bits()));
                assert_eq!(s.tensions.len(), robot.cable_count());
                if !matches!(
                    s.status,
                    Status::Solved | Status::AlmostSolved | Status::Infeasible | Status::NoInterior
                ) {
                    panic!(
                        "{} on {} pose {k}: unexpected status {:?}",
                        method.id(),
                        robot.name(),
                        s.status
                    );
                }
                if s.status.has_tensions() {
                    check_declared_limits(method.as_ref(), problem, &s);
                }
                // Independent computation 1: the other solver path.
                if let Some(other) = &other {
                    let o = other.solve(problem);
                    assert_eq!(
                        s.status.has_tensions(),
                        o.status.has_tensions(),
                        "{} vs {} on {} pose {k}: {:?} vs {:?}",
                        method.id(),
                        other.id(),
                        robot.name(),
                        s.status,
                        o.status
                    );
                    if s.status.has_tensions() {
                        // A method without an objective of its own (a plugin) must reach its
                        // counterpart's optimum.
                        let objective = |f: &DVector<f64>| {
                            method
                                .objective(problem, f)
                                .or_else(|| other.objective(problem, f))
                                .expect("a method with a counterpart, or it, minimizes something")
                        };
                        let (a, b) = (objective(&s.tensions), objective(&o.tensions));
                        assert!(
                            (a - b).abs() <= OBJECTIVE_RTOL * (1.0 + b.abs()),
                            "{} = {a} but {} = {b} on {} pose {k}",
                            method.id(),
                            other.id(),
                            robot.name()
                        );
                    }
                }
                // Independent computation 2: a dense scan of λ for redundancy 2 (a few poses).
                if robot.cable_count() == 8 && k < 3 && s.status.has_tensions() {
                    let ns = problem.nullspace().unwrap();
                    let start = ns.basis.tr_mul(&(&s.tensions - &ns.particular));
                    if let (Some(scan), Some(mine)) = (
                        scan_nullspace(method.as_ref(), problem, &start),
                        method.objective(problem, &s.tensions),
                    ) {
                        assert!(
                            mine <= scan + OBJECTIVE_RTOL * (1.0 + scan.abs()),
                            "{}: {mine} is worse than the scan's {scan} on {} pose {k}",
                            method.id(),
                            robot.name()
                        );
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 5000, "checked {checked} solves");
}

/// The suite's problems with limits and wrench scaled by `factor` (a robot modelled in
/// newtons instead of kilograms-force), the lower limits raised by `pretension` of the range
/// (the CableRobot Simulator's 1,000 of 14,000 N), the tolerance unchanged.
fn scaled(problem: &Problem, factor: f64, pretension: f64) -> Problem {
    let f_min: Vec<f64> = problem
        .f_min
        .iter()
        .zip(problem.f_max.iter())
        .map(|(lo, hi)| factor * (lo + pretension * (hi - lo)))
        .collect();
    let f_max: Vec<f64> = problem.f_max.iter().map(|v| factor * v).collect();
    Problem::new(
        problem.w.clone(),
        problem.wrench * factor,
        &f_min,
        &f_max,
        problem.tolerance,
    )
    .unwrap()
}

#[test]
fn every_registered_variant_keeps_its_claims_at_the_force_scales_of_newtons() {
    // Published robots come in newtons (limits of 5,000 and 14,000 N, f_mid 2,500 and 7,500)
    // with the run's absolute tolerance of 1e-6: a method whose own stopping rule is relative
    // to the limits, or whose answer drifts with the size of f_mid, claims `solved` on
    // tensions the assessment finds off W f = w or outside its limits by more than that, and
    // the row becomes `almost-solved` (two such defects were found this way on SEGESTA and the
    // CableRobot Simulator). Here every solved answer of every variant, at 25 and 70 times the
    // suite's scale (and at 70 with the Simulator's pretension), must keep its claim as the
    // run judges it.
    let variants = all_variants();
    let mut solved = 0usize;
    for (robot, problems) in suite(4) {
        for (factor, pretension) in [(25.0, 0.0), (70.0, 0.0), (70.0, 1.0 / 14.0)] {
            let problems: Vec<Problem> = problems
                .iter()
                .map(|p| scaled(p, factor, pretension))
                .collect();
            for method in &variants {
                if method.supports(robot.cable_count()).is_err() {
                    continue;
                }
                for (k, problem) in problems.iter().enumerate() {
                    let mut s = method.solve(problem);
                    if s.status != Status::Solved {
                        continue;
                    }
                    cablebench_tda::judge(method.as_ref(), problem, &mut s);
                    assert_eq!(
                        s.status,
                        Status::Solved,
                        "{} on {} pose {k} at {factor}x: residual {}",
                        method.id(),
                        robot.name(),
                        residual(problem, &s.tensions)
                    );
                    solved += 1;
                }
            }
        }
    }
    assert!(solved > 2000, "{solved} solved");
}

#[test]
fn unconstrained_pnorm_solutions_satisfy_kkt() {
    // Stationarity in the nullspace: Nᵀ ∇‖y‖_p = 0, with ∇ = sign(y)(|y|/‖y‖_p)^(p−1), a
    // scale-free residual (each component of the gradient has magnitude ≤ 1).
    for (robot, problems) in suite(10) {
        for p in [3.0, 4.0, 7.0, 10.0, 1000.0] {
            for reference in ["zero", "mid"] {
                let mut params = cablebench_tda::ParamMap::new();
                params.insert("p".into(), cablebench_tda::ParamValue::Number(p));
                params.insert(
                    "reference".into(),
                    cablebench_tda::ParamValue::Text(reference.into()),
                );
                let m = cablebench_tda::build_method("pnorm", &params).unwrap();
                for problem in &problems {
                    let s = m.solve(problem);
                    assert_eq!(s.status, Status::Solved);
                    let ns = problem.nullspace().unwrap();
                    let c = if reference == "mid" {
                        problem.f_mid()
                    } else {
                        DVector::zeros(robot.cable_count())
                    };
                    let y = &s.tensions - c;
                    let norm = cablebench_tda::solvers::nullspace::pnorm(&y, p);
                    let g = y.map(|v| v.signum() * (v.abs() / norm).powf(p - 1.0));
                    let kkt = ns.basis.tr_mul(&g).amax();
                    assert!(
                        kkt < 1e-7,
                        "{} on {}: KKT residual {kkt}",
                        m.id(),
                        robot.name()
                    );
                }
            }
        }
    }
}

fn method(p: &str, constraint: &str, reference: &str) -> Box<dyn TensionDistribution> {
    let mut params = cablebench_tda::ParamMap::new();
    let value = match p.parse::<f64>() {
        Ok(v) => cablebench_tda::ParamValue::Number(v),
        Err(_) => cablebench_tda::ParamValue::Text(p.into()),
    };
    params.insert("p".into(), value);
    params.insert(
        "constraint".into(),
        cablebench_tda::ParamValue::Text(constraint.into()),
    );
    params.insert(
        "reference".into(),
        cablebench_tda::ParamValue::Text(reference.into()),
    );
    cablebench_tda::build_method("pnorm", &params).unwrap()
}

#[test]
fn sign_constrained_equals_unconstrained_where_that_is_already_feasible() {
    for (_, problems) in suite(40) {
        for p in ["2", "3", "6", "1000", "inf"] {
            for reference in ["zero", "mid"] {
                let (free, lower) = (method(p, "none", reference), method(p, "lower", reference));
                for problem in &problems {
                    let a = free.solve(problem);
                    if a.tensions
                        .iter()
                        .zip(problem.f_min.iter())
                        .all(|(f, lo)| f >= lo)
                    {
                        let b = lower.solve(problem);
                        let (va, vb) = (
                            free.objective(problem, &a.tensions).unwrap(),
                            free.objective(problem, &b.tensions).unwrap(),
                        );
                        assert!(
                            (va - vb).abs() <= 1e-9 * (1.0 + va),
                            "{}: {va} vs {vb}",
                            lower.id()
                        );
                        if p != "inf" {
                            // Strictly convex objectives: the minimizer itself is the same.
                            // 1e-4 kg: where the redundancy is not 2 the constrained variant runs on
                            // Clarabel, whose stopping rule (relative gap 1e-8 on scaled data) leaves
                            // tensions accurate to about 1e-6 of their 200 kg scale.
                            let gap = (&a.tensions - &b.tensions).amax();
                            assert!(
                                gap < 1e-4,
                                "{}: {gap}\n{}\n{}",
                                lower.id(),
                                a.tensions,
                                b.tensions
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn relative_infinity_norm_is_admissible_exactly_inside_the_static_workspace() {
    // Paper robot: equal half-ranges, so min ‖f − f_mid‖_∞ ≤ 100 (+ tol) iff some f is within
    // the limits. Checked on a coarse grid of the paper's box, every pose, both paths.
    let robot = cablebench_model::presets::scaled_cogiro();
    let m = method("inf", "none", "mid");
    let mut inside = 0;
    let mut total = 0;
    for ix in 0..25 {
        for iy in 0..10 {
            for iz in 0..7 {
                let pose = Pose::at(Vector3::new(
                    -4.6 + 0.38 * ix as f64,
                    -1.8 + 0.4 * iy as f64,
                    0.36 * iz as f64,
                ));
                let problem = problem(&robot, &pose);
                let ws = cablebench_tda::static_workspace(
                    &problem,
                    cablebench_tda::FeasibilityPath::Auto,
                );
                let ws_general = cablebench_tda::static_workspace(
                    &problem,
                    cablebench_tda::FeasibilityPath::General,
                );
                let admissible = is_admissible(&problem, &m.solve(&problem));
                assert_eq!(ws.feasible(), admissible, "pose {:?}", pose.position);
                assert_eq!(
                    ws.feasible(),
                    ws_general.feasible(),
                    "pose {:?}",
                    pose.position
                );
                inside += usize::from(admissible);
                total += 1;
            }
        }
    }
    assert!(
        inside > total / 4 && inside < total,
        "{inside} of {total}: both classes occur"
    );
}

#[test]
fn cadzow_and_the_linear_programs_give_the_same_optimal_value() {
    for (_, problems) in suite(30) {
        // The suite's limits, and 25 times them (0 to 5,000, as a robot modelled in newtons:
        // relative to f_mid = 2,500, Cadzow's dual walk left W f off w by up to 1e-4 N there
        // before its primal was corrected on the whole optimal structure).
        let scaled = problems.iter().map(|p| {
            let f_max: Vec<f64> = p.f_max.iter().map(|v| 25.0 * v).collect();
            Problem::new(
                p.w.clone(),
                p.wrench,
                p.f_min.as_slice(),
                &f_max,
                p.tolerance,
            )
            .unwrap()
        });
        let problems: Vec<Problem> = problems.iter().cloned().chain(scaled).collect();
        for reference in ["zero", "mid"] {
            let cadzow = method("inf", "none", reference);
            for problem in &problems {
                let a = cadzow.solve(problem);
                assert_eq!(a.status, Status::Solved);
                // Equilibrium to 1e-9 N on tensions up to 5,000 N (rounding is ~1e-12).
                let r = residual(problem, &a.tensions);
                assert!(r <= 1e-9, "Cadzow's residual {r}");
                let c = if reference == "mid" {
                    problem.f_mid()
                } else {
                    DVector::zeros(problem.cable_count())
                };
                // The nullspace simplex and Clarabel's LP.
                let ns = problem.nullspace().unwrap();
                let lp = cablebench_tda::solvers::nullspace::inf_norm(
                    &(&ns.particular - &c),
                    &ns.basis,
                    &Default::default(),
                    &Default::default(),
                );
                let lp_f = ns.tensions(&lp.lambda);
                let clarabel = cablebench_tda::solvers::general::pnorm(
                    problem,
                    f64::INFINITY,
                    Constraint::None,
                    &c,
                );
                let va = (&a.tensions - &c).amax();
                let vb = (&lp_f - &c).amax();
                let vc = (&clarabel.tensions - &c).amax();
                assert!(
                    (va - vb).abs() <= 1e-9 * (1.0 + va),
                    "Cadzow {va} vs simplex {vb}"
                );
                assert!(
                    (va - vc).abs() <= 1e-6 * (1.0 + va),
                    "Cadzow {va} vs Clarabel {vc}"
                );
            }
        }
    }
}

#[test]
fn degenerate_inputs_give_statuses_or_errors_never_panics() {
    // Rank-deficient W: every cable pulls straight up from the same point.
    let n = 8;
    let mut w = Matrix6xX::zeros(n);
    for j in 0..n {
        w[(2, j)] = 1.0;
    }
    let problem = Problem::new(
        w,
        Vector6::new(0.0, 0.0, 40.0, 0.0, 0.0, 0.0),
        &[0.0; 8],
        &[200.0; 8],
        1e-6,
    )
    .unwrap();
    assert!(problem.nullspace().is_none());
    for method in all_variants() {
        let s = method.solve(&problem);
        assert_eq!(s.tensions.len(), n);
        if s.status.has_tensions() {
            assert!(residual(&problem, &s.tensions) < 1e-5, "{}", method.id());
        }
    }
    let _ = cablebench_tda::static_workspace(&problem, cablebench_tda::FeasibilityPath::Auto);
    // NaN and bad shapes are refused when the problem is built.
    let mut w = Matrix6xX::from_element(n, 0.5);
    w[(0, 3)] = f64::NAN;
    assert!(Problem::new(w.clone(), Vector6::zeros(), &[0.0; 8], &[1.0; 8], 1e-6).is_err());
    w[(0, 3)] = 0.0;
    assert!(Problem::new(w.clone(), Vector6::zeros(), &[0.0; 7], &[1.0; 8], 1e-6).is_err());
    assert!(Problem::new(w, Vector6::zeros(), &[0.0; 8], &[1.0; 8], f64::NAN).is_err());
}

/// The suite is the same on every call (its seeds are fixed, so a failure reproduces), its
/// robots differ from one another (a broken generator would test one robot five times), and
/// every pose of it has W of rank 6 (a nullspace), so the checks above are not vacuous.
#[test]
fn the_suite_is_reproducible_varied_and_of_full_rank() {
    let (first, again) = (suite(3), suite(3));
    let bits = |p: &Problem| p.w.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    for ((_, a), (_, b)) in first.iter().zip(&again) {
        for (pa, pb) in a.iter().zip(b) {
            assert_eq!(bits(pa), bits(pb), "the suite changed between calls");
        }
    }
    let firsts: Vec<Vec<u64>> = first.iter().map(|(_, ps)| bits(&ps[0])).collect();
    for i in 0..firsts.len() {
        for j in 0..i {
            assert_ne!(firsts[i], firsts[j], "robots {i} and {j} are the same");
        }
    }
    for (robot, problems) in &first {
        for p in problems {
            assert!(
                p.nullspace().is_some(),
                "{} cables: W is rank-deficient",
                robot.cable_count()
            );
        }
    }
}

/// Methods of one pose share sub-results (`cablebench_tda::shared`). Sharing must change
/// nothing a run reports: every fast-path variant, solved after all the others on the same
/// problem (in listing order and in reverse), returns bit-identical tensions, the same status
/// and the same iteration count as when solved alone on a problem that shares nothing.
#[test]
fn sharing_sub_results_between_methods_changes_nothing() {
    let variants: Vec<_> = all_variants()
        .into_iter()
        .filter(|m| !matches!(m.meta().value("solver"), Some(cablebench_tda::ParamValue::Text(t)) if t == "general"))
        .collect();
    let mut reused = 0usize;
    let mut compared = 0usize;
    for (robot, problems) in suite(6) {
        let variants: Vec<_> = variants
            .iter()
            .filter(|m| m.supports(robot.cable_count()).is_ok())
            .collect();
        for problem in &problems {
            assert!(!problem.shared().is_enabled(), "sharing is opt-in");
            let alone: Vec<Solution> = variants.iter().map(|m| m.solve(problem)).collect();
            for reverse in [false, true] {
                let problem = &problem.clone().with_shared_results();
                let order: Vec<usize> = if reverse {
                    (0..variants.len()).rev().collect()
                } else {
                    (0..variants.len()).collect()
                };
                for k in order {
                    let s = variants[k].solve(problem);
                    let a = &alone[k];
                    let id = variants[k].id();
                    assert_eq!(s.status, a.status, "{id} on {}", robot.name());
                    assert_eq!(s.iterations, a.iterations, "{id} on {}", robot.name());
                    assert!(
                        s.tensions
                            .iter()
                            .zip(a.tensions.iter())
                            .all(|(x, y)| x.to_bits() == y.to_bits()),
                        "{id} on {}: tensions differ when sharing",
                        robot.name()
                    );
                    reused += (s.reused_ns > 0) as usize;
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 2000, "compared {compared} solves");
    // Sharing actually happens (the 8-cable robots' constrained and large-p variants).
    assert!(reused > 200, "only {reused} solves reused a sub-result");
}
