"""The public API (ptetc_fdm.api, the package's face), --set and --format of the CLI,
and the data dictionary."""

import inspect
import json
import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

import ptetc_fdm
from ptetc_fdm import api
from ptetc_fdm.analysis.summary import summarize
from ptetc_fdm.cli import main, parse_settings
from ptetc_fdm.control.law_types import SIGNAL_DESCRIPTIONS, SIGNAL_NAMES
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.plants.base import OBS_DESCRIPTIONS, OBS_NAMES
from ptetc_fdm.sim import runner
from ptetc_fdm.sim.record import read_back

PAPER = "scenarios/paper.yaml"


@pytest.fixture(scope="module")
def short(tmp_path_factory):
    """The paper scenario cut to 0.3 s, as a file (the CLI's input) and loaded."""
    data = yaml.safe_load(open(PAPER))
    data["duration_s"] = 0.3
    path = tmp_path_factory.mktemp("scen") / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    return path, ptetc_fdm.load(path)


@pytest.fixture(scope="module")
def analytic(short):
    return ptetc_fdm.simulate(short[1], plant="analytic")


# ---------------------------------------------------------------- with_changes
def test_with_changes_sets_dotted_paths_typed_by_the_schema():
    sc = ptetc_fdm.load(PAPER)
    sc2 = sc.with_changes({"triggers.thrust_N.a_rel": "0.4", "uavs.1.V_mps": 21,
                           "uavs[2].bands.roll_deg.abs": 10.0,
                           "disturbances.d_w_radps2.2": [0.0, 0.0, 0.1]})
    assert sc2.triggers.thrust_N.a_rel == 0.4 and sc2.uavs[1].V_mps == 21.0
    assert isinstance(sc2.uavs[1].V_mps, float)
    assert sc2.uavs[2].bands.roll_deg == {"abs": 10.0}
    assert sc2.disturbances.d_w_radps2[2] == [0.0, 0.0, 0.1]
    assert sc.triggers.thrust_N.a_rel == 0.6 and sc.uavs[1].V_mps == 19.5     # unchanged
    assert sc2.source == sc.source
    assert sc.with_changes({"open_loop.ramp_s": 0.2}).open_loop.ramp_s == 0.2  # section created


@pytest.mark.parametrize("changes,field,reason", [
    ({"uavs.5.V_mps": 2.0}, "uavs.5.V_mps", "uavs has items 0..2"),
    ({"uavs.first.V_mps": 2.0}, "uavs.first.V_mps", "uavs has items 0..2"),
    ({"dt_s.value": 1.0}, "dt_s.value", "dt_s is a value"),
    ({"a..b": 1.0}, "a..b", "not a dotted path"),
    ({"triggers.thrust.a_rel": 0.4}, "triggers.thrust", "unknown key"),
    ({"triggers.thrust_N.a_rel": 2.0}, "triggers.thrust_N.a_rel", "less than 1"),
    ({"uavs.0.V_mps": "fast"}, "uavs[0].V_mps", "valid number"),
])
def test_with_changes_bad_path_or_value_names_it(changes, field, reason):
    with pytest.raises(ConfigError) as info:
        ptetc_fdm.load(PAPER).with_changes(changes)
    assert info.value.field == field and reason in info.value.reason
    assert info.value.path == PAPER


