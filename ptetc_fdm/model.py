"""The paper's UAV model, eq. (1)-(8), vectorised over N UAVs.

Every function takes arrays shaped (N,) or (N, 3) and an AircraftParams, and
is written in the subset of numpy that numba compiles, so the same code is the
analytic plant, the controller's nominal model and the reference for the
JSBSim cross-check. Angles in rad, rates in rad/s, SI throughout.

State layout (N, 12): x y z (NED, m), u v w (body, m/s), phi theta psi (rad),
p q r (body, rad/s).
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft import AircraftParams
from ptetc_fdm.jit import kernel

STATE_NAMES = (
    "x_m", "y_m", "z_m", "u_mps", "v_mps", "w_mps",
    "phi_rad", "theta_rad", "psi_rad", "p_radps", "q_radps", "r_radps",
)
#: Columns that plants report besides the 12 states.
AIR_NAMES = ("V_mps", "alpha_rad", "beta_rad")
POS, VEL, ATT, RATE = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)


@kernel
def body_to_ned(att: np.ndarray) -> np.ndarray:
    """R1(phi): the ZYX body-to-NED rotation of eq. (2), shape (N, 3, 3)."""
    cf, sf = np.cos(att[:, 0]), np.sin(att[:, 0])
    ct, st = np.cos(att[:, 1]), np.sin(att[:, 1])
    cp, sp = np.cos(att[:, 2]), np.sin(att[:, 2])
    r = np.empty((att.shape[0], 3, 3))
    r[:, 0, 0] = cp * ct
    r[:, 0, 1] = -sp * cf + cp * st * sf
    r[:, 0, 2] = sp * sf + cp * st * cf
    r[:, 1, 0] = sp * ct
    r[:, 1, 1] = cp * cf + sp * st * sf
    r[:, 1, 2] = -cp * sf + sp * st * cf
    r[:, 2, 0] = -st
    r[:, 2, 1] = ct * sf
    r[:, 2, 2] = ct * cf
    return r


@kernel
def euler_rate_matrix(att: np.ndarray) -> np.ndarray:
    """R2(phi) of eq. (3), with w = R2 phi_dot; shape (N, 3, 3)."""
    cf, sf = np.cos(att[:, 0]), np.sin(att[:, 0])
    ct, st = np.cos(att[:, 1]), np.sin(att[:, 1])
    r = np.zeros((att.shape[0], 3, 3))
    r[:, 0, 0] = 1.0
    r[:, 0, 2] = -st
    r[:, 1, 1] = cf
    r[:, 1, 2] = sf * ct
    r[:, 2, 1] = -sf
    r[:, 2, 2] = cf * ct
    return r


@kernel
def euler_rate_matrix_inv(att: np.ndarray) -> np.ndarray:
    """R2(phi)^-1, so that phi_dot = R2^-1 w (eq. 1); singular at theta = +-90 deg."""
    cf, sf = np.cos(att[:, 0]), np.sin(att[:, 0])
    ct, tt = np.cos(att[:, 1]), np.tan(att[:, 1])
    r = np.zeros((att.shape[0], 3, 3))
    r[:, 0, 0] = 1.0
    r[:, 0, 1] = sf * tt
    r[:, 0, 2] = cf * tt
    r[:, 1, 1] = cf
    r[:, 1, 2] = -sf
    r[:, 2, 1] = sf / ct
    r[:, 2, 2] = cf / ct
    return r


@kernel
def wind_to_body(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """R3(alpha, beta)^T of eq. (6): wind-axes vectors to body axes, shape (N, 3, 3)."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    cb, sb = np.cos(beta), np.sin(beta)
    r = np.empty((alpha.shape[0], 3, 3))
    r[:, 0, 0] = ca * cb
    r[:, 0, 1] = -ca * sb
    r[:, 0, 2] = -sa
    r[:, 1, 0] = sb
    r[:, 1, 1] = cb
    r[:, 1, 2] = 0.0
    r[:, 2, 0] = sa * cb
    r[:, 2, 1] = -sa * sb
    r[:, 2, 2] = ca
    return r


@kernel
def matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Batched a @ x for a (N, 3, 3) and x (N, 3)."""
    y = np.empty_like(x)
    for k in range(3):
        y[:, k] = a[:, k, 0] * x[:, 0] + a[:, k, 1] * x[:, 1] + a[:, k, 2] * x[:, 2]
    return y


@kernel
def const_matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """a @ x[i] for one (3, 3) matrix a and x (N, 3)."""
    y = np.empty_like(x)
    for k in range(3):
        y[:, k] = a[k, 0] * x[:, 0] + a[k, 1] * x[:, 1] + a[k, 2] * x[:, 2]
    return y


@kernel
def matTvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Batched a^T @ x for a (N, 3, 3) and x (N, 3)."""
    y = np.empty_like(x)
    for k in range(3):
        y[:, k] = a[:, 0, k] * x[:, 0] + a[:, 1, k] * x[:, 1] + a[:, 2, k] * x[:, 2]
    return y


