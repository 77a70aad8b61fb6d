"""Tests for ptetc_fdm.scenario.bands."""

import math

import numpy as np
import pytest

from ptetc_fdm.scenario.bands import Band, BandError
from ptetc_fdm.expressions import parse

DEG = math.pi / 180
T = np.linspace(0, 40, 4001)


def test_symmetric_pitch_band_in_degrees():
    band = Band.from_spec({"abs": "5 + sin(0.1*t)"}, "bands.pitch[1]", scale=DEG)
    lo, hi, dlo, dhi = band.sample(T)
    np.testing.assert_allclose(hi, DEG * (5 + np.sin(0.1 * T)))
    np.testing.assert_allclose(lo, -hi)
    np.testing.assert_allclose(dhi, DEG * 0.1 * np.cos(0.1 * T))
    np.testing.assert_allclose(dlo, -dhi)


def test_speed_band_lower_upper():
    lo, hi, dlo, dhi = Band.from_spec({"lower": 0, "upper": 100}, "bands.speed").sample(T)
    assert lo.shape == hi.shape == dlo.shape == dhi.shape == T.shape
    assert (lo == 0).all() and (hi == 100).all() and not dlo.any() and not dhi.any()


def test_yaw_band_derivative_exact():
    band = Band.symmetric(parse("15*exp(-t) + 5"))
    _, hi, _, dhi = band.sample(T)
    np.testing.assert_allclose(dhi, -15 * np.exp(-T))


def test_empty_band_names_the_band():
    with pytest.raises(BandError) as info:
        Band.from_spec({"lower": "t", "upper": 10}, "bands.speed").sample(T)
    assert info.value.field == "bands.speed"
    assert "empty at t = 10 s" in str(info.value)
    with pytest.raises(BandError, match="empty at t = 0 s"):
        Band.from_spec({"abs": 0}, "bands.roll").sample(T)
    with pytest.raises(BandError, match="empty at t = 0 s"):
        Band.from_spec({"abs": "-1"}, "bands.roll").sample(T)


@pytest.mark.parametrize("spec,message", [
    ({"abs": "x"}, "unknown name 'x'"),
    ({"lower": 0}, "needs either 'abs' or both"),
    ({"abs": 1, "lower": 0}, "needs either 'abs' or both"),
    ({}, "got none"),
    (5, "must be a mapping"),
])
def test_bad_specs(spec, message):
    with pytest.raises(BandError) as info:
        Band.from_spec(spec, "bands.yaw")
    assert message in str(info.value)
    assert info.value.field == "bands.yaw"


def test_non_finite_bound():
    with pytest.raises(BandError, match="not finite at t = 0 s"):
        Band.from_spec({"lower": "log(t)", "upper": 1}, "b").sample(T)


def test_require_inside():
    band = Band.from_spec({"lower": 0, "upper": 100})
    band.require_inside(np.full(T.shape, 50.0), T)
    band.require_inside(20.0, T)
    with pytest.raises(BandError, match=r"the reference 100 is outside \(0, 100\) at t = 0 s"):
        band.require_inside(100.0, T)