# ---------------------------------------------------------------- simulate, Result
def test_simulate_writes_nothing(short, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = ptetc_fdm.simulate(short[1].with_changes({"duration_s": 0.05}), plant="analytic")
    assert res.completed and res.summary["completed"] and len(res.plot()) == 6
    assert list(tmp_path.iterdir()) == []


def test_result_equals_the_files_of_ptetc_run(short, analytic, tmp_path):
    """save() writes the bytes `ptetc run` writes; log, events and summary equal what
    is read back and what `ptetc analyze` computes from the files."""
    path, _ = short
    cli_dir = tmp_path / "cli"
    assert main(["run", str(path), "--plant", "analytic", "--out", str(cli_dir), "--quiet"]) == 0
    api_dir = analytic.save(tmp_path / "api")
    for name in ("log.csv", "events.csv", "meta.json", "summary.json"):
        assert (api_dir / name).read_bytes() == (cli_dir / name).read_bytes(), name
    assert sorted(p.name for p in (api_dir / "figures").iterdir()) == sorted(
        p.name for p in (cli_dir / "figures").iterdir())
    log, events = pd.read_csv(cli_dir / "log.csv"), pd.read_csv(cli_dir / "events.csv")
    assert list(analytic.log.columns) == list(runner.LOG_HEADER) == list(log.columns)
    assert list(analytic.events.columns) == list(runner.EVENT_COLUMNS) == list(events.columns)
    pd.testing.assert_frame_equal(analytic.log, log, check_dtype=False, check_exact=True)
    pd.testing.assert_frame_equal(analytic.events, events, check_exact=True)
    assert analytic.summary == summarize(cli_dir) == json.loads((cli_dir / "summary.json").read_text())
    assert analytic.meta == json.loads((cli_dir / "meta.json").read_text())


def test_to_pandas_flattens_the_summary_per_uav(analytic):
    frames = analytic.to_pandas()
    table = frames["summary"]
    assert list(table["uav"]) == [1, 2, 3]
    counts = analytic.events.groupby("uav").size()
    assert list(table["events.thrust.count"] + table["events.surfaces.count"]) == list(counts)
    assert frames["log"] is analytic.log


def test_parquet_holds_the_csv_values(short, tmp_path):
    """(Without figures but those `ptetc plot` draws of the Parquet run: the tables are the test.)"""
    res = ptetc_fdm.simulate(short[1].with_changes({"analysis.figures": False}), plant="analytic")
    d = res.save(tmp_path / "run", format="parquet")
    assert not (d / "log.csv").exists() and (d / "log.parquet").is_file() and not (d / "figures").exists()
    pd.testing.assert_frame_equal(pd.read_parquet(d / "log.parquet"), res.log, check_exact=True)
    assert summarize(d) == res.summary
    res.save(d)                            # back to CSV: the Parquet tables go
    assert not (d / "log.parquet").exists() and summarize(d) == res.summary
    out = tmp_path / "cli"
    run = ["run", str(short[0]), "--plant", "analytic", "--format", "parquet", "--out", str(out), "--quiet",
           "--set", "analysis.figures=false"]
    assert main(run) == 0
    assert main(["analyze", str(out), "--check"]) == 0
    assert main(["plot", str(out)]) == 0 and (out / "figures" / "states_bands.png").is_file()
    # the run-directory rules of CSV runs (docs/runs.md): a used --out refused, --force replaces
    assert main(run) == 2
    assert main(run + ["--force"]) == 0 and not list(tmp_path.glob(".cli.*"))


def test_parquet_without_pyarrow_is_one_line(short, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "pyarrow", None)        # import pyarrow fails
    assert main(["run", str(short[0]), "--format", "parquet", "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install 'ptetc-fdm[parquet]'" in err
    assert not (tmp_path / "r").exists()


def test_a_run_that_stops_returns_its_partial_result(short, tmp_path):
    """The paper's surface law (60) as read diverges within milliseconds (test_runner)."""
    sc = short[1].with_changes({"controller.surface_law": "paper", "controller.initial_g_hat": 1.0,
                                "duration_s": 1.0})
    res = ptetc_fdm.simulate(sc, plant="analytic")
    assert not res.completed and not res.meta["completed"]
    assert "left its band" in res.meta["stop_reason"] == res.summary["stop_reason"]
    assert 0 < res.log["t_s"].max() < 1.0
    assert summarize(res.save(tmp_path / "r")) == res.summary
    with pytest.raises(ptetc_fdm.SimulationStopped):
        api.run(sc, tmp_path / "run", plant="analytic")
    assert json.loads((tmp_path / "run" / "summary.json").read_text()) == res.summary


def test_a_setup_is_flown_as_built(short):
    setup = ptetc_fdm.build(short[1].with_changes({"duration_s": 0.02}), plant="analytic",
                            trigger="periodic")
    res = ptetc_fdm.simulate(setup)
    assert res.meta["trigger"] == "periodic" and len(res.events) == 20 * 3 * 2
    with pytest.raises(TypeError, match="plant"):
        ptetc_fdm.simulate(setup, plant="jsbsim")


def test_as_written_is_what_python_formats_and_reads():
    rng = np.random.default_rng(3)
    x = np.concatenate([rng.standard_normal(20000) * 10.0 ** rng.integers(-40, 40, 20000),
                        np.arange(3000) * 0.001, [0.0, -0.0, np.inf, -np.inf, 1e-300, 5e-324,
                                                  1e300, 100.0, 1234500000.0, 9999999999.5]])
    got = read_back(x)
    assert np.array_equal(got, [float("%.10g" % v) for v in x])
    assert np.array_equal(np.signbit(got), np.signbit(x))
    assert np.isnan(read_back(np.array([np.nan]))).all()


# ---------------------------------------------------------------- --set
def test_parse_settings_reads_yaml_values():
    assert parse_settings(["a.b=0.4", "c=baseline", "d=[1, 2]", "e=true", "f = 3"]) == {
        "a.b": 0.4, "c": "baseline", "d": [1, 2], "e": True, "f": 3}


@pytest.mark.parametrize("item,text", [
    ("novalue", "--set: expected key=value, got 'novalue'"),
    ("uavs.7.V_mps=2", "(with --set): uavs.7.V_mps: uavs has items 0..2"),
    ("triggers.thrust_N.a_rel=2", "(with --set): triggers.thrust_N.a_rel: Input should be less than 1"),
    ("a=[1, 2", "--set: a: not a YAML value"),
])
def test_set_errors_are_one_line(short, item, text, capsys):
    for command in ("run", "compare", "crosscheck"):
        assert main([command, str(short[0]), "--set", item]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and err.startswith("ptetc: error: ") and text in err


def test_set_changes_the_run(short, tmp_path):
    out = tmp_path / "r"
    assert main(["run", str(short[0]), "--plant", "analytic", "--out", str(out), "--quiet",
                 "--set", "duration_s=0.1", "--set", "uavs.1.V_mps=21"]) == 0
    log = pd.read_csv(out / "log.csv")
    assert log["t_s"].max() == pytest.approx(0.099)
    assert log.loc[(log["uav"] == 2) & (log["t_s"] == 0), "V_mps"].item() == pytest.approx(21.0)


def test_set_reaches_compare_and_crosscheck(short, tmp_path, monkeypatch):
    from ptetc_fdm.studies import compare, crosscheck

    seen = {}

    def record(key, report):
        def fake(scen, *args, **kwargs):
            seen[key] = scen
            return report
        return fake

    monkeypatch.setattr(compare, "compare", record("compare", {"runs": []}))
    monkeypatch.setattr(compare, "format_claims", lambda report: "")
    monkeypatch.setattr(crosscheck, "crosscheck", record("cross", {"pass": True}))
    monkeypatch.setattr(crosscheck, "format_table", lambda report: "")
    assert main(["compare", str(short[0]), "--out", str(tmp_path / "c"), "--set", "uavs.0.V_mps=22"]) == 0
    assert main(["crosscheck", "scenarios/crosscheck.yaml", "--out", str(tmp_path / "x"),
                 "--set", "dt_s=0.002"]) == 0
    assert seen["compare"].uavs[0].V_mps == 22.0 and seen["cross"].dt_s == 0.002
    assert main(["compare", str(short[0]), "--out", str(tmp_path / "c"), "--resume",
                 "--set", "uavs.0.V_mps=22"]) == 2


# ---------------------------------------------------------------- the public face
def test_import_is_lazy_and_all_names_resolve():
    code = ("import sys, ptetc_fdm; a = 'ptetc_fdm.api' in sys.modules; "
            "[getattr(ptetc_fdm, n) for n in ptetc_fdm.__all__]; print(a, 'ptetc_fdm.api' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "True"]
    with pytest.raises(AttributeError):
        ptetc_fdm.no_such_name


def _takes_arguments(func) -> bool:
    params = [p for p in inspect.signature(func).parameters.values() if p.name not in ("self", "cls")]
    return bool(params)


def _public_callables():
    for name in ptetc_fdm.__all__:
        obj = getattr(ptetc_fdm, name)
        yield name, obj
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if not attr.startswith("_") and inspect.isfunction(member):
                    yield f"{name}.{attr}", member


@pytest.mark.parametrize("name,obj", list(_public_callables()), ids=lambda v: v if isinstance(v, str) else "")
def test_every_public_name_has_a_numpydoc_docstring(name, obj):
    doc = obj.__doc__
    assert doc and doc.strip(), f"{name}: no docstring"
    func = obj.__init__ if inspect.isclass(obj) and "__init__" in vars(obj) else obj
    if inspect.isclass(obj) and func is obj:
        return                              # no own constructor: nothing to document
    if _takes_arguments(func):
        assert "Parameters\n" in inspect.cleandoc(doc), f"{name}: no Parameters section"
        ret = inspect.signature(func).return_annotation
        if not inspect.isclass(obj) and ret not in (None, "None", inspect.Signature.empty):
            assert "Returns\n" in inspect.cleandoc(doc), f"{name}: no Returns section"


# ---------------------------------------------------------------- data dictionary
def test_every_column_is_described_once():
    assert tuple(OBS_DESCRIPTIONS) == OBS_NAMES
    assert tuple(SIGNAL_DESCRIPTIONS) == SIGNAL_NAMES
    assert tuple(runner.LOG_DESCRIPTIONS) == (("t_s", "uav") + runner.REF_COLUMNS
                                              + runner.BAND_COLUMNS + runner.HELD_COLUMNS
                                              + runner.APPLIED_COLUMNS)
    assert tuple(runner.EVENT_DESCRIPTIONS) == runner.EVENT_COLUMNS
    table = api.data_dictionary()
    from ptetc_fdm.sim import effects           # the columns of the sensors and the network, last
    assert list(table.loc[table["file"] == "log.csv", "column"]) == list(
        runner.LOG_HEADER + runner.APPLIED_COLUMNS + effects.MEAS_COLUMNS + effects.SENT_COLUMNS
        + (runner.LAW_SIGNAL_COLUMN,))
    assert list(table.loc[table["file"] == "events.csv", "column"]) == list(
        runner.EVENT_COLUMNS + effects.NETWORK_EVENT_COLUMNS)
    assert table["meaning"].str.len().min() > 5


UNIT_OF_SUFFIX = {"s": "s", "m": "m", "mps": "m/s", "mps2": "m/s^2", "rad": "rad", "radps": "rad/s",
                  "radps2": "rad/s^2", "N": "N", "spm": "s/m", "s2pm2": "s^2/m^2", "pm": "1/m",
                  "prad": "1/rad"}


def test_units_agree_with_the_column_names():
    table = api.data_dictionary()
    for row in table.itertuples():
        suffix = row.column.rpartition("_")[2]
        if suffix in UNIT_OF_SUFFIX and "_" in row.column:
            assert row.unit == UNIT_OF_SUFFIX[suffix], row.column
    units = dict(zip(table["column"], table["unit"]))
    assert units["lam_v"] == "m^4/s^5" and units["lam_w_p"] == "1/s" and units["g_hat"] == "s^4"


def test_data_dictionary_file_is_current():
    assert api.DATA_DICTIONARY_FILE.read_text() == api.data_dictionary_markdown(), \
        "stale: run python -m ptetc_fdm.api"


# ---------------------------------------------------------------- the example
def test_the_notebook_example_runs(tmp_path, monkeypatch, capsys):
    import matplotlib.pyplot as plt

    example = Path(__file__).resolve().parents[1] / "examples" / "notebook.py"
    monkeypatch.setattr(sys, "argv", [str(example), "--duration", "0.2", "--out", str(tmp_path)])
    runpy.run_path(str(example), run_name="__main__")
    plt.close("all")
    out = capsys.readouterr().out
    assert "on analytic" in out and "on jsbsim" in out and "wrote 6 figures" in out
    assert len(list(tmp_path.glob("*.png"))) == 4
