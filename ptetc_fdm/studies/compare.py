"""`ptetc compare`: the paper's comparisons side by side, on both plants.

One scenario, eight independent runs (each in its own directory under the output):

    {analytic, jsbsim} x {periodic, fixed, relative}  with the prescribed-time law
    {analytic, jsbsim} x baseline (sampled every step)

run in parallel processes, then a report from the run directories alone
(their summary.json, computed from the CSVs; the logs for the figures):

    report.md    Table 3 analogue for every UAV with the paper's numbers; settling,
                 errors, constraint violations, control effort; the claims table
                 (claim, value on each plant, verdict); figures
    report.csv   one row per run and UAV, every number of the tables
    figures/     Fig. 3 (controllers), Fig. 5 (event counts), plants overlaid

A run that stops (SimulationStopped) still has its logs and summary and enters
the report as 'stopped'; a run that fails otherwise is recorded with its error
and the others go on. A worker process that dies (killed, out of memory) fails
only its own run, after one retry in a fresh process; Ctrl-C terminates the
workers and the report covers what finished (the rest 'not run'). See
docs/analysis.md for every definition.
"""

from __future__ import annotations

import csv
import json
import shutil
import signal
import time
import traceback
from contextlib import contextmanager
from multiprocessing import get_context
from multiprocessing.connection import wait
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.analysis.files import read_meta
from ptetc_fdm.analysis.summary import SUMMARY_FILE, quantity, read_summary, run_files, summarize
from ptetc_fdm.control.laws import short_name
from ptetc_fdm.errors import ConfigError

PLANTS = ("analytic", "jsbsim")
TRIGGERS = ("periodic", "fixed", "relative")
#: The runs of a comparison per plant: the law's triggers and the baseline.
KINDS = TRIGGERS + ("baseline",)
#: The paper's Table 3 (UAV 1: thrust, surfaces) by trigger.
PAPER_TABLE3 = {"periodic": (40000, 40000), "fixed": (21059, 6222), "relative": (5698, 3231)}
TRIGGER_NAMES = {"periodic": "periodic (Controller 1)", "fixed": "static / fixed (Controller 2)",
                 "relative": "relative (proposed)"}
PAPER_CONSENSUS_S = 0.6
REPORT_FILE, CSV_FILE = "report.md", "report.csv"


class RunSpec(NamedTuple):
    name: str
    plant: str
    law: str
    trigger: str


def plan(plants=PLANTS, kinds=KINDS, law: str = "ptetc") -> list[RunSpec]:
    """The runs of a comparison (JSBSim first: the slower ones start first); ``kinds``: the
    triggers of the law under test ``law`` and 'baseline' to fly (default all)."""
    order = sorted(plants, key=lambda p: p != "jsbsim")
    tag = short_name(law)
    runs = [RunSpec(f"{p}-{tag}-{tr}", p, law, tr) for p in order for tr in TRIGGERS if tr in kinds]
    runs += [RunSpec(f"{p}-baseline-periodic", p, "baseline", "periodic") for p in order if "baseline" in kinds]
    return runs


def _result(spec: RunSpec, out, status: str, message: str = "", wall_s: float | None = None) -> dict:
    return {"name": spec.name, "plant": spec.plant, "law": spec.law, "trigger": spec.trigger,
            "dir": str(out), "status": status, "message": message, "wall_s": wall_s}


def run_one(scenario, spec: RunSpec, out: str, environment: str | None = None) -> dict:
    """One run into ``out`` (cleared first); never raises. ``scenario`` is a path or a Scenario.

    Returns {name, plant, law, trigger, dir, status ('completed' | 'stopped' | 'failed'),
    message, wall_s}."""
    from ptetc_fdm.sim import runner
    from ptetc_fdm.scenario import schema as sc
    from ptetc_fdm.errors import SimulationStopped

    t0 = time.perf_counter()
    res = _result(spec, out, "completed")
    try:
        if Path(out).exists():      # a stale run of an earlier comparison must not be reported
            shutil.rmtree(out)
        scen = sc.load(scenario) if isinstance(scenario, (str, Path)) else scenario
        setup = runner.build(scen, plant=spec.plant, trigger=spec.trigger,
                             environment=environment, law=spec.law)
        runner.run(setup, Path(out), progress=False, force=True)
    except SimulationStopped as exc:
        res["status"], res["message"] = "stopped", str(exc)
    except Exception as exc:  # noqa: BLE001 - recorded in the report, the others go on
        res["status"] = "failed"
        res["message"] = f"{type(exc).__name__}: {exc}"
        res["traceback"] = traceback.format_exc(limit=6)
    res["wall_s"] = time.perf_counter() - t0
    return res


def _reusable(d: Path, scen, spec: RunSpec, environment: str | None) -> bool:
    """Whether run directory d holds a finished run (completed or stopped) of this scenario
    and run spec: a sound meta.json and summary.json (anything damaged: run it again)."""
    try:
        _, _, meta = run_files(d)
        read_summary(d)
    except ConfigError:
        return False
    env = "analytic" if spec.plant == "analytic" else (environment or scen.environment)
    # an interrupted or failed run is not done (meta.json before 'status' existed: completed)
    status = meta.get("status", "completed" if meta["completed"] else "stopped")
    return (status in ("completed", "stopped") and meta["scenario"] == scen.name and meta["duration_s"] == scen.duration_s
            and meta["dt_s"] == scen.dt_s
            and (meta["plant"], meta["controller"], meta["trigger"], meta["environment"])
            == (spec.plant, spec.law, spec.trigger, env))


