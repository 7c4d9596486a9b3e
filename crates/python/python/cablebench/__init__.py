"""cablebench from Python: a robot's wrench matrix, the static-workspace test and every
registered tension-distribution method at one pose or many, and runs of experiments with
their results as polars DataFrames.

    import cablebench
    robot = cablebench.Robot.from_yaml("experiments/robots/cogiro-scaled.yaml")
    answer = robot.solve([0, 0, 1.25, 0, 0, 0], family="pnorm", p=4, constraint="box")

A pose is ``[x, y, z, roll, pitch, yaw]`` (the robot's length unit; radians, Z-Y-X). Method
parameters are the experiment file's (``cablebench list-methods``). Every answer is solved
and judged by the same code as a run's rows: the same tensions, status and admissibility.
Bad input raises ``CablebenchError`` with the command line's message.
"""

import os
import shutil
import subprocess
from collections import namedtuple

import numpy as np

from . import _native

CablebenchError = _native.CablebenchError

#: The status names a solve can end with, in the order of ``Solutions.status_code``;
#: ``invalid-pose`` (no wrench matrix at that pose) follows them.
STATUSES = tuple(_native.statuses()) + ("invalid-pose",)

#: The method families an experiment may list.
FAMILIES = tuple(_native.families())

Solution = namedtuple("Solution", "tensions status iterations time_ns admissible")
Solution.__doc__ = "One pose's answer: tensions (NumPy), status, iterations, own time (ns), admissibility."

Solutions = namedtuple("Solutions", "tensions status iterations time_ns admissible")
Solutions.__doc__ = ("Many poses' answers as arrays: tensions (N, n), status (N,) names, "
                     "iterations (N,), time_ns (N,), admissible (N,) booleans.")


def _pose(pose):
    values = np.asarray(pose, dtype=float).ravel()
    return [float(v) for v in values]


class Robot:
    """A robot read from its YAML file, with every check an experiment makes."""

    def __init__(self, native):
        self._native = native

    @classmethod
    def from_yaml(cls, path):
        """Reads a robot file (the format of ``experiments/robots/``)."""
        return cls(_native.Robot.from_yaml(os.fspath(path)))

    @property
    def name(self):
        return self._native.name

    @property
    def cables(self):
        return self._native.cables

    def tension_limits(self):
        """(f_min, f_max) as NumPy arrays."""
        lo, hi = self._native.tension_limits()
        return np.array(lo), np.array(hi)

    def wrench_matrix(self, pose):
        """The 6 x n wrench matrix W at ``pose`` (W f = w)."""
        return np.array(self._native.wrench_matrix(_pose(pose))).reshape(6, self.cables)

    def required_wrench(self, pose):
        """The wrench w the cables must produce at ``pose``."""
        return np.array(self._native.required_wrench(_pose(pose)))

    def static_feasible(self, pose):
        """Whether some tensions within the limits hold ``pose`` (the static workspace)."""
        return self._native.static_feasible(_pose(pose))

    def solve(self, pose, family, **params):
        """One pose with method ``family`` and its parameters: a ``Solution``."""
        f, status, iterations, ns, admissible = self._native.solve(_pose(pose), family, params)
        return Solution(np.array(f), status, iterations, ns, admissible)

    def solve_many(self, poses, family, **params):
        """An (N, 6) array of poses solved in parallel (no Python call per pose): a
        ``Solutions`` of arrays. A pose without a wrench matrix is ``invalid-pose``."""
        poses = np.ascontiguousarray(poses, dtype="<f8")
        if poses.ndim != 2 or poses.shape[1] != 6:
            raise CablebenchError(f"poses are an (N, 6) array, not {poses.shape}")
        f, codes, its, ns, ok = self._native.solve_many(poses.tobytes(), family, params)
        codes = np.frombuffer(codes, np.uint8)
        return Solutions(
            np.frombuffer(f, "<f8").reshape(len(poses), self.cables),
            np.array(STATUSES, dtype=object)[codes],
            np.frombuffer(its, "<u4"),
            np.frombuffer(ns, "<u8"),
            np.frombuffer(ok, np.uint8).astype(bool),
        )


def _binary(binary):
    found = binary or os.environ.get("CABLEBENCH") or shutil.which("cablebench")
    if not found:
        raise CablebenchError(
            "cablebench.run needs the cablebench command: `cargo install --path crates/cli`, "
            "or set CABLEBENCH to the binary")
    return found


def run(experiment, out=None, threads=None, binary=None):
    """Runs an experiment file with the cablebench command (every method, as ``cablebench
    run``) and returns ``load`` of its results folder (default ``results/<name>``)."""
    args = [_binary(binary), "run", os.fspath(experiment), "--force"]
    if out is not None:
        args += ["--out", os.fspath(out)]
    if threads is not None:
        args += ["--threads", str(int(threads))]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        raise CablebenchError(done.stderr.strip() or f"cablebench run exited {done.returncode}")
    if out is None:
        # The command prints `... -> <folder>` last.
        out = done.stdout.strip().splitlines()[-1].rsplit(" -> ", 1)[-1]
    return load(out)


Results = namedtuple("Results", "summary poses manifest")
Results.__doc__ = ("A results folder: the summary and (when written) the per-pose rows as polars "
                   "DataFrames, and the manifest as a dict.")


def load(results):
    """A results folder as polars DataFrames: ``summary`` (one row per robot x pose set x
    method) and ``poses`` (every row; ``None`` where the run did not write them)."""
    import json

    import polars as pl

    folder = os.fspath(results)
    manifest_path = os.path.join(folder, "manifest.json")
    if not os.path.exists(manifest_path):
        raise CablebenchError(f"{folder}: no manifest.json, not a complete results folder")
    with open(manifest_path) as f:
        manifest = json.load(f)
    poses = os.path.join(folder, "poses.parquet")
    return Results(
        pl.read_parquet(os.path.join(folder, "summary.parquet")),
        pl.read_parquet(poses) if os.path.exists(poses) else None,
        manifest,
    )


__all__ = ["CablebenchError", "FAMILIES", "STATUSES", "Robot", "Solution", "Solutions",
           "Results", "run", "load"]
