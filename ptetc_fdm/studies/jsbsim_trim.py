"""JSBSim's own trim (FGTrim, ``simulation/do_simple_trim``) and linearisation of an aircraft
with a propulsion section, for the card's comparison (docs/aircraft-card.md).

The committed model (``<name>/<name>.xml``) reads its surfaces from ``ptetc/*-rad`` and
has no flight control system, while FGTrim moves ``fcs/*-cmd-norm``; the model is loaded
here from a temporary copy with a flight control section that passes each command to its
surface (1 rad per unit: FGTrim's range +-1 rad; the elevator's command plus the pitch trim, the control FGTrim moves) and the throttle as it is. It flies on
the matched environment's flat planet and table density, the motor and propeller
turning (FGTrim trims the engine too), straight and level (gamma 0) at the given
airspeed. FGLinearization then linearises the trimmed model; its states are (Vt, Alpha,
Theta, Q, Beta, Phi, P, Psi, R, Latitude, Longitude, Alt) and its throttle an input, so
its A holds the propeller's thrust change with speed like the book's A_lon.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from ptetc_fdm.aircraft.jsbsim_xml import KGM3_PER_SLUGFT3, M_PER_FT, SURFACES, render_planet_xml
from ptetc_fdm.aircraft.params import AircraftParams, find_aircraft
from ptetc_fdm.plants.jsbsim import FLAT_PLANET_RADIUS_M, _silence_jsbsim

#: FGTrim's command -> the model's surface property (aileron, elevator, rudder).
_COMMANDS = ("fcs/aileron-cmd-norm", "fcs/elevator-cmd-norm", "fcs/rudder-cmd-norm")
LBF_PER_N = 1.0 / 4.4482216152605


def _with_fcs(xml: str) -> str:
    """The model with a flight control section passing FGTrim's commands to the surfaces
    (the elevator: its command plus the pitch trim, which FGTrim moves)."""
    def summer(command, surface):
        extra = "<input>fcs/pitch-trim-cmd-norm</input>" if "elevator" in surface else ""
        return (f'      <summer name="ptetc/trim-{Path(surface).name}">\n        <input>{command}</input>{extra}\n'
                f'        <output>{surface}</output>\n      </summer>')
    gains = "\n".join(summer(c, s) for c, s in zip(_COMMANDS, SURFACES))
    fcs = f'  <flight_control name="ptetc trim">\n    <channel name="surfaces">\n{gains}\n    </channel>\n  </flight_control>\n'
    if "<flight_control" in xml or "  <aerodynamics>" not in xml:
        raise ValueError("the model already has a flight control section, or no <aerodynamics>")
    xml = re.sub(r'\n *<property value="0">ptetc/(aileron|elevator|rudder)-rad</property>', "", xml)
    return xml.replace("  <aerodynamics>", fcs + "  <aerodynamics>", 1)


@contextlib.contextmanager
def _captured():
    """What the C++ code writes on file descriptors 1 and 2 meanwhile, as a list of lines."""
    lines: list[str] = []
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile(mode="w+") as f:
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
        try:
            yield lines
        finally:
            ctypes.CDLL(None).fflush(None)      # C and C++ streams buffered into the file
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            f.seek(0)
            lines.extend(f.read().splitlines())


def _load(params: AircraftParams, name: str, root: Path, altitude_m: float):
    import jsbsim

    _silence_jsbsim()
    xml = (find_aircraft(name) / f"{name}.xml").read_text()
    (root / "aircraft" / name).mkdir(parents=True)
    (root / "aircraft" / name / f"{name}.xml").write_text(_with_fcs(xml))
    r = FLAT_PLANET_RADIUS_M
    (root / "planet.xml").write_text(render_planet_xml("ptetc_flat", r, r, 0.0, params.g * (r + altitude_m) ** 2, 0.0))
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    if not fdm.load_planet(str(root / "planet.xml"), False):
        raise RuntimeError("JSBSim could not load the flat planet")
    if not fdm.load_model(name):
        raise RuntimeError(f"JSBSim could not load {name}")
    fdm["atmosphere/override/density"] = params.rho / KGM3_PER_SLUGFT3
    return fdm


def trim_and_linearize(params: AircraftParams, name: str, V: float, altitude_m: float = 100.0) -> dict:
    """FGTrim's full trim at airspeed V (m/s), level and straight, then FGLinearization there.

    Returns {converged, message, alpha_rad, theta_rad, elevator_rad, aileron_rad, rudder_rad,
    throttle, thrust_N, A, names, units, eigenvalues} (the trim values, A and eigenvalues
    only when FGTrim converged)."""
    import jsbsim

    with tempfile.TemporaryDirectory(prefix="ptetc_jsbsim_trim_") as tmp:
        fdm = _load(params, name, Path(tmp), altitude_m)
        ft = 1.0 / M_PER_FT
        fdm["ic/h-sl-ft"] = altitude_m * ft
        fdm["ic/vt-fps"] = V * ft
        fdm["ic/gamma-deg"] = 0.0
        fdm["ic/psi-true-deg"] = 0.0
        fdm["fcs/throttle-cmd-norm"] = 0.5
        fdm["propulsion/set-running"] = -1
        if not fdm.run_ic():
            raise RuntimeError("JSBSim run_ic failed")
        out: dict = {"V_mps": float(V)}
        try:
            with _captured() as said:                  # FGTrim says why on stdout
                fdm["simulation/do_simple_trim"] = 1   # 1: full trim (longitudinal and lateral)
        except (jsbsim.TrimFailureError, RuntimeError) as exc:
            why = [line.strip() for line in said if line.strip()]
            return {**out, "converged": False,
                    "message": " ".join(str(exc).split()) + (f" ({why[-1]})" if why else "")}
        out.update(converged=True, message="",
                   alpha_rad=float(fdm["aero/alpha-rad"]), theta_rad=float(fdm["attitude/theta-rad"]),
                   aileron_rad=float(fdm[SURFACES[0]]), elevator_rad=float(fdm[SURFACES[1]]),
                   rudder_rad=float(fdm[SURFACES[2]]), throttle=float(fdm["fcs/throttle-pos-norm"]),
                   thrust_N=float(fdm["propulsion/engine/thrust-lbs"]) / LBF_PER_N)
        lin = jsbsim.FGLinearization(fdm)
        a = np.array(lin.system_matrix)
        names = tuple(lin.x_names)
        keep = [k for k, n in enumerate(names) if n not in ("Psi", "Latitude", "Longitude", "Alt")]
        out.update(A=a.tolist(), names=list(names), units=list(lin.x_units),
                   eigenvalues=[complex(z) for z in np.linalg.eigvals(a[np.ix_(keep, keep)])])
    return out


def level_trim_ok(result: dict, tol_rad: float = math.radians(0.05)) -> bool:
    """Whether FGTrim's result is level flight (theta = alpha within ``tol_rad``)."""
    return bool(result.get("converged")) and abs(result["theta_rad"] - result["alpha_rad"]) < tol_rad
