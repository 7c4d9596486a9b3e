//! Criterion benchmarks of what every 8-cable pose pays before and around its methods, stage
//! by stage, as the runner pays it ([`cablebench_tda::workloads::fixed_cost`], which the
//! instruction-count gate also counts, as `pose-rebuild` and `pose-fixed-cost`): groups of
//! `LANES` consecutive poses of the paper box rebuilt into the same `LANES` problems. Each
//! benchmark adds one stage to the previous one, so the difference of two consecutive medians
//! is that stage's cost: W side by side, the rebuilt problems (checks, the factorization side
//! by side, the 8-cable arrays), the static-workspace test (every run runs it at every pose),
//! the unconstrained 2-norm (the cheapest method), and both rows judged as the runner stores
//! them. The allocator is the binary's (mimalloc): every solve allocates its answer, and the
//! allocator's cost is part of a pose's. Run with
//! `cargo bench -p cablebench-tda --bench fixed_cost`.

use cablebench_tda::workloads::{fixed_cost, paper_poses, FixedCostStage};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    // 4,096 poses, z fastest as in a grid's batch.
    let poses = paper_poses(32, 16, 8);
    let mut group = c.benchmark_group("fixed-cost");
    group.sample_size(40);
    for stage in FixedCostStage::ALL {
        group.bench_function(format!("{stage:?}, {} poses", poses.len()), |b| {
            b.iter(|| black_box(fixed_cost(&poses, stage)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
