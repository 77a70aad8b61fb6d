"""The installed user's path: shipped scenarios and sweeps by name, `ptetc scenarios`."""

from pathlib import Path

import pytest
import yaml

import ptetc_fdm
from ptetc_fdm import jit
from ptetc_fdm.cli import main
from ptetc_fdm.data import data_path, named_file
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.studies.sweep import spec

ROOT = Path(__file__).resolve().parents[1]


def test_load_takes_a_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                 # no scenarios/ here
    by_name = ptetc_fdm.load("paper")
    assert by_name.source == str(data_path("scenarios/paper.yaml"))
    assert ptetc_fdm.load("paper.yaml") == by_name
    assert by_name == ptetc_fdm.load(ROOT / "scenarios" / "paper.yaml").model_copy(
        update={"source": by_name.source})


def test_a_file_of_that_name_comes_first(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    mine = yaml.safe_load((ROOT / "scenarios" / "paper.yaml").read_text())
    mine["name"] = "mine"
    Path("paper.yaml").write_text(yaml.safe_dump(mine))
    assert ptetc_fdm.load("paper.yaml").name == "mine"
    assert ptetc_fdm.load("paper").name == "paper"          # 'paper' is not a file here


def test_an_unknown_name_is_one_line_listing_the_shipped_ones(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as exc:
        ptetc_fdm.load("papr")
    assert str(exc.value).startswith("papr: scenario file not found, nor a shipped scenario (")
    assert "paper, " in str(exc.value) and "\n" not in str(exc.value)
    with pytest.raises(ConfigError, match="^nowhere/paper.yaml: scenario file not found$"):
        ptetc_fdm.load("nowhere/paper.yaml")     # a path is never looked up by name


def test_a_sweep_base_and_a_sweep_by_name(tmp_path, monkeypatch):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "base": "paper", "set": {"duration_s": 0.2}}))
    sw = spec.load(path)
    assert sw.base.name == "paper" and sw.base.source == str(data_path("scenarios/paper.yaml"))
    path.write_text(yaml.safe_dump({"name": "t", "base": "papr"}))
    with pytest.raises(ConfigError, match=r"s.yaml: base: scenario file not found: .*papr, nor a shipped scenario$"):
        spec.load(path)
    monkeypatch.chdir(tmp_path)
    assert spec.load("paper-ensemble").spec.name == "paper-ensemble"
    assert named_file("paper-ensemble", "scenarios/sweeps") == data_path("scenarios/sweeps/paper-ensemble.yaml")


