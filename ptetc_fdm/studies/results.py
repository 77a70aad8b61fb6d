"""`make results`: every run the documentation quotes, and the docs' generated regions.

    python -m ptetc_fdm.studies.results --out runs/results [--figures docs/figures] README.md docs/*.md
                                        [--jobs 2] [--render-only]

The runs, each in its own directory under OUT (the usual run directories):

    paper-matched/    `ptetc compare scenarios/paper.yaml` (both plants, JSBSim matched)
    paper-standard/   the same on JSBSim only, standard environment
    funnel/           `ptetc compare scenarios/funnel.yaml`
    networked/        `ptetc compare scenarios/networked.yaml` (sensors and network on)
    as-written/       the paper's law as written (Tf = 1 s, no gain cap), JSBSim, relative trigger,
                      matched and standard
    crosscheck-*/     `ptetc crosscheck scenarios/crosscheck.yaml` matched, standard, --attribute;
                      crosscheck_actuators.yaml, crosscheck_rate_limit.yaml (matched)
    actuators/        the paper scenario ideal, with actuators, with actuators and the command
                      filter, both plants, relative trigger (studies/actuators.py)
    breaking/         the breaking points of the actuator limits, both plants (studies/breaking.py)
    realistic/        scenarios/realistic.yaml on both plants, relative trigger, and again with the
                      same and another seed (studies/realistic.py)
    stress/           scenarios/stress.yaml, every variant of studies.stress on both plants
    aircraft/         `ptetc aircraft` (card.md, card.json, poles.png)
    wind-*/, crosscheck-wind-*/
                      the wind study (studies/wind.py: claims per turbulence level, cross-check
                      under wind, turbulence spectra)
    aerosonde/        the Aerosonde's card; scenarios/aerosonde.yaml, both plants, the paper's gains and
                      the airframe's, on aerosonde and aerosonde_actuated;
                      `ptetc ladder scenarios/aerosonde_realistic.yaml --runs relative`
                      (studies/aerosonde.py)
    modelerror/       the Aerosonde's open-loop model error, twin against JSBSim (studies/modelerror.py)
    sweep-*/          `ptetc sweep scenarios/sweeps/<name>.yaml` (SWEEPS), after the others, on a
                      LocalCluster of --jobs workers (members done are kept); sweep-laws/ is the
                      survival study of docs/laws.md (studies/laws.py)

two at a time in separate processes; then OUT/results.json (every number the docs quote,
read from those directories) and, in each markdown file given, every region

    <!-- results:begin NAME -->
    (generated)
    <!-- results:end NAME -->

(each marker alone on its line) rewritten from results.json (the prose around stays as
written), and the docs' figures copied from the runs (--figures). An unknown or unclosed
region is an error (one line, exit status 2).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.studies import actuators as A
from ptetc_fdm.studies import aerosonde as _aerosonde
from ptetc_fdm.studies import breaking as B
from ptetc_fdm.studies import compare as C
from ptetc_fdm.studies import laws as _laws
from ptetc_fdm.studies import modelerror as _modelerror
from ptetc_fdm.studies import realistic as R
from ptetc_fdm.studies import stress as S
from ptetc_fdm.studies import wind as _wind

COMMAND = "make results"
RESULTS_FILE = "results.json"
#: Compare groups: name -> (scenario file, JSBSim environment, plants).
GROUPS = {
    "paper-matched": ("paper.yaml", "matched", C.PLANTS),
    "paper-standard": ("paper.yaml", "standard", ("jsbsim",)),
    "funnel": ("funnel.yaml", None, C.PLANTS),
    "networked": ("networked.yaml", None, C.PLANTS),
}
#: The paper's law as written: what docs/controller.md 7a, 7b change back.
AS_WRITTEN = {"Tf_s": 1.0, "gain_cap": 0.0}
AS_WRITTEN_RUNS = {"jsbsim-matched-relative": "matched", "jsbsim-standard-relative": "standard"}
CROSSCHECKS = ("matched", "standard", "attribution")
#: The cross-checks with actuators (docs/actuators.md): directory -> scenario file (matched).
ACTUATOR_CROSSCHECKS = {"crosscheck-actuators": "crosscheck_actuators.yaml",
                        "crosscheck-rate-limit": "crosscheck_rate_limit.yaml"}
LIMITS_DIR = "actuators"
BREAKING_DIR = "breaking"
#: Sweeps (docs/sweeps.md): name -> sweep file under the scenarios folder.
SWEEPS = {"paper-ensemble": "sweeps/paper-ensemble.yaml", "thresholds": "sweeps/thresholds.yaml",
          "laws": "sweeps/laws.yaml", "laws-aerosonde": "sweeps/laws-aerosonde.yaml"}
REALISTIC_DIR = "realistic"
#: Figures of the docs (--figures DIR): file name -> its source under OUT.
FIGURES = {"paper_jsbsim_errors.png": "paper-matched/figures/fig3_errors_jsbsim.png",
           "funnel_analytic_states.png": "funnel/figures/fig3_states_analytic.png",
           "aircraft_poles.png": "aircraft/poles.png",
           "aerosonde_modelerror.png": "modelerror/modelerror.png"}
MODELERROR_DIR = "modelerror"
PLANT_LABEL = {("analytic", "analytic"): "analytic", ("jsbsim", "matched"): "JSBSim matched",
               ("jsbsim", "standard"): "JSBSim standard"}
VAR_NAME = {"V": "speed", "phi": "roll", "theta": "pitch", "psi": "yaw"}
#: Region markers, each alone on its line (a marker quoted inside a line is prose).
BEGIN = re.compile(r"^<!-- results:begin ([A-Za-z0-9_-]+) -->$", re.M)
END = re.compile(r"^<!-- results:end ([A-Za-z0-9_-]+) -->$", re.M)


# ---------------------------------------------------------------- the runs
def as_written(scenario):
    """The scenario with the paper's Tf and no gain cap."""
    ctl = scenario.controller
    consts = {**ctl.constants.model_dump(), "Tf_s": AS_WRITTEN["Tf_s"]}
    return scenario.with_changes(controller={**ctl.model_dump(), "constants": consts,
                                             "gain_cap": AS_WRITTEN["gain_cap"]})


