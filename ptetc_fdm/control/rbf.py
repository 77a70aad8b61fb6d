"""Gaussian radial-basis-function networks (Lemma 7).

The law uses a network only through its basis vector h(Z): the unknown
model errors Delta_v, Delta_w are bounded by lambda h^T h (eq. 42, 72) and
the adaptive gains lambda_hat_v, lambda_hat_w estimate lambda. So a network
here is just centres and widths:

    h_k(Z) = exp(-sum_d ((Z_d - c_kd) / w_d)^2 / 2),  k = 1..M

with one width per input dimension (the inputs have different units).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class RBFNet(NamedTuple):
    """Centres (M, n_in) and per-input widths (n_in,), in the inputs' units."""

    centres: np.ndarray
    widths: np.ndarray


def grid_net(axes, widths) -> RBFNet:
    """A network with a centre at every point of the grid axes[0] x axes[1] x ..."""
    mesh = np.meshgrid(*[np.asarray(a, dtype=float) for a in axes], indexing="ij")
    centres = np.column_stack([m.ravel() for m in mesh])
    widths = np.asarray(widths, dtype=float).reshape(-1)
    if widths.shape[0] != centres.shape[1]:
        raise ValueError(f"{centres.shape[1]} inputs but {widths.shape[0]} widths")
    if np.any(widths <= 0.0):
        raise ValueError("RBF widths must be positive")
    return RBFNet(centres, widths)


def basis(z, centres, widths):
    """h(Z) for inputs z (N, n_in): returns (N, M)."""
    n, m = z.shape[0], centres.shape[0]
    d2 = np.zeros((n, m))
    for k in range(centres.shape[1]):
        diff = (z[:, k:k + 1] - centres[:, k]) / widths[k]
        d2 += diff * diff
    return np.exp(-0.5 * d2)


def energy(z, centres, widths):
    """h(Z)^T h(Z) for inputs z (N, n_in): returns (N,), between 0 and M."""
    h = basis(z, centres, widths)
    return np.sum(h * h, axis=1)


def default_speed_net() -> RBFNet:
    """Speed network (docs/controller.md 2): inputs (V m/s, alpha rad, beta rad), 36 nodes."""
    return grid_net([[20.0, 40.0, 60.0, 80.0], [-0.2, 0.0, 0.2], [-0.1, 0.0, 0.1]],
                    [20.0, 0.2, 0.1])


def default_rate_net() -> RBFNet:
    """Rate network shared by the three axes: inputs (p, q, r) rad/s, 27 nodes."""
    return grid_net([[-1.0, 0.0, 1.0]] * 3, [1.0, 1.0, 1.0])
