"""Eq. (66): the prescribed-time command filter."""

import numpy as np
import pytest

from ptetc_fdm.control.filters import filter_rate, filter_step, settling_time, sig


def test_sig():
    np.testing.assert_allclose(sig(np.array([-4.0, 0.0, 4.0]), 0.5), [-2.0, 0.0, 2.0])


@pytest.mark.parametrize("e0", [0.01, 1.0, 30.0, -5.0])
def test_reaches_constant_input_within_tf(e0):
    mu, tf, dt = 0.13, 1.0, 1e-4
    xi = np.array([e0])
    w = np.zeros(1)
    tol = 1e-6
    t, reached = 0.0, None
    while t < tf:
        w, _ = filter_step(xi, w, mu, tf, dt)
        t += dt
        if reached is None and abs(xi[0] - w[0]) < tol:
            reached = t
    assert reached is not None and reached <= tf / 2
    # exact time from e0 to tol: T(e0) - T(tol), T(e) = (Tf / pi) atan(|e|^mu) < Tf / 2
    assert reached == pytest.approx(settling_time(e0, mu, tf) - settling_time(tol, mu, tf), abs=0.01)
    assert abs(xi[0] - w[0]) < tol


def test_rate_sign_and_zero():
    r = filter_rate(np.array([1.0, -1.0, 0.5]), np.array([0.0, 0.0, 0.5]), 0.13, 1.0)
    assert r[0] > 0 > r[1] and r[2] == 0.0
    assert r[0] == pytest.approx(2 * np.pi / 0.13)
