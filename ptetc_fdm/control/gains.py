"""Typed gains of the law, per UAV, with time switches.

:class:`Gains` holds every per-UAV gain as an array with the UAV on the
first axis ((N,) scalars, (N, 3) diagonal matrices stored as their
diagonals). :class:`LawConstants` holds the team-wide constants (mu, Tc,
Tf, varsigma, iota). :class:`GainSchedule` is a piecewise-constant sequence
of Gains: a switch (t_s, uav, name, value) changes one gain of one UAV for
t > t_s (the paper: k11, k12 of UAV 2 are 20 on (0, 10] and 15 on (10, 40]).
All segments are built before a run, so switching costs a comparison.

Names follow the paper (Section 4): k11 k12 (eq. 34), gamma_v chi_v (35),
k21 k22 (65), k31 k32 (61), gamma_w chi_w1 (62), eta_w chi_w2 chi_w3 (63),
beta1 beta2 (23), beta3 beta4 (28).
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

SCALAR_GAINS = ("beta1", "beta2", "beta3", "beta4", "k11", "k12", "gamma_v", "chi_v",
                "eta_w", "chi_w2", "chi_w3")
VECTOR_GAINS = ("k21", "k22", "k31", "k32", "gamma_w", "chi_w1")


class Gains(NamedTuple):
    """Per-UAV gains: scalars (N,), diagonal matrices as (N, 3)."""

    beta1: np.ndarray
    beta2: np.ndarray
    beta3: np.ndarray
    beta4: np.ndarray
    k11: np.ndarray
    k12: np.ndarray
    gamma_v: np.ndarray
    chi_v: np.ndarray
    k21: np.ndarray
    k22: np.ndarray
    k31: np.ndarray
    k32: np.ndarray
    gamma_w: np.ndarray
    chi_w1: np.ndarray
    eta_w: np.ndarray
    chi_w2: np.ndarray
    chi_w3: np.ndarray


class LawConstants(NamedTuple):
    """Team-wide constants: mu (0 < mu < 1), Tc and Tf (s), varsigma, iota (> 0)."""

    mu: float
    Tc: float
    Tf: float
    varsigma: float
    iota: float


class Switch(NamedTuple):
    """From t > t_s on, gain ``name`` of UAV ``uav`` (0-based) takes ``value``."""

    t: float
    uav: int
    name: str
    value: object


def _per_uav(name: str, value, n_uav: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if name in SCALAR_GAINS:
        if arr.ndim == 0:
            return np.full(n_uav, float(arr))
        if arr.shape == (n_uav,):
            return arr.copy()
        raise ValueError(f"gain {name}: expected a number or {n_uav} numbers, got shape {arr.shape}")
    if arr.ndim == 0:
        return np.full((n_uav, 3), float(arr))
    if arr.shape == (3,):
        return np.tile(arr, (n_uav, 1))
    if arr.shape == (n_uav, 1):
        return np.repeat(arr, 3, axis=1)
    if arr.shape == (n_uav, 3):
        return arr.copy()
    raise ValueError(f"gain {name}: expected a number, a diagonal [a, b, c] (all UAVs), "
                     f"or one entry per UAV ([[k], ...] or [[a, b, c], ...]) for {n_uav} UAVs, "
                     f"got shape {arr.shape}")


def make_gains(n_uav: int, **values) -> Gains:
    """Build Gains. Scalar gains: one number (all UAVs) or a list of one number per UAV.
    Diagonal gains (k21 k22 k31 k32 gamma_w chi_w1): one number (k I for all UAVs), a
    flat list of 3 (the same diagonal for all UAVs), or a list with one entry per UAV,
    each [k] or [a, b, c]. A flat list is always a diagonal, never per-UAV (with 3 UAVs
    the two would be ambiguous). Every gain must be given."""
    missing = [f for f in Gains._fields if f not in values]
    if missing:
        raise ValueError(f"missing gains: {', '.join(missing)}")
    unknown = sorted(set(values) - set(Gains._fields))
    if unknown:
        raise ValueError(f"unknown gains: {', '.join(unknown)}")
    g = Gains(**{f: _per_uav(f, values[f], n_uav) for f in Gains._fields})
    check_gains(g)
    return g


def check_gains(g: Gains) -> None:
    """Positivity required by the design (k >= 0 for the diagonal gains, others > 0)."""
    for f in ("beta1", "beta3"):
        if np.any(getattr(g, f) < 0.0):
            raise ValueError(f"gain {f} must be >= 0")
    for f in ("beta2", "beta4", "k21", "k22", "k31", "k32"):
        if np.any(getattr(g, f) < 0.0):
            raise ValueError(f"gain {f} must be >= 0")
    for f in ("k11", "k12", "gamma_v", "chi_v", "gamma_w", "chi_w1", "eta_w", "chi_w2", "chi_w3"):
        if np.any(getattr(g, f) <= 0.0):
            raise ValueError(f"gain {f} must be > 0")


def with_value(g: Gains, uav: int, name: str, value) -> Gains:
    """A copy of g with one UAV's gain replaced."""
    if name not in Gains._fields:
        raise ValueError(f"unknown gain {name!r}")
    arr = getattr(g, name).copy()
    n = arr.shape[0]
    if not 0 <= uav < n:
        raise ValueError(f"gain switch for UAV index {uav}, team has {n}")
    arr[uav] = _per_uav(name, value, 1)[0]
    out = g._replace(**{name: arr})
    check_gains(out)
    return out


