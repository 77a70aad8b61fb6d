"""Tests for ptetc_fdm.scenario.references: the lag, the paper's speed reference, attitude references."""

import math

import numpy as np
import pytest

from ptetc_fdm.expressions import ExpressionError, parse
from ptetc_fdm.scenario.references import (PAPER_SPEED_SEGMENTS, PAPER_SPEED_V0, AttitudeReference,
                                  FirstOrderLag, ReferenceSpecError, SpeedReference, signal)


@pytest.fixture
def paper():
    return SpeedReference(PAPER_SPEED_V0, PAPER_SPEED_SEGMENTS)


def test_paper_values(paper):
    t = np.array([0.0, 1.0, 10.0 - 1e-12, 10.0, 30.0, 40.0])
    v, dv = paper.sample(t)
    v10 = 20 + 20 * (1 - math.exp(-10))
    v30 = 55 + (v10 - 55) * math.exp(-20 / 0.4)
    assert v[0] == 20.0 and dv[0] == 20.0
    assert v[1] == pytest.approx(40 - 20 * math.exp(-1), rel=1e-14)
    assert v[2] == pytest.approx(v10, rel=1e-12) and v[3] == pytest.approx(v10, rel=1e-14)
    assert dv[3] == pytest.approx((55 - v10) / 0.4)
    assert v[4] == pytest.approx(v30, rel=1e-14)
    assert v[5] == pytest.approx(60 + (v30 - 60) * math.exp(-5), rel=1e-14)


def test_continuity_at_segment_starts(paper):
    for s in (10.0, 30.0):
        v, _ = paper.sample(np.array([s - 1e-9, s]))
        assert abs(v[1] - v[0]) < 1e-6


def test_derivative_matches_finite_differences(paper):
    rng = np.random.default_rng(2)
    t = rng.uniform(0, 40, 500)
    t = t[np.min(np.abs(t[:, None] - np.array([0.0, 10.0, 30.0])), axis=1) > 1e-4]
    h = 1e-6
    v_plus, _ = paper.sample(t + h)
    v_minus, _ = paper.sample(t - h)
    _, dv = paper.sample(t)
    np.testing.assert_allclose(dv, (v_plus - v_minus) / (2 * h), rtol=1e-5, atol=1e-5)


def test_shapes_and_scalar_grid(paper):
    v, dv = paper.sample(np.linspace(0, 40, 40001))
    assert v.shape == dv.shape == (40001,)
    v, dv = paper.sample(5.0)
    assert v.shape == (1,)
    with pytest.raises(ValueError):
        paper.sample(np.zeros((2, 2)))


def test_lag_holds_before_first_segment_and_without_segments():
    lag = FirstOrderLag(3.0, [(2.0, 5.0, 0.5)])
    assert lag.value(1.0) == 3.0 and lag.derivative(1.0) == 0.0
    assert lag.value(2.0) == 3.0 and lag.derivative(2.0) == pytest.approx(4.0)
    flat = FirstOrderLag(1.5)
    np.testing.assert_array_equal(flat.value(np.arange(3.0)), [1.5] * 3)
    np.testing.assert_array_equal(flat.derivative(np.arange(3.0)), [0.0] * 3)


def test_lag_scaled():
    lag = FirstOrderLag(10.0, [(0.0, 20.0, 1.0)]).scaled(math.pi / 180)
    assert lag.value(0.0) == pytest.approx(math.radians(10))
    assert lag.value(50.0) == pytest.approx(math.radians(20))


@pytest.mark.parametrize("segments,message", [
    ([(0.0, 40.0)], "must be [t_start_s, target, tau_s]"),
    ([(0.0, 40.0, 0.0)], "tau must be > 0"),
    ([(0.0, 40.0, 1.0), (0.0, 50.0, 1.0)], "must be after the previous start"),
    ([(5.0, 40.0, 1.0), (2.0, 50.0, 1.0)], "must be after the previous start"),
    ([(0.0, "a", 1.0)], "three numbers"),
    ([(0.0, float("nan"), 1.0)], "non-finite"),
    (["abc"], "must be [t_start_s"),
])
def test_bad_segments(segments, message):
    with pytest.raises(ReferenceSpecError) as info:
        SpeedReference(20.0, segments)
    assert message in str(info.value)
    assert info.value.field == "speed reference"


def test_signal_specs():
    assert signal(3.0).value(1.0) == 3.0
    assert signal("2*t", scale=0.5).value(3.0) == 3.0
    lag = signal({"initial": 0, "segments": [[1, 10, 1]]}, scale=2.0)
    assert isinstance(lag, FirstOrderLag) and lag.value(100.0) == pytest.approx(20.0)
    with pytest.raises(ReferenceSpecError, match="needs keys 'initial' and 'segments'"):
        signal({"segments": []}, "roll")
    with pytest.raises(ReferenceSpecError, match="needs keys"):
        signal({"initial": 0, "tau": 1}, "roll")
    with pytest.raises(ExpressionError, match="unknown name 'x'"):
        signal("x", "roll")


def test_speed_reference_from_signal():
    ref = SpeedReference.from_signal(parse("40 + 5*sin(0.2*t)"))
    v, dv = ref.sample(np.array([0.0, 1.0]))
    np.testing.assert_allclose(v, 40 + 5 * np.sin([0.0, 0.2]))
    np.testing.assert_allclose(dv, np.cos([0.0, 0.2]))
    with pytest.raises(ReferenceSpecError, match="not finite"):
        SpeedReference.from_signal(parse("log(t)")).sample(np.array([0.0]))


def test_attitude_reference_default_zero():
    phi, dphi = AttitudeReference().sample(np.linspace(0, 40, 101))
    assert phi.shape == dphi.shape == (101, 3)
    assert not phi.any() and not dphi.any()


def test_attitude_reference_axes_in_degrees():
    ref = AttitudeReference(roll="10*sin(t)", pitch={"initial": 0, "segments": [[5, 10, 0.5]]},
                            yaw=2, scale=math.pi / 180)
    t = np.array([0.0, 1.0, 5.0, 100.0])
    phi, dphi = ref.sample(t)
    np.testing.assert_allclose(phi[:, 0], np.radians(10 * np.sin(t)))
    np.testing.assert_allclose(dphi[:, 0], np.radians(10 * np.cos(t)))
    np.testing.assert_allclose(phi[:, 1], np.radians([0, 0, 0, 10]))
    assert dphi[2, 1] == pytest.approx(math.radians(20))
    np.testing.assert_allclose(phi[:, 2], math.radians(2))
    np.testing.assert_array_equal(dphi[:, 2], 0.0)
