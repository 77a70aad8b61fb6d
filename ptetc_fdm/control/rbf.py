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

from ptetc_fdm.jit import kernel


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


@kernel(inline=True)
def _d2(z, i, centres, k, widths):
    """sum_d ((z_id - c_kd) / w_d)^2: the squared scaled distance of input i to centre k."""
    d2 = 0.0
    for d in range(centres.shape[1]):
        diff = (z[i, d] - centres[k, d]) / widths[d]
        d2 += diff * diff
    return d2


@kernel
def basis(z, centres, widths):
    """h(Z) for inputs z (N, n_in): returns (N, M)."""
    n, m = z.shape[0], centres.shape[0]
    h = np.empty((n, m))
    for i in range(n):
        for k in range(m):
            h[i, k] = np.exp(-0.5 * _d2(z, i, centres, k, widths))
    return h


@kernel(inline=True)
def energy_row(z, i, centres, widths):
    """h(Z_i)^T h(Z_i) for row i of the inputs z."""
    acc = 0.0
    for k in range(centres.shape[0]):
        h = np.exp(-0.5 * _d2(z, i, centres, k, widths))
        acc += h * h
    return acc


@kernel
def energy(z, centres, widths):
    """h(Z)^T h(Z) for inputs z (N, n_in): returns (N,), between 0 and M."""
    out = np.empty(z.shape[0])
    for i in range(z.shape[0]):
        out[i] = energy_row(z, i, centres, widths)
    return out


def grid_axes(centres):
    """If the centres are the full grid of some axes in :func:`grid_net`'s order, those axes
    as (axes (n_in, A) padded with NaN, counts (n_in,) int); else (empty (n_in, 0), zeros)."""
    centres = np.asarray(centres, dtype=float)
    n_in = centres.shape[1]
    counts = np.array([np.unique(centres[:, d]).size for d in range(n_in)], dtype=np.int64)
    none = (np.empty((n_in, 0)), np.zeros(n_in, dtype=np.int64))
    if int(np.prod(counts)) != centres.shape[0]:
        return none
    axes = np.full((n_in, int(counts.max())), np.nan)
    stride = centres.shape[0]
    for d in range(n_in):
        stride //= int(counts[d])
        axes[d, :counts[d]] = centres[:stride * int(counts[d]):stride, d]
    mesh = np.meshgrid(*[axes[d, :counts[d]] for d in range(n_in)], indexing="ij")
    if not np.array_equal(np.column_stack([m.ravel() for m in mesh]), centres):
        return none
    return axes, counts


@kernel(inline=True)
def energy_grid_row(z, i, axes, counts, neg_inv_w2):
    """:func:`energy_row` for a grid network (:func:`grid_axes`), factorised: with
    h_k^2 = exp(-d2_k) = prod_d exp(-((z_d - c_kd)/w_d)^2) and the centres a full grid,

        h^T h = prod_d sum_a exp(-(z_d - axes[d, a])^2 / w_d^2)

    (4 + 3 + 3 exponentials instead of 36 for the speed network; neg_inv_w2 = -1/w^2);
    equal to :func:`energy_row` to round-off."""
    prod = 1.0
    for d in range(axes.shape[0]):
        acc = 0.0
        zd = z[i, d]
        k = neg_inv_w2[d]
        for a in range(counts[d]):
            diff = zd - axes[d, a]
            acc += np.exp(k * diff * diff)
        prod *= acc
    return prod


@kernel(inline=True)
def net_energy_row(z, i, net):
    """h^T h of row i for the network ``net`` = (centres, widths, axes, counts, -1/widths^2)
    (:func:`net_arrays`): factorised for a grid, the plain sum otherwise."""
    centres, widths, axes, counts, neg_inv_w2 = net
    if axes.shape[1] > 0:
        return energy_grid_row(z, i, axes, counts, neg_inv_w2)
    return energy_row(z, i, centres, widths)


@kernel
def net_energy(z, net):
    """:func:`net_energy_row` for every row of z (N, n_in): (N,)."""
    out = np.empty(z.shape[0])
    for i in range(z.shape[0]):
        out[i] = net_energy_row(z, i, net)
    return out


def net_arrays(net: RBFNet):
    """(centres, widths, axes, counts, -1/widths^2) of a network, for :func:`net_energy`."""
    centres = np.ascontiguousarray(net.centres, dtype=np.float64)
    widths = np.ascontiguousarray(net.widths, dtype=np.float64)
    axes, counts = grid_axes(centres)
    return centres, widths, np.ascontiguousarray(axes), counts, -1.0 / (widths * widths)


def default_speed_net() -> RBFNet:
    """Speed network (docs/controller.md 2): inputs (V m/s, alpha rad, beta rad), 36 nodes."""
    return grid_net([[20.0, 40.0, 60.0, 80.0], [-0.2, 0.0, 0.2], [-0.1, 0.0, 0.1]],
                    [20.0, 0.2, 0.1])


def default_rate_net() -> RBFNet:
    """Rate network shared by the three axes: inputs (p, q, r) rad/s, 27 nodes."""
    return grid_net([[-1.0, 0.0, 1.0]] * 3, [1.0, 1.0, 1.0])
