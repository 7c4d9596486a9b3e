//! `Problem::rebuild` against a problem made fresh: one problem rebuilt in place for a sequence
//! of poses answers every method exactly as `Problem::with_settings` at each pose does (the
//! runner reuses one problem per thread, so a stale cache would leak one pose into the next).

use cablebench_model::{Vector6, WrenchMatrix};
use cablebench_tda::{
    build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue, Problem, Settings,
    TensionDistribution,
};

fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// A pose's inputs: W (6 × n), the wrench and the limits.
struct Inputs {
    w: WrenchMatrix,
    wrench: Vector6<f64>,
    f_min: Vec<f64>,
    f_max: Vec<f64>,
}

fn inputs(n: usize, state: &mut u64) -> Inputs {
    Inputs {
        w: WrenchMatrix::from_fn(n, |_, _| uniform(state)),
        wrench: Vector6::from_fn(|_, _| 5.0 * uniform(state)),
        f_min: (0..n).map(|_| 1.0 + uniform(state)).collect(),
        f_max: (0..n).map(|_| 30.0 + 5.0 * uniform(state)).collect(),
    }
}

fn methods() -> Vec<Box<dyn TensionDistribution>> {
    let text = |v: &str| ParamValue::Text(v.into());
    let pnorm = |p: f64, constraint: &str, reference: &str| {
        build_method(
            "pnorm",
            &ParamMap::from([
                ("p".into(), ParamValue::Number(p)),
                ("constraint".into(), text(constraint)),
                ("reference".into(), text(reference)),
            ]),
        )
        .unwrap()
    };
    vec![
        pnorm(2.0, "none", "zero"),
        pnorm(3.0, "lower", "mid"),
        pnorm(4.0, "box", "zero"),
        pnorm(f64::INFINITY, "box", "mid"),
        build_method("static-workspace", &ParamMap::new()).unwrap(),
    ]
}

/// Every method's answer (status and tension bits), the static-workspace verdict, and the
/// problem's shared-results count, limits and wrench set.
fn answers(problem: &Problem, methods: &[Box<dyn TensionDistribution>]) -> Vec<String> {
    let mut out: Vec<String> = methods
        .iter()
        .map(|m| {
            let s = m.solve(problem);
            let bits: Vec<u64> = s.tensions.iter().map(|f| f.to_bits()).collect();
            format!(
                "{}: {:?} {} {bits:?}",
                m.meta().id(),
                s.status,
                s.iterations
            )
        })
        .collect();
    let ws = static_workspace(problem, FeasibilityPath::Auto);
    out.push(format!("static {:?} {}", ws.status, ws.iterations));
    out.push(format!(
        "nullspace {:?} planar {} segment {} wrenches {} limits {:?} {:?}",
        problem
            .nullspace()
            .map(|ns| (ns.particular.clone(), ns.basis.clone())),
        problem.planar().is_some(),
        problem.segment().is_some(),
        problem.wrench_set().len(),
        problem.f_min.as_slice(),
        problem.f_max.as_slice(),
    ));
    out
}

#[test]
fn a_problem_rebuilt_in_place_answers_as_a_fresh_one() {
    let methods = methods();
    let settings = Settings::default();
    let mut state = 3;
    // Cable counts in an order that changes the shape (and so the storage) of W, with
    // rank-deficient and refused poses in between.
    let counts = [8, 8, 7, 8, 12, 8, 8, 7, 7, 8, 6, 8];
    let first = inputs(8, &mut state);
    let mut reused = Problem::with_settings(
        first.w,
        first.wrench,
        &first.f_min,
        &first.f_max,
        1e-6,
        settings,
    )
    .unwrap()
    .with_shared_results();
    let mut compared = 0;
    for (k, &n) in counts.iter().cycle().take(120).enumerate() {
        let mut pose = inputs(n, &mut state);
        if k % 9 == 4 {
            // Rank 5: row 5 a combination of rows 0 and 1.
            for i in 0..n {
                pose.w[(5, i)] = pose.w[(0, i)] - 2.0 * pose.w[(1, i)];
            }
        }
        if k % 13 == 6 {
            // Refused: a NaN in the wrench. The problem then holds no factorization (and is
            // not to be solved: the runner drops it).
            pose.wrench[2] = f64::NAN;
            reused.w = pose.w.clone();
            assert!(reused
                .rebuild(pose.wrench, &pose.f_min, &pose.f_max, 1e-6, settings)
                .is_err());
            assert!(reused.planar().is_none() && reused.nullspace().is_none());
            continue;
        }
        let fresh = Problem::with_settings(
            pose.w.clone(),
            pose.wrench,
            &pose.f_min,
            &pose.f_max,
            1e-6,
            settings,
        )
        .unwrap()
        .with_shared_results();
        if reused.w.ncols() == n {
            reused.w.copy_from(&pose.w);
        } else {
            reused.w = pose.w.clone();
        }
        reused
            .rebuild(pose.wrench, &pose.f_min, &pose.f_max, 1e-6, settings)
            .unwrap();
        assert_eq!(reused.shared().len(), 0, "pose {k}: entries left over");
        reused.share_results();
        assert_eq!(
            answers(&reused, &methods),
            answers(&fresh, &methods),
            "pose {k}"
        );
        compared += 1;
    }
    assert!(compared > 100, "{compared} poses compared");
}