@kernel
def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b for (N, 3) arrays."""
    c = np.empty_like(a)
    c[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    c[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    c[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return c


@kernel
def air_data(vel: np.ndarray):
    """V = |v|, alpha = atan2(w, u), beta = asin(v / V) (below eq. 6); each (N,)."""
    speed = np.sqrt(vel[:, 0] ** 2 + vel[:, 1] ** 2 + vel[:, 2] ** 2)
    alpha = np.arctan2(vel[:, 2], vel[:, 0])
    beta = np.arcsin(vel[:, 1] / speed)
    return speed, alpha, beta

@kernel
def inertia(p: AircraftParams) -> np.ndarray:
    """J of eq. (4): products of inertia enter negated, J13 = J31 = -Jxz."""
    j = np.zeros((3, 3))
    j[0, 0], j[1, 1], j[2, 2] = p.Jx, p.Jy, p.Jz
    j[0, 2] = j[2, 0] = -p.Jxz
    return j


@kernel
def dynamic_pressure(p: AircraftParams, speed: np.ndarray) -> np.ndarray:
    """qbar = rho V^2 / 2 (Pa)."""
    return 0.5 * p.rho * speed**2


@kernel
def rate_factors(p: AircraftParams, speed: np.ndarray):
    """Multipliers of p, r and of q in the rate terms: 1 (Table 1 units) or b/2V, cbar/2V."""
    if p.nondim_rates > 0.5:
        return p.b / (2.0 * speed), p.cbar / (2.0 * speed)
    one = np.ones_like(speed)
    return one, one


@kernel
def aero_force_coefficients(p: AircraftParams, alpha: np.ndarray, beta: np.ndarray):
    """C_D, C_Y, C_L of eq. (6) from Table 1: CD0, CYbeta beta, CL0 + CLalpha alpha."""
    cd = p.CD0 + 0.0 * alpha
    cy = p.CYbeta * beta
    cl = p.CL0 + p.CLalpha * alpha
    return cd, cy, cl


@kernel
def aero_moment_coefficients(p: AircraftParams, speed, alpha, beta, rates):
    """C_l, C_m, C_n of eq. (8) without the control part (that is C delta, eq. 5)."""
    f_lat, f_lon = rate_factors(p, speed)
    pr, qr, rr = rates[:, 0] * f_lat, rates[:, 1] * f_lon, rates[:, 2] * f_lat
    c_l = p.Cl0 + p.Clbeta * beta + p.Clp * pr + p.Clr * rr
    c_m = p.Cm0 + p.Cmalpha * alpha + p.Cmq * qr
    c_n = p.Cn0 + p.Cnbeta * beta + p.Cnp * pr + p.Cnr * rr
    return c_l, c_m, c_n


@kernel
def aero_force(p: AircraftParams, speed, alpha, beta) -> np.ndarray:
    """F = qbar S R3^T [-C_D, C_Y, -C_L] of eq. (6): body-axis aerodynamic force (N), (N, 3)."""
    cd, cy, cl = aero_force_coefficients(p, alpha, beta)
    qs = dynamic_pressure(p, speed) * p.S
    wind = np.empty((speed.shape[0], 3))
    wind[:, 0] = -cd * qs
    wind[:, 1] = cy * qs
    wind[:, 2] = -cl * qs
    return matvec(wind_to_body(alpha, beta), wind)


@kernel
def aero_moment(p: AircraftParams, speed, alpha, beta, rates) -> np.ndarray:
    """N = qbar S [b C_l, cbar C_m, b C_n] of eq. (8): body moment without controls (N m), (N, 3)."""
    c_l, c_m, c_n = aero_moment_coefficients(p, speed, alpha, beta, rates)
    qs = dynamic_pressure(p, speed) * p.S
    mom = np.empty((speed.shape[0], 3))
    mom[:, 0] = qs * p.b * c_l
    mom[:, 1] = qs * p.cbar * c_m
    mom[:, 2] = qs * p.b * c_n
    return mom


@kernel
def control_matrix(p: AircraftParams, speed: np.ndarray) -> np.ndarray:
    """C of eq. (5), columns (aileron, elevator, rudder): moment per rad of surface, (N, 3, 3)."""
    qs = dynamic_pressure(p, speed) * p.S
    c = np.zeros((speed.shape[0], 3, 3))
    c[:, 0, 0] = qs * p.b * p.Cl_da
    c[:, 0, 2] = qs * p.b * p.Cl_dr
    c[:, 1, 1] = qs * p.cbar * p.Cm_de
    c[:, 2, 0] = qs * p.b * p.Cn_da
    c[:, 2, 2] = qs * p.b * p.Cn_dr
    return c


@kernel
def state_derivative(p: AircraftParams, j_inv: np.ndarray, x: np.ndarray, thrust: np.ndarray,
                     surfaces: np.ndarray, d_v: np.ndarray, d_w: np.ndarray) -> np.ndarray:
    """Eq. (1): time derivative of the (N, 12) state for thrust (N,), surfaces (N, 3),
    disturbances d_v (N, 3) in m/s^2 and d_w (N, 3) in rad/s^2."""
    vel, att, w = x[:, 3:6], x[:, 6:9], x[:, 9:12]
    speed, alpha, beta = air_data(vel)
    r1 = body_to_ned(att)
    xdot = np.empty_like(x)
    xdot[:, 0:3] = matvec(r1, vel)

    grav = np.zeros_like(vel)
    grav[:, 2] = p.g
    force = aero_force(p, speed, alpha, beta)
    force[:, 0] += thrust
    xdot[:, 3:6] = -cross(w, vel) + matTvec(r1, grav) + force / p.m + d_v

    xdot[:, 6:9] = matvec(euler_rate_matrix_inv(att), w)

    jw = const_matvec(inertia(p), w)
    moment = -cross(w, jw) + aero_moment(p, speed, alpha, beta, w) + matvec(control_matrix(p, speed), surfaces)
    xdot[:, 9:12] = const_matvec(j_inv, moment) + d_w
    return xdot
