//! The interference-free and dynamic-feasible workspaces against independent computations:
//! hand-built crossings that must collide, a cable driven through the platform's body checked
//! by the body's own inequalities, obstacle distances against sampling; the dynamic workspace
//! with a zero box equal to the static workspace pose by pose, a vertical-acceleration case
//! written out by hand, and the Clarabel path agreeing with the fast path.

use crate::common;

use cablebench_model::interference::InterferenceModel;
use cablebench_model::{
    presets, Inertia, Matrix3, Obstacle, PlatformBody, Pose, PoseDynamics, Robot, RobotSpec,
    Vector3, Vector6, STANDARD_GRAVITY,
};
use cablebench_tda::{
    build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue, Problem, Status,
    TensionDistribution, WrenchSet,
};
use common::{problem, random_pose, Rng};

fn method(family: &str, params: &[(&str, ParamValue)]) -> Box<dyn TensionDistribution> {
    let map: ParamMap = params
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    build_method(family, &map).unwrap()
}

/// The paper robot, with the box through its attachment points (Table 2's points all lie on
/// the faces of their bounding box) as its body when `body`, and `obstacles`.
fn robot_with(body: bool, obstacles: Vec<Obstacle>) -> Robot {
    let mut spec: RobotSpec = presets::scaled_cogiro().spec().clone();
    if body {
        let (lo, hi) = spec.attachments.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), a| (lo.inf(a), hi.sup(a)),
        );
        let corners = (0..8)
            .map(|m| {
                Vector3::new(
                    if m & 1 == 0 { lo.x } else { hi.x },
                    if m & 2 == 0 { lo.y } else { hi.y },
                    if m & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        spec.body = Some(PlatformBody::new(corners).unwrap());
    }
    spec.obstacles = obstacles;
    Robot::new(spec).unwrap()
}

fn with_interference(robot: &Robot, pose: &Pose) -> Problem {
    let measures = InterferenceModel::new(robot).at(robot, pose).unwrap();
    problem(robot, pose).with_interference(measures, 0)
}

#[test]
fn crossing_cables_collide_and_the_clearance_is_the_segments_distance() {
    // Two cables of a hand-built robot whose anchors are swapped across the platform: at the
    // centre pose cables 1 and 2 cross at x = 0 (their segments meet at one point).
    let mut spec: RobotSpec = presets::scaled_cogiro().spec().clone();
    spec.anchors[0] = Vector3::new(2.0, 0.0, 3.0);
    spec.attachments[0] = Vector3::new(-0.5, 0.0, 0.0);
    spec.anchors[1] = Vector3::new(-2.0, 0.0, 3.0);
    spec.attachments[1] = Vector3::new(0.5, 0.0, 0.0);
    let robot = Robot::new(spec).unwrap();
    let pose = Pose::at(Vector3::new(0.0, 0.0, 1.0));
    let p = with_interference(&robot, &pose);
    let free = method("interference-free", &[]);
    let s = free.solve(&p);
    assert_eq!(s.status, Status::Infeasible, "{:?}", s.outputs);
    assert!(
        s.outputs[0].abs() < 1e-12,
        "crossing cables are at distance {}",
        s.outputs[0]
    );
    assert_eq!((s.outputs[1], s.outputs[2]), (1.0, 2.0));
    // With one attachment moved off that plane (y = 0.2), they pass each other: the distance
    // is checked against sampling both segments (1,001² pairs), which can only overestimate.
    let mut spec = robot.spec().clone();
    spec.attachments[0].y = 0.2;
    let robot = Robot::new(spec).unwrap();
    let p = with_interference(&robot, &pose);
    let s = free.solve(&p);
    let seg = cablebench_model::interference::cable_segments(&robot, &pose).unwrap();
    let steps = 1000;
    let point =
        |k: usize, i: usize| seg[k].start + (seg[k].end - seg[k].start) * (i as f64 / steps as f64);
    let sampled = (0..=steps)
        .flat_map(|i| (0..=steps).map(move |j| (i, j)))
        .map(|(i, j)| (point(0, i) - point(1, j)).norm())
        .fold(f64::INFINITY, f64::min);
    let pair = (s.outputs[1], s.outputs[2]);
    if pair == (1.0, 2.0) {
        assert!(s.outputs[0] <= sampled + 1e-12 && sampled - s.outputs[0] < 1e-2);
    } else {
        assert!(s.outputs[0] <= sampled + 1e-12, "another pair is closer");
    }
}

#[test]
fn a_cable_through_the_platform_body_is_interference_by_the_bodys_inequalities() {
    // Independent check: the body is an axis-aligned box in the platform frame, so a cable
    // enters it iff the point a + ε û (ε = 1e-6, in the platform frame) satisfies the box's
    // inequalities strictly on every axis where a sits on a face. Random poses, some tilted
    // far enough that cables cross the platform.
    let robot = robot_with(true, Vec::new());
    let spec = robot.spec();
    let (lo, hi) = spec.attachments.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), a| (lo.inf(a), hi.sup(a)),
    );
    let free = method("interference-free", &[]);
    let mut rng = Rng(77);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..400 {
        let pose = Pose::from_rpy(
            random_pose(&mut rng, false).position,
            rng.uniform(-1.2, 1.2),
            rng.uniform(-1.2, 1.2),
            rng.uniform(-1.0, 1.0),
        );
        let p = with_interference(&robot, &pose);
        let s = free.solve(&p);
        let segments = cablebench_model::interference::cable_segments(&robot, &pose).unwrap();
        let rotation = pose.orientation.to_rotation_matrix();
        let enters = segments.iter().zip(&spec.attachments).any(|(seg, a)| {
            let u = rotation
                .inverse_transform_vector(&(seg.end - seg.start))
                .normalize();
            let x = a + u * 1e-6;
            (0..3).all(|k| x[k] > lo[k] && x[k] < hi[k])
        });
        // The cable-cable part can also exclude a pose; compare the platform term alone.
        let platform_ok = s.outputs[3] >= -1e-7;
        assert_eq!(
            !enters, platform_ok,
            "pose {pose:?}: angle {}",
            s.outputs[3]
        );
        if enters {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    assert!(
        inside > 20 && outside > 20,
        "both cases occur: {inside} / {outside}"
    );
}

#[test]
fn an_obstacle_across_a_cable_collides_and_distances_match_sampling() {
    let pose = Pose::at(Vector3::new(0.5, 0.2, 1.0));
    let seg =
        cablebench_model::interference::cable_segments(&presets::scaled_cogiro(), &pose).unwrap();
    // A small box around the middle of cable 3 collides with it.
    let middle = (seg[2].start + seg[2].end) * 0.5;
    let hit = Obstacle {
        min: middle - Vector3::repeat(0.05),
        max: middle + Vector3::repeat(0.05),
    };
    let robot = robot_with(false, vec![hit]);
    let free = method("interference-free", &[]);
    let s = free.solve(&with_interference(&robot, &pose));
    assert_eq!(s.status, Status::Infeasible);
    assert_eq!((s.outputs[5], s.outputs[6]), (0.0, 3.0));
    // A box on the floor: its distance to the nearest cable by sampling every cable.
    let floor = Obstacle {
        min: Vector3::new(-1.0, -1.0, -0.5),
        max: Vector3::new(1.0, 1.0, 0.9),
    };
    let robot = robot_with(false, vec![floor]);
    let s = free.solve(&with_interference(&robot, &pose));
    let sampled = seg
        .iter()
        .flat_map(|c| {
            (0..=20_000).map(move |i| {
                let x = c.start + (c.end - c.start) * (i as f64 / 20_000.0);
                (x - x.zip_zip_map(&floor.min, &floor.max, |v, a, b| v.clamp(a, b))).norm()
            })
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        s.outputs[5] <= sampled + 1e-12 && sampled - s.outputs[5] < 1e-3,
        "{} vs sampled {sampled}",
        s.outputs[5]
    );
    // The clearance parameter moves the verdict across that distance (the cables clear each
    // other by more here, so the obstacle decides).
    let (d, between_cables) = (s.outputs[5], s.outputs[0]);
    assert!(between_cables > 1.1 * d, "{between_cables} vs {d}");
    for (c, verdict) in [(0.9 * d, Status::Solved), (1.1 * d, Status::Infeasible)] {
        let m = method("interference-free", &[("clearance", ParamValue::Number(c))]);
        assert_eq!(m.solve(&with_interference(&robot, &pose)).status, verdict);
    }
}

#[test]
fn a_negative_clearance_is_refused() {
    let err = build_method(
        "interference-free",
        &ParamMap::from([("clearance".to_string(), ParamValue::Number(-0.01))]),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("clearance") && err.contains(">= 0"), "{err}");
}

/// The paper robot with an inertia tensor and its centre of mass moved off P.
fn robot_with_inertia() -> Robot {
    let mut spec: RobotSpec = presets::scaled_cogiro().spec().clone();
    spec.center_of_mass = Vector3::new(0.05, -0.03, 0.2);
    spec.inertia = Some(Inertia {
        tensor: Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)),
        gravity_acceleration: STANDARD_GRAVITY,
    });
    Robot::new(spec).unwrap()
}

