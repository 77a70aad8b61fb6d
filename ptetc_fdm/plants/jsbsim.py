"""JSBSimPlant: N JSBSim FDMs (one FGFDMExec per UAV) behind the Plant interface.

The aircraft is ``<aircraft>/<aircraft>.xml`` in the folder where
:func:`ptetc_fdm.aircraft.params.find_aircraft` finds it, written from the
coefficient table by :mod:`ptetc_fdm.aircraft.jsbsim_xml`. Inputs go in through the
model's ``ptetc/*`` properties (SI), states come back through cached property
nodes and are converted to SI in the layout of :mod:`ptetc_fdm.aircraft.model`.

Frame order: JSBSim's ``run()`` first propagates the state with the derivatives
of the previous frame, then evaluates the models at the new state. An input
written before step k therefore first changes the state returned by step k+1:
``input_delay_steps = 1`` (a plant stepping x[k+1] = f(x[k], u[k]) compares
with this one when fed the input one step earlier).

Environments (``environment`` sets the defaults; each effect has its own knob):

=========  ===========================  =====================================
knob       "matched"                    "standard"
=========  ===========================  =====================================
density    "table": rho of the table    "standard": 1976 US standard atmosphere
gravity    "flat": a non-rotating       "wgs84": the WGS84 ellipsoid with J2
           sphere of radius 6.4e8 m,    (JSBSim's default planet)
           g = table g at
           ``planet_ref_altitude_m``
rotation   False                        True (7.292115e-5 rad/s)
integrators MATCHED_INTEGRATORS (AB3 x4) JSBSim's defaults (untouched)
substeps   4 (JSBSim at dt/4)           4 (STANDARD_SUBSTEPS)
restart    True                         False
=========  ===========================  =====================================

``integrators``: "env" (the column above), None (JSBSim's defaults), four names
or codes (rate rot, rate trans, position rot, position trans) or a mapping
property -> name. ``restart``: after a change of thrust or surfaces the rate
integrators are restarted (Euler, AB2, AB3) so that the jump is integrated as
a zero-order hold, like the analytic plant's RK4 does; see docs/jsbsim.md for
the measured effect of each choice.

``gravity="flat"`` with ``rotation=True`` is refused: spinning a 6.4e8 m
planet at the Earth's rate would make a centrifugal acceleration of 3.4 m/s^2.

Positions: each UAV starts at (``latitude_deg``, ``longitude_deg``, altitude
-z0); the position returned is x0 plus the displacement from the start in the
Cartesian NED frame of the start point (JSBSim's position/from-start-neu-*),
so the columns compare with the analytic plant. V, alpha, beta are JSBSim's
own (velocities/vt-fps, aero/alpha-rad, aero/beta-rad: the same definitions
as model.air_data, and the values its aerodynamics used). phi and psi are
unwrapped step to step (JSBSim reports psi in [0, 2 pi)), so angles are
continuous like the analytic plant's.

reset() sets the disturbances to zero (it takes none): a reference plant fed
the input one step late must get zero disturbances on its first step.

An aircraft with a propulsion section (``extras.propulsion``) has JSBSim's electric motor and
propeller instead of the commanded thrust force: the plant writes the throttle that the
propulsion model maps the thrust command to at the airspeed of the step's start (as the
analytic plant does), and ``applied`` (N, 4) holds the engine's thrust (N) at the state
returned and the surfaces. reset() spins the propeller up to its steady speed at the initial
state (JSBSim's own steady-state search steps the propeller speed by 0.5 s, unstable for a
light propeller): frames with the state integrators off, then run_ic() again, so that the first
derivatives carry the thrust.
"""

from __future__ import annotations

import math
import operator
import tempfile
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ptetc_fdm.aircraft.params import DEFAULT_AIRCRAFT, AircraftExtras, AircraftParams, find_aircraft
from ptetc_fdm.aircraft.propulsion import throttle_for_thrust
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.jit import kernel
from ptetc_fdm.aircraft.jsbsim_xml import (
    COMMANDS,
    DV,
    DW,
    ENGINE_THRUST_LBS,
    KGM3_PER_SLUGFT3,
    M_PER_FT,
    N_PER_LBF,
    SURFACES,
    THROTTLE,
    THRUST,
    render_aircraft_xml,
    render_planet_xml,
)
from ptetc_fdm.plants.base import Plant

