# cablebench tasks. `just --list` shows them. Each recipe is a plain cargo command too.

# Run the paper's experiment and write its report (results/paper/, reports/paper/).
reproduce-paper:
    cargo run --release -p cablebench -- reproduce-paper

# Run any experiment and its report: `just experiment experiments/seven-cables.yaml`.
experiment FILE:
    cargo run --release -p cablebench -- run {{FILE}} --force
    cargo run --release -p cablebench -- report results/$(basename {{FILE}} .yaml)

# The test suite (what the README calls "the tests"), in the release profile shared with
# reproduce-paper.
test:
    cargo test --workspace --release

# Our Parquet files read with pinned pyarrow, polars and DuckDB.
interop:
    bash .ci/interop

# Exactly what CI runs.
ci:
    bash .ci/run

# Criterion benchmarks of every method family.
bench:
    cargo bench -p cablebench-tda

# Instruction-count regression gate, as in CI.
perf-gate:
    bash .ci/perf-gate

# Refresh the committed instruction-count baseline after an intended change.
perf-baseline:
    bash .ci/perf-gate --update

# Measure the gate's instruction counts at the commits not yet in .ci/perf-history.tsv.
perf-history:
    bash .ci/perf-history

# Draw the instruction-count history (reports/performance/).
perf-report:
    cargo run --release -p cablebench -- perf-report

# Whole-experiment throughput (poses/s and solves/s), no files written.
bench-run FILE="experiments/paper.yaml":
    cargo run --release -p cablebench -- bench {{FILE}} --repeat 3

# The whole run stage, Parquet writing included, to a scratch folder.
bench-write FILE="experiments/paper.yaml":
    cargo run --release -p cablebench -- bench {{FILE}} --repeat 3 --write

# cablebench beside a vectorized NumPy script on the paper grid's 2-norm, one thread each.
compare-numpy:
    bash bench/numpy/compare

# The paper's whole run stage, this build beside an older commit's (default 8877b4a).
side-by-side COMMIT="8877b4a":
    bash bench/side-by-side {{COMMIT}}

# The external-methods experiment: builds the example plugins (C, and a NumPy venv), runs the
# experiment and draws its report.
external-methods:
    bash plugins/setup
    cargo run --release -p cablebench -- run experiments/external-methods.yaml --force
    cargo run --release -p cablebench -- report results/external-methods
