"""Does the paper's law fly a real small UAV? scenarios/aerosonde.yaml on both plants, with the
paper's gains and with gains chosen for the Aerosonde (docs/aerosonde-mission.md).

Gains for the airframe (:func:`airframe_gains`), from the card's linear model at the cruise
speed (the book's trim speed, 25 m/s). Near |x| ~ 1 a prescribed-time term
pi/(mu Tc) (k_a sig^(1-mu)(x) + k_b sig^(1+mu)(x)) acts like a linear gain
pi/(mu Tc) (k_a + k_b) (docs/controller.md 7a), so with k_a = k_b = k a loop of bandwidth
omega needs k = omega mu Tc / (2 pi). The bandwidths:

- attitude loop (k21 = k22, per axis): a quarter of the airframe's own rate modes, roll
  subsidence (roll), short period natural frequency (pitch), dutch roll natural frequency
  (yaw);
- rate loop (k31 = k32): RATE_MARGIN = 16 times those rate modes, 64 times the attitude
  loop. Measured on the analytic plant (docs/aerosonde-mission.md): at 1 times the modes
  UAV 1's pitch leaves its band at 0.050 s, at 4 times at 0.203 s, at 16 times the run flies
  (k31 then equals the mode's rate in 1/s, the size of the paper's 5 ... 55);
- speed loop (k11 = k12): the acceleration the propeller has to spare at cruise, (full
  throttle thrust - trim thrust) / m, spent on a 1 m/s error: omega = that / (1 m/s).

Every other gain and constant stays the paper's. The runs: RUNS (plant x gains), relative
trigger, into OUT/aerosonde/<plant>-<gains>/; :func:`collect` reads their summaries and
logs (peak applied thrust and surfaces), :func:`region_mission` renders the region.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ptetc_fdm.studies import compare as C

SCENARIO = "aerosonde.yaml"
DIR = "aerosonde"
PLANTS = ("analytic", "jsbsim")
GAINS = ("paper", "airframe")
CRUISE_MPS = 25.0
SPEED_ERROR_MPS = 1.0
ATTITUDE_SEPARATION = 4.0
RATE_MARGIN = 16.0
SURFACES = ("da", "de", "dr")


def loop_gain(omega: float, mu: float, tc: float) -> float:
    """k of k_a = k_b = k for a prescribed-time loop of bandwidth omega (1/s): omega mu Tc / (2 pi)."""
    return omega * mu * tc / (2.0 * math.pi)


def loop_bandwidths(aircraft: str = "aerosonde", V: float = CRUISE_MPS) -> dict:
    """{airframe: the rate modes (roll, pitch, yaw), rate, attitude: the loops' (roll, pitch, yaw),
    speed} in 1/s from the linear model at V."""
    from ptetc_fdm.aircraft import envelope, linear
    from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion

    path = coefficient_file(aircraft)
    p, pr = load_params(path), load_propulsion(path)
    t = envelope.powered_trim(p, pr, V)
    a, _ = linear.jacobians(p, t.trim.state, t.trim.thrust_N, t.trim.surfaces_rad)
    modes = {m.name: m for m in linear.modes(a, V)}
    airframe = (modes["roll subsidence"].wn_radps, modes["short period"].wn_radps, modes["dutch roll"].wn_radps)
    speed = (t.full_thrust_N - t.trim.thrust_N) / p.m / SPEED_ERROR_MPS
    return {"airframe": airframe, "rate": tuple(RATE_MARGIN * w for w in airframe),
            "attitude": tuple(w / ATTITUDE_SEPARATION for w in airframe), "speed": speed}


def airframe_gains(scenario, aircraft: str = "aerosonde") -> dict:
    """The controller.gains changes (dotted paths) of the procedure above, every UAV alike."""
    c = scenario.controller.constants
    w = loop_bandwidths(aircraft)
    n = scenario.n_uav
    k3 = [round(loop_gain(x, c.mu, c.Tc_s), 3) for x in w["rate"]]
    k2 = [round(loop_gain(x, c.mu, c.Tc_s), 3) for x in w["attitude"]]
    k1 = round(loop_gain(w["speed"], c.mu, c.Tc_s), 3)
    changes = {"controller.gains.k11": k1, "controller.gains.k12": k1,
               "controller.gains.k21": [k2] * n, "controller.gains.k22": [k2] * n,
               "controller.gains.k31": [k3] * n, "controller.gains.k32": [k3] * n,
               "controller.switches": []}       # the paper's switch of UAV 2's k11, k12 to 15
    return changes


def scenario_with(scenarios: Path, gains: str):
    from ptetc_fdm.scenario import schema

    sc = schema.load(Path(scenarios) / SCENARIO)
    return sc if gains == "paper" else sc.with_changes(airframe_gains(sc))


def tasks(scenarios: Path, out: Path) -> list[tuple]:
    """(C.run_one, args) of every run of the study."""
    return [(C.run_one, (scenario_with(scenarios, g), C.RunSpec(f"{plant}-{g}", plant, "ptetc", "relative"),
                         str(Path(out) / DIR / f"{plant}-{g}"), "matched"))
            for g in GAINS for plant in PLANTS]


def peak_applied(run_dir: Path) -> dict:
    """Largest applied thrust (N) and |surface| (deg) in the run's log, per UAV's maximum."""
    import pandas as pd

    cols = ["Tx_applied_N"] + [f"{s}_applied_rad" for s in SURFACES]
    log = pd.read_csv(Path(run_dir) / "log.csv", usecols=cols)
    return {"thrust_N": [float(log["Tx_applied_N"].min()), float(log["Tx_applied_N"].max())],
            **{f"{s}_deg": float(np.degrees(log[f"{s}_applied_rad"].abs().max())) for s in SURFACES}}


def collect(out: Path) -> dict:
    """{<plant>-<gains>: {status, message, summary, peaks}} of the runs in OUT/aerosonde."""
    import json

    data = {}
    for g in GAINS:
        for plant in PLANTS:
            d = Path(out) / DIR / f"{plant}-{g}"
            meta = d / "meta.json"
            if not meta.is_file():
                data[f"{plant}-{g}"] = {"status": "missing"}
                continue
            m = json.loads(meta.read_text())
            summ = d / "summary.json"
            data[f"{plant}-{g}"] = {"status": m.get("status"), "message": m.get("stop_reason") or "",
                                    "summary": json.loads(summ.read_text()) if summ.is_file() else None,
                                    "peaks": peak_applied(d) if (d / "log.csv").is_file() else None}
    return data


def _g(x, fmt=".3g") -> str:
    return "-" if x is None else format(x, fmt)


def region_mission(data: dict) -> str:
    """The mission table: outcome, errors after Tc, events (one run each), peak applied commands."""
    rows = data.get("aerosonde") or {}
    if not rows:
        return "(not flown: `make results` flies the study)"
    head = ["plant", "gains", "outcome", "max V error after Tc [m/s]", "max attitude error after Tc [deg]",
            "events thrust / surfaces (one run, team)", "applied thrust [N]", "peak applied |aileron|, |elevator|, "
            "|rudder| [deg]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in GAINS:
        for plant in PLANTS:
            r = rows.get(f"{plant}-{g}", {"status": "missing"})
            s, pk = r.get("summary"), r.get("peaks")
            team = (s or {}).get("team", {})
            after = team.get("max_abs_error_after_Tc", {})
            ev = team.get("events", {})
            outcome = r["status"] + (f": {r['message']}" if r.get("message") else "")
            lines.append("| " + " | ".join([
                plant, g, outcome, _g(after.get("m/s")), _g(after.get("deg")),
                f"{ev.get('thrust', '-')} / {ev.get('surfaces', '-')}",
                "-" if pk is None else f"{pk['thrust_N'][0]:.3g} .. {pk['thrust_N'][1]:.3g}",
                "-" if pk is None else ", ".join(f"{pk[f'{x}_deg']:.3g}" for x in SURFACES)]) + " |")
    return "\n".join(lines)


def region_gains(data: dict) -> str:
    """The airframe's loop bandwidths and the gains they give."""
    w = (data.get("aerosonde_gains") or {})
    if not w:
        return "(not computed: `make results`)"
    bw, k = w["bandwidths"], w["gains"]
    return "\n".join([
        f"Airframe rate modes at {CRUISE_MPS:g} m/s (roll subsidence, short period, dutch roll): "
        f"{', '.join(f'{x:.3g}' for x in bw['airframe'])} 1/s.", "",
        "| loop | bandwidth [1/s] (roll, pitch, yaw) | gains k_a = k_b (roll, pitch, yaw) |", "|---|---|---|",
        f"| rate (k31, k32) | {', '.join(f'{x:.3g}' for x in bw['rate'])} | {k['controller.gains.k31'][0]} |",
        f"| attitude (k21, k22) | {', '.join(f'{x:.3g}' for x in bw['attitude'])} | {k['controller.gains.k21'][0]} |",
        f"| speed (k11, k12) | {bw['speed']:.3g} | {k['controller.gains.k11']} |"])


