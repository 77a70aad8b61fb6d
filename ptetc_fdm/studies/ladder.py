"""`ptetc ladder`: the paper's claims rung by rung, from the ideal loop to the real one.

Each rung is the scenario with some of its realism effects kept and the others removed
(``RUNGS``, cumulative): ideal (none), + actuators, + sensors, + network, + mismatch.
The sensors, network and mismatch are scenario sections (removed: set to null); the
actuators belong to the aircraft (docs/actuators.md): removed, the rung flies the same
aircraft without them (``IDEAL_AIRCRAFT``), without the scenario's changes to them and
without the command filter, which needs them. Every rung is a full `ptetc compare` (both plants, the three triggers and the
baseline) in its own folder under the output; the claims of every rung
(studies.compare.evaluate_claims) go into one table, ladder.md, with a verdict per rung,
claim and plant.

A rung whose added effect the scenario does not have would fly the rung below again: it
is not flown, and takes that rung's claims (said in the report). The baseline controller
receives no networked neighbour packets: with network.broadcast on, its runs are refused
and its claim reads 'no data'.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.studies import compare as C

#: The realism effects a rung may keep: the aircraft's actuators and scenario sections.
EFFECTS = ("actuators", "sensors", "network", "mismatch")
SECTIONS = EFFECTS[1:]
#: (folder, title, effects kept), from the ideal loop up.
RUNGS = (("0-ideal", "ideal", ()),
         ("1-actuators", "+ actuators", ("actuators",)),
         ("2-sensors", "+ sensors", ("actuators", "sensors")),
         ("3-network", "+ network", ("actuators", "sensors", "network")),
         ("4-mismatch", "+ mismatch", EFFECTS))
#: An aircraft with actuators -> the same aircraft without them (every other value equal).
IDEAL_AIRCRAFT = {"ptetc_uav_actuated": "ptetc_uav", "aerosonde_actuated": "aerosonde"}
LADDER_FILE = "ladder.md"


def has_effect(scenario, name: str) -> bool:
    """Whether ``scenario`` has the realism effect ``name`` (one of EFFECTS)."""
    if name != "actuators":
        return getattr(scenario, name) is not None
    from ptetc_fdm.aircraft.params import coefficient_file, load_actuators
    return load_actuators(coefficient_file(scenario.aircraft)) is not None


def rung_scenario(scenario, keep):
    """The scenario with the realism effects not in ``keep`` removed.

    Raises
    ------
    ConfigError
        The actuators are to be removed from an aircraft not in IDEAL_AIRCRAFT.
    """
    changes = {name: None for name in SECTIONS if name not in keep}
    if "actuators" not in keep and has_effect(scenario, "actuators"):
        if scenario.aircraft not in IDEAL_AIRCRAFT:
            raise ConfigError(scenario.source, "aircraft", f"{scenario.aircraft!r} has actuators and the ladder "
                              f"knows no ideal twin of it (known: {', '.join(IDEAL_AIRCRAFT)})")
        changes["aircraft"] = IDEAL_AIRCRAFT[scenario.aircraft]
        changes["actuators"] = None             # the scenario's changes to them (scenario/actuators.py)
        if scenario.controller is not None and scenario.controller.command_filter.enabled:
            changes["controller.command_filter.enabled"] = False
    return scenario.with_changes(changes)


def ladder(scenario, out: Path, jobs: int = 2, plants=C.PLANTS, progress: bool = True,
           report_only: bool = False, kinds=C.KINDS) -> dict:
    """Fly every rung (a comparison each, out/<rung>/) and write out/ladder.md; returns
    {rungs: [{rung, title, claims: {plant: [...]}}]}. ``report_only``: from the rungs'
    run directories already there; ``kinds``: the runs per plant and rung (compare.plan;
    fewer are cheaper, the claims without their runs read 'no data')."""
    from ptetc_fdm.scenario import schema as sc
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    scen = sc.load(scenario) if isinstance(scenario, (str, Path)) else scenario
    t0 = time.perf_counter()
    rungs = []
    below = ()
    for folder, title, keep in RUNGS:
        absent = [s for s in keep if not has_effect(scen, s)]
        added, below = set(keep) - set(below), keep
        if rungs and added <= set(absent):      # it would fly the rung below again
            rungs.append({**rungs[-1], "rung": folder, "title": title, "absent": absent, "figures": []})
            continue
        report = C.compare(rung_scenario(scen, keep), out / folder, jobs=jobs, plants=plants,
                           progress=progress, report_only=report_only, kinds=kinds)
        rungs.append({"rung": folder, "title": title, "absent": absent, "claims": report["claims"],
                      "figures": report["figures"]})
    write_ladder(scen, out, rungs, plants, None if report_only else time.perf_counter() - t0)
    return {"rungs": rungs}


def write_ladder(scen, out: Path, rungs: list[dict], plants, wall_s: float | None) -> None:
    """ladder.md: one row per claim, one column per rung and plant (verdicts), then the
    measured values rung by rung; ladder.json the same data."""
    names = [c["claim"] for c in rungs[0]["claims"][plants[0]]]
    L = [f"# Realism ladder: {scen.name}", "",
         f"Scenario `{scen.source}`, {scen.duration_s:g} s, dt = {scen.dt_s:g} s, seed {scen.seed}. "
         "Each rung is a full `ptetc compare` in its own folder (report.md there has every number).", ""]
    for r in rungs:
        kept = [s for s in EFFECTS if s in dict((f, k) for f, _, k in RUNGS)[r["rung"]]]
        L.append(f"- **{r['title']}** (`{r['rung']}/`): effects kept: {', '.join(kept) or 'none'}"
                 + (f" (not in the scenario: {', '.join(r['absent'])}; the rung below, not flown again)"
                    if r["absent"] else ""))
    L += ["", "## Verdicts", "", "The proposed controller (relative trigger) on each plant; "
          "'no verdict (stopped)': the run left a band and stopped before the claim could be judged.", ""]
    head = ["claim"] + [f"{r['title']}: {p}" for r in rungs for p in plants]
    rows = [[name] + [r["claims"][p][i]["verdict"] for r in rungs for p in plants]
            for i, name in enumerate(names)]
    L += C._md_table(head, rows)
    L += ["", "## Measured", ""]
    for r in rungs:
        L += [f"### {r['title']}", ""]
        L += C._md_table(["claim"] + [f"{p}: measured" for p in plants],
                         [[name] + [r["claims"][p][i]["measured"] for p in plants]
                          for i, name in enumerate(names)])
        L.append("")
    L += ["## Figures", "", "Each rung's report.md shows them with captions; the tracking errors of the "
          "plants overlaid (relative trigger) rung by rung:", ""]
    for r in rungs:
        figs = r["figures"]
        L.append(f"- {r['title']}: " + (", ".join(f"[{Path(f).stem}]({r['rung']}/{f})" for f in figs) or "none"))
        overlay = "figures/plants_errors.png"
        if overlay in figs:
            L += ["", f"![{r['title']}]({r['rung']}/{overlay})", ""]
    L.append("")
    if wall_s is not None:
        L.append(f"Wall time: {wall_s:.0f} s.")
    (out / LADDER_FILE).write_text("\n".join(L) + "\n")
    (out / "ladder.json").write_text(json.dumps({"rungs": rungs}, indent=2) + "\n")
    from ptetc_fdm.studies.compare_html import write_ladder_html
    write_ladder_html(out, scen.name, rungs, plants)


def format_ladder(report: dict, plants=C.PLANTS) -> str:
    """The verdicts as plain text (for the terminal)."""
    lines = []
    for r in report["rungs"]:
        lines.append(r["title"])
        for p in plants:
            for c in r["claims"][p]:
                lines.append(f"  {p:<9} {c['claim']:<70} {c['verdict']}")
    return "\n".join(lines)


# ---------------------------------------------------------------- one effect at a time
#: (name, sections): each effect alone on the paper scenario (docs/realism.md section 4).
SWEEP = (
    ("ideal", {}),
    ("rates sampled at 250 Hz", {"sensors": {"rates_degps": {"rate_hz": 250}}}),
    ("attitude sampled at 250 Hz", {"sensors": {"attitude_deg": {"rate_hz": 250}}}),
    ("attitude 2 steps late", {"sensors": {"attitude_deg": {"delay_steps": 2}}}),
    ("attitude 2 steps late, sampled at 250 Hz", {"sensors": {"attitude_deg": {"delay_steps": 2, "rate_hz": 250}}}),
    ("attitude 5 steps late", {"sensors": {"attitude_deg": {"delay_steps": 5}}}),
    ("rates 2 steps late", {"sensors": {"rates_degps": {"delay_steps": 2}}}),
    ("rates 5 steps late", {"sensors": {"rates_degps": {"delay_steps": 5}}}),
    ("airspeed sampled at 250 Hz", {"sensors": {"airspeed_mps": {"rate_hz": 250}}}),
    ("airspeed sampled at 100 Hz", {"sensors": {"airspeed_mps": {"rate_hz": 100}}}),
    ("rate noise 0.1 deg/s", {"sensors": {"rates_degps": {"sigma": 0.1}}}),
    ("rate noise 1 deg/s", {"sensors": {"rates_degps": {"sigma": 1.0}}}),
    ("attitude noise 0.05 deg", {"sensors": {"attitude_deg": {"sigma": 0.05}}}),
    ("attitude noise 0.3 deg", {"sensors": {"attitude_deg": {"sigma": 0.3}}}),
    ("airspeed noise 0.1 m/s", {"sensors": {"airspeed_mps": {"sigma": 0.1}}}),
    ("airspeed noise 0.3 m/s", {"sensors": {"airspeed_mps": {"sigma": 0.3}}}),
    ("command latency 2 ms", {"network": {"actuators": {"latency_s": 0.002}}}),
    ("command latency 5 ms", {"network": {"actuators": {"latency_s": 0.005}}}),
    ("command loss 10 %", {"network": {"actuators": {"loss": 0.1}}}),
    ("broadcast 20 Hz, 50-75 ms, 5 % loss", {"network": {"broadcast": {
        "rate_hz": 20, "latency_s": 0.05, "jitter_s": 0.025, "loss": 0.05}}}),
)


def sweep(scenario, duration_s: float = 5.0, plant: str = "analytic") -> list[str]:
    """Each SWEEP case alone on ``scenario`` (its own sensors and network removed) for
    ``duration_s`` on ``plant``: markdown rows (case, end, band violations, max error
    after Tc, events)."""
    from ptetc_fdm import api

    base = rung_scenario(scenario, ()).with_changes({"duration_s": duration_s, "plant": plant})
    rows = ["| case | run | violations | max error after Tc (m/s, deg) | events (thrust, surfaces) |",
            "|---|---|---|---|---|"]
    for name, sections in SWEEP:
        res = api.simulate(base.with_changes(**sections))
        team = res.summary["team"]
        err = team["max_abs_error_after_Tc"]
        end = "completed" if res.completed else f"stopped: {res.stop}"
        rows.append(f"| {name} | {end} | {team['violations']} | {C._num(err['m/s'])}, {C._num(err['deg'])} | "
                    f"{team['events']['thrust']:,}, {team['events']['surfaces']:,} |")
    return rows


if __name__ == "__main__":
    import sys

    from ptetc_fdm.scenario import schema

    # python -m ptetc_fdm.studies.ladder sweep SCENARIO [DURATION_S]
    if len(sys.argv) < 3 or sys.argv[1] != "sweep":
        sys.exit("usage: python -m ptetc_fdm.studies.ladder sweep SCENARIO [DURATION_S]")
    print("\n".join(sweep(schema.load(sys.argv[2]), float(sys.argv[3]) if len(sys.argv) > 3 else 5.0)))
