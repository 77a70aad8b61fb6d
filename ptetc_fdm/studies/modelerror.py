"""Model error: the Aerosonde's open-loop responses on its analytic twin and on JSBSim.

The twin is eq. (1) with the linear derivatives and an ideal thrust (the controller's model);
JSBSim flies the blended lift and the drag polar through stall, its motor and propeller and
their torque (docs/aerosonde.md). Both start from the twin's straight level trim at each speed
of SPEEDS and take the same inputs (each case of CASES: an elevator doublet about the trim
elevator, or a step of the thrust command; the thrust command reaches each plant's engine
through the same throttle mapping), JSBSim's one step earlier (its input_delay_steps, as in
studies/crosscheck.py). Per case, the NESC delta% of each state against the twin, the largest
roll JSBSim's propeller torque gives, the largest difference of the thrust the engines applied
and the largest angle of attack on JSBSim.

    python -m ptetc_fdm.studies.modelerror --out runs/results/modelerror

writes modelerror.json, modelerror.csv (the table) and modelerror.png (the responses).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.params import coefficient_file, load_params
from ptetc_fdm.aircraft.trim import trim_level
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.plants import OBS_NAMES, make_plant
from ptetc_fdm.studies.crosscheck import nesc_delta_pct

AIRCRAFT = "aerosonde"
#: Trim speeds (m/s): the book's Va0 = 25 m/s, where the polar meets the linear drag, and about it.
SPEEDS = (20.0, 25.0, 30.0)
DT_S = 0.001
DURATION_S = 6.0
START_S = 1.0
#: States compared by delta% (the twin flies no roll: roll is reported as its largest difference).
STATES = ("V_mps", "alpha_rad", "theta_rad", "q_radps", "z_m")
ALTITUDE_M = 100.0


class Case(NamedTuple):
    """An open-loop input about the trim: an elevator doublet of ``elevator_deg`` (nose up for
    1 s from START_S, nose down for 1 s, then back), or a thrust command ``thrust_factor`` x
    the trim thrust from START_S on. ``aileron_trim``: JSBSim holds the aileron that balances
    its propeller's torque at the trim (:func:`torque_aileron`); False: the twin's trim aileron."""

    name: str
    elevator_deg: float = 0.0
    thrust_factor: float = 1.0
    aileron_trim: bool = True


CASES = (Case("elevator 1 deg, no aileron trim", elevator_deg=1.0, aileron_trim=False),
         Case("elevator 1 deg", elevator_deg=1.0), Case("elevator 3 deg", elevator_deg=3.0),
         Case("elevator 10 deg", elevator_deg=10.0), Case("elevator 25 deg", elevator_deg=25.0),
         Case("thrust +30 %", thrust_factor=1.3), Case("thrust: full throttle", thrust_factor=100.0))


def inputs(case: Case, trim, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(thrust (K,), surfaces (K, 3)) of a case about ``trim`` on the time grid t."""
    thrust = np.where(t >= START_S, case.thrust_factor * trim.thrust_N, trim.thrust_N)
    surfaces = np.tile(trim.surfaces_rad, (t.shape[0], 1))
    a = math.radians(case.elevator_deg)
    surfaces[(t >= START_S) & (t < START_S + 1.0), 1] -= a         # nose up (Cm_de < 0)
    surfaces[(t >= START_S + 1.0) & (t < START_S + 2.0), 1] += a
    return thrust, surfaces


def torque_aileron(p, x0, thrust, surfaces) -> np.ndarray:
    """(N,) the aileron (rad) whose rolling moment qbar S b Cl_da da cancels JSBSim's propeller
    torque (moments/l-prop-lbsft) at the initial state and inputs: JSBSim's trim against the
    torque, which the twin does not have."""
    from ptetc_fdm.aircraft.jsbsim_xml import NM_PER_LBFFT

    jsb = make_plant("jsbsim", p, x0.shape[0], DT_S, aircraft=AIRCRAFT)
    obs = jsb.reset(x0, thrust, surfaces)
    torque = np.array([f["moments/l-prop-lbsft"] for f in jsb.fdms]) * NM_PER_LBFFT
    jsb.close()
    qsb = 0.5 * p.rho * obs[:, 12] ** 2 * p.S * p.b
    return -torque / (qsb * p.Cl_da)


def _fly(plant, x0, thrust, surfaces, shift: int):
    """Observations (K, N, 15) and applied thrust (K, N) of thrust (K, N), surfaces (K, N, 3),
    the inputs ``shift`` steps late."""
    k_steps, n = thrust.shape
    zeros = np.zeros((n, 3))
    obs = np.empty((k_steps, n, len(OBS_NAMES)))
    applied = np.empty((k_steps, n))
    obs[0] = plant.reset(x0, thrust[0], surfaces[0])
    applied[0] = plant.applied[:, 0]
    for k in range(k_steps - 1):
        j = max(k - shift, 0)
        obs[k + 1] = plant.step(thrust[j], surfaces[j], zeros, zeros)
        applied[k + 1] = plant.applied[:, 0]
    plant.close()
    return obs, applied