def _crosscheck(path: str, out: str, kind: str) -> dict:
    """One cross-check (matched, standard) or the attribution into ``out``; never raises."""
    from ptetc_fdm.scenario import schema
    from ptetc_fdm.studies import crosscheck as X

    res = {"dir": out, "status": "completed", "message": ""}
    try:
        scen = schema.load(path)
        if kind == "attribution":
            X.attribute(scen, Path(out))
        else:
            X.crosscheck(scen, Path(out), environment=kind)
    except Exception as exc:  # noqa: BLE001 - recorded, the other runs go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def tasks(scenarios: Path, out: Path) -> list[tuple]:
    """(function, args) of every run: the JSBSim runs of the paper scenario first (the
    longest), the five-second funnel runs last."""
    from ptetc_fdm.scenario import schema

    runs = {group: [(C.run_one, (str(scenarios / name), spec, str(out / group / spec.name), env))
                    for spec in C.plan(plants)] for group, (name, env, plants) in GROUPS.items()}
    written = as_written(schema.load(scenarios / "paper.yaml"))
    slow = [t for g in ("paper-matched", "paper-standard") for t in runs[g] if t[1][1].plant == "jsbsim"]
    slow += [(C.run_one, (written, C.RunSpec(name, "jsbsim", "ptetc", "relative"),
                          str(out / "as-written" / name), env)) for name, env in AS_WRITTEN_RUNS.items()]
    rest = [t for t in runs["paper-matched"] if t[1][1].plant != "jsbsim"]
    rest += [(_crosscheck, (str(scenarios / "crosscheck.yaml"), str(out / f"crosscheck-{kind}"), kind))
             for kind in CROSSCHECKS]
    rest += [(_card, (str(out / "aircraft"),))]
    stress = schema.load(scenarios / "stress.yaml")
    rest += [(C.run_one, (stress.with_changes(changes), C.RunSpec(name, plant, "ptetc", "relative"),
                          str(out / "stress" / f"{plant}-{name}"), "matched"))
             for name, changes in S.variants() for plant in S.PLANTS]
    rest += [(_crosscheck, (str(scenarios / name), str(out / d), "matched")) for d, name in ACTUATOR_CROSSCHECKS.items()]
    slow += A.tasks(scenarios, out / LIMITS_DIR)
    rest += [(B.study_task, (str(scenarios / "paper.yaml"), name, str(out / BREAKING_DIR / name)))
             for name in B.ACTUATOR_STUDIES]
    rest += R.tasks(scenarios, out / REALISTIC_DIR)
    rest += [(_aerosonde.card_task, (str(out),))] + _aerosonde.tasks(scenarios, out)
    rest += [(_aerosonde.ladder_task, (str(scenarios), str(out)))]
    rest += [(_modelerror.task, (str(out / MODELERROR_DIR),))]
    return slow + rest + runs["networked"] + runs["funnel"] + _wind.tasks(scenarios, out, _crosscheck)


def _card(out: str) -> dict:
    """The aircraft card (`ptetc aircraft`, default speeds) into ``out``; never raises."""
    from ptetc_fdm.studies import card

    res = {"dir": out, "status": "completed", "message": ""}
    try:
        card.write(card.build(), Path(out))
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def run_everything(scenarios: Path, out: Path, jobs: int = 2) -> None:
    """Every task, ``jobs`` at a time in spawned processes; then the compare reports (from
    the tasks' results: a run refused before it wrote anything keeps its reason)."""
    from ptetc_fdm.scenario import schema

    todo = tasks(scenarios, out)
    t0 = time.perf_counter()
    done = {}
    with ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(fn, *args) for fn, args in todo]
        for i, fut in enumerate(futures, 1):
            res = fut.result()
            done[res["dir"]] = res
            note = f" ({res['message']})" if res["message"] else ""
            print(f"[{i}/{len(todo)}, {time.perf_counter() - t0:.0f} s] {res['dir']}: {res['status']}{note}",
                  flush=True)
    for group, (name, env, plants) in GROUPS.items():
        runs = [done[str(out / group / spec.name)] for spec in C.plan(plants)]
        (out / group).mkdir(parents=True, exist_ok=True)    # (where every run was refused)
        C.write_report(schema.load(scenarios / name), out / group, C.load_summaries(runs), plants=plants)
    run_sweeps(scenarios, out, jobs)


def run_sweeps(scenarios: Path, out: Path, jobs: int = 2) -> None:
    """Every sweep of SWEEPS into OUT/sweep-<name>, with its report."""
    from ptetc_fdm.studies.sweep import engine, report, spec

    for name, file in SWEEPS.items():
        t0 = time.perf_counter()
        counts = engine.run(spec.load(scenarios / file), out / f"sweep-{name}", workers=jobs, progress=False)
        report.write_report(out / f"sweep-{name}")
        print(f"[{time.perf_counter() - t0:.0f} s] {out}/sweep-{name}: {counts}", flush=True)
    for gains in _aerosonde.GAINS:          # the Aerosonde mission's ensembles (studies/aerosonde.py)
        res = _aerosonde.ensemble_task(str(scenarios), str(out), gains, jobs)
        print(f"{res['dir']}: {res['status']}" + (f" ({res['message']})" if res["message"] else ""), flush=True)


