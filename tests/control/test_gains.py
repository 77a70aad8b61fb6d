import numpy as np
import pytest

from ptetc_fdm.control import gains as G


def test_paper_schedule_values_and_switch():
    sch = G.paper_schedule()
    g0, g1 = sch.at(5.0), sch.at(10.5)
    assert g0.k11.tolist() == [20.0, 20.0, 20.0]
    assert g1.k11.tolist() == [20.0, 15.0, 20.0] and g1.k12.tolist() == [20.0, 15.0, 20.0]
    assert sch.at(10.0).k11[1] == 20.0          # switch acts for t > 10 s
    assert g0.k31.shape == (3, 3) and g0.k31[0].tolist() == [20.0, 25.0, 25.0]
    assert g0.k22[1].tolist() == [15.0, 15.0, 15.0]
    assert g0.chi_w1[2].tolist() == [1.0, 1.0, 0.01]
    idx = sch.schedule_indices(np.array([0.0, 10.0, 10.001, 40.0]))
    assert idx.tolist() == [0, 0, 1, 1]


def test_make_gains_checks():
    vals = dict(G.PAPER_GAINS)
    del vals["k11"]
    with pytest.raises(ValueError, match="missing"):
        G.make_gains(3, **vals)
    with pytest.raises(ValueError, match="must be > 0"):
        G.make_gains(3, **{**G.PAPER_GAINS, "gamma_v": 0.0})
    with pytest.raises(ValueError, match="shape"):
        G.make_gains(3, **{**G.PAPER_GAINS, "k11": [1.0, 2.0]})


def test_constants():
    c = G.paper_constants()
    assert (c.mu, c.Tc, c.Tf, c.varsigma) == (0.13, 3.0, 1.0, 0.1)
    assert G.paper_constants(Tf=G.RECOMMENDED_TF).Tf == 0.3
