"""The state-transition function of eq. (11)-(12) (Section 3.1).

A signal x that must stay in the open band (-m1(t), m2(t)), m1, m2 > 0, is
mapped to

    Phi(x) = x / ((m1 + x)(m2 - x))                                  (11)

which is zero at x = 0 and grows without bound at either edge, so keeping
Phi bounded keeps x inside the band. Its time derivative is
Phi_dot = p x_dot + q with                                           (12)

    p = (m1 m2 + x^2) / ((m1 + x)^2 (m2 - x)^2)
    q = -x [m1_dot m2 + m1 m2_dot + (m2_dot - m1_dot) x] / ((m1 + x)^2 (m2 - x)^2)

(the minus sign of q was lost in the extracted text; differentiating (11)
restores it). Everything is elementwise on numbers or arrays of any common shape,
compiled with numba (:func:`ptetc_fdm.jit.kernel`).
"""

from __future__ import annotations

import numpy as np

from ptetc_fdm.jit import kernel


@kernel
def transition(x, m1, m2, m1_dot, m2_dot):
    """Eq. (11)-(12): Phi(x), p = dPhi/dx and q = dPhi/dt at fixed x.

    Parameters
    ----------
    x : ndarray
        The constrained signal (here a consensus error, eq. 23 and 28).
    m1, m2 : ndarray
        Lower and upper band distances, x must satisfy -m1 < x < m2.
    m1_dot, m2_dot : ndarray
        Their time derivatives.

    Returns
    -------
    phi, p, q : ndarray
        Phi of eq. (11) and p, q of eq. (12), so that Phi_dot = p x_dot + q.
        Only meaningful inside the band; check :func:`in_band` first.
    """
    lo = m1 + x
    hi = m2 - x
    den = (lo * hi) ** 2
    phi = x / (lo * hi)
    p = (m1 * m2 + x * x) / den
    q = -x * (m1_dot * m2 + m1 * m2_dot + (m2_dot - m1_dot) * x) / den
    return phi, p, q


@kernel
def band_margin(x, m1, m2):
    """Signed distance to the nearer band edge, min(x + m1, m2 - x): > 0 inside."""
    return np.minimum(x + m1, m2 - x)


@kernel
def in_band(x, m1, m2):
    """True where -m1 < x < m2 (the domain of eq. 11)."""
    return (x > -m1) & (x < m2)
