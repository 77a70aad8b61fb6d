"""The performance targets (issues 5, 9, 10 and 19), measured side by side.

    python benchmarks/bench.py [--repeat R] [--quick] [--no-startup] [--no-cli]     (make bench)

F is the floor of the JSBSim plant: the scenario's own FDMs (matched environment:
4 substeps per step) stepped for all its steps by a bare loop that writes the 10
input properties (thrust, surfaces, d_v, d_w) and reads the 15 state properties of
every UAV at every step, and does nothing else. The inputs it writes are those the
closed-loop JSBSim run held (replayed from its log), so F flies the same trajectory.

"Run" is everything that grows with the run: runner.fly, i.e. run_closed_loop (plant
reset, law, triggers, monitor, recording, plant steps) writing log.csv while it runs
and events.csv at the end. Logging's share is that against the same loop recording in
memory only.
Start-up (imports, scenario, runner.build, the JSBSim model load, the compiled
kernels loaded from numba's cache) is measured in a fresh process.

In fresh processes too (unless --no-cli): the end-to-end `ptetc run` of the scenario
on both plants (loop, logs, summary, figures; wall time, as a ratio to F, and peak
RSS), and against it, each repetition right after it, `ptetc_fdm.simulate` of the
same scenario in this (warm) process: "ptetc run - simulate" is what the command
adds to the in-memory closed loop (start-up, files, summary, figures); the first run with an empty numba cache (NUMBA_CACHE_DIR a new temporary
directory: every kernel a 0.05 s JSBSim run uses is compiled), and the peak RSS of the
paper scenario over 60 s and 600 s on the analytic plant with log_every 100 (memory
must not grow with the duration).

Every timing is the minimum over --repeat interleaved repetitions (the machine may
be shared); ratios are formed from those minima. Exit status 1 when a target is
missed, 2 when a run stops early.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from benchmarks.scenarios import PAPER, paper, ring_team  # noqa: E402
from ptetc_fdm.sim import runner  # noqa: E402
from ptetc_fdm.plants import make_plant  # noqa: E402
from ptetc_fdm.sim.loop import ArrayRecorder, run_closed_loop  # noqa: E402

TARGETS = {
    "jsbsim_run / F": 1.3,
    "analytic_run / F": 1.0,
    "per-UAV-step cost N=100 / N=3": 0.3,
    "logging / JSBSim run": 0.05,
    "start-up (s)": 3.0,
    "ptetc run --plant jsbsim / F": 1.5,
    "ptetc run - simulate, jsbsim (s)": 1.5,
    "ptetc run - simulate, analytic (s)": 1.5,
    "first run, empty cache (s)": 15.0,
    "peak RSS 600 s analytic (MB)": 400.0,
    "peak RSS 600 s / 60 s": 1.1,
    "trivial Python law - its kernel (us/step)": 10.0,
    "LQR law / ptetc, analytic": 2.0,
    "LQR law / ptetc, jsbsim": 2.0,
    "PID law / ptetc, analytic": 2.0,
    "PID law / ptetc, jsbsim": 2.0,
}


def loop_only(setup, plant):
    """(s, recorder): run_closed_loop recording in memory, no files."""
    scen = setup.scenario
    rec = ArrayRecorder(setup.grid.shape[0], scen.n_uav)
    t0 = time.perf_counter()
    res = run_closed_loop(plant, setup.controller, setup.thrust_trigger, setup.surface_trigger,
                          setup.grid, scen.initial_states(), None, None, recorder=rec,
                          stop_on_band_exit=scen.stop_on_band_exit, inputs=setup.inputs)
    elapsed = time.perf_counter() - t0
    if res.stopped:
        raise SystemExit(f"bench: the run stopped early: {res.stopped}")
    return elapsed, rec


def logged_run(setup, plant, out: Path) -> float:
    """s of runner.fly: the closed loop writing log.csv (while it runs) and events.csv."""
    t0 = time.perf_counter()
    _, stop = runner.fly(setup, plant, out)
    elapsed = time.perf_counter() - t0
    if stop is not None:
        raise SystemExit(f"bench: the run stopped early: {stop}")
    return elapsed


def floor_f(plant, rec, x0, dist) -> float:
    """F: the bare FDM loop over the same steps with the run's held inputs."""
    n_steps, n = rec.n, plant.n_uav
    plant.reset(x0, rec.thrust_held[0], rec.surf_held[0])
    u = np.concatenate([rec.thrust_held[:n_steps, :, None], rec.surf_held[:n_steps],
                        dist[0][:n_steps], dist[1][:n_steps]], axis=2).tolist()
    runs, sets, gets = plant._run, plant._set, plant._get
    pre = range(plant.substeps - 1)
    t0 = time.perf_counter()
    for k in range(n_steps):
        row = []
        uk = u[k]
        for i in range(n):
            run, s, v = runs[i], sets[i], uk[i]
            for _ in pre:
                run()
            s[0](v[0]); s[1](v[1]); s[2](v[2]); s[3](v[3]); s[4](v[4])
            s[5](v[5]); s[6](v[6]); s[7](v[7]); s[8](v[8]); s[9](v[9])
            run()
            row.extend([g() for g in gets[i]])
    return time.perf_counter() - t0