# ---------------------------------------------------------------- results.json
def _run(d: Path) -> dict:
    """status, message and summary of a run directory (summary None if it has none)."""
    meta_file, summ = d / "meta.json", d / "summary.json"
    if not meta_file.is_file():
        return {"status": "missing", "message": "no run directory with meta.json", "summary": None,
                "provenance": None}
    meta = json.loads(meta_file.read_text())
    return {"status": "completed" if meta.get("completed") else "stopped",
            "message": meta.get("stop_reason") or "", "provenance": meta.get("provenance"),
            "summary": json.loads(summ.read_text()) if summ.is_file() else None}


def elevator_zigzag(run_dir: Path, uav: int, min_steps: int = 100, visible_deg: float = 1.0) -> dict | None:
    """Where the held elevator of ``uav`` starts to zig-zag (its step-to-step change
    alternates sign every step) to the end of the log; None if the last ``min_steps``
    steps do not. Time and speed there; where a step first changes it by more than
    ``visible_deg`` and four values from there (deg); the last value and step change
    (deg); the final pitch error (deg)."""
    import numpy as np
    import pandas as pd

    log = pd.read_csv(run_dir / "log.csv", usecols=["t_s", "uav", "V_mps", "theta_rad", "theta_d_rad",
                                                     "de_held_rad"])
    rows = log[log["uav"] == uav]
    de = np.degrees(rows["de_held_rad"].to_numpy())
    d = np.diff(de)
    zig = d[1:] * d[:-1] < 0                 # zig[i]: de[i], de[i+1], de[i+2] go up-down or down-up
    k0 = 0 if zig.all() else int(np.flatnonzero(~zig)[-1]) + 1
    if zig.size - k0 < min_steps:
        return None
    t, v = rows["t_s"].to_numpy(), rows["V_mps"].to_numpy()
    err = np.degrees(rows["theta_rad"].to_numpy() - rows["theta_d_rad"].to_numpy())
    k1 = k0 + int(np.argmax(np.abs(d[k0:]) > visible_deg))   # the first step of the zig-zag above it
    return {"uav": uav, "t_s": float(t[k0]), "V_mps": float(v[k0]), "visible_t_s": float(t[k1]),
            "visible_deg": de[k1:k1 + 4].tolist(), "last_deg": float(de[-1]), "last_step_deg": float(abs(d[-1])),
            "t_end_s": float(t[-1]), "final_pitch_error_deg": float(err[-1])}


def collect(out: Path) -> dict:
    """Everything the regions quote, from the run directories under ``out``."""
    out = Path(out)
    runs, claims = {}, {}
    for group, (_, _, plants) in GROUPS.items():
        for spec in C.plan(plants):
            runs[f"{group}/{spec.name}"] = _run(out / group / spec.name)
        report = out / group / "report.json"
        if report.is_file():
            claims[group] = json.loads(report.read_text())["claims"]
    for name in AS_WRITTEN_RUNS:
        runs[f"as-written/{name}"] = _run(out / "as-written" / name)
    cross = {}
    for kind in CROSSCHECKS:
        f = out / f"crosscheck-{kind}" / ("attribution.json" if kind == "attribution" else "crosscheck.json")
        cross[kind] = json.loads(f.read_text()) if f.is_file() else None
    for d in ACTUATOR_CROSSCHECKS:
        f = out / d / "crosscheck.json"
        cross[d] = json.loads(f.read_text()) if f.is_file() else None
    network = {}
    for spec in C.plan(GROUPS["networked"][2]):
        events = out / "networked" / spec.name / "events.csv"
        if events.is_file():
            import pandas as pd
            status = pd.read_csv(events, usecols=["status"])["status"]
            network[spec.name] = {k: int(v) for k, v in status.value_counts().items()}
    periodic = out / "paper-standard" / "jsbsim-ptetc-periodic"
    zigzag = elevator_zigzag(periodic, 2) if (periodic / "log.csv").is_file() else None
    prov = next((r["provenance"] for r in runs.values() if r["provenance"]), None)
    stress = {}
    for name, _ in S.variants():
        for plant in S.PLANTS:
            r = _run(out / "stress" / f"{plant}-{name}")
            if r["status"] != "missing":
                stress[f"{plant}/{name}"] = S.row(r["summary"], r["status"], r["message"])
    card_file = out / "aircraft" / "card.json"
    sweeps = {name: json.loads((out / f"sweep-{name}" / "report.json").read_text())
              if (out / f"sweep-{name}" / "report.json").is_file() else None for name in SWEEPS}
    return {"command": COMMAND, "date": time.strftime("%Y-%m-%d", time.gmtime()), "provenance": prov,
            "runs": runs, "claims": claims, "crosscheck": cross, "standard_periodic_elevator": zigzag,
            "stress": stress, "aircraft_card": json.loads(card_file.read_text()) if card_file.is_file() else None,
            "actuator_limits": A.collect(out / LIMITS_DIR),
            "realistic": R.collect(out / REALISTIC_DIR),
            "network": network, "breaking": B.collect(out / BREAKING_DIR),
            "wind": _wind.collect(out), "sweeps": sweeps, "laws": _laws.collect(out / f"sweep-{_laws.SWEEP}"),
            "modelerror": _modelerror.collect(out / MODELERROR_DIR), **_aerosonde.collect_all(out)}


# ---------------------------------------------------------------- formatting
def _n(x, fmt=".3g", none="-"):
    """A number for a table: ints with thousands separators, floats by ``fmt`` ('big':
    whole numbers with separators from 100 on, else 3 digits)."""
    if fmt == "big" and x is not None and not isinstance(x, int):
        return f"{x:,.0f}" if abs(x) >= 100 else format(x, ".3g")
    return C._num(x, fmt, none)


def _summary(data, key):
    r = data["runs"].get(key)
    return None if r is None else r["summary"]


