"""The Python API in memory against `ptetc run`, on a scenario's plants (docs/api.md).

    python benchmarks/api_time.py [analytic] [jsbsim] [--scenario scenarios/paper.yaml] [--repeat 2]

In one process: ptetc_fdm.simulate, then the first .log (the DataFrame of log.csv's
values) and .summary. Against it, `ptetc run --quiet` in a new process (start-up,
loop, log.csv and events.csv, the summary, four figures), into
a temporary directory. Each time is the best of --repeat, wall clock and CPU (all
threads; CPU time suffers less when the machine is shared); the load average is printed
beside.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

import ptetc_fdm


def in_memory(scenario, plant: str) -> tuple[float, float, float, float]:
    """Wall seconds for simulate, the first .log, the first .summary; CPU seconds of all three."""
    c0, t0 = time.process_time(), time.perf_counter()
    res = ptetc_fdm.simulate(scenario, plant=plant)
    t1 = time.perf_counter()
    res.log
    t2 = time.perf_counter()
    res.summary
    return t1 - t0, t2 - t1, time.perf_counter() - t2, time.process_time() - c0


def _children_cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def cli(path: str, plant: str, out: str) -> tuple[float, float]:
    """Wall and CPU seconds of `ptetc run` in a new process."""
    ptetc = os.path.join(os.path.dirname(sys.executable), "ptetc")
    c0, t0 = _children_cpu(), time.perf_counter()
    subprocess.run([ptetc, "run", path, "--plant", plant, "--out", out, "--quiet", "--force"],
                   check=True, capture_output=True)
    return time.perf_counter() - t0, _children_cpu() - c0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("plants", nargs="*", default=["analytic", "jsbsim"])
    parser.add_argument("--scenario", default="scenarios/paper.yaml")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    scenario = ptetc_fdm.load(args.scenario)
    print(f"{args.scenario}, best of {args.repeat}, {os.cpu_count()} cores")
    print(f"{'':>8} {'in memory, wall':^40} {'ptetc run':^22}")
    print(f"{'plant':>8} {'simulate':>9} {'.log':>6} {'.summary':>9} {'total':>7} {'CPU':>7} "
          f"{'wall':>10} {'CPU':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for plant in args.plants:
            mem = [in_memory(scenario, plant) for _ in range(args.repeat)]
            wall = min(mem, key=lambda m: sum(m[:3]))
            run = [cli(args.scenario, plant, os.path.join(tmp, plant)) for _ in range(args.repeat)]
            print(f"{plant:>8} {wall[0]:>7.2f} s {wall[1]:>4.2f} s {wall[2]:>7.2f} s {sum(wall[:3]):>5.2f} s "
                  f"{min(m[3] for m in mem):>5.2f} s {min(r[0] for r in run):>8.2f} s "
                  f"{min(r[1] for r in run):>7.2f} s")
    print("load average (1, 5, 15 min): " + ", ".join(f"{x:.1f}" for x in os.getloadavg()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
