"""The book's published Aerosonde values (aircraft/aerosonde/book_values.yaml) and this
project's model in the book's layout (aircraft/book.py)."""

import numpy as np
import pytest

from ptetc_fdm.aircraft import book as B
from ptetc_fdm.aircraft import envelope, linear
from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion, load_stall
from ptetc_fdm.errors import ConfigError

PATH = coefficient_file("aerosonde")


@pytest.fixture(scope="module")
def book():
    return B.load_book(B.book_file("aerosonde"))


def test_the_book_drag_reproduces_the_published_trim(book):
    """book_values.yaml's drag_model: the supplement's propeller and this solver on
    C_D_p = 0 give the published alpha, elevator and throttle (printed to 6 decimals)."""
    p, pr, st = load_params(PATH), load_propulsion(PATH), load_stall(PATH)
    got = B.book_model_trim(p, pr, book.trim["Va_mps"], st.e, 0.0)
    assert got["residual"] < 1e-12
    for key in ("alpha_rad", "elevator_rad", "throttle"):
        assert got[key] == pytest.approx(book.trim[key], abs=1.5e-6), key
    # with the file's own parasitic drag the throttle is another one: not comparable
    assert B.book_model_trim(p, pr, 25.0, st.e, 0.043)["throttle"] > book.trim["throttle"] + 0.05


def test_our_linear_model_in_the_book_layout_matches_its_aerodynamic_entries(book):
    """The entries that depend on the aerodynamics alone agree to 0.5 %; the modes to 1 %
    except the phugoid (drag and the propeller's dT/dV: the book's trim has no parasitic drag)."""
    p, pr = load_params(PATH), load_propulsion(PATH)
    t = envelope.powered_trim(p, pr, 25.0)
    a, b = linear.jacobians(p, t.trim.state, t.trim.thrust_N, t.trim.surfaces_rad)
    ours = B.book_layout(p, a, b, t.trim.alpha_rad, *B.throttle_derivatives(p, pr, 25.0, t.throttle))
    theirs = {"A_lon": book.A_lon, "B_lon": book.B_lon, "A_lat": book.A_lat, "B_lat": book.B_lat}
    mine, published = B.transfer_coefficients(ours, 25.0), B.transfer_coefficients(theirs, 25.0)
    for k in ("a_phi1", "a_phi2", "a_theta1", "a_theta2", "a_theta3"):
        assert mine[k] == pytest.approx(published[k], rel=5e-3), k
    assert ours["A_lon"][4, 3] == pytest.approx(25.0, rel=1e-3)      # h_dot = V theta: h is up
    m_ours, m_book = B.named_eigenvalues(ours["A_lon"], ours["A_lat"]), B.named_eigenvalues(book.A_lon, book.A_lat)
    assert set(m_book) == {"short period", "phugoid", "roll subsidence", "dutch roll", "spiral"} == set(m_ours)
    for name in ("short period", "roll subsidence", "dutch roll", "spiral"):
        assert abs(m_ours[name] - m_book[name]) < 0.01 * abs(m_book[name]), name
    assert abs(m_ours["phugoid"] - m_book["phugoid"]) > 0.01 * abs(m_book["phugoid"])


def test_a_book_file_with_a_wrong_matrix_is_one_error(tmp_path):
    bad = tmp_path / "book_values.yaml"
    bad.write_text("trim: {Va_mps: 25, alpha_rad: 0.05, elevator_rad: -0.1, throttle: 0.6}\n"
                   "A_lon: [[1, 2], [3, 4]]\nB_lon: []\nA_lat: []\nB_lat: []\n")
    with pytest.raises(ConfigError) as exc:
        B.load_book(bad)
    assert [(e.field, e.reason) for e in exc.value.errors] == [("A_lon", "must be a 5 x 5 matrix of numbers")]
    assert np.array(B.load_book(B.book_file("aerosonde")).A_lon).shape == (5, 5)