fn dynamic(acceleration: [f64; 6], solver: &str) -> Box<dyn TensionDistribution> {
    method(
        "dynamic-feasible",
        &[
            ("acceleration", ParamValue::Numbers(acceleration.to_vec())),
            ("solver", ParamValue::Text(solver.into())),
        ],
    )
}

fn with_dynamics(robot: &Robot, pose: &Pose) -> Problem {
    problem(robot, pose).with_dynamics(PoseDynamics::at(robot, pose).unwrap(), 0)
}

#[test]
fn with_no_acceleration_it_is_the_static_workspace() {
    let robot = robot_with_inertia();
    let still = dynamic([0.0; 6], "auto");
    let mut rng = Rng(5);
    for _ in 0..300 {
        let pose = random_pose(&mut rng, true);
        let p = with_dynamics(&robot, &pose);
        let expected = static_workspace(&p, FeasibilityPath::General).feasible();
        assert_eq!(
            still.solve(&p).status == Status::Solved,
            expected,
            "{pose:?}"
        );
    }
}

#[test]
fn a_vertical_acceleration_is_two_wrenches_written_by_hand() {
    // With the platform level and only a_z in the box, M a = s m (0, 0, ±h; c × (0, 0, ±h)),
    // c = (cx, cy, cz) the centre of mass: the moment is s m (cy·(±h), −cx·(±h), 0). The two
    // required wrenches are written here and tested by the wrench-feasible family as a
    // two-point set.
    let robot = robot_with_inertia();
    let spec = robot.spec();
    let (m, c, h) = (spec.mass, spec.center_of_mass, 8.0);
    let s = spec.gravity.norm() / STANDARD_GRAVITY;
    let up = dynamic([0.0, 0.0, h, 0.0, 0.0, 0.0], "auto");
    let feasible = method("wrench-feasible", &[]);
    let mut rng = Rng(9);
    let (mut agree, mut outside) = (0, 0);
    for _ in 0..300 {
        let pose = random_pose(&mut rng, false);
        let p = with_dynamics(&robot, &pose);
        let set: Vec<Vector6<f64>> = [h, -h]
            .into_iter()
            .map(|a| {
                let f = m * s * a;
                p.wrench + Vector6::new(0.0, 0.0, f, c.y * f, -c.x * f, 0.0)
            })
            .collect();
        let by_hand = p.clone().with_wrench_set(WrenchSet::points(set).unwrap());
        let expected = feasible.solve(&by_hand).status;
        let got = up.solve(&p);
        assert_eq!(got.status, expected, "{pose:?}");
        agree += 1;
        outside += usize::from(expected == Status::Infeasible);
    }
    assert!(
        agree == 300 && outside > 5 && outside < 295,
        "{outside} outside of 300"
    );
}

