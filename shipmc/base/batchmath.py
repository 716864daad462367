"""Small linear algebra on batch rows, written out so that a replicate's numbers do not depend on
the batch: einsum or BLAS change the rounding with the batch size (caught by the batch =
single-runs test)."""

from __future__ import annotations

import numpy as np

TWO_PI = 2 * np.pi


def wrap(a):
    """Angle wrapped to [-pi, pi), to within an ulp at the ends (floor, not %: numpy's float modulo
    is 6x slower)."""
    return a - TWO_PI * np.floor((a + np.pi) * (1 / TWO_PI))


def matvec(M, v):
    """M @ v for a small (m, n) matrix and (n, N) rows, summed left to right."""
    rows = []
    for i in range(M.shape[0]):
        acc = M[i, 0] * v[0]
        for j in range(1, M.shape[1]):
            acc = acc + M[i, j] * v[j]
        rows.append(acc)
    return np.stack(rows)
