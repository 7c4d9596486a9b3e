"""The compact outputs of a run read by DuckDB, pyarrow and polars: a run that wrote both
`poses.parquet` (every row) and `admissibility.parquet` (one row per pose, one Boolean column per
method) must agree pose by pose; `profile.parquet` must equal the per-z counts of the poses; the
summary's μ statistics must equal DuckDB's over the admissible rows (min, median, max exactly,
p95 as the value of rank floor(0.95 (k - 1))).

Usage: compact.py RESULTS
"""

import json
import sys
from pathlib import Path

import duckdb
import polars as pl
import pyarrow.parquet as pq


def main(results: Path) -> int:
    failures = []
    manifest = json.loads((results / "manifest.json").read_text())
    methods = [m["id"] for m in manifest["methods"]]
    poses = results / "poses.parquet"
    compact = results / "admissibility.parquet"
    profile = results / "profile.parquet"
    summary = results / "summary.parquet"
    con = duckdb.connect()

    def check(what, got, want):
        if got != want:
            failures.append(f"{what}: got {got!r}, want {want!r}")

    # One row per pose, the same count in every reader.
    rows = con.execute(f"SELECT count(*) FROM '{compact}'").fetchone()[0]
    check("admissibility rows (duckdb)", rows, manifest["poses"])
    check("admissibility rows (pyarrow)", pq.read_table(compact).num_rows, rows)
    check("admissibility rows (polars)", pl.read_parquet(compact).height, rows)
    for m in methods:
        # Pose by pose: the compact bit against the row's admissible column.
        wrong = con.execute(
            f"""SELECT count(*) FROM '{compact}' c JOIN '{poses}' p
                USING (robot, pose_set, pose_id)
                WHERE p.method = ? AND (c."{m}" IS DISTINCT FROM p.admissible
                   OR c.x IS DISTINCT FROM p.x OR c.yaw IS DISTINCT FROM p.yaw)""",
            [m],
        ).fetchone()[0]
        check(f"poses where {m}'s compact bit or coordinates differ", wrong, 0)
        arrow = sum(v.as_py() for v in pq.read_table(compact, columns=[m]).column(m))
        polars = int(pl.read_parquet(compact, columns=[m])[m].sum())
        duck = con.execute(f"SELECT count(*) FROM '{poses}' WHERE method = ? AND admissible", [m]).fetchone()[0]
        check(f"{m} admissible poses (pyarrow, polars)", (arrow, polars), (duck, duck))
    # The profile: per robot x pose set x method x z, from the rows.
    wrong = con.execute(
        f"""SELECT count(*) FROM '{profile}' f FULL JOIN (
                SELECT robot, pose_set, method, z, count(*) AS n, count(*) FILTER (admissible) AS a
                FROM '{poses}' WHERE pose_set IN (SELECT DISTINCT pose_set FROM '{profile}')
                GROUP BY ALL) g USING (robot, pose_set, method, z)
            WHERE f.poses IS DISTINCT FROM g.n OR f.admissible_poses IS DISTINCT FROM g.a"""
    ).fetchone()[0]
    check("profile rows differing from the poses' counts", wrong, 0)
    # The histograms: each row's mu values counted once, every value inside one of its buckets
    # (edges compared with a relative slack of 1e-12: they are powers computed apart).
    histograms = results / "histograms.parquet"
    wrong = con.execute(
        f"""SELECT count(*) FROM (
                SELECT robot, pose_set, method, count(*) AS n FROM '{poses}'
                WHERE admissible AND mu IS NOT NULL AND method != 'static-workspace' GROUP BY ALL) v
            FULL JOIN (
                SELECT robot, pose_set, method, sum(count) AS n FROM '{histograms}'
                WHERE quantity = 'mu' GROUP BY ALL) h USING (robot, pose_set, method)
            WHERE v.n IS DISTINCT FROM h.n"""
    ).fetchone()[0]
    check("rows whose mu histogram does not count their admissible poses", wrong, 0)
    outside = con.execute(
        f"""SELECT count(*) FROM '{poses}' p
            WHERE admissible AND mu IS NOT NULL AND method != 'static-workspace' AND NOT EXISTS (
                SELECT 1 FROM '{histograms}' h
                WHERE h.robot = p.robot AND h.pose_set = p.pose_set AND h.method = p.method
                  AND h.quantity = 'mu'
                  AND p.mu BETWEEN h.lower * (1 - 1e-12) AND h.upper * (1 + 1e-12))"""
    ).fetchone()[0]
    check("mu values outside every bucket of their histogram", outside, 0)
    # The mu statistics.
    stats = con.execute(
        f"""SELECT s.robot, s.pose_set, s.method, s.mu_min, s.mu_median, s.mu_p95, s.mu_max,
                   g.lo, g.med, g.p95, g.hi
            FROM '{summary}' s LEFT JOIN (
                SELECT robot, pose_set, method, min(mu) AS lo, median(mu) AS med,
                       max(mu) AS hi,
                       list_sort(list(mu))[1 + floor(0.95 * (count(*) - 1))::BIGINT] AS p95
                FROM '{poses}' WHERE admissible AND mu IS NOT NULL AND method != 'static-workspace'
                GROUP BY ALL) g USING (robot, pose_set, method)"""
    ).fetchall()
    compared = 0
    for r in stats:
        key, ours, theirs = r[:3], r[3:7], r[7:11]
        if theirs[0] is None:
            check(f"mu statistics of {key} (no admissible mu)", ours, (None,) * 4)
            continue
        check(f"mu min, max of {key}", (ours[0], ours[3]), (theirs[0], theirs[3]))
        check(f"mu p95 of {key}", ours[2], theirs[2])
        if abs(ours[1] - theirs[1]) > 1e-12 * abs(theirs[1]):
            failures.append(f"mu median of {key}: summary {ours[1]!r}, duckdb {theirs[1]!r}")
        compared += 1
    if compared == 0:
        failures.append("no summary row with mu statistics")
    for f in failures:
        print(f, file=sys.stderr)
    if not failures:
        print(f"{results}: admissibility.parquet ({rows} poses x {len(methods)} methods), profile, histograms and "
              f"mu statistics of {compared} rows agree with poses.parquet in DuckDB, pyarrow and polars")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
