//! Fixed, deterministic workloads per method family, shared by the criterion benches and the
//! instruction-count gate (`examples/workload.rs`, `.ci/perf-gate`): on the paper robot, and for
//! the paths of other redundancies on the paper robot without cable 8 (`segment-*`, 7 cables)
//! and with four floor cables added (`polytope-*`, 12 cables), on the same pose lattice; and
//! what every 8-cable pose of a run pays around its methods, stage by stage ([`fixed_cost`]).

use crate::methods::pnorm::PNorm;
use crate::{
    build_method, judge, static_workspace, Constraint, FeasibilityPath, ParamMap, ParamValue,
    PoseInputs, Problem, Reference, Settings, TensionDistribution, WrenchSet, DEFAULT_TOLERANCE,
    LANES,
};
use cablebench_model::{
    presets::{scaled_cogiro, SCALED_COGIRO_ANCHORS, SCALED_COGIRO_ATTACHMENTS},
    required_wrench, wrench_matrix, wrench_matrix_lanes, Pose, Robot, RobotSpec, Vector3, Vector6,
};

/// A deterministic lattice of `nx × ny × nz` poses over the paper's box (inside C, edges
/// included, so infeasible poses are part of every workload).
pub fn paper_poses(nx: usize, ny: usize, nz: usize) -> Vec<Pose> {
    let lerp = |lo: f64, hi: f64, i: usize, n: usize| {
        if n < 2 {
            0.5 * (lo + hi)
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    };
    let mut out = Vec::with_capacity(nx * ny * nz);
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                out.push(Pose::at(Vector3::new(
                    lerp(-4.5, 4.5, i, nx),
                    lerp(-1.7, 1.7, j, ny),
                    lerp(0.05, 2.45, k, nz),
                )));
            }
        }
    }
    out
}

/// The problems of the paper robot at `poses` (poses with a degenerate cable are skipped).
pub fn paper_problems(poses: &[Pose]) -> Vec<Problem> {
    problems_of(&scaled_cogiro(), poses)
}

/// The paper robot without cable 8 (`experiments/robots/cogiro-scaled-7.yaml`) when `cables` is
/// 7, with four cables from the floor corners (`cogiro-scaled-12.yaml`) when 12.
pub fn cogiro_variant(cables: usize) -> Robot {
    let mut anchors: Vec<[f64; 3]> = SCALED_COGIRO_ANCHORS.to_vec();
    let mut attachments: Vec<[f64; 3]> = SCALED_COGIRO_ATTACHMENTS.to_vec();
    if cables == 7 {
        anchors.pop();
        attachments.pop();
    } else {
        anchors.extend([
            [-4.6, -1.8, 0.0],
            [-4.6, 1.8, 0.0],
            [4.6, 1.8, 0.0],
            [4.6, -1.8, 0.0],
        ]);
        attachments.extend([
            [-0.25, -0.25, 0.0],
            [-0.25, 0.25, 0.0],
            [0.25, 0.25, 0.0],
            [0.25, -0.25, 0.0],
        ]);
    }
    let n = anchors.len();
    let v = |p: &[f64; 3]| Vector3::new(p[0], p[1], p[2]);
    Robot::new(RobotSpec {
        name: format!("cogiro-scaled-{n}"),
        anchors: anchors.iter().map(v).collect(),
        attachments: attachments.iter().map(v).collect(),
        mass: 40.0,
        center_of_mass: Vector3::zeros(),
        tension_min: vec![0.0; n],
        tension_max: vec![200.0; n],
        gravity: Vector3::new(0.0, 0.0, -1.0),
        external_wrench: Vector6::zeros(),
        inertia: None,
        pulleys: Vec::new(),
        cables: None,
        body: None,
        obstacles: Vec::new(),
    })
    .expect("the paper robot's variants are valid")
}

