"""Small linear algebra on batch rows, written out so that a replicate's numbers do not depend on
the batch: einsum or BLAS change the rounding with the batch size (caught by the batch =
single-runs test)."""

from __future__ import annotations

import numpy as np


def wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


def matvec(M, v):
    """M @ v for a small (m, n) matrix and (n, N) rows, summed left to right."""
    rows = []
    for i in range(M.shape[0]):
        acc = M[i, 0] * v[0]
        for j in range(1, M.shape[1]):
            acc = acc + M[i, j] * v[j]
        rows.append(acc)
    return np.stack(rows)
