"""Consensus-error bands from the state bands (eq. 24, 29) and the graph conditions they need."""

from __future__ import annotations

import numpy as np

from ptetc_fdm.control.gains import Gains
from ptetc_fdm.control.graph import consensus_weight
from ptetc_fdm.control.law_types import (
    BAND_MAPPING_AGENT,
    BAND_MAPPING_NETWORK,
    BAND_MAPPINGS,
    BAND_VARIABLES,
    ErrorBands,
    Graph,
    ReferenceSamples,
    StateBands,
)

def error_bands(state_bands: StateBands, refs: ReferenceSamples, graph: Graph, gains: Gains,
                mapping: str = BAND_MAPPING_NETWORK, k0: int = 0) -> ErrorBands:
    """Map the state bands lo < x < hi around the reference x_d to consensus-error
    bands -m1 < e < m2 (eq. 24, 29), on the grid (or the part of it from step ``k0``
    on: the error names the step).

    With L = x_d - lo, U = hi - x_d (K, N):

    - ``agent`` (paper-notes section 3): m1 = beta L, m2 = beta U, beta = beta_v or
      beta_phi. Exact for one UAV whose neighbours sit on the reference; it does
      not keep the state in band when neighbours deviate.
    - ``network``: m1 = H L, m2 = H U with H = diag(beta) - diag(beta_nb) A, the
      matrix with e = H (x - x_d 1). When every UAV is connected to the leader
      (through the graph), H is a nonsingular M-matrix, H^-1 >= 0 elementwise, so
      -H L < e < H U implies -L < x - x_d < U: keeping each error in its band
      keeps every state in its band, whatever the neighbours do. Needs H L > 0
      and H U > 0 (checked).
    """
    if mapping not in BAND_MAPPINGS:
        raise ValueError(f"band mapping must be one of {BAND_MAPPINGS}, got {mapping!r}")
    a, b = graph.adjacency, graph.leader
    check_graph(graph, gains)
    x_d = np.empty(state_bands.lo.shape)
    x_d_dot = np.empty(state_bands.lo.shape)
    x_d[:, :, 0] = refs.V_d[:, None]
    x_d_dot[:, :, 0] = refs.V_d_dot[:, None]
    x_d[:, :, 1:] = refs.att_d[:, None, :]
    x_d_dot[:, :, 1:] = refs.att_d_dot[:, None, :]
    low = x_d - state_bands.lo
    up = state_bands.hi - x_d
    low_dot = x_d_dot - state_bands.lo_dot
    up_dot = state_bands.hi_dot - x_d_dot
    if np.any(low <= 0.0) or np.any(up <= 0.0):
        raise ValueError("the reference leaves a state band (lo < x_d < hi must hold)")
    mats = []
    for lead, nb in ((gains.beta1, gains.beta2), (gains.beta3, gains.beta4)):
        bw = consensus_weight(a, b, lead, nb)
        if mapping == BAND_MAPPING_AGENT:
            mats.append(np.diag(bw))
        else:
            mats.append(np.diag(bw) - nb[:, None] * a)
    out = []
    for arr in (low, up, low_dot, up_dot):
        m = np.empty_like(arr)
        m[:, :, 0] = arr[:, :, 0] @ mats[0].T
        for j in range(1, 4):
            m[:, :, j] = arr[:, :, j] @ mats[1].T
        out.append(m)
    eb = ErrorBands(*out)
    bad = np.argwhere((eb.m1 <= 0.0) | (eb.m2 <= 0.0))
    if bad.size:
        k, i, j = bad[0]
        where = f"error band of UAV {i + 1} {BAND_VARIABLES[j]} is empty at grid step {k0 + k} with the " \
                f"'{mapping}' mapping"
        if b[i] > 0.0:
            raise ValueError(f"{where}: reduce beta2/beta4 or widen its band relative to its neighbours'")
        # m_i = beta_nb sum_j a_ij (L_i - L_j) without a leader link: no weight can help.
        raise ValueError(f"{where}: UAV {i + 1} has no leader link, so its band must be wider than its "
                         "neighbours' whatever beta2/beta4; add it to topology.leader, or use "
                         "controller.band_mapping: agent")
    return eb

def check_graph(graph: Graph, gains: Gains) -> None:
    """The graph must have nonnegative weights, no self-loops, and every UAV must be
    reached from the leader (b_i > 0 or a path to such a UAV): then
    H = diag(beta) - diag(beta_nb) A is a nonsingular M-matrix (H^-1 >= 0), which
    the consensus errors (23, 28) need to determine the states and the ``network``
    band mapping needs for its guarantee."""
    a, b = graph.adjacency, graph.leader
    n = a.shape[0]
    if a.shape != (n, n) or b.shape != (n,):
        raise ValueError(f"adjacency must be (N, N) and leader (N,), got {a.shape}, {b.shape}")
    if np.any(a < 0.0) or np.any(b < 0.0):
        raise ValueError("graph weights must be nonnegative")
    if np.any(np.diag(a) != 0.0):
        raise ValueError("the adjacency matrix must have a zero diagonal (no self-loops)")
    for lead, nb in ((gains.beta1, gains.beta2), (gains.beta3, gains.beta4)):
        h = np.diag(consensus_weight(a, b, lead, nb)) - nb[:, None] * a
        ok = np.linalg.matrix_rank(h) == n
        if ok:
            ok = bool(np.all(np.linalg.inv(h) >= -1e-12))
        if not ok:
            raise ValueError("some UAV is not reached from the leader (or beta1/beta3 = 0): "
                             "the consensus errors do not determine the states")
