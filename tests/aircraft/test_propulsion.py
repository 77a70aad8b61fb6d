"""The Aerosonde's motor and propeller: the book model, its inverse, and the checks of the section."""

import math

import numpy as np
import pytest

from ptetc_fdm.aircraft import propulsion as P
from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion, load_table
from ptetc_fdm.errors import ConfigError

AEROSONDE = coefficient_file("aerosonde")


@pytest.fixture(scope="module")
def pr():
    return load_propulsion(AEROSONDE)


def test_values_of_the_supplement(pr):
    assert (pr.D_prop, pr.KV, pr.R_motor, pr.i0, pr.V_max) == (0.508, 145.0, 0.042, 1.5, 44.4)
    assert (pr.C_T0, pr.C_T1, pr.C_T2) == (0.09357, -0.06044, -0.1079)
    assert (pr.C_Q0, pr.C_Q1, pr.C_Q2) == (0.005230, 0.004970, -0.01664)
    assert P.back_emf_constant(pr) == pytest.approx(0.06586, rel=1e-4)     # 60 / (2 pi 145) V s/rad


def test_steady_speed_balances_motor_and_propeller_torque(pr):
    rho, k = 1.2682, P.back_emf_constant(pr)
    for va, th in ((0.0, 1.0), (25.0, 0.77), (30.0, 0.5)):
        omega = P.propeller_speed(pr, rho, va, th)
        motor = k * ((pr.V_max * th - k * omega) / pr.R_motor - pr.i0)
        assert motor == pytest.approx(P.propeller_torque(pr, rho, va, omega), rel=1e-9)
        j = 2 * math.pi * va / (omega * pr.D_prop)
        thrust = rho * pr.D_prop ** 4 * P.thrust_coefficient(pr, j) * omega ** 2 / (4 * math.pi ** 2)
        assert P.thrust_of_throttle(pr, rho, va, th) == pytest.approx(thrust, rel=1e-9)


def test_throttle_mapping_inverts_the_model_inside_the_range(pr):
    rho = 1.2682
    va = np.array([15.0, 20.0, 25.0, 25.0, 30.0])
    thrust = np.array([4.0, 6.4, 9.3, 20.0, 13.7])
    th = P.throttle_for_thrust(pr, rho, va, thrust)
    assert np.all((th > 0.0) & (th < 1.0))
    assert np.allclose(P.thrust_of_throttle(pr, rho, va, th), thrust, rtol=1e-9)


def test_throttle_clipped_outside_the_range(pr):
    rho = 1.2682
    assert P.throttle_for_thrust(pr, rho, 25.0, 500.0) == 1.0       # beyond full throttle
    low = P.throttle_for_thrust(pr, rho, 25.0, -50.0)            # below the working branch's least thrust
    above = np.linspace(low, 1.0, 50)
    assert 0.0 <= low < 0.3
    assert np.all(P.thrust_of_throttle(pr, rho, 25.0, above) >= P.thrust_of_throttle(pr, rho, 25.0, low) - 1e-9)
    full = P.thrust_of_throttle(pr, rho, 25.0, 1.0)
    assert 30.0 < full < 45.0                                        # 37.8 N at 25 m/s


def test_level_flight_at_the_book_speed_needs_three_quarter_throttle(pr):
    p = load_params(AEROSONDE)
    need = P.level_flight_thrust(p._asdict(), 25.0)
    assert 8.0 < need < 11.0                                         # 9.7 N of drag at 25 m/s
    assert 0.6 < P.throttle_for_thrust(pr, p.rho, 25.0, need) < 0.9


def corrupt(tmp_path, old, new):
    text = AEROSONDE.read_text()
    assert old in text
    path = tmp_path / "coefficients.yaml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old,new,field,reason", [
    ("V_max: {value: 44.4,", "V_max: {value: 11.1,", "propulsion", "cannot produce the trim thrust"),
    ("check_speed: {value: 25.0,", "check_speed: {value: 40.0,", "propulsion", "cannot produce the trim thrust"),
    ("C_T0: {value: 0.09357,", "C_T0: {value: -0.09357,", "propulsion.C_T0.value", "must be > 0"),
    ("KV: {value: 145.0, unit: rpm/V", "KV: {value: 145.0, unit: rad/s/V", "propulsion.KV.unit", "must be"),
    ("R_motor: {value: 0.042,", "R_motor: {value: .nan,", "propulsion.R_motor.value", "finite"),
    ("  i0: {value: 1.5, unit: A", "  i1: {value: 1.5, unit: A", "propulsion.i0", "missing"),
])
def test_bad_propulsion_refused(tmp_path, old, new, field, reason):
    with pytest.raises(ConfigError) as info:
        load_table(corrupt(tmp_path, old, new))
    assert any(e.field == field and reason in e.reason for e in info.value.errors), str(info.value)
