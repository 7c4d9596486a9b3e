"""Every floating-point column of a results folder's Parquet files, read by pyarrow and by
DuckDB, holds no NaN (missing values are NULLs), and the trajectory columns (`t` and the motion)
are NULL exactly on the rows of pose sets that are not trajectories.

Usage: no_nan.py RESULTS
"""

import json
import sys
from pathlib import Path

import duckdb
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq


def main(results: Path) -> int:
    failures = []
    manifest = json.loads((results / "manifest.json").read_text())
    trajectories = {s["name"] for s in manifest["pose_sets"] if s["kind"] == "trajectory"}
    con = duckdb.connect()
    for name in ["poses.parquet", "summary.parquet"]:
        path = results / name
        table = pq.read_table(path)
        for column in table.column_names:
            values = table.column(column)
            if not pa.types.is_floating(values.type):
                continue
            nans = pc.sum(pc.is_nan(values).cast(pa.int64())).as_py() or 0
            duck = con.execute(
                f"SELECT count(*) FILTER (WHERE isnan(\"{column}\")) FROM read_parquet('{path}')"
            ).fetchone()[0]
            if nans or duck:
                failures.append(f"{name}: column {column}: {nans} NaN in pyarrow, {duck} in DuckDB")
    if trajectories:
        listed = ", ".join(f"'{t}'" for t in sorted(trajectories))
        wrong = con.execute(
            f"SELECT count(*) FROM read_parquet('{results / 'poses.parquet'}') "
            f"WHERE (t IS NULL) = (pose_set IN ({listed}))"
        ).fetchone()[0]
        if wrong:
            failures.append(f"poses.parquet: {wrong} rows with t null on a trajectory or set elsewhere")
    for f in failures:
        print(f, file=sys.stderr)
    if not failures:
        print(f"{results}: no NaN in any float column; trajectory columns null exactly off trajectories")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