#[test]
fn the_clarabel_path_agrees_and_a_larger_box_is_a_smaller_workspace() {
    let robot = robot_with_inertia();
    let box_a = [1.0, 1.0, 2.0, 0.5, 0.5, 0.5];
    let (auto, general) = (dynamic(box_a, "auto"), dynamic(box_a, "general"));
    let larger = dynamic([2.0, 2.0, 4.0, 1.0, 1.0, 1.0], "auto");
    let still = dynamic([0.0; 6], "auto");
    let mut rng = Rng(11);
    let mut counts = [0usize; 3];
    for _ in 0..200 {
        let pose = random_pose(&mut rng, true);
        let p = with_dynamics(&robot, &pose);
        let a = auto.solve(&p).status == Status::Solved;
        assert_eq!(a, general.solve(&p).status == Status::Solved, "{pose:?}");
        let big = larger.solve(&p).status == Status::Solved;
        let rest = still.solve(&p).status == Status::Solved;
        // Nested boxes give nested workspaces.
        assert!(!big || a, "{pose:?}");
        assert!(!a || rest, "{pose:?}");
        counts[0] += usize::from(rest);
        counts[1] += usize::from(a);
        counts[2] += usize::from(big);
    }
    assert!(counts[0] > counts[2], "{counts:?}");
}

#[test]
fn bad_dynamic_parameters_and_a_robot_without_inertia_are_refused() {
    let bad = |params: ParamMap| {
        build_method("dynamic-feasible", &params)
            .unwrap_err()
            .to_string()
    };
    let e = bad(ParamMap::new());
    assert!(e.contains("acceleration"), "{e}");
    let e = bad(ParamMap::from([(
        "acceleration".to_string(),
        ParamValue::Numbers(vec![1.0, 2.0]),
    )]));
    assert!(e.contains("six"), "{e}");
    let e = bad(ParamMap::from([(
        "acceleration".to_string(),
        ParamValue::Numbers(vec![1.0, -2.0, 0.0, 0.0, 0.0, 0.0]),
    )]));
    assert!(e.contains(">= 0"), "{e}");
    let m = dynamic([1.0; 6], "auto");
    let why = cablebench_tda::runs_on(m.as_ref(), &presets::scaled_cogiro()).unwrap_err();
    assert!(why.contains("inertia"), "{why}");
    assert!(cablebench_tda::runs_on(m.as_ref(), &robot_with_inertia()).is_ok());
}