def plant_steps(plant, rec, x0, dist) -> float:
    """The same replay through JSBSimPlant.step (the wrapper's cost over F)."""
    n_steps = rec.n
    th, sh = np.ascontiguousarray(rec.thrust_held[:n_steps]), np.ascontiguousarray(rec.surf_held[:n_steps])
    plant.reset(x0, th[0], sh[0])
    t0 = time.perf_counter()
    for k in range(n_steps):
        plant.step(th[k], sh[k], dist[0][k], dist[1][k])
    return time.perf_counter() - t0


def scaling(sizes, duration_s, repeat):
    """Closed loop on the analytic plant (in-memory recording, no CSV): s per UAV-step."""
    out = {}
    for n in sizes:
        setup = runner.build(ring_team(n, duration_s), plant="analytic")
        best = np.inf
        scen = setup.scenario
        for _ in range(repeat):
            plant = make_plant("analytic", setup.params, n, scen.dt_s)
            rec = ArrayRecorder(setup.grid.shape[0], n)     # (allocated outside the timing)
            t0 = time.perf_counter()
            res = run_closed_loop(plant, setup.controller, setup.thrust_trigger,
                                  setup.surface_trigger, setup.grid, scen.initial_states(),
                                  None, None, recorder=rec, inputs=setup.inputs)
            best = min(best, time.perf_counter() - t0)
            if res.stopped:
                raise SystemExit(f"bench: ring of {n} stopped: {res.stopped}")
        out[n] = best / (setup.grid.shape[0] * n)
    return out


_STARTUP = r"""
import time, sys
t0 = time.perf_counter()
sys.path.insert(0, {root!r})
from ptetc_fdm.sim import runner
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.plants import make_plant
scen = scenario.load({paper!r}).with_changes(duration_s=0.001)
setup = runner.build(scen, plant={plant!r})
plant = make_plant(setup.plant_kind, setup.params, scen.n_uav, scen.dt_s, setup.environment, scen.aircraft)
runner.fly(setup, plant, {out!r})
print(time.perf_counter() - t0)
"""


def startup(plant: str, out: Path, repeat: int) -> tuple[float, float]:
    """(wall s of a fresh process up to a built, ready and flown-one-step run, in-process s)."""
    code = _STARTUP.format(root=str(ROOT), paper=str(PAPER), plant=plant, out=str(out))
    best = (np.inf, np.inf)
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t0
        best = min(best, (wall, float(r.stdout.split()[-1])))
    return best


def cpu_model() -> str:
    """The CPU's model name (/proc/cpuinfo), or the platform's processor string."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.processor() or "unknown CPU"


# `ptetc` in a fresh process that reports its peak RSS: VmHWM of its own memory map (the
# rusage of a child counts the RSS of the process it was forked from, this one's).
_CLI = r"""
import atexit, resource, sys
def peak():
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    try:
        kb = next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
    except (OSError, StopIteration):
        pass
    sys.stderr.write(f"\nPEAK_KB {kb}\n")
