//! Fixed, deterministic workloads per method family on the paper robot, shared by the criterion
//! benches and the instruction-count gate (`examples/workload.rs`, `.ci/perf-gate`).

use crate::methods::pnorm::PNorm;
use crate::{
    build_method, static_workspace, Constraint, FeasibilityPath, ParamMap, ParamValue, Problem,
    Reference, TensionDistribution, WrenchSet, DEFAULT_TOLERANCE,
};
use cablebench_model::{
    presets::scaled_cogiro, required_wrench, wrench_matrix, Pose, Vector3, Vector6,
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
    let robot = scaled_cogiro();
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

/// The named workloads: (name, the method variant), plus `factorize`, `static-workspace` and
/// `paper-pose` (all 44 p-norm variants of the paper at each pose, in the paper experiment's
/// order, sharing sub-results as a run does), `wrench-feasible-box` and `capacity-margin-box`
/// (the two analyses of a 64-vertex box of wrenches), which are not single methods. Only `paper-pose`
/// shares sub-results between methods.
pub const WORKLOADS: &[(&str, Option<MethodParams>)] = &[
    ("factorize", None),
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
];

/// Runs workload `name` once on `problems` (`poses` for `factorize`) and returns a checksum that
/// depends on every solve, or `None` for an unknown name.
pub fn run(name: &str, poses: &[Pose], problems: &[Problem]) -> Option<u64> {
    let (_, params) = WORKLOADS.iter().find(|w| w.0 == name)?;
    Some(match params {
        None if name == "factorize" => paper_problems(poses)
            .iter()
            .map(|p| p.nullspace().is_some() as u64)
            .sum(),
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
                    let value = v
                        .parse::<f64>()
                        .map(ParamValue::Number)
                        .unwrap_or(ParamValue::Text(v.to_string()));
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

/// Workloads whose solves cost about a hundred times more run on fewer poses.
pub fn is_general(name: &str) -> bool {
    name.starts_with("general")
}
