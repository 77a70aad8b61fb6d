"""A scenario's commanded speeds against its aircraft's envelope (scenario/envelope.py)."""

import numpy as np
import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_params, load_propulsion
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.scenario.envelope import check_envelope, commanded_extremes

AEROSONDE = schema.load("scenarios/aerosonde.yaml")


def _check(sc):
    path = coefficient_file(sc.aircraft)
    check_envelope(sc, load_params(path), load_propulsion(path), np.arange(sc.n_steps) * sc.dt_s)


def test_the_shipped_mission_is_inside_and_its_extremes_are_found():
    _check(AEROSONDE)
    (t_lo, v_lo), (t_hi, v_hi) = commanded_extremes(AEROSONDE, np.arange(AEROSONDE.n_steps) * AEROSONDE.dt_s)
    assert (t_lo, v_lo) == (0.0, 22.0) and 27.9 < v_hi <= 28.0 and 10.0 < t_hi <= 30.0


@pytest.mark.parametrize("speed,edge", [(40.0, "full throttle gives"), (12.0, "beyond alpha_max")])
def test_a_reference_outside_the_envelope_is_refused(speed, edge):
    sc = AEROSONDE.with_changes({"reference.speed_mps": {"initial": 22.0, "segments": [[5.0, speed, 1.0]]}})
    with pytest.raises(ConfigError) as exc:
        _check(sc)
    (err,) = exc.value.errors
    assert err.field == "reference.speed_mps"
    assert "outside the level-flight envelope of aerosonde (13.83 .. 32.6 m/s): no trim there" in err.reason
    assert edge in err.reason


def test_an_aircraft_without_propulsion_has_no_envelope_to_enforce():
    """Table 1's aircraft trims nowhere below 27.7 m/s; the paper commands 20 .. 60 m/s."""
    _check(schema.load("scenarios/paper.yaml"))
