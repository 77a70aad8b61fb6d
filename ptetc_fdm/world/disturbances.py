"""The disturbances of eq. (1): d_v (m/s^2) and d_w (rad/s^2), body axes, per UAV.

Each component is a TimeFunction (a number or a string in t; see expressions.py).
User data for one of d_v, d_w (:meth:`Disturbances.from_data`):

- ``None``: zero for every UAV;
- three components ``["0.25*sin(t)", "0.4*cos(2*t)", "0.3*cos(t)"]``: the same for every UAV;
- a mapping ``{2: [...3...], 3: [...3...]}`` by 1-based UAV number: zero for the others;
- a list of N entries, each three components or ``None``.

The paper's (Section 4) are PAPER_DV for all UAVs and PAPER_DW for UAVs 2 and 3
(the text names no d_w for UAV 1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ptetc_fdm.expressions import ExpressionError, TimeFunction, parse

__all__ = ["DisturbanceError", "Disturbances", "PAPER_DV", "PAPER_DW"]

PAPER_DV = ("0.25*sin(t)", "0.4*cos(2*t)", "0.3*cos(t)")
PAPER_DW = ("0.3*cos(2*t)", "0.5*sin(2*t)", "0.25*sin(t)")


class DisturbanceError(ValueError):
    """Bad disturbance data; ``str(err)`` is the one-line reason, ``err.field`` where it is."""

    def __init__(self, reason: str, field: str = ""):
        self.reason = reason
        self.field = field
        super().__init__(reason)


_ZERO = parse(0.0)
_AXES = "xyz"


def _is_components(x) -> bool:
    """Three scalars (numbers, strings or TimeFunctions)."""
    return (isinstance(x, Sequence) and not isinstance(x, str) and len(x) == 3
            and all(isinstance(c, (str, int, float, TimeFunction)) and not isinstance(c, bool)
                    for c in x))


def _row(spec, field: str) -> tuple[TimeFunction, TimeFunction, TimeFunction]:
    if spec is None:
        return (_ZERO, _ZERO, _ZERO)
    if not (isinstance(spec, Sequence) and not isinstance(spec, str) and len(spec) == 3):
        raise DisturbanceError(f"expected three components [x, y, z], got {spec!r}", field)
    try:
        return tuple(parse(c, f"{field}[{ax}]") for c, ax in zip(spec, _AXES))
    except ExpressionError as err:
        raise DisturbanceError(err.reason, err.field) from None


class Disturbances:
    """d_v and d_w as N x 3 TimeFunctions each (rows: UAVs; columns: body x, y, z)."""

    def __init__(self, dv_funcs: Sequence[Sequence], dw_funcs: Sequence[Sequence]):
        if len(dv_funcs) != len(dw_funcs) or len(dv_funcs) == 0:
            raise DisturbanceError(f"d_v has {len(dv_funcs)} UAVs and d_w {len(dw_funcs)}: "
                                   "need the same number, at least 1")
        self.dv = tuple(_row(r, f"d_v[{i + 1}]") for i, r in enumerate(dv_funcs))
        self.dw = tuple(_row(r, f"d_w[{i + 1}]") for i, r in enumerate(dw_funcs))

    @property
    def n(self) -> int:
        """Number of UAVs."""
        return len(self.dv)

    @classmethod
    def none(cls, n: int) -> "Disturbances":
        """No disturbance on n UAVs."""
        return cls([None] * n, [None] * n)

    @classmethod
    def from_data(cls, dv, dw, n: int) -> "Disturbances":
        """User data for d_v and d_w (see the module docstring) for n UAVs."""
        return cls(_rows(dv, n, "d_v"), _rows(dw, n, "d_w"))

    @classmethod
    def paper(cls) -> "Disturbances":
        """Section 4: PAPER_DV on UAVs 1-3, PAPER_DW on UAVs 2 and 3."""
        return cls.from_data(PAPER_DV, {2: PAPER_DW, 3: PAPER_DW}, 3)

    def sample(self, t):
        """(d_v (K, N, 3) in m/s^2, d_w (K, N, 3) in rad/s^2) over the 1-D grid t (s)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if t.ndim != 1:
            raise ValueError(f"t must be 1-D (K,), got shape {t.shape}")
        cache: dict[tuple[str, float], np.ndarray] = {}  # same text and scale: same function
        out = []
        for name, rows in (("d_v", self.dv), ("d_w", self.dw)):
            arr = np.zeros((t.size, self.n, 3))
            for i, row in enumerate(rows):
                for j, f in enumerate(row):
                    if f.is_constant and f.value(0.0) == 0.0:
                        continue
                    key = (f.text, f.scale)
                    if key not in cache:
                        try:
                            cache[key] = f.sample(t)[0]
                        except ExpressionError as err:
                            raise DisturbanceError(err.reason, f"{name}[{i + 1}][{_AXES[j]}]") from None
                    arr[:, i, j] = cache[key]
            out.append(arr)
        return out[0], out[1]


def _rows(spec, n: int, field: str) -> list:
    if spec is None:
        return [None] * n
    if _is_components(spec):
        return [spec] * n
    if isinstance(spec, Mapping):
        rows = [None] * n
        for k, v in spec.items():
            if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= n:
                raise DisturbanceError(f"UAV numbers run from 1 to {n}, got {k!r}", field)
            rows[k - 1] = v
        return rows
    if isinstance(spec, Sequence) and not isinstance(spec, str):
        if len(spec) != n:
            raise DisturbanceError(f"expected three components or one entry per UAV ({n}), "
                                   f"got {len(spec)} entries", field)
        return list(spec)
    raise DisturbanceError(f"expected three components, a mapping by UAV, or a list per UAV, got {spec!r}",
                           field)
