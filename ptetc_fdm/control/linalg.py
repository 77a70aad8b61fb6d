"""Small linear algebra on one UAV's 3x3 matrices as 9-tuples, row by row (see
ptetc_fdm.aircraft.model), vectors as 3-tuples: what the per-UAV kernels use."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.model import _mat9, _store3x3
from ptetc_fdm.jit import kernel

@kernel
def _inv3_t(a):
    """The inverse of a 3x3 tuple (adjugate formula), row by row."""
    c00 = a[4] * a[8] - a[5] * a[7]
    c01 = a[5] * a[6] - a[3] * a[8]
    c02 = a[3] * a[7] - a[4] * a[6]
    det = a[0] * c00 + a[1] * c01 + a[2] * c02
    inv_det = 1.0 / det
    return (c00 * inv_det,
            (a[2] * a[7] - a[1] * a[8]) * inv_det,
            (a[1] * a[5] - a[2] * a[4]) * inv_det,
            c01 * inv_det,
            (a[0] * a[8] - a[2] * a[6]) * inv_det,
            (a[2] * a[3] - a[0] * a[5]) * inv_det,
            c02 * inv_det,
            (a[1] * a[6] - a[0] * a[7]) * inv_det,
            (a[0] * a[4] - a[1] * a[3]) * inv_det)

@kernel(inline=True)
def _row9(a, i):
    """a[i] of an (N, 3, 3) array as a 9-tuple."""
    return (a[i, 0, 0], a[i, 0, 1], a[i, 0, 2], a[i, 1, 0], a[i, 1, 1], a[i, 1, 2],
            a[i, 2, 0], a[i, 2, 1], a[i, 2, 2])

@kernel(inline=True)
def _row3(a, i):
    """a[i] of an (N, 3) array as a 3-tuple."""
    return a[i, 0], a[i, 1], a[i, 2]

@kernel
def _mm_t(m, a):
    """m @ a for 3x3 tuples."""
    return (m[0] * a[0] + m[1] * a[3] + m[2] * a[6], m[0] * a[1] + m[1] * a[4] + m[2] * a[7],
            m[0] * a[2] + m[1] * a[5] + m[2] * a[8],
            m[3] * a[0] + m[4] * a[3] + m[5] * a[6], m[3] * a[1] + m[4] * a[4] + m[5] * a[7],
            m[3] * a[2] + m[4] * a[5] + m[5] * a[8],
            m[6] * a[0] + m[7] * a[3] + m[8] * a[6], m[6] * a[1] + m[7] * a[4] + m[8] * a[7],
            m[6] * a[2] + m[7] * a[5] + m[8] * a[8])

@kernel
def inv3(a):
    """Batched inverse of (N, 3, 3) matrices (adjugate formula)."""
    n = a.shape[0]
    out = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(out, i, _inv3_t(_row9(a, i)))
    return out

@kernel
def const_matmul(m, a):
    """m @ a[n] for a constant (3, 3) m and a batch a (N, 3, 3)."""
    out = np.empty(a.shape)
    mt = _mat9(m)
    for i in range(a.shape[0]):
        _store3x3(out, i, _mm_t(mt, _row9(a, i)))
    return out
