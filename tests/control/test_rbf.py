import numpy as np
import pytest

from ptetc_fdm.control import rbf


def test_grid_net_and_energy():
    net = rbf.grid_net([[0.0, 1.0], [-1.0, 0.0, 1.0]], [1.0, 0.5])
    assert net.centres.shape == (6, 2)
    z = np.array([[0.0, -1.0], [10.0, 10.0]])
    h = rbf.basis(z, net.centres, net.widths)
    assert h.shape == (2, 6) and h[0, 0] == pytest.approx(1.0)
    e = rbf.energy(z, net.centres, net.widths)
    assert 1.0 <= e[0] <= 6.0 and e[1] < 1e-12


def test_widths_checked():
    with pytest.raises(ValueError):
        rbf.grid_net([[0.0], [1.0]], [1.0])
    with pytest.raises(ValueError):
        rbf.grid_net([[0.0]], [0.0])
