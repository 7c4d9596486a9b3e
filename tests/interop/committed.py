"""Reads every committed results/*/summary.parquet with pyarrow and polars and checks its schema.

Usage: python committed.py RESULTS_ROOT

Each summary must have the `family` and `label` columns, one typed column per parameter of the
families its manifest declares (numbers as double, words as string, nulls where a family lacks
the parameter), no NaN (missing values are nulls), and read identically in both readers.
"""

import json
import math
import sys
from pathlib import Path

import polars as pl
import pyarrow as pa
import pyarrow.parquet as pq


def main(root: Path) -> int:
    failures = []
    folders = sorted(p.parent for p in root.glob("*/summary.parquet"))
    for folder in folders:
        table = pq.read_table(folder / "summary.parquet")
        manifest = json.loads((folder / "manifest.json").read_text())
        names = table.column_names
        for column in ["robot", "pose_set", "method", "family", "label", "poses",
                       "admissible_poses", "admissible_percent", "mean_mu"]:
            if column not in names:
                failures.append(f"{folder.name}: no column {column}")
        families = {f["name"]: f for f in manifest["families"]}
        for family in families.values():
            for param in family["params"]:
                if param["name"] not in names:
                    failures.append(f"{folder.name}: no column for parameter {param['name']}")
                    continue
                kind = table.schema.field(param["name"]).type
                ok = pa.types.is_floating(kind) if param["kind"] == "number" else (
                    pa.types.is_string(kind) or pa.types.is_large_string(kind))
                if not ok:
                    failures.append(f"{folder.name}: parameter {param['name']} has type {kind}")
        rows = table.to_pylist()
        for row in rows:
            fam = families.get(row["family"])
            if fam is None:
                failures.append(f"{folder.name}: family {row['family']!r} not in the manifest")
                continue
            declared = {p["name"] for p in fam["params"]}
            for param in {p["name"] for f in families.values() for p in f["params"]}:
                if param in names and (row[param] is None) == (param in declared):
                    failures.append(f"{folder.name}: {row['method']} {param} = {row[param]!r}")
            for key, value in row.items():
                if isinstance(value, float) and math.isnan(value):
                    failures.append(f"{folder.name}: {row['method']} {key} is NaN")
        if pl.read_parquet(folder / "summary.parquet").to_dicts() != rows:
            failures.append(f"{folder.name}: polars and pyarrow read different values")
    for f in failures:
        print("FAIL", f)
    print(f"committed summaries: {len(folders)} folders; {len(failures)} failure(s)")
    return 1 if failures or not folders else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
