"""A first run compiles the log writers' kernels (the triggers', and those of the other
commands) in a second process.

numba compiles one kernel at a time in a process (one compiler lock), and a first run
(a fresh clone, or after an edit of a kernel source) spends most of its time
compiling: the closed-loop core in the run's own process (~13 s) and the kernels that
write log.csv and events.csv (~6 s more). :func:`log_kernels_aside` compiles the
latter in a child process meanwhile, on the machine's other core, and then the
triggers and the hold, which the core compiles last; they land in the cache, and the
run loads them from there when it first needs them. A kernel the
child has not finished by then is compiled by the run itself, as without the child.
Last, the kernels that the other plant and the trim (``ptetc validate``, ``ptetc
aircraft``) call from Python (a few seconds): so the commands after a first run, and
the other plant's first run, find them in the cache too.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys

import numpy as np

from ptetc_fdm.control.triggers import TriggerSpec, fires, hold
from ptetc_fdm.sim import record

#: Seconds the run waits for the child when it ends (it has then long finished).
WAIT_S = 60.0


def _kernels() -> tuple:
    from ptetc_fdm.aircraft.model import state_derivative
    from ptetc_fdm.plants.jsbsim import _si_observation

    return (record.format_rows, record.format_events, record._read_back_g10, fires, hold,
            _si_observation, state_derivative)


def cold() -> bool:
    """Whether a log kernel has no cache index yet (compiled kernels only)."""
    for kernel in _kernels():
        try:
            index = kernel._cache._cache_file._index_path      # (numba's FunctionCache)
        except AttributeError:                  # NUMBA_DISABLE_JIT, another numba, no cache
            return False
        if not os.path.exists(index):
            return True
    return False


def compile_log_kernels() -> None:
    """Use each log kernel once on a tiny table, with the argument types of a run's."""
    table = np.array([[0.5, 1.0, -2.5e-7], [0.25, 2.0, 3.0]])
    kept = np.empty((2, 1))
    for _ in record.format_table(table, (1,), threads=1, keep=(0,), kept=kept):
        pass
    t = np.array([0.0, 0.001])
    fired = np.ones((2, 1), dtype=bool)
    buf = np.empty(256, dtype=np.uint8)
    record.format_events(t, fired, fired.copy(), np.ones((2, 1)), np.ones((2, 1, 3)), 2, buf)
    record.read_back(t)


def compile_trigger_kernels() -> None:
    """The triggers and the hold with the types the closed-loop core passes them (it
    compiles them last: from the cache then, when this process was first)."""
    spec = TriggerSpec(0, 0.5, 1.0)
    for shape in ((2,), (2, 3)):
        u, held = np.zeros(shape), np.zeros(shape)
        hold(fires(spec, u, held, True), u, held)


def compile_command_kernels() -> None:
    """JSBSimPlant's observation and the trim's eq. (1), with the argument types the
    plant and :func:`ptetc_fdm.aircraft.trim.trim_level` pass them."""
    from ptetc_fdm.aircraft.params import load_params
    from ptetc_fdm.aircraft.trim import NoTrim, trim_level
    from ptetc_fdm.plants.jsbsim import _si_observation

    _si_observation(np.zeros(15), np.ones(15), np.zeros(15), np.array([6, 8], dtype=np.int64), np.zeros(2))
    try:
        trim_level(load_params(), 20.0)
    except NoTrim:                              # (the paper's aircraft cannot: compiled all the same)
        pass


@contextlib.contextmanager
def log_kernels_aside():
    """While in the block, the log kernels compile in a child process if they are not
    cached (and the machine has a second core); leaving it waits for the child.
    Yields the child (a Popen) or None."""
    child = None
    if cold() and (os.cpu_count() or 1) > 1:
        root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, (root, os.environ.get("PYTHONPATH"))))}
        try:
            child = subprocess.Popen([sys.executable, "-m", "ptetc_fdm.sim.precompile"], env=env,
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        except OSError:                         # (the run compiles them itself)
            child = None
    try:
        yield child
    finally:
        if child is not None:
            try:
                child.wait(WAIT_S)
            except subprocess.TimeoutExpired:
                child.kill()
                child.wait()


if __name__ == "__main__":
    compile_log_kernels()
    compile_trigger_kernels()
    compile_command_kernels()
