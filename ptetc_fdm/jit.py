"""Compiled kernels: numba's njit with an on-disk cache.

``NUMBA_DISABLE_JIT=1`` in the environment runs the same functions as plain
Python/numpy (numba's own switch), which the tests use to check that the
compiled and the pure paths agree.

Caching. numba stores each compiled function in a cache folder and, out of the
box, reuses it as long as *that file* is unchanged: a kernel that calls kernels of
other files (the closed-loop core calls the law, which calls the model) would keep
running stale code after an edit of one of those files. The project's locator
below keeps every kernel of the package in a folder named after a stamp of all the
kernel sources (:data:`KERNEL_SOURCES`), ``numba-<stamp>``: an edit of any of them
recompiles whatever depends on it (once; later runs load from the cache again),
and an index written by an older layout of the package is never read (numba
pickles argument types by module path, and reading its index after a module moved
fails inside numba). Older stamp folders beside the new one are removed.

Where (:func:`cache_dir`): the first writable of ``$NUMBA_CACHE_DIR`` (when set),
``__pycache__`` beside the source, and the user cache
(``$XDG_CACHE_HOME``, else ``~/.cache``, then ``ptetc-fdm/numba``), with one line on
stderr when it is not the first; with none writable (a read-only install and no
home) the kernels compile in memory on every run, also with one line on stderr.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import sys
import tempfile
import types

import numba

#: Source files (relative to the package) whose kernels call one another, and
#: the files that define the NamedTuples they take.
KERNEL_SOURCES = (
    "jit.py", "aircraft/params.py", "aircraft/model.py", "plants/analytic.py", "plants/jsbsim.py",
    "plants/multistep.py",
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


#: Prefix of the cache folders, ``numba-<stamp>``.
STAMP_PREFIX = "numba-"

_chosen: dict = {}
_noticed = False


def in_package(py_file: str) -> bool:
    """Whether a source file belongs to this package (its kernels use :func:`cache_dir`)."""
    return os.path.abspath(py_file).startswith(PACKAGE_DIR + os.sep)


def user_cache_dir() -> str | None:
    """``$XDG_CACHE_HOME/ptetc-fdm/numba`` (else ``~/.cache/...``); None without a home."""
    base = os.environ.get("XDG_CACHE_HOME", "")
    if not os.path.isabs(base):
        home = os.path.expanduser("~")
        if not os.path.isabs(home):
            return None
        base = os.path.join(home, ".cache")
    return os.path.join(base, "ptetc-fdm", "numba")


def _writable(path: str) -> bool:
    """Whether files can be made in ``path`` (created if missing)."""
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
    except OSError:
        return False
    return True


def cache_dir(py_file: str) -> str | None:
    """The folder caching the kernels of a package source file, or None (uncached).

    The first writable of ``$NUMBA_CACHE_DIR/<dir>``, ``__pycache__`` beside the file
    and ``user_cache_dir()/<dir>`` (``<dir>``: the file's folder name and a hash of
    its path, as numba names it), each with ``numba-<stamp>`` appended. Chosen once
    per folder and stamp; prints one line on stderr the first time the choice is not
    the first folder, or none.
    """
    src = os.path.dirname(os.path.abspath(py_file))
    stamp = sources_stamp()
    if (src, stamp) not in _chosen:
        _chosen[src, stamp] = _choose(src, STAMP_PREFIX + stamp[:16])
    return _chosen[src, stamp]


def _choose(src: str, name: str) -> str | None:
    sub = f"{os.path.basename(src)}_{hashlib.sha1(src.encode()).hexdigest()}"
    user = user_cache_dir()
    bases = ([os.path.join(numba.config.CACHE_DIR, sub)] if numba.config.CACHE_DIR else []) + \
        [os.path.join(src, "__pycache__")] + ([os.path.join(user, sub)] if user else [])
    for base in bases:
        path = os.path.join(base, name)
        new = not os.path.isdir(path)
        if _writable(path):
            if new:
                _prune(base, name)
            if base != bases[0]:
                _notice(f"cannot write the numba cache in {bases[0]}; caching in {base}")
            return path
    _notice(f"no writable numba cache ({', '.join(bases)}); the kernels compile in memory on every run")
    return None


def _prune(base: str, keep: str) -> None:
    """Remove the cache folders of older stamps (and numba files of the flat layout before them)."""
    for entry in os.listdir(base):
        path = os.path.join(base, entry)
        if entry.startswith(STAMP_PREFIX) and entry != keep:
            shutil.rmtree(path, ignore_errors=True)
        elif entry.endswith((".nbi", ".nbc")):
            try:
                os.remove(path)
            except OSError:
                pass


def _notice(line: str) -> None:
    """Print one line on stderr, the first time only (one per process)."""
    global _noticed
    if not _noticed:
        _noticed = True
        print(f"ptetc: note: {line}", file=sys.stderr)


def _install_locator() -> None:
    """Put the project's cache locator in front of numba's own (package files only)."""
    try:
        from numba.core import caching
        base = caching.InTreeCacheLocator
        impl = caching.CacheImpl
    except (ImportError, AttributeError):      # another numba: its own locators apply
        return

    class ProjectCacheLocator(base):
        """numba's in-tree locator, caching in the folder :func:`cache_dir` chooses."""

        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            self._cache_path = cache_dir(py_file)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not in_package(py_file) or cache_dir(py_file) is None:
                return None
            return cls(py_func, py_file)

    if not any(getattr(c, "__name__", "") == "ProjectCacheLocator" for c in impl._locator_classes):
        impl._locator_classes.insert(0, ProjectCacheLocator)


