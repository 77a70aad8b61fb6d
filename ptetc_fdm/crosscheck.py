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

from ptetc_fdm.aircraft import coefficient_file, load_params
from ptetc_fdm.inputs import sample_open_loop
from ptetc_fdm.plants import OBS_NAMES, Plant, make_plant
from ptetc_fdm.record import TimeSeriesLog
from ptetc_fdm.scenario import Scenario

ANGLE_COLUMNS = ("phi_rad", "theta_rad", "psi_rad")


def run_open_loop(plant: Plant, x0: np.ndarray, thrust: np.ndarray, surfaces: np.ndarray,
                  delay: int, log: TimeSeriesLog) -> np.ndarray:
    """Step the plant through the input sequence delayed by ``delay`` steps.

    thrust (K,) and surfaces (K, 3) are the same for every UAV. Returns the
    observations (K, N, 15), obs[0] at t = 0.
    """
    n, dt = plant.n_uav, plant.dt
    zeros = np.zeros((n, 3))
    k_steps = thrust.shape[0]
    obs = np.empty((k_steps, n, len(OBS_NAMES)))
    obs[0] = plant.reset(x0, np.full(n, thrust[0]), np.tile(surfaces[0], (n, 1)))
    log.record(0.0, obs[0])
    for k in range(k_steps - 1):
        j = max(k - delay, 0)
        obs[k + 1] = plant.step(np.full(n, thrust[j]), np.tile(surfaces[j], (n, 1)), zeros, zeros)
        if log.wants(k + 1):
            log.record((k + 1) * dt, obs[k + 1])
    return obs


def nesc_delta_pct(u: np.ndarray, u_ref: np.ndarray) -> np.ndarray:
    """NESC check-case metric along axis 0: 100 max|u - u_ref| / max|u_ref|."""
    scale = np.max(np.abs(u_ref), axis=0)
    diff = np.max(np.abs(u - u_ref), axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(scale > 0, 100.0 * diff / scale, np.where(diff > 0, np.inf, 0.0))


def compare(obs: np.ndarray, obs_ref: np.ndarray, tolerance_pct: float,
            per_state_pct: dict[str, float]) -> list[dict]:
    """Per UAV, per state: max |difference|, delta% and pass/fail. Angles unwrapped."""
    a, r = obs.copy(), obs_ref.copy()
    for name in ANGLE_COLUMNS:
        j = OBS_NAMES.index(name)
        a[:, :, j] = np.unwrap(a[:, :, j], axis=0)
        r[:, :, j] = np.unwrap(r[:, :, j], axis=0)
    max_abs = np.max(np.abs(a - r), axis=0)
    delta = nesc_delta_pct(a, r)
    result = []
    for i in range(obs.shape[1]):
        states = {}
        for j, name in enumerate(OBS_NAMES):
            tol = per_state_pct.get(name, tolerance_pct)
            states[name] = {
                "max_abs_diff": float(max_abs[i, j]),
                "delta_pct": float(delta[i, j]),
                "tolerance_pct": tol,
                "pass": bool(delta[i, j] <= tol),
            }
        result.append({"uav": i + 1, "states": states})
    return result


def crosscheck(scenario: Scenario, out: Path, environment: str | None = None,
               plot: bool = True, **jsbsim_options) -> dict:
    """Run both plants on the scenario's open-loop inputs; write CSVs, JSON and plots."""
    from ptetc_fdm.plants.analytic import AnalyticPlant
    from ptetc_fdm.plants.jsbsim import JSBSimPlant

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    env = environment or scenario.environment
    params = load_params(coefficient_file(scenario.aircraft), scenario.rate_convention)
    t = scenario.time_grid()
    thrust, surfaces = sample_open_loop(scenario.open_loop, t)
    x0 = scenario.initial_states()
    n, dt = scenario.n_uav, scenario.dt_s

    plants = {
        "analytic": AnalyticPlant(params, n, dt),
        "jsbsim": JSBSimPlant(params, n, dt, environment=env, aircraft=scenario.aircraft,
                              **jsbsim_options),
    }
    delay = max(p.input_delay_steps for p in plants.values())
    obs = {}
    for name, plant in plants.items():
        log = TimeSeriesLog(OBS_NAMES, n, scenario.n_steps, scenario.log_every)
        try:
            obs[name] = run_open_loop(plant, x0, thrust, surfaces, delay - plant.input_delay_steps, log)
        finally:
            log.write_csv(out / f"{name}.csv")
            plant.close()

    uavs = compare(obs["jsbsim"], obs["analytic"], scenario.crosscheck.tolerance_pct,
                   scenario.crosscheck.per_state_pct)
    report = {
        "scenario": scenario.name,
        "source": scenario.source,
        "environment": env,
        "jsbsim_options": jsbsim_options,
        "reference": "analytic",
        "metric": "delta_pct = 100 max|u - u_ref| / max|u_ref| (NASA NESC check-case)",
        "dt_s": dt,
        "duration_s": scenario.duration_s,
        "pass": all(s["pass"] for u in uavs for s in u["states"].values()),
        "uavs": uavs,
    }
    (out / "crosscheck.json").write_text(json.dumps(report, indent=2) + "\n")
    if plot:
        from ptetc_fdm.plots import plot_crosscheck
        for i in range(n):
            plot_crosscheck(t, obs["analytic"][:, i], obs["jsbsim"][:, i], i + 1,
                            out / f"overlay_uav{i + 1}.png", env)
    return report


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
    lines.append("PASS" if report["pass"] else "FAIL: states marked ! exceed their tolerance")
    return "\n".join(lines)
