"""State bands lower(t) < x < upper(t) for speed (m/s) and attitude angles (rad).

A band is built from user data by :meth:`Band.from_spec`:

- ``{"abs": f}``: -f(t) < x < f(t) (the paper's |pitch| < 5 + sin(0.1 t));
- ``{"lower": f_l, "upper": f_u}``: f_l(t) < x < f_u(t) (the paper's 0 < V < 100).

Each f is a number, a string in t, or a lag mapping (see references.signal);
``scale`` multiplies both bounds (pi/180 where the user writes degrees).
:meth:`Band.sample` checks lower < upper and finiteness over the grid.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ptetc_fdm.expressions import ExpressionError
from ptetc_fdm.scenario.references import ReferenceSpecError, signal

__all__ = ["BandError", "Band"]


class BandError(ValueError):
    """A bad or empty band; ``str(err)`` is the one-line reason, ``err.field`` the band's name."""

    def __init__(self, reason: str, field: str = ""):
        self.reason = reason
        self.field = field
        super().__init__(reason)


class Band:
    """lower(t) < x < upper(t); ``lower`` and ``upper`` are signals (TimeFunction or FirstOrderLag)."""

    def __init__(self, lower, upper, name: str = ""):
        self.lower, self.upper, self.name = lower, upper, name

    @classmethod
    def symmetric(cls, f, name: str = "") -> "Band":
        """-f(t) < x < f(t)."""
        return cls(f.scaled(-1.0), f, name)

    @classmethod
    def from_spec(cls, spec, name: str = "", scale: float = 1.0) -> "Band":
        """``{"abs": f}`` or ``{"lower": f_l, "upper": f_u}`` -> Band, bounds times ``scale``."""
        if not isinstance(spec, Mapping):
            raise BandError(f"a band must be a mapping with 'abs' or 'lower' and 'upper', got {spec!r}", name)
        keys = set(spec)
        try:
            if keys == {"abs"}:
                return cls.symmetric(signal(spec["abs"], name, scale), name)
            if keys == {"lower", "upper"}:
                return cls(signal(spec["lower"], name, scale), signal(spec["upper"], name, scale), name)
        except (ExpressionError, ReferenceSpecError) as err:
            raise BandError(err.reason, name) from None
        raise BandError("a band needs either 'abs' or both 'lower' and 'upper' "
                        f"(got {', '.join(map(str, keys)) or 'none'})", name)

    def sample(self, t):
        """(lower, upper, lower_dot, upper_dot), each (K,), over the 1-D grid t (s).

        Raises BandError naming the band at the first t where lower >= upper or a value is not finite.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if t.ndim != 1:
            raise ValueError(f"t must be 1-D (K,), got shape {t.shape}")
        try:
            lo, dlo = (np.array(np.broadcast_to(a, t.shape)) for a in self.lower.sample(t))
            hi, dhi = (np.array(np.broadcast_to(a, t.shape)) for a in self.upper.sample(t))
        except ExpressionError as err:
            raise BandError(err.reason, self.name) from None
        bad = np.flatnonzero(~(lo < hi))
        if bad.size:
            k = bad[0]
            raise BandError(f"the band is empty at t = {t[k]:g} s: lower {lo[k]:g} >= upper {hi[k]:g}",
                            self.name)
        return lo, hi, dlo, dhi

    def require_inside(self, x, t, what: str = "reference") -> None:
        """Raise BandError unless lower(t) < x(t) < upper(t) on the whole grid (e.g. for x = V_d)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        x = np.broadcast_to(np.asarray(x, dtype=float), t.shape)
        lo, hi, _, _ = self.sample(t)
        bad = np.flatnonzero(~((lo < x) & (x < hi)))
        if bad.size:
            k = bad[0]
            raise BandError(f"the {what} {x[k]:g} is outside ({lo[k]:g}, {hi[k]:g}) at t = {t[k]:g} s",
                            self.name)

    def __repr__(self):
        return f"Band({self.lower!r}, {self.upper!r}, name={self.name!r})"