def fly(speeds=SPEEDS, cases=CASES, duration_s: float = DURATION_S, dt: float = DT_S) -> dict:
    """Every case at every speed on both plants, as one team of len(speeds) x len(cases) UAVs."""
    p = load_params(coefficient_file(AIRCRAFT))
    t = np.arange(int(round(duration_s / dt)) + 1) * dt
    trims = [trim_level(p, v) for v in speeds]
    combos = [(i, c) for i in range(len(speeds)) for c in cases]
    n = len(combos)
    x0 = np.empty((n, 12))
    thrust = np.empty((t.shape[0], n))
    surfaces = np.empty((t.shape[0], n, 3))
    for m, (i, c) in enumerate(combos):
        x0[m] = trims[i].state
        x0[m, 2] = -ALTITUDE_M
        thrust[:, m], surfaces[:, m] = inputs(c, trims[i], t)
    trimmed = np.array([c.aileron_trim for _, c in combos])
    da = np.where(trimmed, torque_aileron(p, x0, thrust[0], surfaces[0]), 0.0)
    twin = make_plant("analytic", p, n, dt, aircraft=AIRCRAFT)
    jsb = make_plant("jsbsim", p, n, dt, aircraft=AIRCRAFT)
    shift = jsb.input_delay_steps - twin.input_delay_steps
    obs_a, thr_a = _fly(twin, x0, thrust, surfaces, shift)
    surfaces_j = surfaces.copy()
    surfaces_j[:, :, 0] += da
    obs_j, thr_j = _fly(jsb, x0, thrust, surfaces_j, 0)
    return {"t": t, "speeds": list(speeds), "cases": list(cases), "combos": combos, "trims": trims,
            "aileron_trim": da,
            "analytic": obs_a, "jsbsim": obs_j, "thrust_analytic": thr_a, "thrust_jsbsim": thr_j}


def rows(flown: dict) -> list[dict]:
    """One row per speed and case: the numbers of the table."""
    out = []
    idx = [OBS_NAMES.index(s) for s in STATES]
    phi = OBS_NAMES.index("phi_rad")
    alpha = OBS_NAMES.index("alpha_rad")
    for m, (i, c) in enumerate(flown["combos"]):
        a, j = flown["analytic"][:, m], flown["jsbsim"][:, m]
        delta = nesc_delta_pct(j[:, idx], a[:, idx])
        tr = flown["trims"][i]
        out.append({"speed_mps": flown["speeds"][i], "case": c.name,
                    "jsbsim_aileron_trim_deg": float(np.degrees(flown["aileron_trim"][m])),
                    "trim": {"alpha_deg": math.degrees(tr.alpha_rad), "thrust_N": tr.thrust_N,
                             "elevator_deg": math.degrees(tr.surfaces_rad[1])},
                    "delta_pct": {s: (None if not np.isfinite(d) else float(d)) for s, d in zip(STATES, delta)},
                    "max_abs_roll_diff_deg": float(np.degrees(np.max(np.abs(j[:, phi] - a[:, phi])))),
                    "max_abs_thrust_diff_N": float(np.max(np.abs(flown["thrust_jsbsim"][:, m]
                                                                - flown["thrust_analytic"][:, m]))),
                    "max_alpha_jsbsim_deg": float(np.degrees(np.max(j[:, alpha]))),
                    "max_alpha_analytic_deg": float(np.degrees(np.max(a[:, alpha])))})
    return out


