"""The rounds of bench/numpy/compare: cablebench and p2.py timed alternately on one machine.

Usage: python rounds.py CABLEBENCH EXPERIMENT ROUNDS SCRATCH [RECORD]

With RECORD, the rounds and their medians are written there as JSON
(reports/performance/numpy-p2.json is the record the README quotes; a test holds it).
"""

import json
import statistics
import subprocess
import sys
from datetime import datetime, timezone
from pathlib import Path

import pyarrow.parquet as pq


def cablebench_seconds(cli, experiment, scratch):
    """The median of 5 repetitions of `bench --threads 1`, from its record."""
    record = Path(scratch) / "record"
    subprocess.run([cli, "bench", experiment, "--threads", "1", "--repeat", "5",
                    "--record", str(record)], check=True, stdout=subprocess.DEVNULL)
    (path,) = (record / "bench").glob("*.json")
    seconds = json.loads(path.read_text())["median_seconds"]
    path.unlink()
    return seconds


def cablebench_admissible(cli, experiment, scratch):
    out = Path(scratch) / "run"
    subprocess.run([cli, "run", experiment, "--out", str(out), "--force"], check=True,
                   stdout=subprocess.DEVNULL)
    rows = pq.read_table(out / "summary.parquet").to_pylist()
    return next(r["admissible_poses"] for r in rows if r["method"] == "pnorm-p2-none-zero")


def main(cli, experiment, rounds, scratch, record):
    ours, theirs = [], []
    numpy_admissible = None
    for k in range(1, rounds + 1):
        seconds = cablebench_seconds(cli, experiment, scratch)
        script = Path(__file__).with_name("p2.py")
        numpy = json.loads(subprocess.run([sys.executable, str(script), experiment, "5"],
                                          check=True, capture_output=True, text=True).stdout)
        numpy_admissible = numpy["admissible"]
        print(f"round {k}: cablebench {seconds:.3f} s, NumPy {numpy['total_seconds']:.3f} s "
              f"(W {numpy['build_seconds']:.3f} s + solve {numpy['solve_seconds']:.3f} s)")
        ours.append(seconds)
        theirs.append(numpy["total_seconds"])
    admissible = cablebench_admissible(cli, experiment, scratch)
    print(f"admissible poses: cablebench {admissible}, NumPy {numpy_admissible}")
    a, b = statistics.median(ours), statistics.median(theirs)
    print(f"median of {rounds} rounds: cablebench {a:.3f} s, NumPy {b:.3f} s: "
          f"cablebench {b / a:.2f}x faster (NumPy {numpy['numpy']})")
    # A round's two programs run back to back, so they share the machine's load: the median of
    # the rounds' own ratios is less moved by the other tenants than the ratio of the medians.
    paired = statistics.median(t / o for o, t in zip(ours, theirs))
    print(f"median of the rounds' own ratios: {paired:.2f}x")
    if record:
        commit = subprocess.run(["git", "rev-parse", "--short=7", "HEAD"], check=True,
                                capture_output=True, text=True).stdout.strip()
        Path(record).write_text(json.dumps({
            "commit": commit, "numpy": numpy["numpy"], "poses": numpy["poses"],
            "cablebench_rounds_seconds": ours, "numpy_rounds_seconds": theirs,
            "cablebench_median_seconds": a, "numpy_median_seconds": b,
            "admissible_cablebench": admissible, "admissible_numpy": numpy_admissible,
            "recorded": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        }, indent=2) + "\n")
        print(f"recorded -> {record}")
    if admissible != numpy_admissible:
        print("the two disagree on the admissible poses", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4],
                  sys.argv[5] if len(sys.argv) > 5 else ""))