def _worker(conn, run, args) -> None:
    """A worker process: one run, its result sent back. It starts with SIGINT ignored:
    Ctrl-C is the parent's to handle (it stops the comparison, terminates the workers)."""
    try:
        result = run(*args)
    except Exception as exc:  # noqa: BLE001 - run_one never raises; a stand-in might
        result = _result(args[1], args[2], "failed", f"{type(exc).__name__}: {exc}")
    conn.send(result)
    conn.close()


@contextmanager
def _on_sigint(handler):
    """``handler`` for SIGINT meanwhile (where this is the main thread; elsewhere unchanged)."""
    try:
        previous = signal.signal(signal.SIGINT, handler)
    except ValueError:
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _run_here(specs, run_args, report) -> None:
    """Every spec in this process, one after the other. Ctrl-C stops the comparison
    also when the run it interrupts catches it (a run stops cleanly on Ctrl-C)."""
    interrupted = []

    def on_sigint(signum, frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    with _on_sigint(on_sigint):
        for spec in specs:
            try:
                report(spec, run_one(*run_args(spec)), "")
            except KeyboardInterrupt:
                return
            if interrupted:
                return


def _death(exitcode) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            pass
    return f"exit status {exitcode}"


def _run_in_processes(specs, run_args, jobs: int, report) -> None:
    """Every spec in its own spawned process, ``jobs`` at a time; ``report(spec, result,
    note)`` for each. A process that dies without a result (killed, out of memory) fails
    only its own run, which is retried once in a fresh process. Ctrl-C: the runs not
    started stay so, the running ones are terminated."""
    ctx = get_context("spawn")
    queue, active, deaths = list(specs), {}, {}
    try:
        while queue or active:
            while queue and len(active) < jobs:
                spec = queue.pop(0)
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_worker, args=(send, run_one, run_args(spec)), daemon=True)
                active[recv] = (proc, spec)
                with _on_sigint(signal.SIG_IGN):    # inherited by the child, also while it starts up
                    proc.start()
                send.close()            # the child holds the only write end: its death is EOF here
            for recv in wait(list(active)):
                proc, spec = active.pop(recv)
                try:
                    result = recv.recv()
                except EOFError:
                    result = None
                recv.close()
                proc.join()
                if result is None:
                    deaths[spec.name] = deaths.get(spec.name, 0) + 1
                    why = f"worker process died ({_death(proc.exitcode)})"
                    if deaths[spec.name] < 2:
                        report(spec, None, why + "; retrying in a fresh process")
                        queue.insert(0, spec)
                        continue
                    result = _result(spec, run_args(spec)[2], "failed", why + " twice")
                elif spec.name in deaths:
                    result["message"] = (result["message"] + " " if result["message"] else "") + \
                        "(retried: the first worker process died)"
                report(spec, result, "")
    except KeyboardInterrupt:
        for proc, _ in active.values():
            proc.terminate()
        for proc, _ in active.values():
            proc.join(10)
            if proc.is_alive():
                proc.kill()
                proc.join()


def run_all(scenario, out: Path, jobs: int = 2, environment: str | None = None,
            plants=PLANTS, progress: bool = True, resume: bool = False, kinds=KINDS,
            law: str = "ptetc") -> list[dict]:
    """Every run of :func:`plan` (``plants``, ``kinds``), ``jobs`` at a time, each in its own
    process (jobs = 1: in this process, one after the other), with a progress bar; results
    in plan order.
    ``resume``: keep the runs already finished in ``out`` (same scenario name, duration
    and step; a damaged or incomplete directory is run again), run the others. Ctrl-C
    stops promptly: the runs not finished are returned with status 'not run'."""
    from tqdm import tqdm

    from ptetc_fdm.scenario import schema as sc
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    all_specs = plan(plants, kinds, law)
    results: dict[str, dict] = {}
    if resume:
        scen = sc.load(scenario) if isinstance(scenario, (str, Path)) else scenario
        kept = {s.name for s in all_specs if _reusable(out / s.name, scen, s, environment)}
        for r in results_from_dirs(out, plants, kinds, law):
            if r["name"] in kept:
                r["message"] = (r["message"] + " " if r["message"] else "") + "(kept from an earlier run)"
                results[r["name"]] = r
    specs = [s for s in all_specs if s.name not in results]
    bar = tqdm(total=len(specs), unit="run", desc="compare", disable=not progress)

    def report(spec, r, note):
        if r is None:
            bar.write(f"  {spec.name}: {note}")
            return
        results[spec.name] = r
        bar.write(f"  {spec.name}: {r['status']}" + (f" ({r['message']})" if r["message"] else "")
                  + (f" [{r['wall_s']:.0f} s]" if r.get("wall_s") else ""))
        bar.update(1)

    def run_args(s):
        return scenario, s, str(out / s.name), environment

    try:
        if jobs <= 1:
            _run_here(specs, run_args, report)
        else:
            _run_in_processes(specs, run_args, jobs, report)
    finally:
        bar.close()
    return [results.get(s.name) or _result(s, out / s.name, "not run", "interrupted (Ctrl-C) before it finished")
            for s in all_specs]


