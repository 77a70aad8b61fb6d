"""The level-flight envelope of an aircraft with a motor and propeller (``propulsion:``).

A speed is inside the envelope when eq. (1) has a straight level trim there
(:func:`ptetc_fdm.aircraft.trim.trim_level`: |alpha| <= alpha_max, thrust >= 0) and the
propeller gives the trim thrust within full throttle
(:func:`ptetc_fdm.aircraft.propulsion.thrust_of_throttle` at throttle 1). The lower
edge is the lift's (alpha_max), the upper the propeller's. An aircraft without a
propulsion section (Table 1's: thrust an ideal force, lift linear in alpha) has no
envelope here: its trims are reported by the card, never enforced.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ptetc_fdm.aircraft import trim as T
from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.aircraft.propulsion import Propulsion, thrust_of_throttle, throttle_for_thrust


class PoweredTrim(NamedTuple):
    """A straight level trim with the throttle that gives its thrust."""

    trim: T.Trim
    throttle: float             # 0..1
    full_thrust_N: float        # the propeller's thrust at full throttle at this speed


def full_throttle_thrust(p: AircraftParams, pr: Propulsion, V: float) -> float:
    """Thrust (N) at throttle 1 and airspeed V (m/s), table density."""
    return float(thrust_of_throttle(pr, p.rho, V, 1.0))


def powered_trim(p: AircraftParams, pr: Propulsion, V: float,
                 alpha_max: float = T.ALPHA_MAX_RAD) -> PoweredTrim:
    """Straight level trim at V with its throttle; :class:`~ptetc_fdm.aircraft.trim.NoTrim`
    when there is none or its thrust needs more than full throttle."""
    t = T.trim_level(p, V, alpha_max)
    full = full_throttle_thrust(p, pr, V)
    if t.thrust_N > full:
        raise T.NoTrim(f"needs {t.thrust_N:.3g} N of thrust, full throttle gives {full:.3g} N at {V:.4g} m/s")
    return PoweredTrim(t, float(throttle_for_thrust(pr, p.rho, V, t.thrust_N)), full)


def _trims(p, pr, V, alpha_max) -> bool:
    try:
        powered_trim(p, pr, V, alpha_max)
        return True
    except T.NoTrim:
        return False


def speed_range(p: AircraftParams, pr: Propulsion, alpha_max: float = T.ALPHA_MAX_RAD,
                hi: float = 200.0, tol: float = 0.01) -> tuple[float, float]:
    """(lowest, highest) level-flight speed (m/s, to ``tol``): the lift's edge, then the
    propeller's, found by bisection from the lowest speed upward; (nan, nan) when no
    speed below ``hi`` trims."""
    lo = T.lowest_level_speed(p, alpha_max, hi=hi)
    if not math.isfinite(lo) or not _trims(p, pr, lo, alpha_max):
        return math.nan, math.nan
    top = hi
    if _trims(p, pr, top, alpha_max):
        return lo, top
    a, b = lo, top
    while b - a > tol:
        mid = 0.5 * (a + b)
        a, b = (mid, b) if _trims(p, pr, mid, alpha_max) else (a, mid)
    return lo, a
