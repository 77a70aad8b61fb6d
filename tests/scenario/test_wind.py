"""The wind section: off by default, every field checked, one line per problem."""

import numpy as np
import pytest

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.scenario.schema import load

PAPER = load("scenarios/paper.yaml")


def test_off_by_default():
    assert PAPER.wind is None and PAPER.wind_spec() is None


def test_initial_air_data_are_in_the_wind_of_t0():
    sc = PAPER.with_changes({"wind.steady_ned_mps": [0.0, 5.0, 0.0]})
    x0, x0_still = sc.initial_states(), PAPER.initial_states()
    from ptetc_fdm.aircraft.model import air_data, body_to_ned, matTvec
    air = x0[:, 3:6] - matTvec(body_to_ned(np.ascontiguousarray(x0[:, 6:9])), np.tile([0, 5.0, 0], (3, 1)))
    np.testing.assert_allclose(air, x0_still[:, 3:6], atol=1e-12)
    np.testing.assert_allclose(air_data(air)[0], [u.V_mps for u in PAPER.uavs])


@pytest.mark.parametrize("change, field", [
    ({"wind.steady_ned_mps": [0.0, "sin(", 0.0]}, "wind.steady_ned_mps"),
    ({"wind.gusts": [{"start_s": 1.0, "duration_s": 0.0, "amplitude_mps": 1.0, "direction_ned": [1, 0, 0]}]},
     "wind.gusts[0].duration_s"),
    ({"wind.gusts": [{"start_s": 1.0, "duration_s": 1.0, "amplitude_mps": 1.0, "direction_ned": [0, 0, 0]}]},
     "wind.gusts[0].direction_ned"),
    ({"wind.gusts": [{"start_s": 1.0, "duration_s": 2.0, "amplitude_mps": 1.0, "direction_ned": [1, 0, 0]},
                     {"start_s": 2.0, "duration_s": 1.0, "amplitude_mps": 1.0, "direction_ned": [1, 0, 0]}]},
     "wind"),
    ({"wind.turbulence": {"severity": "extreme"}}, "wind.turbulence.severity"),
    ({"wind.turbulence": {"scale_lengths_m": [1.0, -1.0, 1.0]}}, "wind.turbulence.scale_lengths_m"),
    ({"wind.turbulence": {"windspeed_20ft_mps": 0.0}}, "wind.turbulence.windspeed_20ft_mps"),
    ({"wind.gust": []}, "wind.gust"),
])
def test_bad_wind_fields_name_their_field(change, field):
    with pytest.raises(ConfigError) as info:
        PAPER.with_changes(change)
    assert any(e.field == field for e in info.value.errors), [str(e) for e in info.value.errors]


def test_missing_series_file_is_one_line(tmp_path):
    sc = PAPER.with_changes({"wind.series": str(tmp_path / "none.csv")})
    with pytest.raises(ConfigError, match="cannot read the wind series"):
        sc.wind_spec()


def test_run_refuses_scale_lengths_on_jsbsim_before_flying(tmp_path):
    from ptetc_fdm.sim import runner

    sc = PAPER.with_changes({"wind.turbulence": {"scale_lengths_m": [100.0, 100.0, 50.0]}})
    runner.build(sc, plant="analytic")
    with pytest.raises(ConfigError) as info:
        runner.build(sc, plant="jsbsim")
    assert any(e.field == "wind.turbulence.scale_lengths_m" for e in info.value.errors)


def _series_file(tmp_path, scen, steps=None):
    """A still-air series on the scenario's grid (steps rows per UAV; default: the run's)."""
    from ptetc_fdm.world import wind as W

    k = scen.n_steps + 1 if steps is None else steps
    t = np.arange(k) * scen.dt_s
    s = W.WindSeries(t, np.zeros((k, scen.n_uav, 3)), np.zeros((k, scen.n_uav, 3)))
    path = tmp_path / "w.csv"
    np.savetxt(path, s.table(), delimiter=",", header=",".join(W.SERIES_COLUMNS), comments="", fmt="%.17g")
    return path


def test_a_series_is_refused_on_jsbsim_and_by_the_crosscheck_never_ignored(tmp_path):
    """Before: JSBSimPlant.set_wind skipped the series (the run flew still air, exit 0)."""
    from ptetc_fdm.sim import runner
    from ptetc_fdm.studies.crosscheck import crosscheck

    short = PAPER.with_changes({"duration_s": 0.01})
    sc = short.with_changes({"wind.series": str(_series_file(tmp_path, short))})
    runner.build(sc, plant="analytic")
    with pytest.raises(ConfigError) as info:
        runner.build(sc, plant="jsbsim")
    assert [e.field for e in info.value.errors] == ["wind.series"]
    assert "JSBSim flies its own wind models" in info.value.reason
    cross = schema.load("scenarios/crosscheck.yaml").with_changes({"duration_s": 0.01})
    cross = cross.with_changes({"wind.series": str(_series_file(tmp_path, cross))})
    with pytest.raises(ConfigError, match="wind.series: the cross-check flies JSBSim's own wind models"):
        crosscheck(cross, tmp_path / "x")
    assert not (tmp_path / "x").exists()


def test_validate_checks_the_series_against_the_runs_grid(tmp_path):
    """Before: a series on another grid passed build (validate OK) and was refused by the plant
    once the run flew; one that ended early was flown with its last row held."""
    from ptetc_fdm.sim import runner

    short = PAPER.with_changes({"duration_s": 0.01})
    sc = short.with_changes({"wind.series": str(_series_file(tmp_path, short, steps=5))})
    with pytest.raises(ConfigError, match=r"w.csv: line \d+: ends at t = 0.004 s: the series must cover"):
        runner.build(sc, plant="analytic")
    coarse = short.with_changes({"dt_s": 0.002})
    sc = short.with_changes({"wind.series": str(_series_file(tmp_path, coarse))})
    with pytest.raises(ConfigError, match="w.csv: line 5: t_s = 0.002, expected 0.001"):
        runner.build(sc, plant="analytic")


@pytest.mark.parametrize("expr, t", [("1/(t-0.03)", "0.03"), ("sqrt(0.02-t)", "0.02025"), ("log(0.02-t)", "0.02"),
                                     ("1/t", "0"), ("tan(10*pi*t)", "0.05")])
def test_a_wind_expression_is_checked_over_the_whole_run(expr, t):
    """Before: finite at t = 0 was enough for validate (exit 0); the run then stopped on a
    non-finite state (or an inf wind at t = 0 reached the initial state)."""
    from ptetc_fdm.sim import runner

    sc = PAPER.with_changes({"duration_s": 0.05, "wind.steady_ned_mps": [expr, 0.0, 0.0]})
    with pytest.raises(ConfigError) as info:
        runner.build(sc, plant="jsbsim")
    assert info.value.field == "wind.steady_ned_mps[0]" and f"at t = {t} s" in info.value.reason
    if expr != "1/t":                       # the same expression over a run that ends before it fails
        runner.build(sc.with_changes({"duration_s": 0.01}), plant="analytic")


def test_negative_seeds_are_refused_where_they_are_read():
    """Before: wind.turbulence.seed -1 passed validate and the run died in numpy's SeedSequence
    (internal error, exit 1)."""
    for change in ({"wind.turbulence": {"seed": -1}}, {"seed": -1}):
        with pytest.raises(ConfigError, match="greater than or equal to 0"):
            PAPER.with_changes(change)
    assert PAPER.with_changes({"wind.turbulence": {"seed": 0}}).wind.turbulence.seed == 0
