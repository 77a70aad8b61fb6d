"""Open-loop cross-check: the same inputs through the analytic plant and JSBSim.

The metric is the NASA NESC check-case one, delta% = 100 max|u - u_ref| /
max|u_ref| per state, with the analytic plant as the reference. The input
sequence of each plant is shifted by its ``input_delay_steps`` so that both see
each input act on the same step.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ptetc_fdm.aircraft.actuators import CHANNELS
from ptetc_fdm.aircraft.params import coefficient_file, load_actuators, load_extras, load_params
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario.inputs import sample_open_loop
from ptetc_fdm.plants import OBS_NAMES, Plant
from ptetc_fdm.plants.jsbsim import STANDARD_SUBSTEPS
from ptetc_fdm.sim.record import TimeSeriesLog
from ptetc_fdm.scenario.schema import Scenario

ANGLE_COLUMNS = ("phi_rad", "theta_rad", "psi_rad")


def run_open_loop(plant: Plant, x0: np.ndarray, thrust: np.ndarray, surfaces: np.ndarray,
                  delay: int, log: TimeSeriesLog, applied: np.ndarray | None = None) -> np.ndarray:
    """Step the plant through the input sequence delayed by ``delay`` steps.

    thrust (K,) and surfaces (K, 3) are the same for every UAV. Returns the
    observations (K, N, 15), obs[0] at t = 0. ``applied`` (K, N, 4), if given, receives
    the plant's actuator positions after each step (``plant.applied``).
    """
    n, dt = plant.n_uav, plant.dt
    zeros = np.zeros((n, 3))
    k_steps = thrust.shape[0]
    obs = np.empty((k_steps, n, len(OBS_NAMES)))
    obs[0] = plant.reset(x0, np.full(n, thrust[0]), np.tile(surfaces[0], (n, 1)))
    if applied is not None:
        applied[0] = plant.applied
    log.record(0.0, obs[0])
    for k in range(k_steps - 1):
        j = max(k - delay, 0)
        obs[k + 1] = plant.step(np.full(n, thrust[j]), np.tile(surfaces[j], (n, 1)), zeros, zeros)
        if applied is not None:
            applied[k + 1] = plant.applied
        if log.wants(k + 1):
            log.record((k + 1) * dt, obs[k + 1])
    return obs


#: What a null delta_pct / max_abs_diff in crosscheck.json means (strict JSON has no NaN).
NULL_MEANS = "not finite: a plant's state went NaN or infinite (a FAIL; see first_nonfinite_s)"


def nesc_delta_pct(u: np.ndarray, u_ref: np.ndarray) -> np.ndarray:
    """NESC check-case metric along axis 0: 100 max|u - u_ref| / max|u_ref|; NaN where
    either series has a non-finite value (a NaN scale must not read as a zero difference)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        scale = np.max(np.abs(u_ref), axis=0)
        diff = np.max(np.abs(u - u_ref), axis=0)
        delta = np.where(scale > 0, 100.0 * diff / scale, np.where(diff > 0, np.inf, 0.0))
    finite = np.all(np.isfinite(u), axis=0) & np.all(np.isfinite(u_ref), axis=0)
    return np.where(finite, delta, np.nan)


