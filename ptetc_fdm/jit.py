"""Compiled kernels: numba's njit with an on-disk cache.

``NUMBA_DISABLE_JIT=1`` in the environment runs the same functions as plain
Python/numpy (numba's own switch), which the tests use to check that the
compiled and the pure paths agree.
"""

from __future__ import annotations

import numba

def kernel(func):
    """Compile ``func`` in nopython mode, cached across processes."""
    return numba.njit(cache=True, nogil=True)(func)
