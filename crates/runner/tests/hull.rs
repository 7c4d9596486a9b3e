//! The hull by ray bisection through a run, end to end, on the paper robot and its 75 mm box:
//! every ray's bracket is checked against independent decisions (the static workspace by
//! Clarabel's LP, the unconstrained 2-norm by an SVD pseudo-inverse), the bracket is as narrow
//! as its depth promises, the volume agrees with the grid's count × cell volume of the same
//! run, and a sharded run's merged hull file equals the one-machine run's.

use cablebench_model::Pose;
use cablebench_model::{required_wrench, wrench_matrix};
use cablebench_results::hull as col;
use cablebench_runner::{merge, run, RunOptions};
use cablebench_tda::{static_workspace, FeasibilityPath, Problem};
use polars::prelude::*;
use polars_io::prelude::*;
use std::path::Path;

const STATIC: &str = "static-workspace";
const P2: &str = "pnorm-p2-none-zero";

fn experiment(
    dir: &Path,
    step: &str,
    subdivisions: u32,
    depth: u32,
) -> cablebench_experiment::Plan {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let text = format!(
        "version: 1
name: hull
robots:
  - id: paper
    file: {robots}/cogiro-scaled.yaml
pose_sets:
  - name: grid
    kind: box
    x: {{min: -4.6, max: 4.6}}
    y: {{min: -1.8, max: 1.8}}
    z: {{min: 0.0, max: 2.5}}
    step: {step}
  - name: hull
    kind: hull
    within: grid
    center: [0, 0, 1.25]
    subdivisions: {subdivisions}
    depth: {depth}
methods:
  - {{family: pnorm, p: 2, constraint: none, reference: zero}}
outputs: {{per_pose: none}}
",
        robots = robots.display()
    );
    let file = dir.join("hull.yaml");
    std::fs::write(&file, text).unwrap();
    cablebench_experiment::load(&file).unwrap()
}

fn options(out: &Path, shard: Option<cablebench_experiment::Shard>) -> RunOptions {
    RunOptions {
        out_dir: out.to_path_buf(),
        threads: 2,
        force: true,
        progress: false,
        batch_poses: 4096,
        cancel: None,
        shard,
    }
}

fn read(path: &Path) -> DataFrame {
    ParquetReader::new(std::fs::File::open(path).unwrap())
        .finish()
        .unwrap()
}

fn floats(df: &DataFrame, name: &str) -> Vec<f64> {
    df.column(name)
        .unwrap()
        .f64()
        .unwrap()
        .into_no_null_iter()
        .collect()
}

/// The rows of one method, in ray order.
fn method_rows(df: &DataFrame, method: &str) -> DataFrame {
    let mask = df.column(col::METHOD).unwrap().str().unwrap().equal(method);
    df.filter(&mask)
        .unwrap()
        .sort([col::RAY], Default::default())
        .unwrap()
}

/// The problem at `pose` built here, from the model alone.
fn problem_at(robot: &cablebench_model::Robot, pose: &Pose, tolerance: f64) -> Problem {
    Problem::new(
        wrench_matrix(robot, pose).unwrap(),
        required_wrench(robot, pose),
        robot.tension_min(),
        robot.tension_max(),
        tolerance,
    )
    .unwrap()
}

/// The static workspace decided by Clarabel's LP (not the fast path the run takes).
fn in_static_workspace(robot: &cablebench_model::Robot, pose: &Pose, tolerance: f64) -> bool {
    static_workspace(
        &problem_at(robot, pose, tolerance),
        FeasibilityPath::General,
    )
    .feasible()
}

/// The unconstrained 2-norm answer by an SVD pseudo-inverse, within the limits ± tolerance.
fn p2_admissible(robot: &cablebench_model::Robot, pose: &Pose, tolerance: f64) -> bool {
    let w = wrench_matrix(robot, pose).unwrap();
    let f = w.clone().pseudo_inverse(1e-12).unwrap() * required_wrench(robot, pose);
    f.iter()
        .zip(robot.tension_min().iter().zip(robot.tension_max()))
        .all(|(v, (lo, hi))| *v >= lo - tolerance && *v <= hi + tolerance)
}

/// An independent decision of a method's membership at a pose.
type Criterion<'a> = dyn Fn(&Pose) -> bool + 'a;