def _counts(s, i) -> str:
    if s is None or i >= len(s["uavs"]):
        return "-"
    e = s["uavs"][i]["events"]
    return f"{e['thrust']['count']:,} / {e['surfaces']['count']:,}"


def _never(s) -> str:
    """'UAV i var, ...': what never settles."""
    return ", ".join(f"UAV {u['uav']} {VAR_NAME[n]}" for u in s["uavs"] for n, tr in u["tracking"].items()
                     if tr["settling_time_s"] is None)


def _settling(s) -> str:
    """Team settling time (s), or 'never (UAV i var, ...)'."""
    if s is None:
        return "-"
    if s["team"]["settling_time_s"] is not None:
        return f"{s['team']['settling_time_s']:.3f}"
    return f"never ({_never(s)})"


def _min_gap_s(s):
    gaps = [u["events"][ch]["min_inter_event_s"] for u in s["uavs"] for ch in ("thrust", "surfaces")
            if u["events"][ch]["min_inter_event_s"] is not None]
    return min(gaps) if gaps else None


def _status_note(data, key) -> str:
    r = data["runs"].get(key)
    if r is None or r["summary"] is None:
        return "no data" + (f" ({r['message']})" if r and r["message"] else "")
    if r["status"] == "stopped":
        return f"stopped at t = {r['summary']['t_end_s']:.3f} s: {r['message']}"
    return ""


def _range(vals, fmt):
    vals = [v for v in vals if v is not None]
    if not vals:
        return "-"
    lo, hi = _n(min(vals), fmt), _n(max(vals), fmt)
    return lo if lo == hi else f"{lo}-{hi}"


CHAOS = ("Event counts of the fixed and relative rules are chaotic: a change in the last bits of the "
         "arithmetic (another numpy, numba or CPU) moves them by a few percent, single UAV-channel pairs "
         "by up to 40 % (docs/results.md); read them as approximate. Periodic and baseline runs "
         "reproduce to the last digit.")


# ---------------------------------------------------------------- the regions
def region_provenance(data) -> str:
    p = data["provenance"] or {}
    commit = p.get("git_commit")
    src = "no git checkout" if commit is None else f"commit {commit[:10]}" + (" + local changes" if p.get("git_dirty") else "")
    vers = ", ".join(f"{k} {p.get(k) or '?'}" for k in ("jsbsim", "numpy", "numba", "llvmlite", "pandas"))
    return (f"Generated by `{data['command']}` on {data['date']} from {src}: ptetc-fdm "
            f"{p.get('package') or '?'}, Python {p.get('python') or '?'}, {vers} (the pins of "
            f"constraints.txt). Do not edit by hand: the next `{data['command']}` rewrites it.")


PAPER_ROWS = [("paper-matched", "analytic", "analytic"), ("paper-matched", "jsbsim", "matched"),
              ("paper-standard", "jsbsim", "standard")]


def region_paper_table(data) -> str:
    head = ["plant", "trigger", "UAV 1 thrust", "UAV 1 surfaces", "UAV 2 T / delta", "UAV 3 T / delta",
            "min gap (ms)", "band violations", "latest settling (s)", "max |V-V_d| after Tc (m/s)",
            "max attitude error after Tc (deg)"]
    rows = []
    for group, plant, env in PAPER_ROWS:
        for tr in C.TRIGGERS:
            s = _summary(data, f"{group}/{plant}-ptetc-{tr}")
            label = [PLANT_LABEL[plant, env], tr]
            if s is None:
                rows.append(label + ["-"] * 9)
                continue
            u1 = s["uavs"][0]["events"]
            gap = _min_gap_s(s)
            rows.append(label + [f"{u1['thrust']['count']:,}", f"{u1['surfaces']['count']:,}",
                                 _counts(s, 1), _counts(s, 2),
                                 _n(None if gap is None else gap * 1e3, ".3g"),
                                 f"{s['team']['violations']:,}", _settling(s),
                                 _n(s["team"]["max_abs_error_after_Tc"]["m/s"]),
                                 _n(s["team"]["max_abs_error_after_Tc"]["deg"])])
    lines = C._md_table(head, rows)
    notes = [f"{PLANT_LABEL[p, e]}, {tr}: {_status_note(data, f'{g}/{p}-ptetc-{tr}')}"
             for g, p, e in PAPER_ROWS for tr in C.TRIGGERS if _status_note(data, f"{g}/{p}-ptetc-{tr}")]
    lines += [""] + (["Not completed: " + "; ".join(notes) + ".", ""] if notes else [])
    lines.append(CHAOS)
    return "\n".join(lines)


def _fewer(s_rel, s_other) -> tuple[int, list[str]]:
    """How many UAV-channel pairs have fewer events under s_rel, and the others."""
    fewer, worse = 0, []
    for u, v in zip(s_rel["uavs"], s_other["uavs"]):
        for ch, sym in (("thrust", "T"), ("surfaces", "delta")):
            a, o = u["events"][ch]["count"], v["events"][ch]["count"]
            fewer += a < o
            if a >= o:
                worse.append(f"UAV {u['uav']} {sym} {a:,} against {o:,}")
    return fewer, worse


