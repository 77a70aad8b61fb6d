"""Stand-ins for compare.run_one that the spawned worker processes import by name
(tests/studies/test_compare.py monkeypatches compare.run_one with them). They fly
nothing: the process handling is under test, not the runs."""

import os
import signal
import time
from pathlib import Path

from ptetc_fdm.studies.compare import _result


def _attempt(spec, out) -> int:
    """This spec's attempt number, counted in a file beside its run directory."""
    counter = Path(out).parent / f"{spec.name}.attempts"
    n = int(counter.read_text()) + 1 if counter.exists() else 1
    counter.write_text(str(n))
    return n


def killing(scenario, spec, out, environment=None):
    """analytic-ptetc-fixed kills its own process every time, analytic-ptetc-relative on
    its first attempt only; the others complete."""
    n = _attempt(spec, out)
    if spec.name == "analytic-ptetc-fixed" or (spec.name == "analytic-ptetc-relative" and n == 1):
        os.kill(os.getpid(), signal.SIGKILL)
    return _result(spec, out, "completed", f"attempt {n}", 0.0)


def hanging(scenario, spec, out, environment=None):
    """analytic-ptetc-periodic completes; the others write their pid and hang."""
    if spec.name == "analytic-ptetc-periodic":
        return _result(spec, out, "completed", "", 0.0)
    (Path(out).parent / f"{spec.name}.pid").write_text(str(os.getpid()))
    time.sleep(600)
    raise AssertionError("not terminated")


def interrupted_here(scenario, spec, out, environment=None):
    """In this process: Ctrl-C during analytic-ptetc-fixed, which stops cleanly on it (as
    runner.run does: the run is kept as stopped); the others complete."""
    if spec.name == "analytic-ptetc-fixed":
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            return _result(spec, out, "stopped", "interrupted", 0.0)
    return _result(spec, out, "completed", "", 0.0)
