"""`ptetc run` end to end: a short closed loop, its files, and the failure path."""

import json

import pandas as pd
import pytest
import yaml

from ptetc_fdm.sim import runner
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.cli import main
from ptetc_fdm.provenance import provenance
from ptetc_fdm.errors import ConfigError

PAPER = yaml.safe_load(open("scenarios/paper.yaml"))


def variant(tmp_path, name="s.yaml", **changes):
    data = yaml.safe_load(yaml.safe_dump(PAPER))
    for path, value in changes.items():
        node = data
        keys = path.split("__")
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        node[keys[-1]] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def test_short_run_writes_everything(tmp_path, capsys):
    scen = variant(tmp_path, duration_s=0.5, plant="analytic")
    out = tmp_path / "run"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 0
    for name in ("log.csv", "events.csv", "meta.json", "summary.json"):
        assert (out / name).stat().st_size > 0
    for fig in ("states_bands", "tracking_errors", "inter_event_times", "event_counts"):
        assert (out / "figures" / f"{fig}.png").stat().st_size > 10_000
    log = pd.read_csv(out / "log.csv")
    assert len(log) == 500 * 3
    assert {"V_mps", "phi_rad", "V_d_mps", "V_lo_mps", "psi_hi_rad", "Tx_held_N", "T_cmd_N",
            "e_v_mps", "lam_v", "g_hat"} <= set(log.columns)
    events = pd.read_csv(out / "events.csv")
    assert set(events["channel"]) == {"thrust", "surfaces"}
    assert (events.groupby(["uav", "channel"]).size() >= 1).all()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["completed"] and summary["trigger"] == "relative"
    assert json.loads((out / "meta.json").read_text())["provenance"] == provenance()
    u1 = summary["uavs"][0]
    assert u1["constraints"]["phi"]["violations"] == 0
    assert u1["tracking"]["V"]["settling_time_s"] is not None
    assert "settle [s]" in capsys.readouterr().out


def test_trigger_override_periodic_sends_every_step(tmp_path):
    scen = scenario.load(variant(tmp_path, duration_s=0.2, plant="analytic"))
    setup = runner.build(scen, trigger="periodic")
    summary = runner.run(setup, tmp_path / "p")
    assert all(u["events"][ch]["count"] == 200 for u in summary["uavs"] for ch in ("thrust", "surfaces"))


def test_same_scenario_same_bytes(tmp_path):
    scen = scenario.load(variant(tmp_path, duration_s=0.2, plant="analytic"))
    for d in ("a", "b"):
        runner.run(runner.build(scen), tmp_path / d)
    for name in ("log.csv", "events.csv", "summary.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


def test_band_exit_stops_with_one_line_and_keeps_the_log(tmp_path, capsys):
    """The paper's surface law (60) as read diverges within milliseconds (docs/controller.md 3)."""
    scen = variant(tmp_path, duration_s=1.0, plant="analytic",
                   controller__surface_law="paper", controller__initial_g_hat=1.0)
    out = tmp_path / "stop"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert err.startswith("ptetc: run stopped: UAV ") and " at t = " in err and "left its band" in err
    log = pd.read_csv(out / "log.csv")
    summary = json.loads((out / "summary.json").read_text())
    assert not summary["completed"] and summary["stop_reason"] in err
    assert 0 < log["t_s"].max() < 1.0
    assert (out / "figures" / "states_bands.png").is_file()


def test_a_plant_failure_keeps_the_logs_written_so_far(tmp_path, monkeypatch):
    """A plant that fails at step 2500 (after one block of log.csv went to the writer
    thread): the error propagates, and log.csv holds every step before it, events.csv
    every event, meta.json the reason."""
    real_make_plant = runner.make_plant

    def failing_plant(*args, **kw):
        plant = real_make_plant(*args, **kw)
        step, count = plant.step, [0]

        def fail_later(*a):
            count[0] += 1
            if count[0] == 2500:
                raise RuntimeError("the FDM crashed")
            return step(*a)
        plant.step = fail_later
        return plant

    monkeypatch.setattr(runner, "make_plant", failing_plant)
    setup = runner.build(scenario.load(variant(tmp_path, duration_s=3.0, plant="analytic")))
    with pytest.raises(RuntimeError, match="the FDM crashed"):
        runner.run(setup, tmp_path / "r")
    log = pd.read_csv(tmp_path / "r" / "log.csv")
    assert len(log) == 2500 * 3 and log["t_s"].max() == pytest.approx(2.499)
    events = pd.read_csv(tmp_path / "r" / "events.csv")
    assert 0 < len(events) and events["t_s"].max() <= 2.499 + 1e-12
    meta = json.loads((tmp_path / "r" / "meta.json").read_text())
    assert not meta["completed"] and "the FDM crashed" in meta["stop_reason"]


def test_open_loop_scenario_cannot_run_closed_loop(tmp_path):
    with pytest.raises(ConfigError) as info:
        runner.build(scenario.load("scenarios/crosscheck.yaml"))
    assert info.value.field == "controller"


@pytest.mark.parametrize("change,field", [
    ({"uavs__0__bands__roll_deg": {"abs": "5 + x"}}, "uavs[0].bands.roll_deg"),
    ({"topology": {"edges": [[1, 2]], "leader": [1]}}, "topology"),
    ({"controller__gains__k11": -1.0}, "controller.gains"),
    ({"triggers__kind": "sometimes"}, "triggers.kind"),
])
def test_bad_closed_loop_fields(tmp_path, change, field):
    path = variant(tmp_path, **change)
    with pytest.raises(ConfigError) as info:
        runner.build(scenario.load(path))
    assert info.value.field.startswith(field)
