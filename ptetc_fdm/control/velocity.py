"""The speed subsystem of the law: eq. (9) speed model, (33)-(35) thrust law and lambda_v."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.aircraft.model import _aero_force_r3t, _gravity_body, _r3t_from_velocity
from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.control.feedback import capped_feedback, pt_feedback
from ptetc_fdm.jit import kernel

@kernel
def _speed_model_1(ac: AircraftParams, u, v, w, phi, theta, psi, speed, alpha, beta):
    """speed_model for one UAV: (gain_T, drift). R1^T g needs only roll and pitch, and
    R3^T comes from the body velocity (ptetc_fdm.aircraft.model._r3t_from_velocity)."""
    g0, g1, g2 = _gravity_body(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), ac.g)
    f0, f1, f2 = _aero_force_r3t(ac, speed, alpha, beta,
                                 _r3t_from_velocity(u, v, w, speed, alpha, beta))
    drift = (u * (g0 + f0 / ac.m) + v * (g1 + f1 / ac.m) + w * (g2 + f2 / ac.m)) / speed
    return u / (ac.m * speed), drift

@kernel
def speed_model(ac: AircraftParams, vel, att, speed, alpha, beta):
    """Eq. (9) without the unknown terms: V_dot = gain_T Tx + drift with
    gain_T = u / (m V) and drift = (v^T / V)(R1^T g + F0 / m). Returns (gain_T, drift), (N,) each."""
    n = vel.shape[0]
    gain, drift = np.empty(n), np.empty(n)
    for i in range(n):
        gain[i], drift[i] = _speed_model_1(ac, vel[i, 0], vel[i, 1], vel[i, 2], att[i, 0],
                                           att[i, 1], att[i, 2], speed[i], alpha[i], beta[i])
    return gain, drift

@kernel
def speed_drift_fv(p_v, q_v, beta_v, drift, feedforward):
    """f_v of eq. (34) (and 38): p beta_v (v^T/V)(R1^T g + F0/m) - p [known e_dot part] + q.

    ``feedforward`` is :func:`consensus_feedforward` of the speeds; with b_i = 1 it is
    beta_v V_d_dot + beta2 sum_j a_ij e_vj_dot, the paper's f_v.
    """
    return p_v * beta_v * drift - p_v * feedforward + q_v

@kernel
def velocity_u1(phi, p, beta_v, lam_v, hh, speed, u_body, mass, f_v, k11, k12, mu, tc,
                varsigma, a1, a2, cap_rate):
    """Intermediate control u1 of eq. (34), signs restored (paper-notes section 4):

        u1 = pi/(mu Tc)(k11 sig^(1-mu)(Phi) + k12 sig^(1+mu)(Phi))
             + (y / Phi) tanh(y / varsigma),     y = Phi^2 p^2 beta^2 lam h^T h / 2
             + Phi p^2 beta^2 / 2
             + tanh(Phi / varsigma) p beta |u| a2 / (m V (1 - a1))
             + f_v

    (y / Phi is computed as Phi p^2 beta^2 lam h^T h / 2: no division.) The first
    line is capped by :func:`capped_feedback` with cap_rate / (1 + a1) (the thrust
    law multiplies u1 by 1 + a1). Elementwise (numbers or arrays).
    """
    pb2 = (p * beta_v) ** 2
    y = 0.5 * phi * phi * pb2 * lam_v * hh
    fb = capped_feedback(pt_feedback(phi, k11, k12, mu, tc, 1.0), phi, cap_rate / (1.0 + a1))
    return (fb
            + 0.5 * phi * pb2 * lam_v * hh * np.tanh(y / varsigma)
            + 0.5 * phi * pb2
            + np.tanh(phi / varsigma) * p * beta_v * np.abs(u_body) * a2 / (mass * speed * (1.0 - a1))
            + f_v)

@kernel
def thrust_law(u1, p, beta_v, speed, u_body, mass, a1):
    """Eq. (33): Tx = -(1 + a1) m V u1 / (p beta_v u), so that p beta_v u Tx / (m V) = -(1 + a1) u1."""
    return -(1.0 + a1) * mass * speed * u1 / (p * beta_v * u_body)

@kernel
def lambda_v_rate(phi, p, beta_v, hh, lam_v, gamma_v, chi_v):
    """Eq. (35): lambda_hat_v_dot = gamma_v Phi^2 p^2 beta^2 h^T h / 2 - chi_v lambda_hat_v."""
    return 0.5 * gamma_v * phi * phi * (p * beta_v) ** 2 * hh - chi_v * lam_v