def region_paper_claims(data) -> str:
    keys = [(PLANT_LABEL[p, e], f"{g}/{p}-ptetc-{tr}") for g, p, e in PAPER_ROWS for tr in C.TRIGGERS]
    sums = [(lab, k, _summary(data, k)) for lab, k in keys]
    have = [(lab, k, s) for lab, k, s in sums if s is not None]
    viol = sum(s["team"]["violations"] for _, _, s in have)
    out = [f"- **Constraint bands**: {viol:,} logged rows outside a band in the {len(have)} runs "
           f"(the state is checked against its band at every step)."]
    settled = [s["team"]["settling_time_s"] for _, _, s in have if s["team"]["settling_time_s"] is not None]
    never = [f"{lab} {k.rsplit('-', 1)[1]} ({_never(s)})" for lab, k, s in have
             if s["team"]["settling_time_s"] is None]
    out.append(f"- **Prescribed-time consensus (Tc = 3 s, paper: within 0.6 s)**: every error is inside "
               f"its settling band within {_range(settled, '.3f')} s and stays there to the end"
               + (f", except in {'; '.join(never)}." if never else " in every run."))
    parts = []
    for group, plant, env in PAPER_ROWS:
        rel, fix, per = (_summary(data, f"{group}/{plant}-ptetc-{tr}") for tr in ("relative", "fixed", "periodic"))
        if rel is None or fix is None or per is None:
            parts.append(f"{PLANT_LABEL[plant, env]}: no data")
            continue
        n_fix, worse = _fewer(rel, fix)
        n_per, _ = _fewer(rel, per)
        pairs = 2 * len(rel["uavs"])
        parts.append(f"{PLANT_LABEL[plant, env]}: UAV 1 {_counts(rel, 0)} against {_counts(fix, 0)} fixed; "
                     f"fewer than fixed for {n_fix} of {pairs} UAV-channel pairs"
                     + (f" (not: {', '.join(worse)})" if worse else "")
                     + f", fewer than periodic for {n_per} of {pairs}")
    out.append("- **Fewer events than periodic and static triggering** (relative against fixed, "
               "thrust / surfaces): " + "; ".join(parts) + ".")
    gaps = [_min_gap_s(s) / s["dt_s"] for _, _, s in have if _min_gap_s(s) is not None]
    out.append(f"- **No Zeno behaviour**: the smallest inter-event time is {_range(gaps, '.3g')} step "
               f"in every run (a sampled loop can do neither better nor worse than one step); the "
               f"share of one-step gaps is in each summary (`ptetc analyze`).")
    jsb = [s for lab, k, s in have if "jsbsim" in k]
    if jsb:
        peak = [max(u["thrust_command_range_N"][1] for u in s["uavs"]) for s in jsb]
        low = min(u["thrust_command_range_N"][0] for s in jsb for u in s["uavs"])
        out.append(f"- **Thrust** (JSBSim runs): the largest thrust command of a run is "
                   f"{_range([p / 1e3 for p in peak], '.2g')} kN, the smallest of all {_n(low, 'big')} N"
                   + (" (reverse thrust)" if low < 0 else "") + "; the paper has no thrust limit "
                   "and neither has this code.")
    return "\n".join(out)


def region_as_written(data) -> str:
    parts = []
    for name, env in AS_WRITTEN_RUNS.items():
        r = data["runs"][f"as-written/{name}"]
        s = r["summary"]
        if s is None:
            parts.append(f"{env}: no data ({r['message']})")
        elif r["status"] == "stopped":
            parts.append(f"{env}: the run stops, \"{r['message']}\"")
        else:
            st = _settling(s)
            parts.append(f"{env}: completes the {s['t_end_s']:.3g} s without leaving a band; latest "
                         f"settling {st}{'' if st.startswith('never') else ' s'}, max attitude error after Tc "
                         f"{_n(s['team']['max_abs_error_after_Tc']['deg'])} deg, UAV 1 events {_counts(s, 0)}")
    return "; ".join(parts) + "."


def region_standard_periodic(data) -> str:
    a = data["standard_periodic_elevator"]
    s = _summary(data, "paper-standard/jsbsim-ptetc-periodic")
    if a is None:
        return ("In this run no UAV's elevator zig-zags step by step to the end"
                + ("" if s is None else f" (latest settling: {_settling(s)})") + ".")
    seen = ", ".join(f"{v:+.3g}" for v in a["visible_deg"])
    return (f"From t = {a['t_s']:.2f} s (V = {a['V_mps']:.1f} m/s) to the end, UAV {a['uav']}'s elevator "
            f"zig-zags (its change alternates sign every step); the zig-zag passes 1 deg a step at "
            f"t = {a['visible_t_s']:.2f} s ({seen} deg ...) and reaches {a['last_step_deg']:,.0f} deg a step "
            f"at {a['t_end_s']:.0f} s (elevator {a['last_deg']:,.0f} deg); pitch error "
            f"{abs(a['final_pitch_error_deg']):.2g} deg at the end; latest settling: {_settling(s)}.")


def _compare_rows(data, group, plants):
    rows = []
    for p in plants:
        for law, tr in [("ptetc", t) for t in C.TRIGGERS] + [("baseline", "periodic")]:
            s = _summary(data, f"{group}/{p}-{law}-{tr}")
            rows.append((p, tr if law == "ptetc" else "baseline", law, s))
    return rows


