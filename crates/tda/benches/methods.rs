//! Criterion benchmarks per method family on a fixed, seeded set of paper-robot poses
//! (both solver paths), plus the per-pose factorization and the static-workspace test.
//! Run with `cargo bench -p cablebench-tda`.

use cablebench_model::{presets::scaled_cogiro, required_wrench, wrench_matrix, Pose, Vector3};
use cablebench_tda::{
    build_method, static_workspace, FeasibilityPath, ParamMap, ParamValue, Problem,
    DEFAULT_TOLERANCE,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn poses() -> Vec<Pose> {
    // A deterministic lattice over the central part of the paper's box.
    let mut out = Vec::new();
    for i in 0..8 {
        for j in 0..4 {
            for k in 0..2 {
                out.push(Pose::at(Vector3::new(
                    -3.0 + 0.8 * i as f64,
                    -1.2 + 0.8 * j as f64,
                    0.5 + 1.0 * k as f64,
                )));
            }
        }
    }
    out
}

fn problems() -> Vec<Problem> {
    let robot = scaled_cogiro();
    poses()
        .iter()
        .map(|pose| {
            let w = wrench_matrix(&robot, pose).expect("valid pose");
            Problem::new(
                w,
                required_wrench(&robot, pose),
                robot.tension_min(),
                robot.tension_max(),
                DEFAULT_TOLERANCE,
            )
            .expect("valid problem")
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = scaled_cogiro();
    let poses = poses();
    c.bench_function("factorize/paper-robot", |b| {
        b.iter(|| {
            for pose in &poses {
                let w = wrench_matrix(&robot, pose).expect("valid pose");
                black_box(
                    Problem::new(
                        w,
                        required_wrench(&robot, pose),
                        robot.tension_min(),
                        robot.tension_max(),
                        DEFAULT_TOLERANCE,
                    )
                    .ok(),
                );
            }
        })
    });
    let problems = problems();
    for path in [FeasibilityPath::Auto, FeasibilityPath::General] {
        c.bench_function(&format!("static-workspace/{path:?}"), |b| {
            b.iter(|| {
                problems
                    .iter()
                    .map(|p| static_workspace(p, path).feasible() as u32)
                    .sum::<u32>()
            })
        });
    }
    let variants = [
        ("2", "none", "zero"),
        ("3", "none", "zero"),
        ("1000", "none", "zero"),
        ("inf", "none", "zero"),
        ("3", "lower", "mid"),
        ("inf", "lower", "mid"),
    ];
    for (p, constraint, reference) in variants {
        for solver in ["auto", "general"] {
            let mut params = ParamMap::new();
            let value = p
                .parse::<f64>()
                .map(ParamValue::Number)
                .unwrap_or(ParamValue::Text(p.into()));
            params.insert("p".into(), value);
            params.insert("constraint".into(), ParamValue::Text(constraint.into()));
            params.insert("reference".into(), ParamValue::Text(reference.into()));
            params.insert("solver".into(), ParamValue::Text(solver.into()));
            let method = build_method("pnorm", &params).expect("valid variant");
            let mut group = c.benchmark_group(method.id().to_string());
            group.sample_size(if solver == "general" { 10 } else { 50 });
            group.bench_function(format!("{} poses", problems.len()), |b| {
                b.iter(|| {
                    problems
                        .iter()
                        .map(|p| method.solve(p).iterations)
                        .sum::<u32>()
                })
            });
            group.finish();
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
