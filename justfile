# cablebench tasks. `just --list` shows them. Each recipe is a plain cargo command too.

# Run the paper's experiment (results/paper/).
reproduce-paper:
    cargo run --release -p cablebench -- run experiments/paper.yaml --force

# The test suite (what the README calls "the tests").
test:
    cargo test --workspace

# Exactly what CI runs.
ci:
    bash .ci/run

# Criterion benchmarks of every method family.
bench:
    cargo bench -p cablebench-tda
