"""Session set-up: with an empty numba cache (a fresh clone), the kernels are compiled once
before the test workers start.

Otherwise both pytest-xdist workers meet the empty cache in their first runs and compile
the same kernels at the same time, each on its own core (about 40 s each).
"""

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: What compiles the kernels most of the suite's runs use: a first run (the law, the plants,
#: the log and trigger kernels), then one with actuators, sensors, a network and wind.
WARM_UP = (("scenarios/paper.yaml", "--plant", "analytic", "--set", "duration_s=0.01"),
           ("scenarios/realistic.yaml", "--plant", "analytic", "--set", "duration_s=0.2",
            "--set", "network.switches=[]", "--set", "network.failures=[]"))


def pytest_configure(config):
    if hasattr(config, "workerinput"):          # (an xdist worker: its controller did it)
        return
    from ptetc_fdm.sim import precompile

    if not precompile.cold():
        return
    with tempfile.TemporaryDirectory() as tmp:
        for i, args in enumerate(WARM_UP):
            # (a failure here is not the suite's: the tests that fly the same runs report it)
            subprocess.run([sys.executable, "-m", "ptetc_fdm", "run", *args, "--out", f"{tmp}/{i}", "--quiet"],
                           cwd=ROOT, capture_output=True, timeout=900)