def compare(obs: np.ndarray, obs_ref: np.ndarray, tolerance_pct: float,
            per_state_pct: dict[str, float], t: np.ndarray | None = None,
            labels: tuple[str, str] = ("jsbsim", "analytic")) -> list[dict]:
    """Per UAV, per state: max |difference|, delta% and pass/fail. Angles unwrapped.

    A state that is not finite somewhere fails (delta% NaN) with the first such time
    (``t``: the times of axis 0; the index without it) and the plants (``labels``) at fault."""
    a, r = obs.copy(), obs_ref.copy()
    for name in ANGLE_COLUMNS:
        j = OBS_NAMES.index(name)
        a[:, :, j] = np.unwrap(a[:, :, j], axis=0)
        r[:, :, j] = np.unwrap(r[:, :, j], axis=0)
    with np.errstate(invalid="ignore", over="ignore"):
        max_abs = np.max(np.abs(a - r), axis=0)
    delta = nesc_delta_pct(a, r)
    bad = (~np.isfinite(obs), ~np.isfinite(obs_ref))
    either = bad[0] | bad[1]
    first = np.argmax(either, axis=0)
    t = np.arange(obs.shape[0], dtype=float) if t is None else np.asarray(t, dtype=float)
    result = []
    for i in range(obs.shape[1]):
        states = {}
        for j, name in enumerate(OBS_NAMES):
            tol = per_state_pct.get(name, tolerance_pct)
            finite = not either[:, i, j].any()
            k = int(first[i, j])
            states[name] = {
                "max_abs_diff": float(max_abs[i, j]) if finite else float("nan"),
                "delta_pct": float(delta[i, j]),
                "tolerance_pct": tol,
                "pass": bool(finite and delta[i, j] <= tol),
                "finite": finite,
                "first_nonfinite_s": None if finite else float(t[k]),
                "nonfinite_in": [lab for lab, b in zip(labels, bad) if not finite and b[k, i, j]],
            }
        result.append({"uav": i + 1, "states": states})
    return result


def nonfinite(uavs: list[dict]) -> list[str]:
    """'UAV i state: not finite from t = ... s (plant)' for every state that went non-finite."""
    return [f"UAV {u['uav']} {name}: not finite from t = {s['first_nonfinite_s']:.6g} s "
            f"({', '.join(s['nonfinite_in'])})"
            for u in uavs for name, s in u["states"].items() if not s["finite"]]


def failure_line(report: dict) -> str:
    """One line for a failed cross-check: how many states fail, the first not finite."""
    states = [(u["uav"], name, s) for u in report["uavs"] for name, s in u["states"].items()]
    failed = [x for x in states if not x[2]["pass"]]
    line = f"{len(failed)} of {len(states)} UAV states over their tolerance or not finite"
    nonfinite = sorted((s["first_nonfinite_s"], uav, name, s) for uav, name, s in failed if not s["finite"])
    if nonfinite:
        t, uav, name, s = nonfinite[0]
        line += f"; first not finite: UAV {uav} {name} at t = {t:g} s ({', '.join(s['nonfinite_in'])})"
    return line


def write_json(path: Path, report: dict) -> None:
    """Strict JSON: non-finite numbers written as null (NULL_MEANS says so in the file)."""
    from ptetc_fdm.analysis.summary import clean

    path.write_text(json.dumps(clean({**report, "null_means": NULL_MEANS}), indent=2, allow_nan=False) + "\n")


#: Effects separating the matched from the standard environment, added one at a
#: time (JSBSimPlant options): numerics, density, gravity, Earth rotation.
EFFECTS = (
    ("matched", dict(environment="matched")),
    ("+ JSBSim default integrators, no restart",
     dict(environment="matched", integrators=None, substeps=STANDARD_SUBSTEPS, restart=False)),
    ("+ standard atmosphere", dict(environment="matched", integrators=None, substeps=STANDARD_SUBSTEPS,
                                   restart=False, density="standard")),
    ("+ WGS84 gravity", dict(environment="standard", rotation=False)),
    ("+ Earth rotation (= standard)", dict(environment="standard")),
)


def _fly(plant: Plant, scenario: Scenario, delay: int, csv: Path | None,
         applied: np.ndarray | None = None) -> np.ndarray:
    """The scenario's open-loop inputs through one plant, input aligned to ``delay`` steps."""
    thrust, surfaces = sample_open_loop(scenario.open_loop, scenario.time_grid())
    log = TimeSeriesLog(OBS_NAMES, scenario.n_uav, scenario.n_steps, scenario.log_every)
    try:
        return run_open_loop(plant, scenario.initial_states(), thrust, surfaces,
                             delay - plant.input_delay_steps, log, applied)
    finally:
        if csv is not None:
            log.write_csv(csv)
        plant.close()