def gains_data(scenarios: Path) -> dict:
    from ptetc_fdm.scenario import schema

    sc = schema.load(Path(scenarios) / SCENARIO)
    return {"bandwidths": loop_bandwidths(), "gains": airframe_gains(sc)}


LADDER_SCENARIO = "aerosonde_realistic.yaml"
LADDER_RUNS = ("relative",)


def ladder_task(scenarios: str, out: str) -> dict:
    """`ptetc ladder scenarios/aerosonde_realistic.yaml --runs relative --jobs 1` into
    OUT/aerosonde/ladder, and the gains of the procedure into OUT/aerosonde/gains.json;
    never raises (results.run_everything's task)."""
    import json

    from ptetc_fdm.studies import ladder

    d = Path(out) / DIR
    res = {"dir": str(d / "ladder"), "status": "completed", "message": ""}
    try:
        d.mkdir(parents=True, exist_ok=True)
        (d / "gains.json").write_text(json.dumps(gains_data(Path(scenarios)), indent=1) + "\n")
        ladder.ladder(Path(scenarios) / LADDER_SCENARIO, d / "ladder", jobs=1, progress=False, kinds=LADDER_RUNS)
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def card_task(out: str) -> dict:
    """`ptetc aircraft aerosonde --rate-convention nondimensional` into OUT/aerosonde/card;
    never raises."""
    from ptetc_fdm.studies import card

    d = Path(out) / DIR / "card"
    res = {"dir": str(d), "status": "completed", "message": ""}
    try:
        card.write(card.build("aerosonde", card.default_speeds("aerosonde"), ("nondimensional",)), d)
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def region_card(data: dict) -> str:
    """The Aerosonde's card (card.md without its title)."""
    from ptetc_fdm.studies.card import markdown

    c = data.get("aerosonde_card")
    if c is None:
        return "(not computed: `make results`)"
    return markdown(c).split("\n", 2)[2].replace("\n## ", "\n### ").rstrip("\n")


