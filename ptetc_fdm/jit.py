"""Compiled kernels: numba's njit with an on-disk cache.

``NUMBA_DISABLE_JIT=1`` in the environment runs the same functions as plain
Python/numpy (numba's own switch), which the tests use to check that the
compiled and the pure paths agree.

Caching. numba stores each compiled function in ``__pycache__`` next to its
source file and, out of the box, reuses it as long as *that file* is
unchanged: a kernel that calls kernels of other files (the closed-loop core
calls the law, which calls the model) would keep running stale code after an
edit of one of those files. The project's locator below stamps every cache
entry of the package with the contents of all the kernel sources
(:data:`KERNEL_SOURCES`), so an edit of any of them recompiles whatever
depends on it (once; the next runs load from the cache again).
"""

from __future__ import annotations

import hashlib
import os

import numba

#: Source files (relative to the package) whose kernels call one another, and
#: the files that define the NamedTuples they take.
KERNEL_SOURCES = (
    "jit.py", "aircraft/params.py", "aircraft/model.py", "plants/analytic.py", "plants/jsbsim.py",
    "control/gains.py", "control/law_types.py", "control/linalg.py", "control/feedback.py",
    "control/graph.py", "control/velocity.py", "control/attitude.py", "control/neighbours.py",
    "control/ptetc.py", "control/triggers.py", "control/transform.py", "control/filters.py",
    "control/rbf.py", "sim/loop.py", "sim/record.py",
)
PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))

_stamp_memo: dict = {}


def sources_stamp() -> str:
    """SHA-256 over the kernel sources (memoised on their sizes and mtimes)."""
    paths = [os.path.join(PACKAGE_DIR, rel) for rel in KERNEL_SOURCES]
    key = []
    for path in paths:
        try:
            st = os.stat(path)
            key.append((path, st.st_mtime_ns, st.st_size))
        except OSError:
            key.append((path, None, None))
    key = tuple(key)
    if key not in _stamp_memo:
        h = hashlib.sha256()
        for path in paths:
            h.update(path.encode())
            try:
                with open(path, "rb") as f:
                    h.update(f.read())
            except OSError:
                h.update(b"<missing>")
        _stamp_memo.clear()
        _stamp_memo[key] = h.hexdigest()
    return _stamp_memo[key]


def _install_locator() -> None:
    """Put the project's cache locator in front of numba's own (package files only)."""
    try:
        from numba.core import caching
        base = caching.InTreeCacheLocator
        impl = caching.CacheImpl
    except (ImportError, AttributeError):      # another numba: its own locators apply
        return

    class ProjectCacheLocator(base):
        """numba's in-tree locator, stamped with all the kernel sources."""

        def get_source_stamp(self):
            return (super().get_source_stamp(), sources_stamp())

        @classmethod
        def from_function(cls, py_func, py_file):
            if numba.config.CACHE_DIR:            # the user's cache directory wins
                return None
            if not os.path.abspath(py_file).startswith(PACKAGE_DIR + os.sep):
                return None
            return super().from_function(py_func, py_file)

    if not any(getattr(c, "__name__", "") == "ProjectCacheLocator" for c in impl._locator_classes):
        impl._locator_classes.insert(0, ProjectCacheLocator)


_install_locator()


def kernel(func=None, *, inline: bool = False):
    """Compile ``func`` in nopython mode, cached across processes.

    ``error_model="numpy"``: a float division by zero gives inf or nan, as the
    same expression on numpy arrays does, instead of raising. ``inline=True``
    (``@kernel(inline=True)``): compiled kernels calling it get its body inlined
    (numba's inline="always"), for small helpers that take arrays. Inlined or not,
    every array a helper takes may cost two atomic reference-count updates per call
    where numba cannot prune them (in loops): keep such helpers out of per-UAV loops
    (docs/performance.md).
    """
    def compile(f):
        return numba.njit(cache=True, nogil=True, error_model="numpy",
                          inline="always" if inline else "never")(f)
    return compile if func is None else compile(func)


def is_compiled(func) -> bool:
    """True when ``func`` is a numba dispatcher (False under NUMBA_DISABLE_JIT=1)."""
    return hasattr(func, "py_func")