def figure(flown: dict, path: Path) -> None:
    """Speed, angle of attack and roll of three cases at each speed, both plants."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = ("elevator 1 deg, no aileron trim", "elevator 1 deg", "elevator 25 deg", "thrust: full throttle")
    cols = [(OBS_NAMES.index("V_mps"), "V [m/s]", 1.0), (OBS_NAMES.index("alpha_rad"), "alpha [deg]", 180 / math.pi),
            (OBS_NAMES.index("phi_rad"), "roll [deg]", 180 / math.pi)]
    fig, axes = plt.subplots(len(cols), len(shown), figsize=(15, 7.5), sharex=True)
    t = flown["t"]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for b, name in enumerate(shown):
        for m, (i, c) in enumerate(flown["combos"]):
            if c.name != name:
                continue
            for r, (k, label, f) in enumerate(cols):
                ax = axes[r, b]
                ax.plot(t, flown["analytic"][:, m, k] * f, color=colors[i], lw=1.0,
                        label=f"twin {flown['speeds'][i]:g} m/s")
                ax.plot(t, flown["jsbsim"][:, m, k] * f, color=colors[i], lw=1.0, ls="--",
                        label=f"JSBSim {flown['speeds'][i]:g} m/s")
                ax.set_ylabel(label)
                ax.grid(True, alpha=0.3)
        axes[0, b].set_title(name)
        axes[-1, b].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7, ncol=2)
    fig.suptitle("Aerosonde open loop from the twin's trim: twin (solid) and JSBSim (dashed)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(flown: dict, out: Path) -> list[dict]:
    """modelerror.json, modelerror.csv and modelerror.png into ``out``; returns the rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    table = rows(flown)
    doc = {"aircraft": AIRCRAFT, "reference": "analytic twin (eq. (1), linear derivatives, ideal thrust)",
           "metric": "delta_pct = 100 max|u - u_ref| / max|u_ref| (NASA NESC check-case)",
           "dt_s": float(flown["t"][1] - flown["t"][0]), "duration_s": float(flown["t"][-1]),
           "start_s": START_S, "rows": table}
    (out / "modelerror.json").write_text(json.dumps(doc, indent=2) + "\n")
    head = (["speed_mps", "case", "jsbsim_aileron_trim_deg"] + [f"delta_pct_{s}" for s in STATES]
            + ["max_abs_roll_diff_deg", "max_abs_thrust_diff_N", "max_alpha_jsbsim_deg", "max_alpha_analytic_deg"])
    lines = [",".join(head)]
    for r in table:
        vals = [f"{r['speed_mps']:g}", r["case"], f"{r['jsbsim_aileron_trim_deg']:.6g}"] + [
            "" if r["delta_pct"][s] is None else f"{r['delta_pct'][s]:.6g}" for s in STATES] + [
            f"{r[k]:.6g}" for k in head[-4:]]
        lines.append(",".join(vals))
    (out / "modelerror.csv").write_text("\n".join(lines) + "\n")
    figure(flown, out / "modelerror.png")
    return table


def task(out: str) -> dict:
    """The study into ``out`` for `make results`; never raises."""
    res = {"dir": out, "status": "completed", "message": ""}
    try:
        write(fly(), Path(out))
    except Exception as exc:  # noqa: BLE001 - reported, the other tasks go on
        res["status"], res["message"] = "failed", f"{type(exc).__name__}: {exc}"
    return res


def collect(out: Path) -> dict | None:
    """modelerror.json of ``out`` (None when the study has not been flown)."""
    f = Path(out) / "modelerror.json"
    return json.loads(f.read_text()) if f.is_file() else None


def table_markdown(doc: dict | None) -> str:
    """The table of docs/aerosonde.md's generated region."""
    if not doc:
        return "(not flown: `make results` runs studies/modelerror.py)"
    head = ["V trim [m/s]", "input", "JSBSim aileron trim [deg]", "delta% V", "delta% alpha", "delta% theta", "delta% q", "delta% z",
            "max roll diff [deg]", "max thrust diff [N]", "max alpha twin / JSBSim [deg]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in doc["rows"]:
        d = r["delta_pct"]
        cells = [f"{r['speed_mps']:g}", r["case"], f"{r['jsbsim_aileron_trim_deg']:.3g}"] + ["-" if d[s] is None else f"{d[s]:.3g}" for s in STATES] + [
            f"{r['max_abs_roll_diff_deg']:.3g}", f"{r['max_abs_thrust_diff_N']:.3g}",
            f"{r['max_alpha_analytic_deg']:.3g} / {r['max_alpha_jsbsim_deg']:.3g}"]
        lines.append("| " + " | ".join(cells) + " |")
    trims = {r["speed_mps"]: r["trim"] for r in doc["rows"]}
    lines += ["", "Trims (the twin's): " + "; ".join(
        f"{v:g} m/s: alpha {t['alpha_deg']:.2f} deg, elevator {t['elevator_deg']:.2f} deg, thrust {t['thrust_N']:.2f} N"
        for v, t in trims.items()) + f". {doc['duration_s']:g} s at dt = {doc['dt_s'] * 1e3:g} ms, inputs from "
              f"t = {doc['start_s']:g} s."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ptetc_fdm.studies.modelerror", description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="runs/modelerror", help="output folder (default runs/modelerror)")
    args = ap.parse_args(argv)
    try:
        table = write(fly(), Path(args.out))
    except ConfigError as exc:
        print(f"ptetc: error: {exc}", file=sys.stderr)
        return 2
    print(table_markdown({"rows": table, "duration_s": DURATION_S, "dt_s": DT_S, "start_s": START_S}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