def _applied_wind(jsb: Plant, scenario: Scenario, out: Path, frames: bool = False):
    """The wind JSBSim applied at every state of its run (``jsb.wind_record``) as the series
    the analytic plant flies, also written to wind.csv: the check compares the dynamics,
    not two random draws. ``frames``: the series of every JSBSim frame instead (wind.csv
    keeps the steps)."""
    from ptetc_fdm.sim.record import write_table_csv
    from ptetc_fdm.world.wind import SERIES_COLUMNS, WindSeries

    air = np.array(jsb.wind_record)
    series = WindSeries(scenario.time_grid(), air[:, :, :3].copy(), air[:, :, 3:6].copy())
    write_table_csv(out / "wind.csv", SERIES_COLUMNS, series.table(), int_columns=(1,))
    if frames:
        air = jsb.frame_wind()
        series = WindSeries(np.arange(air.shape[0]) * (jsb.dt / jsb.substeps), air[:, :, :3].copy(),
                            air[:, :, 3:6].copy())
    return series


def _plants(scenario: Scenario, jsbsim_options: dict, integrator: str = "rk4"):
    from ptetc_fdm.plants.analytic import AnalyticPlant
    from ptetc_fdm.plants.jsbsim import JSBSimPlant

    table = coefficient_file(scenario.aircraft)
    params = load_params(table, scenario.rate_convention)
    act = load_actuators(table)
    extras = load_extras(table)         # (an aircraft with stall and propulsion: the cross-check is model error)
    n, dt = scenario.n_uav, scenario.dt_s
    jsb = JSBSimPlant(params, n, dt, aircraft=scenario.aircraft, actuators=act, extras=extras, **jsbsim_options)
    kw = dict(integrator=integrator, substeps=jsb.substeps) if integrator == "jsbsim" else {}
    return AnalyticPlant(params, n, dt, actuators=act, propulsion=extras.propulsion, **kw), jsb


def actuator_activity(applied: np.ndarray, actuators, dt: float) -> dict:
    """Per channel, from the positions (K, N, 4) one plant applied: the largest |rate| and
    the time (s, summed over the UAVs) spent at the rate limit (within 0.1 %) and at a
    position limit (within 0.1 % of the range: the lag only approaches a clipped command)."""
    rate = np.abs(np.diff(applied, axis=0)) / dt
    out = {}
    for j, name in enumerate(CHANNELS):
        c = actuators.channel(name)
        at_rate = (rate[:, :, j] >= 0.999 * c["rate"]).sum() * dt if c["rate"] > 0 else 0.0
        tol = 1e-3 * (c["hi"] - c["lo"])
        at_limit = ((applied[:, :, j] <= c["lo"] + tol) | (applied[:, :, j] >= c["hi"] - tol)).sum() * dt
        out[name] = {"max_abs_rate": float(rate[:, :, j].max()), "rate_limit": c["rate"],
                     "at_rate_limit_s": float(at_rate), "at_position_limit_s": float(at_limit)}
    return out


def crosscheck(scenario: Scenario, out: Path, environment: str | None = None,
               plot: bool = True, **jsbsim_options) -> dict:
    """Run both plants on the scenario's open-loop inputs; write CSVs, JSON and plots.
    ConfigError before anything is written for a wind series file (JSBSim flies its own
    models, the analytic plant the wind JSBSim applied)."""
    if scenario.wind is not None and scenario.wind.series is not None:
        raise ConfigError(scenario.source, "wind.series", "the cross-check flies JSBSim's own wind models "
                          "and gives the analytic plant the wind JSBSim applied: leave it null")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    env = environment or scenario.environment
    integrator = scenario.crosscheck.analytic_integrator
    analytic, jsb = _plants(scenario, dict(jsbsim_options, environment=env), integrator)
    delay = max(analytic.input_delay_steps, jsb.input_delay_steps)
    act = analytic.actuators.spec if analytic.actuators is not None else None
    t_grid = scenario.time_grid()
    applied = None if act is None else np.empty((t_grid.shape[0], scenario.n_uav, 4))
    wind = scenario.wind_spec()
    if wind is not None:                # JSBSim flies its own models, the analytic plant what it applied
        jsb.set_wind(wind, scenario.n_steps, frames=integrator == "jsbsim")
    obs = {"jsbsim": _fly(jsb, scenario, delay, out / "jsbsim.csv")}
    if wind is not None:
        analytic.set_wind(wind._replace(series=_applied_wind(jsb, scenario, out, integrator == "jsbsim")),
                          scenario.n_steps, record=False)
    obs["analytic"] = _fly(analytic, scenario, delay, out / "analytic.csv", applied)
    t, n, dt = scenario.time_grid(), scenario.n_uav, scenario.dt_s
    uavs = compare(obs["jsbsim"], obs["analytic"], scenario.crosscheck.tolerance_pct,
                   scenario.crosscheck.per_state_pct, t)
    report = {
        "scenario": scenario.name,
        "source": scenario.source,
        "environment": env,
        "jsbsim_options": jsbsim_options,
        "reference": "analytic",
        "analytic_integrator": integrator,
        "metric": "delta_pct = 100 max|u - u_ref| / max|u_ref| (NASA NESC check-case)",
        "dt_s": dt,
        "duration_s": scenario.duration_s,
        "pass": all(s["pass"] for u in uavs for s in u["states"].values()),
        "uavs": uavs,
    }
    if act is not None:
        report["actuators"] = actuator_activity(applied, act, dt)
    write_json(out / "crosscheck.json", report)
    if plot:
        from ptetc_fdm.analysis.plots import plot_crosscheck
        for i in range(n):
            plot_crosscheck(t, obs["analytic"][:, i], obs["jsbsim"][:, i], i + 1,
                            out / f"overlay_uav{i + 1}.png", env,
                            {name: st["tolerance_pct"] for name, st in uavs[i]["states"].items()})
    return report


