"""The Aerosonde mission study (studies/aerosonde.py): the gains of the procedure, the claim
of docs/aerosonde-mission.md about the rate loop's margin, and the regions."""

import math

import pytest

from ptetc_fdm import api
from ptetc_fdm.scenario import schema
from ptetc_fdm.studies import aerosonde as A

SCENARIO = schema.load("scenarios/aerosonde.yaml")


def test_a_loop_gain_inverts_the_prescribed_time_rate():
    c = SCENARIO.controller.constants
    assert A.loop_gain(2.0 * math.pi / (c.mu * c.Tc_s), c.mu, c.Tc_s) == pytest.approx(1.0)


def test_the_airframe_gains_follow_the_card():
    w = A.loop_bandwidths()
    roll, pitch, yaw = w["airframe"]
    assert roll > pitch > yaw > 0.0                   # roll subsidence, short period, dutch roll
    g = A.airframe_gains(SCENARIO)
    c = SCENARIO.controller.constants
    assert g["controller.gains.k31"][0][0] == pytest.approx(A.loop_gain(16.0 * roll, c.mu, c.Tc_s), abs=1e-3)
    assert g["controller.gains.k21"][0][2] == pytest.approx(A.loop_gain(yaw / 4.0, c.mu, c.Tc_s), abs=1e-3)
    assert 0.0 < g["controller.gains.k11"] == g["controller.gains.k12"] < 1.0
    assert len(g["controller.gains.k31"]) == SCENARIO.n_uav and g["controller.switches"] == []


@pytest.mark.parametrize("margin,stops_at", [(1.0, 0.050), (4.0, 0.203), (16.0, None)])
def test_the_rate_loop_needs_its_margin(monkeypatch, margin, stops_at):
    """docs/aerosonde-mission.md: at 1 and 4 times the airframe's rate modes UAV 1's pitch
    leaves its band (at 0.050 s, 0.203 s); at 16 times the run flies on."""
    monkeypatch.setattr(A, "RATE_MARGIN", margin)
    sc = SCENARIO.with_changes({**A.airframe_gains(SCENARIO), "duration_s": 0.3})
    res = api.simulate(sc, plant="analytic")
    if stops_at is None:
        assert res.completed
    else:
        assert not res.completed and "UAV 1: pitch" in res.meta["stop_reason"]
        assert abs(res.log["t_s"].max() - stops_at) < 0.01     # (a step or two either way on other arithmetic)


def test_the_regions_say_what_is_missing(tmp_path):
    data = A.collect_all(tmp_path)
    assert set(data) == {"aerosonde", "aerosonde_gains", "aerosonde_ladder", "aerosonde_ladder_runs", "aerosonde_card",
                         "aerosonde_survival", "aerosonde_ensemble"}
    assert "aerosonde-ensemble.yaml" in A.region_ensemble(data)
    assert "laws-aerosonde.yaml" in A.region_survival(data)
    table = A.region_mission(data)
    assert table.count("| missing |") == 4
    assert A.region_ladder(data) == "(not flown: `make results`)"
    assert A.region_gains(data) == A.region_card(data) == "(not computed: `make results`)"


def test_the_ensemble_region_reads_a_flown_ensemble(tmp_path, monkeypatch):
    """Two members of 0.05 s on the analytic plant (in this process), rendered: completed
    counts and mean [CI] (range) of the team's events."""
    from distributed import Client, LocalCluster

    from ptetc_fdm.studies.sweep import engine

    def client(workers, scheduler):
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None)
        return Client(cluster), cluster
    monkeypatch.setattr(engine, "_client", client)
    sweeps = tmp_path / "scenarios" / "sweeps"
    sweeps.mkdir(parents=True)
    (tmp_path / "scenarios" / "aerosonde.yaml").write_text(open("scenarios/aerosonde.yaml").read())
    text = open("scenarios/sweeps/aerosonde-ensemble.yaml").read()
    text = text.replace("plants: [analytic, jsbsim]", "plants: [analytic]\nset: {duration_s: 0.05}")
    (sweeps / "aerosonde-ensemble.yaml").write_text(text.replace("count: 4", "count: 2"))
    res = A.ensemble_task(str(tmp_path / "scenarios"), str(tmp_path / "out"), "paper")
    assert res["status"] == "completed", res
    rows = A.ensemble_rows(tmp_path / "out")
    assert set(rows) == {"analytic-paper"} and rows["analytic-paper"]["completed"] == 2
    line = A.region_ensemble({"aerosonde_ensemble": rows}).splitlines()[2]
    assert line.startswith("| analytic | paper | 2 / 2 | ") and "n = 2)" in line
