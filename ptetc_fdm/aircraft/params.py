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
from ptetc_fdm.aircraft.propulsion import Propulsion, propulsion_from_table, propulsion_problems
from ptetc_fdm.aircraft.stall import Stall, stall_from_table
from ptetc_fdm.aircraft.tables import Breakpoints, breakpoints_from_table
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
#: Optional aerodynamic derivatives (the textbook's, beyond Table 1's set): 0 when absent.
#: The rate ones (CD_q, CL_q, CY_p, CY_r) follow rate_convention like Clp ... Cnr.
OPTIONAL_AERO = ("CD_alpha", "CD_q", "CD_de", "CL_q", "CL_de", "CY0", "CY_p", "CY_r", "CY_da", "CY_dr")
_UNITS.update({"CY0": "1", "CD_q": "s/rad", "CL_q": "s/rad", "CY_p": "s/rad", "CY_r": "s/rad"})
_RATE_KEYS = ("Clp", "Clr", "Cmq", "Cnp", "Cnr", "CD_q", "CL_q", "CY_p", "CY_r")
#: The keys of the file's top level (the optional sections: their modules) and of an entry.
_TOP_KEYS = ("name", "source", "description", "rate_convention", *_SECTIONS, "actuators", "stall",
             "propulsion", "tables")
_ENTRY_KEYS = ("value", "unit", "source")


class AircraftParams(NamedTuple):
    """Table 1 in SI units (a NamedTuple of floats, so compiled kernels accept it).

    ``nondim_rates`` is 1.0 when the rate derivatives multiply p b/2V, q cbar/2V,
    r b/2V, and 0.0 when they multiply the rates in rad/s (Table 1's units).
    The fields after it are the optional derivatives (:data:`OPTIONAL_AERO`, 0 for
    Table 1) and ``force_terms``: 1.0 when any of them is not 0 (eq. (1) then adds
    them; without, its arithmetic is Table 1's operation for operation).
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
    CD_alpha: float = 0.0
    CD_q: float = 0.0
    CD_de: float = 0.0
    CL_q: float = 0.0
    CL_de: float = 0.0
    CY0: float = 0.0
    CY_p: float = 0.0
    CY_r: float = 0.0
    CY_da: float = 0.0
    CY_dr: float = 0.0
    force_terms: float = 0.0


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
        optional = OPTIONAL_AERO if section == "aero" else ()
        for key in sorted(set(block) - set(keys) - set(optional), key=str):
            problems.append(ConfigError(path, f"{section}.{key}", "unknown coefficient"))
        for key in keys + tuple(k for k in optional if k in block):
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
    for read in (actuators_from_table, stall_from_table, propulsion_from_table):
        try:
            read(path, raw)
        except ConfigError as err:
            problems.extend(err.errors)
    try:
        breakpoints_from_table(path, raw, needed=raw.get("stall") is not None or raw.get("propulsion") is not None)
    except ConfigError as err:
        problems.extend(err.errors)
    if not problems and raw.get("propulsion") is not None:
        problems = [ConfigError(path, field, reason)
                    for field, reason in propulsion_problems(propulsion_from_table(path, raw), values)]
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
    extra = {k: float(raw["aero"][k]["value"]) for k in OPTIONAL_AERO if k in raw["aero"]}
    values.update(extra)
    values["force_terms"] = 1.0 if any(v != 0.0 for v in extra.values()) else 0.0
    conv = rate_convention or raw.get("rate_convention", "per_rad_s")
    if conv not in RATE_CONVENTIONS:
        raise ConfigError(path, "rate_convention", f"must be one of {RATE_CONVENTIONS}, got {conv!r}")
    return AircraftParams(**values, nondim_rates=1.0 if conv == "nondimensional" else 0.0)


class AircraftExtras(NamedTuple):
    """What a coefficient file may add to eq. (1)'s model, for JSBSim: lift and drag through
    stall, a motor and propeller, the breakpoints of their tables (each None when absent)."""

    stall: Stall | None = None
    propulsion: Propulsion | None = None
    breakpoints: Breakpoints | None = None


def load_extras(path: Path | None = None) -> AircraftExtras:
    """The stall, propulsion and tables sections of a coefficient file (all None for Table 1)."""
    path = coefficient_file() if path is None else Path(path)
    raw = load_table(path)
    return AircraftExtras(stall_from_table(path, raw), propulsion_from_table(path, raw),
                          breakpoints_from_table(path, raw, needed=False))


def load_stall(path: Path | None = None) -> Stall | None:
    """The blended lift and drag of a coefficient file (:mod:`ptetc_fdm.aircraft.stall`); None
    without a ``stall`` section."""
    path = coefficient_file() if path is None else Path(path)
    return stall_from_table(path, load_table(path))


def load_propulsion(path: Path | None = None) -> Propulsion | None:
    """The motor and propeller of a coefficient file (:mod:`ptetc_fdm.aircraft.propulsion`);
    None without a ``propulsion`` section (thrust is then an ideal force)."""
    path = coefficient_file() if path is None else Path(path)
    return propulsion_from_table(path, load_table(path))


def load_breakpoints(path: Path | None = None) -> Breakpoints | None:
    """The breakpoints of the JSBSim tables (:mod:`ptetc_fdm.aircraft.tables`); None without."""
    path = coefficient_file() if path is None else Path(path)
    raw = load_table(path)
    return breakpoints_from_table(path, raw, needed=False)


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
