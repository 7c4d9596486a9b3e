//! The hull by ray bisection against the grid it replaces, on the paper robot's static
//! workspace: the 75 mm box solved pose by pose (204,918 poses, as a run solves them, without
//! writing) and the hull clipped to the same box's cells: 642 rays (3 subdivisions) with 10
//! bisection steps, and 2,562 rays (4) with 6, the hull whose volume `tests/hull.rs` holds
//! within 1 % of this grid's. The ratio of the medians is the hull's speed-up.

use cablebench_runner::{execute_batches, solve_hulls, thread_pool};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

/// The paper robot, its 75 mm box and a hull of `subdivisions` and `depth`, with the
/// static-workspace test as the only method.
fn plan(dir: &Path, subdivisions: u32, depth: u32) -> cablebench_experiment::Plan {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/robots");
    let text = format!(
        "version: 1
name: hull-bench
robots:
  - {{id: paper, file: {robots}/cogiro-scaled.yaml}}
pose_sets:
  - {{name: grid, kind: box, x: {{min: -4.6, max: 4.6}}, y: {{min: -1.8, max: 1.8}}, z: {{min: 0.0, max: 2.5}}, step: 0.075}}
  - {{name: hull, kind: hull, within: grid, center: [0, 0, 1.25], subdivisions: {subdivisions}, depth: {depth}}}
methods:
  - {{family: pnorm, p: 2, constraint: none, reference: zero}}
",
        robots = robots.display()
    );
    let file = dir.join(format!("hull-{subdivisions}-{depth}.yaml"));
    std::fs::write(&file, text).expect("the temporary folder is writable");
    cablebench_experiment::load(&file)
        .expect("the bench's experiment is valid")
        .restricted(&[], &[], &["static-workspace".to_string()])
        .expect("the plan has the static-workspace test")
}

fn hull_against_grid(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let pool = thread_pool(1).expect("one worker");
    let mut group = c.benchmark_group("static workspace of the paper robot, 1 thread");
    group.sample_size(10);
    let grid = plan(dir.path(), 3, 10);
    group.bench_function("75 mm grid (204,918 poses)", |b| {
        b.iter(|| {
            let mut admitted = 0usize;
            execute_batches(&grid, &pool, false, 4096, |batch| {
                admitted += batch.rows.admissible.iter().filter(|&&a| a).count();
                Ok::<(), ()>(())
            })
            .expect("the sink never fails");
            admitted
        })
    });
    for (subdivisions, depth) in [(3, 10), (4, 6)] {
        let hull = plan(dir.path(), subdivisions, depth);
        let rays = cablebench_results::hull::ray_count(subdivisions);
        group.bench_function(format!("hull, {rays} rays, depth {depth}"), |b| {
            b.iter(|| solve_hulls(&hull, &pool).len())
        });
    }
    group.finish();
}

criterion_group!(benches, hull_against_grid);
criterion_main!(benches);