def results_from_dirs(out: Path, plants=PLANTS, kinds=KINDS, law: str = "ptetc") -> list[dict]:
    """The runs of :func:`plan` as found in ``out`` (no running): status from each
    directory's meta.json ('failed' where it is missing or damaged)."""
    results = []
    for s in plan(plants, kinds, law):
        d = Path(out) / s.name
        try:
            meta = read_meta(d)
            results.append(_result(s, d, "completed" if meta["completed"] else "stopped",
                                   meta["stop_reason"] or ""))
        except ConfigError as exc:
            results.append(_result(s, d, "failed", str(exc)))
    return results


def load_summaries(results: list[dict]) -> list[dict]:
    """Each result with its run's summary (summary.json, else recomputed from the CSVs,
    else None with the reason in its message); none for a run not run or refused before it
    wrote anything (its message says why)."""
    for r in results:
        d = Path(r["dir"])
        r["summary"] = None
        if r["status"] == "not run" or (r["status"] == "failed" and not d.exists()):
            continue
        try:
            r["summary"] = read_summary(d)
            continue
        except ConfigError as exc:
            damaged = (d / SUMMARY_FILE).exists() and str(exc)
        try:
            with np.errstate(all="ignore"):
                r["summary"] = summarize(d)
            if damaged:
                r["message"] += f"; {damaged}: recomputed from the logs"
        except ConfigError as exc:
            r["message"] += ("; " if r["message"] else "") + f"no summary: {exc}"
    return results


def compare(scenario, out: Path, jobs: int = 2, environment: str | None = None,
            plants=PLANTS, progress: bool = True, report_only: bool = False,
            resume: bool = False, kinds=KINDS, law: str | None = None) -> dict:
    """Run everything, then write report.md, report.csv and figures/; returns the report
    as a dict (runs, claims, baseline statement). ``report_only``: no runs, the report
    from the run directories already in ``out``; ``resume``: run only what is missing;
    ``kinds``: the runs per plant (:func:`plan`; a claim without its run reads 'no data');
    ``law``: the law under test (default: the scenario's controller.law, the prescribed-time
    law where that is the baseline; docs/controllers.md)."""
    from ptetc_fdm.scenario import schema as sc
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    scen = sc.load(scenario) if isinstance(scenario, (str, Path)) else scenario
    src = str(scenario) if isinstance(scenario, (str, Path)) else scenario
    if law is None:
        law = scen.controller.law if scen.controller.law != "baseline" else LAW
    t0 = time.perf_counter()
    if report_only:
        return write_report(scen, out, load_summaries(results_from_dirs(out, plants, kinds, law)), plants=plants)
    results = load_summaries(run_all(src, out, jobs, environment, plants, progress, resume, kinds, law))
    return write_report(scen, out, results, wall_s=time.perf_counter() - t0, plants=plants)


# ---------------------------------------------------------------- the report
def _get(results, plant, law, trigger):
    """The result of plant, trigger and law: 'baseline', or LAW for the law under test
    (whatever its name)."""
    for r in results:
        if r["plant"] == plant and _role(r["law"]) == law and r["trigger"] == trigger:
            return r
    return None


#: The role of the law under test in the report's lookups (the prescribed-time law, or a user law).
LAW = "ptetc"


def _role(law: str) -> str:
    return "baseline" if law == "baseline" else LAW


def _law_params(results) -> dict:
    """The law under test's params (its runs' summaries), {} for the built-in laws."""
    return next((r["summary"].get("law_params", {}) for r in results
                 if r["law"] != "baseline" and r.get("summary")), {})


def _params_note(results) -> str:
    params = _law_params(results)
    return "" if not params else " with params " + ", ".join(f"{k} = {json.dumps(v)}" for k, v in params.items())


def law_title(results) -> str:
    """How the report names the law under test: 'prescribed-time law', or 'law NAME'."""
    name = law_under_test(results)
    return "prescribed-time law" if name == LAW else f"law {short_name(name)}"


def law_under_test(results) -> str:
    """The name of the law the comparison tests (not the baseline)."""
    return next((r["law"] for r in results if r["law"] != "baseline"), LAW)


def _summary(results, plant, law, trigger):
    r = _get(results, plant, law, trigger)
    return None if r is None else r.get("summary")


def _num(x, fmt=".3g", none="-"):
    if x is None:
        return none
    if isinstance(x, int):
        return f"{x:,}"
    return format(x, fmt)


