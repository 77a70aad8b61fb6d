"""Event-trigger rules on hand-made signals (eq. 31, 58 and the two baselines)."""

import numpy as np
import pytest

from ptetc_fdm.control import triggers as tr

DEG = np.pi / 180


def test_periodic_always_fires():
    spec = tr.periodic()
    u = np.array([1.0, 2.0])
    assert tr.fires(spec, u, u.copy(), first=False).tolist() == [True, True]
    assert spec.law_thresholds() == (0.0, 0.0)


def test_fixed_threshold_inclusive():
    spec = tr.fixed(1.0)
    held = np.array([100.0, 100.0, 100.0, -5.0])
    u = np.array([100.9, 101.0, 99.0, -3.5])
    assert tr.fires(spec, u, held, first=False).tolist() == [False, True, True, True]
    assert spec.law_thresholds() == (0.0, 1.0)


def test_relative_threshold_scales_with_held_value():
    spec = tr.relative(0.6, 1.0)
    held = np.array([1000.0, 1000.0, 0.0, -10.0])
    u = np.array([1600.0, 1601.0, 0.99, -17.0])     # gaps 600 < 601, 601, 0.99 < 1, 7 = 0.6*10+1
    assert tr.fires(spec, u, held, first=False).tolist() == [False, True, False, True]
    assert spec.law_thresholds() == (0.6, 1.0)


def test_surface_vector_any_channel_sends_whole_vector():
    spec = tr.relative(0.5, 1.0 * DEG)
    held = np.array([[10 * DEG, 0.0, 0.0], [10 * DEG, 0.0, 0.0]])
    u = np.array([[15.9 * DEG, 0.9 * DEG, -0.9 * DEG],     # 5.9 < 6 deg, 0.9 < 1: none
                  [10 * DEG, 0.0, 1.0 * DEG]])             # rudder reaches 1 deg: fires
    fired = tr.fires(spec, u, held, first=False)
    assert fired.tolist() == [False, True]
    tr.hold(fired, u, held)
    np.testing.assert_array_equal(held[1], u[1])
    assert held[0, 0] == 10 * DEG


def test_first_step_always_sends_and_hold_keeps_value():
    spec = tr.fixed(1.0)
    held = np.zeros(2)
    u = np.array([0.1, 0.2])
    fired = tr.fires(spec, u, held, first=True)
    assert fired.all()
    tr.hold(fired, u, held)
    np.testing.assert_array_equal(held, u)
    u2 = u + 0.5
    fired = tr.fires(spec, u2, held, first=False)
    assert not fired.any()
    tr.hold(fired, u2, held)
    np.testing.assert_array_equal(held, u)


def test_event_count_on_ramp():
    """A ramp of 1 unit/step: fixed a_abs = 3 fires every 3rd step; relative fires less often."""
    t = np.arange(100.0)
    for spec, expect in ((tr.fixed(3.0), 34), (tr.periodic(), 100)):
        held = np.zeros(1)
        n = 0
        for k, x in enumerate(t):
            f = tr.fires(spec, np.array([x]), held, k == 0)
            tr.hold(f, np.array([x]), held)
            n += int(f[0])
        assert n == expect
    held = np.zeros(1)
    n = 0
    for k, x in enumerate(t + 10.0):
        f = tr.fires(tr.relative(0.5, 1.0), np.array([x]), held, k == 0)
        tr.hold(f, np.array([x]), held)
        n += int(f[0])
    assert n < 10      # geometric spacing: each event waits for half the held value


def test_constructors_validate():
    with pytest.raises(ValueError):
        tr.relative(1.0, 1.0)
    with pytest.raises(ValueError):
        tr.fixed(0.0)
    with pytest.raises(ValueError):
        tr.make_trigger("sometimes")
    assert tr.make_trigger("relative", 0.6, 1.0) == tr.relative(0.6, 1.0)
    assert tr.make_trigger("periodic").name == "periodic"