def test_scenarios_lists_the_sweep_files_too(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.splitlines()
    base = data_path("scenarios")
    assert str(base / "paper.yaml") in lines
    assert lines[-3:] == [str(base / "sweeps" / f) for f in ("laws.yaml", "paper-ensemble.yaml", "thresholds.yaml")]


def test_notebook_writes_the_shipped_example(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["notebook"]) == 0
    written = tmp_path / "ptetc-notebook.py"
    assert written.read_bytes() == (ROOT / "examples" / "notebook.py").read_bytes()
    assert capsys.readouterr().out == "wrote ptetc-notebook.py (run it: python ptetc-notebook.py)\n"
    assert main(["notebook"]) == 2                   # never over a file unasked
    assert capsys.readouterr().err == "ptetc: error: ptetc-notebook.py: exists (--force replaces it)\n"
    written.write_text("mine")
    assert main(["notebook", "--force", "--out", str(written)]) == 0
    assert written.read_bytes() == (ROOT / "examples" / "notebook.py").read_bytes()


@pytest.mark.parametrize("reason, category", [
    (None, None),
    ("UAV 2: phi = 31.2 deg left its band (-30, 30) deg at t = 1.000 s (step 1000)", "band"),
    ("UAV 1: consensus error of V = 3 m/s left its transform domain (eq. 11) at t = 0.500 s (step 500)",
     "transform_domain"),
    ("UAV 3: V_mps = nan is not finite at t = 0.002 s (step 2)", "non_finite"),
    ("interrupted by SIGTERM at t = 0.100 s", "signal"),
    ("law lqr.py:LQR: UAV 1: Tx command = nan is not finite at t = 0.001 s (step 1)", "law"),
    ("law lqr.py:LQR stopped the run at t = 0.001 s: gain", "law"),
    ("ValueError: bad", "other"),
])
def test_stop_category(reason, category):
    from ptetc_fdm.analysis.summary import stop_category

    assert stop_category(reason) == category


def test_summary_has_violations_total_and_stop_category(tmp_path):
    sc = ptetc_fdm.load("funnel").with_changes({"duration_s": 1.0, "controller.law": "baseline"})
    free = ptetc_fdm.simulate(sc, plant="analytic")         # the baseline leaves the funnels
    s = free.summary
    assert s["completed"] and s["stop_category"] is None
    totals = [u["violations_total"] for u in s["uavs"]]
    assert totals == [sum(c["violations"] for c in u["constraints"].values()) for u in s["uavs"]]
    assert max(totals) > 0 and sum(totals) == s["team"]["violations"]
    free.save(tmp_path / "r")                       # analyze --check agrees with what was saved
    assert main(["analyze", str(tmp_path / "r"), "--check"]) == 0
    stopped = ptetc_fdm.simulate(sc.with_changes({"stop_on_band_exit": True}), plant="analytic")
    assert not stopped.completed and stopped.summary["stop_category"] == "band"


def test_an_older_summary_without_stop_category_differs(tmp_path, capsys):
    import json

    res = ptetc_fdm.simulate(ptetc_fdm.load("paper").with_changes({"duration_s": 0.05}), plant="analytic")
    run = res.save(tmp_path / "r")
    old = json.loads((run / "summary.json").read_text())
    del old["stop_category"]
    (run / "summary.json").write_text(json.dumps(old))
    assert main(["analyze", str(run), "--check"]) == 1
    assert capsys.readouterr().out.rstrip().endswith("summary.json: differs (recomputed with other settings "
                                                     "or from other logs)")
    assert main(["analyze", str(run), "--write"]) == 0 and main(["analyze", str(run), "--check"]) == 0


def test_run_quiet_prints_nothing_but_errors(tmp_path, capsys):
    argv = ["run", "paper", "--plant", "analytic", "--set", "duration_s=0.05", "--out", str(tmp_path / "r"),
            "--quiet"]
    assert main(argv) == 0
    assert capsys.readouterr() == ("", "")
    assert (tmp_path / "r" / "summary.json").is_file()
    assert main(argv) == 2                              # the directory is used: the error, alone
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1 and err.startswith("ptetc: error: ")


_API_NOTICE = r"""
import numba
import ptetc_fdm
ptetc_fdm.build(ptetc_fdm.load("minimal"))          # installs the notice (kernels cached or not)
numba.njit(lambda x: x + 1)(1)
numba.njit(lambda x: x * 2.0)(1.5)
"""


def test_the_api_announces_compilation_once():
    import subprocess
    import sys

    err = subprocess.run([sys.executable, "-c", _API_NOTICE], capture_output=True, text=True, check=True,
                         timeout=600).stderr.splitlines()
    assert len(err) == 1 and err[0] == jit.NOTICE


def test_sweep_changes_from_the_command_line():
    sw = spec.load("paper-ensemble", {"set": {"duration_s": 0.05}, "plants": ["analytic"], "members.count": 3})
    assert sw.spec.plants == ["analytic"] and sw.spec.members.count == 3 and sw.spec.members.nominal
    assert sw.base.duration_s == 0.05 and sw.spec.set == {"duration_s": 0.05}
    assert len(spec.members(sw)) == 1 * 2 * 3               # analytic x (fixed, relative) x 3
    with pytest.raises(ConfigError, match=r"paper-ensemble.yaml: members.count: Input should be less than"):
        spec.load("paper-ensemble", {"members.count": 10 ** 6})


def test_sweep_command_line_options_and_what_it_says(tmp_path, capsys):
    import importlib.util

    out = tmp_path / "s"
    argv = ["sweep", "paper-ensemble", "--out", str(out), "--workers", "1", "--members", "2",
            "--plants", "analytic", "--set", "duration_s=0.05", "--no-report"]
    assert main(argv[:-1] + ["--members", "0"]) == 2
    assert capsys.readouterr().err == "ptetc: error: --members: must be a whole number >= 1, got 0\n"
    assert main(argv[:8] + ["--plants", "jsb"]) == 2
    assert "--plants: unknown plant(s) jsb" in capsys.readouterr().err
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("Dask dashboard: http://127.0.0.1:")
    assert lines[1].startswith("4 members: 0 done before, 4 flown; 4 completed")
    parquet = importlib.util.find_spec("pyarrow") is not None
    table = "members.parquet, members.csv" if parquet else "members.csv"
    assert lines[2] == f"wrote {out}/{table}, engine.csv, sweep.json, records/"
    assert (out / "members.parquet").is_file() == parquet
    assert main(argv + ["--quiet"]) == 0                 # all done before; --quiet: nothing printed
    assert capsys.readouterr().out == ""
    assert main(argv) == 0                               # all done before: no cluster, no dashboard
    assert capsys.readouterr().out.startswith("4 members: 4 done before, 0 flown")
