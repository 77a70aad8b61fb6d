"""The paper's UAV model, eq. (1)-(8), vectorised over N UAVs.

Every function takes arrays shaped (N,) or (N, 3) and an AircraftParams, and
is compiled with numba (:func:`ptetc_fdm.jit.kernel`), so the same code is the
analytic plant, the controller's nominal model and the reference for the
JSBSim cross-check. Angles in rad, rates in rad/s, SI throughout.

The bodies loop over the UAVs and call one per-UAV function per equation
(``_r1``, ``_r2``, ...): compiled, a loop over scalars allocates nothing but
the result, where whole-array expressions on (N,) columns would allocate a
temporary for every operation. With ``NUMBA_DISABLE_JIT=1`` the same code runs
as plain Python (slowly).

State layout (N, 12): x y z (NED, m), u v w (body, m/s), phi theta psi (rad),
p q r (body, rad/s).
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.jit import as_python, kernel

STATE_NAMES = (
    "x_m", "y_m", "z_m", "u_mps", "v_mps", "w_mps",
    "phi_rad", "theta_rad", "psi_rad", "p_radps", "q_radps", "r_radps",
)
#: Columns that plants report besides the 12 states.
AIR_NAMES = ("V_mps", "alpha_rad", "beta_rad")
POS, VEL, ATT, RATE = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)

if len(AircraftParams._fields) != 42:      # params_from_array lists the fields
    raise ImportError("AircraftParams changed: update model.params_from_array")


def params_array(p: AircraftParams) -> np.ndarray:
    """AircraftParams as a float array (what compiled per-step calls take: a
    NamedTuple argument costs microseconds to type-check at every call)."""
    return np.array(p, dtype=np.float64)


@kernel
def params_from_array(a) -> AircraftParams:
    """The inverse of :func:`params_array` (inside compiled code: 42 loads)."""
    return AircraftParams(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9],
                          a[10], a[11], a[12], a[13], a[14], a[15], a[16], a[17], a[18],
                          a[19], a[20], a[21], a[22], a[23], a[24], a[25], a[26], a[27],
                          a[28], a[29], a[30], a[31], a[32], a[33], a[34], a[35], a[36],
                          a[37], a[38], a[39], a[40], a[41])


# ---------------------------------------------------------------- one UAV (scalars)
@kernel
def _r1(phi, theta, psi):
    """R1 of eq. (2) for one UAV, row by row (9 values)."""
    return _r1_cs(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi))


@kernel
def _r1_cs(cf, sf, ct, st, cp, sp):
    """R1 from the cosines and sines of roll, pitch and yaw."""
    return (cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * st * cf,
            sp * ct, cp * cf + sp * st * sf, -cp * sf + sp * st * cf,
            -st, ct * sf, ct * cf)


@kernel
def _r2(phi, theta):
    """R2 of eq. (3) for one UAV, row by row."""
    return _r2_cs(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta))


@kernel
def _r2_cs(cf, sf, ct, st):
    """R2 from the cosines and sines of roll and pitch."""
    return (1.0, 0.0, -st,
            0.0, cf, sf * ct,
            0.0, -sf, cf * ct)


@kernel
def _r2_inv(phi, theta):
    """R2^-1 for one UAV, row by row."""
    return _r2_inv_cs(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta))


@kernel
def _r2_inv_cs(cf, sf, ct, st):
    """R2^-1 from the cosines and sines of roll and pitch (tan(theta) = st / ct)."""
    tt = st / ct
    return (1.0, sf * tt, cf * tt,
            0.0, cf, -sf,
            0.0, sf / ct, cf / ct)


@kernel
def _gravity_body(cf, sf, ct, st, g):
    """R1^T [0, 0, g]: gravity in body axes (the third row of R1 times g)."""
    return -st * g, ct * sf * g, ct * cf * g


@kernel
def _r3t(alpha, beta):
    """R3^T of eq. (6) for one UAV, row by row."""
    ca, sa = np.cos(alpha), np.sin(alpha)
    cb, sb = np.cos(beta), np.sin(beta)
    return (ca * cb, -ca * sb, -sa,
            sb, cb, 0.0,
            sa * cb, -sa * sb, ca)


@kernel
def _r3t_from_velocity(u, v, w, speed, alpha, beta):
    """R3^T of eq. (6) from the body velocity itself: cos(alpha) = u / sqrt(u^2 + w^2),
    sin(alpha) = w / sqrt(u^2 + w^2), cos(beta) = sqrt(u^2 + w^2) / V, sin(beta) = v / V
    (alpha = atan2(w, u), beta = asin(v / V): the same matrix as _r3t(alpha, beta) to
    round-off, without four trigonometric calls). Falls back to _r3t when u = w = 0."""
    q = np.sqrt(u * u + w * w)
    if not q > 0.0:
        return _r3t(alpha, beta)
    ca, sa = u / q, w / q
    cb, sb = q / speed, v / speed
    return (ca * cb, -ca * sb, -sa,
            sb, cb, 0.0,
            sa * cb, -sa * sb, ca)


@kernel
def _mv(m, x0, x1, x2):
    """m @ x for a row-by-row 3x3 tuple m."""
    return (m[0] * x0 + m[1] * x1 + m[2] * x2,
            m[3] * x0 + m[4] * x1 + m[5] * x2,
            m[6] * x0 + m[7] * x1 + m[8] * x2)


@kernel
def _mtv(m, x0, x1, x2):
    """m^T @ x for a row-by-row 3x3 tuple m."""
    return (m[0] * x0 + m[3] * x1 + m[6] * x2,
            m[1] * x0 + m[4] * x1 + m[7] * x2,
            m[2] * x0 + m[5] * x1 + m[8] * x2)


@kernel
def _cross(a0, a1, a2, b0, b1, b2):
    """a x b for one pair of 3-vectors."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@kernel
