"""AnalyticPlant: the paper's eq. (1), fixed-step RK4, constant rho and g.

Under wind (:meth:`AnalyticPlant.set_wind`) the aerodynamics see the air-relative
velocity and the turbulent rates of a :class:`ptetc_fdm.world.wind.WindSeries`: its row
k is the wind at t_k, taken linearly between t_k and t_k+1 by the RK4 stages (and by the
actuator frames of a step). ``integrator="jsbsim"`` integrates as the matched JSBSim plant
does instead (:mod:`ptetc_fdm.plants.multistep`; a series then has a row per frame).
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.aircraft.propulsion import thrust_of_throttle, throttle_for_thrust
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.jit import kernel
from ptetc_fdm.aircraft.model import (_air, _air_relative, _inertia, _mat9, _r1, _xdot_row, inertia,
                                      params_array, params_from_array)
from ptetc_fdm.plants.actuators import ActuatorBank
from ptetc_fdm.plants.base import Plant, observe
from ptetc_fdm.plants.multistep import NO_RESTART, ab_frames, derivative


@kernel
def rk4_step(p: AircraftParams, j_inv, x, dt, thrust, surfaces, d_v, d_w, air):
    """One classical Runge-Kutta step of eq. (1), inputs held over the step, UAV by UAV
    (the UAVs do not interact: the same arithmetic as on whole (N, 12) arrays, without
    the temporaries). air (3, N, 6): the wind and turbulent rates at the start, middle
    and end of the step (zeros: still air)."""
    return rk4_step_inputs(p, j_inv, x, dt, thrust, surfaces, thrust, surfaces, thrust, surfaces,
                           d_v, d_w, air)


@kernel
def rk4_step_inputs(p: AircraftParams, j_inv, x, dt, thrust, surfaces, thrust_mid, surf_mid,
                    thrust_end, surf_end, d_v, d_w, air):
    """:func:`rk4_step` with the inputs of its stages given: at the start (stage 1), the
    middle (stages 2, 3) and the end (stage 4) of the step."""
    ji, jm = _mat9(j_inv), _inertia(p)
    k = np.empty((4, 12))
    xs = np.empty((3, 12))                  # the stage states
    out = np.empty(x.shape)
    h = 0.5 * dt
    for i in range(x.shape[0]):
        _xdot_row(p, ji, jm, x, i, i, thrust, surfaces, d_v, d_w, air, 0, k, 0)
        for j in range(12):
            xs[0, j] = x[i, j] + h * k[0, j]
        _xdot_row(p, ji, jm, xs, 0, i, thrust_mid, surf_mid, d_v, d_w, air, 1, k, 1)
        for j in range(12):
            xs[1, j] = x[i, j] + h * k[1, j]
        _xdot_row(p, ji, jm, xs, 1, i, thrust_mid, surf_mid, d_v, d_w, air, 1, k, 2)
        for j in range(12):
            xs[2, j] = x[i, j] + dt * k[2, j]
        _xdot_row(p, ji, jm, xs, 2, i, thrust_end, surf_end, d_v, d_w, air, 2, k, 3)
        for j in range(12):
            out[i, j] = x[i, j] + (dt / 6.0) * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
    return out


@kernel
def observe_state(x, air, a):
    """(N, 12) state -> (N, 15) observation, as :func:`ptetc_fdm.plants.base.observe`, with
    V, alpha, beta of the air-relative velocity for the wind air[a] (N, 6)."""
    n = x.shape[0]
    obs = np.empty((n, 15))
    for i in range(n):
        for j in range(12):
            obs[i, j] = x[i, j]
        ua, va, wa = _air_relative(_r1(x[i, 6], x[i, 7], x[i, 8]), x[i, 3], x[i, 4], x[i, 5], air, a, i)
        obs[i, 12], obs[i, 13], obs[i, 14] = _air(ua, va, wa)
    return obs


@kernel
def advance_actuated(p_arr, j_inv, x, h, applied, previous, d_v, d_w, air):
    """One frame of length h with the actuator positions ``applied`` (N, 4) of this frame and
    ``previous`` of the frame before: RK4 with the positions extrapolated linearly through
    the two samples (the start of the frame, its middle, its end), as JSBSim's Adams-Bashforth
    integrators extrapolate the derivatives of past frames, and the wind ``air`` (3, N, 6) of
    the frame; returns the state and its observation."""
    n = applied.shape[0]
    u = np.empty((3, n, 4))
    for i in range(n):
        for j in range(4):
            d = applied[i, j] - previous[i, j]
            u[0, i, j] = applied[i, j]
            u[1, i, j] = applied[i, j] + 0.5 * d
            u[2, i, j] = applied[i, j] + d
    x_new = rk4_step_inputs(params_from_array(p_arr), j_inv, x, h,
                            u[0, :, 0].copy(), u[0, :, 1:].copy(), u[1, :, 0].copy(), u[1, :, 1:].copy(),
                            u[2, :, 0].copy(), u[2, :, 1:].copy(), d_v, d_w, air)
    return x_new, observe_state(x_new, air, 2)


@kernel
def advance(p_arr, j_inv, x, dt, thrust, surfaces, d_v, d_w, air):
    """rk4_step and the observation of the new state in one compiled call; the
    parameters come as :func:`ptetc_fdm.aircraft.model.params_array` (a NamedTuple argument
    costs microseconds per call to type-check)."""
    x_new = rk4_step(params_from_array(p_arr), j_inv, x, dt, thrust, surfaces, d_v, d_w, air)
    return x_new, observe_state(x_new, air, 2)


def _f64(a):
    return a if isinstance(a, np.ndarray) and a.dtype == np.float64 else np.asarray(a, dtype=np.float64)


#: Actuator frames per step: the FCS rate of the JSBSim plant (it runs its FCS in every one
#: of its 4 frames per step, plants.jsbsim.MATCHED_SUBSTEPS and STANDARD_SUBSTEPS).
ACTUATOR_SUBSTEPS = 4


class AnalyticPlant(Plant):
    """N UAVs of eq. (1) integrated together with RK4.

    With ``actuators`` (:class:`ptetc_fdm.aircraft.actuators.Actuators`) the inputs are
    commands: each step is ``substeps`` frames of dt / substeps, each an actuator frame
    (:mod:`ptetc_fdm.plants.actuators`, the model JSBSim runs) and an RK4 step with its
    positions (:func:`advance_actuated`); ``applied`` (N, 4) is the positions after the
    last frame.

    ``integrator``: "rk4" (the paper's), or "jsbsim": ``substeps`` Adams-Bashforth frames per
    step with the matched JSBSim plant's restart ladder (:func:`ptetc_fdm.plants.multistep.ab_frames`;
    without actuators), the integration of the cross-check under turbulence (docs/wind.md).

    With ``propulsion`` (:class:`ptetc_fdm.aircraft.propulsion.Propulsion`) the thrust command
    goes through the throttle: ``throttle`` = the mapping of the command at the airspeed of the
    step's start (:func:`~ptetc_fdm.aircraft.propulsion.throttle_for_thrust`), and the thrust
    flown over the step is the book model's thrust of that throttle (the command inside the
    throttle range: an ideal thrust that saturates). ``applied`` (N, 4) is then that thrust and
    the surfaces, as the JSBSim plant reports its engine's.
    """

    input_delay_steps = 0

    def __init__(self, params: AircraftParams, n_uav: int, dt: float, actuators=None,
                 substeps: int = ACTUATOR_SUBSTEPS, integrator: str = "rk4", propulsion=None):
        if integrator not in ("rk4", "jsbsim"):
            raise ConfigError("AnalyticPlant", "integrator", f"one of rk4, jsbsim, got {integrator!r}")
        if integrator == "jsbsim" and actuators is not None:
            raise ConfigError("AnalyticPlant", "integrator", "jsbsim integrates an aircraft without actuators")
        self.integrator = integrator
        self.frames = int(substeps) if integrator == "jsbsim" else 1
        self.params = params
        self.n_uav = n_uav
        self.dt = float(dt)
        self.j_inv = np.linalg.inv(inertia(params))
        self._p = params_array(params)
        self.x = np.zeros((n_uav, 12))
        self.actuators = None if actuators is None else ActuatorBank(actuators, n_uav, self.dt / substeps)
        self.substeps = int(substeps) if actuators is not None else 1
        self.applied = None
        self._air = np.zeros((3, n_uav, 6))          # still air unless set_wind
        self.wind_spec = self.wind_series = None
        self._k = 0
        self.propulsion = propulsion
        self.throttle = None

    def set_wind(self, spec, n_steps: int, record: bool = True) -> None:
        """Fly the wind of ``spec`` (:class:`ptetc_fdm.world.wind.WindSpec`): its series if it
        has one, else the one it generates at reset for steps 0..n_steps; ``record``: keep
        ``wind_record``."""
        s, h = spec.series, self.dt / self.frames
        if s is not None and (s.wind.shape[1] != self.n_uav or (
                s.t.size > 1 and not np.allclose(np.diff(s.t), h, rtol=0.0, atol=1e-9))):
            at = f"step dt = {self.dt:g} s" if self.frames == 1 else f"step's frame dt / {self.frames} = {h:g} s"
            raise ConfigError("wind.series", "", f"needs {self.n_uav} UAVs at the plant's {at}")
        self.wind_spec, self._n_steps, self.record = spec, int(n_steps), record

    def wind_at(self, k: int) -> np.ndarray:
        """(N, 6) wind NED (m/s) and turbulent rates (rad/s) at row k of the series (t_k, or frame k
        with the jsbsim integrator; the last row after the series)."""
        s = self.wind_series
        k = min(k, s.t.shape[0] - 1)
        return np.concatenate((s.wind[k], s.rates[k]), axis=1)

    def reset(self, x0, thrust, surfaces):
        if self.propulsion is None:
            return self._reset(x0, thrust, surfaces)
        x = np.array(x0, dtype=float).reshape(self.n_uav, 12)
        self._speed = observe(x)[:, 12].copy()        # (the airspeed without wind: the mapping's at t = 0)
        flown = self._through_throttle(thrust, surfaces)
        obs = self._reset(x0, flown, surfaces)
        self._speed = obs[:, 12].copy()
        return obs

    def _through_throttle(self, thrust, surfaces):
        """The thrust command (bounded by the thrust actuator's range, if any) -> throttle at the
        airspeed of the step's start -> the thrust flown (then the surfaces' actuators, if any)."""
        thrust = np.broadcast_to(np.asarray(thrust, dtype=float), (self.n_uav,))
        if self.actuators is not None:
            thrust = np.clip(thrust, self.actuators.lo[0], self.actuators.hi[0])
        rho = self.params.rho
        self.throttle = throttle_for_thrust(self.propulsion, rho, self._speed, thrust)
        flown = thrust_of_throttle(self.propulsion, rho, self._speed, self.throttle)
        if self.actuators is None:
            self.applied = np.column_stack((flown, np.broadcast_to(surfaces, (self.n_uav, 3))))
        return flown

    def _reset(self, x0, thrust, surfaces):
        self.x = np.array(x0, dtype=float).reshape(self.n_uav, 12)
        if self.actuators is not None:
            self.applied = self.actuators.reset(np.broadcast_to(thrust, (self.n_uav,)),
                                                np.broadcast_to(surfaces, (self.n_uav, 3))).copy()
        if self.wind_spec is not None:
            spec = self.wind_spec
            self.wind_series = spec.series if spec.series is not None else spec.generate(
                np.arange(self._n_steps * self.frames + 1) * (self.dt / self.frames), self.x, self.params.b)
            self._k = 0
            self._air[2] = self.wind_at(0)
        if self.integrator == "jsbsim":
            self._start_multistep(thrust, surfaces)
        if self.wind_spec is None:
            return observe(self.x)
        obs = observe_state(self.x, self._air, 2)
        self.wind_record = [] if self.record else None
        if self.record:
            self._record_wind(self._air[2], obs)
        return obs

    def step(self, thrust, surfaces, d_v, d_w):
        if self.propulsion is not None:
            thrust = self._through_throttle(thrust, surfaces)
        obs = self._step(thrust, surfaces, d_v, d_w)
        if self.propulsion is not None:
            self._speed = obs[:, 12].copy()
        return obs

    def _step(self, thrust, surfaces, d_v, d_w):
        if self.integrator == "jsbsim":
            obs = self._step_multistep(_f64(thrust), _f64(surfaces), _f64(d_v), _f64(d_w))
        else:
            obs = self._step_rk4(thrust, surfaces, d_v, d_w)
        if self.wind_record is not None:
            self._record_wind(self._air[2], obs)
        return obs

    def _step_rk4(self, thrust, surfaces, d_v, d_w):
        if self.wind_spec is not None:
            self._air[0] = self._air[2]
            self._air[2] = self.wind_at(self._k + 1)
            self._air[1] = 0.5 * (self._air[0] + self._air[2])
            self._k += 1
        if self.actuators is not None:
            return self._step_actuated(thrust, surfaces, d_v, d_w)
        self.x, obs = advance(self._p, self.j_inv, self.x, self.dt, _f64(thrust), _f64(surfaces),
                              _f64(d_v), _f64(d_w), self._air)
        return obs

    def _start_multistep(self, thrust, surfaces) -> None:
        """The jsbsim integrator's start, as JSBSim's run_ic: the derivative history filled with
        the initial derivative (wind of row 0, zero disturbances), no restart under way."""
        n = self.n_uav
        self._last_u = np.column_stack((np.broadcast_to(thrust, (n,)), np.broadcast_to(surfaces, (n, 3)))).astype(float)
        air = self._air[2][None].copy()
        zeros = np.zeros((n, 3))
        f0 = derivative(self._p, self.j_inv, self.x, self._last_u[:, 0].copy(), self._last_u[:, 1:].copy(),
                        zeros, zeros, air)
        self._hist = np.repeat(f0[:, None, :], 3, axis=1)
        self._ladder = np.full(n, NO_RESTART, dtype=np.int64)

    def _step_multistep(self, thrust, surfaces, d_v, d_w):
        """One step of ``frames`` Adams-Bashforth frames; a UAV whose thrust or surfaces changed
        restarts its rate integrators (Euler, AB2, AB3), as the matched JSBSim plant does."""
        u = np.column_stack((np.broadcast_to(thrust, (self.n_uav,)), surfaces))
        self._ladder[np.any(u != self._last_u, axis=1)] = 0
        self._last_u = u
        f = self.frames
        if self.wind_spec is None:
            air = np.zeros((f + 1, self.n_uav, 6))
        else:
            air = np.stack([self.wind_at(self._k + m) for m in range(f + 1)])
            self._k += f
        self.x = ab_frames(self._p, self.j_inv, self.x, self._hist, self._ladder, self.dt / f,
                           thrust, surfaces, d_v, d_w, air)
        self._air[2] = air[f]
        return observe_state(self.x, air, f)

    def _step_actuated(self, thrust, surfaces, d_v, d_w):
        h = self.dt / self.substeps
        d_v, d_w = _f64(d_v), _f64(d_w)
        a0, da = self._air[0], self._air[2] - self._air[0]
        air = np.empty_like(self._air)
        for f in range(self.substeps):
            for s in range(3):                       # the wind of the frame, linear over the step
                air[s] = a0 + ((f + 0.5 * s) / self.substeps) * da
            previous = self.applied
            self.applied = self.actuators.frame(thrust, surfaces).copy()
            self.x, obs = advance_actuated(self._p, self.j_inv, self.x, h, self.applied, previous, d_v, d_w, air)
        return obs