#[test]
fn every_bracket_holds_the_boundary_and_the_volume_matches_the_grid() {
    let dir = tempfile::tempdir().unwrap();
    let plan = experiment(dir.path(), "0.075", 4, 6);
    let out = dir.path().join("out");
    run(&plan, &options(&out, None)).unwrap();
    let hull = read(&out.join(cablebench_results::HULL_FILE));
    let summary = read(&out.join(cablebench_results::SUMMARY_FILE));
    let robot = &plan.robots[0].robot;
    let h = &plan.hulls[0];
    let decide: [(&str, &Criterion); 2] = [
        (STATIC, &|p| in_static_workspace(robot, p, plan.tolerance)),
        (P2, &|p| p2_admissible(robot, p, plan.tolerance)),
    ];
    for (method, admits) in decide {
        let rows = method_rows(&hull, method);
        assert_eq!(rows.height(), h.rays.len(), "{method}: one row per ray");
        let (inside, outside, limit) = (
            floats(&rows, col::RADIUS_INSIDE),
            floats(&rows, col::RADIUS_OUTSIDE),
            floats(&rows, col::LIMIT),
        );
        let mut disagreements = 0;
        for i in 0..h.rays.len() {
            assert!(0.0 <= inside[i] && inside[i] <= outside[i] && outside[i] <= limit[i]);
            assert!((limit[i] - h.limit(i)).abs() < 1e-12);
            if inside[i] == limit[i] {
                // The box's face is admitted: the ray ends there.
                disagreements += usize::from(!admits(&h.pose(i, limit[i])));
                continue;
            }
            // The bracket is as narrow as the depth promises (1e-12 m of rounding).
            assert!(outside[i] - inside[i] <= limit[i] / 64.0 + 1e-12, "ray {i}");
            disagreements += usize::from(inside[i] > 0.0 && !admits(&h.pose(i, inside[i])));
            disagreements += usize::from(admits(&h.pose(i, outside[i])));
        }
        // The independent decisions agree at every bracket end (a few millimetres from the
        // boundary, where both tests are far from their tolerances).
        assert_eq!(disagreements, 0, "{method}");
        // The volume: the hull's quadrature against the same run's grid, whose cells tile the
        // box the hull is clipped to. The hull's error is its 2,562-ray quadrature over a
        // boundary with edges (and its brackets' middles, ±1/128 of each ray), the grid's its
        // boundary cells: the goal is 1 %, and both methods are within it here (the bench
        // `crates/runner/benches/hull.rs` times this hull against this grid).
        let mid: Vec<f64> = inside
            .iter()
            .zip(&outside)
            .map(|(a, b)| 0.5 * (a + b))
            .collect();
        let volume = col::volume(&h.weights, &mid);
        let (lower, upper) = (
            col::volume(&h.weights, &inside),
            col::volume(&h.weights, &outside),
        );
        assert!(lower <= volume && volume <= upper);
        let mask = summary
            .column("method")
            .unwrap()
            .str()
            .unwrap()
            .equal(method);
        let admitted = summary
            .filter(&mask)
            .unwrap()
            .column("admissible_poses")
            .unwrap()
            .u64()
            .unwrap()
            .get(0)
            .unwrap();
        let grid = admitted as f64 * 0.075f64.powi(3);
        let relative = (volume - grid) / grid;
        eprintln!(
            "{method}: hull {volume:.4} [{lower:.4}, {upper:.4}] m³, grid {grid:.4} m³ ({:+.2} %)",
            100.0 * relative
        );
        assert!(
            relative.abs() < 0.01,
            "{method}: hull {volume} m³, grid {grid} m³"
        );
    }
}

#[test]
fn a_sharded_run_merges_the_first_shards_hull() {
    let dir = tempfile::tempdir().unwrap();
    let plan = experiment(dir.path(), "0.3", 1, 6);
    let whole = dir.path().join("whole");
    run(&plan, &options(&whole, None)).unwrap();
    let sharded = dir.path().join("sharded");
    for k in 1..=2 {
        let shard = cablebench_experiment::Shard::new(k, 2).unwrap();
        let folder = sharded
            .join(cablebench_results::SHARDS_FOLDER)
            .join(cablebench_results::shard_folder_name(k, 2));
        run(&plan, &options(&folder, Some(shard))).unwrap();
        // Only the first shard solves the hulls.
        assert_eq!(folder.join(cablebench_results::HULL_FILE).exists(), k == 1);
    }
    merge(&plan, &sharded, true).unwrap();
    let radii = |folder: &Path| {
        let df = read(&folder.join(cablebench_results::HULL_FILE));
        df.select([
            col::METHOD,
            col::RAY,
            col::RADIUS_INSIDE,
            col::RADIUS_OUTSIDE,
        ])
        .unwrap()
    };
    assert!(radii(&whole).equals(&radii(&sharded)));
    let manifest: cablebench_results::Manifest = serde_json::from_str(
        &std::fs::read_to_string(sharded.join(cablebench_results::MANIFEST_FILE)).unwrap(),
    )
    .unwrap();
    assert!(manifest
        .files
        .iter()
        .any(|f| f.name == cablebench_results::HULL_FILE));
}
