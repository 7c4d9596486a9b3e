"""The example plugins' answers beside the built-in 2-norm, pose by pose (run by
.ci/external on the results of tests/fixtures/good/external.yaml): the same status, the same
admissibility, tensions equal to 1e-9 relative to the pose's largest tension, no plugin
error, and an overhead per pose on every solved row."""

import sys

import pyarrow.parquet as pq

RTOL = 1e-9
rows = pq.read_table(f"{sys.argv[1]}/poses.parquet").to_pylist()
by_method = {}
for r in rows:
    by_method.setdefault(r["method"], {})[(r["pose_set"], r["pose_id"])] = r
builtin = by_method["pnorm-p2-none-zero"]
cables = [k for k in rows[0] if k.startswith("tension_")]
for plugin in ("external-numpy-p2", "external-c-p2"):
    theirs = by_method[plugin]
    assert theirs.keys() == builtin.keys(), plugin
    compared = 0
    for key, ours in builtin.items():
        other = theirs[key]
        assert other["status"] == ours["status"], (plugin, key, other["status"], ours["status"])
        assert other["admissible"] == ours["admissible"], (plugin, key)
        if ours["status"] != "solved":
            continue
        scale = max(1.0, max(abs(ours[c]) for c in cables))
        gap = max(abs(ours[c] - other[c]) for c in cables)
        assert gap <= RTOL * scale, (plugin, key, gap)
        assert other["overhead_ns"] is not None and other["overhead_ns"] >= 0, (plugin, key)
        compared += 1
    assert compared > len(builtin) // 2, (plugin, compared)
    print(f"{plugin}: {compared} solved poses equal the built-in 2-norm to {RTOL:g} relative")
