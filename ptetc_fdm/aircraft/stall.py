"""The optional ``stall:`` section: lift and drag through stall (Beard and McLain's blended model).

Beard and McLain, Small Unmanned Aircraft: Theory and Practice (Princeton University
Press, 2012), section 4.2, eq. (4.9)-(4.11):

    CL(alpha) = (1 - sigma) (CL0 + CLalpha alpha) + sigma 2 sign(alpha) sin^2(alpha) cos(alpha)
    sigma(alpha) = (1 + e^(-M (alpha - alpha0)) + e^(M (alpha + alpha0)))
                   / ((1 + e^(-M (alpha - alpha0))) (1 + e^(M (alpha + alpha0))))
    CD(alpha) = CD_p + (CL0 + CLalpha alpha)^2 / (pi e AR),   AR = b^2 / S

Only JSBSim flies these (as tables over alpha, :mod:`ptetc_fdm.aircraft.jsbsim_xml`); the
analytic plant and the controller keep eq. (1)'s linear CL0 + CLalpha alpha and
CD0 + CD_alpha alpha (docs/aerosonde.md). The section::

    stall:
      M: {value: 50.0, unit: "1", source: ...}       # transition rate of sigma
      alpha0: {value: 0.47, unit: rad, source: ...}  # stall angle
      CD_p: {value: 0.043, unit: "1", source: ...}   # parasitic drag
      e: {value: 0.9, unit: "1", source: ...}        # Oswald efficiency
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.actuators import checked_section
from ptetc_fdm.errors import ConfigError, raise_all

SECTION = "stall"
_KEYS = {"M": "1", "alpha0": "rad", "CD_p": "1", "e": "1"}


class Stall(NamedTuple):
    """The blended model's constants (SI)."""

    M: float
    alpha0: float
    CD_p: float
    e: float


def stall_from_table(path: Path | str, raw: dict) -> Stall | None:
    """The ``stall`` section checked (M > 0, 0 < alpha0 < pi/2, CD_p >= 0, 0 < e <= 1); None
    without one. Raises ConfigError naming the field; ConfigErrors for several."""
    checked = checked_section(path, raw, SECTION, _KEYS)
    if checked is None:
        return None
    got, problems = checked
    ranges = {"M": (0.0, math.inf, "> 0"), "alpha0": (0.0, 0.5 * math.pi, "in (0, pi/2)"),
              "e": (0.0, 1.0 + 1e-12, "in (0, 1]")}
    for key, (lo, hi, text) in ranges.items():
        v = got.get(key)
        if v is not None and not lo < v < hi:
            problems.append(ConfigError(path, f"{SECTION}.{key}.value", f"must be {text}, got {v:g}"))
    if got.get("CD_p") is not None and got["CD_p"] < 0.0:
        problems.append(ConfigError(path, f"{SECTION}.CD_p.value", f"must be >= 0, got {got['CD_p']:g}"))
    raise_all(problems)
    return Stall(**got)


def _sigma(a: float, st: Stall) -> float:
    e1 = math.exp(-st.M * (a - st.alpha0))
    e2 = math.exp(st.M * (a + st.alpha0))
    return (1.0 + e1 + e2) / ((1.0 + e1) * (1.0 + e2))


def _lift(a: float, CL0: float, CLalpha: float, st: Stall) -> float:
    s = _sigma(a, st)
    return (1.0 - s) * (CL0 + CLalpha * a) + s * math.copysign(2.0, a) * math.sin(a) ** 2 * math.cos(a)


# Element by element with math (the C library), not numpy's vectorised exp, sin and cos:
# those differ in the last bit between CPUs (AVX-512 or not), and the committed tables
# must be the same bytes wherever they are generated.
def blending(alpha, st: Stall):
    """sigma(alpha) of eq. (4.10): 0 in the linear range, 1 beyond stall (+-alpha0)."""
    return np.vectorize(lambda a: _sigma(a, st), otypes=[float])(np.asarray(alpha, dtype=float))


def blended_lift(alpha, CL0: float, CLalpha: float, st: Stall):
    """CL(alpha) of eq. (4.9): the linear lift blended into a flat plate's."""
    return np.vectorize(lambda a: _lift(a, CL0, CLalpha, st), otypes=[float])(
        np.asarray(alpha, dtype=float))


def polar_drag(alpha, CL0: float, CLalpha: float, S: float, b: float, st: Stall):
    """CD(alpha) of eq. (4.11): parasitic plus induced drag of the linear lift."""
    a = np.asarray(alpha, dtype=float)
    return st.CD_p + (CL0 + CLalpha * a) ** 2 / (math.pi * st.e * b * b / S)