def _air(u, v, w):
    """V, alpha, beta of one body velocity."""
    speed = np.sqrt(u ** 2 + v ** 2 + w ** 2)
    return speed, np.arctan2(w, u), np.arcsin(v / speed)


@kernel
def _rate_factors(p: AircraftParams, speed):
    """Multipliers of p, r and of q in the rate terms: 1 (Table 1 units) or b/2V, cbar/2V."""
    if p.nondim_rates > 0.5:
        return p.b / (2.0 * speed), p.cbar / (2.0 * speed)
    return 1.0, 1.0


@kernel
def _moment_coefficients(p: AircraftParams, speed, alpha, beta, rp, rq, rr):
    """C_l, C_m, C_n of eq. (8) for one UAV, without the control part (that is C delta, eq. 5)."""
    f_lat, f_lon = _rate_factors(p, speed)
    pr, qr, rr = rp * f_lat, rq * f_lon, rr * f_lat
    c_l = p.Cl0 + p.Clbeta * beta + p.Clp * pr + p.Clr * rr
    c_m = p.Cm0 + p.Cmalpha * alpha + p.Cmq * qr
    c_n = p.Cn0 + p.Cnbeta * beta + p.Cnp * pr + p.Cnr * rr
    return c_l, c_m, c_n


@kernel
def _aero_force(p: AircraftParams, speed, alpha, beta):
    """aero_force for one UAV."""
    return _aero_force_r3t(p, speed, alpha, beta, _r3t(alpha, beta))


@kernel
def _aero_force_r3t(p: AircraftParams, speed, alpha, beta, r3t):
    """aero_force for one UAV, given its R3^T (a 9-tuple)."""
    cd, cy, cl = aero_force_coefficients(p, alpha, beta)
    qs = dynamic_pressure(p, speed) * p.S
    return _mv(r3t, -cd * qs, cy * qs, -cl * qs)


