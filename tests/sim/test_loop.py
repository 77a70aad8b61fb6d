"""The closed loop on the analytic plant: convergence, delay tolerance, failure paths."""

import numpy as np
import pytest

from ptetc_fdm.control import ptetc as P
from ptetc_fdm.control import triggers
from ptetc_fdm.errors import SimulationStopped
from ptetc_fdm.sim.loop import ArrayRecorder, run_closed_loop, trigger_statistics
from tests.control import paper_case as pc

DEG = np.pi / 180


def _errors(case, rec, after):
    n = rec.n
    t = rec.t[:n]
    m = t >= after
    dv = np.abs(rec.obs[:n, :, 12] - case["refs"].V_d[:n, None])[m]
    da = np.abs(rec.obs[:n, :, 6:9] - case["refs"].att_d[:n, None, :])[m] / DEG
    return dv.max(), da.max()


def test_paper_scenario_3s_relative_converges():
    case = pc.build(3.0, trigger="relative")
    res = pc.run(case)
    rec = res.recorder
    assert res.stopped is None and res.steps == 3000 and rec.n == 3000
    assert res.monitor.violations.sum() == 0
    dv, da = _errors(case, rec, 0.5)
    assert dv < 0.5 and da < 0.5
    ev = np.abs(rec.signal("e_v_mps")[500:])
    assert ev.max() < 0.5
    # the relative rule sends far less than every step, never twice at once
    n_thrust = rec.fired_thrust.sum(axis=0)
    assert np.all(n_thrust < 0.5 * 3000) and np.all(rec.fired_thrust[0])
    t, uav, value = rec.events("thrust")
    assert t.shape == uav.shape == value.shape and t.shape[0] == n_thrust.sum()
    np.testing.assert_array_equal(value, rec.thrust_held[rec.fired_thrust])
    ts, us, vs = rec.events("surfaces")
    assert vs.shape == (ts.shape[0], 3)
    # held values change only at events
    changed = np.any(np.diff(rec.surf_held[:rec.n], axis=0) != 0.0, axis=2)
    assert not np.any(changed & ~rec.fired_surf[1:rec.n])


def test_one_step_input_delay_is_tolerated():
    """JSBSim's frame order delays an input by one step; the law must not care."""
    case = pc.build(1.5, trigger="relative", delay=1)
    res = pc.run(case)
    assert res.stopped is None and res.monitor.violations.sum() == 0
    dv, da = _errors(case, res.recorder, 0.5)
    assert dv < 0.5 and da < 0.5


def test_band_exit_stops_with_message_and_keeps_log():
    case = pc.build(0.1, trigger="periodic")
    tight = P.StateBands(*(a.copy() for a in case["bands"]))
    tight.hi[20:, 2, 0] = 20.0          # UAV 3 speed may not exceed 20 m/s from step 20
    with pytest.raises(SimulationStopped) as info:
        run_closed_loop(case["plant"], case["controller"], case["tt"], case["st"], case["t"],
                        case["x0"], case["dist"], tight)
    exc = info.value
    msg = str(exc)
    assert msg.startswith("UAV 3: V = 20.") and "left its band (0, 20) m/s" in msg
    assert "t = 0.020 s (step 20)" in msg
    assert (exc.uav, exc.variable, exc.step) == (3, "V", 20)
    assert exc.time == pytest.approx(0.02) and exc.value > 20.0
    rec = exc.result.recorder
    assert rec.n == 21 and exc.result.stopped == msg
    assert np.all(np.isfinite(rec.thrust_cmd[:20])) and np.all(np.isnan(rec.thrust_cmd[20]))
    assert rec.obs[20, 2, 12] == exc.value
    assert exc.result.monitor.violations[2, 0] == 1


def test_band_exit_counted_when_not_stopping():
    case = pc.build(0.1, trigger="periodic")
    tight = P.StateBands(*(a.copy() for a in case["bands"]))
    tight.hi[20:, 2, 0] = 20.0
    res = run_closed_loop(case["plant"], case["controller"], case["tt"], case["st"], case["t"],
                          case["x0"], case["dist"], tight, stop_on_band_exit=False)
    assert res.stopped is None
    assert res.monitor.violations[2, 0] == 80
    assert res.monitor.worst[2, 0] < 0.0 and res.monitor.worst_step[2, 0] >= 20
    assert res.monitor.summary()["UAV 3"]["V"]["violations"] == 80


def test_transform_domain_exit_stops():
    # UAV 1 starts at 4.9 deg roll: inside its state band (5 deg) but, on the line 1-2-3,
    # its consensus error 1.05 * 4.9 deg exceeds the network error band
    # 1.05 * 5 - 0.05 * 12.5 = 4.625 deg.
    case = pc.build(0.05, trigger="periodic", x0=pc.paper_x0(roll=(4.9, 0.0, 0.0)))
    with pytest.raises(SimulationStopped, match=r"UAV 1: consensus error of roll = 5\.145 deg "
                                                 r"left its transform domain \(eq\. 11\) at t = 0\.000 s \(step 0\)"):
        pc.run(case)


class _NaNPlant:
    def __init__(self, plant, at):
        self.plant, self.at, self.k = plant, at, 0
        self.n_uav, self.dt, self.input_delay_steps = plant.n_uav, plant.dt, 0

    def reset(self, x0, thrust, surfaces):
        self.k = 0
        return self.plant.reset(x0, thrust, surfaces)

    def step(self, *args):
        obs = self.plant.step(*args)
        self.k += 1
        if self.k == self.at:
            obs = obs.copy()
            obs[1, 7] = np.nan
        return obs


def test_non_finite_state_stops():
    case = pc.build(0.05, trigger="periodic")
    plant = _NaNPlant(case["plant"], 5)
    with pytest.raises(SimulationStopped, match=r"UAV 2: theta_rad = nan is not finite at "
                                                 r"t = 0.005 s \(step 5\)") as info:
        run_closed_loop(plant, case["controller"], case["tt"], case["st"], case["t"],
                        case["x0"], case["dist"], case["bands"])
    assert info.value.result.recorder.n == 6


def test_inputs_checked():
    case = pc.build(0.01, trigger="relative")
    with pytest.raises(ValueError, match="thresholds"):
        run_closed_loop(case["plant"], case["controller"], triggers.periodic(), case["st"],
                        case["t"], case["x0"], case["dist"], case["bands"])
    with pytest.raises(ValueError, match="grid spacing"):
        run_closed_loop(case["plant"], case["controller"], case["tt"], case["st"],
                        case["t"] * 2, case["x0"], case["dist"], case["bands"])


def test_on_step_callback_and_custom_recorder():
    case = pc.build(0.02, trigger="fixed")
    seen = []
    rec = ArrayRecorder(20, 3)
    pc.run(case, recorder=rec, on_step=lambda k, t, obs, ht, hd, ft, fd: seen.append((k, ft.copy())))
    assert [k for k, _ in seen] == list(range(20)) and seen[0][1].all()
    assert rec.n == 20


def test_trigger_statistics():
    t = np.arange(10) * 0.001
    fired = np.zeros((10, 2), dtype=bool)
    fired[[0, 1, 5, 9], 0] = True
    fired[0, 1] = True
    s = trigger_statistics(fired, t)
    assert s["events"].tolist() == [4, 1]
    assert s["min_gap"][0] == pytest.approx(0.001) and s["median_gap"][0] == pytest.approx(0.004)
    assert s["one_step_share"][0] == pytest.approx(1 / 3) and np.isnan(s["min_gap"][1])
