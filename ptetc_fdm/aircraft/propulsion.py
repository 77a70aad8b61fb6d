"""The optional ``propulsion:`` section: an electric motor turning a fixed-pitch propeller.

The model is the propeller and motor model of the supplement to Beard and McLain, Small
Unmanned Aircraft: Theory and Practice (Princeton University Press), as published in the
book's mavsim_python (``parameters/aerosonde_parameters.py``, "Propeller thrust / torque
parameters (see addendum by McLain)"). With the advance ratio J = 2 pi Va / (Omega D):

    C_T(J) = C_T2 J^2 + C_T1 J + C_T0,   C_Q(J) = C_Q2 J^2 + C_Q1 J + C_Q0
    T = rho D^4 C_T(J) Omega^2 / (4 pi^2),   Q_p = rho D^5 C_Q(J) Omega^2 / (4 pi^2)
    motor: Q_m = K_Q ((V_in - K_V Omega) / R - i0),   V_in = V_max throttle,   K_Q = K_V

and the propeller speed is the steady state Q_m = Q_p (a quadratic in Omega). JSBSim's
``brushless_dc_motor`` is this motor (current (V - RPM/Kv)/R, torque (I - i0)/Kv) and its
``propeller`` takes C_T and C_P = 2 pi C_Q as tables over J; it integrates the propeller
speed (inertia ``Ixx``) where the book takes the steady state.

The law commands a thrust T (N); :func:`throttle_for_thrust` maps it to the throttle that
gives T at the current airspeed (the inverse of the model), clipped to 0..1. Both plants
take that throttle: the analytic plant applies :func:`thrust_of_throttle` of it (the
command itself inside the throttle range), JSBSim its own engine's thrust.

The section (each entry ``{value, unit, source}``)::

    propulsion:
      D_prop: m;  KV: rpm/V;  R_motor: ohm;  i0: A;  V_max: V
      C_T0, C_T1, C_T2, C_Q0, C_Q1, C_Q2: "1"
      Ixx: kg*m^2 (the propeller's, JSBSim only);  blades: "1" (JSBSim only)
      check_speed: m/s (level flight at this speed must be within full throttle)
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.actuators import checked_section
from ptetc_fdm.errors import ConfigError, raise_all

SECTION = "propulsion"
_KEYS = {"D_prop": "m", "KV": "rpm/V", "R_motor": "ohm", "i0": "A", "V_max": "V",
         "C_T0": "1", "C_T1": "1", "C_T2": "1", "C_Q0": "1", "C_Q1": "1", "C_Q2": "1",
         "Ixx": "kg*m^2", "blades": "1", "check_speed": "m/s"}
_POSITIVE = ("D_prop", "KV", "R_motor", "V_max", "C_T0", "C_Q0", "Ixx", "blades", "check_speed")
_TWO_PI = 2.0 * math.pi


class Propulsion(NamedTuple):
    """Motor and propeller in SI (KV in rpm/V, as JSBSim takes it)."""

    D_prop: float
    KV: float
    R_motor: float
    i0: float
    V_max: float
    C_T0: float
    C_T1: float
    C_T2: float
    C_Q0: float
    C_Q1: float
    C_Q2: float
    Ixx: float
    blades: float
    check_speed: float


def back_emf_constant(pr: Propulsion) -> float:
    """K_V = K_Q in V s/rad from KV in rpm/V."""
    return 60.0 / (_TWO_PI * pr.KV)


def thrust_coefficient(pr: Propulsion, J):
    """C_T(J), the quadratic fit of the supplement."""
    return pr.C_T2 * J * J + pr.C_T1 * J + pr.C_T0


def torque_coefficient(pr: Propulsion, J):
    """C_Q(J), the quadratic fit of the supplement (JSBSim's C_P = 2 pi C_Q)."""
    return pr.C_Q2 * J * J + pr.C_Q1 * J + pr.C_Q0


def propeller_speed(pr: Propulsion, rho: float, Va, throttle):
    """Omega (rad/s) where motor and propeller torques balance at airspeed Va and throttle."""
    k = back_emf_constant(pr)
    d = pr.D_prop
    a = rho * d ** 5 * pr.C_Q0 / _TWO_PI ** 2
    b = rho * d ** 4 * pr.C_Q1 * Va / _TWO_PI + k * k / pr.R_motor
    c = rho * d ** 3 * pr.C_Q2 * Va * Va - k * pr.V_max * throttle / pr.R_motor + k * pr.i0
    return (-b + np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))) / (2.0 * a)