def csv_rows(results: list[dict]) -> list[dict]:
    """One row per run and UAV: everything the report's tables show, and more."""
    rows = []
    for r in results:
        s = r.get("summary")
        base = {"run": r["name"], "plant": r["plant"], "controller": r["law"], "trigger": r["trigger"],
                "status": r["status"], "t_end_s": None if s is None else s["t_end_s"]}
        if s is None:
            rows.append({**base, "uav": None})
            continue
        for u in s["uavs"]:
            row = {**base, "uav": u["uav"]}
            for ch in ("thrust", "surfaces"):
                e = u["events"][ch]
                row[f"{ch}_events"] = e["count"]
                row[f"{ch}_min_gap_s"] = e["min_inter_event_s"]
                row[f"{ch}_median_gap_s"] = e["median_inter_event_s"]
                row[f"{ch}_one_step_share"] = e["one_step_share"]
            for name, tr in u["tracking"].items():
                unit = "mps" if tr["unit"] == "m/s" else "deg"
                c = u["constraints"][name]
                row[f"{name}_settling_time_s"] = tr["settling_time_s"]
                row[f"{name}_max_err_after_settling_{unit}"] = tr["max_abs_error_after_settling"]
                row[f"{name}_max_err_after_Tc_{unit}"] = tr["max_abs_error_after_Tc"]
                row[f"{name}_violations"] = c["violations"]
                row[f"{name}_worst_margin_{unit}"] = c["worst_margin"]
            e, p = u["effort"], u["peaks"]
            row["int_abs_T_Ns"] = e["thrust_Ns"]
            row["int_abs_delta_deg_s"] = e["surfaces_deg_s"]
            row["peak_abs_T_N"] = p["thrust_held_N"]
            row["peak_abs_delta_deg"] = p["surface_held_deg"]
            row["peak_abs_rate_degps"] = p["rate_degps"]
            row["finite"] = p["finite"]
            rows.append(row)
    return rows


def write_csv(path: Path, rows: list[dict]) -> None:
    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for row in rows:
            w.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in keys})


def _att_max(u, key):
    vals = [u["tracking"][n][key] for n in ("phi", "theta", "psi")]
    return None if any(v is None for v in vals) else max(vals)


def _att_settle(u):
    vals = [u["tracking"][n]["settling_time_s"] for n in ("phi", "theta", "psi")]
    return None if any(v is None for v in vals) else max(vals)


def _violations(s) -> list[str]:
    """'UAV i var (n rows, worst m unit, first at t s)' for every violated band."""
    out = []
    for u in s["uavs"]:
        for name, c in u["constraints"].items():
            if c["violations"]:
                out.append(f"UAV {u['uav']} {name}: {c['violations']:,} rows outside, worst "
                           f"{c['worst_margin']:.3g} {c['unit']}, first at {c['first_violation_s']:.3f} s")
    return out


def _stopped_note(r):
    if r is None or r["status"] == "not run":
        return "not run"
    if r["status"] == "failed" or r.get("summary") is None:
        return f"failed: {r['message']}"
    if r["status"] == "stopped":
        return f"stopped at t = {r['summary']['t_end_s']:.3f} s: {r['message']}"
    return ""


# ---------------------------------------------------------------- claims
def limits_text(cl: dict) -> str:
    """The peak commands against their limits (a summary's ``command_limits``), one phrase."""
    th, lim = cl["commanded"]["thrust_N"], cl["limits"]["thrust_N"]
    surf = max((abs(v) for k, r in cl["commanded"].items() if k != "thrust_N" for v in r if v is not None),
               default=None)
    slim = min(min(abs(v) for v in r) for k, r in cl["limits"].items() if k != "thrust_N")
    return (f"commanded thrust {quantity(th[0])} .. {quantity(th[1])} N against {lim[0]:g} .. {lim[1]:g} N, "
            f"peak commanded |delta| {quantity(surf)} deg against {slim:g} deg ({cl['source']})")


