"""finish.py: summary.json, figures/ and report.html written by the child forked before the
loop are those the run's own process writes; a failing child leaves the work to the run."""

import json
import os
import subprocess
import sys

import pytest

from ptetc_fdm.analysis import summary as summary_module
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.sim import finish, runner

RESULTS = ["summary.json", "report.html"] + [f"figures/{f}" for f in
                                              ("states_bands.png", "tracking_errors.png", "inter_event_times.png",
                                               "event_counts.png", "trajectory_3d.png", "ground_track.png")]


def _run(tmp_path, name, plant="analytic"):
    setup = runner.build(scenario.load("scenarios/paper.yaml").with_changes(duration_s=0.3), plant=plant)
    return runner.run(setup, tmp_path / name), tmp_path / name


def test_the_child_writes_what_the_run_writes_itself(tmp_path, monkeypatch):
    here_calls = []                             # (a call in the child goes to its own copy)
    real = finish.finish

    def counted(*args):
        here_calls.append(os.getpid())
        return real(*args)
    monkeypatch.setattr(finish, "finish", counted)
    monkeypatch.setattr(finish, "can_fork", lambda: True)
    forked, a = _run(tmp_path, "forked")
    assert here_calls == []
    monkeypatch.setattr(finish, "can_fork", lambda: False)
    here, b = _run(tmp_path, "here")
    assert here_calls == [os.getpid()]
    assert forked == here == json.loads((a / "summary.json").read_text())
    for name in RESULTS:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_without_figures_a_run_writes_the_rest_unchanged(tmp_path):
    """analysis.figures false: no figures/, and report.html without them; the logs and the
    summary are those of the run with figures."""
    paper = scenario.load("scenarios/paper.yaml")
    on = runner.run(runner.build(paper.with_changes(duration_s=0.3), plant="analytic"), tmp_path / "on")
    off = runner.run(runner.build(paper.with_changes({"duration_s": 0.3, "analysis.figures": False}),
                                  plant="analytic"), tmp_path / "off")
    assert off == on
    assert (tmp_path / "on" / "figures").is_dir() and not (tmp_path / "off" / "figures").exists()
    for name in ("log.csv", "events.csv", "summary.json"):
        assert (tmp_path / "on" / name).read_bytes() == (tmp_path / "off" / name).read_bytes(), name
    assert "data:image/png" in (tmp_path / "on" / "report.html").read_text()
    assert "data:image/png" not in (tmp_path / "off" / "report.html").read_text()


def test_a_failing_child_leaves_the_work_to_the_run(tmp_path, monkeypatch):
    """The child's summary fails (a patch the fork copies, gone here after it): the run
    writes everything itself; the error, here too, is the run's."""
    monkeypatch.setattr(finish, "can_fork", lambda: True)
    real = summary_module.write_summary
    calls = []

    def once(run, data=None):
        calls.append(os.getpid())
        if os.getpid() != parent:
            (tmp_path / "the child tried").touch()
            raise OSError(28, "No space left on device", str(run / "summary.json"))
        return real(run, data)
    parent = os.getpid()
    monkeypatch.setattr(summary_module, "write_summary", once)
    got, out = _run(tmp_path, "run")
    assert (tmp_path / "the child tried").exists()
    assert calls == [parent]                    # (the child's call is in its own copy of the list)
    assert got == json.loads((out / "summary.json").read_text())
    for name in RESULTS:
        assert (out / name).is_file(), name


def test_a_run_on_the_command_line_imports_neither_pandas_nor_matplotlib(tmp_path):
    """`ptetc run` leaves both to the child (they take ~1 s of its start-up otherwise)."""
    code = ("import sys; from ptetc_fdm.cli import main; rc = main(sys.argv[1:]); "
            "print(rc, 'pandas' in sys.modules, 'matplotlib' in sys.modules)")
    src = tmp_path / "s.yaml"
    src.write_text(open("scenarios/paper.yaml").read().replace("duration_s: 40.0", "duration_s: 0.2"))
    assert "duration_s: 0.2" in src.read_text()
    r = subprocess.run([sys.executable, "-c", code, "run", str(src), "--out", str(tmp_path / "run"), "--quiet"],
                       capture_output=True, text=True, check=True)
    assert r.stdout.split() == ["0", "False", "False"]
    assert (tmp_path / "run" / "figures" / "ground_track.png").is_file()


@pytest.mark.parametrize("plant", ["jsbsim"])
def test_the_child_finishes_a_jsbsim_run(tmp_path, monkeypatch, plant):
    monkeypatch.setattr(finish, "can_fork", lambda: True)
    got, out = _run(tmp_path, "run", plant)
    assert got == summary_module.summarize(out)


def test_a_finisher_started_ahead_is_taken_once_by_a_run_of_its_size(monkeypatch):
    monkeypatch.setattr(finish, "can_fork", lambda: False)      # (no child needed to hand it over)
    with finish.ahead(12) as early:
        assert finish.started(11) is not early
        assert finish.started(12) is early
        later = finish.started(12)
        assert later is not early and later.columns.shape == (12, len(summary_module.KEPT_COLUMNS))
