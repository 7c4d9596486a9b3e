"""The unconstrained 2-norm f = W^T (W W^T)^-1 w for a whole batch at once with NumPy,
through the helper: the example of a vectorized external method. Its answers must equal
cablebench's built-in `pnorm` p = 2 (unconstrained, absolute) to 1e-9.

A batch whose W W^T has a singular member is solved pose by pose, that pose reported
RANK_DEFICIENT.
"""

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cablebench_plugin import RANK_DEFICIENT, SOLVED, serve  # noqa: E402


def solve_batch(W, w, f_min, f_max, f_mid, ids):
    Wt = W.transpose(0, 2, 1)
    A = W @ Wt
    status = np.full(len(w), SOLVED, np.uint8)
    try:
        y = np.linalg.solve(A, w[..., None])
    except np.linalg.LinAlgError:
        y = np.full(w.shape + (1,), np.nan)
        for k in range(len(w)):
            try:
                y[k] = np.linalg.solve(A[k], w[k][:, None])
            except np.linalg.LinAlgError:
                status[k] = RANK_DEFICIENT
    return (Wt @ y)[..., 0], status, 0


if __name__ == "__main__":
    serve(solve_batch, batch=True, description="unconstrained 2-norm, NumPy, batched")
