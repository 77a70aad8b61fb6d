"""Where aircraft come from: a name, looked up in the named folders, the source tree, the package data."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap

import pytest

from ptetc_fdm.aircraft import params as P
from ptetc_fdm.cli import main
from ptetc_fdm.data import PROJECT_ROOT, data_path, shipped_dirs
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema

SCENARIO = textwrap.dedent("""\
    name: t
    aircraft: {aircraft}
    dt_s: 0.001
    duration_s: 0.01
    uavs:
      - {{x_m: 0.0, y_m: 0.0, altitude_m: 100.0, V_mps: 20.0}}
    """)


@pytest.fixture(autouse=True)
def no_user_path(monkeypatch):
    monkeypatch.delenv(P.AIRCRAFT_PATH_ENV, raising=False)


def hangar(tmp_path, folder, name="ptetc_uav", mass=None):
    """A folder of aircraft holding a copy of the project's table as ``name`` (mass changed if given)."""
    text = P.coefficient_file().read_text()
    if mass is not None:
        assert "m: {value: 20.64," in text
        text = text.replace("m: {value: 20.64,", f"m: {{value: {mass},")
    dst = tmp_path / folder / name / "coefficients.yaml"
    dst.parent.mkdir(parents=True)
    dst.write_text(text)
    return tmp_path / folder


def scenario_file(tmp_path, aircraft):
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(aircraft=aircraft))
    return path


def test_the_project_aircraft_is_found_in_the_source_tree():
    assert P.find_aircraft("ptetc_uav") == PROJECT_ROOT / "aircraft" / "ptetc_uav"
    assert P.aircraft_dirs()[0] == PROJECT_ROOT / "aircraft"
    assert shipped_dirs("scenarios")[0] == PROJECT_ROOT / "scenarios"
    assert data_path("scenarios/paper.yaml") == PROJECT_ROOT / "scenarios" / "paper.yaml"


@pytest.mark.parametrize("name", ["../../../tmp/x", "/tmp/x", "ptetc_uav/../ptetc_uav", "a\\b", "..", ".",
                                  ".hidden", "", "two words", "~x", "x\0"])
def test_a_path_is_not_an_aircraft_name(tmp_path, name, capsys):
    with pytest.raises(ConfigError) as info:
        P.find_aircraft(name)
    assert info.value.field == "aircraft" and "not a path" in info.value.reason
    # In a scenario: one line naming the file and the field, exit 2, whatever the folder holds.
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(aircraft=repr(name).replace("\\\\", "\\")))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"ptetc: error: {path}: aircraft: must be an aircraft name")


def test_an_unknown_name_names_every_folder_searched(tmp_path, monkeypatch, capsys):
    mine, theirs = hangar(tmp_path, "mine"), hangar(tmp_path, "theirs")
    monkeypatch.setenv(P.AIRCRAFT_PATH_ENV, str(theirs))
    path = scenario_file(tmp_path, "no_such_uav")
    assert main(["validate", str(path), "--aircraft-dir", str(mine)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{path}: aircraft: not found: no no_such_uav/coefficients.yaml in " in err
    searched = [mine, theirs, *shipped_dirs("aircraft")]
    assert err.index(str(mine)) < err.index(str(theirs)) < err.index(str(searched[2]))
    assert "--aircraft-dir" in err and P.AIRCRAFT_PATH_ENV in err


def test_named_folders_come_first_then_the_environment_then_the_project(tmp_path, monkeypatch):
    cli_dir, env_dir = hangar(tmp_path, "cli", mass=30.0), hangar(tmp_path, "env", mass=40.0)
    assert P.load_params(P.coefficient_file()).m == 20.64
    monkeypatch.setenv(P.AIRCRAFT_PATH_ENV, os.pathsep.join(["", str(env_dir), ""]))   # empty entries: ignored
    assert P.load_params(P.coefficient_file()).m == 40.0
    with P.searching([cli_dir]):
        assert P.find_aircraft("ptetc_uav") == cli_dir / "ptetc_uav"
        assert P.load_params(P.coefficient_file()).m == 30.0
    assert os.environ[P.AIRCRAFT_PATH_ENV] == os.pathsep.join(["", str(env_dir), ""])   # restored


def test_searching_restores_the_environment_after_an_error(tmp_path):
    with pytest.raises(RuntimeError):
        with P.searching([hangar(tmp_path, "a")]):
            raise RuntimeError
    assert P.AIRCRAFT_PATH_ENV not in os.environ


def test_processes_started_while_searching_search_the_same_folders(tmp_path):
    """compare's workers are spawned processes: they see --aircraft-dir through the environment."""
    mine = hangar(tmp_path, "mine", name="other_uav")
    code = "from ptetc_fdm.aircraft.params import find_aircraft; print(find_aircraft('other_uav'))"
    with P.searching([mine]):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == str(mine / "other_uav")


@pytest.mark.parametrize("where", ["cli", "env"])
def test_a_named_folder_that_is_not_a_directory_is_refused(tmp_path, monkeypatch, capsys, where):
    path = scenario_file(tmp_path, "ptetc_uav")
    missing = tmp_path / "nowhere"
    if where == "cli":
        assert main(["validate", str(path), "--aircraft-dir", str(missing)]) == 2
    else:
        monkeypatch.setenv(P.AIRCRAFT_PATH_ENV, str(missing))
        assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(missing) in err and "not a directory" in err
    assert ("--aircraft-dir" if where == "cli" else P.AIRCRAFT_PATH_ENV) in err


def test_an_aircraft_of_a_named_folder_flies_on_both_plants(tmp_path):
    """A table without a JSBSim model: the run is built from it, JSBSim flies a model generated from it."""
    from ptetc_fdm.plants.jsbsim import JSBSimPlant
    from ptetc_fdm.sim import runner

    mine = hangar(tmp_path, "mine", name="heavy_uav", mass=30.0)
    paper = (PROJECT_ROOT / "scenarios" / "paper.yaml").read_text()
    assert "\naircraft: ptetc_uav\n" in paper
    path = tmp_path / "heavy.yaml"
    path.write_text(paper.replace("\naircraft: ptetc_uav\n", "\naircraft: heavy_uav\n"))
    assert main(["validate", str(path)]) == 2
    assert main(["validate", str(path), "--aircraft-dir", str(mine)]) == 0
    with P.searching([mine]):
        setup = runner.build(schema.load(path))
        plant = JSBSimPlant(setup.params, 1, setup.scenario.dt_s, aircraft="heavy_uav")
    assert setup.params.m == 30.0
    assert plant.model_source == "generated from params"


def test_the_committed_model_is_flown_from_where_the_aircraft_is_found(tmp_path):
    from ptetc_fdm.plants.jsbsim import JSBSimPlant

    mine = hangar(tmp_path, "mine")
    shutil.copyfile(P.find_aircraft("ptetc_uav") / "ptetc_uav.xml", mine / "ptetc_uav" / "ptetc_uav.xml")
    with P.searching([mine]):
        plant = JSBSimPlant(P.load_params(P.coefficient_file()), 1, 0.001)
    assert plant.model_source == str(mine / "ptetc_uav" / "ptetc_uav.xml")


def test_data_path_stays_inside_the_shipped_folders():
    for bad in ("scenarios/../pyproject.toml", "scenarios//etc/passwd", "runs/x"):
        with pytest.raises((ValueError, FileNotFoundError)):
            data_path(bad)
    with pytest.raises(FileNotFoundError):
        data_path("scenarios/no_such.yaml")
