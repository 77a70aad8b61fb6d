"""Sweeps on dask.distributed: a LocalCluster, a separately started scheduler and workers,
a worker killed mid-sweep, resume, and the same table from the same sweep seed."""

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from ptetc_fdm.cli import main
from ptetc_fdm.studies.sweep import engine, report, spec

ROOT = Path(__file__).resolve().parents[3]
PAPER = str(ROOT / "scenarios" / "paper.yaml")


def sweep_file(folder: Path, **fields) -> Path:
    data = {"name": "t", "base": PAPER, "seed": 11, "set": {"duration_s": 0.2}, "plants": ["analytic"],
            "triggers": ["fixed", "relative"],
            # 1.01 deg: UAV 1's pitch (1 deg at t = 0) leaves its band at once: a stopped member
            "axes": [{"path": "uavs.0.bands.pitch_deg.abs", "values": [6.0, 1.01]}],
            "members": {"count": 2, "perturb": {"uavs.*.V_mps": {"normal": 1e-6}}}, "logs": {"every": 50},
            **fields}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    """The sweep flown once on the engine's own LocalCluster of two workers."""
    folder = tmp_path_factory.mktemp("local")
    path = sweep_file(folder)
    counts = engine.run(spec.load(path), folder / "out", workers=2, progress=False)
    return path, folder / "out", counts


def test_a_local_cluster_flies_every_member_and_records_stops(local_sweep):
    path, out, counts = local_sweep
    assert counts == {"members": 8, "cached": 0, "computed": 8, "interrupted": 0, "damaged": 0, "completed": 4,
                      "stopped": 4, "failed": 0, "not_run": 0}
    table = pd.read_parquet(out / "members.parquet")
    assert list(table["index"]) == list(range(8))
    stopped = table[table["uavs.0.bands.pitch_deg.abs"] == 1.01]
    assert set(stopped["status"]) == {"stopped"} and stopped["reason"].str.contains("UAV 1").all()
    done = table[table["status"] == "completed"]
    assert (done["t_end_s"] >= 0.199).all() and (done["uav3.events.surfaces.count"] > 0).all()
    assert table["seed"].nunique() == 2 and (table["perturb.uavs.2.V_mps"].abs() < 1e-5).all()
    for col in ("plant", "trigger", "controller", "team.events.thrust", "uav2.tracking.V.max_abs_error_after_Tc_mps"):
        assert col in table
    # a member's record holds its summary; its decimated log every 50th step (3 UAVs)
    key = done["key"].iloc[0]
    rec = json.loads((out / "records" / f"{key}.json").read_text())
    assert rec["summary"]["uavs"][0]["events"]["thrust"]["count"] == done["uav1.events.thrust.count"].iloc[0]
    log = pd.read_parquet(out / "logs" / f"{key}.parquet")
    assert len(log) == 3 * 4 and sorted(log["uav"].unique()) == [1, 2, 3]
    assert pd.read_csv(out / "members.csv").shape == table.shape


def test_the_local_workers_run_without_the_profiler_and_with_slow_monitors():
    """engine.WORKER_CONFIG reaches the worker processes (the profiler took ~15 % of a member)."""
    import dask

    client, cluster = engine._client(2, None)
    try:
        seen = client.run(lambda: {k: dask.config.get(k) for k in engine.WORKER_CONFIG})
    finally:
        client.close()
        cluster.close()
    assert len(seen) == 2 and all(v == engine.WORKER_CONFIG for v in seen.values())


def test_a_second_run_recomputes_nothing(local_sweep):
    path, out, _ = local_sweep
    before = (out / "members.csv").read_bytes()
    counts = engine.run(spec.load(path), out, workers=2, progress=False)
    assert counts["cached"] == 8 and counts["computed"] == 0
    assert (out / "members.csv").read_bytes() == before


def test_the_report_has_the_ensemble_table_claims_and_axis_curves(local_sweep):
    _, out, _ = local_sweep
    assert main(["sweep", "report", str(out)]) == 0
    text = (out / "report.md").read_text()
    for heading in ("Ensemble Table 3", "Relative against fixed trigger", "claims, judged on every member",
                    "### uavs.0.bands.pitch_deg.abs", "Members that did not complete"):
        assert heading in text, heading
    data = json.loads((out / "report.json").read_text())
    assert len(data["table3"]) == 2 * 2 * 3              # triggers x pitch bands (completed) x UAVs
    assert (out / "figures" / "axis_uavs_0_bands_pitch_deg_abs.png").stat().st_size > 1000


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(args, log: Path):
    return subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log.open("w"), stderr=subprocess.STDOUT,
                            start_new_session=True)


