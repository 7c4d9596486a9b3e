"""Compares a merged sharded run with an unsharded run of the same experiment, through DuckDB.

Usage: compare.py MERGED ONE

The merged summary must equal the one-machine summary in every column but the measured times,
and the shards' poses.parquet files, read as one dataset with a glob, must hold the same rows
(measured times aside) as the one-machine poses.parquet.
"""

import glob
import sys

import duckdb
import polars as pl
import pyarrow.dataset as ds

TIMING = {"median_ns", "p95_ns", "p99_ns", "max_ns", "warm_median_ns", "warm_p99_ns", "warm_max_ns",
          "time_ns", "warm_ns"}


def columns(con, source):
    return [r[0] for r in con.execute(f"DESCRIBE SELECT * FROM {source}").fetchall()]


def rows(con, source, order):
    cols = [c for c in columns(con, source) if c not in TIMING]
    listed = ", ".join(f'"{c}"' for c in cols)
    return cols, con.execute(f"SELECT {listed} FROM {source} ORDER BY {order}").fetchall()


def main():
    merged, one = sys.argv[1], sys.argv[2]
    con = duckdb.connect()
    failures = []
    for name, a, b, order in [
        ("summary", f"read_parquet('{merged}/summary.parquet')", f"read_parquet('{one}/summary.parquet')",
         "robot, pose_set, method"),
        ("poses", f"read_parquet('{merged}/shards/*/poses.parquet')", f"read_parquet('{one}/poses.parquet')",
         "robot, pose_set, pose_id, method"),
    ]:
        cols_a, rows_a = rows(con, a, order)
        cols_b, rows_b = rows(con, b, order)
        if cols_a != cols_b:
            failures.append(f"{name}: columns differ: {cols_a} vs {cols_b}")
        elif rows_a != rows_b:
            diff = sum(1 for x, y in zip(rows_a, rows_b) if x != y) + abs(len(rows_a) - len(rows_b))
            failures.append(f"{name}: {diff} of {len(rows_b)} rows differ")
        else:
            print(f"{name}: {len(rows_a)} rows x {len(cols_a)} columns equal (measured times aside)")
    # The sharded poses read as one dataset by pyarrow and polars too (the README's recipes).
    files = sorted(glob.glob(f"{merged}/shards/*/poses.parquet"))
    expected = con.execute(f"SELECT count(*) FROM read_parquet('{one}/poses.parquet')").fetchone()[0]
    arrow_rows = ds.dataset(files, format="parquet").count_rows()
    polars_rows = pl.scan_parquet(f"{merged}/shards/*/poses.parquet").select(pl.len()).collect().item()
    if arrow_rows != expected or polars_rows != expected:
        failures.append(f"sharded poses: pyarrow {arrow_rows}, polars {polars_rows} rows, expected {expected}")
    else:
        print(f"sharded poses: pyarrow and polars read {expected} rows as one dataset")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
