"""Eq. (1)-(8): rotations, R2, and the aerodynamic build-up against hand computation."""

import math

import numpy as np
import pytest

from ptetc_fdm.aircraft import model
from ptetc_fdm.aircraft.params import load_params

P = load_params()
RNG = np.random.default_rng(1)


def random_attitudes(n=20):
    return np.column_stack([RNG.uniform(-np.pi, np.pi, n), RNG.uniform(-1.3, 1.3, n),
                            RNG.uniform(-np.pi, np.pi, n)])


def skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def test_body_to_ned_is_a_rotation():
    r = model.body_to_ned(random_attitudes())
    for m in r:
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(m) == pytest.approx(1.0)


def test_body_to_ned_elementary_rotations():
    yaw90 = model.body_to_ned(np.array([[0.0, 0.0, np.pi / 2]]))[0]
    np.testing.assert_allclose(yaw90 @ [1, 0, 0], [0, 1, 0], atol=1e-15)  # nose east
    pitch30 = model.body_to_ned(np.array([[0.0, np.radians(30), 0.0]]))[0]
    np.testing.assert_allclose(pitch30 @ [1, 0, 0], [math.cos(math.radians(30)), 0, -0.5], atol=1e-15)
    roll90 = model.body_to_ned(np.array([[np.pi / 2, 0.0, 0.0]]))[0]
    np.testing.assert_allclose(roll90 @ [0, 1, 0], [0, 0, 1], atol=1e-15)  # right wing down


def test_r2_maps_euler_rates_to_body_rates():
    """R1_dot = R1 S(w) with w = R2 phi_dot (finite differences of R1)."""
    att = random_attitudes(10)
    att_dot = RNG.normal(size=att.shape)
    w = model.matvec(model.euler_rate_matrix(att), att_dot)
    h = 1e-6
    r_dot = (model.body_to_ned(att + h * att_dot) - model.body_to_ned(att - h * att_dot)) / (2 * h)
    r = model.body_to_ned(att)
    for i in range(len(att)):
        np.testing.assert_allclose(r_dot[i], r[i] @ skew(w[i]), atol=1e-7)


def test_r2_inverse():
    att = random_attitudes()
    prod = model.euler_rate_matrix(att) @ model.euler_rate_matrix_inv(att)
    np.testing.assert_allclose(prod, np.broadcast_to(np.eye(3), prod.shape), atol=1e-12)


def test_air_data():
    vel = np.array([[40.0, 2.0, 4.0]])
    speed, alpha, beta = model.air_data(vel)
    assert speed[0] == pytest.approx(math.sqrt(1600 + 4 + 16))
    assert alpha[0] == pytest.approx(math.atan2(4.0, 40.0))
    assert beta[0] == pytest.approx(math.asin(2.0 / speed[0]))


# A state with every term non-zero, and the build-up written out by hand.
V, ALPHA, BETA = 40.0, 0.1, 0.05
RATES = np.array([0.2, -0.1, 0.3])
SURF = np.array([0.03, -0.04, 0.02])


def test_aero_force_by_hand():
    qs = 0.5 * 1.29 * V**2 * 1.37
    drag, side, lift = 0.5 * qs, -0.1 * BETA * qs, (0.1 + 0.25 * ALPHA) * qs
    ca, sa, cb, sb = math.cos(ALPHA), math.sin(ALPHA), math.cos(BETA), math.sin(BETA)
    # Stevens & Lewis: body components of drag, side force (right) and lift.
    fx = -drag * ca * cb - side * ca * sb + lift * sa
    fy = -drag * sb + side * cb
    fz = -drag * sa * cb - side * sa * sb - lift * ca
    got = model.aero_force(P, np.array([V]), np.array([ALPHA]), np.array([BETA]))[0]
    np.testing.assert_allclose(got, [fx, fy, fz], rtol=1e-12)


def test_aero_moment_and_control_by_hand():
    qs = 0.5 * 1.29 * V**2 * 1.37
    p, q, r = RATES
    da, de, dr = SURF
    roll = qs * 1.96 * (-0.001 - 0.038 * BETA - 0.213 * p + 0.114 * r - 0.056 * da + 0.014 * dr)
    pitch = qs * 0.76 * (0.022 - 0.473 * ALPHA - 3.449 * q - 0.364 * de)
    yaw = qs * 1.96 * (0.022 + 0.036 * BETA - 0.151 * p - 0.195 * r - 0.036 * da - 0.055 * dr)
    sp = np.array([V])
    got = (model.aero_moment(P, sp, np.array([ALPHA]), np.array([BETA]), RATES[None])
           + model.matvec(model.control_matrix(P, sp), SURF[None]))[0]
    np.testing.assert_allclose(got, [roll, pitch, yaw], rtol=1e-12)


def test_nondimensional_rates_option():
    pn = P._replace(nondim_rates=1.0)
    sp = np.array([V])
    a, b = np.array([ALPHA]), np.array([BETA])
    m_dim = model.aero_moment(P, sp, a, b, RATES[None] * [1.96 / (2 * V), 0.76 / (2 * V), 1.96 / (2 * V)])
    np.testing.assert_allclose(model.aero_moment(pn, sp, a, b, RATES[None]), m_dim, rtol=1e-12)


def test_inertia_sign():
    j = model.inertia(P)
    assert j[0, 2] == j[2, 0] == -0.59
    assert (j[0, 0], j[1, 1], j[2, 2]) == (1.607, 7.51, 7.18)


def test_state_derivative_gravity_and_kinematics():
    """Level flight, no aero (rho = 0): w_dot = g, position rate = velocity."""
    p0 = P._replace(rho=0.0)
    x = np.zeros((1, 12))
    x[0, 3] = 30.0
    xdot = model.state_derivative(p0, np.linalg.inv(model.inertia(p0)), x, np.array([20.64]),
                                  np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)))[0]
    np.testing.assert_allclose(xdot[:3], [30.0, 0, 0])
    np.testing.assert_allclose(xdot[3:6], [1.0, 0, 9.8])  # thrust / m = 1 m/s^2
    np.testing.assert_allclose(xdot[6:], 0.0)


def test_gyroscopic_term():
    """J w_dot = -w x (J w) with no aero: checked against the expanded Euler equations."""
    p0 = P._replace(rho=0.0)
    jm = model.inertia(p0)
    x = np.zeros((1, 12))
    x[0, 3] = 30.0
    x[0, 9:] = [0.5, -0.3, 0.2]
    xdot = model.state_derivative(p0, np.linalg.inv(jm), x, np.zeros(1), np.zeros((1, 3)),
                                  np.zeros((1, 3)), np.zeros((1, 3)))[0]
    w = x[0, 9:]
    np.testing.assert_allclose(jm @ xdot[9:], -np.cross(w, jm @ w), atol=1e-12)
