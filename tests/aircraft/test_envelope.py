"""The level-flight envelope of an aircraft with a propeller (aircraft/envelope.py)."""

import math

import pytest

from ptetc_fdm.aircraft import envelope as E
from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion
from ptetc_fdm.aircraft.propulsion import thrust_of_throttle
from ptetc_fdm.aircraft.trim import NoTrim


@pytest.fixture(scope="module")
def aerosonde():
    path = coefficient_file("aerosonde")
    return load_params(path), load_propulsion(path)


def test_the_trim_throttle_gives_the_trim_thrust(aerosonde):
    p, pr = aerosonde
    t = E.powered_trim(p, pr, 25.0)
    assert 0.0 < t.throttle < 1.0 and t.trim.thrust_N < t.full_thrust_N
    assert float(thrust_of_throttle(pr, p.rho, 25.0, t.throttle)) == pytest.approx(t.trim.thrust_N, rel=1e-9)


def test_the_envelope_ends_at_the_lift_below_and_at_full_throttle_above(aerosonde):
    p, pr = aerosonde
    lo, hi = E.speed_range(p, pr)
    assert 10.0 < lo < hi < 40.0
    for v in (lo + 0.02, 0.5 * (lo + hi), hi - 0.02):
        E.powered_trim(p, pr, v)
    with pytest.raises(NoTrim, match="beyond alpha_max"):
        E.powered_trim(p, pr, lo - 0.02)
    with pytest.raises(NoTrim, match="full throttle gives"):
        E.powered_trim(p, pr, hi + 0.02)
    # at the top the trim thrust is the full-throttle thrust
    t = E.powered_trim(p, pr, hi)
    assert t.throttle == pytest.approx(1.0, abs=2e-3) and math.isclose(t.trim.thrust_N, t.full_thrust_N, rel_tol=2e-3)