def region_compare_paper(data) -> str:
    head = ["plant", "trigger", "UAV 1 T / delta", "UAV 2 T / delta", "UAV 3 T / delta", "rows outside",
            "latest settling (s)", "max err after Tc (m/s, deg)"]
    rows = []
    for p, tr, law, s in _compare_rows(data, "paper-matched", C.PLANTS):
        if s is None:
            rows.append([p, tr] + ["-"] * 6)
            continue
        err = s["team"]["max_abs_error_after_Tc"]
        rows.append([p, tr, _counts(s, 0), _counts(s, 1), _counts(s, 2), f"{s['team']['violations']:,}",
                     _settling(s), f"{_n(err['m/s'])}, {_n(err['deg'])}"])
    lines = C._md_table(head, rows) + [""]
    claims = data["claims"].get("paper-matched")
    if claims:
        names = [c["claim"] for c in next(iter(claims.values()))]
        lines += C._md_table(["claim (proposed: relative trigger)"] + [f"{p}: verdict" for p in claims],
                             [[n] + [f"**{claims[p][i]['verdict']}**" for p in claims]
                              for i, n in enumerate(names)]) + [""]
    pt = [s for p, tr, law, s in _compare_rows(data, "paper-matched", C.PLANTS) if law == "ptetc" and s]
    base = [s for p, tr, law, s in _compare_rows(data, "paper-matched", C.PLANTS) if law == "baseline" and s]
    rel = [s for s in pt if s["trigger"] == "relative"]
    if pt:
        wm = [s["team"]["worst_margin"] for s in pt]
        share = {p: [u["events"]["thrust"]["one_step_share"] for s in rel if s["plant"] == p for u in s["uavs"]]
                 for p in C.PLANTS}
        lines.append(
            f"Prescribed-time runs: smallest band margins {_n(min(w['m/s'] for w in wm))} m/s and "
            f"{_n(min(w['deg'] for w in wm))} deg; one-step gaps (relative, thrust) "
            + ", ".join(f"{_range([100 * x for x in v if x is not None], '.2g')} % on {p}" for p, v in share.items())
            + f"; peaks over the relative runs |Tx| {_range([u['peaks']['thrust_held_N'] for s in rel for u in s['uavs']], 'big')} N, "
            f"|delta| {_range([u['peaks']['surface_held_deg'] for s in rel for u in s['uavs']], 'big')} deg, "
            f"|w| {_range([u['peaks']['rate_degps'] for s in rel for u in s['uavs']], '.3g')} deg/s.")
    if base:
        err = lambda ss, unit: _range([s["team"]["max_abs_error_after_Tc"][unit] for s in ss], ".2g")  # noqa: E731
        allr = pt + base
        lines += ["", f"Baseline: settling {_range([s['team']['settling_time_s'] for s in base], '.3f')} s; "
                  f"after Tc {err(base, 'm/s')} m/s and {err(base, 'deg')} deg (relative: {err(rel, 'm/s')} "
                  f"m/s, {err(rel, 'deg')} deg; periodic: "
                  f"{err([s for s in pt if s['trigger'] == 'periodic'], 'm/s')} m/s, "
                  f"{err([s for s in pt if s['trigger'] == 'periodic'], 'deg')} deg); peak surface "
                  f"{_range([u['peaks']['surface_held_deg'] for s in base for u in s['uavs']], '.3g')} deg "
                  f"against the law's {_range([u['peaks']['surface_held_deg'] for s in pt for u in s['uavs']], 'big')} deg; "
                  f"integrals over all {len(allr)} runs: |Tx| "
                  f"{_range([u['effort']['thrust_Ns'] / 1e3 for s in allr for u in s['uavs']], '.3g')} kN s, |delta| "
                  f"{_range([u['effort']['surfaces_deg_s'] for s in allr for u in s['uavs']], 'big')} deg s."]
    lines += ["", CHAOS]
    return "\n".join(lines)


def region_compare_funnel(data) -> str:
    head = ["plant", "controller", "rows outside", "worst margin (m/s, deg)", "latest settling (s)",
            "peak |delta| (deg)", "peak |Tx| (N)"]
    rows = []
    for p in C.PLANTS:
        pts = [_summary(data, f"funnel/{p}-ptetc-{tr}") for tr in C.TRIGGERS]
        b = _summary(data, f"funnel/{p}-baseline-periodic")
        if all(s is not None for s in pts):
            rel = pts[-1]
            rows.append([p, "prescribed-time, periodic / fixed / relative",
                         " / ".join(f"{s['team']['violations']:,}" for s in pts),
                         f"{_n(rel['team']['worst_margin']['m/s'], '.2g')}, "
                         f"{_n(rel['team']['worst_margin']['deg'], '.2g')} (relative)",
                         _range([s["team"]["settling_time_s"] for s in pts], ".3f"),
                         _range([u["peaks"]["surface_held_deg"] for s in pts for u in s["uavs"]], "big"),
                         _range([u["peaks"]["thrust_held_N"] for s in pts for u in s["uavs"]], "big")])
        else:
            rows.append([p, "prescribed-time"] + ["-"] * 5)
        if b is not None:
            bad = [f"{VAR_NAME[n]} of UAV {u['uav']} from {c['first_violation_s']:.2f} s" for u in b["uavs"]
                   for n, c in u["constraints"].items() if c["violations"]]
            rows.append([p, "baseline", f"{b['team']['violations']:,}" + (f" ({'; '.join(bad)})" if bad else ""),
                         f"{_n(b['team']['worst_margin']['m/s'], '.2g')}, {_n(b['team']['worst_margin']['deg'], '.2g')}",
                         _settling(b), _range([u["peaks"]["surface_held_deg"] for u in b["uavs"]], "big"),
                         _range([u["peaks"]["thrust_held_N"] for u in b["uavs"]], "big")])
        else:
            rows.append([p, "baseline"] + ["-"] * 5)
    lines = C._md_table(head, rows) + [""]
    claims = data["claims"].get("funnel")
    if claims:
        fix = {p: next(c["verdict"] for c in claims[p] if c["claim"].startswith("fewer events than static"))
               for p in claims}
        lines.append("Fewer events under the relative rule than under the fixed one, per UAV-channel "
                     "pair: " + "; ".join(f"{p} **{v}**" for p, v in fix.items()) + ".")
    return "\n".join(lines)


def _worst(report) -> dict:
    return {n: max(u["states"][n]["delta_pct"] for u in report["uavs"]) for n in report["uavs"][0]["states"]}


def _crosscheck_line(report) -> str:
    if report is None:
        return "no data"
    w = _worst(report)
    tols = sorted({s["tolerance_pct"] for u in report["uavs"] for s in u["states"].values()})
    return ("Worst UAV, per state (delta%): " + ", ".join(f"{n.split('_')[0]} {v:.2g}" for n, v in w.items())
            + f". Tolerance {tols[0]:g}" + (f" to {tols[-1]:g}" if len(tols) > 1 else "") + " %: "
            + ("**PASS**." if report["pass"] else "**FAIL** (exit status 1)."))


