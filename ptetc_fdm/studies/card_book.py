"""The aircraft card of an aircraft with a propeller: throttle, envelope, and the comparison
with the values its book publishes (aircraft/<name>/book_values.yaml) and with JSBSim's own
trim and linearisation (studies/jsbsim_trim.py). Part of `ptetc aircraft` (studies/card.py).
"""

from __future__ import annotations

import math

import numpy as np

from ptetc_fdm.aircraft import book as B
from ptetc_fdm.aircraft import envelope, linear, trim
from ptetc_fdm.aircraft.params import coefficient_file, load_propulsion, load_stall
from ptetc_fdm.aircraft.propulsion import thrust_of_throttle

DEG = 180.0 / math.pi


def propulsion_of(aircraft: str):
    return load_propulsion(coefficient_file(aircraft))


def default_speeds(aircraft: str, p) -> tuple[float, ...]:
    """Across the envelope: its two edges and every 5 m/s between them."""
    lo, hi = envelope.speed_range(p, propulsion_of(aircraft))
    inner = [float(v) for v in np.arange(5.0 * math.ceil(lo / 5.0), hi, 5.0) if lo + 0.5 < v < hi - 0.5]
    return tuple([round(lo + 0.01, 2)] + inner + [round(hi - 0.01, 2)])


def throttle_entry(p, pr, V: float) -> dict:
    """{throttle, full_thrust_N} of the level trim at V, or {beyond: reason}."""
    try:
        t = envelope.powered_trim(p, pr, V)
    except trim.NoTrim as exc:
        return {"beyond": str(exc)}
    return {"throttle": t.throttle, "full_thrust_N": t.full_thrust_N}


def _ours(p, pr, V: float) -> dict:
    """Our analytic trim at V and its linear model in the book's layout (throttle held)."""
    t = envelope.powered_trim(p, pr, V)
    a, b = linear.jacobians(p, t.trim.state, t.trim.thrust_N, t.trim.surfaces_rad)
    d_t, d_v = B.throttle_derivatives(p, pr, V, t.throttle)
    return {"trim": {"alpha_rad": t.trim.alpha_rad, "elevator_rad": t.trim.surfaces_rad[1], "throttle": t.throttle,
                     "thrust_N": t.trim.thrust_N},
            "model": B.book_layout(p, a, b, t.trim.alpha_rad, d_t, d_v)}


def comparison(aircraft: str, p, jsbsim: bool = True) -> dict | None:
    """The card's book section, None without a book file or a propeller."""
    path, pr = B.book_file(aircraft), propulsion_of(aircraft)
    if path is None or pr is None:
        return None
    book = B.load_book(path)
    V = book.trim["Va_mps"]
    st = load_stall(coefficient_file(aircraft))
    ours = _ours(p, pr, V)
    book_thrust = float(thrust_of_throttle(pr, p.rho, V, book.trim["throttle"]))
    rows = {"book": {**{k: book.trim[k] for k in ("alpha_rad", "elevator_rad", "throttle")}, "thrust_N": book_thrust},
            "this project (eq. (1), analytic plant)": ours["trim"]}
    if st is not None:
        rows["this project, the book's drag (C_D_p = 0)"] = B.book_model_trim(p, pr, V, st.e, 0.0)
    book_model = {"A_lon": book.A_lon, "B_lon": book.B_lon, "A_lat": book.A_lat, "B_lat": book.B_lat}
    modes = {"book": _pairs(B.named_eigenvalues(book.A_lon, book.A_lat)),
             "this project": _pairs(B.named_eigenvalues(ours["model"]["A_lon"], ours["model"]["A_lat"]))}
    out = {"source": book.source, "V_mps": V, "trim": rows, "modes": modes,
           "transfer": {"book": B.transfer_coefficients(book_model, V),
                        "this project": B.transfer_coefficients(ours["model"], V)},
           "models": {"book": {k: v.tolist() for k, v in book_model.items()},
                      "this project": {k: v.tolist() for k, v in ours["model"].items()}}}
    if jsbsim:
        from ptetc_fdm.studies.jsbsim_trim import trim_and_linearize

        out["jsbsim"] = _jsonable(trim_and_linearize(p, aircraft, V))
    return out


def _jsonable(r: dict) -> dict:
    return {k: ([[z.real, z.imag] for z in v] if k == "eigenvalues" else v) for k, v in r.items()}


def _c(z) -> str:
    z = complex(*z) if isinstance(z, (list, tuple)) else complex(z)
    return f"{z.real:.4g}" if z.imag == 0 else f"{z.real:.4g} ± {abs(z.imag):.4g}j"


def markdown(card: dict) -> list[str]:
    """The lines of the envelope and book sections (empty for an aircraft without them)."""
    out = []
    if "envelope_mps" in card:
        lo, hi = card["envelope_mps"]
        out += ["", f"Level-flight envelope (|alpha| <= {card['alpha_max_deg']:g} deg, within full throttle): "
                    f"{lo:.4g} .. {hi:.4g} m/s (aircraft/envelope.py; `ptetc validate` and `run` refuse a speed "
                    "reference outside it)."]
    c = card.get("book")
    if not c:
        return out
    out += ["", f"## Beside the book (Va = {c['V_mps']:g} m/s)", "", f"Published values: `{c['source']}` "
            "(aircraft/aerosonde/book_values.yaml says where each comes from).", "",
            "| trim | alpha (deg) | elevator (deg) | throttle | thrust (N) |", "|---|---|---|---|---|"]
    for name, t in c["trim"].items():
        out.append(f"| {name} | {t['alpha_rad'] * DEG:.3f} | {t['elevator_rad'] * DEG:.3f} | {t['throttle']:.4f} "
                   f"| {t['thrust_N']:.3f} |")
    j = c.get("jsbsim")
    if j is not None:
        if j["converged"]:
            out.append(f"| JSBSim FGTrim | {j['alpha_rad'] * DEG:.3f} | {j['elevator_rad'] * DEG:.3f} | "
                       f"{j['throttle']:.4f} | {j['thrust_N']:.3f} |")
        else:
            out.append(f"| JSBSim FGTrim | did not converge: {j['message']} | | | |")
    out += ["", "(book thrust: the supplement's propeller at the book's throttle. The book's trim has no parasitic "
                "drag, C_D_p = 0: with it this project's propeller and solver give the book's numbers.)", "",
            "| mode | book eigenvalue (1/s) | this project (1/s) |", "|---|---|---|"]
    for name, z in c["modes"]["book"].items():
        ours = c["modes"]["this project"].get(name)
        out.append(f"| {name} | {_c(z)} | {_c(ours) if ours is not None else '-'} |")
    out += ["", "| transfer-function coefficient (book section 5.4) | book | this project |", "|---|---|---|"]
    for k, v in c["transfer"]["book"].items():
        out.append(f"| {k} | {v:.4g} | {c['transfer']['this project'][k]:.4g} |")
    return out


def _pairs(modes: dict) -> dict:
    """Eigenvalues as [re, im] (card.json)."""
    return {name: [complex(z).real, complex(z).imag] for name, z in modes.items()}
