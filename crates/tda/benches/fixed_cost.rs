//! Criterion benchmarks of what every 8-cable pose pays before and around its methods, stage
//! by stage, as the runner pays it: groups of `LANES` consecutive poses of the paper box, each
//! group rebuilt into the same `LANES` problems (the runner's slots, so the data stays in
//! cache as it does in a run). Each benchmark adds one stage to the previous one, so the
//! difference of two consecutive medians is that stage's cost:
//! 1. W of the group side by side (`wrench_matrix_lanes`);
//! 2. the problems rebuilt (checks, the factorization side by side, the 8-cable arrays);
//! 3. the static-workspace test, which every run runs at every pose;
//! 4. the unconstrained 2-norm, the cheapest method;
//! 5. both rows judged as the runner stores them (`judge`).
//!
//! The allocator is the binary's (mimalloc): every solve allocates its answer, and the
//! allocator's cost is part of a pose's. Run with
//! `cargo bench -p cablebench-tda --bench fixed_cost`.

use cablebench_model::presets::scaled_cogiro;
use cablebench_model::{required_wrench, wrench_matrix_lanes, Pose, Robot, Vector6};
use cablebench_tda::workloads::{paper_methods, paper_poses, paper_problems};
use cablebench_tda::{
    build_method, judge, ParamMap, PoseInputs, Problem, Settings, Solution, TensionDistribution,
    LANES,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// How far through a pose's fixed cost a benchmark goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Stage {
    WrenchMatrix,
    Rebuilt,
    StaticTest,
    TwoNorm,
    Judged,
}

/// The methods of the last stages: the static-workspace test and the unconstrained 2-norm.
struct Methods {
    static_test: Box<dyn TensionDistribution>,
    two_norm: Box<dyn TensionDistribution>,
}

/// Runs `poses` through `stage`, group by group, in `slots`; returns a checksum.
fn run(
    robot: &Robot,
    poses: &[Pose],
    slots: &mut [Problem; LANES],
    methods: &Methods,
    stage: Stage,
) -> u64 {
    let (lo, hi) = (robot.tension_min(), robot.tension_max());
    let mut checksum = 0u64;
    for group in poses.chunks_exact(LANES) {
        let group: [&Pose; LANES] = std::array::from_fn(|l| &group[l]);
        let built = wrench_matrix_lanes(robot, group, slots.each_mut().map(|p| &mut p.w));
        checksum += built.iter().filter(|b| b.is_ok()).count() as u64;
        if stage == Stage::WrenchMatrix {
            continue;
        }
        let wrenches: [Vector6<f64>; LANES] = group.map(|pose| required_wrench(robot, pose));
        let inputs: [PoseInputs; LANES] = std::array::from_fn(|l| PoseInputs {
            wrench: wrenches[l],
            f_min: lo,
            f_max: hi,
        });
        let problems = slots.each_mut();
        let rebuilt = Problem::rebuild_lanes(problems, inputs, 1e-6, Settings::default());
        checksum += rebuilt.iter().filter(|b| b.is_ok()).count() as u64;
        if stage == Stage::Rebuilt {
            continue;
        }
        for problem in slots.iter_mut() {
            problem.share_results();
            checksum += rows(problem, methods, stage);
        }
    }
    checksum
}

/// The rows of one pose through `stage` (`StaticTest` or later).
fn rows(problem: &Problem, methods: &Methods, stage: Stage) -> u64 {
    let mut static_row = methods.static_test.solve(problem);
    let mut sum = u64::from(static_row.iterations);
    if stage >= Stage::TwoNorm {
        let mut two_norm: Solution = methods.two_norm.solve(problem);
        if stage >= Stage::Judged {
            let inside = judge(methods.static_test.as_ref(), problem, &mut static_row);
            let quality = judge(methods.two_norm.as_ref(), problem, &mut two_norm);
            sum += u64::from(inside.admissible) + u64::from(quality.admissible);
        }
        sum += u64::from(two_norm.iterations);
    }
    sum
}

fn bench(c: &mut Criterion) {
    let robot = scaled_cogiro();
    // 4,096 poses, z fastest as in a grid's batch.
    let poses = paper_poses(32, 16, 8);
    let methods = Methods {
        static_test: build_method("static-workspace", &ParamMap::new()).expect("registered"),
        two_norm: paper_methods().swap_remove(0),
    };
    assert!(methods.two_norm.describe().contains("||f||_2"));
    let first: Vec<Problem> = paper_problems(&poses[..LANES]);
    let mut slots: [Problem; LANES] = std::array::from_fn(|l| first[l].clone());
    let mut group = c.benchmark_group("fixed-cost");
    group.sample_size(40);
    for stage in [
        Stage::WrenchMatrix,
        Stage::Rebuilt,
        Stage::StaticTest,
        Stage::TwoNorm,
        Stage::Judged,
    ] {
        group.bench_function(format!("{stage:?}, {} poses", poses.len()), |b| {
            b.iter(|| black_box(run(&robot, &poses, &mut slots, &methods, stage)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
