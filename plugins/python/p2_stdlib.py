"""The unconstrained 2-norm f = W^T (W W^T)^-1 w in pure Python (no NumPy), through the
helper: the plugin the conformance suite holds to cablebench's built-in `pnorm` p = 2.

W W^T is solved by Gaussian elimination with partial pivoting; a pivot below 1e-12 of the
largest diagonal entry means W has rank < 6 (status RANK_DEFICIENT).
"""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cablebench_plugin import NUMERICAL_ERROR, RANK_DEFICIENT, SOLVED, serve  # noqa: E402


def solve(W, w, f_min, f_max, f_mid):
    n = len(W[0])
    if not all(math.isfinite(v) for row in W for v in row) or not all(map(math.isfinite, w)):
        return [math.nan] * n, NUMERICAL_ERROR, 0
    a = [[sum(W[i][k] * W[j][k] for k in range(n)) for j in range(6)] + [w[i]]
         for i in range(6)]
    scale = max(a[i][i] for i in range(6))
    for c in range(6):
        p = max(range(c, 6), key=lambda r: abs(a[r][c]))
        if not abs(a[p][c]) > 1e-12 * scale:
            return [math.nan] * n, RANK_DEFICIENT, 0
        a[c], a[p] = a[p], a[c]
        for r in range(c + 1, 6):
            factor = a[r][c] / a[c][c]
            for k in range(c, 7):
                a[r][k] -= factor * a[c][k]
    y = [0.0] * 6
    for r in range(5, -1, -1):
        y[r] = (a[r][6] - sum(a[r][k] * y[k] for k in range(r + 1, 6))) / a[r][r]
    return [sum(W[i][k] * y[i] for i in range(6)) for k in range(n)], SOLVED, 0


if __name__ == "__main__":
    serve(solve, description="unconstrained 2-norm, pure Python")
