"""The aircraft's actuators: the optional ``actuators:`` section of a coefficient file.

Four channels, in the order of :data:`CHANNELS`: thrust (N) and the three surfaces
(rad). Each has a position range [lo, hi], and optionally a rate limit, a
first-order lag (time constant) and a transport delay. A coefficient file without
the section describes an ideal aircraft (the command is the applied value), and
:func:`ptetc_fdm.aircraft.params.load_actuators` returns None for it.

The section (every entry ``{value, unit, source}``, like the rest of the table)::

    actuators:
      aileron:                      # and elevator, rudder: all three required
        limit: {value: 25.0, unit: deg}           # |position| <= limit (required)
        rate_limit: {value: 200.0, unit: deg/s}   # optional: no rate limit
        time_constant: {value: 0.03, unit: s}     # optional: no lag
        delay: {value: 0.0, unit: s}              # optional: no delay
      thrust:
        max: {value: 900.0, unit: N}              # required
        reverse: {value: 0.0, unit: N}            # optional: largest reverse thrust (0: none)
        time_constant: {value: 0.1, unit: s}      # optional: the spool lag
        rate_limit: {value: 5000.0, unit: N/s}    # optional
        delay: {value: 0.0, unit: s}              # optional

With a ``propulsion`` section (docs/aerosonde.md) the thrust channel takes ``max`` and
``reverse`` only: they bound the thrust command before it becomes a throttle, and the
engine's own dynamics are its propeller's (JSBSim) rather than a lag or rate limit.

Both plants fly these values through the same discrete model
(:mod:`ptetc_fdm.plants.actuators`; on JSBSim the FCS components that
:mod:`ptetc_fdm.aircraft.jsbsim_xml` writes from them).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.yamlfile import bad_numbers

#: The channels, in the order of the plants' inputs (thrust, then aileron, elevator, rudder).
CHANNELS = ("thrust", "aileron", "elevator", "rudder")
SURFACE_CHANNELS = CHANNELS[1:]
SECTION = "actuators"

# key -> (unit written in the file, factor to SI, required)
_SURFACE_KEYS = {
    "limit": ("deg", math.pi / 180.0, True),
    "rate_limit": ("deg/s", math.pi / 180.0, False),
    "time_constant": ("s", 1.0, False),
    "delay": ("s", 1.0, False),
}
_THRUST_KEYS = {
    "max": ("N", 1.0, True),
    "reverse": ("N", 1.0, False),
    "time_constant": ("s", 1.0, False),
    "rate_limit": ("N/s", 1.0, False),
    "delay": ("s", 1.0, False),
}
#: A surface deflection beyond this is no control surface.
MAX_SURFACE_LIMIT_DEG = 90.0


class Actuators(NamedTuple):
    """The actuators in SI, one value per channel (:data:`CHANNELS` order).

    ``lo``, ``hi``: position range (N, rad); ``rate``: rate limit (N/s, rad/s; 0: none);
    ``tau_s``: first-order lag time constant (0: none); ``delay_s``: transport delay (0: none).
    """

    lo: tuple
    hi: tuple
    rate: tuple
    tau_s: tuple
    delay_s: tuple

    def channel(self, name: str) -> dict:
        """One channel's values as a dict (lo, hi, rate, tau_s, delay_s)."""
        j = CHANNELS.index(name)
        return {f: getattr(self, f)[j] for f in self._fields}