def evaluate_claims(results: list[dict], plant: str) -> list[dict]:
    """The paper's claims on one plant: [{claim, measured, verdict}]; the proposed
    controller is the prescribed-time law with the relative trigger."""
    rel = _get(results, plant, "ptetc", "relative")
    srel = None if rel is None else rel.get("summary")
    per = _summary(results, plant, "ptetc", "periodic")
    fix = _summary(results, plant, "ptetc", "fixed")
    base = _get(results, plant, "baseline", "periodic")
    sbase = None if base is None else base.get("summary")
    claims = []

    def add(claim, measured, verdict):
        claims.append({"claim": claim, "measured": measured, "verdict": verdict})

    nodata = "no data (" + _stopped_note(rel) + ")" if srel is None else None
    # 1. consensus within 0.6 s
    c1 = f"consensus within {PAPER_CONSENSUS_S:g} s"
    if nodata:
        add(c1, nodata, "no data")
    else:
        team = srel["team"]
        ts = team["settling_time_s"]
        b = srel["settle_bands"]
        init_v = max(abs(u["tracking"]["V"]["initial_error"] or 0.0) for u in srel["uavs"])
        init_a = max(abs(u["tracking"][n]["initial_error"] or 0.0) for u in srel["uavs"]
                     for n in ("phi", "theta", "psi"))
        meas = (f"all tracking errors inside {b['m/s']:g} m/s / {b['deg']:g} deg from "
                f"{_num(ts, '.3f', 'never')} s on (start: {init_v:.3g} m/s, {init_a:.3g} deg)")
        if rel["status"] != "completed":
            add(c1, meas + "; " + _stopped_note(rel), "no verdict (stopped)")
        else:
            add(c1, meas, "holds" if ts is not None and ts <= PAPER_CONSENSUS_S else "fails")
    # 2. states within their bands
    c2 = "states within their bands"
    if nodata:
        add(c2, nodata, "no data")
    else:
        team = srel["team"]
        others = []
        for lab, s in (("periodic", per), ("fixed", fix)):
            if s is not None:
                others.append(f"{lab} {s['team']['violations']:,}")
        wm = team["worst_margin"]
        meas = (f"{team['violations']:,} rows outside (" + ", ".join(others) + "); smallest margin "
                f"{_num(wm['m/s'])} m/s, {_num(wm['deg'])} deg")
        viol = _violations(srel)
        if viol:
            meas += "; " + "; ".join(viol)
        verdict = "holds" if team["violations"] == 0 else "fails"
        if rel["status"] != "completed" and verdict == "holds":
            verdict = "no verdict (stopped)"
        add(c2, meas, verdict)
    # 3-4. fewer events than periodic / static triggering
    for lab, trig, other in (("periodic", "periodic", per), ("static (fixed)", "fixed", fix)):
        c = f"fewer events than {lab} triggering"
        if nodata or other is None:
            add(c, nodata or "no data (" + _stopped_note(_get(results, plant, "ptetc", trig)) + ")",
                "no data")
            continue
        pairs, fewer, parts = 0, 0, []
        for u, v in zip(srel["uavs"], other["uavs"]):
            for ch, sym in (("thrust", "T"), ("surfaces", "delta")):
                a, o = u["events"][ch]["count"], v["events"][ch]["count"]
                pairs += 1
                fewer += a < o
                parts.append(f"UAV {u['uav']} {sym} {a:,} vs {o:,}")
        meas = "; ".join(parts)
        if srel["t_end_s"] != other["t_end_s"]:
            meas += " (runs of different length)"
        verdict = "holds" if fewer == pairs else ("fails" if fewer == 0 else f"partly ({fewer} of {pairs})")
        add(c, meas, verdict)
    # 5. no Zeno behaviour
    c5 = "no Zeno behaviour"
    if nodata:
        add(c5, nodata, "no data")
    else:
        gaps = [u["events"][ch]["min_inter_event_s"] for u in srel["uavs"] for ch in ("thrust", "surfaces")
                if u["events"][ch]["min_inter_event_s"] is not None]
        shares = {ch: [u["events"][ch]["one_step_share"] for u in srel["uavs"]
                       if u["events"][ch]["one_step_share"] is not None] for ch in ("thrust", "surfaces")}
        dt = srel["dt_s"]
        mg = min(gaps) if gaps else None
        sh = ", ".join(f"{ch} {100 * min(v):.1f}-{100 * max(v):.1f} %" for ch, v in shares.items() if v)
        meas = (f"smallest inter-event time {_num(mg, '.4g')} s = {_num(None if mg is None or not dt else mg / dt, '.3g')} "
                f"step(s); one-step gaps: {sh or '-'}")
        verdict = ("holds (sampled: at most one event per step by construction)"
                   if mg is None or (dt and mg >= dt * 0.999) else "fails")
        add(c5, meas, verdict)
    # 6. all signals bounded
    c6 = "all signals bounded"
    if nodata:
        add(c6, nodata, "no data")
    else:
        pk = lambda key: max((u["peaks"][key] for u in srel["uavs"] if u["peaks"][key] is not None),  # noqa: E731
                             default=None)
        finite = all(u["peaks"]["finite"] for u in srel["uavs"])
        meas = (f"peaks: |Tx| {_num(pk('thrust_held_N'), '.4g')} N, |delta| {_num(pk('surface_held_deg'), '.4g')} deg, "
                f"|w| {_num(pk('rate_degps'), '.4g')} deg/s; all logged states and inputs finite: {finite}")
        cl = srel.get("command_limits")
        if cl:
            meas += "; " + limits_text(cl)
        if rel["status"] == "completed" and finite:
            verdict = "holds (over the run; " + (
                "no limits to check" if not cl else
                f"commands beyond the plausible limits: {', '.join(cl['exceeded'])}" if cl["exceeded"] else
                "commands within the plausible limits") + ")"
        elif not finite:
            verdict = "fails"
        else:
            verdict = "no verdict (stopped)"
            meas += "; " + _stopped_note(rel)
        add(c6, meas, verdict)
    # 7. better than the comparison controller (Fig. 3)
    c7 = "within the bands where the comparison controller [52] is not (Fig. 3)"
    if nodata or sbase is None:
        add(c7, nodata or "no data (baseline " + _stopped_note(base) + ")", "no data")
    else:
        vb, vr = sbase["team"]["violations"], srel["team"]["violations"]
        vp = None if per is None else per["team"]["violations"]
        meas = (f"rows outside: baseline {vb:,}, proposed {vr:,}" + ("" if vp is None else f", periodic {vp:,}")
                + f"; settling: baseline {_num(sbase['team']['settling_time_s'], '.3f', 'never')} s, proposed "
                f"{_num(srel['team']['settling_time_s'], '.3f', 'never')} s; max error after Tc: baseline "
                f"{_num(sbase['team']['max_abs_error_after_Tc']['m/s'])} m/s, "
                f"{_num(sbase['team']['max_abs_error_after_Tc']['deg'])} deg, proposed "
                f"{_num(srel['team']['max_abs_error_after_Tc']['m/s'])} m/s, "
                f"{_num(srel['team']['max_abs_error_after_Tc']['deg'])} deg")
        if base["status"] == "stopped":
            meas += f"; baseline {_stopped_note(base)}"
        if vb > 0 and vr == 0:
            verdict = "holds"
        elif vb == 0 and vr == 0:
            verdict = "not shown: neither leaves a band"
        elif vr > 0 and vb == 0:
            verdict = "fails: only the proposed controller leaves a band"
        else:
            verdict = "fails: both leave bands"
        add(c7, meas, verdict)
    return claims


