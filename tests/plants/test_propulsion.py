"""The Aerosonde's thrust through the throttle on both plants: the mapping, JSBSim's motor and
propeller against the book model, and level flight at the book's 25 m/s trim on JSBSim."""

import math

import numpy as np
import pytest

from ptetc_fdm.aircraft import propulsion as P
from ptetc_fdm.aircraft.jsbsim_xml import N_PER_LBF
from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion
from ptetc_fdm.aircraft.trim import trim_level
from ptetc_fdm.plants import make_plant

AEROSONDE = coefficient_file("aerosonde")
DT = 0.001


@pytest.fixture(scope="module")
def aircraft():
    p = load_params(AEROSONDE)
    return p, load_propulsion(AEROSONDE), trim_level(p, 25.0)


def _level(n, speed, alpha=0.0):
    x = np.zeros((n, 12))
    x[:, 2] = -100.0
    x[:, 3], x[:, 5], x[:, 7] = speed * math.cos(alpha), speed * math.sin(alpha), alpha
    return x


def test_jsbsim_propeller_gives_the_book_thrust(aircraft):
    """At alpha = 0 (axial inflow = airspeed) JSBSim's spun-up propeller gives the book model's
    steady thrust of the throttle the mapping chose (the tables' interpolation: < 0.3 %)."""
    p, pr, _ = aircraft
    points = [(15.0, 0.5), (20.0, 0.3), (25.0, 0.77), (30.0, 1.0)]
    speed = np.array([v for v, _ in points])
    throttle = np.array([t for _, t in points])
    book = P.thrust_of_throttle(pr, p.rho, speed, throttle)
    plant = make_plant("jsbsim", p, len(points), DT, aircraft="aerosonde")
    x = _level(len(points), 1.0)
    x[:, 3] = speed
    plant.reset(x, book, np.zeros((len(points), 3)))
    assert np.allclose(P.throttle_for_thrust(pr, p.rho, speed, book), throttle, atol=1e-9)
    assert np.allclose(plant.applied[:, 0], book, rtol=3e-3), (plant.applied[:, 0], book)
    rpm = np.array([f["propulsion/engine/propeller-rpm"] for f in plant.fdms])
    assert np.allclose(rpm, P.propeller_speed(pr, p.rho, speed, throttle) * 60 / (2 * math.pi), rtol=1e-3)
    plant.close()


def test_jsbsim_trimmed_level_flight_at_25_mps(aircraft):
    """The book's trim speed: with the throttle the mapping gives for the twin's trim thrust,
    JSBSim's engine makes that thrust (1 %), it balances JSBSim's own drag (3 %), and the
    aircraft holds speed and height for a second."""
    p, pr, tr = aircraft
    plant = make_plant("jsbsim", p, 1, DT, aircraft="aerosonde")
    surfaces = np.array([tr.surfaces_rad])
    obs = plant.reset(_level(1, 25.0, tr.alpha_rad), [tr.thrust_N], surfaces)
    assert plant.applied[0, 0] == pytest.approx(tr.thrust_N, rel=0.01)
    fdm = plant.fdms[0]
    drag = abs(fdm["forces/fwx-aero-lbs"]) * N_PER_LBF          # (JSBSim reports the drag positive here)
    assert plant.applied[0, 0] * math.cos(obs[0, 13]) == pytest.approx(drag, rel=0.03)
    zero = np.zeros((1, 3))
    for _ in range(1000):
        obs = plant.step(np.array([tr.thrust_N]), surfaces, zero, zero)
    assert obs[0, 12] == pytest.approx(25.0, rel=0.005)
    assert abs(obs[0, 2] + 100.0) < 0.5
    assert 0.5 < plant.throttle[0] < 1.0
    plant.close()


def test_analytic_plant_flies_the_command_inside_the_throttle_range(aircraft):
    p, pr, tr = aircraft
    plant = make_plant("analytic", p, 2, DT, aircraft="aerosonde")
    surfaces = np.tile(tr.surfaces_rad, (2, 1))
    plant.reset(_level(2, 25.0, tr.alpha_rad), np.full(2, tr.thrust_N), surfaces)
    zero = np.zeros((2, 3))
    plant.step(np.array([tr.thrust_N, 200.0]), surfaces, zero, zero)   # 200 N: beyond full throttle
    assert plant.applied[0, 0] == pytest.approx(tr.thrust_N, rel=1e-9)
    assert plant.throttle[1] == 1.0
    assert plant.applied[1, 0] == pytest.approx(P.thrust_of_throttle(pr, p.rho, 25.0, 1.0), rel=1e-6)
    assert plant.applied[1, 0] < 50.0


