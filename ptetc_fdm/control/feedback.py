"""The prescribed-time feedback of the law (eq. 33, 61, 65) and its sampled-data cap."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.control.filters import sig_pair
from ptetc_fdm.jit import kernel

@kernel
def pt_feedback(x, k_a, k_b, mu, tc, c_b):
    """pi/(mu Tc) (k_a sig^(1-mu)(x) + c_b k_b sig^(1+mu)(x)): the feedback of eq. (34),
    (61) and (65) (c_b = 1 in 34, 3^(mu/2) in 61 and 65). Elementwise (numbers or arrays);
    the two powers come from one logarithm (:func:`ptetc_fdm.control.filters.sig_pair`)."""
    lo, hi = sig_pair(x, 1.0 - mu, 1.0 + mu)
    return (np.pi / (mu * tc)) * (k_a * lo + c_b * k_b * hi)

@kernel
def lemma2_factor(mu):
    """3^(mu/2): the factor of k_b in the feedback of eq. (61) and (65) (Lemma 2, n = 3)."""
    return 3.0 ** (0.5 * mu)

@kernel
def capped_feedback(fb, x, cap_rate):
    """Sampled-data gain cap (an implementation choice, off when cap_rate = 0):
    |fb| <= cap_rate |x| elementwise.

    fb is a prescribed-time feedback of x (same sign). Its gain |fb / x| grows
    without bound as x -> 0 (sig^(1-mu)); under sampling with step dt the loop
    overshoots once the gain exceeds ~1/dt and chatters (twice as easily with one
    step of input delay). The cap makes the feedback linear with gain cap_rate
    = rho / dt near zero and leaves it unchanged where its gain is lower; the
    continuous-time law is recovered as dt -> 0.

    (Written sign(fb) min(|fb|, cap_rate |x|): equal to fb where the cap does not
    act, and valid for numbers as well as arrays.)
    """
    if cap_rate <= 0.0:
        return fb
    return np.sign(fb) * np.minimum(np.abs(fb), cap_rate * np.abs(x))