#: JSBSim integrator codes (FGPropagate::eIntegrateType).
INTEGRATOR_CODES = {
    "none": 0, "euler": 1, "trapezoidal": 2, "ab2": 3, "ab3": 4, "ab4": 5,
    "buss1": 6, "buss2": 7, "local_linearization": 8, "ab5": 9,
}
INTEGRATOR_PROPERTIES = (
    "simulation/integrator/rate/rotational",
    "simulation/integrator/rate/translational",
    "simulation/integrator/position/rotational",
    "simulation/integrator/position/translational",
)
#: Integrators of the matched environment (rate rot, rate trans, pos rot, pos trans):
#: chosen by the comparison with the RK4 analytic plant, see docs/jsbsim.md.
MATCHED_INTEGRATORS = ("ab3", "ab3", "ab3", "ab3")
#: JSBSim's own defaults, as read from a fresh FGFDMExec (for reference).
JSBSIM_DEFAULT_INTEGRATORS = ("euler", "ab2", "euler", "ab3")

#: Substeps per step in the matched environment (JSBSim runs at dt / substeps).
MATCHED_SUBSTEPS = 4
#: Substeps in the standard environment: JSBSim's default Euler rate integrator at
#: dt / 4 keeps the fastest mode's per-step factor within 0.1 of exp(lambda dt) up to
#: ~140 m/s at dt = 1 ms (the aircraft card, docs/aircraft-card.md); at one frame per
#: step it fails from ~40 m/s and the closed loop alternates near 60 m/s (docs/jsbsim.md).
STANDARD_SUBSTEPS = 4
# Restart sequences: the lower-order Adams-Bashforth steps that lead up to each
# multistep rate integrator after an input jump (codes of INTEGRATOR_CODES).
_RESTART_LADDER = {1: [1], 2: [1, 2], 3: [1, 3], 4: [1, 3, 4], 5: [1, 3, 4, 5], 9: [1, 3, 4, 5, 9]}

ENVIRONMENTS = ("matched", "standard")
FLAT_PLANET_RADIUS_M = 6.4e8
EARTH_ROTATION_RADPS = 7.292115e-5

# Observation columns read from JSBSim, in OBS_NAMES order.
_READ = (
    "position/from-start-neu-n-ft", "position/from-start-neu-e-ft", "position/from-start-neu-u-ft",
    "velocities/u-fps", "velocities/v-fps", "velocities/w-fps",
    "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
    "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
    "velocities/vt-fps", "aero/alpha-rad", "aero/beta-rad",
)
_SCALE = np.array([M_PER_FT, M_PER_FT, -M_PER_FT, M_PER_FT, M_PER_FT, M_PER_FT,
                   1.0, 1.0, 1.0, 1.0, 1.0, 1.0, M_PER_FT, 1.0, 1.0])
_TWO_PI = 2.0 * math.pi
_call = operator.call
_quiet = False


def _silence_jsbsim() -> None:
    """JSBSim's start-up banner and load messages: off (a process-wide JSBSim static)."""
    global _quiet
    if not _quiet:
        import jsbsim
        jsbsim.FGJSBBase().debug_lvl = 0
        _quiet = True


def _restart_sequence(code: int) -> list[int]:
    if code not in _RESTART_LADDER:
        raise ConfigError("JSBSimPlant", "restart",
                          f"multistep restart needs Euler, trapezoidal or Adams-Bashforth rate integrators, got {code}")
    return list(_RESTART_LADDER[code])


def _integrator_code(value) -> int:
    if isinstance(value, str):
        try:
            return INTEGRATOR_CODES[value.lower()]
        except KeyError:
            raise ConfigError("JSBSimPlant", "integrators",
                              f"unknown integrator {value!r}; one of {sorted(INTEGRATOR_CODES)}") from None
    return int(value)