def collect_all(out: Path) -> dict:
    """What the study's regions quote: the runs, the gains, the ladder (its verdicts and how each
    rung's run ended) and the card."""
    import json

    from ptetc_fdm.studies.ladder import RUNGS

    d = Path(out) / DIR
    read = lambda f: json.loads(f.read_text()) if f.is_file() else None     # noqa: E731
    runs = {}
    for folder, _, _ in RUNGS:
        rep = read(d / "ladder" / folder / "report.json")
        if rep is not None:
            runs[folder] = {r["plant"]: {"status": r["status"], "message": r["message"]} for r in rep["runs"]}
    from ptetc_fdm.studies import laws

    return {"aerosonde": collect(out), "aerosonde_gains": read(d / "gains.json"), "aerosonde_ladder_runs": runs,
            "aerosonde_survival": laws.collect(Path(out) / f"sweep-{SURVIVAL_SWEEP}"),
            "aerosonde_ensemble": ensemble_rows(Path(out)),
            "aerosonde_ladder": read(d / "ladder" / "ladder.json"), "aerosonde_card": read(d / "card" / "card.json")}


def region_ladder(data: dict) -> str:
    """The ladder's verdicts: one row per claim, one column per rung and plant."""
    rep = data.get("aerosonde_ladder")
    if not rep:
        return "(not flown: `make results`)"
    rungs = rep["rungs"]
    plants = list(rungs[0]["claims"])
    head = ["claim"] + [f"{r['title']}, {p}" for r in rungs for p in plants]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k, c in enumerate(rungs[0]["claims"][plants[0]]):
        lines.append("| " + " | ".join([c["claim"]] + [r["claims"][p][k]["verdict"] for r in rungs for p in plants])
                     + " |")
    from ptetc_fdm.studies.ladder import RUNGS

    runs = data.get("aerosonde_ladder_runs") or {}
    outcome = ["how the relative run ended"] + [
        (lambda x: x["status"] + (f": {x['message']}" if x["message"] else ""))(
            runs.get(r["rung"], {}).get(p, {"status": "-", "message": ""})) for r in rungs for p in plants]
    lines.append("| " + " | ".join(outcome) + " |")

    keeps = {folder: set(keep) for folder, _, keep in RUNGS}
    notes, below = [], set()
    for r in rungs:                     # a rung whose added effect is absent repeats the one below
        added, below = keeps[r["rung"]] - below, keeps[r["rung"]]
        if added and added <= set(r.get("absent", ())):
            notes.append(f"- {r['title']}: {', '.join(sorted(added))} not in the scenario: the rung below, "
                         "not flown again")
    return "\n".join(lines + ([""] + notes if notes else []))


