//! Criterion benchmarks of the per-pose geometry: the wrench matrix of the paper robot with
//! fixed exit points and with a swivel pulley at every anchor, on the same 360 poses, so the
//! cost of pulley kinematics per pose is the difference; and the stiffness matrix at given
//! tensions with its smallest translational and rotational eigenvalues; and the cable physics a
//! run computes per admissible row (the pose's cable geometry once, then the stiffness
//! eigenvalues from K's diagonal blocks alone, and those with eight elastic catenaries at one
//! set of tensions), one catenary alone, the smallest cable-cable clearance of a pose
//! (its segments and the 28 pair distances), and every interference measure of a pose (those,
//! the cables against the platform body and against one obstacle). Run with
//! `cargo bench -p cablebench-model`.

use cablebench_model::catenary::{solve, Span};
use cablebench_model::interference::{cable_clearance, cable_segments, InterferenceModel};
use cablebench_model::presets::{cogiro_steel_cables, scaled_cogiro};
use cablebench_model::stiffness::{smallest_stiffness, stiffness_matrix};
use cablebench_model::{
    wrench_matrix, CablePhysics, Obstacle, PlatformBody, Pose, Pulley, Robot, Vector3,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

/// 360 poses inside the paper's box, tilted a little.
fn poses() -> Vec<Pose> {
    let mut out = Vec::new();
    for i in 0..12 {
        for j in 0..6 {
            for k in 0..5 {
                let p = Vector3::new(
                    -4.0 + 8.0 * i as f64 / 11.0,
                    -1.5 + 3.0 * j as f64 / 5.0,
                    0.2 + 2.0 * k as f64 / 4.0,
                );
                out.push(Pose::from_rpy(p, 0.05, -0.05, 0.1));
            }
        }
    }
    out
}

fn with_pulleys() -> Robot {
    let mut spec = scaled_cogiro().spec().clone();
    spec.pulleys = vec![
        Some(Pulley {
            radius: 0.1,
            axis: Vector3::new(0.0, 0.0, 1.0),
        });
        8
    ];
    Robot::new(spec).expect("a valid robot")
}

fn bench(c: &mut Criterion) {
    let poses = poses();
    let mut group = c.benchmark_group("wrench-matrix");
    for (name, robot) in [("fixed", scaled_cogiro()), ("pulleys", with_pulleys())] {
        group.bench_function(format!("{name} {} poses", poses.len()), |b| {
            b.iter(|| {
                for pose in &poses {
                    black_box(wrench_matrix(&robot, black_box(pose)).ok());
                }
            })
        });
    }
    group.finish();
    let robot = scaled_cogiro();
    let (tensions, ea) = ([40.0; 8], [1.0e4; 8]);
    c.bench_function(
        format!("stiffness eigenvalues {} poses", poses.len()).as_str(),
        |b| {
            b.iter(|| {
                for pose in &poses {
                    let k = stiffness_matrix(&robot, black_box(pose), &tensions, &ea);
                    black_box(k.ok().map(|k| smallest_stiffness(&k)));
                }
            })
        },
    );
    let mut spec = robot.spec().clone();
    spec.cables = Some(cogiro_steel_cables(8));
    let steel = Robot::new(spec).unwrap();
    let geometry: Vec<CablePhysics> = poses
        .iter()
        .map(|p| CablePhysics::at(&steel, p).unwrap().unwrap())
        .collect();
    c.bench_function(
        format!("cable stiffness at a pose's geometry {} poses", poses.len()).as_str(),
        |b| {
            b.iter(|| {
                for g in &geometry {
                    black_box(g.stiffness(black_box(&tensions)));
                }
            })
        },
    );
    c.bench_function(
        format!("cable physics outputs {} poses", poses.len()).as_str(),
        |b| {
            b.iter(|| {
                for g in &geometry {
                    black_box(g.outputs(black_box(&tensions)));
                }
            })
        },
    );
    c.bench_function(
        format!("cable-cable clearance {} poses", poses.len()).as_str(),
        |b| {
            b.iter(|| {
                for pose in &poses {
                    let segments = cable_segments(&robot, black_box(pose)).unwrap();
                    black_box(cable_clearance(&segments, 10.0));
                }
            })
        },
    );
    // Every interference measure: the paper robot with its attachments' hull as the body and
    // a 1 m cube on the floor (experiments/workspaces.yaml).
    let mut spec = scaled_cogiro().spec().clone();
    spec.body = Some(PlatformBody::new(spec.attachments.clone()).unwrap());
    spec.obstacles = vec![Obstacle {
        min: Vector3::new(-0.5, -0.5, 0.0),
        max: Vector3::new(0.5, 0.5, 1.0),
    }];
    let solid = Robot::new(spec).unwrap();
    let model = InterferenceModel::new(&solid);
    c.bench_function(
        format!("interference measures {} poses", poses.len()).as_str(),
        |b| {
            b.iter(|| {
                for pose in &poses {
                    black_box(model.at(&solid, black_box(pose)).unwrap());
                }
            })
        },
    );
    let span = Span {
        horizontal: 5.0,
        rise: 2.0,
        weight_per_length: 0.064,
        axial_stiffness: 85_342.0,
    };
    c.bench_function("catenary one cable", |b| {
        b.iter(|| black_box(solve(black_box(&span), black_box(40.0))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
