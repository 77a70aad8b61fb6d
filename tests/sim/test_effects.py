"""Sensors and network in the closed loop: off is today's run, on is seeded and paired."""

import numpy as np
import pandas as pd
import pytest

from ptetc_fdm import api
from ptetc_fdm.cli import main
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.sim import effects, runner

BASE = schema.load("scenarios/paper.yaml").with_changes({"duration_s": 0.2, "plant": "analytic"})
STATE_COLUMNS = list(runner.LOG_HEADER)


def _sim(scenario, plant=None):
    return api.simulate(scenario, plant=plant)


@pytest.fixture(scope="module")
def ideal():
    return _sim(BASE)


def test_exact_sensors_and_ideal_links_fly_todays_run(ideal):
    """Zero errors, zero latency, no loss, broadcast every step: the same numbers as
    without the sections, only the new columns added."""
    run = _sim(BASE.with_changes(sensors={"attitude_deg": {}, "airspeed_mps": {}},
                                 network={"actuators": {}, "broadcast": {}}))
    assert list(run.log.columns) == STATE_COLUMNS + list(effects.MEAS_COLUMNS + effects.SENT_COLUMNS)
    pd.testing.assert_frame_equal(run.log[STATE_COLUMNS], ideal.log)
    obs = ideal.log[[c[len("meas_"):] for c in effects.MEAS_COLUMNS]].to_numpy()
    assert np.array_equal(run.log[list(effects.MEAS_COLUMNS)].to_numpy(), obs)
    assert (run.events["status"] == "delivered").all()
    assert np.array_equal(run.events["t_delivered_s"], run.events["t_s"])
    pd.testing.assert_frame_equal(run.events[list(runner.EVENT_COLUMNS)], ideal.events)


NOISY = BASE.with_changes(sensors={"airspeed_mps": {"sigma": 0.01}, "rates_degps": {"sigma": 0.01}})


def _noise(run):
    """What the sensors added to V and p (the recorder's values, not the log's 10 digits)."""
    rec = run._recorder
    return (rec.extra["meas"] - rec.obs)[:rec.n][..., [12, 9]]


def test_sensor_noise_is_seeded_and_paired_across_plants(ideal):
    a, b = _sim(NOISY), _sim(NOISY)
    assert a.log.equals(b.log)                                  # same seed, same numbers
    other = _sim(NOISY.with_changes({"seed": 1}))
    assert not np.allclose(_noise(a), _noise(other), atol=1e-6)
    assert not np.allclose(a.log["V_mps"], ideal.log["V_mps"], rtol=0, atol=1e-12)  # the law saw it
    assert (a.log[list(runner.OBS_NAMES)].columns == list(runner.OBS_NAMES)).all()
    short = NOISY.with_changes({"duration_s": 0.02})
    jsb, ana = _sim(short, "jsbsim"), _sim(short, "analytic")
    np.testing.assert_allclose(_noise(jsb), _noise(ana), rtol=0, atol=1e-12)   # same noise on both


LOSSY = BASE.with_changes({"triggers.kind": "periodic", "duration_s": 0.5},
                          network={"actuators": {"loss": 0.1}})


def test_dropped_share_matches_the_loss_rate():
    ev = _sim(LOSSY).events
    n, dropped = len(ev), int((ev["status"] == "dropped").sum())
    assert n == 2 * 3 * 500
    assert abs(dropped - 0.1 * n) <= 4 * np.sqrt(n * 0.1 * 0.9)        # binomial, 4 sigma
    assert ev.loc[ev["status"] == "dropped", "t_delivered_s"].isna().all()


def test_latency_is_exact_in_the_loop():
    run = _sim(BASE.with_changes({"triggers.kind": "periodic"},
                                 network={"actuators": {"latency_s": 0.003}}))
    log = run.log
    for uav in (1, 2, 3):
        one = log[log["uav"] == uav]
        held, sent = one["Tx_held_N"].to_numpy(), one["Tx_sent_N"].to_numpy()
        assert np.array_equal(held[3:], sent[:-3])             # applied three steps after sent
        assert np.all(held[:3] == 0.0)                         # the initial held value until then


def test_network_events_file_and_analyze(tmp_path, capsys):
    scen = LOSSY.with_changes({"duration_s": 0.05})
    out = tmp_path / "run"
    api.run(scen, out)
    text = (out / "events.csv").read_text().splitlines()
    assert text[0] == ",".join(runner.EVENT_COLUMNS + effects.NETWORK_EVENT_COLUMNS)
    assert any(line.endswith(",dropped,") for line in text[1:])
    assert main(["analyze", str(out)]) == 0


def test_validation_refuses_what_a_run_cannot_do():
    bad = BASE.with_changes(sensors={"attitude_deg": {"rate_hz": 5000}},
                            network={"failures": [{"edge": [1, 3], "from_s": 0.1, "to_s": 0.2}]})
    with pytest.raises(ConfigError) as info:
        runner.build(bad)
    text = str(info.value)
    assert "sensors.attitude_deg.rate_hz" in text and "faster than one sample per step" in text
    assert "network.failures" in text and "give network.broadcast too" in text
    line = BASE.with_changes(network={"broadcast": {}, "failures": [{"edge": [1, 3], "from_s": 0.1,
                                                                     "to_s": 0.2}]})
    with pytest.raises(ConfigError, match="not linked in the topology"):
        runner.build(line)
    with pytest.raises(ConfigError, match="either loss or gilbert_elliott"):
        BASE.with_changes(network={"actuators": {"loss": 0.1, "gilbert_elliott": {
            "good_mean_s": 1.0, "bad_mean_s": 0.1}}})