SURVIVAL_SWEEP = "laws-aerosonde"


def survival_task(scenarios: str, out: str, jobs: int = 1) -> dict:
    """`ptetc sweep scenarios/sweeps/laws-aerosonde.yaml` into OUT/sweep-laws-aerosonde (the
    reduced survival study); never raises."""
    from ptetc_fdm.studies.sweep import engine, report, spec

    d = Path(out) / f"sweep-{SURVIVAL_SWEEP}"
    res = {"dir": str(d), "status": "completed", "message": ""}
    try:
        engine.run(spec.load(Path(scenarios) / "sweeps" / f"{SURVIVAL_SWEEP}.yaml"), d, workers=jobs, progress=False)
        report.write_report(d)
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


ENSEMBLE_SWEEP = "aerosonde-ensemble"


def ensemble_task(scenarios: str, out: str, gains: str, jobs: int = 1) -> dict:
    """The ensemble sweep (scenarios/sweeps/aerosonde-ensemble.yaml) with ``gains`` (GAINS)
    into OUT/sweep-aerosonde-ensemble-<gains>; never raises."""
    from ptetc_fdm.scenario import schema
    from ptetc_fdm.studies.sweep import engine, spec

    d = Path(out) / f"sweep-{ENSEMBLE_SWEEP}-{gains}"
    res = {"dir": str(d), "status": "completed", "message": ""}
    try:
        sc = schema.load(Path(scenarios) / SCENARIO)
        changes = {"set": airframe_gains(sc)} if gains == "airframe" else None
        engine.run(spec.load(Path(scenarios) / "sweeps" / f"{ENSEMBLE_SWEEP}.yaml", changes), d, workers=jobs,
                   progress=False)
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def ensemble_rows(out: Path) -> dict | None:
    """{<plant>-<gains>: {members, completed, events: {thrust, surfaces}, after_Tc: {m/s, deg}}}
    over each ensemble's members (events and errors of the completed ones), None if not flown."""
    from ptetc_fdm.studies import laws
    from ptetc_fdm.studies.sweep import table as T

    rows = {}
    for g in GAINS:
        try:
            frame = T.read(Path(out) / f"sweep-{ENSEMBLE_SWEEP}-{g}")
        except Exception:  # noqa: BLE001 - not flown (or damaged): the region says so
            continue
        for plant, grp in frame.groupby("plant", sort=False):
            done = grp[grp["status"] == "completed"]
            rows[f"{plant}-{g}"] = {
                "members": len(grp), "completed": len(done),
                "events": {ch: laws._estimate(done[f"team.events.{ch}"]) for ch in ("thrust", "surfaces")},
                "after_Tc": {"m/s": laws._estimate(done["team.max_abs_error_after_Tc_mps"]),
                             "deg": laws._estimate(done["team.max_abs_error_after_Tc_deg"])}}
    return rows or None


