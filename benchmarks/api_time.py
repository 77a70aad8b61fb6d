"""The Python API in memory against `ptetc run`, on a scenario's plants (docs/api.md).

    python benchmarks/api_time.py [analytic] [jsbsim] [--scenario scenarios/paper.yaml] [--repeat 2]

In one process: ptetc_fdm.simulate, then the first .log (the DataFrame of log.csv's
values) and .summary. Against it, `ptetc run --quiet` in a new process (start-up,
loop, log.csv and events.csv, the summary read back from them, four figures), into
a temporary directory. Each time is the best of --repeat; the load average is printed
beside (the machine may be shared).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

import ptetc_fdm


def in_memory(scenario, plant: str) -> tuple[float, float, float]:
    """Seconds for simulate, the first .log, the first .summary."""
    t0 = time.perf_counter()
    res = ptetc_fdm.simulate(scenario, plant=plant)
    t1 = time.perf_counter()
    res.log
    t2 = time.perf_counter()
    res.summary
    return t1 - t0, t2 - t1, time.perf_counter() - t2


def cli(path: str, plant: str, out: str) -> float:
    """Wall seconds of `ptetc run` in a new process."""
    ptetc = os.path.join(os.path.dirname(sys.executable), "ptetc")
    t0 = time.perf_counter()
    subprocess.run([ptetc, "run", path, "--plant", plant, "--out", out, "--quiet"],
                   check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("plants", nargs="*", default=["analytic", "jsbsim"])
    parser.add_argument("--scenario", default="scenarios/paper.yaml")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    scenario = ptetc_fdm.load(args.scenario)
    print(f"{args.scenario}, best of {args.repeat}, {os.cpu_count()} cores")
    print(f"{'plant':>8} {'simulate':>9} {'.log':>6} {'.summary':>9} {'in memory':>10} {'ptetc run':>10}")
    with tempfile.TemporaryDirectory() as tmp:
        for plant in args.plants:
            mem = min((in_memory(scenario, plant) for _ in range(args.repeat)), key=sum)
            run = min(cli(args.scenario, plant, os.path.join(tmp, plant)) for _ in range(args.repeat))
            print(f"{plant:>8} {mem[0]:>7.2f} s {mem[1]:>4.2f} s {mem[2]:>7.2f} s {sum(mem):>8.2f} s "
                  f"{run:>8.2f} s")
    print("load average (1, 5, 15 min): " + ", ".join(f"{x:.1f}" for x in os.getloadavg()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