@kernel
def _force_increments(p: AircraftParams, speed, rp, rq, rr, da, de, dr):
    """The optional derivatives' parts of C_D, C_Y, C_L (rates and surfaces; 0 for Table 1):
    CD_q q' + CD_de de, CY_p p' + CY_r r' + CY_da da + CY_dr dr, CL_q q' + CL_de de."""
    f_lat, f_lon = _rate_factors(p, speed)
    pr, qr, rr = rp * f_lat, rq * f_lon, rr * f_lat
    cd = p.CD_q * qr + p.CD_de * de
    cy = p.CY_p * pr + p.CY_r * rr + p.CY_da * da + p.CY_dr * dr
    cl = p.CL_q * qr + p.CL_de * de
    return cd, cy, cl


@kernel
def _control_force(p: AircraftParams, speed, r3t, rp, rq, rr, da, de, dr):
    """qbar S R3^T [-dC_D, dC_Y, -dC_L] of :func:`_force_increments`: body force (N)."""
    cd, cy, cl = _force_increments(p, speed, rp, rq, rr, da, de, dr)
    qs = dynamic_pressure(p, speed) * p.S
    return _mv(r3t, -cd * qs, cy * qs, -cl * qs)


@kernel
def _aero_moment(p: AircraftParams, speed, alpha, beta, rp, rq, rr):
    """aero_moment for one UAV."""
    c_l, c_m, c_n = _moment_coefficients(p, speed, alpha, beta, rp, rq, rr)
    qs = dynamic_pressure(p, speed) * p.S
    return qs * p.b * c_l, qs * p.cbar * c_m, qs * p.b * c_n


@kernel
def _control_matrix(p: AircraftParams, speed):
    """C of eq. (5) for one UAV, row by row."""
    qs = dynamic_pressure(p, speed) * p.S
    return (qs * p.b * p.Cl_da, 0.0, qs * p.b * p.Cl_dr,
            0.0, qs * p.cbar * p.Cm_de, 0.0,
            qs * p.b * p.Cn_da, 0.0, qs * p.b * p.Cn_dr)


@kernel
def _inertia(p: AircraftParams):
    """J of eq. (4), row by row."""
    return (p.Jx, 0.0, -p.Jxz,
            0.0, p.Jy, 0.0,
            -p.Jxz, 0.0, p.Jz)


@kernel(inline=True)
def _mat9(a):
    """A (3, 3) array as a row-by-row 9-tuple."""
    return (a[0, 0], a[0, 1], a[0, 2], a[1, 0], a[1, 1], a[1, 2], a[2, 0], a[2, 1], a[2, 2])


@kernel(inline=True)
def _store3x3(out, i, m):
    """out[i] = m (a row-by-row tuple)."""
    for a in range(3):
        for b in range(3):
            out[i, a, b] = m[3 * a + b]


# ---------------------------------------------------------------- N UAVs
@kernel
def body_to_ned(att: np.ndarray) -> np.ndarray:
    """R1(phi): the ZYX body-to-NED rotation of eq. (2), shape (N, 3, 3)."""
    n = att.shape[0]
    r = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(r, i, _r1(att[i, 0], att[i, 1], att[i, 2]))
    return r


@kernel
def euler_rate_matrix(att: np.ndarray) -> np.ndarray:
    """R2(phi) of eq. (3), with w = R2 phi_dot; shape (N, 3, 3)."""
    n = att.shape[0]
    r = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(r, i, _r2(att[i, 0], att[i, 1]))
    return r


@kernel
def euler_rate_matrix_inv(att: np.ndarray) -> np.ndarray:
    """R2(phi)^-1, so that phi_dot = R2^-1 w (eq. 1); singular at theta = +-90 deg."""
    n = att.shape[0]
    r = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(r, i, _r2_inv(att[i, 0], att[i, 1]))
    return r


@kernel
def matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Batched a @ x for a (N, 3, 3) and x (N, 3)."""
    y = np.empty(x.shape)
    for i in range(x.shape[0]):
        for k in range(3):
            y[i, k] = a[i, k, 0] * x[i, 0] + a[i, k, 1] * x[i, 1] + a[i, k, 2] * x[i, 2]
    return y


@kernel
def matTvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Batched a^T @ x for a (N, 3, 3) and x (N, 3)."""
    y = np.empty(x.shape)
    for i in range(x.shape[0]):
        for k in range(3):
            y[i, k] = a[i, 0, k] * x[i, 0] + a[i, 1, k] * x[i, 1] + a[i, 2, k] * x[i, 2]
    return y


