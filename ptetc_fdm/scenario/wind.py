"""The ``wind:`` section of a scenario: steady wind, 1-cosine gusts and turbulence.

Imported by :mod:`ptetc_fdm.scenario.schema` once the field types it uses exist there
(the package imports the schema first, so this module may be imported on its own).
What the plants do with it: :mod:`ptetc_fdm.world.wind` and docs/wind.md.
"""

from __future__ import annotations

import math

import numpy as np
from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from ptetc_fdm.scenario.schema import Count, Real, _check_spec, _Strict

#: MIL-F-8785C low-altitude wind speed at 20 ft per severity, m/s (15, 30, 45 knots).
SEVERITY_W20_MPS = {"light": 15 * 1852 / 3600, "moderate": 30 * 1852 / 3600, "severe": 45 * 1852 / 3600}
#: JSBSim's atmosphere/turbulence/milspec/severity (probability-of-exceedance row) per severity.
SEVERITY_INDEX = {"light": 3, "moderate": 4, "severe": 6}


class Gust(_Strict):
    """A 1-cosine gust: w(t) = amplitude (1 - cos(2 pi (t - start_s) / duration_s)) / 2 along
    ``direction_ned`` for start_s <= t <= start_s + duration_s (JSBSim's cosine gust with equal
    rise and decay, no plateau)."""

    start_s: Real = Field(ge=0.0, description="time the gust starts, s")
    duration_s: Real = Field(gt=0.0, description="length of the gust, s (the peak is at its middle)")
    amplitude_mps: Real = Field(description="peak gust speed, m/s")
    direction_ned: tuple[Real, Real, Real] = Field(
        description="direction the gust blows towards, NED (north, east, down; normalised), 1",
        examples=[[0.0, 1.0, 0.0]])

    @field_validator("direction_ned")
    @classmethod
    def _not_zero(cls, d):
        if not math.hypot(*d) > 0.0:
            raise ValueError("must not be the zero vector")
        return d

    def unit(self) -> tuple[float, float, float]:
        """direction_ned normalised."""
        n = math.hypot(*self.direction_ned)
        return tuple(c / n for c in self.direction_ned)


class Turbulence(_Strict):
    """Continuous turbulence of MIL-F-8785C (Dryden form, low altitude: scale lengths and
    intensities from the altitude and the wind speed at 20 ft). JSBSim flies its own model
    (``model``); the analytic plant's generator filters white noise through the Dryden
    transfer functions (docs/wind.md)."""

    model: Literal["milspec", "tustin"] = Field(
        default="milspec", description="JSBSim's turbulence model (atmosphere/turb-type 3: milspec, 4: "
        "tustin); the analytic generator is the Dryden form either way")
    severity: Literal["light", "moderate", "severe"] = Field(
        default="moderate", description="MIL-F-8785C severity: the wind speed at 20 ft (15, 30, 45 kt) and "
        "JSBSim's probability-of-exceedance row (3, 4, 6)")
    windspeed_20ft_mps: Real | None = Field(
        default=None, gt=0.0, description="wind speed at 20 ft, m/s (sigma_w = 0.1 of it); null: the severity's")
    scale_lengths_m: tuple[Real, Real, Real] | None = Field(
        default=None, description="Dryden scale lengths L_u, L_v, L_w, m (analytic generator only; JSBSim "
        "takes them from the altitude); null: MIL-F-8785C's at the UAV's initial altitude")
    seed: Count | None = Field(default=None, ge=0, description="seed of the turbulence streams; null: the "
                               "scenario's seed")

    @property
    def w20_mps(self) -> float:
        """The wind speed at 20 ft in use, m/s."""
        return SEVERITY_W20_MPS[self.severity] if self.windspeed_20ft_mps is None else self.windspeed_20ft_mps

    @field_validator("scale_lengths_m")
    @classmethod
    def _positive(cls, lengths):
        if lengths is not None and not min(lengths) > 0.0:
            raise ValueError("every scale length must be > 0")
        return lengths


class Wind(_Strict):
    """Wind acting on every UAV: steady + gusts + turbulence, in the NED frame of the start
    point. The aerodynamics of both plants see the air-relative velocity v - R1^T w
    (docs/wind.md). Off unless this section is given."""

    steady_ned_mps: tuple[Any, Any, Any] = Field(
        default=(0.0, 0.0, 0.0), description="steady wind (north, east, down) it blows towards, m/s: "
        "numbers or expressions in t (s)", examples=[[0.0, 5.0, 0.0], ["5*step(t - 10)", 0.0, 0.0]])
    gusts: tuple[Gust, ...] = Field(default=(), description="1-cosine gusts, one at a time (JSBSim has "
                                    "one gust generator)")
    turbulence: Turbulence | None = Field(default=None, description="continuous turbulence; null: none")
    series: str | None = Field(
        default=None, description="wind series file (CSV or Parquet: t_s, uav, wind_{n,e,d}_mps, "
        "{p,q,r}_turb_radps, e.g. wind.csv of a JSBSim run) the analytic plant flies instead of its own "
        "generator: rows the steps of dt_s from 0 (not interpolated) covering the run; relative to the "
        "scenario file; refused on the JSBSim plant and by the cross-check (JSBSim flies its own models)")

    @field_validator("steady_ned_mps")
    @classmethod
    def _expressions(cls, comps):
        from ptetc_fdm.expressions import parse
        for c, ax in zip(comps, "NED"):
            _check_spec(parse, c, ax)
        return comps

    @model_validator(mode="after")
    def _one_gust_at_a_time(self):
        gusts = sorted(self.gusts, key=lambda g: g.start_s)
        for a, b in zip(gusts, gusts[1:]):
            if b.start_s < a.start_s + a.duration_s:
                raise ValueError(f"gusts: the gust at {b.start_s:g} s starts before the one at "
                                 f"{a.start_s:g} s ends (one gust at a time)")
        return self

    def initial_ned_mps(self) -> "np.ndarray":
        """Steady wind plus gusts at t = 0 (3,), NED m/s: the air the UAVs start in."""
        from ptetc_fdm.expressions import parse
        from ptetc_fdm.world import wind as W

        w = np.array([parse(c).value(0.0) for c in self.steady_ned_mps])
        for g in self.gusts:
            w = w + W.Gust(g.start_s, g.duration_s, g.amplitude_mps, g.unit()).sample(np.zeros(1))[0]
        return w

    def spec(self, source: str, n_uav: int, seed: int, dt: float | None = None, duration: float | None = None):
        """The world's :class:`ptetc_fdm.world.wind.WindSpec` of this section (the series file,
        if any, read relative to the scenario file ``source``; with ``dt`` and ``duration``, s,
        it must be that grid from 0 and cover the run)."""
        from pathlib import Path

        from ptetc_fdm.expressions import parse
        from ptetc_fdm.world import wind as W

        steady = tuple(parse(c, f"wind.steady_ned_mps[{ax}]") for c, ax in zip(self.steady_ned_mps, "NED"))
        gusts = tuple(W.Gust(g.start_s, g.duration_s, g.amplitude_mps, g.unit())
                      for g in sorted(self.gusts, key=lambda g: g.start_s))
        tb = self.turbulence
        turb = None if tb is None else W.Turbulence(
            tb.model, SEVERITY_INDEX[tb.severity], tb.w20_mps, tb.scale_lengths_m,
            seed if tb.seed is None else tb.seed)
        series = None
        if self.series is not None:
            path = Path(self.series)
            if not path.is_absolute() and source != "<memory>":
                path = Path(source).parent / path
            series = W.read_series(path, n_uav, dt, duration)
        return W.WindSpec(steady, gusts, turb, series)
