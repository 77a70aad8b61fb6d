"""The aircraft coefficient table: one YAML file, read into typed parameters.

The file ``<name>/coefficients.yaml`` in an aircraft folder is the single source of
the aircraft. The analytic plant and the controller's nominal model read it here;
:mod:`ptetc_fdm.aircraft.jsbsim_xml` writes the JSBSim model from the same values.

An aircraft is found by its name only (a folder name, never a path), in the folders
of :func:`aircraft_dirs`: those the user names (``--aircraft-dir``, then
``$PTETC_AIRCRAFT_PATH``), the project's ``aircraft/``, the installed package data.
"""

from __future__ import annotations

import contextlib
import os
import re
from pathlib import Path
from typing import Iterator, NamedTuple, Sequence

import numpy as np

from ptetc_fdm.aircraft.actuators import Actuators, actuators_from_table
from ptetc_fdm.data import PROJECT_ROOT, shipped_dirs
from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.yamlfile import bad_numbers, read_mapping

#: The source tree's aircraft folder (where jsbsim_xml writes the committed model).
AIRCRAFT_DIR = PROJECT_ROOT / "aircraft"
DEFAULT_AIRCRAFT = "ptetc_uav"
#: Environment variable: more aircraft folders, os.pathsep-separated, searched first.
AIRCRAFT_PATH_ENV = "PTETC_AIRCRAFT_PATH"
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")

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
#: The keys of the file's top level (the actuators section: aircraft.actuators) and of an entry.
_TOP_KEYS = ("name", "source", "description", "rate_convention", *_SECTIONS, "actuators")
_ENTRY_KEYS = ("value", "unit", "source")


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


def aircraft_dirs() -> list[Path]:
    """The folders searched for aircraft, in order.

    Each entry of ``$PTETC_AIRCRAFT_PATH`` (``--aircraft-dir`` puts its folders in
    front, :func:`searching`), then :func:`ptetc_fdm.data.shipped_dirs` ('aircraft').
    Raises ConfigError when an entry of the variable is not a directory.
    """
    named = [Path(d).absolute() for d in os.environ.get(AIRCRAFT_PATH_ENV, "").split(os.pathsep) if d]
    for d in named:
        if not d.is_dir():
            raise ConfigError(AIRCRAFT_PATH_ENV, "", f"entry {d} is not a directory")
    return named + shipped_dirs("aircraft")


@contextlib.contextmanager
def searching(dirs: Sequence[str | Path]) -> Iterator[None]:
    """Search ``dirs`` first for aircraft while the block runs (``--aircraft-dir``).

    They go in front of ``$PTETC_AIRCRAFT_PATH`` for the block, so that processes
    started in it (compare's workers) search them too. Raises ConfigError naming
    ``--aircraft-dir`` for a folder that is not a directory.
    """
    for d in dirs:
        if not Path(d).is_dir():
            raise ConfigError("--aircraft-dir", "", f"{d} is not a directory")
    before = os.environ.get(AIRCRAFT_PATH_ENV)
    if dirs:
        os.environ[AIRCRAFT_PATH_ENV] = os.pathsep.join(
            [str(Path(d).absolute()) for d in dirs] + ([before] if before else []))
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(AIRCRAFT_PATH_ENV, None)
        else:
            os.environ[AIRCRAFT_PATH_ENV] = before


def find_aircraft(name: str) -> Path:
    """The folder ``<dir>/<name>`` holding the aircraft's coefficients.yaml.

    ``name`` is a folder name (letters, digits, '_', '-', '.', not starting with
    '.'), looked for in :func:`aircraft_dirs`. Raises ConfigError (field
    'aircraft') for anything else, or when no folder holds it.
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise ConfigError(name, "aircraft", "must be an aircraft name (a folder name: letters, digits, "
                                            "'_', '-', '.'), not a path")
    dirs = aircraft_dirs()
    for d in dirs:
        if (d / name / "coefficients.yaml").is_file():
            return d / name
    raise ConfigError(name, "aircraft", f"not found: no {name}/coefficients.yaml in "
                      f"{', '.join(str(d) for d in dirs)} (more folders: --aircraft-dir or "
                      f"{AIRCRAFT_PATH_ENV})")


def coefficient_file(name: str = DEFAULT_AIRCRAFT) -> Path:
    """Path of an aircraft's coefficient table (:func:`find_aircraft`)."""
    return find_aircraft(name) / "coefficients.yaml"


