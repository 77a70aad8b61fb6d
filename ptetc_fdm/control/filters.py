"""The prescribed-time command filter of eq. (66).

Per axis j, the filter state w_d follows the virtual control xi:

    w_d_dot = pi / (mu Tf) (sig^(1-mu)(xi - w_d) + sig^(1+mu)(xi - w_d))   (66)

sig^a(x) = sign(x) |x|^a. For a constant input the error e = xi - w_d obeys
e_dot = -pi/(mu Tf)(sig^(1-mu)(e) + sig^(1+mu)(e)). Integrating with
s = |e|^mu gives the settling time (mu Tf / pi)(1/mu) atan(|e0|^mu) < Tf / 2
from any start: the filter reaches a constant input within Tf/2 < Tf. w_d_dot is returned, not differentiated, so the rate law
(61) uses the filter's exact derivative.
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.jit import kernel


@kernel
def sig(x, a):
    """sig^a(x) = sign(x) |x|^a, elementwise (a number or an array)."""
    return np.sign(x) * np.abs(x) ** a


@kernel
def sig_pair(x, a, b):
    """(sig^a(x), sig^b(x)) from one logarithm, sign(x) exp(a ln|x|): equal to two
    :func:`sig` calls to round-off (~1e-15 relative) at less than half their cost.
    Zero gives zeros (its logarithm is taken of 1, without a warning)."""
    ax = np.abs(x)
    l = np.log(ax + (ax == 0.0))
    s = np.sign(x)
    return s * np.exp(a * l), s * np.exp(b * l)


@kernel
def filter_rate(xi, w_d, mu, tf):
    """Eq. (66): w_d_dot for virtual control xi and filter state w_d (same shape)."""
    lo, hi = sig_pair(xi - w_d, 1.0 - mu, 1.0 + mu)
    return (np.pi / (mu * tf)) * (lo + hi)


@kernel
def filter_step(xi, w_d, mu, tf, dt):
    """One explicit-Euler step of eq. (66): returns (new w_d, w_d_dot used)."""
    rate = filter_rate(xi, w_d, mu, tf)
    return w_d + dt * rate, rate


def settling_time(e0, mu, tf):
    """Exact settling time of eq. (66) from error e0 for a constant input (< Tf / 2)."""
    return (tf / np.pi) * np.arctan(np.abs(e0) ** mu)
