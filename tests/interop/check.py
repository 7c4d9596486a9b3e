"""Reads a cablebench results folder with pyarrow, polars and DuckDB and checks every answer.

Usage: python check.py RESULTS_DIR

Ground truth is computed in memory from the whole table (pyarrow.compute on a table read without
filters, so no statistics or page index is consulted). Every reader then answers the same
filtered queries through its own filter pushdown, which does consult row-group statistics and the
page index; each answer must equal the ground truth. The per-method counts and mean mu of
summary.parquet (written by cablebench's own code) must equal what the readers compute from
poses.parquet. Exits non-zero with every mismatch listed.
"""

import math
import sys
from pathlib import Path

import duckdb
import polars as pl
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.dataset as ds
import pyarrow.parquet as pq

# Relative tolerance on mean mu: summary.parquet sums in pose order, SQL in its own order.
MU_RTOL = 1e-9

failures: list[str] = []


def check(what: str, got, expected) -> None:
    if got != expected:
        failures.append(f"{what}: got {got!r}, expected {expected!r}")


def as_plain_strings(table: pa.Table) -> pa.Table:
    fields = [
        pa.field(f.name, pa.string()) if pa.types.is_string_view(f.type) else f
        for f in table.schema
    ]
    return table.cast(pa.schema(fields))