def checked_entry(path, field, entry, unit, problems):
    """The float of a ``{value, unit, source}`` entry with that unit; None (and the problem
    appended to ``problems``) when it is not one (also the stall and propulsion sections')."""
    if not isinstance(entry, dict) or "value" not in entry:
        problems.append(ConfigError(path, field, "expected {value, unit, source}"))
        return None
    value = entry["value"]
    bad = bad_numbers(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or bad:
        problems.append(ConfigError(path, f"{field}.value",
                                    bad[0][1] if bad else f"must be a number, got {value!r}"))
        return None
    if entry.get("unit") != unit:
        problems.append(ConfigError(path, f"{field}.unit", f"must be {unit!r}, got {entry.get('unit')!r}"))
        return None
    for key in sorted(set(entry) - {"value", "unit", "source"}, key=str):
        problems.append(ConfigError(path, f"{field}.{key}", "unknown key (value, unit, source)"))
    return float(value)


def checked_section(path, raw: dict, name: str, units: dict) -> tuple[dict, list] | None:
    """Section ``name`` of a coefficient table as ``{key: float or None}`` (the ``{value, unit,
    source}`` entries of ``units``, key -> unit) and its problems (unknown, missing or malformed
    entries); None without the section (the stall and propulsion sections')."""
    section = raw.get(name)
    if section is None:
        return None
    if not isinstance(section, dict):
        raise ConfigError(path, name, f"must be a mapping of {sorted(units)}")
    problems = [ConfigError(path, f"{name}.{key}", f"unknown key; one of {sorted(units)}")
                for key in sorted(set(section) - set(units) - {"source"}, key=str)]
    got = {}
    for key, unit in units.items():
        if key not in section:
            problems.append(ConfigError(path, f"{name}.{key}", "missing"))
        else:
            got[key] = checked_entry(path, f"{name}.{key}", section[key], unit, problems)
    return got, problems


def _channel(path, name, block, keys, problems) -> dict:
    field = f"{SECTION}.{name}"
    if not isinstance(block, dict):
        problems.append(ConfigError(path, field, "missing or not a mapping"))
        return {}
    for key in sorted(set(block) - set(keys), key=str):
        problems.append(ConfigError(path, f"{field}.{key}", f"unknown key; one of {sorted(keys)}"))
    out = {}
    for key, (unit, si, required) in keys.items():
        if key not in block:
            if required:
                problems.append(ConfigError(path, f"{field}.{key}", "missing"))
            continue
        value = checked_entry(path, f"{field}.{key}", block[key], unit, problems)
        if value is None:
            continue
        if value < 0.0 or (value == 0.0 and key in ("limit", "max", "rate_limit")):
            problems.append(ConfigError(path, f"{field}.{key}.value",
                                        f"must be {'> 0' if key in ('limit', 'max', 'rate_limit') else '>= 0'}, "
                                        f"got {value:g}"))
            continue
        if key == "limit" and value > MAX_SURFACE_LIMIT_DEG:
            problems.append(ConfigError(path, f"{field}.limit.value",
                                        f"must be <= {MAX_SURFACE_LIMIT_DEG:g} deg, got {value:g}"))
            continue
        out[key] = value * si
    return out


def actuators_from_table(path: Path | str, raw: dict) -> Actuators | None:
    """The ``actuators`` section of a read coefficient table, checked; None without one.

    Raises
    ------
    ConfigError
        Naming the field (``actuators.elevator.rate_limit.value``); ConfigErrors for several.
    """
    section = raw.get(SECTION)
    if section is None:
        return None
    if not isinstance(section, dict):
        raise ConfigError(path, SECTION, "must be a mapping of the channels thrust, aileron, elevator, rudder")
    problems = []
    for key in sorted(set(section) - set(CHANNELS) - {"source"}, key=str):
        problems.append(ConfigError(path, f"{SECTION}.{key}", f"unknown channel; one of {list(CHANNELS)}"))
    got = {name: _channel(path, name, section.get(name), _THRUST_KEYS if name == "thrust" else _SURFACE_KEYS,
                          problems) for name in CHANNELS}
    if raw.get("propulsion") is not None:
        for key in sorted(set(got["thrust"]) - {"max", "reverse"}):
            problems.append(ConfigError(path, f"{SECTION}.thrust.{key}", "not with a propulsion section: "
                                        "the engine's dynamics are its propeller's (only max and reverse)"))
    raise_all(problems)
    th = got["thrust"]
    lo = (0.0 - th.get("reverse", 0.0),) + tuple(-got[s]["limit"] for s in SURFACE_CHANNELS)
    hi = (th["max"],) + tuple(got[s]["limit"] for s in SURFACE_CHANNELS)
    return Actuators(lo=lo, hi=hi,
                     rate=tuple(got[c].get("rate_limit", 0.0) for c in CHANNELS),
                     tau_s=tuple(got[c].get("time_constant", 0.0) for c in CHANNELS),
                     delay_s=tuple(got[c].get("delay", 0.0) for c in CHANNELS))

