"""The Python package against the command line: the same tensions, statuses and
admissibility as a run's rows on a small experiment, W f = w checked independently with
NumPy, and bad input raising CablebenchError instead of crashing. Run by .ci/python with
CABLEBENCH set to the release binary."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

import cablebench

REPO = Path(__file__).resolve().parents[3]
ROBOT = REPO / "experiments/robots/cogiro-scaled.yaml"
TINY = REPO / "tests/fixtures/good/tiny.yaml"


def test_a_pose_is_solved_in_three_lines():
    robot = cablebench.Robot.from_yaml(ROBOT)
    answer = robot.solve([0, 0, 1.25, 0, 0, 0], family="pnorm", p=4, constraint="box")
    assert answer.status == "solved" and answer.admissible
    W, w = robot.wrench_matrix([0, 0, 1.25, 0, 0, 0]), robot.required_wrench([0, 0, 1.25, 0, 0, 0])
    assert W.shape == (6, 8)
    # Independent check: the equilibrium with NumPy, and the limits.
    assert np.linalg.norm(W @ answer.tensions - w) <= 1e-6
    lo, hi = robot.tension_limits()
    assert np.all(answer.tensions >= lo - 1e-6) and np.all(answer.tensions <= hi + 1e-6)
    assert robot.static_feasible([0, 0, 1.25, 0, 0, 0])
    assert not robot.static_feasible([0, 0, 40.0, 0, 0, 0])


def test_the_package_gives_the_command_lines_numbers(tmp_path):
    results = cablebench.run(TINY, out=tmp_path / "tiny", threads=1)
    poses = results.poses
    robot = cablebench.Robot.from_yaml(ROBOT)
    ids = list(dict.fromkeys(poses["method"].to_list()))
    params = {
        "pnorm-p2-none-zero": dict(p=2, constraint="none"),
        "pnorm-pinf-lower-zero": dict(p="inf", constraint="lower"),
    }
    checked = 0
    for method, kwargs in params.items():
        assert method in ids, ids
        rows = poses.filter(poses["method"] == method).sort("pose_id")
        xyz = rows.select(["x", "y", "z", "roll", "pitch", "yaw"]).to_numpy()
        got = robot.solve_many(xyz, family="pnorm", **kwargs)
        assert list(got.status) == rows["status"].to_list()
        assert list(got.admissible) == rows["admissible"].to_list()
        for i in range(1, 9):
            theirs = rows[f"tension_{i}"].to_numpy()
            mine = got.tensions[:, i - 1]
            solved = ~np.isnan(theirs)
            # The same code on the same inputs: equal to the bit.
            assert np.array_equal(mine[solved], theirs[solved])
        checked += len(rows)
    assert checked == 90
    # The summary's admissible counts, from the package's own answers.
    summary = results.summary.filter(results.summary["method"] == "pnorm-p2-none-zero")
    again = robot.solve_many(xyz, family="pnorm", p=2, constraint="none")
    assert summary["admissible_poses"][0] == int(again.admissible.sum())


def test_bad_input_raises_with_the_command_lines_message(tmp_path):
    robot = cablebench.Robot.from_yaml(ROBOT)
    with pytest.raises(cablebench.CablebenchError, match="not a finite number"):
        robot.solve([0, 0, math.nan, 0, 0, 0], family="pnorm", p=2)
    with pytest.raises(cablebench.CablebenchError, match="6 numbers"):
        robot.wrench_matrix([0, 0, 1])
    with pytest.raises(cablebench.CablebenchError, match="unknown method family"):
        robot.solve([0, 0, 1, 0, 0, 0], family="pnrom")
    with pytest.raises(cablebench.CablebenchError, match="none, lower, box"):
        robot.solve([0, 0, 1, 0, 0, 0], family="pnorm", p=2, constraint="upper")
    with pytest.raises(cablebench.CablebenchError, match=r"\(N, 6\)"):
        robot.solve_many(np.zeros((3, 5)), family="pnorm", p=2)
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ncables: [\n")
    with pytest.raises(cablebench.CablebenchError, match="bad.yaml"):
        cablebench.Robot.from_yaml(bad)
    with pytest.raises(cablebench.CablebenchError, match="no manifest.json"):
        cablebench.load(tmp_path)
    missing = tmp_path / "missing.yaml"
    with pytest.raises(cablebench.CablebenchError, match="missing.yaml"):
        cablebench.run(missing, out=tmp_path / "out")


def test_every_family_and_status_is_listed():
    assert "pnorm" in cablebench.FAMILIES and "external" in cablebench.FAMILIES
    assert cablebench.STATUSES[0] == "solved" and cablebench.STATUSES[-1] == "invalid-pose"
    assert "wrong-answer" in cablebench.STATUSES
