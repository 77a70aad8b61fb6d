"""`ptetc run` end to end: a short closed loop, its files, and the failure path."""

import errno
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest
import yaml

from ptetc_fdm.analysis import summary as summary_module
from ptetc_fdm.sim import runner
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.cli import main
from ptetc_fdm.provenance import provenance
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.sim import record
from ptetc_fdm.sim.rundir import partial_name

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
    assert main(["run", str(scen), "--out", str(out)]) == 0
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
    scen = scenario.load(variant(tmp_path, duration_s=0.2, plant="analytic", analysis__figures=False))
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


# ---------------------------------------------------------------- faults: signals, disk, kill -9
INCOMPLETE = "incomplete run (no meta.json): killed or still running?"      # analysis.files.read_meta


def signal_at_step(monkeypatch, sig, k):
    """The plant sends ``sig`` to this process in its step k (as a signal from outside would
    arrive: at any point of the step)."""
    real_make_plant = runner.make_plant

    def make(*args, **kw):
        plant = real_make_plant(*args, **kw)
        step, count = plant.step, [0]

        def step_and_signal(*a):
            count[0] += 1
            if count[0] == k + 1:
                signal.raise_signal(sig)   # in this thread: kill() may pick another thread
            return step(*a)
        plant.step = step_and_signal
        return plant
    monkeypatch.setattr(runner, "make_plant", make)


def assert_complete_run(out, status):
    """Every file of a run directory there and parseable, no line cut, meta.json saying
    how it ended, and `ptetc analyze --check` agreeing with summary.json."""
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.")] == []
    lines = (out / "log.csv").read_text().splitlines()
    assert len({line.count(",") for line in lines}) == 1
    pd.read_csv(out / "events.csv")
    meta = json.loads((out / "meta.json").read_text())
    assert meta["status"] == status and meta["completed"] == (status == "completed")
    assert main(["analyze", str(out), "--check"]) == 0
    return meta, pd.read_csv(out / "log.csv")


@pytest.mark.parametrize("plant,sig", [("analytic", signal.SIGINT), ("analytic", signal.SIGTERM),
                                       ("jsbsim", signal.SIGINT), ("jsbsim", signal.SIGTERM)])
def test_a_signal_at_a_random_step_leaves_a_complete_run(tmp_path, capsys, monkeypatch, plant, sig):
    k = int(np.random.default_rng(sig * 7 + len(plant)).integers(100, 900))
    signal_at_step(monkeypatch, sig, k)
    before = signal.getsignal(sig)
    scen = variant(tmp_path, duration_s=1.0, plant=plant, analysis__figures=False)
    out = tmp_path / "run"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 128 + sig
    assert signal.getsignal(sig) is before
    out_text, err = capsys.readouterr()
    name = signal.Signals(sig).name
    err = [line for line in err.splitlines() if not line.startswith("ptetc: compiling kernels")]
    assert err == [f"ptetc: interrupted by {name} at t = {(k + 1) * 0.001:.3f} s; "
                                        f"logs kept in {out}"]
    meta, log = assert_complete_run(out, "interrupted")
    assert meta["stop_reason"] == f"interrupted by {name} at t = {(k + 1) * 0.001:.3f} s"
    assert len(log) == (k + 2) * 3 and log["t_s"].max() == pytest.approx((k + 1) * 0.001)