def load_table(path: Path) -> dict:
    """Read and check a coefficient file: structure, units, every value a finite number
    (:func:`ptetc_fdm.yamlfile.bad_numbers`) and physically possible (:func:`physical_problems`),
    and the optional actuators section (:mod:`ptetc_fdm.aircraft.actuators`).

    Raises
    ------
    ConfigError
        Naming the field; ConfigErrors when there are several problems.
    """
    path = Path(path)
    raw = read_mapping(path, "aircraft coefficient file")
    conv = raw.get("rate_convention", "per_rad_s")
    if conv not in RATE_CONVENTIONS:
        raise ConfigError(path, "rate_convention", f"must be one of {RATE_CONVENTIONS}, got {conv!r}")
    problems = [ConfigError(path, str(key), f"unknown key; one of {', '.join(_TOP_KEYS)}")
                for key in raw if key not in _TOP_KEYS]
    if "name" in raw and not isinstance(raw["name"], str):
        problems.append(ConfigError(path, "name", f"must be a string, got {raw['name']!r}"))
    values = {}
    for section, keys in _SECTIONS.items():
        block = raw.get(section)
        if not isinstance(block, dict):
            problems.append(ConfigError(path, section, "missing or not a mapping"))
            continue
        for key in sorted(set(block) - set(keys), key=str):
            problems.append(ConfigError(path, f"{section}.{key}", "unknown coefficient"))
        for key in keys:
            field = f"{section}.{key}"
            entry = block.get(key)
            if not isinstance(entry, dict) or "value" not in entry:
                problems.append(ConfigError(path, field, "missing (expected {value, unit, source})"))
                continue
            problems += [ConfigError(path, f"{field}.{k}", "unknown key (value, unit, source)")
                         for k in entry if k not in _ENTRY_KEYS]
            value = entry["value"]
            bad = bad_numbers(value)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or bad:
                reason = bad[0][1] if bad else f"must be a number, got {value!r}"
                problems.append(ConfigError(path, f"{field}.value", reason))
            else:
                values[key] = float(value)
            unit = entry.get("unit")
            expected = _expected_unit(key, conv)
            if unit != expected:
                problems.append(ConfigError(path, f"{field}.unit", f"must be {expected!r}, got {unit!r}"))
    if not problems:
        problems = [ConfigError(path, field, reason) for field, reason in physical_problems(values)]
    try:
        actuators_from_table(path, raw)
    except ConfigError as err:
        problems.extend(err.errors)
    raise_all(problems)
    return raw


def physical_problems(v: dict) -> list[tuple[str, str]]:
    """(field, reason) for each value no aircraft can have: mass, density, gravity and
    geometry not positive, or an inertia matrix [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]
    that is not positive definite."""
    out = []
    for section, key in (("mass", "m"), ("environment", "rho"), ("environment", "g"),
                         ("geometry", "S"), ("geometry", "b"), ("geometry", "cbar")):
        if not v[key] > 0.0:
            out.append((f"{section}.{key}.value", f"must be > 0, got {v[key]:g}"))
    j = np.array([[v["Jx"], 0.0, -v["Jxz"]], [0.0, v["Jy"], 0.0], [-v["Jxz"], 0.0, v["Jz"]]])
    smallest = float(np.linalg.eigvalsh(j)[0])
    if not smallest > 0.0:
        out.append(("mass", f"the inertia matrix (Jx, Jy, Jz, Jxz) is not positive definite "
                            f"(smallest eigenvalue {smallest:g} kg*m^2)"))
    return out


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


def load_actuators(path: Path | None = None) -> Actuators | None:
    """The actuators of a coefficient file (:mod:`ptetc_fdm.aircraft.actuators`); None when
    the file has no ``actuators`` section (an ideal aircraft: applied = commanded)."""
    path = coefficient_file() if path is None else Path(path)
    return actuators_from_table(path, load_table(path))


#: The aerodynamic coefficients of the table (the names a model mismatch may scale).
AERO_COEFFICIENTS = _SECTIONS["aero"]


def scaled(params: AircraftParams, mass: float = 1.0, inertia: float = 1.0,
           coefficients: dict | None = None) -> AircraftParams:
    """params with m times ``mass``, Jx, Jy, Jz, Jxz times ``inertia`` and each named
    aerodynamic coefficient times its factor (a model of the aircraft that is off)."""
    change = {"m": params.m * mass}
    change.update({k: getattr(params, k) * inertia for k in ("Jx", "Jy", "Jz", "Jxz")})
    change.update({k: getattr(params, k) * f for k, f in (coefficients or {}).items()})
    return params._replace(**change)
