"""Tests for ptetc_fdm.world.disturbances."""

import numpy as np
import pytest

from ptetc_fdm.world.disturbances import PAPER_DV, PAPER_DW, DisturbanceError, Disturbances
from ptetc_fdm.expressions import parse

T = np.linspace(0, 40, 4001)


def test_paper_disturbances():
    dv, dw = Disturbances.paper().sample(T)
    assert dv.shape == dw.shape == (T.size, 3, 3)
    want_v = np.column_stack((0.25 * np.sin(T), 0.4 * np.cos(2 * T), 0.3 * np.cos(T)))
    want_w = np.column_stack((0.3 * np.cos(2 * T), 0.5 * np.sin(2 * T), 0.25 * np.sin(T)))
    for i in range(3):
        np.testing.assert_allclose(dv[:, i], want_v)
    np.testing.assert_array_equal(dw[:, 0], 0.0)
    np.testing.assert_allclose(dw[:, 1], want_w)
    np.testing.assert_allclose(dw[:, 2], want_w)


def test_none():
    d = Disturbances.none(4)
    dv, dw = d.sample(T)
    assert d.n == 4 and dv.shape == (T.size, 4, 3) and not dv.any() and not dw.any()


def test_data_forms_agree():
    per_uav = Disturbances.from_data([PAPER_DV, PAPER_DV, PAPER_DV], [None, PAPER_DW, PAPER_DW], 3)
    direct = Disturbances([[parse(c) for c in PAPER_DV]] * 3, [None, PAPER_DW, PAPER_DW])
    ref_v, ref_w = Disturbances.paper().sample(T)
    for d in (per_uav, direct):
        dv, dw = d.sample(T)
        np.testing.assert_array_equal(dv, ref_v)
        np.testing.assert_array_equal(dw, ref_w)
    dv, _ = Disturbances.from_data({2: [1, 0, "t"]}, None, 3).sample(np.array([2.0]))
    np.testing.assert_array_equal(dv[0], [[0, 0, 0], [1, 0, 2], [0, 0, 0]])


def test_n_equals_three_is_not_ambiguous():
    # three components (all UAVs) vs three UAVs (each a list) are told apart by type
    dv, _ = Disturbances.from_data([1, 2, 3], None, 3).sample(np.array([0.0]))
    np.testing.assert_array_equal(dv[0], [[1, 2, 3]] * 3)
    dv, _ = Disturbances.from_data([[1, 2, 3], None, None], None, 3).sample(np.array([0.0]))
    np.testing.assert_array_equal(dv[0], [[1, 2, 3], [0, 0, 0], [0, 0, 0]])


@pytest.mark.parametrize("dv,dw,message,field", [
    (["x", 0, 0], None, "unknown name 'x'", "d_v[1][x]"),
    ({4: [0, 0, 0]}, None, "from 1 to 3", "d_v"),
    ([[0, 0, 0]] * 2, None, "one entry per UAV (3)", "d_v"),
    (None, [[0, 0], None, None], "three components", "d_w[1]"),
    (None, "sin(t)", "expected three components", "d_w"),
    (None, {2: [0, "log(t)", 0]}, "not finite at t = 0 s", "d_w[2][y]"),
])
def test_errors(dv, dw, message, field):
    with pytest.raises(DisturbanceError) as info:
        Disturbances.from_data(dv, dw, 3).sample(T)
    assert message in str(info.value)
    assert info.value.field == field


def test_mismatched_counts():
    with pytest.raises(DisturbanceError, match="need the same number"):
        Disturbances([None, None], [None])