def region_crosscheck_matched(data) -> str:
    return _crosscheck_line(data["crosscheck"]["matched"])


def region_crosscheck_standard(data) -> str:
    return _crosscheck_line(data["crosscheck"]["standard"])


ATTRIBUTION_STATES = ("u_mps", "w_mps", "theta_rad", "q_radps", "V_mps", "alpha_rad", "z_m")


def region_crosscheck_attribution(data) -> str:
    rep = data["crosscheck"]["attribution"]
    if rep is None:
        return "no data"
    head = ["JSBSim plant"] + [n.split("_")[0] for n in ATTRIBUTION_STATES]
    rows = [[r["effect"]] + [f"{r['delta_pct'][n]:.2g}" for n in ATTRIBUTION_STATES] for r in rep["rows"]]
    return "\n".join(C._md_table(head, rows))


def region_crosscheck_actuators(data) -> str:
    """delta% per state, worst UAV, with the rate limit inactive and active, and how long the
    analytic plant's elevator was at its rate limit."""
    reps = [(d, data["crosscheck"].get(d)) for d in ACTUATOR_CROSSCHECKS]
    if any(r is None for _, r in reps):
        return "no data"
    head = ["state"] + [f"`{ACTUATOR_CROSSCHECKS[d]}` delta%" for d, _ in reps]
    worst = [_worst(r) for _, r in reps]
    rows = [[n] + [f"{w[n]:.2g}" for w in worst] for n in worst[0]]
    rows.append(["elevator at its rate limit [s, 3 UAVs]"]
                + [f"{r['actuators']['elevator']['at_rate_limit_s']:.3g}" for _, r in reps])
    rows.append(["verdict (tolerance 0.1 %)"] + [("PASS" if r["pass"] else "FAIL") for _, r in reps])
    return "\n".join(C._md_table(head, rows))


def region_actuator_limits(data) -> str:
    return A.format_table(data["actuator_limits"])


def region_breaking_actuators(data) -> str:
    return B.format_studies(data.get("breaking") or {})


def region_readme_claims(data) -> str:
    out = []
    for group, what in (("paper-matched", "On the paper scenario"), ("funnel", "on `funnel.yaml`")):
        claims = data["claims"].get(group)
        if not claims:
            out.append(f"{what}: no data")
            continue
        names = [c["claim"] for c in next(iter(claims.values()))]
        other = []
        for i, name in enumerate(names):
            verdicts = [f"{p}: {claims[p][i]['verdict']}" for p in claims]
            if any(not claims[p][i]["verdict"].startswith("holds") or "beyond the plausible limits"
                   in claims[p][i]["verdict"] for p in claims):
                other.append(f"\"{name}\" ({', '.join(verdicts)})")
        out.append(f"{what} every claim holds on both plants" + (" except " + "; ".join(other) if other else ""))
    return "; ".join(out) + "."


def region_stress(data) -> str:
    return S.table(data.get("stress") or {})


def region_aircraft_card(data) -> str:
    from ptetc_fdm.studies.card import markdown

    c = data.get("aircraft_card")
    if c is None:
        return "no data"
    return markdown(c).split("\n", 2)[2].replace("\n## ", "\n### ").rstrip("\n")


def region_networked(data) -> str:
    """The networked scenario against the paper scenario: runs, claims, packets."""
    head = ["plant", "trigger", "end (s)", "UAV 1 T / delta", "UAV 2 T / delta", "UAV 3 T / delta", "rows outside",
            "latest settling (s)", "max err after Tc (m/s, deg)", "commands sent / dropped (share)"]
    rows = []
    for p, tr, law, s in _compare_rows(data, "networked", C.PLANTS):
        key = f"networked/{p}-{law}-{tr}"
        if s is None:
            rows.append([p, tr] + ["-"] * 8)
            continue
        stopped = data["runs"][key]["status"] == "stopped"
        err = s["team"]["max_abs_error_after_Tc"]
        net = data.get("network", {}).get(f"{p}-{law}-{tr}", {})
        sent = sum(net.values())
        drop = net.get("dropped", 0)
        rows.append([p, tr, f"{s['t_end_s']:.3f}" + (" (stopped)" if stopped else ""), _counts(s, 0),
                     _counts(s, 1), _counts(s, 2), f"{s['team']['violations']:,}",
                     _settling(s), f"{_n(err['m/s'])}, {_n(err['deg'])}",
                     f"{sent:,} / {drop:,} ({100 * drop / sent:.2f} %)" if sent else "-"])
    lines = C._md_table(head, rows) + [""]
    claims, ideal = data["claims"].get("networked"), data["claims"].get("paper-matched")
    if claims:
        names = [c["claim"] for c in next(iter(claims.values()))]
        cols = [(f"{p}: ideal", ideal[p]) for p in (ideal or {})] + [(f"{p}: networked", claims[p]) for p in claims]
        lines += C._md_table(["claim (proposed: relative trigger)"] + [h for h, _ in cols],
                             [[n] + [f"**{c[i]['verdict']}**" for _, c in cols] for i, n in enumerate(names)])
    return "\n".join(lines)


def _sweep(data, name):
    return (data.get("sweeps") or {}).get(name)


def _not_run(name) -> str:
    return f"(not run yet: `{COMMAND}` flies scenarios/{SWEEPS[name]})"


def region_sweep_table3(data) -> str:
    from ptetc_fdm.studies.sweep import report as SR

    rep = _sweep(data, "paper-ensemble")
    if rep is None:
        return _not_run("paper-ensemble")
    status = ", ".join(f"{v} {k}" for k, v in rep["status"].items())
    return "\n".join([f"{rep['members']} members ({status}).", ""] + SR.table3_markdown(rep["table3"])
                     + ["", "Relative against fixed trigger, members paired:", ""] + SR.fewer_markdown(rep["fewer"])
                     + ["", "The claims of `ptetc compare`, judged on every member:", ""]
                     + SR.claims_markdown(rep["claims"]))


