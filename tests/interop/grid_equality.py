"""Equality filters on grid coordinates, through DuckDB, pyarrow and polars.

Usage: python grid_equality.py RESULTS_DIR (a run of tests/fixtures/good/decimal-grid.yaml)

Every coordinate of a colon grid with the 75 mm step must be the double nearest the decimal
min + i * step, so `WHERE z = 0.075` (the literal a user types) finds every pose of that level:
the axis lengths are 13 (x), 49 (y) and 11 (z), and the grid has two methods' rows per pose
(static-workspace and one p-norm). Exits non-zero with every mismatch listed.
"""

import sys
from decimal import Decimal
from pathlib import Path

import duckdb
import polars as pl
import pyarrow.dataset as ds

NX, NY, NZ, METHODS = 13, 49, 11, 2


def main(results: Path) -> int:
    poses = str(results / "poses.parquet")
    failures = []
    con = duckdb.connect()
    # Each level of each axis, as the decimal literal min + i * step.
    axes = {
        "x": (Decimal("-0.45"), NX, NY * NZ),
        "y": (Decimal("-1.8"), NY, NX * NZ),
        "z": (Decimal("0.0"), NZ, NX * NY),
    }
    step = Decimal("0.075")
    for axis, (lo, n, per_level) in axes.items():
        for i in range(n):
            literal = str(lo + i * step)
            want = per_level * METHODS
            got = con.execute(
                f"SELECT count(*) FROM read_parquet('{poses}') WHERE {axis} = {literal}"
            ).fetchone()[0]
            if got != want:
                failures.append(f"duckdb: {axis} = {literal}: {got} rows, expected {want}")
            got = ds.dataset(poses).count_rows(filter=ds.field(axis) == float(literal))
            if got != want:
                failures.append(f"pyarrow: {axis} = {literal}: {got} rows, expected {want}")
            got = pl.scan_parquet(poses).filter(pl.col(axis) == float(literal)).select(pl.len()).collect().item()
            if got != want:
                failures.append(f"polars: {axis} = {literal}: {got} rows, expected {want}")
    for f in failures:
        print(f, file=sys.stderr)
    print(f"decimal grid: {len(failures)} mismatches")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
