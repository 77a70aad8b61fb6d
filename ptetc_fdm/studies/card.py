"""The aircraft card: trim, modes and integrator margins at given speeds (`ptetc aircraft`).

For each rate convention and speed: the straight level trim
(:func:`ptetc_fdm.aircraft.trim.trim_level`), the modes of the linear model about it
(:func:`ptetc_fdm.aircraft.linear.modes`), JSBSim's own linearisation at the same point
(:func:`ptetc_fdm.plants.jsbsim_linear.linearize`, compared by eigenvalues) and, from
the fastest eigenvalue, lambda h for each integrator in use
(:func:`ptetc_fdm.aircraft.integrators.assess`). Written as card.md, card.json and
poles.png; :func:`scenario_warning` is the check `ptetc validate` makes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ptetc_fdm.aircraft import integrators, linear, trim
from ptetc_fdm.aircraft.model import STATE_NAMES
from ptetc_fdm.aircraft.params import RATE_CONVENTIONS, coefficient_file, load_params, load_propulsion
from ptetc_fdm.errors import ConfigError

DEFAULT_SPEEDS_MPS = (20.0, 30.0, 40.0, 50.0, 60.0)
#: JSBSim rate integrators tabulated against substeps (how far each is "ok").
ALTERNATIVES = ("euler", "ab2", "ab3")


def default_speeds(aircraft: str) -> tuple[float, ...]:
    """The card's speeds: DEFAULT_SPEEDS_MPS, or across the envelope of an aircraft with a
    propeller (studies.card_book.default_speeds)."""
    path = coefficient_file(aircraft)
    if load_propulsion(path) is None:
        return DEFAULT_SPEEDS_MPS
    from ptetc_fdm.studies.card_book import default_speeds as envelope_speeds
    return envelope_speeds(aircraft, load_params(path))


def integrator_setups(dt: float) -> list[dict]:
    """The integrators of the plants: {plant, method (of the rate modes), substeps, dt_s}."""
    from ptetc_fdm.plants.jsbsim import (JSBSIM_DEFAULT_INTEGRATORS, MATCHED_INTEGRATORS,
                                         MATCHED_SUBSTEPS, STANDARD_SUBSTEPS)
    return [
        {"plant": "analytic", "method": "rk4", "substeps": 1, "dt_s": dt},
        {"plant": "jsbsim matched", "method": MATCHED_INTEGRATORS[0], "substeps": MATCHED_SUBSTEPS, "dt_s": dt},
        {"plant": "jsbsim standard", "method": JSBSIM_DEFAULT_INTEGRATORS[0], "substeps": STANDARD_SUBSTEPS,
         "dt_s": dt},
    ]


def _complex(z: complex) -> list[float]:
    return [float(z.real), float(z.imag)]


def _assessment(setup: dict, lam: complex) -> dict:
    a = integrators.assess(setup["method"], lam, setup["dt_s"], setup["substeps"])
    return {**setup, "lambda_h": _complex(a.z), "factor": _complex(a.factor), "exact": _complex(a.exact),
            "max_root": a.max_root, "error": a.error, "verdict": a.verdict}


#: Speeds (m/s) scanned for the speed limits: the fastest mode on a 1 m/s grid.
LIMIT_GRID_MPS = np.arange(5.0, 301.0, 1.0)
#: The speeds (m/s) and plant steps (s) a card is made for: below 1 m/s the aerodynamics
#: vanish, above the scan's 300 m/s the incompressible table means nothing; a step beyond
#: 0.1 s is no plant step of this bench (its fastest modes are ~100/s).
SPEED_RANGE_MPS = (1.0, float(LIMIT_GRID_MPS[-1]))
DT_RANGE_S = (1e-6, 0.1)


def speed_limits(p, setups, dt: float) -> list[float]:
    """For each (method, substeps) of ``setups``: the speed (m/s, to 0.1) below which the
    method is "ok" on the fastest mode at dt; inf when ok on the whole grid
    (:data:`LIMIT_GRID_MPS`), 0 when not ok at its first speed. The verdict is not
    monotone in the speed (Euler's factor passes 0 and comes back), so the grid is
    scanned for the first failure, which is then bisected."""
    lams = [linear.fastest_at_speed(p, float(v)) for v in LIMIT_GRID_MPS]
    out = []
    for method, n in setups:
        def ok(lam):
            return integrators.assess(method, lam, dt, n).verdict == "ok"
        bad = next((k for k, lam in enumerate(lams) if not ok(lam)), None)
        if bad is None or bad == 0:
            out.append(math.inf if bad is None else 0.0)
            continue
        lo, hi = LIMIT_GRID_MPS[bad - 1], LIMIT_GRID_MPS[bad]
        while hi - lo > 0.05:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(linear.fastest_at_speed(p, mid)) else (lo, mid)
        out.append(round(float(lo), 1))
    return out


def speed_entry(p, V: float, dt: float, jsbsim: bool = True, propulsion=None) -> dict:
    """Trim, modes, JSBSim comparison and integrator margins of one convention at V (with
    a propeller: the trim's throttle too)."""
    entry: dict = {"V_mps": float(V)}
    try:
        t = trim.trim_level(p, V)
    except trim.NoTrim as exc:
        entry["no_trim"] = str(exc)
        lam = linear.fastest_at_speed(p, V)
    else:
        entry["trim"] = {"alpha_deg": math.degrees(t.alpha_rad), "thrust_N": t.thrust_N,
                         "aileron_deg": math.degrees(t.surfaces_rad[0]),
                         "elevator_deg": math.degrees(t.surfaces_rad[1]),
                         "rudder_deg": math.degrees(t.surfaces_rad[2]), "residual": t.residual}
        if propulsion is not None:
            from ptetc_fdm.studies.card_book import throttle_entry
            entry["trim"].update(throttle_entry(p, propulsion, V))
        a, b = linear.jacobians(p, t.state, t.thrust_N, t.surfaces_rad)
        entry["A"] = a.tolist()
        entry["B"] = b.tolist()
        entry["modes"] = [{"name": m.name, "eigenvalue": _complex(m.eigenvalue), "wn_radps": m.wn_radps,
                           "zeta": m.zeta, "tau_s": m.tau_s, "longitudinal_share": m.longitudinal_share}
                          for m in linear.modes(a, V)]
        lam = linear.fastest_eigenvalue(a)
        if jsbsim:
            entry["jsbsim"] = _jsbsim_comparison(p, t, a)
    entry["fastest_eigenvalue"] = _complex(lam)
    entry["integrators"] = [_assessment(s, lam) for s in integrator_setups(dt)]
    return entry


def _jsbsim_comparison(p, t, a) -> dict:
    """Eigenvalues of FGLinearization's A against ours: the largest relative distance of
    each of ours to the nearest of JSBSim's."""
    from ptetc_fdm.plants.jsbsim_linear import dynamic_eigenvalues, linearize

    theirs = dynamic_eigenvalues(linearize(p, t.state, t.thrust_N, t.surfaces_rad))
    ours = np.linalg.eigvals(linear.dynamic_block(a))
    worst = max(float(np.min(np.abs(theirs - lam)) / abs(lam)) for lam in ours)
    return {"eigenvalues": [_complex(z) for z in sorted(theirs, key=lambda z: -abs(z))],
            "max_rel_eigenvalue_difference": worst}


def build(aircraft: str = "ptetc_uav", speeds=DEFAULT_SPEEDS_MPS, conventions=RATE_CONVENTIONS,
          dt: float = 0.001, jsbsim: bool = True) -> dict:
    """The card as a dict (card.json). ConfigError for a speed outside SPEED_RANGE_MPS or a
    step outside DT_RANGE_S (NaN included): no meaningful card there."""
    lo, hi = SPEED_RANGE_MPS
    for v in speeds:
        if not lo <= v <= hi:
            raise ConfigError("--speed", "", f"must be a flight speed from {lo:g} to {hi:g} m/s (the "
                              f"speed-limit scan's top; the table has no compressibility), got {v:g}")
    if not DT_RANGE_S[0] <= dt <= DT_RANGE_S[1]:
        raise ConfigError("--dt", "", f"must be a plant step from {DT_RANGE_S[0]:g} to {DT_RANGE_S[1]:g} s, "
                          f"got {dt:g}")
    path = coefficient_file(aircraft)
    card = {"aircraft": aircraft, "dt_s": dt, "alpha_max_deg": math.degrees(trim.ALPHA_MAX_RAD),
            "accuracy": integrators.ACCURACY, "A_B_rows": list(STATE_NAMES), "B_columns": list(linear.INPUT_NAMES),
            "conventions": {}}
    setups = integrator_setups(dt)
    alternatives = [(m, n) for m in ALTERNATIVES for n in (1, 2, 4, 8)]
    propulsion = load_propulsion(path)
    for conv in conventions:
        p = load_params(path, conv)
        limits = speed_limits(p, [(s["method"], s["substeps"]) for s in setups] + alternatives, dt)
        card["conventions"][conv] = {
            "lowest_level_speed_mps": trim.lowest_level_speed(p),
            "elevator_free_alpha_deg": math.degrees(trim.elevator_free_alpha(p)),
            "speeds": [speed_entry(p, v, dt, jsbsim, propulsion) for v in speeds],
            "speed_limits_mps": [{**s, "ok_up_to_mps": v} for s, v in zip(setups, limits)],
            "alternatives_ok_up_to_mps": dict(zip([f"{m} at dt/{n}" for m, n in alternatives],
                                                  limits[len(setups):])),
        }
    p0 = load_params(path, conventions[0])
    if propulsion is not None:          # a propeller: the envelope, and the book and JSBSim's trim beside it
        from ptetc_fdm.aircraft.envelope import speed_range
        from ptetc_fdm.studies.card_book import comparison

        card["envelope_mps"] = list(speed_range(p0, propulsion))
        book = comparison(aircraft, load_params(path), jsbsim)
        if book is not None:
            card["book"] = book
    card["stability_limits"] = {m: integrators.real_stability_limit(m) for m in integrators.METHODS}
    card["elevator_free_speed_mps"] = _elevator_free_speed(p0)
    return card


def _elevator_free_speed(p) -> float:
    """The one level-flight speed with the elevator at zero (bisection on the trim elevator)."""
    lo, hi = trim.lowest_level_speed(p) + 0.01, 200.0
    de = lambda v: trim.trim_level(p, v).surfaces_rad[1]     # noqa: E731
    if de(lo) * de(hi) > 0:
        return math.nan
    while hi - lo > 1e-3:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if de(mid) * de(lo) > 0 else (lo, mid)
    return round(0.5 * (lo + hi), 2)


def _limit(v: float | None) -> str:
    """A speed limit of :func:`speed_limits` (inf, or None as read back from card.json:
    beyond its grid)."""
    return f"> {LIMIT_GRID_MPS[-1]:g}" if v is None or v == math.inf else f"{v:g}"


def _fmt(x: float | None, digits: int = 4) -> str:
    if x is None:               # a non-finite number read back from card.json
        return "-"
    if not math.isfinite(x):
        return "inf" if x > 0 else ("-inf" if x < 0 else "nan")
    return f"{x:.{digits}g}"


def _eig(z) -> str:
    re, im = z
    return _fmt(re) if im == 0 else f"{_fmt(re)} ± {_fmt(abs(im))}j"


def markdown(card: dict) -> str:
    """card.md: per convention, the trim table, the modes table and the integrator table."""
    out = [f"# Aircraft card: {card['aircraft']}", "",
           f"Straight wings-level level flight, table density; trims need |alpha| <= "
           f"{card['alpha_max_deg']:g} deg. With the elevator at zero the aircraft trims at "
           f"{_fmt(card['elevator_free_speed_mps'])} m/s only. Integrators at dt = {card['dt_s']:g} s: "
           f"verdict ok when the fastest mode's factor per step is within {card['accuracy']:g} of exp(lambda dt) "
           f"(at a speed without trim, the fastest eigenvalue is taken about the untrimmed level state at the "
           f"elevator-free alpha)."]
    for conv, c in card["conventions"].items():
        out += ["", f"## rate_convention: {conv}", "",
                f"Lowest level-flight speed: {_fmt(c['lowest_level_speed_mps'])} m/s.", "",
                "| V (m/s) | alpha (deg) | thrust (N) | aileron (deg) | elevator (deg) | rudder (deg) |",
                "|---|---|---|---|---|---|"]
        powered = "envelope_mps" in card
        if powered:
            out[-2:] = [out[-2] + " throttle |", out[-1] + "---|"]
        for s in c["speeds"]:
            if "trim" in s:
                t = s["trim"]
                out.append(f"| {s['V_mps']:g} | {t['alpha_deg']:.3f} | {t['thrust_N']:.1f} | {t['aileron_deg']:.3f} "
                           f"| {t['elevator_deg']:.3f} | {t['rudder_deg']:.3f} |"
                           + ((f" {t['throttle']:.4f} |" if "throttle" in t else f" beyond: {t['beyond']} |")
                              if powered else ""))
            else:
                out.append(f"| {s['V_mps']:g} | no trim: {s['no_trim']} | | | | |" + (" |" if powered else ""))
        out += ["", "| V (m/s) | mode | eigenvalue (1/s) | wn (rad/s) | zeta | tau (s) |", "|---|---|---|---|---|---|"]
        for s in c["speeds"]:
            for m in s.get("modes", []):
                out.append(f"| {s['V_mps']:g} | {m['name']} | {_eig(m['eigenvalue'])} | {_fmt(m['wn_radps'])} "
                           f"| {_fmt(m['zeta'], 3)} | {_fmt(m['tau_s'])} |")
        jsb = [s["jsbsim"]["max_rel_eigenvalue_difference"] for s in c["speeds"] if "jsbsim" in s]
        if jsb:
            out += ["", f"JSBSim's FGLinearization at the same trims: eigenvalues within "
                        f"{max(jsb):.1e} (relative) of these."]
        out += ["", "| V (m/s) | fastest eigenvalue (1/s) | plant | rate integrator | lambda h | factor per step "
                    "| exp(lambda dt) | verdict |", "|---|---|---|---|---|---|---|---|"]
        for s in c["speeds"]:
            for a in s["integrators"]:
                out.append(f"| {s['V_mps']:g} | {_eig(s['fastest_eigenvalue'])} | {a['plant']} | {a['method']} "
                           f"at dt/{a['substeps']} | {_eig(a['lambda_h'])} | {_eig(a['factor'])} "
                           f"| {_eig(a['exact'])} | {a['verdict']} |")
        out += ["", "| plant | rate integrator | ok up to (m/s) |", "|---|---|---|"]
        for s in c["speed_limits_mps"]:
            out.append(f"| {s['plant']} | {s['method']} at dt/{s['substeps']} | {_limit(s['ok_up_to_mps'])} |")
        alt = c["alternatives_ok_up_to_mps"]
        out += ["", "Other JSBSim rate integrators, ok up to (m/s): "
                + ", ".join(f"{k} {_limit(v)}" for k, v in alt.items()) + "."]
    from ptetc_fdm.studies.card_book import markdown as powered_lines
    out += powered_lines(card)
    out += ["", "Real-axis stability limits of lambda h: "
            + ", ".join(f"{m} {v:.4g}" for m, v in card["stability_limits"].items()) + "."]
    return "\n".join(out) + "\n"


def plot_poles(card: dict, path: Path) -> None:
    """poles.png: the eigenvalues per convention and speed (per-rad/s on a symlog axis)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    convs = list(card["conventions"])
    fig, axes = plt.subplots(1, len(convs), figsize=(6 * len(convs), 4.5), squeeze=False)
    for ax, conv in zip(axes[0], convs):
        for s in card["conventions"][conv]["speeds"]:
            if "modes" not in s:
                continue
            lam = np.array([complex(*m["eigenvalue"]) for m in s["modes"]])
            lam = np.concatenate([lam, lam[lam.imag != 0].conj()])
            ax.plot(lam.real, lam.imag, "x", label=f"{s['V_mps']:g} m/s")
        ax.set_xscale("symlog", linthresh=1.0)
        ax.axvline(0.0, color="k", lw=0.5)
        ax.set_xlabel("Re lambda (1/s)")
        ax.set_ylabel("Im lambda (1/s)")
        ax.set_title(f"{card['aircraft']}, rate_convention {conv}")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:   # (no speed with a trim: no modes, no legend)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(card: dict, out: Path) -> list[Path]:
    """card.md, card.json and poles.png into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    md, js, png = out / "card.md", out / "card.json", out / "poles.png"
    md.write_text(markdown(card))
    js.write_text(json.dumps(_clean(card), indent=1, allow_nan=False) + "\n")
    plot_poles(card, png)
    return [md, js, png]


def _clean(x):
    """Non-finite floats as null (strict JSON)."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_clean(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def scenario_top_speed(scenario) -> float:
    """The highest speed a scenario asks for (m/s): initial speeds and the reference,
    sampled at 2001 points over the run."""
    from ptetc_fdm.scenario.references import SpeedReference, signal

    v = max(u.V_mps for u in scenario.uavs)
    if scenario.controller is not None:
        grid = np.linspace(0.0, scenario.duration_s, 2001)
        ref, _ = SpeedReference.from_signal(signal(scenario.reference.speed_mps, "speed_mps")).sample(grid)
        v = max(v, float(np.max(ref)))
    return v


def scenario_warning(scenario) -> str | None:
    """One line when a plant's integrator is unstable or inaccurate on the fastest mode at
    the scenario's highest speed, for its dt (analytic RK4 and JSBSim in the scenario's
    environment); None when all are ok."""
    p = load_params(coefficient_file(scenario.aircraft), scenario.rate_convention)
    V = scenario_top_speed(scenario)
    lam = linear.fastest_at_speed(p, V)
    env = f"jsbsim {scenario.environment}"
    bad = [a for a in (_assessment(s, lam) for s in integrator_setups(scenario.dt_s))
           if a["plant"] in ("analytic", env) and a["verdict"] != "ok"]
    if not bad:
        return None
    what = "; ".join(f"{a['plant']} ({a['method']} at dt/{a['substeps']}): {a['verdict']}, lambda h = "
                     f"{_eig(a['lambda_h'])}, factor {_eig(a['factor'])} against exp(lambda dt) "
                     f"{_eig(a['exact'])}" for a in bad)
    return (f"{scenario.source}: dt_s: at {V:.4g} m/s the fastest mode is {_eig(_complex(lam))} 1/s; {what} "
            f"(docs/aircraft-card.md)")
