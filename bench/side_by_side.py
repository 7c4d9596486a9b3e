"""The rounds of bench/side-by-side: an old and this build's `bench` of the paper, alternating.

Usage: python side_by_side.py OLD_COMMIT OLD_BIN OLD_TREE NEW_BIN NEW_TREE ROUNDS [RECORD]

Each binary runs in its own tree (its own experiments/paper.yaml). Wall times are read from
what `bench` prints (the old build may predate `--record`); this build's stage split comes from
its `--record`.
"""

import json
import re
import statistics
import subprocess
import sys
import tempfile
from datetime import datetime, timezone
from pathlib import Path

ARGS = ["bench", "experiments/paper.yaml", "--repeat", "3", "--write", "--threads", "2"]
RUN = re.compile(r"^\s*run \d+: ([0-9.]+) s wall", re.M)


def timed(binary, tree, extra=()):
    out = subprocess.run([binary, *ARGS, *extra], cwd=tree, check=True, capture_output=True,
                         text=True).stdout
    runs = [float(t) for t in RUN.findall(out)]
    return runs, statistics.median(runs)


def commit_of(tree):
    return subprocess.run(["git", "rev-parse", "--short=7", "HEAD"], cwd=tree, check=True,
                          capture_output=True, text=True).stdout.strip()


def main(old, old_bin, old_tree, new_bin, new_tree, rounds, record):
    rows = []
    for k in range(1, rounds + 1):
        old_runs, old_median = timed(old_bin, old_tree)
        with tempfile.TemporaryDirectory() as scratch:
            new_runs, new_median = timed(new_bin, new_tree, ["--record", scratch])
            (path,) = (Path(scratch) / "bench").glob("*.json")
            bench = json.loads(path.read_text())
        rows.append({"round": k, "old_seconds": old_median, "new_seconds": new_median,
                     "old_runs": old_runs, "new_runs": new_runs,
                     "new_stages": bench.get("stages", [])})
        print(f"round {k}: {old} {old_median:.2f} s, this build {new_median:.2f} s "
              f"({new_median / old_median - 1:+.0%})")
    old_m = statistics.median(r["old_seconds"] for r in rows)
    new_m = statistics.median(r["new_seconds"] for r in rows)
    stages = [s for r in rows for s in r["new_stages"]]
    split = {key: statistics.median(s[key] for s in stages)
             for key in ["summary_fold", "encode", "write", "hash", "summary_files"]} if stages else {}
    print(f"median of {rounds} rounds: {old} {old_m:.2f} s, this build {new_m:.2f} s "
          f"({new_m / old_m - 1:+.0%})")
    if split:
        print("this build's thread time beside solving (median): " +
              ", ".join(f"{k} {v:.2f} s" for k, v in split.items()))
    if record:
        Path(record).write_text(json.dumps({
            "old_commit": old, "new_commit": commit_of(new_tree), "command": " ".join(ARGS),
            "rounds": rows, "old_median_seconds": old_m, "new_median_seconds": new_m,
            "new_stage_medians": split, "cpu": bench.get("cpu"),
            "recorded": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        }, indent=2) + "\n")
        print(f"recorded -> {record}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5], int(sys.argv[6]),
         sys.argv[7] if len(sys.argv) > 7 else "")