@pytest.mark.parametrize("change, field, reason", [
    ({"sensors": {"attitude_deg": {"delay_steps": 200}}}, "sensors.attitude_deg.delay_steps",
     "200 steps, not shorter than the run (200 steps)"),
    ({"sensors": {"airspeed_mps": {"rate_hz": 5.0}}}, "sensors.airspeed_mps.rate_hz", "5 Hz samples once in the run"),
    ({"network": {"actuators": {"latency_s": 0.2}}}, "network.actuators.latency_s",
     "0.2 s is not shorter than the run (duration_s = 0.2): no packet would arrive"),
    ({"network": {"broadcast": {"latency_s": 1.0}}}, "network.broadcast.latency_s", "no packet would arrive"),
    ({"network": {"broadcast": {"rate_hz": 2.0}}}, "network.broadcast.rate_hz", "2 Hz sends once in the run"),
    ({"network": {"broadcast": {}, "failures": [{"edge": [1, 2], "from_s": 0.3, "to_s": 0.4}]}},
     "network.failures[0].from_s", "0.3 s is not inside the run"),
])
def test_delays_and_periods_longer_than_the_run_are_refused(change, field, reason):
    """Before: each was accepted and flown (exit 0) with the law seeing nothing measured, no
    command delivered or no neighbour packet after t = 0, or a failure that never happens."""
    with pytest.raises(ConfigError) as info:
        runner.build(BASE.with_changes(**change))
    assert [(e.field, reason in e.reason) for e in info.value.errors] == [(field, True)], str(info.value)
    shorter = {"delay_steps": 199, "rate_hz": 5.1, "latency_s": 0.19}   # (the last step still counts)
    for key, value in shorter.items():
        if key in field and "broadcast" not in field:
            section, group = field.split(".")[:2]
            runner.build(BASE.with_changes({f"{section}.{group}.{key}": value}))


def test_a_failed_edge_freezes_what_the_receiver_knows():
    """Broadcast at 100 Hz with edge 1-2 down from 0.05 s: UAV 1's view of UAV 2 stops
    changing, and the run differs from the unfailed one only after the failure."""
    on = {"broadcast": {"rate_hz": 100}}
    plain = _sim(BASE.with_changes(network=on))
    failed = _sim(BASE.with_changes(network={**on, "failures": [{"edge": [1, 2], "from_s": 0.05,
                                                                   "to_s": 1.0}]}))
    a, b = plain.log, failed.log
    early = a["t_s"] < 0.05
    pd.testing.assert_frame_equal(a[early], b[early])
    assert not a[~early].equals(b[~early])


COMPLETE = {"edges": [[1, 2], [2, 3], [1, 3]], "leader": [1, 2, 3]}


def test_switching_topology_applies_at_its_step():
    run = _sim(BASE.with_changes(network={"switches": [{"t_s": 0.1, "topology": COMPLETE}]}))
    rec = run._recorder
    line = np.array([[0, 1, 0], [1, 0, 1], [0, 1, 0]], float)
    complete = np.ones((3, 3)) - np.eye(3)
    g = runner.gain_schedule(BASE).segments[0]
    V_d = runner.sample_references(BASE, rec.t[:rec.n]).V_d
    for k, a in ((99, line), (100, complete), (150, complete)):
        V = rec.obs[k, :, 12]
        e = g.beta1 * (V - V_d[k]) + g.beta2 * (a.sum(1) * V - a @ V)
        np.testing.assert_allclose(rec.signal("e_v_mps")[k], e, rtol=1e-9, atol=1e-12)
    unswitched = _sim(BASE)
    assert np.array_equal(rec.obs[:100], unswitched._recorder.obs[:100])
    assert not np.array_equal(rec.signal("e_v_mps")[100], unswitched._recorder.signal("e_v_mps")[100])


def test_a_switch_to_a_graph_the_law_cannot_use_is_refused():
    cut = {"edges": [[1, 2]], "leader": [1, 2, 3]}
    with pytest.raises(ConfigError) as info:
        runner.build(BASE.with_changes(network={"switches": [
            {"t_s": 0.1, "topology": cut}, {"t_s": 0.15, "topology": {"edges": [[1, 2], [2, 3]], "leader": []}},
            {"t_s": 5.0, "topology": COMPLETE}]}))
    text = str(info.value)
    assert "network.switches[0].topology.adjacency: the graph is not connected: UAV 3" in text
    assert "network.switches[1].topology.leader: no UAV sees the leader" in text
    assert "network.switches[2].t_s: 5 s is not inside the run" in text
    followers = {"edges": [[1, 2], [2, 3]], "leader": [1]}   # UAVs 2, 3 without a leader link
    with pytest.raises(ConfigError, match=r"neighbour loop gain 1\.\d+ >= 1 \(the topology from step 100\)"):
        runner.build(BASE.with_changes(network={"switches": [{"t_s": 0.1, "topology": followers}]}))


def test_the_baseline_takes_sensors_and_command_links():
    """The baseline flies the Python loop: the same measurement and links there."""
    law = {**BASE.controller.model_dump(), "law": "baseline"}
    plain = _sim(BASE.with_changes(controller=law))
    run = _sim(NOISY.with_changes(controller=law, network={"actuators": {"latency_s": 0.002}}))
    rec = run._recorder
    np.testing.assert_allclose(_noise(run), _noise(_sim(NOISY)), rtol=0, atol=1e-12)  # the same noise
    held, sent = rec.thrust_held[:rec.n], rec.extra["sent"][:rec.n, :, 0]
    assert np.array_equal(held[2:], sent[:-2]) and not plain.log.equals(run.log[STATE_COLUMNS])
    with pytest.raises(ConfigError, match="the baseline does not receive its neighbours"):
        runner.build(BASE.with_changes(controller=law, network={"broadcast": {}}))
