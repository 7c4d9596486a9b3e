"""The unconstrained 2-norm tension distribution, f = Wᵀ (W Wᵀ)⁻¹ w, for every pose of a box
at once, vectorized in NumPy: what a researcher would write instead of cablebench.

Usage: python p2.py EXPERIMENT.yaml [REPEATS]

Reads the experiment's first robot and first box pose set (identity orientation), builds W for
all poses in one batch (paper Eq. 9: unit vectors from the platform's attachments to the
anchors, and their moments), solves the normal equations batched, and counts the poses whose
tensions lie within the limits (to the experiment's tolerance). Prints one JSON line: the
median wall time over REPEATS (default 5) of building W and of solving, the poses, and the
admissible count.
"""

import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml


def axis(spec):
    """The MATLAB colon grid min:step:max."""
    count = math.floor((spec["max"] - spec["min"]) / STEP + 1e-9) + 1
    return spec["min"] + STEP * np.arange(count)


def build(positions, anchors, attachments):
    """W for every position: (N, 6, n)."""
    points = positions[:, None, :] + attachments[None, :, :]
    u = anchors[None, :, :] - points
    u /= np.linalg.norm(u, axis=2, keepdims=True)
    moments = np.cross(np.broadcast_to(attachments, u.shape), u)
    return np.concatenate([u, moments], axis=2).transpose(0, 2, 1)


def solve(w, wrench):
    """f = Wᵀ (W Wᵀ)⁻¹ w for every W: (N, n)."""
    gram = w @ w.transpose(0, 2, 1)
    y = np.linalg.solve(gram, np.broadcast_to(wrench, (w.shape[0], 6))[..., None])
    return (w.transpose(0, 2, 1) @ y)[..., 0]


def main(path, repeats):
    global STEP
    experiment = yaml.safe_load(Path(path).read_text())
    robot_file = Path(path).parent / experiment["robots"][0]["file"]
    robot = yaml.safe_load(robot_file.read_text())
    box = next(s for s in experiment["pose_sets"] if s["kind"] == "box")
    STEP = box["step"]
    anchors = np.array(robot["anchors"], dtype=float)
    attachments = np.array(robot["attachments"], dtype=float)
    gravity = np.array(robot["gravity"], dtype=float) * robot["mass"]
    # The required wrench: minus the weight (centre of mass at the platform's origin here).
    assert not any(robot.get("center_of_mass", [0, 0, 0])), "p2.py assumes the COM at the origin"
    wrench = np.concatenate([-gravity, np.zeros(3)])
    lo, hi, tol = robot["tension_min"], robot["tension_max"], experiment["tolerance"]
    x, y, z = np.meshgrid(axis(box["x"]), axis(box["y"]), axis(box["z"]), indexing="ij")
    positions = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    build_times, solve_times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        w = build(positions, anchors, attachments)
        built = time.perf_counter()
        f = solve(w, wrench)
        admissible = int(np.all((f >= lo - tol) & (f <= hi + tol), axis=1).sum())
        done = time.perf_counter()
        build_times.append(built - start)
        solve_times.append(done - built)
    total = [b + s for b, s in zip(build_times, solve_times)]
    print(json.dumps({
        "poses": len(positions),
        "admissible": admissible,
        "build_seconds": float(np.median(build_times)),
        "solve_seconds": float(np.median(solve_times)),
        "total_seconds": float(np.median(total)),
        "numpy": np.__version__,
    }))


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 5)
