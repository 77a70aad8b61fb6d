"""Set-up of every test process."""

import signal
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# Started in the background by a shell without job control, pytest and its workers inherit
# SIGINT ignored, and a run keeps an ignored SIGINT ignored (as nohup asks): the signal tests
# could then not interrupt their runs. The default handler, as an interactive start gives it.
signal.signal(signal.SIGINT, signal.default_int_handler)

#: Seconds a worker waits for the other's share of the first compile (then goes on: its
#: tests compile what they need, as without this).
COMPILE_WAIT_S = 600.0


def _compile_share(share: int, tmp: Path) -> None:
    """A share of the kernels a cold cache lacks: 0, a ptetc-law run into a directory (its
    loop, and the log and command kernels in the run's second process); 1, the baseline
    and the example laws in memory (their own loops)."""
    import ptetc_fdm

    paper = ptetc_fdm.load(ROOT / "scenarios" / "paper.yaml").with_changes(
        {"duration_s": 0.05, "analysis.figures": False})
    if share == 0:
        ptetc_fdm.run(paper, tmp / "compiled-run", plant="analytic")
    else:
        for law in ("baseline", f"{ROOT}/examples/laws/lqr.py:LQRLaw", f"{ROOT}/examples/laws/pid.py:PIDLaw"):
            ptetc_fdm.simulate(paper, plant="analytic", controller=law)


@pytest.fixture(scope="session", autouse=True)
def _compiled_once(request, tmp_path_factory):
    """On an empty numba cache (a fresh clone) two pytest-xdist workers would both compile
    the same kernels at once, each with the first run's second process: 4 compiling
    processes on 2 cores. Instead worker gwI compiles share I (:func:`_compile_share`)
    before its first test, then waits for the other share if another worker is compiling
    it (a worker that gets no tests compiles nothing: its share then compiles as the tests
    need it). Inside pytest's clock; nothing on a warm cache."""
    from ptetc_fdm.sim import precompile

    info = getattr(request.config, "workerinput", None)
    if info is None or not precompile.cold():
        return
    marks = tmp_path_factory.getbasetemp().parent
    mine = int(info["workerid"].removeprefix("gw"))
    if mine < 2:
        (marks / f"share-{mine}.started").touch()
        try:
            _compile_share(mine, tmp_path_factory.mktemp("compile"))
        finally:
            (marks / f"share-{mine}.done").touch()
    t_end = time.monotonic() + COMPILE_WAIT_S
    while time.monotonic() < t_end and any((marks / f"share-{i}.started").exists()
                                           and not (marks / f"share-{i}.done").exists() for i in (0, 1)):
        time.sleep(0.2)