def region_sweep_thresholds(data) -> str:
    from ptetc_fdm.studies.sweep import report as SR

    rep = _sweep(data, "thresholds")
    if rep is None:
        return _not_run("thresholds")
    status = ", ".join(f"{v} {k}" for k, v in rep["status"].items())
    path = "triggers.thrust_N.a_rel"
    return "\n".join([f"{rep['members']} members ({status}); mean ± 95 % CI over the members of each point.", ""]
                     + SR.curve_markdown(path, rep["curves"][path]))


def region_realistic(data) -> str:
    return R.format_table(data["realistic"])


REGIONS = {
    "provenance": region_provenance,
    "paper-table": region_paper_table,
    "paper-claims": region_paper_claims,
    "as-written": region_as_written,
    "standard-periodic": region_standard_periodic,
    "compare-paper": region_compare_paper,
    "compare-funnel": region_compare_funnel,
    "crosscheck-matched": region_crosscheck_matched,
    "crosscheck-standard": region_crosscheck_standard,
    "crosscheck-attribution": region_crosscheck_attribution,
    "readme-claims": region_readme_claims,
    "stress": region_stress,
    "aircraft-card": region_aircraft_card,
    "crosscheck-actuators": region_crosscheck_actuators,
    "actuator-limits": region_actuator_limits,
    "networked": region_networked,
    "breaking-actuators": region_breaking_actuators,
    "sweep-table3": region_sweep_table3,
    "sweep-thresholds": region_sweep_thresholds,
    "realistic": region_realistic,
    "laws-survival": lambda data: _laws.table(data.get("laws")),
    "aerosonde-modelerror": lambda data: _modelerror.table_markdown(data.get("modelerror")),
}
REGIONS.update(_wind.REGIONS)
REGIONS.update(_aerosonde.REGIONS)
FIGURES.update(_wind.FIGURES)


# ---------------------------------------------------------------- the docs
def find_regions(text: str, path: str = "<text>") -> list[tuple[str, int, int]]:
    """(name, start, end) of every region: text[start:end] is what lies between its begin
    and end markers. Raises ConfigError for an unknown name, a nested, unclosed or
    mismatched region."""
    found, pos = [], 0
    while (m := BEGIN.search(text, pos)) is not None:
        name = m.group(1)
        if name not in REGIONS:
            raise ConfigError(path, f"results:begin {name}", f"unknown region (known: {', '.join(REGIONS)})")
        e = END.search(text, m.end())
        nxt = BEGIN.search(text, m.end())
        if e is None or (nxt is not None and nxt.start() < e.start()):
            raise ConfigError(path, f"results:begin {name}", "region not closed before the next one")
        if e.group(1) != name:
            raise ConfigError(path, f"results:end {e.group(1)}", f"closes region {name!r}")
        found.append((name, m.end(), e.start()))
        pos = e.end()
    if len(END.findall(text)) != len(found):
        raise ConfigError(path, "results:end", "an end marker without its begin marker")
    return found


def fill(text: str, rendered: dict[str, str], path: str = "<text>") -> str:
    """The text with every region's content replaced by ``rendered[name]``."""
    out, last = [], 0
    for name, start, end in find_regions(text, path):
        out += [text[last:start], "\n", rendered[name].strip("\n"), "\n"]
        last = end
    return "".join(out) + text[last:]


def render(data: dict) -> dict[str, str]:
    """Every region's markdown from a results.json dict."""
    return {name: fn(data) for name, fn in REGIONS.items()}


def update_docs(data: dict, files) -> list[str]:
    """Rewrite the regions of each markdown file; returns the files that changed."""
    rendered = render(data)
    changed = []
    for f in map(Path, files):
        old = f.read_text()
        new = fill(old, rendered, str(f))
        if new != old:
            f.write_text(new)
            changed.append(str(f))
    return changed


def copy_figures(out: Path, folder: Path) -> list[str]:
    """Copy each figure of FIGURES that the runs made into ``folder``; returns those that changed."""
    copied = []
    for name, src in FIGURES.items():
        src, dst = Path(out) / src, folder / name
        if src.is_file() and (not dst.is_file() or dst.read_bytes() != src.read_bytes()):
            dst.write_bytes(src.read_bytes())
            copied.append(str(dst))
    return copied


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ptetc_fdm.studies.results", description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="*", help="markdown files whose results regions to rewrite")
    ap.add_argument("--out", default="runs/results", help="directory of the runs (default runs/results)")
    ap.add_argument("--scenarios", default="scenarios", help="folder of paper.yaml, funnel.yaml, crosscheck.yaml")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--figures", help="copy the docs' figures (FIGURES) from the runs into this folder")
    ap.add_argument("--render-only", action="store_true", help="no runs: render from the runs already in --out")
    args = ap.parse_args(argv)
    out = Path(args.out)
    try:
        for f in args.files:        # a malformed region is found before minutes of runs
            if not Path(f).is_file():
                raise ConfigError(f, "", "file not found")
            find_regions(Path(f).read_text(), f)
        if not args.render_only:
            run_everything(Path(args.scenarios), out, args.jobs)
        data = collect(out)
        (out / RESULTS_FILE).write_text(json.dumps(data, indent=2) + "\n")
        changed = update_docs(data, args.files)
        if args.figures:
            changed += copy_figures(out, Path(args.figures))
    except ConfigError as exc:
        print(f"ptetc: error: {exc}", file=sys.stderr)
        return 2
    print(f"{out / RESULTS_FILE}; rewritten: {', '.join(changed) or 'nothing'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
