"""The consensus errors (eq. 23, 28), their weights and feed-forward over the graph's links."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.jit import as_python, kernel

# The graph enters through the links i <- j with a_ij != 0 (compressed rows: ptr (N+1,),
# j (L,), a_ij (L,)), so a step costs O(links), not O(N^2). The functions taking the
# (N, N) adjacency are the same equations for callers that hold the matrix.
@kernel
def graph_links(adjacency):
    """The nonzero a_ij of each row i, in increasing j: (ptr (N+1,), j (L,), a_ij (L,))."""
    n = adjacency.shape[0]
    count = 0
    for i in range(n):
        for j in range(n):
            if adjacency[i, j] != 0.0:
                count += 1
    ptr = np.empty(n + 1, dtype=np.int64)
    idx = np.empty(count, dtype=np.int64)
    w = np.empty(count)
    count = 0
    for i in range(n):
        ptr[i] = count
        for j in range(n):
            if adjacency[i, j] != 0.0:
                idx[count] = j
                w[count] = adjacency[i, j]
                count += 1
    ptr[n] = count
    return ptr, idx, w

@kernel(inline=True)
def _degree(links, i):
    """sum_j a_ij."""
    ptr, idx, w = links
    deg = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        deg += w[m]
    return deg

@kernel(inline=True)
def _received(links, i, x):
    """sum_j a_ij x_j for x (N,)."""
    ptr, idx, w = links
    s = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        s += w[m] * x[idx[m]]
    return s

@kernel(inline=True)
def _received_col(links, i, x, c):
    """sum_j a_ij x_jc for x (N, m)."""
    ptr, idx, w = links
    s = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        s += w[m] * x[idx[m], c]
    return s

@kernel
def _consensus_term(lead, x_i, x_d, nb, deg, received):
    """One entry of eq. (23)/(28): lead (x_i - x_d) + nb (deg x_i - sum_j a_ij x_j),
    with lead = beta_lead b_i, nb = beta_nb, deg = sum_j a_ij."""
    return lead * (x_i - x_d) + nb * (deg * x_i - received)

@kernel(inline=True)
def _weight_1(links, i, leader, beta_lead, beta_nb):
    """consensus_weight of UAV i."""
    return beta_lead[i] * leader[i] + beta_nb[i] * _degree(links, i)

@kernel(inline=True)
def _error_1(links, i, x, x_d, leader, beta_lead, beta_nb):
    """consensus_error of UAV i for x (N,)."""
    return _consensus_term(beta_lead[i] * leader[i], x[i], x_d, beta_nb[i], _degree(links, i),
                           _received(links, i, x))

@kernel(inline=True)
def _error_col(links, i, x, c, x_d_c, leader, beta_lead, beta_nb):
    """consensus_error of UAV i, column c, for x (N, m)."""
    return _consensus_term(beta_lead[i] * leader[i], x[i, c], x_d_c, beta_nb[i],
                           _degree(links, i), _received_col(links, i, x, c))

@kernel
def consensus_weight_links(links, leader, beta_lead, beta_nb):
    """beta_v = beta1 b_i + beta2 sum_j a_ij (below eq. 36); beta_phi likewise (below eq. 64)."""
    n = leader.shape[0]
    out = np.empty(n)
    for i in range(n):
        out[i] = _weight_1(links, i, leader, beta_lead, beta_nb)
    return out

def consensus_weight(adjacency, leader, beta_lead, beta_nb):
    """:func:`consensus_weight_links` from the (N, N) adjacency matrix (set-up work, run
    as Python: :func:`ptetc_fdm.jit.as_python`)."""
    return as_python(consensus_weight_links)(as_python(graph_links)(adjacency), leader, beta_lead, beta_nb)

@kernel
def consensus_error_links(x, x_d, links, leader, beta_lead, beta_nb):
    """Eq. (23) for speeds x (N,) and eq. (28) for attitudes x (N, 3):

        e_i = beta_lead b_i (x_i - x_d) + beta_nb sum_j a_ij (x_i - x_j)

    The paper writes beta1 (x_i - x_d) for every UAV, i.e. b_i = 1.
    """
    n = leader.shape[0]
    if x.ndim == 1:
        e = np.empty(n)
        for i in range(n):
            e[i] = _error_1(links, i, x, x_d, leader, beta_lead, beta_nb)
        return e
    m = x.shape[1]
    e2 = np.empty((n, m))
    for i in range(n):
        for c in range(m):
            e2[i, c] = _error_col(links, i, x, c, x_d[c], leader, beta_lead, beta_nb)
    return e2

@kernel
def consensus_error(x, x_d, adjacency, leader, beta_lead, beta_nb):
    """:func:`consensus_error_links` (eq. 23, 28) from the (N, N) adjacency matrix."""
    return consensus_error_links(x, x_d, graph_links(adjacency), leader, beta_lead, beta_nb)

@kernel
def _feedforward_term(lead, x_d_dot, nb, received_rate):
    """One entry of :func:`consensus_feedforward`: lead x_d_dot + nb sum_j a_ij x_j_dot."""
    return lead * x_d_dot + nb * received_rate

@kernel
def consensus_feedforward(x_d_dot, nb_rate_sum, leader, beta_lead, beta_nb):
    """The known part of e_dot besides beta x_i_dot (eq. 36, 64):

        e_i_dot = beta_i x_i_dot - [beta_lead b_i x_d_dot + beta_nb sum_j a_ij x_j_dot]

    returns the bracket. ``nb_rate_sum`` = sum_j a_ij x_j_dot as received.
    With b_i = 1 this is the paper's beta x_d_dot + beta2 sum_j a_ij e_j_dot.
    """
    n = nb_rate_sum.shape[0]
    if nb_rate_sum.ndim == 1:
        f = np.empty(n)
        for i in range(n):
            f[i] = _feedforward_term(beta_lead[i] * leader[i], x_d_dot, beta_nb[i], nb_rate_sum[i])
        return f
    m = nb_rate_sum.shape[1]
    f2 = np.empty((n, m))
    for i in range(n):
        lead = beta_lead[i] * leader[i]
        for c in range(m):
            f2[i, c] = _feedforward_term(lead, x_d_dot[c], beta_nb[i], nb_rate_sum[i, c])
    return f2