class GainSchedule:
    """Piecewise-constant gains: ``segments[s]`` holds for starts[s] < t <= starts[s+1]."""

    def __init__(self, base: Gains, switches: Sequence[Switch] = ()):
        switches = sorted(switches, key=lambda s: s.t)
        self.starts = [-np.inf]
        self.segments = [base]
        for sw in switches:
            g = with_value(self.segments[-1], sw.uav, sw.name, sw.value)
            if sw.t == self.starts[-1]:
                self.segments[-1] = g
            else:
                self.starts.append(float(sw.t))
                self.segments.append(g)
        self.starts = np.array(self.starts)
        self.segments = tuple(self.segments)
        self.switches = tuple(switches)

    @property
    def n_uav(self) -> int:
        return self.segments[0].k11.shape[0]

    def index(self, t: float) -> int:
        """Segment in force at time t (a switch at t_s acts for t > t_s)."""
        return int(np.searchsorted(self.starts, t, side="left")) - 1

    def at(self, t: float) -> Gains:
        return self.segments[self.index(t)]

    def schedule_indices(self, grid: np.ndarray) -> np.ndarray:
        """Segment index at every time of the grid, (K,) int."""
        return np.searchsorted(self.starts, grid, side="left") - 1


def paper_constants(Tf: float = 1.0, iota: float = 0.1) -> LawConstants:
    """Section 4: mu = 0.13, Tc = 3 s, Tf = 1 s, varsigma = 0.1; iota is not given.

    docs/controller.md recommends Tf = 0.3 s (:data:`RECOMMENDED_TF`): with Tf = 1 s the
    filter (66) is slower than UAV 2's attitude loop and the relative surface trigger
    drives it into a growing oscillation.
    """
    return LawConstants(mu=0.13, Tc=3.0, Tf=Tf, varsigma=0.1, iota=iota)


#: The filter time that makes the Section 4 scenario work under every trigger (s).
RECOMMENDED_TF = 0.3


PAPER_GAINS = dict(
    # Not given in the paper (our choice, docs/controller.md):
    beta1=1.0, beta2=0.05, beta3=1.0, beta4=0.05,
    # Section 4:
    k11=20.0, k12=20.0, gamma_v=10.0, chi_v=0.15,
    k21=[[5.0], [10.0], [5.0]], k22=[[5.0], [15.0], [5.0]],
    k31=[[20.0, 25.0, 25.0], [5.0, 5.0, 5.0], [55.0, 55.0, 55.0]],
    k32=[[20.0, 25.0, 25.0], [5.0, 5.0, 5.0], [55.0, 55.0, 55.0]],
    gamma_w=0.25,
    chi_w1=[[1.0, 0.01, 0.01], [0.01, 0.01, 0.01], [1.0, 1.0, 0.01]],
    eta_w=0.001, chi_w2=0.5, chi_w3=0.5,
)
#: UAV 2 (index 1): k11 = k12 = 20 on (0, 10] s, 15 on (10, 40] s.
PAPER_SWITCHES = (Switch(10.0, 1, "k11", 15.0), Switch(10.0, 1, "k12", 15.0))


def paper_schedule(**overrides) -> GainSchedule:
    """The gains of Section 4 for 3 UAVs, with the paper's switch at t = 10 s."""
    values = dict(PAPER_GAINS)
    values.update(overrides)
    return GainSchedule(make_gains(3, **values), PAPER_SWITCHES)
