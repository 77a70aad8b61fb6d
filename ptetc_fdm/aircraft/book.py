"""Values a book publishes for an aircraft (``<name>/book_values.yaml``), and this project's
linear model in the book's layout, for the aircraft card's comparison.

The layout is Beard and McLain's eq. (5.43) and (5.50): x_lon = (u, w, q, theta, h),
u_lon = (elevator, throttle); x_lat = (v, p, r, phi, psi), u_lat = (aileron, rudder);
h is up (model.py's z is down). The book's throttle column and its A_lon[u, u] hold the
propeller's thrust change with throttle and with airspeed; eq. (1) takes the thrust
itself as input, so :func:`book_layout` adds both from the propeller model.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.params import AircraftParams, find_aircraft
from ptetc_fdm.aircraft.propulsion import Propulsion, thrust_of_throttle
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.yamlfile import read_mapping

BOOK_FILE = "book_values.yaml"
LON_STATES = ("u", "w", "q", "theta", "h")
LAT_STATES = ("v", "p", "r", "phi", "psi")
_LON = (3, 5, 10, 7, 2)             # model.py's indices; h = -z
_LAT = (4, 9, 11, 6, 8)
_TRIM_KEYS = ("Va_mps", "alpha_rad", "elevator_rad", "throttle")


class Book(NamedTuple):
    """A book's published trim and linear models (SI, rad)."""

    source: str
    trim: dict
    A_lon: np.ndarray
    B_lon: np.ndarray
    A_lat: np.ndarray
    B_lat: np.ndarray


def book_file(aircraft: str) -> Path | None:
    """The aircraft's book_values.yaml, None when it has none."""
    path = find_aircraft(aircraft) / BOOK_FILE
    return path if path.is_file() else None


def load_book(path: Path) -> Book:
    """The book file checked (shapes, the trim keys); ConfigError naming the field."""
    raw = read_mapping(path, "book values file")
    trim = raw.get("trim")
    if not isinstance(trim, dict) or any(not isinstance(trim.get(k), (int, float)) for k in _TRIM_KEYS):
        raise ConfigError(path, "trim", f"must give the numbers {', '.join(_TRIM_KEYS)}")
    mats = {}
    for key, shape in (("A_lon", (5, 5)), ("B_lon", (5, 2)), ("A_lat", (5, 5)), ("B_lat", (5, 2))):
        try:
            m = np.array(raw.get(key), dtype=float)
        except (TypeError, ValueError):
            m = np.zeros(0)
        if m.shape != shape:
            raise ConfigError(path, key, f"must be a {shape[0]} x {shape[1]} matrix of numbers")
        mats[key] = m
    return Book(str(raw.get("source", "")), {k: float(v) for k, v in trim.items() if isinstance(v, (int, float))},
                **mats)


def throttle_derivatives(p: AircraftParams, pr: Propulsion, V: float, throttle: float,
                         rel: float = 1e-6) -> tuple[float, float]:
    """(dT/d throttle (N), dT/dV (N s/m)) of the propeller at (V, throttle), central differences."""
    h, k = rel * max(1.0, throttle), rel * max(1.0, V)
    d_t = (thrust_of_throttle(pr, p.rho, V, throttle + h) - thrust_of_throttle(pr, p.rho, V, throttle - h)) / (2 * h)
    d_v = (thrust_of_throttle(pr, p.rho, V + k, throttle) - thrust_of_throttle(pr, p.rho, V - k, throttle)) / (2 * k)
    return float(d_t), float(d_v)


def book_layout(p: AircraftParams, a: np.ndarray, b: np.ndarray, alpha: float, dT_dthrottle: float,
                dT_dV: float) -> dict:
    """eq. (1)'s A (12, 12) and B (12, 4) (inputs thrust, aileron, elevator, rudder) at a
    level trim of angle of attack ``alpha``, at a held throttle: {A_lon, B_lon, A_lat, B_lat}
    in the book's layout. The thrust's speed change enters u_dot through V's dependence on
    u and w (dV/du = cos alpha, dV/dw = sin alpha)."""
    a = a.copy()
    a[3, 3] += dT_dV * math.cos(alpha) / p.m
    a[3, 5] += dT_dV * math.sin(alpha) / p.m
    sign = np.ones(12)
    sign[2] = -1.0                      # h = -z
    t = np.diag(sign)
    a, b = t @ a @ t, t @ b
    lon, lat = list(_LON), list(_LAT)
    return {"A_lon": a[np.ix_(lon, lon)], "B_lon": np.column_stack([b[lon, 2], b[lon, 0] * dT_dthrottle]),
            "A_lat": a[np.ix_(lat, lat)], "B_lat": np.column_stack([b[lat, 1], b[lat, 3]])}