def test_table1_plants_have_no_throttle():
    p = load_params()
    for kind in ("analytic", "jsbsim"):
        plant = make_plant(kind, p, 1, DT)
        assert plant.propulsion is None and plant.applied is None
        plant.close()


ACTUATORS = """
actuators:
  aileron: {limit: {value: 25.0, unit: deg}, time_constant: {value: 0.02, unit: s}}
  elevator: {limit: {value: 25.0, unit: deg}, time_constant: {value: 0.02, unit: s},
             rate_limit: {value: 200.0, unit: deg/s}}
  rudder: {limit: {value: 25.0, unit: deg}}
  thrust: {max: {value: 20.0, unit: N}}
"""


def _actuated(tmp_path, extra=ACTUATORS):
    folder = tmp_path / "aerosonde_actuated"
    folder.mkdir()
    (folder / "coefficients.yaml").write_text(AEROSONDE.read_text() + extra)
    return folder


def test_surface_actuators_with_propulsion_on_both_plants(tmp_path, aircraft):
    """An actuators section with the propulsion: the surfaces through their FCS actuators (the same
    discrete model on both plants), the thrust command bounded by the thrust channel's range."""
    from ptetc_fdm.aircraft.params import load_actuators, searching

    p, pr, tr = aircraft
    folder = _actuated(tmp_path)
    act = load_actuators(folder / "coefficients.yaml")
    surfaces = np.array([tr.surfaces_rad])
    step = surfaces.copy()
    step[0, 1] -= math.radians(5.0)
    zero = np.zeros((1, 3))
    applied = {}
    with searching([tmp_path]):
        for kind in ("analytic", "jsbsim"):
            plant = make_plant(kind, p, 1, DT, aircraft=folder.name, actuators=act)
            plant.reset(_level(1, 25.0, tr.alpha_rad), [tr.thrust_N], surfaces)
            rows = []
            for k in range(200):
                plant.step(np.array([100.0]), step if k >= 10 else surfaces, zero, zero)
                rows.append(plant.applied.copy())
            applied[kind] = np.array(rows)[:, 0]
            assert plant.throttle[0] < 1.0            # 100 N bounded to the channel's 20 N: within full throttle
            plant.close()
    a, j = applied["analytic"], applied["jsbsim"]
    assert np.allclose(a[:, 0], 20.0, rtol=1e-9)                       # the bounded command, flown ideally
    assert np.all(np.abs(j[120:, 0] - 20.0) < 0.3)                     # JSBSim's engine, spun up (~0.1 s)
    de = np.radians(5.0)
    assert abs(a[15, 2] - tr.surfaces_rad[1]) < 0.9 * de              # the lag: not there yet at 5 ms
    # JSBSim takes a step's command in its last frame only (input_delay_steps = 1): 3 frames of the
    # 200 deg/s rate limit apart at most
    assert np.max(np.abs(a[:, 2] - j[:, 2])) < 3 * 0.25e-3 * math.radians(200.0) + 1e-6
    assert a[-1, 2] == pytest.approx(j[-1, 2], abs=1e-5)
    assert a[-1, 2] == pytest.approx(tr.surfaces_rad[1] - de, abs=1e-3)


def test_thrust_dynamics_refused_with_propulsion(tmp_path):
    from ptetc_fdm.aircraft.params import load_table
    from ptetc_fdm.errors import ConfigError

    extra = ACTUATORS.replace("thrust: {max: {value: 20.0, unit: N}}",
                              "thrust: {max: {value: 20.0, unit: N}, time_constant: {value: 0.1, unit: s}}")
    with pytest.raises(ConfigError) as info:
        load_table(_actuated(tmp_path, extra) / "coefficients.yaml")
    assert info.value.field == "actuators.thrust.time_constant"
