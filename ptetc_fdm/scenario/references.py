"""The leader's references V_d(t) and phi_d(t) with exact derivatives, vectorised over t.

A *signal* is any object with ``value(t)``, ``derivative(t)``, ``sample(t)``
and ``scaled(k)``: a :class:`~ptetc_fdm.expressions.TimeFunction` or a
:class:`FirstOrderLag`. :func:`signal` builds one from user data:

- a number or a string in t: ``20``, ``"0.1*sin(t)"`` (see expressions.py);
- a mapping ``{"initial": x0, "segments": [[t_start_s, target, tau_s], ...]}``:
  a piecewise first-order lag (:class:`FirstOrderLag`).

``scale`` multiplies values (not times): pass pi/180 where the user writes degrees.

The paper's speed reference (Section 4) is ``SpeedReference(PAPER_SPEED_V0,
PAPER_SPEED_SEGMENTS)``. Its V_d is continuous; V_d_dot jumps at each segment
start (at t = 0 from 0 to 20 m/s^2, at t = 10 s to 37.5 m/s^2) because the
lag's target steps there. The attitude reference of the paper is zero.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ptetc_fdm.expressions import ExpressionError, parse

__all__ = ["ReferenceSpecError", "FirstOrderLag", "signal", "SpeedReference",
           "AttitudeReference", "PAPER_SPEED_V0", "PAPER_SPEED_SEGMENTS"]

PAPER_SPEED_V0 = 20.0
PAPER_SPEED_SEGMENTS = ((0.0, 40.0, 1.0), (10.0, 55.0, 0.4), (30.0, 60.0, 2.0))


class ReferenceSpecError(ValueError):
    """A bad reference or signal; ``str(err)`` is the one-line reason, ``err.field`` where it is."""

    def __init__(self, reason: str, field: str = ""):
        self.reason = reason
        self.field = field
        super().__init__(reason)


def _time_grid(t) -> np.ndarray:
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1:
        raise ValueError(f"t must be 1-D (K,), got shape {t.shape}")
    return t


class FirstOrderLag:
    """x = x0 until the first segment start; from each start s_k,
    x = target_k + (x(s_k) - target_k) exp(-(t - s_k) / tau_k), continuous at s_k.

    ``segments``: (t_start_s, target, tau_s) with strictly increasing starts and tau > 0.
    """

    def __init__(self, x0: float, segments: Sequence[Sequence[float]] = (), name: str = ""):
        if isinstance(segments, (str, bytes, Mapping)) or not isinstance(segments, Sequence):
            raise ReferenceSpecError(f"segments must be a list of [t_start_s, target, tau_s], got {segments!r}",
                                     name)
        rows = []
        for i, seg in enumerate(segments):
            if isinstance(seg, (str, bytes)) or not isinstance(seg, Sequence) or len(seg) != 3:
                raise ReferenceSpecError(
                    f"segment {i + 1} must be [t_start_s, target, tau_s], got {seg!r}", name)
            try:
                row = [float(v) for v in seg]
            except (TypeError, ValueError):
                raise ReferenceSpecError(
                    f"segment {i + 1} must hold three numbers, got {seg!r}", name) from None
            if not all(math.isfinite(v) for v in row):
                raise ReferenceSpecError(f"segment {i + 1} has a non-finite number: {seg!r}", name)
            if row[2] <= 0.0:
                raise ReferenceSpecError(f"segment {i + 1}: tau must be > 0 s, got {row[2]:g}", name)
            if rows and row[0] <= rows[-1][0]:
                raise ReferenceSpecError(
                    f"segment {i + 1}: start {row[0]:g} s must be after the previous start "
                    f"{rows[-1][0]:g} s", name)
            rows.append(row)
        try:
            x0 = float(x0)
        except (TypeError, ValueError):
            raise ReferenceSpecError(f"initial value must be a number, got {x0!r}", name) from None
        if not math.isfinite(x0):
            raise ReferenceSpecError(f"initial value must be finite, got {x0!r}", name)
        self.x0 = x0
        self.segments = tuple(tuple(r) for r in rows)
        arr = np.array(rows, dtype=float).reshape(-1, 3)
        self._start, self._target, self._tau = arr[:, 0], arr[:, 1], arr[:, 2]
        # value reached at each segment start
        x_start = np.empty(len(rows))
        x = x0
        for k in range(len(rows)):
            if k > 0:
                dt = self._start[k] - self._start[k - 1]
                x = self._target[k - 1] + (x - self._target[k - 1]) * math.exp(-dt / self._tau[k - 1])
            x_start[k] = x
        self._x_start = x_start

    def _eval(self, t):
        arr = np.asarray(t, dtype=float)
        if len(self._start) == 0:
            return np.full(arr.shape, self.x0), np.zeros(arr.shape), arr.ndim == 0
        k = np.searchsorted(self._start, arr, side="right") - 1
        active = k >= 0
        kk = np.where(active, k, 0)
        target, tau = self._target[kk], self._tau[kk]
        decay = np.exp(-np.where(active, arr - self._start[kk], 0.0) / tau)
        x = np.where(active, target + (self._x_start[kk] - target) * decay, self.x0)
        dx = np.where(active, (target - x) / tau, 0.0)
        return x, dx, arr.ndim == 0

    def value(self, t):
        """x(t): a float for a scalar t, else an array shaped like t."""
        x, _, scalar = self._eval(t)
        return float(x) if scalar else x

    def derivative(self, t):
        """dx/dt, right-continuous at segment starts."""
        _, dx, scalar = self._eval(t)
        return float(dx) if scalar else dx

    def sample(self, t):
        """(x(t), x'(t))."""
        x, dx, scalar = self._eval(t)
        return (float(x), float(dx)) if scalar else (x, dx)

    def scaled(self, k: float) -> "FirstOrderLag":
        """The lag with x0 and targets times k (times and tau unchanged)."""
        k = float(k)
        return FirstOrderLag(self.x0 * k, [(s, g * k, tau) for s, g, tau in self.segments])

    def __repr__(self):
        return f"FirstOrderLag({self.x0!r}, {list(self.segments)!r})"


def signal(spec, name: str = "", scale: float = 1.0):
    """User data (number, string in t, {"initial", "segments"} mapping, or a signal) -> signal times scale.

    Raises ReferenceSpecError (or ExpressionError for a bad expression), both ValueError.
    """
    if isinstance(spec, FirstOrderLag):
        return spec if scale == 1.0 else spec.scaled(scale)
    if isinstance(spec, Mapping):
        extra = set(spec) - {"initial", "segments"}
        if extra or "initial" not in spec:
            raise ReferenceSpecError(
                "a lag reference needs keys 'initial' and 'segments' "
                f"(got {', '.join(map(str, spec)) or 'none'})", name)
        lag = FirstOrderLag(spec["initial"], spec.get("segments") or (), name)
        return lag if scale == 1.0 else lag.scaled(scale)
    return parse(spec, name, scale)


def _checked(sig, t: np.ndarray, name: str):
    try:
        x, dx = sig.sample(t)
    except ExpressionError as err:
        raise ReferenceSpecError(err.reason, name) from None
    return np.broadcast_to(x, t.shape), np.broadcast_to(dx, t.shape)


class SpeedReference:
    """V_d(t) in m/s: a first-order lag from v0 through ``segments`` (t_start_s, target_mps, tau_s)."""

    def __init__(self, v0: float, segments: Sequence[Sequence[float]] = ()):
        self.signal = FirstOrderLag(v0, segments, "speed reference")

    @classmethod
    def from_signal(cls, sig) -> "SpeedReference":
        """Any signal (e.g. ``signal("40 + 5*sin(0.2*t)")``) as the speed reference."""
        ref = cls(0.0)
        ref.signal = sig
        return ref

    def sample(self, t):
        """(V_d (K,), V_d_dot (K,)) in m/s and m/s^2 over the 1-D grid t (s)."""
        t = _time_grid(t)
        v, dv = _checked(self.signal, t, "speed reference")
        return np.array(v), np.array(dv)


AXES = ("roll", "pitch", "yaw")


class AttitudeReference:
    """phi_d(t) = (roll, pitch, yaw) in rad; each axis a signal spec (see :func:`signal`),
    multiplied by ``scale`` (pi/180 for degrees). The default is zero (the paper's)."""

    def __init__(self, roll=0.0, pitch=0.0, yaw=0.0, scale: float = 1.0):
        self.axes = tuple(signal(spec, f"attitude reference {ax}", scale)
                          for ax, spec in zip(AXES, (roll, pitch, yaw)))

    def sample(self, t):
        """(phi_d (K, 3), phi_d_dot (K, 3)) in rad and rad/s over the 1-D grid t (s)."""
        t = _time_grid(t)
        phi = np.empty((t.size, 3))
        dphi = np.empty((t.size, 3))
        for j, (ax, sig) in enumerate(zip(AXES, self.axes)):
            phi[:, j], dphi[:, j] = _checked(sig, t, f"attitude reference {ax}")
        return phi, dphi