atexit.register(peak)
from ptetc_fdm.cli import main
sys.exit(main(sys.argv[1:]))
"""


def child(args, env=None) -> tuple[float, float]:
    """(wall s, peak RSS MB) of `ptetc args...` in a fresh process; exits if it fails."""
    with tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", _CLI, *map(str, args)], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=err)
        wall = time.perf_counter() - t0
        err.seek(0)
        text = err.read().decode(errors="replace")
    if proc.returncode != 0:
        raise SystemExit(f"bench: ptetc {' '.join(map(str, args))} failed ({proc.returncode}): {text[-500:]}")
    return wall, int(text.rsplit("PEAK_KB", 1)[1].split()[0]) / 1024.0


def scenario_file(tmp: Path, seconds: float | None, log_every: int | None = None) -> Path:
    """The paper scenario file with another duration and log_every."""
    text = PAPER.read_text()
    lines = []
    for line in text.splitlines():
        if seconds is not None and line.startswith("duration_s:"):
            line = f"duration_s: {seconds}"
        if log_every is not None and line.startswith("log_every:"):
            line = f"log_every: {log_every}"
        lines.append(line)
    path = tmp / f"paper_{seconds}_{log_every}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def simulated(scen_path: Path, plant: str) -> float:
    """s of ``ptetc_fdm.simulate`` of the scenario file in this process (build and loop)."""
    from ptetc_fdm import api

    t0 = time.perf_counter()
    res = api.simulate(api.load(scen_path), plant=plant)
    elapsed = time.perf_counter() - t0
    if not res.completed:
        raise SystemExit(f"bench: the run stopped early: {res.meta['stop_reason']}")
    return elapsed


def run_overhead(tmp: Path, seconds: float | None, repeat: int) -> dict:
    """{plant: (best wall of `ptetc run` in a fresh process, its peak RSS MB, best s of
    simulate here)}, the two alternated run by run."""
    scen = scenario_file(tmp, seconds)
    out = {}
    for plant in ("jsbsim", "analytic"):
        simulated(scen, plant)                          # (warm: kernels loaded)
        runs, sims = [], []
        for r in range(repeat):                         # (a new directory each: a used --out is refused)
            runs.append(child(["run", str(scen), "--plant", plant, "--out", str(tmp / f"cli_{plant}_{r}"),
                               "--quiet"]))
            sims.append(simulated(scen, plant))
        out[plant] = (*min(runs), min(sims))
    return out


def cli_runs(tmp: Path, seconds: float | None, repeat: int) -> dict:
    """End-to-end `ptetc run` per plant (best wall of ``repeat``, its peak RSS, the best
    simulate beside it: :func:`run_overhead`), the first run with an empty cache, and the
    peak RSS over 60 s and 600 s (analytic, log_every 100)."""
    ptetc = ["run"]
    out = run_overhead(tmp, seconds, repeat)
    cold = []
    for r in range(repeat):                             # (a new, empty cache each)
        env = {**os.environ, "NUMBA_CACHE_DIR": tempfile.mkdtemp(prefix="ptetc_numba_cache_", dir=tmp)}
        cold.append(child(ptetc + [str(scenario_file(tmp, 0.05)), "--plant", "jsbsim",
                                   "--out", str(tmp / f"cli_cold_{r}"), "--quiet"], env=env))
    out["cold"] = min(cold)
    for seconds_long in (60.0, 600.0):
        out[seconds_long] = child(ptetc + [str(scenario_file(tmp, seconds_long, 100)), "--plant", "analytic",
                                           "--out", str(tmp / f"cli_{seconds_long:g}s"), "--quiet"])
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="repetitions (the minimum counts)")
    ap.add_argument("--quick", action="store_true", help="a 10 s paper scenario (F scales with it)")
    ap.add_argument("--no-startup", action="store_true", help="skip the fresh-process start-up")
    ap.add_argument("--no-cli", action="store_true",
                    help="skip the end-to-end CLI runs, the empty-cache compile and the memory runs")
    ap.add_argument("--overhead-only", action="store_true",
                    help="only the rows 'ptetc run - simulate' (both plants)")
    args = ap.parse_args(argv)
    duration = 10.0 if args.quick else None
    if args.overhead_only:
        return overhead_only(duration, args.repeat)
    scen = paper(duration)
    jsb = runner.build(scen, plant="jsbsim")
    ana = runner.build(scen, plant="analytic")
    x0 = scen.initial_states()
    n_steps = jsb.grid.shape[0]
    tmp = Path(tempfile.mkdtemp(prefix="ptetc_bench_"))
    for d in ("jsbsim", "analytic", "startup"):
        (tmp / d).mkdir()

    # warm-up: compiled kernels loaded (or compiled, once) before anything is timed
    for kind in ("jsbsim", "analytic"):
        short = runner.build(paper(0.05), plant=kind)
        logged_run(short, make_plant(kind, short.params, 3, scen.dt_s, short.environment), tmp / kind)

    t = {k: np.inf for k in ("F", "plant.step", "jsb loop", "jsb run", "ana loop", "ana run")}

    def best(key, value):
        t[key] = min(t[key], value)

    for r in range(args.repeat):
        plant = make_plant("jsbsim", jsb.params, 3, scen.dt_s, jsb.environment, scen.aircraft)
        loop, rec = loop_only(jsb, plant)
        best("jsb loop", loop)
        best("F", floor_f(plant, rec, x0, jsb.disturbances))
        best("plant.step", plant_steps(plant, rec, x0, jsb.disturbances))
        plant.close()
        plant = make_plant("jsbsim", jsb.params, 3, scen.dt_s, jsb.environment, scen.aircraft)
        best("jsb run", logged_run(jsb, plant, tmp / "jsbsim"))
        plant.close()
        best("ana loop", loop_only(ana, make_plant("analytic", ana.params, 3, scen.dt_s))[0])
        best("ana run", logged_run(ana, make_plant("analytic", ana.params, 3, scen.dt_s), tmp / "analytic"))
        print(f"  repeat {r + 1}: F {t['F']:.2f} s, JSBSim run {t['jsb run']:.2f} s, "
              f"analytic run {t['ana run']:.2f} s", flush=True)
    scal = scaling((3, 10, 30, 100), 1.0 if args.quick else 2.0, max(args.repeat, 5))
    st = (np.nan, np.nan) if args.no_startup else startup("jsbsim", tmp / "startup", args.repeat)
    cli = None if args.no_cli else cli_runs(tmp, duration, args.repeat)
    from benchmarks import laws
    law_t = laws.rows(scen, loop_only, args.repeat, ROOT)

    F = t["F"]
    got = {
        "jsbsim_run / F": t["jsb run"] / F,
        "analytic_run / F": t["ana run"] / F,
        "per-UAV-step cost N=100 / N=3": scal[100] / scal[3],
        "logging / JSBSim run": t["jsb run"] / t["jsb loop"] - 1.0,
        "start-up (s)": st[0],
        "ptetc run --plant jsbsim / F": np.nan if cli is None else cli["jsbsim"][0] / t["F"],
        "ptetc run - simulate, jsbsim (s)": np.nan if cli is None else cli["jsbsim"][0] - cli["jsbsim"][2],
        "ptetc run - simulate, analytic (s)": np.nan if cli is None else cli["analytic"][0] - cli["analytic"][2],
        "first run, empty cache (s)": np.nan if cli is None else cli["cold"][0],
        "peak RSS 600 s analytic (MB)": np.nan if cli is None else cli[600.0][1],
        "peak RSS 600 s / 60 s": np.nan if cli is None else cli[600.0][1] / cli[60.0][1],
        "trivial Python law - its kernel (us/step)": (law_t["trivial", "analytic"]
                                                      - law_t["trivial kernel", "analytic"]) * 1e6 / n_steps,
        **{f"{name} law / ptetc, {p}": law_t[name, p] / law_t["ptetc", p]
           for name in laws.EXAMPLES for p in ("analytic", "jsbsim")},
    }
    us = 1e6 / n_steps
    size = (tmp / "jsbsim" / "log.csv").stat().st_size / 1e6
    print()
    print(f"machine: {cpu_model()}, {os.cpu_count()} cores, Python {sys.version.split()[0]}, "
          f"numpy {np.__version__}")
    print(f"paper scenario: 3 UAVs, {scen.duration_s:g} s, dt {scen.dt_s * 1e3:g} ms ({n_steps} steps), "
          f"trigger {jsb.thrust_trigger.name}, log_every {scen.log_every} (log.csv {size:.0f} MB); "
          f"best of {args.repeat}")
    print()
    print(f"  F (bare FDM loop, 4 substeps, property I/O)  {F:7.2f} s  {F * us:7.1f} us/step")
    print(f"    JSBSimPlant.step on the same inputs        {t['plant.step']:7.2f} s  {t['plant.step'] * us:7.1f} us/step")
    print(f"  JSBSim run: closed loop, logs in memory      {t['jsb loop']:7.2f} s  {t['jsb loop'] * us:7.1f} us/step")
    print(f"              with log.csv and events.csv      {t['jsb run']:7.2f} s  = {got['jsbsim_run / F']:.2f} F")
    print(f"  analytic run: closed loop, logs in memory    {t['ana loop']:7.2f} s  {t['ana loop'] * us:7.1f} us/step")
    print(f"                with log.csv and events.csv    {t['ana run']:7.2f} s  = {got['analytic_run / F']:.2f} F")
    print("  scaling, analytic plant, ring topology, closed loop (no CSV):")
    for n, c in scal.items():
        print(f"    N = {n:3d}: {c * 1e6:6.2f} us per UAV-step  ({c * n * 1e6:7.1f} us per step)")
    if not args.no_startup:
        print(f"  start-up, fresh process (imports, scenario, build, JSBSim load, cached kernels, 1 step): "
              f"{st[0]:.2f} s wall ({st[1]:.2f} s inside Python)")
    if cli is not None:
        print("  fresh processes (`ptetc run`, wall time and peak RSS):")
        for plant in ("jsbsim", "analytic"):
            wall, rss, sim = cli[plant]
            print(f"    ptetc run --plant {plant:8s} {wall:7.2f} s  = {wall / F:.2f} F   peak RSS {rss:6.0f} MB")
            print(f"      simulate (warm process)      {sim:7.2f} s   ptetc run - simulate {wall - sim:5.2f} s")
        wall, rss = cli["cold"]
        print(f"    first run, empty numba cache (0.05 s, jsbsim) {wall:6.2f} s   peak RSS {rss:6.0f} MB")
        for seconds_long in (60.0, 600.0):
            wall, rss = cli[seconds_long]
            print(f"    {seconds_long:3.0f} s analytic, log_every 100  {wall:7.2f} s   peak RSS {rss:6.0f} MB")
    print("  user laws (docs/controllers.md), closed loop in memory:")
    for (name, p), s in law_t.items():
        print(f"    {name:15s} {p:8s} {s:7.2f} s  {s * us:7.1f} us/step")
    print()
    return verdict(got)


def verdict(got: dict) -> int:
    """Print each measured row against its target; 1 if one is missed, else 0."""
    failed = []
    for name, limit in TARGETS.items():
        if name not in got:
            continue
        value = got[name]
        if np.isnan(value):
            print(f"  {name:34s}  skipped")
            continue
        ok = value <= limit
        failed += [] if ok else [name]
        print(f"  {name:34s} {value:7.3f}  target <= {limit:<5g} {'met' if ok else 'MISSED'}")
    print()
    print("all targets met" if not failed else f"targets missed: {', '.join(failed)}")
    return 1 if failed else 0


def overhead_only(duration, repeat: int) -> int:
    """--overhead-only: `ptetc run` in fresh processes against simulate here, both plants."""
    tmp = Path(tempfile.mkdtemp(prefix="ptetc_bench_"))
    got = {}
    for plant, (wall, rss, sim) in run_overhead(tmp, duration, repeat).items():
        print(f"  ptetc run --plant {plant:8s} {wall:6.2f} s (peak RSS {rss:4.0f} MB), simulate {sim:6.2f} s: "
              f"ptetc run - simulate {wall - sim:5.2f} s")
        got[f"ptetc run - simulate, {plant} (s)"] = wall - sim
    print()
    return verdict(got)


if __name__ == "__main__":
    sys.exit(main())
