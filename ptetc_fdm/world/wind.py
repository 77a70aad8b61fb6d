"""Wind acting on the UAVs: steady (NED, expressions in t), 1-cosine gusts, turbulence.

A :class:`WindSpec` is what a scenario's ``wind:`` section asks for. The JSBSim plant
hands it to JSBSim's own models; the analytic plant flies a :class:`WindSeries` (per
step and UAV: the wind in NED, m/s, and the turbulent body rates, rad/s), either
generated here (:meth:`WindSpec.generate`: steady + gusts + Dryden turbulence,
:mod:`ptetc_fdm.world.turbulence`) or read from a file (:func:`read_series`), e.g. the
wind.csv a JSBSim run recorded. docs/wind.md has the frames and conventions.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.model import body_to_ned, matTvec
from ptetc_fdm.expressions import TimeFunction
from ptetc_fdm.world import turbulence as T
from ptetc_fdm.world.randomness import stream

#: Columns of a wind series file (and of wind.csv): per row one time and UAV.
SERIES_COLUMNS = ("t_s", "uav", "wind_n_mps", "wind_e_mps", "wind_d_mps",
                  "p_turb_radps", "q_turb_radps", "r_turb_radps")
#: Unit and meaning of each column (docs/data-dictionary.md).
SERIES_DESCRIPTIONS = {
    "t_s": ("s", "start of the step the wind acted over"),
    "uav": ("1", "UAV number, 1..N"),
    "wind_n_mps": ("m/s", "total wind (steady + gust + turbulence) towards north, over the step"),
    "wind_e_mps": ("m/s", "total wind towards east"),
    "wind_d_mps": ("m/s", "total wind downwards"),
    "p_turb_radps": ("rad/s", "turbulent roll rate (body); the aerodynamics see p - p_turb"),
    "q_turb_radps": ("rad/s", "turbulent pitch rate (body)"),
    "r_turb_radps": ("rad/s", "turbulent yaw rate (body)"),
}


class Gust(NamedTuple):
    """A 1-cosine gust: amplitude (1 - cos(2 pi (t - start) / duration)) / 2 along unit."""

    start_s: float
    duration_s: float
    amplitude_mps: float
    unit: tuple[float, float, float]

    def sample(self, t: np.ndarray) -> np.ndarray:
        """(K, 3) gust velocity NED, m/s, at times t (K,)."""
        s = (t - self.start_s) / self.duration_s
        on = (s >= 0.0) & (s <= 1.0)
        mag = np.where(on, 0.5 * self.amplitude_mps * (1.0 - np.cos(2.0 * math.pi * s)), 0.0)
        return mag[:, None] * np.asarray(self.unit)[None, :]


class Turbulence(NamedTuple):
    """Continuous turbulence: JSBSim's model ('milspec' | 'tustin'), its severity row
    (probability of exceedance, 1..7), the wind speed at 20 ft (m/s), optional Dryden
    scale lengths (m; None: MIL-F-8785C's at the altitude) and the seed of its streams."""

    model: str
    severity_index: int
    w20_mps: float
    scale_lengths_m: tuple[float, float, float] | None
    seed: int

    def dryden(self, V: float, h_m: float, b_m: float) -> T.Dryden:
        """The Dryden parameters at airspeed V, altitude h_m, span b_m."""
        sigma, lengths = T.low_altitude(h_m, self.w20_mps)
        return T.Dryden(V, b_m, sigma, self.scale_lengths_m or lengths)


class WindSeries(NamedTuple):
    """Wind per step k and UAV: ``wind`` (K, N, 3) NED m/s and ``rates`` (K, N, 3) body rad/s,
    acting over step k (from t[k] to t[k] + dt)."""

    t: np.ndarray
    wind: np.ndarray
    rates: np.ndarray

    def table(self) -> np.ndarray:
        """(K N, 8) rows of SERIES_COLUMNS, time-major."""
        k, n = self.wind.shape[:2]
        return np.column_stack((np.repeat(self.t, n), np.tile(np.arange(1, n + 1), k),
                                self.wind.reshape(-1, 3), self.rates.reshape(-1, 3)))


class WindSpec(NamedTuple):
    """What a scenario's wind section asks for (SI; steady as TimeFunctions in t)."""

    steady: tuple[TimeFunction, TimeFunction, TimeFunction]
    gusts: tuple[Gust, ...]
    turbulence: Turbulence | None
    series: WindSeries | None = None

    def deterministic(self, t: np.ndarray) -> np.ndarray:
        """Steady wind plus gusts (K, 3), NED m/s, at times t (K,): the same for every UAV."""
        t = np.asarray(t, dtype=float)
        out = np.column_stack([np.broadcast_to(f.value(t), t.shape) for f in self.steady])
        for g in self.gusts:
            out = out + g.sample(t)
        return out

    def first_bad(self, dt: float, n_steps: int, frames: int = 1, limit: float = 1e12,
                  block: int = 100_000) -> tuple[int, float, float] | None:
        """(component 0..2, t, value) of the first time on the grid k dt / frames, k = 0 ..
        n_steps frames, where the steady wind plus gusts is not finite or beyond ``limit``
        (m/s): a pole or a NaN later in the run, where a plant would sample it; None if none.
        Sampled ``block`` points at a time."""
        n = n_steps * frames + 1
        for k0 in range(0, n, block):
            t = np.arange(k0, min(n, k0 + block)) * (dt / frames)
            with np.errstate(all="ignore"):
                w = self.deterministic(t)
            bad = np.argwhere(~(np.abs(w) <= limit))
            if bad.size:
                k, c = (int(x) for x in bad[0])
                return c, float(t[k]), float(w[k, c])
        return None

    def generate(self, t: np.ndarray, x0: np.ndarray, b_m: float) -> WindSeries:
        """The analytic plant's wind on the grid t (K,) for UAVs starting at x0 (N, 12):
        steady + gusts, plus Dryden turbulence per UAV (stream(seed, "turbulence", i)),
        its u along the UAV's initial heading, at its initial airspeed (in the wind of t[0])
        and altitude."""
        t = np.asarray(t, dtype=float)
        n = x0.shape[0]
        wind = np.repeat(self.deterministic(t)[:, None, :], n, axis=1)
        rates = np.zeros_like(wind)
        if self.turbulence is not None:
            dt = float(t[1] - t[0]) if t.size > 1 else 1.0
            air = x0[:, 3:6] - matTvec(body_to_ned(np.ascontiguousarray(x0[:, 6:9])), wind[0])
            for i in range(n):
                V = float(np.linalg.norm(air[i]))
                d = self.turbulence.dryden(V, -float(x0[i, 2]), b_m)
                x = T.generate(d, t.size, dt, stream(self.turbulence.seed, "turbulence", i))
                c, s = math.cos(x0[i, 8]), math.sin(x0[i, 8])
                wind[:, i, 0] += c * x[:, 0] - s * x[:, 1]
                wind[:, i, 1] += s * x[:, 0] + c * x[:, 1]
                wind[:, i, 2] += x[:, 2]
                rates[:, i] = x[:, 3:]
        return WindSeries(t, wind, rates)


def read_series(path: str | Path, n_uav: int, dt: float | None = None,
                duration: float | None = None) -> WindSeries:
    """A wind series file (CSV, or Parquet by its suffix) with SERIES_COLUMNS, rows time-major
    for UAVs 1..n_uav; with ``dt`` its rows must be the steps k dt from 0, with ``duration``
    too they must cover the run (:mod:`ptetc_fdm.world.series_file`: every refusal a
    ConfigError naming the file, the line and the reason)."""
    from ptetc_fdm.world.series_file import read_table

    data = read_table(Path(path), SERIES_COLUMNS, n_uav, dt, duration)
    return WindSeries(data[:, 0, 0].copy(), data[:, :, 2:5].copy(), data[:, :, 5:8].copy())