def named_eigenvalues(a_lon: np.ndarray, a_lat: np.ndarray) -> dict:
    """The modes of a longitudinal and a lateral (5, 5) model without their neutral h and
    psi: {short period, phugoid, roll subsidence, dutch roll, spiral} -> eigenvalue (of a
    pair, the one with positive imaginary part). Named by size: of the longitudinal pairs
    the faster is the short period; of the lateral real roots the faster is the roll."""
    lon = np.linalg.eigvals(a_lon[:4, :4])
    lat = np.linalg.eigvals(a_lat[:4, :4])
    out = {}
    pairs = sorted((z for z in lon if z.imag > 0), key=abs, reverse=True)
    real = sorted((z for z in lon if z.imag == 0), key=abs, reverse=True)
    names = ("short period", "phugoid")
    for name, z in zip(names, pairs + real):       # (real roots when a mode splits)
        out[name] = complex(z)
    real = sorted((z for z in lat if z.imag == 0), key=abs, reverse=True)
    pair = [z for z in lat if z.imag > 0]
    if real:
        out["roll subsidence"] = complex(real[0])
    if pair:
        out["dutch roll"] = complex(pair[0])
    if len(real) > 1:
        out["spiral"] = complex(real[-1])
    return out


def transfer_coefficients(m: dict, V: float) -> dict:
    """The book's transfer-function coefficients (section 5.4) read from a model in its
    layout: a_phi1 = -A_lat[p, p], a_phi2 = B_lat[p, aileron], a_theta1 = -A_lon[q, q],
    a_theta2 = -V A_lon[q, w], a_theta3 = B_lon[q, elevator], a_V2 = B_lon[u, throttle]."""
    return {"a_phi1": -m["A_lat"][1, 1], "a_phi2": m["B_lat"][1, 0], "a_theta1": -m["A_lon"][2, 2],
            "a_theta2": -V * m["A_lon"][2, 1], "a_theta3": m["B_lon"][2, 0], "a_V2": m["B_lon"][0, 1]}


def book_drag_coefficient(p: AircraftParams, e: float, CD_p: float, alpha: float, elevator: float) -> float:
    """The drag the book's published trim was made with (book_values.yaml, drag_model):
    C_D = C_D_p + (C_L_0 + C_L_alpha alpha)^2 / (pi e AR) + C_D_delta_e delta_e."""
    aspect = p.b * p.b / p.S
    return CD_p + (p.CL0 + p.CLalpha * alpha) ** 2 / (math.pi * e * aspect) + p.CD_de * elevator


def book_model_trim(p: AircraftParams, pr: Propulsion, V: float, e: float, CD_p: float = 0.0) -> dict:
    """Level trim (alpha, elevator, throttle, thrust) at V of the longitudinal forces and
    moment with :func:`book_drag_coefficient`'s drag and the linear lift and pitch moment
    (q = 0, theta = alpha): this project's propeller and solver on the book's drag."""
    from scipy.optimize import fsolve

    qs = 0.5 * p.rho * V * V * p.S

    def residual(z):
        alpha, de, throttle = z
        cl = p.CL0 + p.CLalpha * alpha + p.CL_de * de
        cd = book_drag_coefficient(p, e, CD_p, alpha, de)
        thrust = float(thrust_of_throttle(pr, p.rho, V, throttle))
        x = thrust + qs * (cl * math.sin(alpha) - cd * math.cos(alpha)) - p.m * p.g * math.sin(alpha)
        z_ = p.m * p.g * math.cos(alpha) - qs * (cl * math.cos(alpha) + cd * math.sin(alpha))
        return [x / (p.m * p.g), z_ / (p.m * p.g), p.Cm0 + p.Cmalpha * alpha + p.Cm_de * de]

    (alpha, de, throttle), info, ok, msg = fsolve(residual, [0.05, -0.1, 0.5], xtol=1e-13, full_output=True)
    return {"alpha_rad": float(alpha), "elevator_rad": float(de), "throttle": float(throttle),
            "thrust_N": float(thrust_of_throttle(pr, p.rho, V, throttle)),
            "residual": float(np.max(np.abs(residual([alpha, de, throttle]))))}