def attribute(scenario: Scenario, out: Path) -> dict:
    """delta% of every state (worst UAV) against the analytic plant, for the JSBSim
    plant going from matched to standard one effect at a time (EFFECTS)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    ref = None
    for label, options in EFFECTS:
        analytic, jsb = _plants(scenario, options)
        if ref is None:
            ref = _fly(analytic, scenario, jsb.input_delay_steps, None)
        obs = _fly(jsb, scenario, jsb.input_delay_steps, None)
        uavs = compare(obs, ref, scenario.crosscheck.tolerance_pct, scenario.crosscheck.per_state_pct)
        # np.max: NaN (not finite) wins over any number, whatever the UAV order
        worst = {name: float(np.max([u["states"][name]["delta_pct"] for u in uavs])) for name in OBS_NAMES}
        rows.append({"effect": label, "jsbsim_options": options, "delta_pct": worst})
    report = {"scenario": scenario.name, "reference": "analytic", "rows": rows}
    write_json(out / "attribution.json", report)
    return report


def format_attribution(report: dict) -> str:
    """Worst-UAV delta% per state (columns) for each step from matched to standard (rows)."""
    names = OBS_NAMES
    lines = [f"{'JSBSim environment':<44}" + "".join(f"{n:>11}" for n in names)]
    for row in report["rows"]:
        lines.append(f"{row['effect']:<44}" + "".join(f"{row['delta_pct'][n]:>11.3g}" for n in names))
    return "\n".join(lines)


def format_table(report: dict) -> str:
    """The delta% of every state (rows) for every UAV (columns), failures marked."""
    uavs = report["uavs"]
    head = f"{'state':<11}" + "".join(f"{'UAV ' + str(u['uav']) + ' delta%':>16}" for u in uavs)
    lines = [f"cross-check {report['scenario']} ({report['environment']}), reference: analytic", head]
    for name in OBS_NAMES:
        cells = []
        for u in uavs:
            s = u["states"][name]
            cells.append(f"{s['delta_pct']:>15.4g}{' ' if s['pass'] else '!'}")
        lines.append(f"{name:<11}" + "".join(cells))
    for name, a in report.get("actuators", {}).items():
        lines.append(f"actuator {name}: largest |rate| {a['max_abs_rate']:.4g}"
                     + (f" (limit {a['rate_limit']:.4g}, at it {a['at_rate_limit_s']:.3g} s)" if a["rate_limit"] else "")
                     + f", at a position limit {a['at_position_limit_s']:.3g} s (analytic plant, all UAVs)")
    bad = nonfinite(uavs)
    lines += bad[:10] + ([f"... and {len(bad) - 10} more not finite (crosscheck.json)"] if len(bad) > 10 else [])
    lines.append("PASS" if report["pass"] else "FAIL: states marked ! exceed their tolerance or are not finite")
    return "\n".join(lines)
