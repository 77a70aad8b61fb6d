"""Both plants under wind: JSBSim's own models give what the scenario asked; the analytic
plant's aerodynamics see the air-relative velocity and the turbulent rates."""

import math

import numpy as np
import pytest

from ptetc_fdm.aircraft.model import body_to_ned, matTvec
from ptetc_fdm.aircraft.params import load_params
from ptetc_fdm.expressions import parse
from ptetc_fdm.plants.analytic import AnalyticPlant
from ptetc_fdm.plants.jsbsim import JSBSimPlant
from ptetc_fdm.world import turbulence as T
from ptetc_fdm.world import wind as W

DT = 0.001


def _x0(n=1, V=20.0):
    x0 = np.zeros((n, 12))
    x0[:, 2], x0[:, 3], x0[:, 7] = -100.0, V, 0.02
    return x0


def _fly(plant, x0, steps):
    n = x0.shape[0]
    z = np.zeros((n, 3))
    obs = [plant.reset(x0, np.full(n, 700.0), z)]
    for _ in range(steps):
        obs.append(plant.step(np.full(n, 700.0), z, z, z))
    return np.array(obs), np.array(plant.wind_record)


def test_jsbsim_total_wind_is_the_steady_wind_and_the_gust():
    spec = W.WindSpec((parse(1.0), parse("4 + sin(3*t)"), parse(0.5)),
                      (W.Gust(0.2, 0.3, 2.0, (0.0, 0.6, -0.8)),), None)
    plant = JSBSimPlant(load_params(), 1, DT)
    plant.set_wind(spec)
    obs, rec = _fly(plant, _x0(), 600)
    want = spec.deterministic(np.arange(601) * DT)
    # every state but t = 0, where JSBSim's IC takes the horizontal wind only (docs/wind.md)
    np.testing.assert_allclose(rec[1:, 0, :3], want[1:], rtol=0, atol=1e-12)
    np.testing.assert_allclose(rec[0, 0, :2], want[0, :2], rtol=0, atol=1e-12)
    assert not rec[:, 0, 3:6].any()
    # airspeed = |v - R1^T w| at every state, ground speed |v|
    np.testing.assert_allclose(rec[:, 0, 6], obs[:, 0, 12])
    np.testing.assert_allclose(rec[:, 0, 7], np.linalg.norm(obs[:, 0, 3:6], axis=1))
    plant.close()


def test_jsbsim_turbulence_has_the_mil_spec_intensities_and_repeats():
    turb = W.Turbulence("milspec", 4, 15.4333, None, 3)
    spec = W.WindSpec((parse(0.0),) * 3, (), turb)
    plant = JSBSimPlant(load_params(), 2, DT)
    plant.set_wind(spec)
    obs, rec = _fly(plant, _x0(2), 10_000)
    plant.close()
    # JSBSim's own formulas (FGWinds.cpp): sigma_w = 0.1 w20, sigma_p = 1.9 sigma_w / sqrt(L_w b)
    (_, _, sig_w), (_, _, l_w) = T.low_altitude(100.0, turb.w20_mps)
    sig_p = 1.9 / math.sqrt(l_w * load_params().b) * sig_w
    w_std = rec[:, :, 2].std(axis=0)
    p_std = rec[:, :, 3].std(axis=0)
    # open loop the UAVs drift in altitude (the scale lengths with it): 10 s are 4
    # correlation times of w and 37 of p (statistical scatter about 35 % and 12 %)
    assert np.abs(obs[:, :, 2] + 100.0).max() < 40.0            # (sigma_p / sqrt(L_w): -13 % at 130 m)
    np.testing.assert_allclose(w_std, sig_w, rtol=0.5)
    np.testing.assert_allclose(p_std, sig_p, rtol=0.25)
    assert not np.allclose(rec[:, 0, 2], rec[:, 1, 2])       # a seed per UAV
    again = JSBSimPlant(load_params(), 2, DT)
    again.set_wind(spec)
    _, rec2 = _fly(again, _x0(2), 2000)
    np.testing.assert_array_equal(rec2, rec[:2001])           # same seed, same draws
    again.close()


def test_jsbsim_refuses_scale_lengths():
    spec = W.WindSpec((parse(0.0),) * 3, (), W.Turbulence("milspec", 4, 15.0, (100.0, 100.0, 50.0), 0))
    with pytest.raises(Exception, match="scale lengths"):
        JSBSimPlant(load_params(), 1, DT).set_wind(spec)


def test_analytic_plant_in_steady_wind_flies_the_still_air_motion_relative_to_the_air():
    """A uniform steady wind w: the air-relative motion is that of still air, the position
    moves by w t, and V, alpha, beta are the air data of v - R1^T w."""
    w = np.array([3.0, -4.0, 0.5])
    x0 = _x0()
    still, _ = _fly_still(x0, 500)
    windy = AnalyticPlant(load_params(), 1, DT)
    windy.set_wind(W.WindSpec(tuple(parse(c) for c in w), (), None), 500)
    x0w = x0.copy()
    x0w[:, 3:6] += matTvec(body_to_ned(x0[:, 6:9]), w[None, :])
    obs, rec = _fly(windy, x0w, 500)
    t = np.arange(501) * DT
    np.testing.assert_allclose(obs[:, 0, 0:3], still[:, 0, 0:3] + t[:, None] * w, atol=1e-9)
    np.testing.assert_allclose(obs[:, 0, 6:15], still[:, 0, 6:15], atol=1e-9)
    np.testing.assert_allclose(rec[:, 0, :3], np.tile(w, (501, 1)))
    assert not np.allclose(obs[:, 0, 3:6], still[:, 0, 3:6])        # u, v, w: ground-relative


def _fly_still(x0, steps):
    plant = AnalyticPlant(load_params(), x0.shape[0], DT)
    z = np.zeros((x0.shape[0], 3))
    obs = [plant.reset(x0, np.full(x0.shape[0], 700.0), z)]
    obs += [plant.step(np.full(x0.shape[0], 700.0), z, z, z) for _ in range(steps)]
    return np.array(obs), None


def test_analytic_plant_flies_a_recorded_series_and_refuses_another_step():
    """A JSBSim run's wind.csv-like series: the analytic plant's record is that series."""
    t = np.arange(11) * DT
    rng = np.random.default_rng(1)
    series = W.WindSeries(t, rng.normal(size=(11, 1, 3)), 0.01 * rng.normal(size=(11, 1, 3)))
    spec = W.WindSpec((parse(0.0),) * 3, (), None, series)
    plant = AnalyticPlant(load_params(), 1, DT)
    plant.set_wind(spec, 10)
    _, rec = _fly(plant, _x0(), 12)
    np.testing.assert_array_equal(rec[:11, 0, :3], series.wind[:, 0])
    np.testing.assert_array_equal(rec[11:, 0, 3:6], series.rates[-1:, 0].repeat(2, axis=0))   # held
    with pytest.raises(Exception, match="plant's step"):
        AnalyticPlant(load_params(), 1, 2 * DT).set_wind(spec, 10)


def test_jsbsim_plant_refuses_a_series_rather_than_ignore_it():
    """Before: set_wind kept JSBSim's own models and dropped the series without a word."""
    from ptetc_fdm.errors import ConfigError

    series = W.WindSeries(np.arange(3) * DT, np.ones((3, 1, 3)), np.zeros((3, 1, 3)))
    with pytest.raises(ConfigError, match="wind.series: JSBSim flies its own wind models, not a series"):
        JSBSimPlant(load_params(), 1, DT).set_wind(W.WindSpec((parse(0.0),) * 3, (), None, series))