def region_ensemble(data: dict) -> str:
    """The ensembles beside the single runs: completed members, team events and errors after Tc."""
    from ptetc_fdm.studies import laws

    rows = data.get("aerosonde_ensemble")
    if not rows:
        return f"(not flown: `make results` flies scenarios/sweeps/{ENSEMBLE_SWEEP}.yaml)"
    head = ["plant", "gains", "completed", "team events, thrust: mean [95 % CI] (range)", "team events, surfaces",
            "max V error after Tc [m/s]", "max attitude error after Tc [deg]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for g in GAINS:
        for plant in PLANTS:
            r = rows.get(f"{plant}-{g}")
            if r is None:
                continue
            lines.append("| " + " | ".join([
                plant, g, f"{r['completed']} / {r['members']}", laws._ci(r["events"]["thrust"], ".0f"),
                laws._ci(r["events"]["surfaces"], ".0f"), laws._ci(r["after_Tc"]["m/s"], ".3g"),
                laws._ci(r["after_Tc"]["deg"], ".3g")]) + " |")
    return "\n".join(lines)


def region_survival(data: dict) -> str:
    """docs/laws.md's survival table of the reduced sweep on the Aerosonde."""
    from ptetc_fdm.studies import laws

    rows = data.get("aerosonde_survival")
    return laws.table(rows).replace("(not flown: `make results` flies scenarios/sweeps/laws.yaml)",
                                    f"(not flown: `make results` flies scenarios/sweeps/{SURVIVAL_SWEEP}.yaml)")


REGIONS = {"aerosonde-ensemble": region_ensemble, "aerosonde-survival": region_survival, "aerosonde-mission": region_mission, "aerosonde-gains": region_gains, "aerosonde-ladder": region_ladder,
           "aerosonde-card": region_card}


def main(argv: list[str] | None = None) -> int:
    """Fly the study (the card, the four runs, ``--jobs`` at a time, the ladder, then the two
    ensembles and the reduced survival sweep on ``--jobs`` workers) into OUT/aerosonde and
    OUT/sweep-*, and
    rewrite the aerosonde-* regions of the markdown files given; ``gains``: print the --set
    options of the airframe's gains."""
    import argparse
    import sys
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from ptetc_fdm.studies import results

    ap = argparse.ArgumentParser(prog="python -m ptetc_fdm.studies.aerosonde", description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="*", help="markdown files whose aerosonde-* regions to rewrite; or: gains")
    ap.add_argument("--out", default="runs/results", help="directory of the runs (default runs/results)")
    ap.add_argument("--scenarios", default="scenarios")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--render-only", action="store_true", help="no runs: render from the runs already in --out")
    args = ap.parse_args(argv)
    if args.files == ["gains"]:
        print(" ".join(set_options(Path(args.scenarios))))
        return 0
    out = Path(args.out)
    if not args.render_only:
        todo = [(card_task, (str(out),))] + tasks(Path(args.scenarios), out) + [(ladder_task, (args.scenarios, str(out)))]
        with ProcessPoolExecutor(max_workers=args.jobs, mp_context=get_context("spawn")) as pool:
            for fut in [pool.submit(fn, *a) for fn, a in todo]:
                r = fut.result()
                print(f"{r['dir']}: {r['status']}" + (f" ({r['message']})" if r["message"] else ""), flush=True)
        for r in [ensemble_task(args.scenarios, str(out), g, args.jobs) for g in GAINS] + [
                survival_task(args.scenarios, str(out), args.jobs)]:
            print(f"{r['dir']}: {r['status']}" + (f" ({r['message']})" if r["message"] else ""), flush=True)
    data = collect_all(out)
    rendered = {name: fn(data) for name, fn in REGIONS.items()}
    for f in args.files:
        Path(f).write_text(_fill_own(Path(f).read_text(), rendered, f))
        print(f"rewrote {f}")
    return 0


def _fill_own(text: str, rendered: dict, path: str) -> str:
    """Only this study's regions of a file that has others too (theirs left as they are)."""
    from ptetc_fdm.studies import results

    keep = {n: text[s:e] for n, s, e in results.find_regions(text, path)}
    return results.fill(text, {**keep, **rendered}, path)


def set_options(scenarios: Path = Path("scenarios")) -> list[str]:
    """The `--set` options that give `ptetc run scenarios/aerosonde.yaml` the airframe's gains."""
    import json

    from ptetc_fdm.scenario import schema

    changes = airframe_gains(schema.load(Path(scenarios) / SCENARIO))
    return [f"--set {k}={json.dumps(v).replace(' ', '')}" for k, v in changes.items()]


if __name__ == "__main__":
    raise SystemExit(main())
