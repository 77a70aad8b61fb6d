"""Scenario loading: a good file loads; every bad input gives one line naming file, field, reason."""

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.cli import main
from ptetc_fdm.errors import ConfigError

GOOD = textwrap.dedent("""\
    name: t
    dt_s: 0.001
    duration_s: 1.0
    uavs:
      - {x_m: -20.0, y_m: -10.0, altitude_m: 100.0, V_mps: 20.0, theta_deg: 1.0}
    """)


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_good_file_loads(tmp_path):
    s = scenario.load(write(tmp_path, GOOD))
    assert s.n_uav == 1 and s.n_steps == 1000
    x0 = s.initial_states()[0]
    np.testing.assert_allclose(x0[:6], [-20, -10, -100, 20, 0, 0])
    assert x0[7] == pytest.approx(np.radians(1.0))


def test_shipped_scenarios_load():
    for path in ("scenarios/crosscheck.yaml",):
        assert scenario.load(path).n_uav == 3


BAD = {
    "yaml syntax": (GOOD + "uavs: [\n", "", "YAML syntax error"),
    "unknown key": (GOOD + "speed: 3\n", "speed", "unknown key"),
    "wrong type": (GOOD.replace("duration_s: 1.0", "duration_s: long"), "duration_s", "number"),
    "dt zero": (GOOD.replace("dt_s: 0.001", "dt_s: 0"), "dt_s", "greater than 0"),
    "dt negative": (GOOD.replace("dt_s: 0.001", "dt_s: -0.01"), "dt_s", "greater than 0"),
    "zero speed": (GOOD.replace("V_mps: 20.0", "V_mps: 0.0"), "uavs[0].V_mps", "greater than 0"),
    "unknown plant": (GOOD + "plant: xplane\n", "plant", "'analytic' or 'jsbsim'"),
    "missing aircraft": (GOOD + "aircraft: no_such_uav\n", "aircraft", "not found"),
    "missing field": (GOOD.replace("dt_s: 0.001\n", ""), "dt_s", "required"),
    "unknown nested key": (GOOD.replace("theta_deg: 1.0", "theta_deg: 1.0, yaw: 3"), "uavs[0].yaw", "unknown key"),
    "not a mapping": ("- 1\n- 2\n", "", "mapping"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_names_file_field_reason(tmp_path, case, capsys):
    text, field, reason = BAD[case]
    path = write(tmp_path, text)
    with pytest.raises(ConfigError) as info:
        scenario.load(path)
    assert info.value.field == field
    assert reason in info.value.reason
    # The command line prints it as one line and exits 2.
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(path) in err and reason in err and (field in err)


def test_missing_file(tmp_path, capsys):
    missing = tmp_path / "nope.yaml"
    assert main(["crosscheck", str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"ptetc: error: {missing}: scenario file not found"


def test_no_traceback_from_the_installed_entry_point(tmp_path):
    path = write(tmp_path, GOOD.replace("dt_s: 0.001", "dt_s: 0"))
    proc = subprocess.run([sys.executable, "-m", "ptetc_fdm", "crosscheck", str(path)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and "dt_s" in proc.stderr


# Each refused at load with one line naming the field (bad values anywhere, booleans, steps).
LOAD_ERRORS = {
    "nan": ("duration_s: 1.0", "duration_s: .nan", "duration_s", "not a finite number"),
    "inf": ("V_mps: 20.0", "V_mps: .inf", "uavs[0].V_mps", "not a finite number"),
    "1e308": ("x_m: -20.0", "x_m: 1e308", "uavs[0].x_m", "magnitude above 1e+12"),
    "huge integer": ("x_m: -20.0", "x_m: " + "9" * 400, "uavs[0].x_m", "an integer of 400 digits"),
    "boolean step": ("dt_s: 0.001", "dt_s: true", "dt_s", "booleans are not numbers"),
    "quoted non-number": ("dt_s: 0.001", "dt_s: 'small'", "dt_s", "valid number (got 'small')"),
    "quoted nan": ("dt_s: 0.001", "dt_s: 'nan'", "dt_s", "should be a finite number (got nan)"),
    "quoted 1e308": ("x_m: -20.0", "x_m: '1e308'", "uavs[0].x_m", "magnitude at most 1e+12"),
    "float count": ("name: t", "name: t\nlog_every: 2.0", "log_every", "valid integer"),
    "log_every beyond steps": ("name: t", "name: t\nlog_every: 1001", "log_every", "larger than the 1000 steps"),
    "too many steps": ("dt_s: 0.001", "dt_s: 1.0e-300", "duration_s", "steps, more than"),
    "nan in an expression list": ("name: t", "name: t\ndisturbances: {d_v_mps2: [.nan, 0, 0]}",
                                  "disturbances.d_v_mps2[0]", "not a finite number"),
    "duplicate key": ("name: t", "name: t\nname: u", "", "key 'name' given twice"),
    "quoted boolean": ("name: t", "name: t\nanalysis: {figures: 'yes'}", "analysis.figures",
                       "valid boolean (got 'yes')"),
    "number for a boolean": ("name: t", "name: t\nanalysis: {figures: 1}", "analysis.figures",
                             "valid boolean (got 1)"),
    "switch of a beta": ("name: t", "name: t\ncontroller: {switches: [{t_s: 1, uav: 1, gain: beta2, value: 1}]}",
                         "controller.switches[0].gain", "'k11'"),
    "switch of UAV 2 of 1": ("name: t", "name: t\ncontroller: {switches: [{t_s: 1, uav: 2, gain: k11, value: 1}]}",
                             "controller.switches[0].uav", "UAV 2 does not exist (there are 1)"),
    "topology for 2 UAVs of 1": ("name: t", "name: t\ntopology: {edges: [[1, 2]], leader: [1]}", "topology",
                                 "UAV 2 does not exist (there are 1)"),
}


@pytest.mark.parametrize("case", sorted(LOAD_ERRORS))
def test_bad_values_refused_at_load(tmp_path, case, capsys):
    old, new, field, reason = LOAD_ERRORS[case]
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new))
    assert main(["validate", str(path)]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"ptetc: error: {path}: {field}" + (": " if field else "")) and reason in line, line


def test_1e_numbers_are_numbers(tmp_path):
    s = scenario.load(write(tmp_path, GOOD.replace("dt_s: 0.001", "dt_s: 1e-3")))
    assert s.dt_s == 0.001
    # a quoted number is a number (as '0.4' from a notebook or --set), typed by the schema
    s = scenario.load(write(tmp_path, GOOD.replace("dt_s: 0.001", "dt_s: '0.002'")))
    assert s.dt_s == 0.002 and isinstance(s.dt_s, float)


FILE_ERRORS = {
    "empty": (b"", "the scenario file is empty"),
    "only a comment": (b"# nothing\n", "the scenario file is empty"),
    "a list": (b"- 1\n- 2\n", "got a list"),
    "a scalar": (b"42\n", "got a number"),
    "a string": (b"hello\n", "got a string"),
    "binary": (bytes(range(256)) * 4, "not a UTF-8 text file"),
    "latin-1": ("name: caf\u00e9\n".encode("latin-1"), "not a UTF-8 text file (byte 0xe9 at offset 9)"),
    "NUL byte": (b"name: a\x00b\n", "YAML syntax error"),
    "deep nesting": (b"a: " + b"[" * 5000 + b"]" * 5000 + b"\n", "nest"),
    "too big": (b"#" * 1_000_001, "larger than 1000000 bytes"),
}


@pytest.mark.parametrize("case", sorted(FILE_ERRORS))
def test_unusable_files_one_line(tmp_path, case, capsys):
    data, reason = FILE_ERRORS[case]
    path = tmp_path / "s.yaml"
    path.write_bytes(data)
    assert main(["validate", str(path)]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"ptetc: error: {path}: ") and reason in line, line


def test_directory_and_overlong_path(tmp_path, capsys):
    assert main(["validate", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == f"ptetc: error: {tmp_path}: is a directory, not a scenario file"
    long = tmp_path / ("x" * 300 + ".yaml")
    assert main(["validate", str(long)]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "File name too long" in line and len(line) < 400


def test_source_is_not_a_field(tmp_path):
    with pytest.raises(ConfigError) as info:
        scenario.load(write(tmp_path, GOOD + "source: elsewhere\n"))
    assert info.value.field == "source" and "unknown key" in info.value.reason
    assert scenario.load(write(tmp_path, GOOD)).source == str(tmp_path / "s.yaml")


def test_several_problems_in_one_error(tmp_path):
    with pytest.raises(ConfigError) as info:
        scenario.load(write(tmp_path, GOOD.replace("dt_s: 0.001", "dt_s: -1") + "speed: 3\n"))
    assert [(e.field, e.reason) for e in info.value.errors] == [
        ("dt_s", "Input should be greater than 0 (got -1)"), ("speed", "unknown key (did you mean 'seed'?)")]
    assert str(info.value).count("\n") == 1


def test_controller_defaults_are_the_documented_values():
    spec = scenario.ControllerSpec()
    paper = scenario.load("scenarios/paper.yaml").controller
    # paper.yaml spells every value out; the defaults are those of UAV 1 and the team's.
    assert spec.model_dump(exclude={"gains", "switches"}) == paper.model_dump(exclude={"gains", "switches"})
    for name, value in spec.gains.model_dump().items():
        given = getattr(paper.gains, name)
        first = given[0] if name in ("k21", "k22", "k31", "k32", "chi_w1") else given
        assert np.array_equal(np.broadcast_to(value, np.shape(first)), first), name
    assert spec.gains.k21 == 5.0 and spec.gains.k31 == [20.0, 25.0, 25.0]


def test_minimal_scenario_validates_and_flies(tmp_path, capsys):
    text = open("scenarios/minimal.yaml").read()
    assert len([line for line in text.splitlines() if line and not line.startswith("#")]) <= 15
    path = write(tmp_path, text.replace("duration_s: 10.0", "duration_s: 1.0"))
    assert main(["validate", str(path)]) == 0
    out = tmp_path / "run"
    assert main(["run", str(path), "--plant", "analytic", "--out", str(out)]) == 0
    assert "violations 0" in capsys.readouterr().out
    assert (out / "summary.json").is_file()


def test_at_most_twenty_lines(tmp_path):
    uavs = "".join(f"  - {{V_mps: 20.0, phi_degg: {i}}}\n" for i in range(30))
    with pytest.raises(ConfigError) as info:
        scenario.load(write(tmp_path, GOOD.replace("uavs:\n  - {x_m: -20.0, y_m: -10.0, altitude_m: 100.0, "
                                                   "V_mps: 20.0, theta_deg: 1.0}\n", "uavs:\n" + uavs)))
    lines = str(info.value).splitlines()
    assert len(lines) == 20 and len(info.value.errors) == 20
    assert lines[0].endswith("uavs[0].phi_degg: unknown key (did you mean 'phi_deg'?)")
    assert lines[-1] == f"{tmp_path / 's.yaml'}: 11 more problems not shown"


@pytest.mark.parametrize("name", ["../escape", "a/b", "", "..", "/abs", "x\x00y", "." * 300, "~user", "a b", "n" * 101])
def test_name_is_a_file_name(tmp_path, name):
    with pytest.raises(ConfigError) as info:
        scenario.load(write(tmp_path, GOOD.replace("name: t", "name: " + json.dumps(name))))
    assert info.value.field == "name" and "it names the run directories" in info.value.reason
