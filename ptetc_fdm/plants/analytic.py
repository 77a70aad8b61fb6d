"""AnalyticPlant: the paper's eq. (1), fixed-step RK4, constant rho and g."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft import AircraftParams
from ptetc_fdm.jit import kernel
from ptetc_fdm.model import inertia, state_derivative
from ptetc_fdm.plants.base import Plant, observe


@kernel
def rk4_step(p: AircraftParams, j_inv, x, dt, thrust, surfaces, d_v, d_w):
    """One classical Runge-Kutta step of eq. (1), inputs held over the step."""
    k1 = state_derivative(p, j_inv, x, thrust, surfaces, d_v, d_w)
    k2 = state_derivative(p, j_inv, x + 0.5 * dt * k1, thrust, surfaces, d_v, d_w)
    k3 = state_derivative(p, j_inv, x + 0.5 * dt * k2, thrust, surfaces, d_v, d_w)
    k4 = state_derivative(p, j_inv, x + dt * k3, thrust, surfaces, d_v, d_w)
    return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class AnalyticPlant(Plant):
    """N UAVs of eq. (1) integrated together with RK4."""

    input_delay_steps = 0

    def __init__(self, params: AircraftParams, n_uav: int, dt: float):
        self.params = params
        self.n_uav = n_uav
        self.dt = dt
        self.j_inv = np.linalg.inv(inertia(params))
        self.x = np.zeros((n_uav, 12))

    def reset(self, x0, thrust, surfaces):
        self.x = np.array(x0, dtype=float).reshape(self.n_uav, 12)
        return observe(self.x)

    def step(self, thrust, surfaces, d_v, d_w):
        self.x = rk4_step(self.params, self.j_inv, self.x, self.dt, thrust, surfaces, d_v, d_w)
        return observe(self.x)