class JSBSimPlant(Plant):
    """N UAVs, each its own JSBSim FGFDMExec, stepped at dt (optionally in substeps)."""

    input_delay_steps = 1

    def __init__(self, params: AircraftParams, n_uav: int, dt: float,
                 environment: str = "matched", aircraft: str = DEFAULT_AIRCRAFT, *,
                 density: str | None = None, gravity: str | None = None,
                 rotation: bool | None = None,
                 integrators: Sequence | Mapping | None | str = "env",
                 substeps: int | None = None,
                 restart: bool | None = None,
                 latitude_deg: float = 0.0, longitude_deg: float = 0.0,
                 planet_ref_altitude_m: float = 100.0, actuators=None,
                 extras: AircraftExtras | None = None):
        import jsbsim

        if environment not in ENVIRONMENTS:
            raise ConfigError("JSBSimPlant", "environment", f"must be one of {ENVIRONMENTS}, got {environment!r}")
        matched = environment == "matched"
        self.density = density or ("table" if matched else "standard")
        self.gravity = gravity or ("flat" if matched else "wgs84")
        self.rotation = (not matched) if rotation is None else bool(rotation)
        if self.density not in ("table", "standard"):
            raise ConfigError("JSBSimPlant", "density", f"must be 'table' or 'standard', got {self.density!r}")
        if self.gravity not in ("flat", "wgs84"):
            raise ConfigError("JSBSimPlant", "gravity", f"must be 'flat' or 'wgs84', got {self.gravity!r}")
        if self.gravity == "flat" and self.rotation:
            raise ConfigError("JSBSimPlant", "rotation",
                              "a rotating flat planet is not offered (centrifugal 3.4 m/s^2); use gravity='wgs84'")
        if isinstance(integrators, str) and integrators == "env":
            integrators = MATCHED_INTEGRATORS if matched else None
        if isinstance(integrators, Mapping):
            codes = {k: _integrator_code(v) for k, v in integrators.items()}
        elif integrators is None:
            codes = {}
        else:
            if len(integrators) != 4:
                raise ConfigError("JSBSimPlant", "integrators",
                                  "give 4 integrators: rate rot, rate trans, position rot, position trans")
            codes = {k: _integrator_code(v) for k, v in zip(INTEGRATOR_PROPERTIES, integrators)}
        substeps = int((MATCHED_SUBSTEPS if matched else STANDARD_SUBSTEPS) if substeps is None else substeps)
        if substeps < 1:
            raise ConfigError("JSBSimPlant", "substeps", f"must be >= 1, got {substeps}")

        self.params = params
        self.n_uav = int(n_uav)
        self.dt = float(dt)
        self.substeps = substeps
        self.environment = environment
        self.aircraft = aircraft
        self.latitude_rad = math.radians(latitude_deg)
        self.longitude_rad = math.radians(longitude_deg)

        _silence_jsbsim()
        model_xml = find_aircraft(aircraft) / f"{aircraft}.xml"
        self.actuators = actuators
        self.propulsion = extras.propulsion if extras is not None else None
        wanted = render_aircraft_xml(params, name=aircraft, actuators=actuators, extras=extras)
        with tempfile.TemporaryDirectory(prefix="ptetc_jsbsim_") as tmp:
            tmp = Path(tmp)
            if model_xml.is_file() and _body(model_xml.read_text()) == _body(wanted):
                load_dir, self.model_source = model_xml.parent.parent, str(model_xml)
            else:
                # The committed model is not these parameters (e.g. another rate
                # convention): fly a model generated from them instead.
                gen = tmp / "aircraft" / aircraft / f"{aircraft}.xml"
                gen.parent.mkdir(parents=True)
                gen.write_text(wanted)
                load_dir, self.model_source = gen.parent.parent, "generated from params"
            planet = None
            if self.gravity == "flat" or not self.rotation:
                planet = tmp / "planet.xml"
                planet.write_text(self.planet_xml(planet_ref_altitude_m))
            self.fdms = []
            path = str(load_dir)        # aircraft, engine and systems folder (no engine, no systems)
            for _ in range(self.n_uav):
                fdm = jsbsim.FGFDMExec(path)
                fdm.set_debug_level(0)
                if planet is not None and not fdm.load_planet(str(planet), False):
                    raise ConfigError(planet, "", "JSBSim could not load the planet")
                if actuators is not None:
                    # FCS components take their dt when the model is loaded
                    fdm.set_dt(self.dt / substeps)
                if not fdm.load_model_with_paths(aircraft, path, path, path):
                    raise ConfigError(model_xml, "", "JSBSim could not load the aircraft")
                fdm.set_dt(self.dt / substeps)
                fdm.disable_output()        # no JSBSim output files: states are read from nodes
                for prop, code in codes.items():
                    fdm[prop] = code
                self.fdms.append(fdm)
        self.integrators = {p: self.fdms[0][p] for p in INTEGRATOR_PROPERTIES} if self.fdms else {}

        # Cached nodes and bound methods: no string look-ups in step().
        self._nodes = []
        self._set, self._get, self._run = [], [], []
        # With actuators the plant writes the commands and reads the positions back.
        surface_inputs = COMMANDS[1:] if actuators is not None else SURFACES
        written = (((THRUST,) if actuators is None else COMMANDS[:1]) if self.propulsion is None
                   else (THROTTLE,)) + surface_inputs + DV + DW
        self._get_applied = []
        self._get_thrust = []
        for fdm in self.fdms:
            pm = fdm.get_property_manager()
            inputs = [pm.get_node(p, False) for p in written]
            reads = [pm.get_node(p, False) for p in _READ]
            if any(n is None for n in inputs + reads):
                missing = [p for p, n in zip(written + _READ, inputs + reads) if n is None]
                raise ConfigError(model_xml, "", f"JSBSim model lacks properties {missing}")
            if actuators is not None and self.propulsion is None:
                self._get_applied += [pm.get_node(p, False).get_double_value for p in (THRUST,) + SURFACES]
            elif actuators is not None:        # the surfaces' positions (the thrust: the engine's)
                self._get_applied += [pm.get_node(p, False).get_double_value for p in SURFACES]
            if self.propulsion is not None:
                self._get_thrust.append(pm.get_node(ENGINE_THRUST_LBS, False).get_double_value)
            self._nodes.append((inputs, reads))
            self._set.append(tuple(n.set_double_value for n in inputs))
            self._get.append(tuple(n.get_double_value for n in reads))
            self._run.append(fdm.run)
            if self.density == "table":
                pm.get_node("atmosphere/override/density", True).set_double_value(
                    params.rho / KGM3_PER_SLUGFT3)
        # Multistep restart after a change of thrust or surfaces (see step()).
        self.restart = bool(matched if restart is None else restart)
        self._restart_at = None
        if self.restart:
            base = (int(self.integrators[INTEGRATOR_PROPERTIES[0]]), int(self.integrators[INTEGRATOR_PROPERTIES[1]]))
            seqs = [_restart_sequence(c) for c in base]
            length = max(len(q) for q in seqs)
            seqs = [q + [q[-1]] * (length - len(q)) for q in seqs]
            self._restart_seq = list(zip(*seqs))
            self._rate_set = [tuple(fdm.get_property_manager().get_node(p, False).set_double_value
                                    for p in INTEGRATOR_PROPERTIES[:2]) for fdm in self.fdms]
            self._restart_at = [len(self._restart_seq)] * self.n_uav
            self._last_u = [None] * self.n_uav
        self._scale_flat = np.tile(_SCALE, self.n_uav)
        self._offset_flat = np.zeros(15 * self.n_uav)      # x0 - start position, per UAV
        # Unwrapped phi and psi: flat indices and last values (phi_0, psi_0, phi_1, ...).
        self._angle_idx = np.array([15 * i + c for i in range(self.n_uav) for c in (6, 8)],
                                   dtype=np.int64)
        self._angles = np.zeros(2 * self.n_uav)
        self._pre = range(substeps - 1)
        self._all_gets = [g for gets in self._get for g in gets]
        self._n_reads = len(self._all_gets)
        self.wind_spec, self._wind = None, []

    # -- environment ----------------------------------------------------------------
    def planet_xml(self, ref_altitude_m: float = 100.0) -> str:
        """The <planet> file this plant loads (none is loaded for the rotating WGS84 Earth)."""
        if self.gravity == "flat":
            r = FLAT_PLANET_RADIUS_M
            return render_planet_xml("ptetc_flat", r, r, 0.0,
                                     self.params.g * (r + ref_altitude_m) ** 2, 0.0)
        return render_planet_xml("ptetc_wgs84_still", None, None, 0.0, None, None)

    # -- Plant interface --------------------------------------------------------------
    def reset(self, x0, thrust, surfaces):
        x0 = np.asarray(x0, dtype=float).reshape(self.n_uav, 12)
        thrust = np.broadcast_to(np.asarray(thrust, dtype=float), (self.n_uav,))
        surfaces = np.broadcast_to(np.asarray(surfaces, dtype=float), (self.n_uav, 3))
        ft = 1.0 / M_PER_FT
        flat = []
        for i, fdm in enumerate(self.fdms):
            x = x0[i]
            fdm["ic/lat-geod-rad"] = self.latitude_rad
            fdm["ic/long-gc-rad"] = self.longitude_rad
            fdm["ic/h-sl-ft"] = -x[2] * ft
            fdm["ic/phi-rad"] = x[6]
            fdm["ic/theta-rad"] = x[7]
            fdm["ic/psi-true-rad"] = x[8]
            fdm["ic/u-fps"] = x[3] * ft
            fdm["ic/v-fps"] = x[4] * ft
            fdm["ic/w-fps"] = x[5] * ft
            fdm["ic/p-rad_sec"] = x[9]
            fdm["ic/q-rad_sec"] = x[10]
            fdm["ic/r-rad_sec"] = x[11]
            sets = self._set[i]
            sets[0](float(self._throttle(i, thrust[i], x)))
            for k in range(3):
                sets[1 + k](float(surfaces[i, k]))
                sets[4 + k](0.0)
                sets[7 + k](0.0)
            if self._wind:
                self._wind[i].before_ic()
            if not fdm.run_ic():
                raise ConfigError("JSBSimPlant", "reset", f"JSBSim run_ic failed for UAV {i}")
            if self.propulsion is not None:
                self._spin_up(fdm)
                if self._wind:
                    self._wind[i].before_ic()
                fdm.run_ic()
            if self._wind:
                self._wind[i].after_ic()
            fdm.set_sim_time(0.0)
            row = [g() for g in self._get[i]]
            flat.extend(row)
            n0, e0, u0 = row[:3]
            self._offset_flat[15 * i:15 * i + 3] = (x[0] - n0 * M_PER_FT, x[1] - e0 * M_PER_FT,
                                                    x[2] + u0 * M_PER_FT)
            self._angles[2 * i] = x[6]
            self._angles[2 * i + 1] = x[8]
            if self._restart_at is not None:
                # run_ic() fills the history with the initial derivative: the first
                # step is an Euler step, and measured against RK4 this start beats
                # the restart ladder, so no ladder after reset.
                self._restart_at[i] = len(self._restart_seq)
                self._last_u[i] = (float(self._throttle(i, thrust[i], x)),) + tuple(float(v) for v in surfaces[i])
        obs = self._observe(flat)
        if self.propulsion is not None:
            self._speed = obs[:, 12].copy()
            self._read_thrust(surfaces)
        else:
            self._read_applied()
        if self._wind:
            self.wind_record = [] if self.record else None
            if self.record:
                self._record_wind(self.wind_at_state(), obs)
        return obs

    def _throttle(self, i: int, thrust: float, x) -> float:
        """What reset writes first: the throttle of ``thrust`` at the initial airspeed |v| of
        UAV i (the command itself without propulsion)."""
        if self.propulsion is None:
            return thrust
        return float(throttle_for_thrust(self.propulsion, self.params.rho, float(np.linalg.norm(x[3:6])),
                                         self._bounded(thrust)))

    #: Spin-up: frames of dt = SPIN_UP_DT_S with the state frozen, at most SPIN_UP_FRAMES, until
    #: the propeller speed changes by less than SPIN_UP_RPM_TOL rpm in a frame.
    SPIN_UP_DT_S, SPIN_UP_FRAMES, SPIN_UP_RPM_TOL = 0.001, 5000, 1e-9

    def _spin_up(self, fdm) -> None:
        """The propeller to its steady speed at the IC state and throttle: frames with JSBSim's
        state integrators off (code 0: the state stays), the propeller speed integrated."""
        saved = [fdm[p] for p in INTEGRATOR_PROPERTIES]
        dt = fdm.get_delta_t()
        for p in INTEGRATOR_PROPERTIES:
            fdm[p] = 0
        fdm.set_dt(self.SPIN_UP_DT_S)
        rpm = fdm["propulsion/engine/propeller-rpm"]
        for _ in range(self.SPIN_UP_FRAMES):
            fdm.run()
            new = fdm["propulsion/engine/propeller-rpm"]
            if abs(new - rpm) < self.SPIN_UP_RPM_TOL:
                break
            rpm = new
        for p, v in zip(INTEGRATOR_PROPERTIES, saved):
            fdm[p] = v
        fdm.set_dt(dt)
        fdm.set_sim_time(0.0)

    def _read_thrust(self, surfaces) -> None:
        """applied: the engines' thrust (N) at the state last returned, and the surfaces (their
        actuators' positions with actuators, else as held)."""
        t = np.array([g() for g in self._get_thrust]) * N_PER_LBF
        if self._get_applied:
            pos = np.fromiter(map(_call, self._get_applied), np.float64, len(self._get_applied))
            surfaces = pos.reshape(self.n_uav, 3)
        self.applied = np.column_stack((t, np.broadcast_to(surfaces, (self.n_uav, 3))))

    def _bounded(self, thrust):
        """The thrust command within the thrust actuator's range (the command itself without one)."""
        thrust = np.asarray(thrust, dtype=float)
        if self.actuators is None:
            return thrust
        return np.clip(thrust, self.actuators.lo[0], self.actuators.hi[0])

    def step(self, thrust, surfaces, d_v, d_w):
        if self.propulsion is not None:
            self.throttle = throttle_for_thrust(self.propulsion, self.params.rho, self._speed,
                                                self._bounded(thrust))
            obs = self._step_inputs(self.throttle, surfaces, d_v, d_w)
            self._speed = obs[:, 12].copy()
            self._read_thrust(surfaces)
            return obs
        return self._step_inputs(thrust, surfaces, d_v, d_w)

    def _step_inputs(self, thrust, surfaces, d_v, d_w):
        """step() with the first input as written (thrust, or the throttle with propulsion)."""
        if self._restart_at is not None:
            obs = self._step_restart(thrust, surfaces, d_v, d_w)
        else:
            pre = self._pre
            for run, s, t, (a, e, r), (vx, vy, vz), (wx, wy, wz) in zip(
                    self._run, self._set,
                    thrust.tolist(), surfaces.tolist(), d_v.tolist(), d_w.tolist()):
                _frame(run, s, pre, t, a, e, r, vx, vy, vz, wx, wy, wz)
            obs = self._read_observation()
        if self._get_applied and self.propulsion is None:
            self._read_applied()
        return obs

    def _read_applied(self) -> None:
        """The actuator positions (the FCS outputs of the last frame), (N, 4) SI."""
        if self._get_applied:
            self.applied = np.fromiter(map(_call, self._get_applied), np.float64,
                                       len(self._get_applied)).reshape(self.n_uav, 4)

    def _observe(self, flat: list) -> np.ndarray:
        """Raw JSBSim values (N*15, JSBSim units) -> (N, 15) SI observation."""
        return _si_observation(np.array(flat), self._scale_flat, self._offset_flat,
                               self._angle_idx, self._angles)

    def _read_observation(self) -> np.ndarray:
        """The 15 state properties of every FDM, read in one C-level loop, as SI."""
        raw = np.fromiter(map(_call, self._all_gets), np.float64, self._n_reads)
        return _si_observation(raw, self._scale_flat, self._offset_flat, self._angle_idx,
                               self._angles)

    def _step_restart(self, thrust, surfaces, d_v, d_w):
        """step() with the multistep restart after a change of thrust or surfaces.

        JSBSim's Adams-Bashforth rate integrators keep the derivatives of past
        frames; after an input jump they blend the old input in, which treats the
        held input as if it had changed half a frame early. After a change, the
        rate integrators are run as Euler, then AB2, then the configured one, so
        that the jump is integrated as the zero-order hold it is.
        """
        last_pre = self.substeps - 1
        pre = self._pre
        seq = self._restart_seq
        n_seq = len(seq)
        restart, last_u = self._restart_at, self._last_u
        runs, sets = self._run, self._set
        tl, sl, vl, wl = thrust.tolist(), surfaces.tolist(), d_v.tolist(), d_w.tolist()
        for i in range(self.n_uav):
            run, s = runs[i], sets[i]
            t = tl[i]
            a, e, r = sl[i]
            vx, vy, vz = vl[i]
            wx, wy, wz = wl[i]
            k = restart[i]
            if k >= n_seq:          # no restart under way: the plain substeps
                _frame(run, s, pre, t, a, e, r, vx, vy, vz, wx, wy, wz)
            else:
                set_rot, set_trans = self._rate_set[i]
                for j in range(last_pre + 1):
                    if k < n_seq:
                        set_rot(seq[k][0]); set_trans(seq[k][1])
                        k += 1
                    if j == last_pre:
                        s[0](t); s[1](a); s[2](e); s[3](r)
                        s[4](vx); s[5](vy); s[6](vz)
                        s[7](wx); s[8](wy); s[9](wz)
                    run()
            u = (t, a, e, r)
            if u != last_u[i]:      # the new input first acts in the next frame
                last_u[i] = u
                k = 0
            restart[i] = k
        return self._read_observation()

    # -- wind -----------------------------------------------------------------------
    def set_wind(self, spec, n_steps: int | None = None, record: bool = True,
                 frames: bool = False) -> None:
        """Fly the wind of ``spec`` (:class:`ptetc_fdm.world.wind.WindSpec`) with JSBSim's own
        models (steady wind, cosine gust, turbulence; :class:`_WindFrames`). A series in the
        spec (the analytic plant's) is refused, never ignored; ``n_steps`` is not needed.
        ``record``: keep ``wind_record`` (the wind JSBSim applied at every returned state);
        ``frames``: keep the wind of every frame as well (:meth:`frame_wind`)."""
        self.record = record
        tb = spec.turbulence
        if spec.series is not None:
            raise ConfigError("JSBSimPlant", "wind.series", "JSBSim flies its own wind models, not a series")
        if tb is not None and tb.scale_lengths_m is not None:
            raise ConfigError("JSBSimPlant", "wind.turbulence.scale_lengths_m",
                              "JSBSim takes the scale lengths from the altitude: leave them null")
        self.wind_spec = spec
        frame_dt = self.dt / self.substeps
        self._frames = [[] if frames else None for _ in self.fdms]
        self._wind = [_WindFrames(fdm, spec, frame_dt, i, f) for i, (fdm, f) in enumerate(zip(self.fdms, self._frames))]
        self._run = [w.run for w in self._wind]
        self.step = self._step_recorded

    def _step_recorded(self, thrust, surfaces, d_v, d_w):
        """step(), then the wind at the new state kept in ``wind_record``."""
        obs = JSBSimPlant.step(self, thrust, surfaces, d_v, d_w)
        if self.wind_record is not None:
            self._record_wind(self.wind_at_state(), obs)
        return obs

    def frame_wind(self) -> np.ndarray:
        """(M, N, 6) the wind NED (m/s) and turbulent body rates (rad/s) at the state of every
        frame since reset (row 0: the initial state), if set_wind kept them (also after close)."""
        return np.stack([np.array(f) for f in self._frames], axis=1)

    def wind_at_state(self) -> np.ndarray:
        """(N, 6) JSBSim's total wind NED (m/s) and turbulent body rates (rad/s) at the state
        last returned (the values its aerodynamics used there)."""
        return np.array([w.read() for w in self._wind])

    def close(self) -> None:
        self._wind = []
        self._set, self._get, self._run, self._nodes = [], [], [], []
        self._rate_set, self._all_gets = [], []
        self.fdms = []