def ptetc_process(*args):
    return subprocess.Popen([sys.executable, "-m", "ptetc_fdm", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait_for_log(parent, name, proc):
    """Until the run writing ``name`` in ``parent`` has flown a step (its partial log.csv
    holds a row)."""
    part = parent / partial_name(name, proc.pid)
    while not ((part / "log.csv").is_file() and (part / "log.csv").stat().st_size > 2000):
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    return part


def test_sigterm_from_outside_and_kill_9(tmp_path, capsys):
    """SIGTERM sent to `ptetc run` (JSBSim) at a random moment of its flight: exit 143, one line,
    a complete directory. kill -9: the partial directory stays, `analyze` calls it
    incomplete, --out is absent, and the next run into --out is not blocked."""
    scen = variant(tmp_path, duration_s=30.0, plant="jsbsim")     # seconds of flight left to signal
    rng = np.random.default_rng(9)
    term = ptetc_process("run", scen, "--out", tmp_path / "term", "--quiet")
    killed = ptetc_process("run", scen, "--out", tmp_path / "killed", "--quiet")
    wait_for_log(tmp_path, "term", term)
    part = wait_for_log(tmp_path, "killed", killed)
    time.sleep(rng.uniform(0.0, 0.3))
    term.send_signal(signal.SIGTERM)
    killed.kill()
    out, err = term.communicate()
    killed.communicate()
    assert term.returncode == 143 and err.startswith("ptetc: interrupted by SIGTERM at t = ")
    assert len(err.strip().splitlines()) == 1 and "wrote" not in out
    assert_complete_run(tmp_path / "term", "interrupted")

    assert not (tmp_path / "killed").exists() and not (part / "meta.json").exists()
    capsys.readouterr()
    assert main(["analyze", str(part)]) == 2
    assert main(["analyze", str(part / "log.csv")]) == 2
    assert main(["analyze", str(tmp_path / "killed")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"ptetc: error: {part}: {INCOMPLETE}"] * 2 + \
        [f"ptetc: error: {tmp_path / 'killed'}: no such run directory"]
    short = variant(tmp_path, "short.yaml", duration_s=0.1, plant="analytic", analysis__figures=False)
    assert main(["run", str(short), "--out", str(tmp_path / "killed"), "--quiet", "--force"]) == 0
    assert not part.exists()
    assert_complete_run(tmp_path / "killed", "completed")


class FullDisk:
    """record.open_for_writing whose files take ``budget`` bytes in all, then fail with
    ENOSPC (part of the write that overflows goes through, as on a real disk)."""

    def __init__(self, budget):
        # (shared with the forked log writer: one disk for both processes)
        self.left, self.real_open = multiprocessing.RawValue("q", budget), record.open_for_writing

    def __call__(self, path, mode="wb"):
        f = self.real_open(path, mode)
        disk = self

        class Writer:
            def write(self, data):
                n = min(len(data), max(disk.left.value, 0))
                f.write(data[:n])
                disk.left.value -= len(data)
                if disk.left.value < 0:
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                return len(data)

            def __getattr__(self, name):
                return getattr(f, name)

            def __enter__(self):
                return self

            def __exit__(self, *exc):
                f.close()
        return Writer()


def test_disk_full_mid_run_is_one_line_exit_1_and_keeps_the_logs(tmp_path, capsys, monkeypatch):
    """log.csv, events.csv and meta.json share a disk that fills during the run: one line
    naming the directory and the reason, exit 1, no 'wrote'; what fitted is kept, and with
    no room for meta.json there is none, so analyze calls the directory incomplete."""
    disk = FullDisk(1_000_000)
    monkeypatch.setattr(record, "open_for_writing", disk)
    monkeypatch.setattr(runner, "open_for_writing", disk)
    scen = variant(tmp_path, duration_s=3.0, plant="analytic")
    out = tmp_path / "run"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 1
    stdout, err = capsys.readouterr()
    assert err.strip().splitlines() == [f"ptetc: error: {out}: No space left on device"]
    assert "wrote" not in stdout
    assert 0 < (out / "log.csv").stat().st_size <= 1_000_000
    assert sorted(p.name for p in out.iterdir()) == ["events.csv", "log.csv"]
    assert main(["analyze", str(out)]) == 2
    assert capsys.readouterr().err == f"ptetc: error: {out}: {INCOMPLETE}\n"
    monkeypatch.setattr(runner, "open_for_writing",                   # the logs' disk only full
                        lambda path, mode="wb": (disk.real_open if path.name == "meta.json" else disk)(path, mode))
    disk.left.value = 1_000_000
    assert main(["run", str(scen), "--out", str(tmp_path / "run2"), "--quiet"]) == 1
    meta = json.loads((tmp_path / "run2" / "meta.json").read_text())
    assert meta["status"] == "failed" and "No space left on device" in meta["stop_reason"]


def test_disk_full_after_the_logs_says_so_in_meta_json(tmp_path, capsys, monkeypatch):
    def full(run, *kept):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(run / "summary.json"))
    monkeypatch.setattr(summary_module, "write_summary", full)     # (in the finishing child and here)
    out = tmp_path / "run"
    scen = variant(tmp_path, duration_s=0.2, plant="analytic")
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 1
    stdout, err = capsys.readouterr()
    assert err.strip().splitlines() == [f"ptetc: error: {out / 'summary.json'}: No space left on device"]
    assert "wrote" not in stdout
    assert json.loads((out / "meta.json").read_text())["status"] == "failed"
    assert len(pd.read_csv(out / "log.csv")) == 200 * 3


@pytest.mark.parametrize("plant", ["analytic", "jsbsim"])
def test_a_run_under_wind_writes_wind_csv_and_repeats(tmp_path, plant):
    """wind.csv only under wind; same seed, same bytes; airspeed is the log's V_mps."""
    still = tmp_path / "still"
    runner.run(runner.build(scenario.load(variant(tmp_path, duration_s=0.2, plant=plant,
                                                  analysis__figures=False))), still)
    assert not (still / "wind.csv").exists()
    windy = variant(tmp_path, "w.yaml", duration_s=0.2, plant=plant,
                    wind={"steady_ned_mps": [0.0, 5.0, 0.0], "turbulence": {"severity": "moderate"}})
    for d in ("a", "b"):
        runner.run(runner.build(scenario.load(windy)), tmp_path / d)
    for name in ("log.csv", "events.csv", "wind.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    wind = pd.read_csv(tmp_path / "a" / "wind.csv")
    log = pd.read_csv(tmp_path / "a" / "log.csv")
    assert list(wind.columns) == list(runner.WIND_COLUMNS) and len(wind) == len(log)
    np.testing.assert_allclose(wind["V_air_mps"], log["V_mps"], rtol=1e-9)
    np.testing.assert_allclose(wind["V_ground_mps"], np.linalg.norm(log[["u_mps", "v_mps", "w_mps"]], axis=1),
                               rtol=1e-9)
    assert wind["wind_n_mps"].std() > 0.01 and wind["q_turb_radps"].std() > 0.001
    assert (wind["wind_e_mps"] - 5.0).abs().max() < 5.0


def test_force_replaces_a_run_under_wind(tmp_path):
    windy = scenario.load(variant(tmp_path, "w.yaml", duration_s=0.05, plant="analytic", analysis__figures=False,
                                  wind={"steady_ned_mps": [0.0, 5.0, 0.0]}))
    runner.run(runner.build(windy), tmp_path / "a")
    runner.run(runner.build(windy), tmp_path / "a", force=True)
    assert (tmp_path / "a" / "wind.csv").is_file()