def _and(words: list[str]) -> str:
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]


def baseline_statement(results: list[dict], plants) -> str:
    """One plain sentence per plant: does the baseline violate a band the
    prescribed-time law (relative, and periodic) keeps?"""
    lines, title = [], law_title(results)
    for p in plants:
        b = _get(results, p, "baseline", "periodic")
        sb = None if b is None else b.get("summary")
        pt = {tr: _summary(results, p, "ptetc", tr) for tr in TRIGGERS}
        if sb is None:
            lines.append(f"- {p}: the baseline run gave no data ({_stopped_note(b)}).")
            continue
        viol = _violations(sb)
        pt_v = {tr: (None if s is None else s["team"]["violations"]) for tr, s in pt.items()}
        pt_txt = ", ".join(f"{tr} {_num(v)}" for tr, v in pt_v.items())
        stop = f" The baseline run stopped: {b['message']}." if b["status"] == "stopped" else ""
        if not viol:
            lines.append(f"- {p}: **the baseline does not leave any band** on this scenario "
                         f"({title}, rows outside: {pt_txt}).{stop}")
        else:
            keeps = [tr for tr, v in pt_v.items() if v == 0]
            who = (f"while the {title} keeps every band with the {_and(keeps)} trigger"
                   + ("s" if len(keeps) > 1 else "")
                   if keeps else f"and so does the {title}")
            lines.append(f"- {p}: **the baseline leaves a band** ({'; '.join(viol)}) {who} "
                         f"(rows outside: {pt_txt}).{stop}")
    return "\n".join(lines)


# ---------------------------------------------------------------- figures
def make_figures(out: Path, results: list[dict], plants) -> list[tuple[str, str]]:
    """Fig. 3 (prescribed-time vs baseline) and Fig. 5 (event counts) per plant, and the
    plants overlaid (relative trigger). Returns (caption, relative path) pairs."""
    from ptetc_fdm.analysis import plots
    from ptetc_fdm.analysis.summary import read_run

    title = law_title(results)
    figdir = out / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    figs = []
    cache = {}

    def data(r):
        if r is None or r.get("summary") is None:
            return None
        if r["name"] not in cache:
            try:
                cache[r["name"]] = read_run(r["dir"])
            except ConfigError as exc:       # logs damaged after their summary was written
                cache[r["name"]] = None
                r["message"] += ("; " if r["message"] else "") + f"no figures: {exc}"
        return cache[r["name"]]

    meta0 = next((data(r)[2] for r in results if data(r) is not None), None)
    if meta0 is None:
        return figs
    bands, tc = meta0["settle_bands"], meta0["prescribed_time_s"]
    for p in plants:
        rel, base = _get(results, p, "ptetc", "relative"), _get(results, p, "baseline", "periodic")
        pair = [(lab, data(r)) for lab, r in ((f"{title}, relative", rel), ("baseline, periodic", base))
                if data(r) is not None]
        if pair:
            f1, f2 = figdir / f"fig3_states_{p}.png", figdir / f"fig3_errors_{p}.png"
            plots.plot_states_with_bands([(lab, d[0]) for lab, d in pair], f1)
            plots.plot_tracking_errors([(lab, d[0]) for lab, d in pair], f2, bands, tc)
            figs += [(f"Fig. 3 analogue ({p}): states and bands, {title} vs baseline",
                      f"figures/{f1.name}"),
                     (f"Tracking errors ({p}): {title} vs baseline", f"figures/{f2.name}")]
        counts = {}
        for tr in TRIGGERS:
            d = data(_get(results, p, "ptetc", tr))
            if d is not None:
                counts[TRIGGER_NAMES[tr]] = plots.event_counts(d[1])
        if counts:
            f = figdir / f"fig5_events_{p}.png"
            plots.plot_event_counts(counts, f, title=f"Event counts ({p}), {title}")
            figs.append((f"Fig. 5 analogue ({p}): events per UAV and channel", f"figures/{f.name}"))
        d = data(_get(results, p, "ptetc", "relative"))
        if d is not None:
            f = figdir / f"fig4_intervals_{p}.png"
            plots.plot_inter_event_times([("relative", d[1])], f)
            figs.append((f"Fig. 4 analogue ({p}): inter-event intervals, relative trigger", f"figures/{f.name}"))
    both = [(p, data(_get(results, p, "ptetc", "relative"))) for p in plants]
    both = [(p, d) for p, d in both if d is not None]
    if len(both) > 1:
        f1, f2 = figdir / "plants_states.png", figdir / "plants_errors.png"
        plots.plot_states_with_bands([(p, d[0]) for p, d in both], f1)
        plots.plot_tracking_errors([(p, d[0]) for p, d in both], f2, bands, tc)
        figs += [(f"Plants overlaid: states, {title}, relative trigger", f"figures/{f1.name}"),
                 ("Plants overlaid: tracking errors, relative trigger", f"figures/{f2.name}")]
    return figs


