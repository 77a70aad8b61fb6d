"""The NESC metric and the per-state comparison, on hand-made series."""

import numpy as np

from ptetc_fdm.crosscheck import compare, nesc_delta_pct
from ptetc_fdm.plants import OBS_NAMES


def test_nesc_metric():
    ref = np.array([[0.0], [2.0], [-4.0]])
    u = np.array([[0.1], [2.0], [-4.2]])
    np.testing.assert_allclose(nesc_delta_pct(u, ref), [100 * 0.2 / 4.0])


def test_nesc_metric_zero_reference():
    z = np.zeros((3, 2))
    out = nesc_delta_pct(z + [[0, 1e-9]], z)
    assert out[0] == 0.0 and np.isinf(out[1])


def test_compare_unwraps_angles():
    k, n = 50, 1
    ref = np.ones((k, n, len(OBS_NAMES)))
    psi = OBS_NAMES.index("psi_rad")
    ref[:, 0, psi] = np.linspace(3.0, 3.4, k)  # crosses +pi
    other = ref.copy()
    other[:, 0, psi] = np.angle(np.exp(1j * ref[:, 0, psi]))  # wrapped to (-pi, pi]
    out = compare(other, ref, 0.1, {})[0]["states"]
    assert out["psi_rad"]["delta_pct"] < 1e-9 and out["psi_rad"]["pass"]


def test_compare_flags_excess():
    ref = np.ones((10, 2, len(OBS_NAMES)))
    other = ref.copy()
    other[5, 1, 0] = 1.01
    other[5, 0, 3] = 1.02  # u_mps of UAV 1: 2 %, under its own 5 % tolerance
    out = compare(other, ref, 0.1, {"u_mps": 5.0})
    assert out[0]["states"]["x_m"]["pass"] and out[0]["states"]["u_mps"]["pass"]
    assert not out[1]["states"]["x_m"]["pass"]
    assert abs(out[1]["states"]["x_m"]["delta_pct"] - 1.0) < 1e-9
