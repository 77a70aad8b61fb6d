"""The summary's command_limits: the peak commands against plausible limits."""

import pytest

from ptetc_fdm.aircraft.limits import plausible_limits
from ptetc_fdm.aircraft.params import coefficient_file, load_actuators
from ptetc_fdm.analysis.summary import command_limits, limits_line

LIMITS = {"source": "the actuators of X", "thrust": [0.0, 1900.0], "aileron": [-25.0, 25.0],
          "elevator": [-20.0, 20.0], "rudder": [-25.0, 25.0]}


def uav(thrust, aileron, elevator, rudder):
    return {"command_ranges": {"thrust_N": thrust, "aileron_deg": aileron, "elevator_deg": elevator,
                               "rudder_deg": rudder}}


def test_commands_within_the_limits_exceed_nothing():
    cl = command_limits([uav([10.0, 1800.0], [-5.0, 5.0], [-20.0, 19.0], [0.0, 1.0])], LIMITS)
    assert cl["exceeded"] == [] and limits_line({"command_limits": cl}) is None
    assert cl["limits"]["elevator_deg"] == [-20.0, 20.0]


def test_the_team_range_and_every_channel_beyond_its_limits():
    cl = command_limits([uav([10.0, 1800.0], [-5.0, 5.0], [-3.0, 21.0], [0.0, 1.0]),
                         uav([-1.0, 5885.0], [-5.0, 5.0], [-3.0, 3.0], [None, None])], LIMITS)
    assert cl["commanded"]["thrust_N"] == [-1.0, 5885.0]
    assert cl["commanded"]["rudder_deg"] == [0.0, 1.0]
    assert cl["exceeded"] == ["thrust", "elevator"]
    assert limits_line({"command_limits": cl}) == (
        "commands beyond the plausible limits, the actuators of X: thrust -1 .. 5,885 N (limits 0 .. 1900); "
        "elevator -3 .. 21 deg (limits -20 .. 20)")


def test_no_limits_in_meta_no_check():
    assert command_limits([uav([0.0, 1e5], [0, 0], [0, 0], [0, 0])], None) is None


def test_an_actuated_aircraft_is_held_to_its_own_actuators():
    act = load_actuators(coefficient_file("ptetc_uav_actuated"))
    own = plausible_limits("ptetc_uav_actuated", act._replace(hi=(1000.0,) + act.hi[1:]))
    assert own["source"] == "the actuators of ptetc_uav_actuated"
    assert own["thrust"] == [0.0, 1000.0]
    twin = plausible_limits("ptetc_uav", None)
    assert twin["source"] == "the actuators of ptetc_uav_actuated, as ptetc_uav has none"
    assert twin["thrust"] == [0.0, 1900.0] and twin["rudder"] == pytest.approx([-25.0, 25.0])


def test_an_ideal_aircraft_takes_its_own_actuated_twins_limits():
    """aerosonde -> aerosonde_actuated (the propeller's 0 .. 84.57 N), not Table 1's twin."""
    twin = plausible_limits("aerosonde", None)
    assert twin["source"] == "the actuators of aerosonde_actuated, as aerosonde has none"
    assert twin["thrust"] == pytest.approx([0.0, 84.57]) and twin["elevator"] == pytest.approx([-25.0, 25.0])


def test_an_ideal_aircraft_without_a_twin_has_no_limits_and_the_report_says_so(tmp_path, capsys):
    """A copy of ptetc_uav under another name has no <name>_actuated: no limits (not Table 1's
    twin's), no limits line, and the text report says that none are known."""
    import json
    import shutil

    from ptetc_fdm.aircraft.limits import NO_LIMITS
    from ptetc_fdm.aircraft.params import searching
    from ptetc_fdm.cli import main
    from ptetc_fdm.data import data_path

    lonely = tmp_path / "craft" / "lonely"
    lonely.mkdir(parents=True)
    shutil.copy(coefficient_file("ptetc_uav"), lonely / "coefficients.yaml")
    with searching([tmp_path / "craft"]):
        assert plausible_limits("lonely", None) is None
    code = main(["run", str(data_path("scenarios/paper.yaml")), "--plant", "analytic", "--aircraft-dir",
                 str(tmp_path / "craft"), "--set", "aircraft=lonely", "--set", "duration_s=0.02",
                 "--out", str(tmp_path / "run")])
    out = capsys.readouterr().out
    assert code == 0
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["command_limits"] is None
    (line,) = [ln for ln in out.splitlines() if ln.startswith("commanded (T_cmd_N")]
    assert line.endswith(f"; {NO_LIMITS}") and "): thrust " in line and "; rudder " in line
    assert "plausible limits, " not in out


def test_report_html_marks_the_side_beyond_its_limit():
    from ptetc_fdm.analysis.run_html import limits
    cl = command_limits([uav([10.0, 5885.0], [-5.0, 5.0], [-3.0, 3.0], [0.0, 1.0])], LIMITS)
    page = limits({"command_limits": cl})
    assert page.count('class="n bad"') == 1 and ">5,885</td>" in page
    assert "the actuators of X" in page