#: JSBSim's atmosphere/turb-type per turbulence model (FGWinds::tType).
TURB_TYPES = {"milspec": 3, "tustin": 4}
_WIND_READ = ("atmosphere/total-wind-north-fps", "atmosphere/total-wind-east-fps",
              "atmosphere/total-wind-down-fps", "atmosphere/p-turb-rad_sec",
              "atmosphere/q-turb-rad_sec", "atmosphere/r-turb-rad_sec")
_WIND_SCALE = np.array([M_PER_FT, M_PER_FT, M_PER_FT, 1.0, 1.0, 1.0])


class _WindFrames:
    """One FDM's wind, set through JSBSim's FGWinds properties (docs/wind.md).

    ``before_ic`` (at reset) sets the steady wind at t = 0 and the turbulence (type,
    severity row, wind at 20 ft, and ``atmosphere/randomseed`` from
    stream(seed, "turbulence", uav, 1): a generator of its own, reseeded at every reset,
    so a run's draws do not depend on what ran before). ``run`` replaces ``fdm.run``: before
    frame m (sim time m h after it) it writes a time-varying steady wind at m h and starts
    a cosine gust whose start_s falls in that frame (rise and decay duration_s / 2 each,
    no plateau, local NED frame), so JSBSim's gust at frame time t is the 1-cosine of
    ``t - m0 h``, m0 the first frame at or after start_s (and after t = 0)."""

    def __init__(self, fdm, spec, frame_dt: float, uav: int, frames: list | None = None):
        from ptetc_fdm.world.randomness import stream

        self.fdm, self.spec, self.h = fdm, spec, frame_dt
        pm = fdm.get_property_manager()
        self._reads = tuple(pm.get_node(p, False).get_double_value for p in _WIND_READ)
        self._steady_nodes = tuple(pm.get_node(f"atmosphere/wind-{ax}-fps", False).set_double_value
                                   for ax in ("north", "east", "down"))
        self.varying = not all(f.is_constant for f in spec.steady)
        self.gust_frames = {max(1, math.ceil(g.start_s / frame_dt - 1e-9)): g for g in spec.gusts}
        tb = spec.turbulence
        self.seed = None if tb is None else int(stream(tb.seed, "turbulence", uav, 1).integers(1, 2**31 - 1))
        self.m = 0
        self._run = fdm.run
        self.frames = frames                 # the wind of every frame since reset, if a list

    def _steady(self, t: float) -> None:
        for f, set_ in zip(self.spec.steady, self._steady_nodes):
            set_(f.value(t) / M_PER_FT)

    def before_ic(self) -> None:
        """Set the wind of t = 0 (the IC takes a horizontal wind only, given after the
        body velocities so that they stay ground-relative) and the turbulence."""
        fdm, tb = self.fdm, self.spec.turbulence
        self.m = 0
        n, e, _ = (f.value(0.0) / M_PER_FT for f in self.spec.steady)
        fdm["ic/vw-mag-fps"] = math.hypot(n, e)
        fdm["ic/vw-dir-deg"] = math.degrees(math.atan2(e, n))
        fdm["atmosphere/cosine-gust/start"] = 0
        if tb is not None:
            fdm["atmosphere/turb-type"] = TURB_TYPES[tb.model]
            fdm["atmosphere/turbulence/milspec/severity"] = tb.severity_index
            fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = tb.w20_mps / M_PER_FT
            fdm["atmosphere/randomseed"] = self.seed
        else:
            fdm["atmosphere/turb-type"] = 0

    def after_ic(self) -> None:
        """The steady wind (the vertical part too) set where run_ic left the IC's."""
        self._steady(0.0)
        if self.frames is not None:
            self.frames[:] = [self.read()]

    def run(self):
        m = self.m = self.m + 1
        if self.varying:
            self._steady(m * self.h)
        g = self.gust_frames.get(m)
        if g is not None:
            fdm = self.fdm
            fdm["atmosphere/cosine-gust/startup-duration-sec"] = 0.5 * g.duration_s
            fdm["atmosphere/cosine-gust/steady-duration-sec"] = 0.0
            fdm["atmosphere/cosine-gust/end-duration-sec"] = 0.5 * g.duration_s
            fdm["atmosphere/cosine-gust/magnitude-ft_sec"] = g.amplitude_mps / M_PER_FT
            fdm["atmosphere/cosine-gust/frame"] = 3           # local NED (FGWinds::gfLocal)
            for ax, c in zip("XYZ", g.unit):
                fdm[f"atmosphere/cosine-gust/{ax}-velocity-ft_sec"] = c
            fdm["atmosphere/cosine-gust/start"] = 1
        ok = self._run()
        if self.frames is not None:
            self.frames.append(self.read())
        return ok

    def read(self) -> np.ndarray:
        """(6,) total wind NED (m/s) and turbulent body rates (rad/s) of the last frame."""
        return np.array([g() for g in self._reads]) * _WIND_SCALE