/// The problems workload `name` solves at `poses`: those of the robot its prefix names
/// (`segment-`: 7 cables, `polytope-`: 12), else the paper robot's.
pub fn workload_problems(name: &str, poses: &[Pose]) -> Vec<Problem> {
    if name.starts_with("segment-") {
        problems_of(&cogiro_variant(7), poses)
    } else if name.starts_with("polytope-") {
        problems_of(&cogiro_variant(12), poses)
    } else {
        paper_problems(poses)
    }
}

/// The problems of `robot` at `poses` (poses with a degenerate cable are skipped).
pub fn problems_of(robot: &Robot, poses: &[Pose]) -> Vec<Problem> {
    let robot = robot.clone();
    poses
        .iter()
        .filter_map(|pose| {
            let w = wrench_matrix(&robot, pose).ok()?;
            Problem::new(
                w,
                required_wrench(&robot, pose),
                robot.tension_min(),
                robot.tension_max(),
                DEFAULT_TOLERANCE,
            )
            .ok()
        })
        .collect()
}

/// One method variant as a workload: family name and `(parameter, value)` pairs (values that
/// parse as numbers are numbers).
pub type MethodParams = (&'static str, &'static [(&'static str, &'static str)]);

/// How far through a pose's fixed cost [`fixed_cost`] goes; each stage includes the ones
/// before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum FixedCostStage {
    /// W of each group of [`LANES`] poses side by side (`wrench_matrix_lanes`).
    WrenchMatrix,
    /// The group's problems rebuilt: the inputs checked, the factorization side by side, the
    /// 8-cable arrays.
    Rebuilt,
    /// The static-workspace test, which every run runs at every pose.
    StaticTest,
    /// The unconstrained 2-norm, the cheapest method.
    TwoNorm,
    /// Both rows judged as the runner stores them ([`judge`]).
    Judged,
}

impl FixedCostStage {
    /// Every stage, in order.
    pub const ALL: [FixedCostStage; 5] = [
        FixedCostStage::WrenchMatrix,
        FixedCostStage::Rebuilt,
        FixedCostStage::StaticTest,
        FixedCostStage::TwoNorm,
        FixedCostStage::Judged,
    ];
}

/// What every 8-cable pose of a run pays before and around its methods, through `stage`, as
/// the runner pays it: `poses` (the paper robot's) in groups of [`LANES`] (a last partial
/// group is left out), each group rebuilt into the same [`LANES`] problems, the runner's
/// slots, so that their storage is reused and stays in cache as in a run (made from the first
/// group's problems). Returns a checksum of every stage run, 0 when the first [`LANES`] poses
/// do not all have a problem.
pub fn fixed_cost(poses: &[Pose], stage: FixedCostStage) -> u64 {
    let robot = scaled_cogiro();
    let (lo, hi) = (robot.tension_min(), robot.tension_max());
    let static_test = build_method("static-workspace", &ParamMap::new())
        .expect("the static-workspace family is registered");
    let two_norm = PNorm::new(2.0, Constraint::None, Reference::Zero, false);
    let Some(first) = poses.get(..LANES) else {
        return 0;
    };
    let mut slots = paper_problems(first);
    let Ok(slots) = <&mut [Problem; LANES]>::try_from(slots.as_mut_slice()) else {
        return 0;
    };
    let mut checksum = 0u64;
    for group in poses.chunks_exact(LANES) {
        let group: [&Pose; LANES] = std::array::from_fn(|l| &group[l]);
        let built = wrench_matrix_lanes(&robot, group, slots.each_mut().map(|p| &mut p.w));
        checksum += built.iter().filter(|b| b.is_ok()).count() as u64;
        if stage == FixedCostStage::WrenchMatrix {
            continue;
        }
        let inputs: [PoseInputs; LANES] = std::array::from_fn(|l| PoseInputs {
            wrench: required_wrench(&robot, group[l]),
            f_min: lo,
            f_max: hi,
        });
        let settings = Settings::default();
        let rebuilt = Problem::rebuild_lanes(slots.each_mut(), inputs, DEFAULT_TOLERANCE, settings);
        checksum += rebuilt.iter().filter(|b| b.is_ok()).count() as u64;
        if stage == FixedCostStage::Rebuilt {
            continue;
        }
        for problem in slots.iter_mut() {
            problem.share_results();
            let mut inside = static_test.solve(problem);
            checksum += u64::from(inside.iterations);
            if stage >= FixedCostStage::TwoNorm {
                let mut f = two_norm.solve(problem);
                checksum += u64::from(f.iterations) + u64::from(f.tensions[0] > 0.0);
                if stage >= FixedCostStage::Judged {
                    let inside = judge(static_test.as_ref(), problem, &mut inside);
                    let quality = judge(&two_norm, problem, &mut f);
                    checksum += u64::from(inside.admissible) + u64::from(quality.admissible);
                }
            }
        }
    }
    checksum
}