def main(results: Path) -> int:
    poses_path = results / "poses.parquet"
    summary_path = results / "summary.parquet"
    # Strings are stored with Arrow's string_view type; compute kernels want plain strings.
    poses = as_plain_strings(pq.read_table(poses_path))
    summary = as_plain_strings(pq.read_table(summary_path))
    meta = pq.ParquetFile(poses_path).metadata
    if meta.num_row_groups < 2:
        failures.append(f"poses.parquet has {meta.num_row_groups} row group(s); the test needs several")
    n = poses.num_rows
    names = poses.column_names
    tensions = [c for c in names if c.startswith("tension_")]

    # No NaN anywhere: missing values are NULLs.
    for name in names:
        col = poses.column(name)
        if pa.types.is_floating(col.type):
            nans = pc.sum(pc.is_nan(col).cast(pa.int64())).as_py() or 0
            check(f"NaN values in poses.{name}", nans, 0)

    # (description, DuckDB SQL predicate, polars expression, pyarrow expression, truth mask)
    first_method = summary.column("method")[1].as_py()
    filters = [
        ("pose_set = 'grid' (string)", "pose_set = 'grid'", pl.col("pose_set") == "grid",
         ds.field("pose_set") == "grid", pc.equal(poses["pose_set"], "grid")),
        ("robot = 'cogiro-7' (string)", "robot = 'cogiro-7'", pl.col("robot") == "cogiro-7",
         ds.field("robot") == "cogiro-7", pc.equal(poses["robot"], "cogiro-7")),
        (f"method = '{first_method}' (string)", f"method = '{first_method}'",
         pl.col("method") == first_method, ds.field("method") == first_method,
         pc.equal(poses["method"], first_method)),
        ("status = 'solved' (string)", "status = 'solved'", pl.col("status") == "solved",
         ds.field("status") == "solved", pc.equal(poses["status"], "solved")),
        ("status = 'infeasible' (string)", "status = 'infeasible'", pl.col("status") == "infeasible",
         ds.field("status") == "infeasible", pc.equal(poses["status"], "infeasible")),
        ("admissible (boolean)", "admissible", pl.col("admissible"), ds.field("admissible"),
         poses["admissible"]),
        ("NOT admissible (boolean)", "NOT admissible", ~pl.col("admissible"), ~ds.field("admissible"),
         pc.invert(poses["admissible"])),
        ("pose_id = 0 (uint32)", "pose_id = 0", pl.col("pose_id") == 0, ds.field("pose_id") == 0,
         pc.equal(poses["pose_id"], 0)),
        ("pose_id > 100 (uint32)", "pose_id > 100", pl.col("pose_id") > 100, ds.field("pose_id") > 100,
         pc.greater(poses["pose_id"], 100)),
        ("x > 0 (float64)", "x > 0", pl.col("x") > 0, ds.field("x") > 0, pc.greater(poses["x"], 0.0)),
        ("z = 1.0 (float64)", "z = 1.0", pl.col("z") == 1.0, ds.field("z") == 1.0, pc.equal(poses["z"], 1.0)),
        ("yaw > 0.1 (float64)", "yaw > 0.1", pl.col("yaw") > 0.1, ds.field("yaw") > 0.1,
         pc.greater(poses["yaw"], 0.1)),
        ("iterations >= 1 (uint32)", "iterations >= 1", pl.col("iterations") >= 1,
         ds.field("iterations") >= 1, pc.greater_equal(poses["iterations"], 1)),
        ("time_ns > 0 (uint64)", "time_ns > 0", pl.col("time_ns") > 0, ds.field("time_ns") > 0,
         pc.greater(poses["time_ns"], 0)),
        ("mu < 95 (nullable float64)", "mu < 95", pl.col("mu") < 95, ds.field("mu") < 95,
         pc.less(poses["mu"], 95.0)),
        ("mu IS NULL", "mu IS NULL", pl.col("mu").is_null(), ds.field("mu").is_null(),
         pc.is_null(poses["mu"])),
        ("tension_1 > 10 (nullable float64)", "tension_1 > 10", pl.col("tension_1") > 10,
         ds.field("tension_1") > 10, pc.greater(poses["tension_1"], 10.0)),
        (f"{tensions[-1]} IS NULL", f"{tensions[-1]} IS NULL", pl.col(tensions[-1]).is_null(),
         ds.field(tensions[-1]).is_null(), pc.is_null(poses[tensions[-1]])),
        ("residual IS NOT NULL", "residual IS NOT NULL", pl.col("residual").is_not_null(),
         ds.field("residual").is_valid(), pc.is_valid(poses["residual"])),
    ]
    con = duckdb.connect()
    dataset = ds.dataset(poses_path, format="parquet", schema=poses.schema)
    nonzero = 0
    for what, sql, pl_expr, ds_expr, mask in filters:
        truth = pc.sum(pc.fill_null(mask, False).cast(pa.int64())).as_py() or 0
        nonzero += truth > 0
        got = con.execute(f"SELECT count(*) FROM '{poses_path}' WHERE {sql}").fetchone()[0]
        check(f"duckdb count where {what}", got, truth)
        got = pl.scan_parquet(poses_path).filter(pl_expr).select(pl.len()).collect().item()
        check(f"polars count where {what}", got, truth)
        got = dataset.count_rows(filter=ds_expr)
        check(f"pyarrow.dataset count where {what}", got, truth)
    if nonzero < len(filters) - 2:
        failures.append(f"only {nonzero} of {len(filters)} filters select any row: the fixture is too small")

    # The summary written by cablebench against what each reader computes from the poses.
    keys = ["robot", "pose_set", "method"]
    rows = summary.to_pylist()
    grouped = con.execute(
        f"SELECT robot, pose_set, method, count(*) AS poses, "
        f"count(*) FILTER (WHERE admissible) AS admissible, avg(mu) FILTER (WHERE admissible) AS mu "
        f"FROM '{poses_path}' GROUP BY ALL"
    ).fetchall()
    by_key = {tuple(r[:3]): r[3:] for r in grouped}
    check("duckdb groups", len(by_key), len(rows))
    for r in rows:
        key = tuple(r[k] for k in keys)
        where = " AND ".join(f"{k} = '{v}'" for k, v in zip(keys, key))
        duck_adm = con.execute(f"SELECT count(*) FROM '{poses_path}' WHERE admissible AND {where}").fetchone()[0]
        check(f"duckdb admissible where {where}", duck_adm, r["admissible_poses"])
        polars_adm = (
            pl.scan_parquet(poses_path)
            .filter((pl.col("robot") == key[0]) & (pl.col("pose_set") == key[1])
                    & (pl.col("method") == key[2]) & pl.col("admissible"))
            .select(pl.len()).collect().item()
        )
        check(f"polars admissible where {where}", polars_adm, r["admissible_poses"])
        poses_count, _, mu = by_key.get(key, (None, None, None))
        check(f"duckdb poses of {key}", poses_count, r["poses"])
        expected_mu = r["mean_mu"]
        if key[2] == "static-workspace" or r["admissible_poses"] == 0:
            check(f"summary mean_mu of {key} is NULL", expected_mu, None)
        elif mu is None or expected_mu is None or not math.isclose(mu, expected_mu, rel_tol=MU_RTOL):
            failures.append(f"mean mu of {key}: duckdb {mu!r}, summary {expected_mu!r}")
        # The summary itself, filtered through DuckDB.
        got = con.execute(f"SELECT admissible_poses FROM '{summary_path}' WHERE {where}").fetchall()
        check(f"duckdb summary row where {where}", got, [(r["admissible_poses"],)])
    # polars reads the summary with the same values as pyarrow.
    check("polars summary", pl.read_parquet(summary_path).to_dicts(), rows)

    # SQL aggregates over nullable columns are numbers, not NaN.
    avg_mu = con.execute(f"SELECT avg(mu) FROM '{poses_path}'").fetchone()[0]
    if avg_mu is None or math.isnan(avg_mu):
        failures.append(f"duckdb avg(mu) over all rows is {avg_mu!r}")

    for f in failures:
        print("FAIL", f)
    print(f"interop: {len(filters)} filters x 3 readers, {len(rows)} summary rows; "
          f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