def _frame(run, s, pre, t, a, e, r, vx, vy, vz, wx, wy, wz):
    """One step of one FDM: the frames ``pre``, then the inputs (thrust, surfaces, d_v,
    d_w, through the setters s) written before the last frame (run() first propagates
    with the previous derivatives, so they act over the whole next step; docs/jsbsim.md)."""
    for _ in pre:
        run()
    s[0](t); s[1](a); s[2](e); s[3](r)
    s[4](vx); s[5](vy); s[6](vz)
    s[7](wx); s[8](wy); s[9](wz)
    run()


@kernel
def _si_observation(raw, scale, offset, angle_idx, last):
    """(N*15,) JSBSim values -> (N, 15) SI: phi and psi unwrapped against ``last`` (updated
    in place; JSBSim reports psi in [0, 2 pi)), then raw * scale + offset."""
    for m in range(angle_idx.shape[0]):
        j = angle_idx[m]
        v = raw[j]
        d = v - last[m]
        if d > math.pi or d < -math.pi:
            v -= _TWO_PI * np.rint(d / _TWO_PI)
            raw[j] = v
        last[m] = v
    n = raw.shape[0] // 15
    obs = np.empty((n, 15))
    for i in range(n):
        for c in range(15):
            obs[i, c] = raw[15 * i + c] * scale[15 * i + c] + offset[15 * i + c]
    return obs


def _body(xml_text: str) -> str:
    """The model without its header comment (which names the source file)."""
    head = xml_text.find("-->")
    return xml_text[head + 3:] if head >= 0 else xml_text
