"""Damaged run directories: `ptetc analyze` and `ptetc plot` answer every one with one line
`ptetc: error: <file>: <where>: <reason>` and exit 2, or with a valid summary; never a
traceback. Hand-made cases name the line or column; hypothesis mutates a real run."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ptetc_fdm.analysis import files
from ptetc_fdm.analysis.summary import SUMMARY_KEYS
from ptetc_fdm.cli import main
from ptetc_fdm.errors import ConfigError
from tests.analysis.test_summary import short_scenario

FILES = ("log.csv", "events.csv", "meta.json", "summary.json")


@pytest.fixture(scope="session")
def base_run(tmp_path_factory) -> dict[str, bytes]:
    """The files of a tiny run (0.2 s, analytic, every 4th step logged), once per session."""
    tmp = tmp_path_factory.mktemp("base")
    scen = short_scenario(tmp, "paper.yaml", 0.2, figures=False, log_every=4)
    assert main(["run", str(scen), "--plant", "analytic", "--out", str(tmp / "run"), "--quiet"]) == 0
    return {name: (tmp / "run" / name).read_bytes() for name in FILES}


@pytest.fixture(scope="session")
def work(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("work") / "run"


def lay_out(work: Path, contents: dict[str, bytes | None]) -> Path:
    """A run directory with these files (None: absent)."""
    if work.exists():
        shutil.rmtree(work)
    work.mkdir()
    for name, data in contents.items():
        if data is not None:
            (work / name).write_bytes(data)
    return work


def analyze(capsys, d: Path, *options) -> tuple[int, str, str]:
    capsys.readouterr()
    rc = main(["analyze", str(d), *options])
    out, err = capsys.readouterr()
    return rc, out, err


def strict_json(text: str):
    def refuse(token):
        raise AssertionError(f"{token} in JSON output")
    return json.loads(text, parse_constant=refuse)


def assert_one_answer(rc: int, out: str, err: str) -> dict | None:
    """Exit 2 with exactly one error line and nothing else, or a valid strict-JSON summary."""
    assert "Traceback" not in err
    if rc == 2:
        assert out == ""
        assert len(err.splitlines()) == 1 and err.startswith("ptetc: error: "), err
        return None
    assert rc in (0, 1) and err == "", (rc, err)
    summary = strict_json(out)
    assert set(SUMMARY_KEYS) <= set(summary)
    return summary


# ---------------------------------------------------------------- hand-made damage
def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


def set_cell(line: int, column: int, value: bytes):
    """Line numbers as in the error messages (1: the header)."""
    def mutate(data):
        lines = _lines(data)
        cells = lines[line - 1].split(b",")
        cells[column] = value
        lines[line - 1] = b",".join(cells)
        return b"\n".join(lines)
    return mutate


def keep_lines(n: int):
    return lambda data: b"\n".join(_lines(data)[:n]) + b"\n"


def json_set(key, value):
    def mutate(data):
        obj = json.loads(data)
        if value is KeyError:
            del obj[key]
        else:
            obj[key] = value
        return json.dumps(obj).encode()
    return mutate


def replace(old: bytes, new: bytes, count: int = 1):
    return lambda data: data.replace(old, new, count)


# (file, mutation (None: delete the file), the expected error line after 'ptetc: error: <dir>/')
CASES = [
    ("log.csv", lambda d: b"", "log.csv: empty file (no header line)"),
    ("log.csv", keep_lines(1), "log.csv: no data rows (header only)"),
    ("log.csv", lambda d: d[:100], "log.csv: line 1: header truncated: no end of line"),
    ("log.csv", lambda d: d[:len(d) // 2], "log.csv: line {mid}: truncated: the last line has no end of line"),
    ("log.csv", lambda d: d[:-1], "log.csv: line {last}: truncated: the last line has no end of line"),
    ("log.csv", keep_lines(6), "log.csv: line 6: the log ends after UAV 2 of 3"),
    ("log.csv", keep_lines(7), "log.csv: ends at t = 0.004 s but meta.json says the run completed"),
    ("log.csv", replace(b"V_mps,", b"Vx_mps,"), "log.csv: column V_mps: missing"),
    ("log.csv", replace(b"lam_v,", b"lamv,"), "log.csv: column lam_v: missing"),
    ("log.csv", replace(b"lam_v,", b"V_mps,"), "log.csv: column V_mps: appears twice in the header"),
    ("log.csv", replace(b"\n", b",extra\n"), "log.csv: column extra: unknown column"),
    ("log.csv", replace(b"x_m,y_m", b"y_m,x_m"), "log.csv: column 3: 'y_m' where 'x_m' belongs"),
    ("log.csv", set_cell(2, 3, b"1,2"), "log.csv: line 2: 67 fields, expected 66"),
    ("log.csv", replace(b"\n", b"\n\n", 3), "log.csv: line 2: empty line"),
    ("log.csv", set_cell(6, 14, b"abc"), "log.csv: line 6, column V_mps: not a number: 'abc'"),
    ("log.csv", set_cell(6, 14, b""), "log.csv: line 6, column V_mps: empty cell"),
    ("log.csv", set_cell(6, 14, b"1\x002"), "log.csv: line 6, column V_mps: not a number"),
    ("log.csv", set_cell(6, 0, b"nan"), "log.csv: line 6, column t_s: not finite (nan)"),
    ("log.csv", set_cell(6, 0, b"inf"), "log.csv: line 6, column t_s: not finite (inf)"),
    ("log.csv", set_cell(6, 14, b"nan"), "log.csv: line 6, column V_mps: nan (meta.json says the run completed"),
    ("log.csv", set_cell(6, 30, b"inf"), "log.csv: line 6, column Tx_held_N: inf (meta.json says the run completed"),
    ("log.csv", set_cell(6, 17, b"nan"), "log.csv: line 6, column V_d_mps: nan (references and bands are always"),
    ("log.csv", set_cell(6, 23, b"-inf"), "log.csv: line 6, column V_hi_mps: -inf (references and bands are always"),
    ("log.csv", set_cell(6, 1, b"0"), "log.csv: line 6, column uav: 0 is not a UAV number"),
    ("log.csv", set_cell(6, 1, b"2.5"), "log.csv: line 6, column uav: 2.5 is not a UAV number"),
    ("log.csv", set_cell(6, 1, b"7"), "log.csv: line 6, column uav: UAV 7 where UAV 2 belongs"),
    ("log.csv", set_cell(6, 0, b"0.5"), "log.csv: lines 5-7, column t_s: UAVs 1..3 of one logged time at different"),
    ("log.csv", lambda d: b"\n".join([_lines(d)[0]] + _lines(d)[4:7] + _lines(d)[1:4] + _lines(d)[7:]),
     "log.csv: line 5, column t_s: 0 after 0.004: times not increasing"),
    ("events.csv", lambda d: b"", "events.csv: empty file (no header line)"),
    ("events.csv", lambda d: d[:len(d) // 2], "events.csv: line {mid}: truncated"),
    ("events.csv", replace(b"channel", b"chan"), "events.csv: column channel: missing"),
    ("events.csv", set_cell(4, 0, b"x"), "events.csv: line 4, column t_s: not a number: 'x'"),
    ("events.csv", set_cell(4, 0, b"nan"), "events.csv: line 4, column t_s: not finite (nan)"),
    ("events.csv", set_cell(12, 0, b"0.5"), "events.csv: line 13, column t_s: "),
    ("events.csv", set_cell(4, 1, b"9"), "events.csv: line 4, column uav: 9 is not a UAV of log.csv (1..3)"),
    ("events.csv", set_cell(4, 2, b"elevator"), "events.csv: line 4, column channel: 'elevator' is not a channel"),
    ("events.csv", set_cell(4, 3, b"zz"), "events.csv: line 4, column Tx_N: not a number: 'zz'"),
    ("meta.json", None, "incomplete run (no meta.json): killed or still running?"),
    ("events.csv", None, "events.csv: not found"),
    ("log.csv", None, "log.csv: not found"),
    ("meta.json", lambda d: b"", "meta.json: empty file (no JSON)"),
    ("meta.json", lambda d: d[:50], "meta.json: line 3: not valid JSON"),
    ("meta.json", lambda d: b"[1, 2]", "meta.json: a JSON array where an object belongs"),
    ("meta.json", lambda d: b"null", "meta.json: a JSON null where an object belongs"),
    ("meta.json", replace(b'"dt_s": 0.001', b'"dt_s": NaN'), "meta.json: NaN is not valid JSON"),
    ("meta.json", replace(b'"dt_s": 0.001', b'"dt_s": -Infinity'), "meta.json: -Infinity is not valid JSON"),
    ("meta.json", replace(b"paper", b"p\xe9per"), "meta.json: not UTF-8 text"),
    ("meta.json", json_set("dt_s", "0.001"), 'meta.json: dt_s: must be a finite number > 0, not "0.001"'),
    ("meta.json", json_set("dt_s", 0), "meta.json: dt_s: must be a finite number > 0, not 0"),
    ("meta.json", json_set("dt_s", KeyError), "meta.json: dt_s: missing"),
    ("meta.json", json_set("completed", "yes"), 'meta.json: completed: must be true or false, not "yes"'),
    ("meta.json", json_set("log_every", True), "meta.json: log_every: must be an integer >= 1, not true"),
    ("meta.json", json_set("log_every", 2.5), "meta.json: log_every: must be an integer >= 1, not 2.5"),
    ("meta.json", json_set("settle_bands", {"m/s": 0.5}), "meta.json: settle_bands: must be an object"),
    ("meta.json", json_set("prescribed_time_s", None), "meta.json: prescribed_time_s: must be a finite number"),
    ("meta.json", json_set("scenario", 5), "meta.json: scenario: must be a string, not 5"),
    ("summary.json", lambda d: d[:30], "summary.json: line 3: not valid JSON"),
    ("summary.json", lambda d: b'"summary"', "summary.json: a JSON string where an object belongs"),
    ("summary.json", json_set("team", KeyError), "summary.json: team: missing"),
    ("summary.json", json_set("uavs", [1]), "summary.json: uavs: must be a list of per-UAV objects"),
]


@pytest.mark.parametrize("name, mutate, expected", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_damaged_file_is_one_line_naming_where(base_run, work, capsys, name, mutate, expected):
    contents = dict(base_run)
    contents[name] = None if mutate is None else mutate(base_run[name])
    d = lay_out(work, contents)
    n_lines = base_run[name].count(b"\n")
    expected = expected.format(mid=base_run[name][:len(base_run[name]) // 2].count(b"\n") + 1, last=n_lines)
    rc, out, err = analyze(capsys, d)
    assert (rc, out) == (2, "")
    assert err.startswith(f"ptetc: error: {d}" + ("/" if expected[0] != "i" else ": ") + expected), err
    assert err.count("\n") == 1


def test_plot_refuses_what_analyze_refuses(base_run, work, capsys):
    """plot reads through the same checks (before drawing anything; it needs no summary.json)."""
    for name, mutate, expected in [c for c in CASES if c[0] != "summary.json"][::6]:
        contents = dict(base_run)
        contents[name] = None if mutate is None else mutate(base_run[name])
        d = lay_out(work, contents)
        _, _, err = analyze(capsys, d)
        assert main(["plot", str(d), "--out", str(d / "figures")]) == 2
        assert capsys.readouterr().err == err
        assert not (d / "figures").exists()


def test_values_a_run_may_log_are_summarized(base_run, work, capsys):
    """Any number in a signal column (the baseline logs NaN there), a huge finite state."""
    lam_v = _lines(base_run["log.csv"])[0].split(b",").index(b"lam_v")
    for name, mutate in (("log.csv", set_cell(6, lam_v, b"nan")), ("log.csv", set_cell(6, lam_v, b"-inf")),
                         ("log.csv", set_cell(6, 14, b"1e308"))):
        d = lay_out(work, {**base_run, name: mutate(base_run[name])})
        rc, out, err = analyze(capsys, d, "--json")
        assert rc == 0 and assert_one_answer(rc, out, err)["uavs"][1]["peaks"]["finite"]


def test_a_stopped_run_logs_non_finite_states_only_at_its_last_time(base_run, work, capsys):
    stopped = json_set("completed", False)(base_run["meta.json"])
    last = base_run["log.csv"].count(b"\n")
    for line, rc in ((6, 2), (last, 0)):
        d = lay_out(work, {**base_run, "meta.json": stopped, "log.csv": set_cell(line, 14, b"inf")(base_run["log.csv"])})
        got, out, err = analyze(capsys, d, "--json")
        summary = assert_one_answer(got, out, err)
        assert got == rc
        if rc:
            assert "line 6, column V_mps: inf (before the last logged time" in err
        else:       # the last line: UAV 3's row of the last logged time
            assert [u["peaks"]["finite"] for u in summary["uavs"]] == [True, True, False]


class _NaNPlant:
    """A plant whose UAV 2 theta becomes NaN at step 30 (the run stops there)."""

    def __init__(self, plant):
        self.plant, self.k = plant, 0
        self.n_uav, self.dt, self.input_delay_steps = plant.n_uav, plant.dt, plant.input_delay_steps

    def reset(self, *args):
        return self.plant.reset(*args)

    def step(self, *args):
        obs, self.k = self.plant.step(*args).copy(), self.k + 1
        if self.k == 30:
            obs[1, 7] = np.nan
        return obs

    def close(self):
        self.plant.close()


def test_a_run_stopped_by_a_non_finite_state_is_accepted(tmp_path, monkeypatch, capsys):
    """Its last logged time holds the NaN (and NaN commands): a summary, equal to summary.json."""
    from ptetc_fdm.sim import runner

    real = runner.make_plant
    monkeypatch.setattr(runner, "make_plant", lambda *a, **k: _NaNPlant(real(*a, **k)))
    scen = short_scenario(tmp_path, "paper.yaml", 0.1)
    assert main(["run", str(scen), "--plant", "analytic", "--out", str(tmp_path / "run"), "--quiet"]) == 1
    rc, out, err = analyze(capsys, tmp_path / "run", "--json", "--check")
    summary = assert_one_answer(rc, out, err)
    assert rc == 0 and summary["completed"] is False and "theta_rad = nan" in summary["stop_reason"]
    assert [u["peaks"]["finite"] for u in summary["uavs"]] == [True, False, True]
    assert b"nan" in (tmp_path / "run" / "log.csv").read_bytes().splitlines()[-2]


@pytest.mark.parametrize("option, value", [("--tc", "nan"), ("--tc", "0"), ("--tc", "1e400"),
                                           ("--settle-speed", "-1"), ("--settle-angle", "inf")])
def test_non_finite_options(base_run, work, capsys, option, value):
    d = lay_out(work, base_run)
    rc, out, err = analyze(capsys, d, option, value)
    assert (rc, out) == (2, "")
    assert re.fullmatch(rf"ptetc: error: {option}: must be a finite number > 0, got \S+\n", err)


def test_analyze_json_does_not_need_summary_json(base_run, work, capsys):
    d = lay_out(work, {**base_run, "summary.json": b"{"})
    rc, out, _ = analyze(capsys, d, "--json")
    assert rc == 0 and strict_json(out) == json.loads(base_run["summary.json"])
    assert analyze(capsys, d, "--write")[0] == 0
    assert analyze(capsys, d, "--check")[0] == 0


# ---------------------------------------------------------------- the line checker
@given(rows=st.lists(st.lists(st.sampled_from(["1", "", "ab", "2.5"]), min_size=1, max_size=4), max_size=12),
       tail=st.booleans(), chunk=st.integers(1, 40))
@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_check_lines_agrees_with_a_plain_reading(tmp_path, monkeypatch, rows, tail, chunk):
    """Any chunk size gives the answer of reading line by line."""
    text = "a,b,c\n" + "".join(",".join(r) + "\n" for r in rows)
    if tail and rows:
        text = text[:-1]
    path = tmp_path / "t.csv"
    path.write_text(text)
    lines = text.split("\n")[1:]
    expect = None
    for i, line in enumerate(lines[:-1]):
        if line.count(",") != 2:
            expect = f"line {i + 2}: " + ("empty line" if not line else f"{line.count(',') + 1} fields, expected 3")
            break
    if expect is None and lines[-1]:
        expect = f"line {len(lines) + 1}: truncated"
    monkeypatch.setattr(files, "CHUNK_BYTES", chunk)
    try:
        assert files.check_lines(path, 3, len("a,b,c\n")) == len(lines) - 1
        got = None
    except ConfigError as exc:
        got = f"{exc.field}: {exc.reason}"
    assert (got is None and expect is None) or got.startswith(expect), (got, expect)


# ---------------------------------------------------------------- fuzzing a real run
CELLS = st.sampled_from([b"abc", b"nan", b"NaN", b"inf", b"-inf", b"", b" ", b"1e308", b"-1e999", b"0x1F",
                         b"1,2", b'"', b"\x00", b"\xff", b"0", b"-1", b"3", b"1.5", b"thrust", b"surfaces"]) \
    | st.binary(max_size=6)
JSON_VALUES = st.recursive(st.none() | st.booleans() | st.integers(-5, 10**6) | st.floats() | st.text(max_size=6),
                           lambda inner: st.lists(inner, max_size=2) | st.dictionaries(
                               st.sampled_from(["m/s", "deg", "x"]), inner, max_size=2), max_leaves=4)


def _csv_mutation(draw, data: bytes) -> bytes:
    lines = _lines(data)[:-1]          # the last element is the empty string after the final newline
    header = lines[0].split(b",")
    kind = draw(st.sampled_from(["truncate", "cell", "cell", "delete column", "rename column", "swap lines",
                                 "duplicate line", "delete line", "insert bytes"]))
    if kind == "truncate":
        return data[:draw(st.integers(0, len(data) - 1))]
    if kind == "insert bytes":
        at = draw(st.integers(0, len(data)))
        return data[:at] + draw(st.binary(min_size=1, max_size=8)) + data[at:]
    if kind in ("delete column", "rename column"):
        j = draw(st.integers(0, len(header) - 1))
        if kind == "rename column":
            header[j] = draw(st.sampled_from([b"", b"x", b"t_s", b"uav", b"V_mps"]) | st.binary(max_size=5))
            return b"\n".join([b",".join(header)] + lines[1:]) + b"\n"
        return b"".join(b",".join(c for k, c in enumerate(line.split(b",")) if k != j) + b"\n" for line in lines)
    if len(lines) < 2:
        return data[:-1]
    i = draw(st.integers(1, len(lines) - 1))
    if kind == "cell":
        cells = lines[i].split(b",")
        cells[draw(st.integers(0, len(cells) - 1))] = draw(CELLS)
        lines[i] = b",".join(cells)
    elif kind == "swap lines":
        k = draw(st.integers(1, len(lines) - 1))
        lines[i], lines[k] = lines[k], lines[i]
    elif kind == "duplicate line":
        lines.insert(i, lines[i])
    else:
        del lines[i]
    return b"\n".join(lines) + b"\n"


def _json_mutation(draw, data: bytes) -> bytes:
    kind = draw(st.sampled_from(["truncate", "set", "set", "delete", "whole"]))
    if kind == "truncate":
        return data[:draw(st.integers(0, len(data) - 1))]
    if kind == "whole":
        return draw(st.binary(max_size=12) | JSON_VALUES.map(lambda v: json.dumps(v).encode()))
    obj = json.loads(data)
    key = draw(st.sampled_from(sorted(obj) + ["extra"]))
    if kind == "delete":
        obj.pop(key, None)
    else:
        obj[key] = draw(JSON_VALUES)
    return json.dumps(obj).encode()          # writes NaN / Infinity for non-finite floats


def damage(draw, base: dict[str, bytes]) -> dict[str, bytes | None]:
    """One or two of the run's files mutated (``draw``: hypothesis' data.draw)."""
    contents = dict(base)
    for name in draw(st.lists(st.sampled_from(FILES), min_size=1, max_size=2, unique=True)):
        if draw(st.integers(0, 19)) == 0:
            contents[name] = None                # the file is missing
        elif name.endswith(".csv"):
            contents[name] = _csv_mutation(draw, base[name])
        else:
            contents[name] = _json_mutation(draw, base[name])
    return contents


@given(data=st.data())
@settings(max_examples=300, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
def test_fuzzed_run_directories_get_one_answer(base_run, work, capsys, data):
    """Any mutation of a real run: exit 2 with one line, or exit 0/1 (--check) with a valid
    summary; exit 0 only when it equals summary.json."""
    contents = damage(data.draw, base_run)
    d = lay_out(work, contents)
    rc, out, err = analyze(capsys, d, "--json", "--check")
    summary = assert_one_answer(rc, out, err)
    if rc == 0:
        assert summary == json.loads(contents["summary.json"])


@given(cut=st.integers(0, 10**9), name=st.sampled_from(["log.csv", "events.csv"]))
@settings(max_examples=80, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_a_cut_file_is_never_read_as_a_shorter_run(base_run, work, capsys, cut, name):
    """log.csv cut anywhere: exit 2 (a cut row, missing rows of a completed run); events.csv
    cut inside a line: exit 2 naming the line."""
    full = base_run[name]
    cut %= len(full)
    d = lay_out(work, {**base_run, name: full[:cut]})
    rc, out, err = analyze(capsys, d, "--json", "--check")
    assert_one_answer(rc, out, err)
    if name == "log.csv" or full[cut - 1:cut] != b"\n":
        assert rc == 2
    if cut and full[cut - 1:cut] != b"\n":
        line = full[:cut].count(b"\n") + 1
        assert f"line {line}: " in err and "truncated" in err


def test_analyze_write_never_follows_a_symlink(base_run, tmp_path, capsys):
    """analyze --write into a run whose summary.json is a symlink: one line, exit 2, the
    file it points to untouched."""
    run = tmp_path / "run"
    run.mkdir()
    for name, data in base_run.items():
        if name != "summary.json":
            (run / name).write_bytes(data)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    (run / "summary.json").symlink_to(victim)
    assert main(["analyze", str(run), "--write"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("ptetc: error: ") and "summary.json" in err[0]
    assert victim.read_text() == "precious\n"


def test_parquet_columns_of_the_wrong_type_are_named():
    """Before: a log.parquet with a column of strings reached numpy (an internal error, exit 1)."""
    import pandas as pd

    from ptetc_fdm.errors import ConfigError

    good = pd.DataFrame({"t_s": [0.0, 0.1], "uav": [1, 1], "channel": ["thrust", "surfaces"]})
    files.check_parquet_types(Path("events.parquet"), good, text=("channel",))
    for bad, column, what in ((good.assign(t_s=["0", "0.1"]), "t_s", "not numbers"),
                              (good.assign(uav=[True, False]), "uav", "not numbers"),
                              (good.assign(channel=[1, 2]), "channel", "not text")):
        with pytest.raises(ConfigError) as info:
            files.check_parquet_types(Path("events.parquet"), bad, text=("channel",))
        assert info.value.field == f"column {column}" and info.value.reason.startswith(what)
