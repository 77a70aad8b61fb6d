"""Eq. (11)-(12): the state transition and its derivative."""

import numpy as np
import pytest

from ptetc_fdm.control.transform import band_margin, in_band, transition


def _bands(t):
    m1 = 2.0 + np.sin(t)
    m2 = 3.0 + 0.5 * np.cos(2 * t)
    return m1, m2, np.cos(t), -np.sin(2 * t)


def test_zero_at_origin_and_sign():
    phi, p, q = transition(np.array([0.0, 0.5, -0.5]), 1.0, 2.0, 0.0, 0.0)
    assert phi[0] == 0.0 and phi[1] > 0 > phi[2]
    assert p[0] == pytest.approx(1.0 / 2.0)        # 1 / (m1 m2) at x = 0
    assert np.all(q == 0.0)


def test_derivative_matches_finite_difference():
    """Phi_dot = p x_dot + q for x(t), m1(t), m2(t) all moving (eq. 12, sign of q restored)."""
    t = np.linspace(0.0, 6.0, 25)
    x = lambda s: 0.8 * np.sin(1.3 * s) + 0.2          # stays inside (-m1, m2)
    xd = lambda s: 0.8 * 1.3 * np.cos(1.3 * s)
    h = 1e-6
    m1, m2, m1d, m2d = _bands(t)
    assert np.all(in_band(x(t), m1, m2))
    _, p, q = transition(x(t), m1, m2, m1d, m2d)
    fp = transition(x(t + h), *_bands(t + h))[0]
    fm = transition(x(t - h), *_bands(t - h))[0]
    np.testing.assert_allclose(p * xd(t) + q, (fp - fm) / (2 * h), rtol=1e-6, atol=1e-8)


def test_p_is_partial_derivative():
    x = np.linspace(-1.9, 2.9, 31)
    h = 1e-7
    _, p, _ = transition(x, 2.0, 3.0, 0.0, 0.0)
    num = (transition(x + h, 2.0, 3.0, 0, 0)[0] - transition(x - h, 2.0, 3.0, 0, 0)[0]) / (2 * h)
    np.testing.assert_allclose(p, num, rtol=1e-5)


def test_barrier_and_domain():
    phi_hi = transition(np.array([3.0 - 1e-9]), 2.0, 3.0, 0.0, 0.0)[0]
    phi_lo = transition(np.array([-2.0 + 1e-9]), 2.0, 3.0, 0.0, 0.0)[0]
    assert phi_hi[0] > 1e7 and phi_lo[0] < -1e7
    x = np.array([-2.0, -1.99, 0.0, 2.99, 3.0])
    assert in_band(x, 2.0, 3.0).tolist() == [False, True, True, True, False]
    np.testing.assert_allclose(band_margin(x, 2.0, 3.0), [0.0, 0.01, 2.0, 0.01, 0.0], atol=1e-12)
