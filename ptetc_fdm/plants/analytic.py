"""AnalyticPlant: the paper's eq. (1), fixed-step RK4, constant rho and g."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.jit import kernel
from ptetc_fdm.aircraft.model import (_air, _inertia, _mat9, _xdot_row, inertia, params_array,
                             params_from_array)
from ptetc_fdm.plants.base import Plant, observe


@kernel
def rk4_step(p: AircraftParams, j_inv, x, dt, thrust, surfaces, d_v, d_w):
    """One classical Runge-Kutta step of eq. (1), inputs held over the step, UAV by UAV
    (the UAVs do not interact: the same arithmetic as on whole (N, 12) arrays, without
    the temporaries)."""
    ji, jm = _mat9(j_inv), _inertia(p)
    k = np.empty((4, 12))
    xs = np.empty((3, 12))                  # the stage states
    out = np.empty(x.shape)
    h = 0.5 * dt
    for i in range(x.shape[0]):
        _xdot_row(p, ji, jm, x, i, i, thrust, surfaces, d_v, d_w, k, 0)
        for j in range(12):
            xs[0, j] = x[i, j] + h * k[0, j]
        _xdot_row(p, ji, jm, xs, 0, i, thrust, surfaces, d_v, d_w, k, 1)
        for j in range(12):
            xs[1, j] = x[i, j] + h * k[1, j]
        _xdot_row(p, ji, jm, xs, 1, i, thrust, surfaces, d_v, d_w, k, 2)
        for j in range(12):
            xs[2, j] = x[i, j] + dt * k[2, j]
        _xdot_row(p, ji, jm, xs, 2, i, thrust, surfaces, d_v, d_w, k, 3)
        for j in range(12):
            out[i, j] = x[i, j] + (dt / 6.0) * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
    return out


@kernel
def observe_state(x):
    """(N, 12) state -> (N, 15) observation, as :func:`ptetc_fdm.plants.base.observe`."""
    n = x.shape[0]
    obs = np.empty((n, 15))
    for i in range(n):
        for j in range(12):
            obs[i, j] = x[i, j]
        obs[i, 12], obs[i, 13], obs[i, 14] = _air(x[i, 3], x[i, 4], x[i, 5])
    return obs


@kernel
def advance(p_arr, j_inv, x, dt, thrust, surfaces, d_v, d_w):
    """rk4_step and the observation of the new state in one compiled call; the
    parameters come as :func:`ptetc_fdm.aircraft.model.params_array` (a NamedTuple argument
    costs microseconds per call to type-check)."""
    x_new = rk4_step(params_from_array(p_arr), j_inv, x, dt, thrust, surfaces, d_v, d_w)
    return x_new, observe_state(x_new)


def _f64(a):
    return a if isinstance(a, np.ndarray) and a.dtype == np.float64 else np.asarray(a, dtype=np.float64)


class AnalyticPlant(Plant):
    """N UAVs of eq. (1) integrated together with RK4."""

    input_delay_steps = 0

    def __init__(self, params: AircraftParams, n_uav: int, dt: float):
        self.params = params
        self.n_uav = n_uav
        self.dt = float(dt)
        self.j_inv = np.linalg.inv(inertia(params))
        self._p = params_array(params)
        self.x = np.zeros((n_uav, 12))

    def reset(self, x0, thrust, surfaces):
        self.x = np.array(x0, dtype=float).reshape(self.n_uav, 12)
        return observe(self.x)

    def step(self, thrust, surfaces, d_v, d_w):
        self.x, obs = advance(self._p, self.j_inv, self.x, self.dt, _f64(thrust), _f64(surfaces),
                              _f64(d_v), _f64(d_w))
        return obs