@kernel
def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b for (N, 3) arrays."""
    c = np.empty(a.shape)
    for i in range(a.shape[0]):
        c[i, 0], c[i, 1], c[i, 2] = _cross(a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2])
    return c


@kernel
def air_data(vel: np.ndarray):
    """V = |v|, alpha = atan2(w, u), beta = asin(v / V) (below eq. 6); each (N,)."""
    n = vel.shape[0]
    speed, alpha, beta = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        speed[i], alpha[i], beta[i] = _air(vel[i, 0], vel[i, 1], vel[i, 2])
    return speed, alpha, beta


def inertia(p: AircraftParams) -> np.ndarray:
    """J of eq. (4): products of inertia enter negated, J13 = J31 = -Jxz (set-up work,
    run as Python: :func:`ptetc_fdm.jit.as_python`)."""
    return np.array(as_python(_inertia)(p), dtype=np.float64).reshape(3, 3)


@kernel
def dynamic_pressure(p: AircraftParams, speed):
    """qbar = rho V^2 / 2 (Pa), elementwise (speed a number or an array)."""
    return 0.5 * p.rho * speed**2


@kernel
def aero_force_coefficients(p: AircraftParams, alpha, beta):
    """C_D, C_Y, C_L of eq. (6) from Table 1: CD0, CYbeta beta, CL0 + CLalpha alpha
    (elementwise: numbers or arrays), with the optional CD_alpha alpha and CY0 when the
    aircraft has optional derivatives (``force_terms``)."""
    cd = p.CD0 + 0.0 * alpha
    cy = p.CYbeta * beta
    cl = p.CL0 + p.CLalpha * alpha
    if p.force_terms > 0.5:
        cd = cd + p.CD_alpha * alpha
        cy = cy + p.CY0
    return cd, cy, cl


@kernel
def aero_force(p: AircraftParams, speed, alpha, beta) -> np.ndarray:
    """F = qbar S R3^T [-C_D, C_Y, -C_L] of eq. (6): body-axis aerodynamic force (N), (N, 3)."""
    n = speed.shape[0]
    f = np.empty((n, 3))
    for i in range(n):
        f[i, 0], f[i, 1], f[i, 2] = _aero_force(p, speed[i], alpha[i], beta[i])
    return f


@kernel
def aero_moment(p: AircraftParams, speed, alpha, beta, rates) -> np.ndarray:
    """N = qbar S [b C_l, cbar C_m, b C_n] of eq. (8): body moment without controls (N m), (N, 3)."""
    n = speed.shape[0]
    mom = np.empty((n, 3))
    for i in range(n):
        mom[i, 0], mom[i, 1], mom[i, 2] = _aero_moment(p, speed[i], alpha[i], beta[i], rates[i, 0],
                                                       rates[i, 1], rates[i, 2])
    return mom


@kernel
def control_matrix(p: AircraftParams, speed: np.ndarray) -> np.ndarray:
    """C of eq. (5), columns (aileron, elevator, rudder): moment per rad of surface, (N, 3, 3)."""
    n = speed.shape[0]
    c = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(c, i, _control_matrix(p, speed[i]))
    return c


@kernel(inline=True)
def _air_relative(r1, u, v, w, air, a, i):
    """The air-relative body velocity v - R1^T w_wind of UAV i, the wind (NED) in air[a, i, :3]
    (with no wind the subtraction of zeros leaves u, v, w bit for bit)."""
    bx, by, bz = _mtv(r1, air[a, i, 0], air[a, i, 1], air[a, i, 2])
    return u - bx, v - by, w - bz


@kernel(inline=True)
def _xdot_row(p: AircraftParams, ji, jm, src, r, i, thrust, surfaces, d_v, d_w, air, a, out, o):
    """Eq. (1) for UAV i in state src[r] (12,): writes out[o] (12,) = x_dot for its inputs
    thrust[i], surfaces[i], d_v[i], d_w[i]; ji, jm are J^-1 and J as 9-tuples. The
    aerodynamics see the air: air[a, i] = (wind N, E, D in m/s, turbulent body rates
    p, q, r in rad/s), so V, alpha, beta come from v - R1^T w_wind and the aerodynamic
    rates are the body rates minus the turbulent ones (docs/wind.md). (Rows by index, not
    as views: a view costs two atomic reference-count updates.)"""
    u, v, w = src[r, 3], src[r, 4], src[r, 5]
    phi, theta, psi = src[r, 6], src[r, 7], src[r, 8]
    rp, rq, rr = src[r, 9], src[r, 10], src[r, 11]
    cf, sf, ct, st = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta)
    r1 = _r1_cs(cf, sf, ct, st, np.cos(psi), np.sin(psi))
    out[o, 0], out[o, 1], out[o, 2] = _mv(r1, u, v, w)

    ua, va, wa = _air_relative(r1, u, v, w, air, a, i)
    speed, alpha, beta = _air(ua, va, wa)
    r3t = _r3t_from_velocity(ua, va, wa, speed, alpha, beta)
    fx, fy, fz = _aero_force_r3t(p, speed, alpha, beta, r3t)
    if p.force_terms > 0.5:     # (a branch: Table 1's arithmetic stays bit for bit)
        ex, ey, ez = _control_force(p, speed, r3t, rp - air[a, i, 3], rq - air[a, i, 4], rr - air[a, i, 5],
                                    surfaces[i, 0], surfaces[i, 1], surfaces[i, 2])
        fx += ex
        fy += ey
        fz += ez
    fx += thrust[i]
    cx, cy, cz = _cross(rp, rq, rr, u, v, w)
    gx, gy, gz = _mtv(r1, 0.0, 0.0, p.g)
    out[o, 3] = -cx + gx + fx / p.m + d_v[i, 0]
    out[o, 4] = -cy + gy + fy / p.m + d_v[i, 1]
    out[o, 5] = -cz + gz + fz / p.m + d_v[i, 2]

    out[o, 6], out[o, 7], out[o, 8] = _mv(_r2_inv_cs(cf, sf, ct, st), rp, rq, rr)

    jw0, jw1, jw2 = _mv(jm, rp, rq, rr)
    gyr0, gyr1, gyr2 = _cross(rp, rq, rr, jw0, jw1, jw2)
    a0, a1, a2 = _aero_moment(p, speed, alpha, beta, rp - air[a, i, 3], rq - air[a, i, 4],
                              rr - air[a, i, 5])
    c0, c1, c2 = _mv(_control_matrix(p, speed), surfaces[i, 0], surfaces[i, 1], surfaces[i, 2])
    m0, m1, m2 = -gyr0 + a0 + c0, -gyr1 + a1 + c1, -gyr2 + a2 + c2
    o0, o1, o2 = _mv(ji, m0, m1, m2)
    out[o, 9] = o0 + d_w[i, 0]
    out[o, 10] = o1 + d_w[i, 1]
    out[o, 11] = o2 + d_w[i, 2]


@kernel
def state_derivative(p: AircraftParams, j_inv: np.ndarray, x: np.ndarray, thrust: np.ndarray,
                     surfaces: np.ndarray, d_v: np.ndarray, d_w: np.ndarray) -> np.ndarray:
    """Eq. (1): time derivative of the (N, 12) state for thrust (N,), surfaces (N, 3),
    disturbances d_v (N, 3) in m/s^2 and d_w (N, 3) in rad/s^2."""
    xdot = np.empty(x.shape)
    ji, jm = _mat9(j_inv), _inertia(p)
    still = np.zeros((1, x.shape[0], 6))
    for i in range(x.shape[0]):
        _xdot_row(p, ji, jm, x, i, i, thrust, surfaces, d_v, d_w, still, 0, xdot, i)
    return xdot
