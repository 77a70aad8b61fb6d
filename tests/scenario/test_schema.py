"""Scenario loading: a good file loads; every bad input gives one line naming file, field, reason."""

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
