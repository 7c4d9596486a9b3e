//! Criterion benchmarks per method family on the fixed pose lattice (the paper robot, or the
//! robot a workload's prefix names) shared with the instruction-count gate
//! (`cablebench_tda::workloads`). Run with `cargo bench -p cablebench-tda`.

use cablebench_tda::workloads::{is_general, paper_poses, run, workload_problems, WORKLOADS};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let poses = paper_poses(12, 6, 5);
    let small_poses = paper_poses(4, 3, 2);
    for (name, _) in WORKLOADS {
        let poses = if is_general(name) {
            &small_poses
        } else {
            &poses
        };
        let problems = workload_problems(name, poses);
        let mut group = c.benchmark_group(*name);
        group.sample_size(if is_general(name) { 10 } else { 30 });
        group.bench_function(format!("{} poses", poses.len()), |b| {
            b.iter(|| black_box(run(name, poses, &problems)))
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
