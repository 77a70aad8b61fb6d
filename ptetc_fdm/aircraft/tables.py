"""The optional ``tables:`` section of a coefficient file: the breakpoints of JSBSim's tables.

An aircraft with a ``stall`` or ``propulsion`` section flies, on JSBSim, tables over
angle of attack (the blended lift and the drag polar, :mod:`ptetc_fdm.aircraft.stall`)
and over the propeller's advance ratio (:mod:`ptetc_fdm.aircraft.propulsion`). The file
gives the breakpoints; the values are the book's formulas at them (JSBSim interpolates
linearly in between and holds the end values beyond)::

    tables:
      alpha_rad: {value: [-1.5708, ..., 1.5708], unit: rad, source: ...}
      J: {value: [0.0, 0.05, ..., 1.2], unit: "1", source: ...}

Each list: strictly increasing finite numbers, MIN_BREAKPOINTS to MAX_BREAKPOINTS long.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.yamlfile import bad_numbers

SECTION = "tables"
#: key -> unit written in the file
_KEYS = {"alpha_rad": "rad", "J": "1"}
MIN_BREAKPOINTS = 3
MAX_BREAKPOINTS = 400


class Breakpoints(NamedTuple):
    """The breakpoints of the tables (tuples of floats, strictly increasing)."""

    alpha_rad: tuple
    J: tuple


def _breakpoints(path, field, entry, unit, problems):
    if not isinstance(entry, dict) or "value" not in entry:
        problems.append(ConfigError(path, field, "missing (expected {value: [...], unit, source})"))
        return None
    for key in sorted(set(entry) - {"value", "unit", "source"}, key=str):
        problems.append(ConfigError(path, f"{field}.{key}", "unknown key (value, unit, source)"))
    if entry.get("unit") != unit:
        problems.append(ConfigError(path, f"{field}.unit", f"must be {unit!r}, got {entry.get('unit')!r}"))
    values = entry["value"]
    if not isinstance(values, list) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        problems.append(ConfigError(path, f"{field}.value", "must be a list of numbers"))
        return None
    bad = bad_numbers(values)
    if bad:
        k = bad[0][0][0] if bad[0][0] else 0
        problems.append(ConfigError(path, f"{field}.value[{k}]", bad[0][1]))
        return None
    if not MIN_BREAKPOINTS <= len(values) <= MAX_BREAKPOINTS:
        problems.append(ConfigError(path, f"{field}.value", f"needs {MIN_BREAKPOINTS} to {MAX_BREAKPOINTS} "
                                                            f"breakpoints, got {len(values)}"))
        return None
    for k in range(1, len(values)):
        if not values[k] > values[k - 1]:
            problems.append(ConfigError(path, f"{field}.value[{k}]",
                                        f"breakpoints must increase strictly: {values[k]:g} after {values[k - 1]:g}"))
            return None
    return tuple(float(v) for v in values)


def breakpoints_from_table(path: Path | str, raw: dict, needed: bool) -> Breakpoints | None:
    """The ``tables`` section checked; None when absent and not ``needed`` (an aircraft
    without stall and propulsion sections has no tables).

    Raises ConfigError naming the field (``tables.J.value[3]``); ConfigErrors for several.
    """
    section = raw.get(SECTION)
    if section is None:
        if needed:
            raise ConfigError(path, SECTION, "missing: the stall and propulsion sections need the "
                                             "breakpoints alpha_rad and J")
        return None
    if not isinstance(section, dict):
        raise ConfigError(path, SECTION, "must be a mapping with alpha_rad and J")
    problems = []
    for key in sorted(set(section) - set(_KEYS), key=str):
        problems.append(ConfigError(path, f"{SECTION}.{key}", f"unknown table; one of {sorted(_KEYS)}"))
    got = {k: _breakpoints(path, f"{SECTION}.{k}", section.get(k), unit, problems) for k, unit in _KEYS.items()}
    if got["alpha_rad"] is not None and not (got["alpha_rad"][0] <= -0.5 * math.pi + 1e-3
                                             and got["alpha_rad"][-1] >= 0.5 * math.pi - 1e-3):
        problems.append(ConfigError(path, f"{SECTION}.alpha_rad.value",
                                    "must span -pi/2 .. pi/2 (the blended model through stall)"))
    if got["J"] is not None and got["J"][0] != 0.0:
        problems.append(ConfigError(path, f"{SECTION}.J.value[0]", f"must be 0 (the static propeller), "
                                                                   f"got {got['J'][0]:g}"))
    raise_all(problems)
    return Breakpoints(**got)
