"""The communication graph of the N UAVs and which of them see the leader.

``adjacency[i, j] = a_ij > 0`` when UAV i receives from UAV j (0-based
indices inside; 1-based UAV numbers in user data). ``leader[i] = b_i > 0``
when UAV i receives the reference (V_d, phi_d) itself, with weight b_i.

User data (:meth:`Topology.from_data`)::

    adjacency: [[0, 1, 0], [1, 0, 1], [0, 1, 0]]     # or
    edges: [[1, 2], [2, 3, 0.5]]                       # [i, j] or [i, j, weight]
    directed: false                                    # default
    leader: [1]                                        # or [[1, 2.0]] or {1: 2.0}

Undirected edges set a_ij = a_ji. A directed edge [i, j] means information
flows from UAV i to UAV j (a_ji = weight). Checks: square, finite,
non-negative, zero diagonal, symmetric unless directed, at least one UAV
sees the leader, and every UAV can be reached from the leader (undirected:
the graph is connected, as the paper assumes; directed: a directed spanning
tree rooted at the leader). A failed check raises TopologyError.

Default for the paper's three UAVs (:func:`paper_default`): Figure 1 is not in
the text, so this is a choice. The undirected line 1-2-3 (a_12 = a_23 = 1)
with the leader seen by all three (b = [1, 1, 1]). Why: the paper's errors
e_vi = beta1 (V_i - V_d) + beta2 sum_j a_ij (V_i - V_j) (and e_phi alike)
give every UAV the reference with weight beta1, so b_i = 1 for all i is what
the equations say; the line is the smallest connected graph and couples UAV 2
(its own gains, V0 = 19.5 m/s) to both others. If the controller multiplies
beta1 by b_i, ``leader: [1]`` is the usual leader-follower alternative.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["TopologyError", "Topology", "line", "ring", "complete", "paper_default"]


class TopologyError(ValueError):
    """A bad communication graph; ``str(err)`` is the one-line reason, ``err.field`` where it is."""

    def __init__(self, reason: str, field: str = ""):
        self.reason = reason
        self.field = field
        super().__init__(reason)


def _uav_list(nums) -> str:
    return ", ".join(str(i + 1) for i in nums)


@dataclass(frozen=True, eq=False)
class Topology:
    """Adjacency (N, N) and leader weights (N,), both float, checked on construction."""

    adjacency: np.ndarray
    leader: np.ndarray
    directed: bool = False

    def __post_init__(self):
        a = np.array(self.adjacency, dtype=float)
        b = np.array(self.leader, dtype=float)
        if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
            raise TopologyError(f"adjacency must be a non-empty square matrix, got shape {a.shape}",
                                "adjacency")
        n = a.shape[0]
        if b.shape != (n,):
            raise TopologyError(f"leader must have {n} weights (one per UAV), got shape {b.shape}",
                                "leader")
        if not np.isfinite(a).all():
            raise TopologyError("adjacency has a non-finite weight", "adjacency")
        if not np.isfinite(b).all():
            raise TopologyError("leader has a non-finite weight", "leader")
        if (a < 0).any():
            i, j = np.argwhere(a < 0)[0]
            raise TopologyError(f"negative weight {a[i, j]:g} between UAV {i + 1} and UAV {j + 1}",
                                "adjacency")
        if (b < 0).any():
            raise TopologyError(f"negative leader weight for UAV {_uav_list(np.flatnonzero(b < 0)[:1])}",
                                "leader")
        if (np.diag(a) != 0).any():
            raise TopologyError(f"UAV {_uav_list(np.flatnonzero(np.diag(a))[:1])} is linked to itself "
                                "(the diagonal must be zero)", "adjacency")
        if not self.directed and not np.array_equal(a, a.T):
            i, j = np.argwhere(a != a.T)[0]
            raise TopologyError(f"not symmetric: a[{i + 1}][{j + 1}] = {a[i, j]:g} but "
                                f"a[{j + 1}][{i + 1}] = {a[j, i]:g} (set directed: true for a directed graph)",
                                "adjacency")
        if not (b > 0).any():
            raise TopologyError("no UAV sees the leader: consensus tracking is impossible", "leader")
        if self.directed:
            lost = _unreached(a, start=np.flatnonzero(b > 0))
            if lost.size:
                raise TopologyError(f"UAV {_uav_list(lost)} cannot receive the leader's information "
                                    "(no directed path from the leader)", "adjacency")
        else:
            lost = _unreached(a, start=[0])
            if lost.size:
                raise TopologyError(f"the graph is not connected: UAV {_uav_list(lost)} not linked to UAV 1",
                                    "adjacency")
        a.setflags(write=False)
        b.setflags(write=False)
        object.__setattr__(self, "adjacency", a)
        object.__setattr__(self, "leader", b)

    @property
    def n(self) -> int:
        """Number of UAVs."""
        return self.adjacency.shape[0]

    @property
    def degree(self) -> np.ndarray:
        """d_i = sum_j a_ij, (N,)."""
        return self.adjacency.sum(axis=1)

    @property
    def laplacian(self) -> np.ndarray:
        """L = D - A, (N, N)."""
        return np.diag(self.degree) - self.adjacency

    def neighbours(self, i: int) -> np.ndarray:
        """0-based indices j with a_ij > 0 (those UAV i receives from)."""
        return np.flatnonzero(self.adjacency[i] > 0)

    @classmethod
    def from_data(cls, data: Mapping, n: int | None = None) -> "Topology":
        """User data (see the module docstring) -> Topology; ``n``, if given, is the expected N."""
        if not isinstance(data, Mapping):
            raise TopologyError(f"expected a mapping with 'adjacency' or 'edges' and 'leader', got {data!r}")
        extra = set(data) - {"adjacency", "edges", "leader", "directed"}
        if extra:
            raise TopologyError(f"unknown key {sorted(map(str, extra))[0]!r} "
                                "(allowed: adjacency, edges, directed, leader)")
        directed = data.get("directed", False)
        if not isinstance(directed, bool):
            raise TopologyError(f"directed must be true or false, got {directed!r}", "directed")
        if ("adjacency" in data) == ("edges" in data):
            raise TopologyError("give exactly one of 'adjacency' and 'edges'")
        if "leader" not in data:
            raise TopologyError("missing 'leader' (which UAVs see the reference)", "leader")
        if "adjacency" in data:
            a = _matrix(data["adjacency"])
            if n is not None and a.shape != (n, n):
                raise TopologyError(f"adjacency must be {n} x {n} for {n} UAVs, got "
                                    f"{a.shape[0]} x {a.shape[1] if a.ndim == 2 else '?'}", "adjacency")
            n = a.shape[0]
        else:
            a = _edges(data["edges"], n, directed)
            n = a.shape[0]
        b = _leader(data["leader"], n)
        return cls(a, b, directed)


def _number(x, what: str, field: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise TopologyError(f"{what} must be a number, got {x!r}", field)
    return float(x)


def _uav(x, n: int | None, field: str) -> int:
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x < 1:
        raise TopologyError(f"UAV numbers are integers from 1, got {x!r}", field)
    if n is not None and x > n:
        raise TopologyError(f"UAV {x} does not exist (there are {n})", field)
    return int(x) - 1


def _matrix(rows) -> np.ndarray:
    if not isinstance(rows, Sequence) or not rows or not all(isinstance(r, Sequence) for r in rows):
        raise TopologyError("adjacency must be a list of rows", "adjacency")
    n = len(rows)
    for i, r in enumerate(rows):
        if len(r) != n:
            raise TopologyError(f"adjacency must be square: row {i + 1} has {len(r)} entries, "
                                f"expected {n}", "adjacency")
    return np.array([[_number(x, "an adjacency weight", "adjacency") for x in r] for r in rows])


def _edges(edges, n: int | None, directed: bool) -> np.ndarray:
    if not isinstance(edges, Sequence) or isinstance(edges, str):
        raise TopologyError("edges must be a list of [i, j] or [i, j, weight]", "edges")
    parsed = []
    for e in edges:
        if isinstance(e, str) or not isinstance(e, Sequence) or len(e) not in (2, 3):
            raise TopologyError(f"an edge is [i, j] or [i, j, weight], got {e!r}", "edges")
        i, j = _uav(e[0], n, "edges"), _uav(e[1], n, "edges")
        w = _number(e[2], "an edge weight", "edges") if len(e) == 3 else 1.0
        if i == j:
            raise TopologyError(f"edge {list(e)!r} links UAV {i + 1} to itself", "edges")
        if w <= 0 or not math.isfinite(w):
            raise TopologyError(f"edge {list(e)!r}: the weight must be > 0", "edges")
        parsed.append((i, j, w))
    if n is None:
        if not parsed:
            raise TopologyError("no edges and no UAV count: cannot tell N", "edges")
        n = max(max(i, j) for i, j, _ in parsed) + 1
    a = np.zeros((n, n))
    for i, j, w in parsed:
        pairs = [(j, i)] if directed else [(i, j), (j, i)]
        for r, c in pairs:
            if a[r, c] != 0:
                raise TopologyError(f"edge between UAV {i + 1} and UAV {j + 1} given twice", "edges")
            a[r, c] = w
    return a


def _leader(spec, n: int) -> np.ndarray:
    if isinstance(spec, Mapping):
        items = [(k, v) for k, v in spec.items()]
    elif isinstance(spec, Sequence) and not isinstance(spec, str):
        items = [(x[0], x[1]) if isinstance(x, Sequence) and not isinstance(x, str) and len(x) == 2
                 else (x, 1.0) for x in spec]
    else:
        raise TopologyError("leader must be a list of UAV numbers, of [uav, weight], or a mapping "
                            "uav: weight", "leader")
    b = np.zeros(n)
    for k, w in items:
        i = _uav(k, n, "leader")
        w = _number(w, "a leader weight", "leader")
        if b[i] != 0:
            raise TopologyError(f"UAV {i + 1} given twice", "leader")
        if w <= 0:
            raise TopologyError(f"UAV {i + 1}: the leader weight must be > 0", "leader")
        b[i] = w
    return b


def _unreached(a: np.ndarray, start) -> np.ndarray:
    """0-based nodes not reachable from ``start`` along j -> i where a[i, j] > 0."""
    seen = np.zeros(a.shape[0], dtype=bool)
    stack = list(start)
    seen[stack] = True
    receives = a.T > 0  # receives[j, i]: i receives from j
    while stack:
        j = stack.pop()
        new = np.flatnonzero(receives[j] & ~seen)
        seen[new] = True
        stack.extend(new.tolist())
    return np.flatnonzero(~seen)


def _pin(n: int, leader: Sequence[int]) -> np.ndarray:
    b = np.zeros(n)
    for k in leader:
        b[_uav(k, n, "leader")] = 1.0
    return b


def line(n: int, leader: Sequence[int] = (1,)) -> Topology:
    """Undirected path 1-2-...-n, unit weights; ``leader``: UAV numbers seeing the reference."""
    a = np.zeros((n, n))
    idx = np.arange(n - 1)
    a[idx, idx + 1] = a[idx + 1, idx] = 1.0
    return Topology(a, _pin(n, leader))


def ring(n: int, leader: Sequence[int] = (1,)) -> Topology:
    """Undirected cycle 1-2-...-n-1, unit weights (a line for n < 3)."""
    if n < 3:
        return line(n, leader)
    a = line(n).adjacency.copy()
    a[0, n - 1] = a[n - 1, 0] = 1.0
    return Topology(a, _pin(n, leader))


def complete(n: int, leader: Sequence[int] = (1,)) -> Topology:
    """Every UAV linked to every other, unit weights."""
    return Topology(np.ones((n, n)) - np.eye(n), _pin(n, leader))


def paper_default() -> Topology:
    """The documented choice for Section 4 (Figure 1 is not in the text): line 1-2-3, all see the leader."""
    return line(3, leader=(1, 2, 3))
