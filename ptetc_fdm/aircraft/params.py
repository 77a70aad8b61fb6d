"""The aircraft coefficient table: one YAML file, read into typed parameters.

The file ``aircraft/<name>/coefficients.yaml`` is the single source of the
aircraft. The analytic plant and the controller's nominal model read it here;
:mod:`ptetc_fdm.aircraft.jsbsim_xml` writes the JSBSim model from the same values.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import yaml

from ptetc_fdm.errors import ConfigError

#: The project's own aircraft folder (JSBSim root: ``<root>/aircraft/<name>``).
PROJECT_ROOT = Path(__file__).resolve().parents[2]
AIRCRAFT_DIR = PROJECT_ROOT / "aircraft"
DEFAULT_AIRCRAFT = "ptetc_uav"

RATE_CONVENTIONS = ("per_rad_s", "nondimensional")

_SECTIONS = {
    "environment": ("rho", "g"),
    "mass": ("m", "Jx", "Jy", "Jz", "Jxz"),
    "geometry": ("S", "b", "cbar"),
    "aero": (
        "CL0", "CLalpha", "CD0", "CYbeta",
        "Cl0", "Clbeta", "Clp", "Clr", "Cl_da", "Cl_dr",
        "Cm0", "Cmalpha", "Cmq", "Cm_de",
        "Cn0", "Cnbeta", "Cnp", "Cnr", "Cn_da", "Cn_dr",
    ),
}
_UNITS = {
    "rho": "kg/m^3", "g": "m/s^2", "m": "kg",
    "Jx": "kg*m^2", "Jy": "kg*m^2", "Jz": "kg*m^2", "Jxz": "kg*m^2",
    "S": "m^2", "b": "m", "cbar": "m",
    "CL0": "1", "CD0": "1", "Cl0": "1", "Cm0": "1", "Cn0": "1",
    "Clp": "s/rad", "Clr": "s/rad", "Cmq": "s/rad", "Cnp": "s/rad", "Cnr": "s/rad",
}
_RATE_KEYS = ("Clp", "Clr", "Cmq", "Cnp", "Cnr")


class AircraftParams(NamedTuple):
    """Table 1 in SI units (a NamedTuple of floats, so compiled kernels accept it).

    ``nondim_rates`` is 1.0 when the rate derivatives multiply p b/2V, q cbar/2V,
    r b/2V, and 0.0 when they multiply the rates in rad/s (Table 1's units).
    """

    rho: float
    g: float
    m: float
    Jx: float
    Jy: float
    Jz: float
    Jxz: float
    S: float
    b: float
    cbar: float
    CL0: float
    CLalpha: float
    CD0: float
    CYbeta: float
    Cl0: float
    Clbeta: float
    Clp: float
    Clr: float
    Cl_da: float
    Cl_dr: float
    Cm0: float
    Cmalpha: float
    Cmq: float
    Cm_de: float
    Cn0: float
    Cnbeta: float
    Cnp: float
    Cnr: float
    Cn_da: float
    Cn_dr: float
    nondim_rates: float


def coefficient_file(name: str = DEFAULT_AIRCRAFT, aircraft_dir: Path = AIRCRAFT_DIR) -> Path:
    """Path of an aircraft's coefficient table."""
    return Path(aircraft_dir) / name / "coefficients.yaml"


def load_table(path: Path) -> dict:
    """Read and check a coefficient file; raises ConfigError naming the field."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, "", "aircraft coefficient file not found")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(path, "", f"YAML syntax error: {_one_line(exc)}") from None
    if not isinstance(raw, dict):
        raise ConfigError(path, "", "expected a mapping at the top level")
    conv = raw.get("rate_convention", "per_rad_s")
    if conv not in RATE_CONVENTIONS:
        raise ConfigError(path, "rate_convention", f"must be one of {RATE_CONVENTIONS}, got {conv!r}")
    for section, keys in _SECTIONS.items():
        block = raw.get(section)
        if not isinstance(block, dict):
            raise ConfigError(path, section, "missing or not a mapping")
        unknown = set(block) - set(keys)
        if unknown:
            raise ConfigError(path, f"{section}.{sorted(unknown)[0]}", "unknown coefficient")
        for key in keys:
            field = f"{section}.{key}"
            entry = block.get(key)
            if not isinstance(entry, dict) or "value" not in entry:
                raise ConfigError(path, field, "missing (expected {value, unit, source})")
            value = entry["value"]
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError(path, f"{field}.value", f"must be a number, got {value!r}")
            unit = entry.get("unit")
            expected = _expected_unit(key, conv)
            if unit != expected:
                raise ConfigError(path, f"{field}.unit", f"must be {expected!r}, got {unit!r}")
    return raw


def _expected_unit(key: str, conv: str) -> str:
    if key in _RATE_KEYS and conv == "nondimensional":
        return "1"
    return _UNITS.get(key, "1/rad")


def load_params(path: Path | None = None, rate_convention: str | None = None) -> AircraftParams:
    """Load a coefficient file into AircraftParams (SI).

    ``rate_convention`` overrides the file's own choice when given.
    """
    path = coefficient_file() if path is None else Path(path)
    raw = load_table(path)
    values = {k: float(raw[s][k]["value"]) for s, keys in _SECTIONS.items() for k in keys}
    conv = rate_convention or raw.get("rate_convention", "per_rad_s")
    if conv not in RATE_CONVENTIONS:
        raise ConfigError(path, "rate_convention", f"must be one of {RATE_CONVENTIONS}, got {conv!r}")
    return AircraftParams(**values, nondim_rates=1.0 if conv == "nondimensional" else 0.0)


def _one_line(exc: Exception) -> str:
    return " ".join(str(exc).split())