def _stop(procs):
    for p in procs:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
    for p in procs:
        try:
            p.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_the_same_sweep_on_a_separate_scheduler_and_two_workers_gives_the_same_table(local_sweep, tmp_path):
    path, local_out, _ = local_sweep
    address = f"tcp://127.0.0.1:{_free_port()}"
    procs = [_start(["scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1], "--no-dashboard"],
                    tmp_path / "scheduler.log")]
    try:
        procs += [_start(["worker", address, "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"],
                         tmp_path / f"worker{i}.log") for i in range(2)]
        from distributed import Client
        with Client(address, timeout="60s") as c:
            c.wait_for_workers(2, timeout=120)
        out = tmp_path / "out"
        assert main(["sweep", str(path), "--out", str(out), "--scheduler", address, "--quiet", "--no-report"]) == 0
    finally:
        _stop(procs)
    assert (out / "members.csv").read_bytes() == (local_out / "members.csv").read_bytes()
    engine_rows = pd.read_csv(out / "engine.csv")
    assert engine_rows["worker"].nunique() == 2 and len(engine_rows) == 8


def test_a_worker_killed_mid_sweep_loses_nothing(tmp_path):
    import dask
    from distributed import Client, LocalCluster

    path = sweep_file(tmp_path, set={"duration_s": 2.0}, members={"count": 6}, logs=None,
                      # 19.6: UAV 2 starts below its speed band: each of those members fails, alone
                      axes=[{"path": "uavs.1.bands.speed_mps.lower", "values": [0.0, 19.6]}])
    out = tmp_path / "out"
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None)
    client = Client(cluster)
    try:
        result = {}
        run = threading.Thread(target=lambda: result.update(engine.run(
            spec.load(path), out, scheduler=cluster.scheduler_address, progress=False)))
        run.start()
        deadline = time.monotonic() + 300
        while len(list((out / "records").glob("*.json"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        victim = next(iter(client.run(os.getpid).values()))
        os.kill(victim, signal.SIGKILL)
        run.join(600)
    finally:
        client.close()
        cluster.close()
    assert result["members"] == 24 and result["completed"] == 12 and result["failed"] == 12
    assert result["not_run"] == 0
    table = pd.read_csv(out / "members.csv")
    failed = table[table["status"] == "failed"]
    assert (failed["uavs.1.bands.speed_mps.lower"] == 19.6).all()
    assert failed["reason"].str.contains("outside its band").all()
    engine_rows = pd.read_csv(out / "engine.csv")
    assert (engine_rows["attempts"] == 2).sum() >= 1
    assert set(engine_rows.loc[engine_rows["attempts"] == 2, "note"]) == {"retried: the first worker died"}


def test_a_bad_sweep_file_is_one_line_and_exit_2(tmp_path, capsys):
    path = sweep_file(tmp_path, members={"count": -1})
    assert main(["sweep", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"ptetc: error: {path}: members.count: Input should be greater than or equal to 1 (got -1)"]


def test_the_docs_regions_render_the_report(local_sweep):
    from ptetc_fdm.studies import results as R

    _, out, _ = local_sweep
    rep = report.write_report(out)
    data = {"sweeps": {"paper-ensemble": rep, "thresholds": None}}
    table3 = R.region_sweep_table3(data)
    rows = [line for line in table3.splitlines() if line.startswith("| fixed, ")]
    assert len(rows) == 2 * 3                              # two pitch bands x three UAVs
    first = rep["table3"][0]
    assert f"{first['thrust']['mean']:.5g}" in rows[0]
    assert "8 members (4 completed, 4 stopped)" in table3
    assert "not run yet" in R.region_sweep_thresholds(data)
    assert "not run yet" in R.region_sweep_table3({})


@pytest.fixture
def in_process(monkeypatch):
    """The engine's cluster as one worker thread in this process (no process start-up)."""
    from distributed import Client, LocalCluster

    def client(workers, scheduler):
        cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None)
        return Client(cluster), cluster
    monkeypatch.setattr(engine, "_client", client)


def test_a_damaged_record_is_reported_and_flown_again(local_sweep, tmp_path, capsys, in_process):
    import shutil

    out = tmp_path / "out"
    shutil.copytree(local_sweep[1], out)
    table = pd.read_csv(out / "members.csv")
    key = table.loc[table["status"] == "completed", "key"].iloc[0]
    rec = json.loads((out / "records" / f"{key}.json").read_text())
    rec["summary"]["uavs"][0]["events"]["thrust"]["count"] = "many"
    (out / "records" / f"{key}.json").write_text(json.dumps(rec))
    assert main(["sweep", "report", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"ptetc: warning: {out}: 1 damaged record(s)"), err
    assert "summary.uavs[0].events.thrust.count: not a count" in err[0]
    assert "damaged record: summary.uavs[0]" in (out / "report.md").read_text()
    assert json.loads((out / "report.json").read_text())["status"]["damaged"] == 1
    counts = engine.run(spec.load(local_sweep[0]), out, progress=False)
    assert counts["damaged"] == 1 and counts["computed"] == 1 and counts["cached"] == 7
    assert json.loads((out / "records" / f"{key}.json").read_text())["summary"]["uavs"][0]["events"]["thrust"][
        "count"] == table.loc[table["key"] == key, "uav1.events.thrust.count"].iloc[0]
    assert main(["sweep", "report", str(out)]) == 0


def test_a_damaged_sweep_json_or_table_is_one_line_exit_2(local_sweep, tmp_path, capsys):
    import shutil

    for name, text in (("sweep.json", '{"name": 3}'), ("members.parquet", "garbage")):
        out = tmp_path / name
        shutil.copytree(local_sweep[1], out)
        (out / name).write_text(text)
        assert main(["sweep", "report", str(out)]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(f"ptetc: error: {out / name}: "), err


def test_a_different_sweep_or_a_run_as_out_needs_force(local_sweep, tmp_path, capsys, in_process):
    import shutil

    path, done, _ = local_sweep
    other = sweep_file(tmp_path / "other", name="other", members={"count": 1}, axes=[], triggers=["relative"],
                       logs=None)
    out = tmp_path / "out"
    shutil.copytree(done, out)
    before = sorted(p.name for p in (out / "records").iterdir())
    assert main(["sweep", str(other), "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.strip() == (f"ptetc: error: {out}: holds the sweep 't', not 'other' "
                                               "(--force replaces it)")
    assert sorted(p.name for p in (out / "records").iterdir()) == before
    assert main(["sweep", str(other), "--out", str(out), "--quiet", "--force", "--no-report"]) == 0
    assert len(list((out / "records").iterdir())) == 1
    assert json.loads((out / "sweep.json").read_text())["name"] == "other"


def test_sigterm_stops_the_sweep_with_143_and_keeps_the_records(tmp_path, capsys, in_process):
    path = sweep_file(tmp_path, set={"duration_s": 1.0}, members={"count": 6}, logs=None, axes=[],
                      triggers=["relative"])
    out = tmp_path / "out"

    def terminate():
        deadline = time.monotonic() + 300
        while not list((out / "records").glob("*.json")) and time.monotonic() < deadline:
            time.sleep(0.02)
        os.kill(os.getpid(), signal.SIGTERM)
    threading.Thread(target=terminate, daemon=True).start()
    previous = signal.getsignal(signal.SIGTERM)
    assert main(["sweep", str(path), "--out", str(out), "--quiet", "--no-report"]) == 143
    assert signal.getsignal(signal.SIGTERM) == previous
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["ptetc: interrupted by SIGTERM; every finished member is kept (run the sweep again to go on)"]
    table = pd.read_csv(out / "members.csv")
    assert 1 <= (table["status"] == "completed").sum() < 6
    assert set(table["status"]) <= {"completed", "not run"}


def test_aircraft_is_an_axis_and_each_airframe_flies(tmp_path, in_process, capsys):
    """axes: {path: aircraft, values: [ptetc_uav_actuated, aerosonde]}: one member each, both
    fly the Aerosonde mission's first steps; an airframe whose envelope the base's reference
    leaves is refused in one line before any member flies."""
    base = str(ROOT / "scenarios" / "aerosonde.yaml")
    path = sweep_file(tmp_path, base=base, triggers=["relative"], members={"count": 1},
                      axes=[{"path": "aircraft", "values": ["ptetc_uav_actuated", "aerosonde"]}],
                      set={"duration_s": 0.05})
    counts = engine.run(spec.load(path), tmp_path / "out", progress=False)
    assert counts["members"] == counts["completed"] == 2
    table = pd.read_csv(tmp_path / "out" / "members.csv")
    assert sorted(table["aircraft"]) == ["aerosonde", "ptetc_uav_actuated"]
    bad = sweep_file(tmp_path / "bad", base=PAPER, set={}, members={"count": 1},
                     axes=[{"path": "aircraft", "values": ["ptetc_uav", "aerosonde"]}])
    assert main(["sweep", str(bad), "--out", str(tmp_path / "bad-out")]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert ": axes[0] (aircraft = aerosonde): reference.speed_mps: commands " in line
    assert "outside the level-flight envelope of aerosonde" in line and not (tmp_path / "bad-out").exists()