def propeller_thrust(pr: Propulsion, rho: float, Va, omega):
    """T (N) = rho D^4 C_T(J) Omega^2 / (4 pi^2), J = 2 pi Va / (Omega D)."""
    d = pr.D_prop
    # C_T(J) Omega^2 expanded in Omega: finite at Omega = 0
    s = _TWO_PI * Va / d
    return rho * d ** 4 / _TWO_PI ** 2 * (pr.C_T0 * omega * omega + pr.C_T1 * s * omega + pr.C_T2 * s * s)


def propeller_torque(pr: Propulsion, rho: float, Va, omega):
    """Q_p (N m) = rho D^5 C_Q(J) Omega^2 / (4 pi^2)."""
    d = pr.D_prop
    s = _TWO_PI * Va / d
    return rho * d ** 5 / _TWO_PI ** 2 * (pr.C_Q0 * omega * omega + pr.C_Q1 * s * omega + pr.C_Q2 * s * s)


def thrust_of_throttle(pr: Propulsion, rho: float, Va, throttle):
    """The book model's steady thrust (N) at airspeed Va (m/s) and throttle (0..1)."""
    return propeller_thrust(pr, rho, Va, propeller_speed(pr, rho, Va, throttle))


def speed_for_thrust(pr: Propulsion, rho: float, Va, thrust):
    """Omega (rad/s) at which the propeller gives ``thrust`` at airspeed Va: the larger root,
    on the branch where thrust grows with Omega; below that branch's least thrust, the speed
    of the least thrust (0 if negative)."""
    d = pr.D_prop
    a = rho * d ** 4 * pr.C_T0 / _TWO_PI ** 2
    b = rho * d ** 3 * pr.C_T1 * Va / _TWO_PI
    c = rho * d ** 2 * pr.C_T2 * Va * Va - thrust
    return np.maximum((-b + np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))) / (2.0 * a), 0.0)


def throttle_for_thrust(pr: Propulsion, rho: float, Va, thrust):
    """The throttle (0..1) whose steady thrust at airspeed Va is ``thrust``: the motor voltage
    V_in = R (Q_p(Omega) / K_Q + i0) + K_V Omega at the propeller speed of that thrust,
    over V_max, clipped to 0..1 (the law's thrust command -> the engine)."""
    k = back_emf_constant(pr)
    omega = speed_for_thrust(pr, rho, Va, thrust)
    v_in = pr.R_motor * (propeller_torque(pr, rho, Va, omega) / k + pr.i0) + k * omega
    return np.clip(v_in / pr.V_max, 0.0, 1.0)


def level_flight_thrust(v: dict, speed: float) -> float:
    """Drag (N) of eq. (1)'s linear model in level flight at ``speed``: lift qbar S (CL0 +
    CLalpha alpha) = m g, drag qbar S (CD0 + CD_alpha alpha) (flight path and pitch 0,
    the elevator's lift left out)."""
    qs = 0.5 * v["rho"] * speed * speed * v["S"]
    alpha = (v["m"] * v["g"] / qs - v["CL0"]) / v["CLalpha"]
    return qs * (v["CD0"] + v.get("CD_alpha", 0.0) * alpha)


def propulsion_from_table(path: Path | str, raw: dict) -> Propulsion | None:
    """The ``propulsion`` section checked; None without one. Raises ConfigError naming the
    field; ConfigErrors for several."""
    checked = checked_section(path, raw, SECTION, _KEYS)
    if checked is None:
        return None
    got, problems = checked
    for key, value in got.items():
        if value is None:
            continue
        if key in _POSITIVE and not value > 0.0:
            problems.append(ConfigError(path, f"{SECTION}.{key}.value", f"must be > 0, got {value:g}"))
        elif key == "i0" and value < 0.0:
            problems.append(ConfigError(path, f"{SECTION}.i0.value", f"must be >= 0, got {value:g}"))
    raise_all(problems)
    return Propulsion(**got)


def propulsion_problems(pr: Propulsion, v: dict) -> list[tuple[str, str]]:
    """(field, reason) when the propulsion cannot hold level flight at its check speed (full
    throttle below the linear model's drag there) or gives no static thrust."""
    out = []
    rho, speed = v["rho"], pr.check_speed
    static = float(thrust_of_throttle(pr, rho, 0.0, 1.0))
    if not static > 0.0:
        out.append(("propulsion", f"full throttle gives no static thrust ({static:.3g} N)"))
        return out
    need = level_flight_thrust(v, speed)
    full = float(thrust_of_throttle(pr, rho, speed, 1.0))
    if not full >= need:
        out.append(("propulsion", f"cannot produce the trim thrust: level flight at check_speed "
                                  f"{speed:g} m/s needs {need:.3g} N, full throttle gives {full:.3g} N"))
    return out
