"""A scenario's commanded speeds against its aircraft's level-flight envelope.

Only an aircraft with a motor and propeller (a ``propulsion:`` section) has an envelope
(:mod:`ptetc_fdm.aircraft.envelope`); Table 1's aircraft has none to enforce (its linear
lift trims nowhere below 27.7 m/s, and the paper commands 20 m/s). The speed reference
is sampled over the run; its lowest and highest values must trim (the envelope is one
interval, so every speed between them does).
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.envelope import powered_trim, speed_range
from ptetc_fdm.aircraft.trim import NoTrim
from ptetc_fdm.errors import ConfigError


def commanded_extremes(scenario, grid: np.ndarray) -> list[tuple[float, float]]:
    """(t_s, V_mps) of the lowest and the highest commanded speed on ``grid`` (s)."""
    from ptetc_fdm.scenario.references import SpeedReference, signal

    v, _ = SpeedReference.from_signal(signal(scenario.reference.speed_mps, "speed_mps")).sample(grid)
    return [(float(grid[k]), float(v[k])) for k in sorted({int(np.argmin(v)), int(np.argmax(v))})]


def check_envelope(scenario, params, propulsion, grid: np.ndarray) -> None:
    """ConfigError (field reference.speed_mps) when a commanded speed has no level trim on
    the scenario's aircraft within full throttle; nothing without a propulsion section."""
    if propulsion is None or scenario.controller is None:
        return
    for t, V in commanded_extremes(scenario, grid):
        try:
            powered_trim(params, propulsion, V)
        except NoTrim as exc:
            lo, hi = speed_range(params, propulsion)
            raise ConfigError(scenario.source, "reference.speed_mps",
                              f"commands {V:.4g} m/s at t = {t:.4g} s, outside the level-flight envelope of "
                              f"{scenario.aircraft} ({lo:.4g} .. {hi:.4g} m/s): no trim there ({exc})") from None
