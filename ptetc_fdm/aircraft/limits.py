"""The limits a run's commands are checked against (never applied by them).

An aircraft with an ``actuators`` section is held to its own position ranges; an
ideal aircraft X (applied = commanded) to those of its actuated twin ``X_actuated``
(:data:`TWIN_SUFFIX`: the same airframe with servos and a thrust range, e.g.
ptetc_uav -> ptetc_uav_actuated, aerosonde -> aerosonde_actuated, docs/actuators.md)
when that aircraft exists; otherwise no plausible limits are known and the commands
are not checked (the summary says so). The summary states the peak commands against
these limits (``command_limits``, docs/analysis.md).
"""

from __future__ import annotations

import math

from ptetc_fdm.aircraft.actuators import CHANNELS
from ptetc_fdm.aircraft.params import coefficient_file, load_actuators
from ptetc_fdm.errors import ConfigError

#: X's actuated twin, whose actuators are X's plausible limits, is X + TWIN_SUFFIX.
TWIN_SUFFIX = "_actuated"
#: What the summary says of an ideal aircraft without an actuated twin.
NO_LIMITS = "no plausible limits known"
#: The display unit of each channel's limits and commands (thrust N, surfaces deg).
UNITS = {"thrust": "N", "aileron": "deg", "elevator": "deg", "rudder": "deg"}


def plausible_twin(aircraft: str) -> str | None:
    """The actuated twin of ``aircraft`` (``aircraft + TWIN_SUFFIX``, found on the aircraft path
    and having an actuators section), or None."""
    twin = aircraft + TWIN_SUFFIX
    try:
        path = coefficient_file(twin)
    except ConfigError:
        return None
    return twin if load_actuators(path) is not None else None


def plausible_limits(aircraft: str, actuators=None) -> dict | None:
    """``{"source": text, channel: [lo, hi]}`` (thrust in N, surfaces in deg): ``actuators``
    (the run's, aircraft.actuators.Actuators) if given, else those of the aircraft's actuated
    twin (:func:`plausible_twin`); None when it has none (:data:`NO_LIMITS`)."""
    if actuators is not None:
        source = f"the actuators of {aircraft}"
    else:
        twin = plausible_twin(aircraft)
        if twin is None:
            return None
        actuators = load_actuators(coefficient_file(twin))
        source = f"the actuators of {twin}, as {aircraft} has none"
    out = {"source": source}
    for j, ch in enumerate(CHANNELS):
        scale = 1.0 if ch == "thrust" else 180.0 / math.pi
        out[ch] = [float(actuators.lo[j]) * scale, float(actuators.hi[j]) * scale]
    return out