# ---------------------------------------------------------------- report.md
def _cell(c) -> str:
    return str(c).replace("|", "\\|").replace("\n", " ")


def _md_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A markdown table; '|' inside cells is escaped."""
    out = ["| " + " | ".join(_cell(h) for h in header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    return out


def display_order(results: list[dict], plants=PLANTS) -> list[dict]:
    """Results by plant (as given), then periodic, fixed, relative, baseline."""
    rank = {(law, tr): i for i, (law, tr) in enumerate([(LAW, t) for t in TRIGGERS] + [("baseline", "periodic")])}
    return sorted(results, key=lambda r: (list(plants).index(r["plant"]) if r["plant"] in plants else 99,
                                          rank.get((_role(r["law"]), r["trigger"]), 99)))


def write_report(scen, out: Path, results: list[dict], wall_s: float | None = None,
                 plants=PLANTS) -> dict:
    """report.md, report.csv and figures/ from the runs' summaries; returns the report dict."""
    out = Path(out)
    results = display_order(results, plants)
    rows = csv_rows(results)
    write_csv(out / CSV_FILE, rows)
    claims = {p: evaluate_claims(results, p) for p in plants}
    statement = baseline_statement(results, plants)
    figs = make_figures(out, results, plants)
    n_uav = scen.n_uav
    law, title = law_under_test(results), law_title(results)
    L = [f"# Comparison report: {scen.name}", ""]
    L += [f"Scenario `{scen.source}`: {scen.description or scen.name}. {n_uav} UAVs, "
          f"{scen.duration_s:g} s at dt = {scen.dt_s:g} s; JSBSim environment: "
          f"{next((r['summary']['environment'] for r in results if r['plant'] == 'jsbsim' and r.get('summary')), '-')}; "
          f"stop_on_band_exit: {scen.stop_on_band_exit}. "
          f"Settling bands {scen.analysis.settle_speed_mps:g} m/s, {scen.analysis.settle_angle_deg:g} deg; "
          f"Tc = {scen.controller.constants.Tc_s:g} s." + (f" Wall time {wall_s:.0f} s." if wall_s else ""), ""]
    L += ["Every number below comes from the run directories (their summary.json, computed from "
          "log.csv and events.csv; `ptetc analyze DIR` reproduces it). Definitions: docs/analysis.md. "
          f"The proposed controller is the {title} with the relative trigger; the baseline is "
          "the linear command-filtered backstepping of `controller.baseline`, sampled every step."
          + ("" if law == LAW else f" The law under test is `{law}`" + _params_note(results) + "."), ""]
    # runs
    L += ["## Runs", ""]
    L += _md_table(["run", "plant", "controller", "trigger", "status", "t_end [s]", "wall [s]", "note"],
                   [[f"[{r['name']}]({r['name']}/)", r["plant"], r["law"], r["trigger"], r["status"],
                     _num(None if r.get("summary") is None else r["summary"]["t_end_s"], ".3f"),
                     _num(r.get("wall_s"), ".0f"), r["message"]] for r in results])
    L += [""]
    # Table 3
    L += ["## Events (Table 3 analogue)", "",
          "Transmissions per UAV over the run (thrust T / surfaces delta). The paper's Table 3 gives UAV 1 "
          "only, for 40 s at 1 ms.", ""]
    head = ["plant", "controller / trigger"] + [f"UAV {i} T / delta" for i in range(1, n_uav + 1)] + \
        ["paper UAV 1 T / delta"]
    trows = []
    for p in plants:
        for role, tr in [(LAW, t) for t in TRIGGERS] + [("baseline", "periodic")]:
            s = _summary(results, p, role, tr)
            label = ("baseline, periodic" if role == "baseline" else TRIGGER_NAMES[tr] if law == LAW
                     else f"{short_name(law)}, {tr}")
            cells = []
            for i in range(n_uav):
                if s is None or i >= len(s["uavs"]):
                    cells.append("-")
                else:
                    e = s["uavs"][i]["events"]
                    cells.append(f"{e['thrust']['count']:,} / {e['surfaces']['count']:,}")
            paper = PAPER_TABLE3.get(tr) if role == LAW and law == LAW else None
            trows.append([p, label] + cells + ["-" if paper is None else f"{paper[0]:,} / {paper[1]:,}"])
    L += _md_table(head, trows) + [""]
    # tracking
    L += ["## Tracking and constraints", "",
          "Per run and UAV: settling time into the settling bands (speed; attitude: the latest of roll, pitch, "
          "yaw), the largest |error| after settling and after Tc, logged rows with a state outside its band "
          "(all four variables) and the smallest band margin (negative: outside).", ""]
    head = ["run", "UAV", "settle V [s]", "settle att [s]", "max err V after settle [m/s]",
            "max err att after settle [deg]", "max err V after Tc [m/s]", "max err att after Tc [deg]",
            "rows outside", "worst margin V [m/s]", "worst margin att [deg]"]
    rws = []
    for r in results:
        s = r.get("summary")
        if s is None:
            rws.append([r["name"], "-"] + ["-"] * 9)
            continue
        for u in s["uavs"]:
            c = u["constraints"]
            wm_att = min((c[n]["worst_margin"] for n in ("phi", "theta", "psi") if c[n]["worst_margin"] is not None),
                         default=None)
            rws.append([r["name"], u["uav"], _num(u["tracking"]["V"]["settling_time_s"], ".3f", "never"),
                        _num(_att_settle(u), ".3f", "never"),
                        _num(u["tracking"]["V"]["max_abs_error_after_settling"], ".3g"),
                        _num(_att_max(u, "max_abs_error_after_settling"), ".3g"),
                        _num(u["tracking"]["V"]["max_abs_error_after_Tc"], ".3g"),
                        _num(_att_max(u, "max_abs_error_after_Tc"), ".3g"),
                        f"{sum(ci['violations'] for ci in c.values()):,}",
                        _num(c["V"]["worst_margin"], ".3g"), _num(wm_att, ".3g")])
    L += _md_table(head, rws) + [""]
    # effort
    L += ["## Control effort", "",
          "Integrals over the run of the applied (held) inputs: |Tx| in kN s and |delta_a| + |delta_e| + "
          "|delta_r| in deg s; peaks of the held inputs and of the law's commands (T_cmd_N, *_cmd_rad). The "
          "paper has no actuator limits; the commands are checked against plausible ones (the aircraft's "
          "actuators, else those of its actuated twin), listed below the table, and never clipped by the check.", ""]
    head = ["run", "UAV", "int |T| dt [kN s]", "int |delta| dt [deg s]", "peak |T| [N]", "peak |delta| [deg]",
            "peak |T cmd| [N]", "peak |delta cmd| [deg]", "peak |w| [deg/s]"]
    rws, lims = [], []
    for r in results:
        s = r.get("summary")
        if s is None:
            rws.append([r["name"]] + ["-"] * 8)
            continue
        if s.get("command_limits"):
            lims.append(f"- {r['name']}: {limits_text(s['command_limits'])}; beyond them: "
                        + (", ".join(s["command_limits"]["exceeded"]) or "none"))
        for u in s["uavs"]:
            e, pk = u["effort"], u["peaks"]
            rws.append([r["name"], u["uav"], f"{e['thrust_Ns'] / 1e3:.4g}", f"{e['surfaces_deg_s']:.4g}",
                        _num(pk["thrust_held_N"], ".4g"), _num(pk["surface_held_deg"], ".4g"),
                        _num(pk["thrust_cmd_N"], ".4g"), _num(pk["surface_cmd_deg"], ".4g"),
                        _num(pk["rate_degps"], ".4g")])
    L += _md_table(head, rws) + [""] + (lims + [""] if lims else [])
    # claims
    L += ["## The paper's claims", "",
          f"Measured on the proposed controller ({title}, relative trigger) on each plant.", ""]
    names = [c["claim"] for c in claims[plants[0]]]
    head = ["claim"] + [h for p in plants for h in (f"{p}: measured", f"{p}: verdict")]
    rws = []
    for i, name in enumerate(names):
        row = [name]
        for p in plants:
            row += [claims[p][i]["measured"], f"**{claims[p][i]['verdict']}**"]
        rws.append(row)
    L += _md_table(head, rws) + [""]
    L += [f"## Does the baseline leave a band the {title} keeps?", "", statement, ""]
    # figures
    if figs:
        L += ["## Figures", ""]
        for cap, rel in figs:
            L += [f"**{cap}**", "", f"![{cap}]({rel})", ""]
        L += ["Each run's own figure set (states and bands, tracking errors, inter-event times, event counts) "
              + ("is in its directory, `<run>/figures/`." if scen.analysis.figures else
                 "is not drawn (the scenario's `analysis.figures` is false): `ptetc plot <run>` draws it."), ""]
    (out / REPORT_FILE).write_text("\n".join(L))
    report = {"scenario": scen.name, "law": law, "law_params": _law_params(results), "runs": [{k: v for k, v in r.items() if k != "summary"} for r in results],
              "claims": claims, "baseline": statement, "figures": [p for _, p in figs]}
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    from ptetc_fdm.studies.compare_html import write_compare_html
    write_compare_html(out, report, figs)
    return report


def format_claims(report: dict) -> str:
    """The claims table as plain text (for the terminal)."""
    lines = []
    for plant, claims in report["claims"].items():
        lines.append(f"{plant}:")
        for c in claims:
            lines.append(f"  {c['claim']:<70} {c['verdict']}")
    lines += ["", report["baseline"].replace("**", "")]
    return "\n".join(lines)
