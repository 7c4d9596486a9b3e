//! The external-method protocol's round trip per pose, in batches of 4096 poses of the paper
//! robot: the C example plugin (`plugins/c/p2.c`, built here with `cc`) through the `external`
//! family, so what is timed is encoding the batch, both pipes, the plugin's own 2-norm solve
//! and decoding its answer (goal: ≤ 2 µs per pose). Criterion reports it per pose (one
//! element). Run with `cargo bench -p cablebench-tda --bench plugin`.

use cablebench_tda::workloads::{paper_poses, paper_problems};
use cablebench_tda::{build_method, ParamMap, ParamValue, Problem};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use std::path::Path;

/// Poses per batch, the family's default.
const BATCH: usize = 4096;

fn bench(c: &mut Criterion) {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let binary = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cablebench-bench-p2-c");
    let built = std::process::Command::new("cc")
        .args(["-O2", "-o"])
        .arg(&binary)
        .arg(repo.join("plugins/c/p2.c"))
        .arg("-lm")
        .status()
        .expect("a C compiler (cc) builds the example plugin");
    assert!(built.success());
    let text = |t: &str| ParamValue::Text(t.into());
    let method = build_method(
        "external",
        &ParamMap::from([
            ("name".to_string(), text("c-p2")),
            (
                "command".to_string(),
                text(&format!("'{}'", binary.display())),
            ),
        ]),
    )
    .unwrap();
    let lattice = paper_problems(&paper_poses(16, 16, 16));
    let problems: Vec<&Problem> = lattice.iter().cycle().take(BATCH).collect();
    let ids: Vec<u64> = (0..BATCH as u64).collect();
    let mut group = c.benchmark_group("plugin-round-trip");
    group.throughput(Throughput::Elements(BATCH as u64));
    group.sample_size(20);
    group.bench_function("c-p2, batches of 4096 poses", |b| {
        b.iter(|| black_box(method.solve_batch(&problems, &ids)))
    });
    group.finish();
    assert!(method.notes().is_empty(), "{:?}", method.notes());
}

criterion_group!(benches, bench);
criterion_main!(benches);