_install_locator()


def kernel(func=None, *, inline: bool = False):
    """Compile ``func`` in nopython mode, cached across processes (:func:`cache_dir`).

    ``error_model="numpy"``: a float division by zero gives inf or nan, as the
    same expression on numpy arrays does, instead of raising. ``inline=True``
    (``@kernel(inline=True)``): compiled kernels calling it get its body inlined
    (numba's inline="always"), for small helpers that take arrays. Inlined or not,
    every array a helper takes may cost two atomic reference-count updates per call
    where numba cannot prune them (in loops): keep such helpers out of per-UAV loops
    (docs/performance.md).
    """
    def compile(f):
        file = f.__code__.co_filename
        cache = numba.config.DISABLE_JIT or not in_package(file) or cache_dir(file) is not None
        return numba.njit(cache=cache, nogil=True, error_model="numpy",
                          inline="always" if inline else "never")(f)
    return compile if func is None else compile(func)


def as_python(func):
    """``func`` (a kernel) as the Python it is written in, and the kernels it calls too:
    for one-off work such as a run's set-up, whose compilation on a first run would
    cost more than the work. Only for kernels whose arithmetic is +, -, * in a fixed
    order and copies (no division, no math functions): those give the compiled
    kernel's results to the bit."""
    py = getattr(func, "py_func", None)
    if py is None:                              # NUMBA_DISABLE_JIT, or not a kernel
        return func
    if func not in _PYTHON:
        names = py.__code__.co_names
        scope = {**py.__globals__, **{n: as_python(py.__globals__[n]) for n in names
                                      if hasattr(py.__globals__.get(n), "py_func")}}
        _PYTHON[func] = types.FunctionType(py.__code__, scope, py.__name__, py.__defaults__, py.__closure__)
    return _PYTHON[func]


_PYTHON: dict = {}


#: What compiling every kernel a run uses takes on the development machine (docs/performance.md).
COMPILE_SECONDS = 15
#: The line on stderr while kernels compile. Every command and process shares the cache
#: (cache_dir); a first run's second process also compiles what the other plant's
#: observation and the trim (validate, aircraft) call (sim/precompile.py); what is left
#: to compile later is named (tests/test_jit.py checks that a second command compiles
#: nothing).
NOTICE = (f"ptetc: compiling kernels (first run only: ~{COMPILE_SECONDS} s once per machine, then every run "
          f"and command loads them from the cache; the first run with the baseline law, actuators, sensors "
          f"or a network, or the first on the analytic plant after JSBSim runs, compiles a few more)")
_announcing = False


def announce_compilation() -> None:
    """Write :data:`NOTICE` on stderr when numba starts compiling a kernel for the first
    time in this process (a fresh clone, or after an edit of a kernel source): loading
    kernels from the cache says nothing. Installed once per process (cli.main, api)."""
    global _announcing
    if _announcing:
        return
    _announcing = True
    from numba.core import event

    class Notice(event.Listener):
        said = False

        def on_start(self, ev):
            if not Notice.said and not _quiet:
                Notice.said = True
                try:                            # (stderr as it is now; a notice never fails a run)
                    print(NOTICE, file=sys.stderr, flush=True)
                except (OSError, ValueError):
                    pass

        def on_end(self, ev):
            pass

    event.register("numba:compile", Notice())


_quiet = False


@contextlib.contextmanager
def no_compile_notice():
    """While in the block, :func:`announce_compilation` writes nothing (``ptetc run --quiet``)."""
    global _quiet
    was, _quiet = _quiet, True
    try:
        yield
    finally:
        _quiet = was


def is_compiled(func) -> bool:
    """True when ``func`` is a numba dispatcher (False under NUMBA_DISABLE_JIT=1)."""
    return hasattr(func, "py_func")