/// The named workloads: (name, the method variant), plus `factorize`, `static-workspace` and
/// `paper-pose` (all 44 p-norm variants of the paper at each pose, in the paper experiment's
/// order, sharing sub-results as a run does), `wrench-feasible-box` and `capacity-margin-box`
/// (the two analyses of a 64-vertex box of wrenches), which are not single methods,
/// `segment-static-workspace` (the test on 7 cables), and `pose-rebuild` and `pose-fixed-cost`
/// ([`fixed_cost`] through [`FixedCostStage::Rebuilt`] and [`FixedCostStage::Judged`]: the
/// side-by-side path a run's 8-cable poses take, built from the poses, not from the problems).
/// Only `paper-pose` shares sub-results between methods. The problems of each come from
/// [`workload_problems`].
pub const WORKLOADS: &[(&str, Option<MethodParams>)] = &[
    ("factorize", None),
    ("pose-rebuild", None),
    ("pose-fixed-cost", None),
    ("wrench-matrix-fixed", None),
    ("wrench-matrix-pulleys", None),
    ("cable-stiffness", None),
    ("cable-outputs", None),
    ("interference", None),
    ("dynamic-feasible-box", None),
    ("hull-static", None),
    ("static-workspace", None),
    ("paper-pose", None),
    ("wrench-feasible-box", None),
    ("capacity-margin-box", None),
    (
        "projection-p2",
        Some((
            "pnorm",
            &[
                ("p", "2"),
                ("constraint", "none"),
                ("reference", "zero"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "newton-p3",
        Some((
            "pnorm",
            &[
                ("p", "3"),
                ("constraint", "none"),
                ("reference", "mid"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "newton-p1000",
        Some((
            "pnorm",
            &[
                ("p", "1000"),
                ("constraint", "none"),
                ("reference", "zero"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "simplex-inf",
        Some((
            "pnorm",
            &[
                ("p", "inf"),
                ("constraint", "none"),
                ("reference", "zero"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "simplex-inf-box",
        Some((
            "pnorm",
            &[
                ("p", "inf"),
                ("constraint", "box"),
                ("reference", "zero"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "polygon-p3",
        Some((
            "pnorm",
            &[
                ("p", "3"),
                ("constraint", "lower"),
                ("reference", "zero"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "simplex-inf-lower",
        Some((
            "pnorm",
            &[
                ("p", "inf"),
                ("constraint", "lower"),
                ("reference", "mid"),
                ("solver", "auto"),
            ],
        )),
    ),
    (
        "general-p3",
        Some((
            "pnorm",
            &[
                ("p", "3"),
                ("constraint", "none"),
                ("reference", "zero"),
                ("solver", "general"),
            ],
        )),
    ),
    (
        "general-inf-lower",
        Some((
            "pnorm",
            &[
                ("p", "inf"),
                ("constraint", "lower"),
                ("reference", "mid"),
                ("solver", "general"),
            ],
        )),
    ),
    ("barycenter", Some(("barycenter", &[]))),
    (
        "barycenter-vertex-mean",
        Some(("barycenter", &[("variant", "vertex-mean")])),
    ),
    (
        "closed-form-cf",
        Some(("closed-form", &[("variant", "cf")])),
    ),
    (
        "closed-form-icf",
        Some(("closed-form", &[("variant", "icf")])),
    ),
    (
        "closed-form-puncture",
        Some(("closed-form", &[("variant", "puncture")])),
    ),
    (
        "optimally-safe",
        Some(("optimally-safe", &[("alpha", "1"), ("solver", "auto")])),
    ),
    (
        "general-optimally-safe",
        Some(("optimally-safe", &[("alpha", "1"), ("solver", "general")])),
    ),
    ("analytic-centre", Some(("analytic-centre", &[]))),
    (
        "wrench-closure",
        Some(("wrench-closure", &[("solver", "auto")])),
    ),
    ("dykstra", Some(("dykstra", &[("reference", "mid")]))),
    (
        "alternating-projection",
        Some(("alternating-projection", &[("reference", "mid")])),
    ),
    (
        "weighted-p4-box",
        Some((
            "pnorm",
            &[
                ("p", "4"),
                ("constraint", "box"),
                ("reference", "mid"),
                ("weights", "[1, 2, 1, 2, 1, 2, 1, 2]"),
            ],
        )),
    ),
    ("segment-static-workspace", None),
    (
        "segment-p4-lower",
        Some((
            "pnorm",
            &[("p", "4"), ("constraint", "lower"), ("reference", "mid")],
        )),
    ),
    (
        "segment-inf-lower",
        Some((
            "pnorm",
            &[("p", "inf"), ("constraint", "lower"), ("reference", "zero")],
        )),
    ),
    (
        "segment-optimally-safe",
        Some(("optimally-safe", &[("alpha", "1")])),
    ),
    ("polytope-barycenter", Some(("barycenter", &[]))),
    (
        "polytope-p2-box",
        Some((
            "pnorm",
            &[("p", "2"), ("constraint", "box"), ("reference", "mid")],
        )),
    ),
    (
        "polytope-p4-lower",
        Some((
            "pnorm",
            &[("p", "4"), ("constraint", "lower"), ("reference", "mid")],
        )),
    ),
];

/// The paper robot with a 100 mm swivel pulley at every anchor, axes vertical, the cables
/// travelling up into them (`experiments/robots/cogiro-scaled-pulleys.yaml`).
pub fn paper_robot_with_pulleys() -> Robot {
    let mut spec: RobotSpec = scaled_cogiro().spec().clone();
    spec.pulleys = vec![
        Some(cablebench_model::Pulley {
            radius: 0.1,
            axis: Vector3::new(0.0, 0.0, 1.0),
        });
        8
    ];
    Robot::new(spec).expect("the paper robot with pulleys is valid")
}

/// The paper robot with CoGiRo's 4 mm steel cable as `experiments/cable-physics.yaml` gives it
/// (0.064 kg/m, EA 85,342 kgf).
pub fn paper_robot_with_cables() -> Robot {
    let mut spec: RobotSpec = scaled_cogiro().spec().clone();
    spec.cables = Some(cablebench_model::presets::cogiro_steel_cables(8));
    Robot::new(spec).expect("the paper robot with cables is valid")
}

/// The paper robot as `experiments/workspaces.yaml` gives it: the hull of its attachment points
/// as the platform body, a 1 m cube on the floor at the frame's centre as an obstacle, and the
/// inertia of a uniform 0.6 × 0.6 × 0.4 m box of 40 kg.
pub fn paper_robot_solid() -> Robot {
    let mut spec: RobotSpec = scaled_cogiro().spec().clone();
    spec.body = Some(
        cablebench_model::PlatformBody::new(spec.attachments.clone())
            .expect("the attachments span a volume"),
    );
    spec.obstacles = vec![cablebench_model::Obstacle {
        min: Vector3::new(-0.5, -0.5, 0.0),
        max: Vector3::new(0.5, 0.5, 1.0),
    }];
    spec.inertia = Some(cablebench_model::Inertia {
        tensor: cablebench_model::Matrix3::from_diagonal(&Vector3::new(1.7333, 1.7333, 2.4)),
        gravity_acceleration: cablebench_model::STANDARD_GRAVITY,
    });
    Robot::new(spec).expect("the solid paper robot is valid")
}

/// The interference measures of every pose (`interference`): cable–cable, cable–platform and
/// cable–obstacle. The checksum counts the poses free of each kind.
fn interference_checksum(poses: &[Pose]) -> u64 {
    let robot = paper_robot_solid();
    let model = cablebench_model::interference::InterferenceModel::new(&robot);
    poses
        .iter()
        .filter_map(|p| model.at(&robot, p).ok())
        .map(|m| {
            u64::from(m.cables.is_some_and(|c| c.distance > 0.0))
                + u64::from(m.platform.is_some_and(|a| a.angle >= 0.0))
                + u64::from(m.environment.is_some_and(|e| e.distance > 0.0))
        })
        .sum()
}

/// The dynamic-feasible test of the workspaces experiment's largest box (±2 m/s², ±1 rad/s²,
/// 64 vertices) at every pose of the solid paper robot, its dynamics computed per pose.
fn dynamic_checksum(poses: &[Pose]) -> Option<u64> {
    let robot = paper_robot_solid();
    let method = build_method(
        "dynamic-feasible",
        &ParamMap::from([(
            "acceleration".to_string(),
            ParamValue::Numbers(vec![2.0, 2.0, 2.0, 1.0, 1.0, 1.0]),
        )]),
    )
    .ok()?;
    Some(
        problems_of(&robot, poses)
            .into_iter()
            .zip(poses)
            .filter_map(|(p, pose)| {
                let dynamics = cablebench_model::PoseDynamics::at(&robot, pose)?;
                let s = method.solve(&p.with_dynamics(dynamics, 0));
                Some(u64::from(s.iterations) + 1)
            })
            .sum(),
    )
}

/// The hull by ray bisection of the paper robot's static workspace (`hull-static`), as a run
/// computes it: 42 rays (one subdivision) from the middle of the paper's box, clipped to the
/// 75 mm grid's cells, 10 bisection steps, each pose's W, factorization and static test. The
/// checksum counts the poses evaluated and the rays that end at the box.
fn hull_checksum() -> u64 {
    use cablebench_results::hull::{bisect_ray, lattice, ray_limit};
    let robot = scaled_cogiro();
    let center = [0.0, 0.0, 1.25];
    let bounds = [[-4.6375, 4.6375], [-1.8375, 1.8375], [-0.0375, 2.5375]];
    let admits = |position: [f64; 3]| {
        let pose = Pose::at(Vector3::new(position[0], position[1], position[2]));
        problems_of(&robot, &[pose])
            .first()
            .is_some_and(|p| static_workspace(p, FeasibilityPath::Auto).feasible())
    };
    let (rays, _) = lattice(1);
    rays.iter()
        .map(|d| {
            let limit = ray_limit(&center, d, &bounds, None);
            let at = |t: f64| [0, 1, 2].map(|k| center[k] + t * d[k]);
            let (inside, _, evaluations) = bisect_ray(limit, 10, |t| admits(at(t)));
            u64::from(evaluations) + u64::from(inside == limit)
        })
        .sum()
}

/// The cable physics of every pose at fixed tensions (12 to 187 kgf over the cables): the
/// pose's cable geometry and then the two stiffness eigenvalues (`cable-stiffness`) or every
/// cable output, stiffness and the eight catenaries (`cable-outputs`; its excess over
/// `cable-stiffness` is the catenaries'). The checksum counts positive stiffnesses and taut
/// cables.
fn cable_checksum(poses: &[Pose], all_outputs: bool) -> u64 {
    let robot = paper_robot_with_cables();
    let tensions: Vec<f64> = (0..8).map(|i| 12.0 + 25.0 * i as f64).collect();
    poses
        .iter()
        .filter_map(|p| cablebench_model::CablePhysics::at(&robot, p).ok().flatten())
        .map(|physics| {
            if all_outputs {
                let out = physics.outputs(&tensions);
                u64::from(out.stiffness_translation > 0.0) + u64::from(8 - out.slack_cables)
            } else {
                let (t, r) = physics.stiffness(&tensions);
                u64::from(t > 0.0) + u64::from(r > 0.0)
            }
        })
        .sum()
}

/// The wrench matrix of `robot` at every pose: the per-pose geometry alone (with pulleys, the
/// cost of their kinematics is this workload's excess over `wrench-matrix-fixed`). The checksum
/// counts the matrices built and the sign of one entry, so that it costs next to nothing
/// itself: every matrix is kept alive whole by `black_box`.
fn geometry_checksum(robot: &Robot, poses: &[Pose]) -> u64 {
    poses
        .iter()
        .filter_map(|p| wrench_matrix(robot, p).ok())
        .map(|w| 1 + u64::from(std::hint::black_box(&w)[(2, 0)] > 0.0))
        .sum()
}

/// Runs workload `name` once on `problems` (`poses` for `factorize`) and returns a checksum that
/// depends on every solve, or `None` for an unknown name.
pub fn run(name: &str, poses: &[Pose], problems: &[Problem]) -> Option<u64> {
    let (_, params) = WORKLOADS.iter().find(|w| w.0 == name)?;
    Some(match params {
        None if name == "factorize" => paper_problems(poses)
            .iter()
            .map(|p| p.nullspace().is_some() as u64)
            .sum(),
        None if name == "pose-rebuild" => fixed_cost(poses, FixedCostStage::Rebuilt),
        None if name == "pose-fixed-cost" => fixed_cost(poses, FixedCostStage::Judged),
        None if name == "wrench-matrix-fixed" => geometry_checksum(&scaled_cogiro(), poses),
        None if name == "wrench-matrix-pulleys" => {
            geometry_checksum(&paper_robot_with_pulleys(), poses)
        }
        None if name == "cable-stiffness" => cable_checksum(poses, false),
        None if name == "cable-outputs" => cable_checksum(poses, true),
        None if name == "interference" => interference_checksum(poses),
        None if name == "dynamic-feasible-box" => dynamic_checksum(poses)?,
        None if name == "hull-static" => hull_checksum(),
        None if name == "paper-pose" => {
            let methods = paper_methods();
            problems
                .iter()
                .map(|p| {
                    let p = &p.clone().with_shared_results();
                    methods
                        .iter()
                        .map(|m| u64::from(m.solve(p).iterations) + 1)
                        .sum::<u64>()
                })
                .sum()
        }
        None if name == "wrench-feasible-box" || name == "capacity-margin-box" => {
            // The wrench-workspaces experiment's set: ±5 force and ±1 moment units, 64 vertices.
            let family = name.trim_end_matches("-box");
            let method = build_method(family, &ParamMap::new()).ok()?;
            let half = Vector6::new(5.0, 5.0, 5.0, 1.0, 1.0, 1.0);
            problems
                .iter()
                .map(|p| {
                    let set = WrenchSet::cuboid(p.wrench, half).ok()?;
                    let boxed = p.clone().with_wrench_set(set);
                    Some(u64::from(method.solve(&boxed).iterations) + 1)
                })
                .sum::<Option<u64>>()?
        }
        None => problems
            .iter()
            .map(|p| static_workspace(p, FeasibilityPath::Auto).feasible() as u64)
            .sum(),
        Some((family, pairs)) => {
            let params: ParamMap = pairs
                .iter()
                .map(|(k, v)| {
                    let list = v.strip_prefix('[').and_then(|v| v.strip_suffix(']'));
                    let value = match list {
                        Some(items) => ParamValue::Numbers(
                            items
                                .split(',')
                                .filter_map(|x| x.trim().parse().ok())
                                .collect(),
                        ),
                        None => v
                            .parse::<f64>()
                            .map(ParamValue::Number)
                            .unwrap_or(ParamValue::Text(v.to_string())),
                    };
                    (k.to_string(), value)
                })
                .collect();
            let method = build_method(family, &params).ok()?;
            problems
                .iter()
                .map(|p| u64::from(method.solve(p).iterations) + 1)
                .sum()
        }
    })
}

/// The 44 p-norm variants of the paper (p = 2..10, 1000, ∞; unconstrained and sign-constrained;
/// absolute and relative) in the order `experiments/paper.yaml` lists them.
pub fn paper_methods() -> Vec<Box<dyn TensionDistribution>> {
    let mut ps: Vec<f64> = (2..=10).map(f64::from).collect();
    ps.extend([1000.0, f64::INFINITY]);
    let mut out = Vec::new();
    for constraint in [Constraint::None, Constraint::Lower] {
        for &p in &ps {
            for reference in Reference::ALL {
                out.push(Box::new(PNorm::new(p, constraint, reference, false)) as Box<_>);
            }
        }
    }
    out
}

/// Workloads whose solves cost about a hundred times more run on fewer poses: Clarabel's and
/// the 12-cable vertex enumeration.
pub fn is_general(name: &str) -> bool {
    name.starts_with("general") || name.starts_with("polytope-")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`fixed_cost`] through every stage counts what the one-by-one path computes: each
    /// pose's W and problem built (`paper_problems`: one factorization at a time, on new
    /// storage), its static test's and 2-norm's iterations, the sign of the 2-norm's first
    /// tension, and both rows' admissibility as judged; on 360 poses, edges of the box included,
    /// so some are outside the static workspace and some 2-norm answers inadmissible.
    #[test]
    fn the_fixed_cost_counts_what_the_one_by_one_path_computes() {
        let poses = paper_poses(12, 6, 5);
        let problems = paper_problems(&poses);
        assert_eq!(
            problems.len(),
            poses.len(),
            "every lattice pose has a problem"
        );
        let static_test = build_method("static-workspace", &ParamMap::new()).unwrap();
        let two_norm = PNorm::new(2.0, Constraint::None, Reference::Zero, false);
        let (mut static_iterations, mut iterations) = (0u64, 0u64);
        let (mut positive, mut admissible) = (0u64, [0u64; 2]);
        for problem in &problems {
            let mut inside = static_test.solve(problem);
            let mut f = two_norm.solve(problem);
            static_iterations += u64::from(inside.iterations);
            iterations += u64::from(inside.iterations) + u64::from(f.iterations);
            positive += u64::from(f.tensions[0] > 0.0);
            admissible[0] +=
                u64::from(judge(static_test.as_ref(), problem, &mut inside).admissible);
            admissible[1] += u64::from(judge(&two_norm, problem, &mut f).admissible);
        }
        assert!(
            admissible[0] > 0 && admissible[0] < poses.len() as u64,
            "{admissible:?}"
        );
        assert!(
            admissible[1] > 0 && admissible[1] < admissible[0],
            "{admissible:?}"
        );
        let n = poses.len() as u64;
        let expected = [
            n,
            2 * n,
            2 * n + static_iterations,
            2 * n + iterations + positive,
            2 * n + iterations + positive + admissible[0] + admissible[1],
        ];
        for (stage, expected) in FixedCostStage::ALL.into_iter().zip(expected) {
            assert_eq!(fixed_cost(&poses, stage), expected, "{stage:?}");
        }
    }
}
