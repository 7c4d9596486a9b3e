//! `Problem::rebuild` and `Problem::rebuild_lanes` against problems made fresh: problems rebuilt
//! in place for a sequence of poses answer every method exactly as `Problem::with_settings` at
//! each pose does (the runner reuses its problems from pose to pose and rebuilds four at once,
//! so a stale cache or a crossed lane would leak one pose into another).

use cablebench_model::{Vector6, WrenchMatrix};
use cablebench_tda::{
    build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue, PoseInputs, Problem,
    Settings, TensionDistribution, LANES,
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

/// The problem `Problem::with_settings` makes of `pose`, sharing sub-results (as the runner's).
fn fresh(pose: &Inputs, settings: Settings) -> Problem {
    Problem::with_settings(
        pose.w.clone(),
        pose.wrench,
        &pose.f_min,
        &pose.f_max,
        1e-6,
        settings,
    )
    .unwrap()
    .with_shared_results()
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
        let fresh = fresh(&pose, settings);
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

/// `Problem::rebuild_lanes` against a fresh problem per lane: eight problems rebuilt at once,
/// with lanes of 7, 8 and 12 cables mixed, rank-deficient lanes and a refused lane (a NaN
/// limit) among them, answer every method as fresh ones do, lane by lane.
#[test]
fn problems_rebuilt_side_by_side_answer_as_fresh_ones() {
    let methods = methods();
    let settings = Settings::default();
    let mut state = 17;
    let patterns: [[usize; LANES]; 4] = [
        [8, 8, 8, 8, 8, 8, 8, 8],
        [8, 7, 8, 12, 8, 8, 12, 7],
        [7, 7, 7, 7, 7, 7, 7, 7],
        [12, 8, 7, 8, 8, 8, 8, 10],
    ];
    let mut slots: Vec<Problem> = (0..LANES)
        .map(|_| {
            let p = inputs(8, &mut state);
            Problem::with_settings(p.w, p.wrench, &p.f_min, &p.f_max, 1e-6, settings)
                .unwrap()
                .with_shared_results()
        })
        .collect();
    let mut compared = 0;
    for round in 0..40 {
        let counts = patterns[round % patterns.len()];
        let mut poses: Vec<Inputs> = counts.iter().map(|&n| inputs(n, &mut state)).collect();
        if round % 3 == 1 {
            let w = &mut poses[round % LANES].w;
            for i in 0..w.ncols() {
                w[(5, i)] = w[(2, i)] + w[(4, i)];
            }
        }
        let refused = (round % 5 == 2).then_some((round / 5) % LANES);
        if let Some(l) = refused {
            poses[l].f_max[0] = f64::NAN;
        }
        for (slot, pose) in slots.iter_mut().zip(&poses) {
            slot.w = pose.w.clone();
        }
        let Ok(lanes) = <&mut [Problem; LANES]>::try_from(&mut slots[..]) else {
            unreachable!("LANES problems")
        };
        let results = Problem::rebuild_lanes(
            lanes.each_mut(),
            std::array::from_fn(|l| PoseInputs {
                wrench: poses[l].wrench,
                f_min: &poses[l].f_min,
                f_max: &poses[l].f_max,
            }),
            1e-6,
            settings,
        );
        for (l, pose) in poses.iter().enumerate() {
            if Some(l) == refused {
                assert!(results[l].is_err(), "round {round}, lane {l}");
                assert!(slots[l].planar().is_none() && slots[l].nullspace().is_none());
                continue;
            }
            assert!(results[l].is_ok(), "round {round}, lane {l}");
            let fresh = fresh(pose, settings);
            assert_eq!(
                answers(&slots[l], &methods),
                answers(&fresh, &methods),
                "round {round}, lane {l}"
            );
            compared += 1;
        }
    }
    assert!(compared > 280, "{compared} lanes compared");
}
