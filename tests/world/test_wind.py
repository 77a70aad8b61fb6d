"""Wind: gusts, the deterministic part, the generated series, series files."""

import numpy as np
import pytest

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.expressions import parse
from ptetc_fdm.world import wind as W


def _spec(turbulence=None):
    steady = (parse(1.0), parse("2 + sin(t)"), parse(0.0))
    gust = W.Gust(1.0, 2.0, 3.0, (0.0, 0.6, 0.8))
    return W.WindSpec(steady, (gust,), turbulence)


def test_gust_is_one_minus_cosine():
    g = W.Gust(1.0, 2.0, 3.0, (0.0, 0.6, 0.8))
    w = g.sample(np.array([0.5, 1.0, 1.5, 2.0, 3.0, 3.5]))
    np.testing.assert_allclose(w[:, 1] / 0.6, [0.0, 0.0, 1.5, 3.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(w[:, 2] / 0.8, w[:, 1] / 0.6)


def test_deterministic_wind_is_steady_plus_gust():
    t = np.linspace(0.0, 4.0, 41)
    w = _spec().deterministic(t)
    np.testing.assert_allclose(w[:, 0], 1.0)
    np.testing.assert_allclose(w[:, 1], 2 + np.sin(t) + 0.6 * _spec().gusts[0].sample(t)[:, 1] / 0.6)


def test_generated_series_is_seeded_and_per_uav():
    turb = W.Turbulence("milspec", 4, 15.0, None, 7)
    x0 = np.zeros((2, 12))
    x0[:, 2], x0[:, 3] = -100.0, 20.0
    t = np.arange(2001) * 0.001
    a = _spec(turb).generate(t, x0, 1.96)
    b = _spec(turb).generate(t, x0, 1.96)
    assert np.array_equal(a.wind, b.wind) and np.array_equal(a.rates, b.rates)
    assert not np.allclose(a.wind[:, 0], a.wind[:, 1])               # one stream per UAV
    still = _spec().generate(t, x0, 1.96)
    np.testing.assert_array_equal(still.wind[:, 0], _spec().deterministic(t))
    assert not still.rates.any()


def test_series_file_round_trip(tmp_path):
    t = np.arange(3) * 0.1
    rng = np.random.default_rng(0)
    s = W.WindSeries(t, rng.normal(size=(3, 2, 3)), rng.normal(size=(3, 2, 3)))
    path = tmp_path / "wind.csv"
    np.savetxt(path, s.table(), delimiter=",", header=",".join(W.SERIES_COLUMNS), comments="", fmt="%.17g")
    back = W.read_series(path, 2)
    for a, b in zip(back, s):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(ConfigError, match=r"line 3: uav = 2, expected 1 \(rows time-major over UAVs 1..1"):
        W.read_series(path, 1)
    path.write_text("t_s,uav\n0,1\n")
    with pytest.raises(ConfigError, match="missing columns"):
        W.read_series(path, 1)


def test_first_bad_finds_a_pole_or_a_nan_later_in_the_run():
    still = W.WindSpec((parse(0.0), parse("1/(t-0.03)"), parse(0.0)), (), None)
    assert still.first_bad(0.001, 50)[:2] == (1, pytest.approx(0.03))
    nan = W.WindSpec((parse("sqrt(0.02-t)"), parse(0.0), parse(0.0)), (), None)
    assert nan.first_bad(0.001, 50, frames=4)[:2] == (0, pytest.approx(0.02025))   # (the first frame past)
    assert nan.first_bad(0.001, 20) is None and _spec().first_bad(0.001, 4000, block=7) is None
    big = W.WindSpec((parse("exp(100*t)"), parse(0.0), parse(0.0)), (), None)
    assert big.first_bad(0.01, 100, limit=1e12)[1] == pytest.approx(0.28)
