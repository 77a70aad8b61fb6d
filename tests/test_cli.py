"""The command line: one-line argparse errors, --version, and `validate` making every check
`run` makes (run refusing at the same points, before any run directory exists)."""

from pathlib import Path

import pytest
import yaml

from ptetc_fdm import __version__
from ptetc_fdm.cli import main

PAPER = yaml.safe_load(open("scenarios/paper.yaml"))
PAPER_PATH = Path("scenarios/paper.yaml").resolve()


def variant(tmp_path, changes: dict, base=PAPER, name="s.yaml"):
    """The scenario with dotted-path changes ('uavs.0.bands.roll_deg': {...}); None deletes."""
    data = yaml.safe_load(yaml.safe_dump(base))
    for dotted, value in changes.items():
        node, keys = data, dotted.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        last = int(keys[-1]) if keys[-1].isdigit() else keys[-1]
        if value is None:
            del node[last]
        else:
            node[last] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def errors(capsys) -> list[str]:
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert all(line.startswith("ptetc: error: ") for line in lines), err
    assert "Traceback" not in err
    return lines


@pytest.mark.parametrize("argv,expected", [
    (["run", "x.yaml", "--plnt", "jsbsim"], "ptetc: error: run: unknown option --plnt (see ptetc run --help)"),
    (["run"], "run: the following arguments are required: scenario (see ptetc run --help)"),
    (["run", "x.yaml", "--plant", "xplane"], "run: argument --plant: invalid choice: 'xplane'"),
    (["compare", "x.yaml", "--jobs", "two"], "compare: argument --jobs: invalid int value: 'two'"),
    (["validate", "a.yaml", "b.yaml"], "validate: unexpected argument b.yaml (see ptetc validate --help)"),
    (["fly", "x.yaml"], "argument command: invalid choice: 'fly'"),
    ([], "the following arguments are required: command (see ptetc --help)"),
])
def test_argparse_errors_are_one_line_with_a_help_hint(argv, expected, capsys):
    assert main(argv) == 2
    (line,) = errors(capsys)
    assert expected in line and line.endswith("--help)")


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out.strip() == f"ptetc {__version__}"


def test_validate_ok_names_what_the_file_is_for(capsys):
    assert main(["validate", "scenarios/paper.yaml"]) == 0
    assert "OK for run (3 UAVs, 40000 steps" in capsys.readouterr().out
    assert main(["validate", "scenarios/crosscheck.yaml"]) == 0
    assert "OK for crosscheck" in capsys.readouterr().out


def test_validate_warns_on_an_unstable_step(capsys):
    assert main(["validate", "scenarios/paper.yaml", "--set", "dt_s=0.004"]) == 0      # a warning, exit 0
    out, err = capsys.readouterr()
    assert "OK for run" in out
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ptetc: warning: scenarios/paper.yaml: dt_s: at 59.97 m/s")
    assert "analytic (rk4 at dt/1): unstable" in lines[0]
    assert main(["validate", "scenarios/paper.yaml"]) == 0
    assert capsys.readouterr().err == ""


def test_aircraft_card_command(tmp_path, capsys):
    out = tmp_path / "card"
    assert main(["aircraft", "--speed", "40", "--rate-convention", "nondimensional", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| 40 | short period | -2.987 ± 8.048j |" in text
    assert sorted(p.name for p in out.iterdir()) == ["card.json", "card.md", "poles.png"]
    assert main(["aircraft", "--speed", "-3", "--out", str(out)]) == 2
    assert capsys.readouterr().err.strip().startswith("ptetc: error: --speed: must be a flight speed from 1 to "
                                                      "300 m/s")
    assert main(["aircraft", "--speed", "40", "--rate-convention", "per_rad_s", "--out", str(tmp_path / "q"),
                 "--quiet"]) == 0
    assert capsys.readouterr() == ("", "")


@pytest.mark.parametrize("command", ["run", "compare", "ladder", "breaking", "sweep", "crosscheck", "aircraft",
                                     "export"])
def test_every_study_command_takes_quiet(command):
    """--quiet: main runs the command inside cli._quiet (nothing but errors)."""
    from ptetc_fdm.cli import build_parser

    argv = {"breaking": ["breaking", "s.yaml", "--param", "p", "--range", "0", "1", "--claim", "bands"],
            "aircraft": ["aircraft"], "export": ["export", "run", "--format", "csv"]}.get(command, [command, "s.yaml"])
    args = build_parser().parse_args(argv + ["--quiet"])
    assert args.quiet is True


def test_quiet_silences_this_process_and_its_children(capfd):
    """The fd-level redirect: a child writing to its stdout (a worker, a forked writer) prints
    nothing; stderr stays; stdout is back afterwards."""
    import subprocess
    import sys

    from ptetc_fdm.cli import _quiet

    with _quiet():
        print("from python")
        subprocess.run([sys.executable, "-c", "print('from a child')"], check=True)
        print("an error", file=sys.stderr)
    print("after")
    out, err = capfd.readouterr()
    assert out == "after\n" and err == "an error\n"


def test_export_quiet_prints_nothing(tmp_path, capfd):
    from ptetc_fdm import api
    from ptetc_fdm.scenario import schema

    scen = schema.load("scenarios/paper.yaml").with_changes({"duration_s": 0.01, "plant": "analytic",
                                                             "analysis.figures": False})
    api.run(api.build(scen), tmp_path / "run", progress=False)
    capfd.readouterr()
    assert main(["export", str(tmp_path / "run"), "--format", "csv", "--out", str(tmp_path / "t.csv"),
                 "--quiet"]) == 0
    assert capfd.readouterr() == ("", "") and (tmp_path / "t.csv").stat().st_size > 0


# Each passes load() and fails in build(): validate must find it, and run refuse it the same way.
BUILD_ERRORS = {
    "4 UAVs, no topology": ({"topology": None, "uavs": PAPER["uavs"] + PAPER["uavs"][:1]}, "topology",
                            "required for 4 UAVs"),
    "gain per UAV for 2 of 3": ({"controller.gains.k21": [[5.0], [10.0]]}, "controller.gains", "k21"),
    "empty band": ({"uavs.0.bands.roll_deg": {"abs": "1 - t"}}, "uavs[0].bands.roll_deg", "empty at t = 1"),
    "reference leaves band": ({"uavs.1.bands.speed_mps": {"lower": 0.0, "upper": 30.0}},
                              "uavs[1].bands.speed_mps", "reference 30"),
    "network band empty": ({"controller.gains.beta4": 1.0}, "controller", "reduce beta2/beta4"),
    "loop gain": ({"controller.gains.beta2": 2.0, "controller.band_mapping": "agent"}, "controller",
                  "neighbour loop gain"),
    "rbf widths": ({"controller.rbf_speed.widths": [20.0, 0.2]}, "controller.rbf_speed", "widths"),
    "switch value shape": ({"controller.switches": [{"t_s": 1.0, "uav": 2, "gain": "k11", "value": [1.0, 2.0]}]},
                           "controller.switches", "gain k11"),
    "disturbance rows": ({"disturbances.d_v_mps2": [[0, 0, 0]] * 4}, "disturbances", "4"),
    "disturbance overflows": ({"disturbances.d_v_mps2": ["exp(1000*t)", 0, 0]}, "disturbances",
                              "not finite"),
    "no controller, no open_loop": ({"controller": None}, "controller", "neither"),
    "start outside band": ({"uavs.0.phi_deg": 10.0}, "uavs[0].phi_deg", "10 is outside its band (-5, 5) at t = 0"),
}


@pytest.mark.parametrize("case", sorted(BUILD_ERRORS))
def test_validate_finds_what_run_would_refuse(tmp_path, case, capsys):
    changes, field, reason = BUILD_ERRORS[case]
    path = variant(tmp_path, dict(changes, duration_s=2.0, plant="analytic"))
    assert main(["validate", str(path)]) == 2
    found = errors(capsys)
    assert any(f"{path}: {field}" in line and reason in line for line in found), found
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 2
    if case == "no controller, no open_loop":       # run's own words: it needs a controller
        assert "controller" in errors(capsys)[0]
    else:
        assert errors(capsys) == found
    assert not out.exists()


def test_every_problem_is_reported_each_on_its_line(tmp_path, capsys):
    path = variant(tmp_path, {"uavs.0.bands.roll_deg": {"abs": "1 - t"}, "controller.gains.k21": [[5.0]],
                              "uavs.1.bands.speed_mps": {"lower": 0.0, "upper": 30.0},
                              "disturbances.d_v_mps2": [[0, 0, 0]] * 4})
    assert main(["validate", str(path)]) == 2
    fields = [line.split(": ")[3] for line in errors(capsys)]
    assert fields == ["uavs[0].bands.roll_deg", "uavs[1].bands.speed_mps", "disturbances.d_v_mps2",
                      "controller.gains"]


def test_load_errors_all_reported_with_the_unknown_key_and_a_suggestion(tmp_path, capsys):
    path = variant(tmp_path, {"seeed": 3, "dt_s": True, "duration_s": float("nan"),
                              "uavs.0.phi_degg": 1.0, "controller.gains.k11": "abc"})
    assert main(["validate", str(path)]) == 2
    found = errors(capsys)
    assert len(found) == 5
    for expected in ("seeed: unknown key (did you mean 'seed'?)", "uavs[0].phi_degg: unknown key (did you "
                     "mean 'phi_deg'?)", "dt_s: expected a number, got the boolean true",
                     "duration_s: not a finite number", "controller.gains.k11:"):
        assert any(f"{path}: {expected}" in line for line in found), (expected, found)


LEADER_FOLLOWER = {
    "name": "lf", "dt_s": 0.001, "duration_s": 1.0,
    "uavs": [{"x_m": 10.0 * i, "V_mps": v} for i, v in enumerate((20.0, 19.0, 21.0, 20.5, 19.5))],
    "reference": {"speed_mps": {"initial": 20.0, "segments": [[0.0, 40.0, 1.0]]}},
    "topology": {"edges": [[1, 2], [2, 3], [3, 4], [4, 5], [5, 1]], "leader": [1]},
    "controller": {},
}


@pytest.mark.parametrize("edges", [[[1, 2], [2, 3], [3, 4], [4, 5], [5, 1]], [[1, 2], [2, 3], [3, 4], [4, 5]]],
                         ids=["ring", "line"])
def test_leader_follower_refused_with_a_true_reason_and_fixes_that_fly(tmp_path, edges, capsys):
    path = variant(tmp_path, {"topology.edges": edges}, base=LEADER_FOLLOWER)
    assert main(["validate", str(path)]) == 2
    (line,) = errors(capsys)
    assert "UAV 2 has no leader link" in line and "whatever beta2/beta4" in line
    assert "add it to topology.leader" in line and "band_mapping: agent" in line
    # First fix: every UAV sees the leader.
    fixed = variant(tmp_path, {"topology.edges": edges, "topology.leader": [1, 2, 3, 4, 5],
                               "analysis": {"figures": False}},
                    base=LEADER_FOLLOWER, name="all.yaml")
    assert main(["run", str(fixed), "--out", str(tmp_path / "all"), "--quiet"]) == 0
    # Second fix: the agent mapping; then the loop gain says what to do, and that flies too.
    agent = variant(tmp_path, {"topology.edges": edges, "controller.band_mapping": "agent"},
                    base=LEADER_FOLLOWER, name="agent.yaml")
    capsys.readouterr()
    assert main(["validate", str(agent)]) == 2
    (line,) = errors(capsys)
    assert "UAV 2, 3, 4, 5 without a leader link" in line and "neighbour: none" in line
    flies = variant(tmp_path, {"topology.edges": edges, "controller.band_mapping": "agent",
                               "controller.neighbour": "none", "analysis": {"figures": False}},
                    base=LEADER_FOLLOWER, name="none.yaml")
    assert main(["run", str(flies), "--out", str(tmp_path / "none"), "--quiet"]) == 0


def test_validate_checks_for_the_trigger_run_would_use(tmp_path, capsys):
    # beta2 = 2, agent mapping, the line: loop gain 0.73 with a1 = 0 (fixed), 1.6 x 0.73 = 1.17 (relative).
    path = variant(tmp_path, {"controller.gains.beta2": 2.0, "controller.band_mapping": "agent",
                              "triggers.kind": "fixed", "duration_s": 1.0})
    assert main(["validate", str(path)]) == 0
    capsys.readouterr()
    assert main(["validate", str(path), "--trigger", "relative"]) == 2
    assert "neighbour loop gain" in errors(capsys)[0]
    assert main(["run", str(path), "--trigger", "relative", "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert not (tmp_path / "r").exists()


def test_crosscheck_without_open_loop_is_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "cc"
    assert main(["crosscheck", "scenarios/paper.yaml", "--out", str(out), "--no-plots"]) == 2
    (line,) = errors(capsys)
    assert line == "ptetc: error: scenarios/paper.yaml: open_loop: ptetc crosscheck needs the open-loop inputs " \
                   "both plants fly"
    assert not out.exists()


def test_validate_takes_the_set_changes_of_run(tmp_path, capsys):
    assert main(["validate", "scenarios/paper.yaml", "--set", "dt_s=1e-3", "--set", "duration_s=2"]) == 0
    assert "2000 steps of 0.001 s" in capsys.readouterr().out
    assert main(["validate", "scenarios/paper.yaml", "--set", "dt_s=true", "--set", "uavs.0.phi_degg=1"]) == 2
    lines = errors(capsys)
    assert lines == ["ptetc: error: scenarios/paper.yaml (with --set): dt_s: expected a number, got the boolean "
                     "true (booleans are not numbers)",
                     "ptetc: error: scenarios/paper.yaml (with --set): uavs[0].phi_degg: unknown key (did you "
                     "mean 'phi_deg'?)"]


def test_validate_refuses_a_run_too_large_as_run_does(tmp_path, capsys):
    path = variant(tmp_path, {"duration_s": 3600.0})
    assert main(["validate", str(path)]) == 2
    (line,) = errors(capsys)
    assert "log_every" in line and "duration_s" in line
    assert main(["run", str(path), "--out", str(tmp_path / "r"), "--quiet"]) == 2
    assert errors(capsys) == [line] and not (tmp_path / "r").exists()


@pytest.mark.parametrize("jobs", ["0", "-3"])
def test_compare_refuses_fewer_than_one_job(tmp_path, jobs, capsys):
    assert main(["compare", "scenarios/paper.yaml", "--jobs", jobs, "--out", str(tmp_path / "c")]) == 2
    assert errors(capsys) == [f"ptetc: error: --jobs: must be a whole number >= 1, got {jobs}"]
    assert not (tmp_path / "c").exists()


def test_an_unforeseen_error_is_one_line_not_a_traceback(monkeypatch, capsys):
    """A bug (here: validate raising a RuntimeError) gives one line naming it, exit 1;
    PTETC_TRACEBACK=1 lets the traceback through for a developer."""
    import ptetc_fdm.cli as cli

    def broken(args):
        raise RuntimeError("plant exploded\nin two lines")
    monkeypatch.setattr(cli, "_validate", broken)
    monkeypatch.delenv("PTETC_TRACEBACK", raising=False)
    assert main(["validate", "scenarios/paper.yaml"]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("ptetc: internal error: RuntimeError: plant exploded in two lines (at test_cli.py:")
    monkeypatch.setenv("PTETC_TRACEBACK", "1")
    with pytest.raises(RuntimeError):
        main(["validate", "scenarios/paper.yaml"])


_WRITERS = {
    "compare": ["compare", "scenarios/paper.yaml", "--quiet"],
    "ladder": ["ladder", "scenarios/paper.yaml", "--quiet"],
    "breaking": ["breaking", "scenarios/paper.yaml", "--param", "triggers.thrust_N.a_rel", "--range", "0.1", "0.9",
                 "--claim", "bands", "--quiet"],
    "crosscheck": ["crosscheck", "scenarios/crosscheck.yaml", "--no-plots"],
    "aircraft": ["aircraft"],
    "sweep": ["sweep", "scenarios/sweeps/thresholds.yaml", "--quiet"],
    "run": ["run", "scenarios/paper.yaml", "--quiet"],
}


@pytest.mark.parametrize("kind", ["symlink", "file", "under a file"])
@pytest.mark.parametrize("command", sorted(_WRITERS))
def test_every_command_that_writes_refuses_an_unusable_out_as_run_does(tmp_path, capsys, command, kind):
    """sim.rundir.check_out for all: one line, exit 2, before anything is flown or written."""
    from ptetc_fdm.studies.breaking import CLAIMS

    argv = list(_WRITERS[command])
    if command == "breaking":
        argv[argv.index("--claim") + 1] = next(iter(CLAIMS))
    real = tmp_path / "real"
    real.mkdir()
    f = tmp_path / "f"
    f.write_text("x")
    out = {"symlink": tmp_path / "link", "file": f, "under a file": f / "out"}[kind]
    if kind == "symlink":
        out.symlink_to(real)
    assert main(argv + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    reason = {"symlink": "is a symlink (give the directory it points to)", "file": "exists and is not a directory",
              "under a file": f"{f} is not a directory"}[kind]
    assert err == [f"ptetc: error: {out}: {reason}"]
    assert f.read_text() == "x" and list(real.iterdir()) == []


_FLYING = {
    "run": ["run", "scenarios/minimal.yaml", "--quiet"],
    "validate": ["validate", "scenarios/minimal.yaml"],
    "compare": ["compare", "scenarios/minimal.yaml", "--quiet"],
    "ladder": ["ladder", "scenarios/minimal.yaml", "--quiet"],
    "breaking": ["breaking", "scenarios/minimal.yaml", "--param", "triggers.thrust_N.a_rel", "--range", "0.1",
                 "0.9", "--claim", "bands", "--quiet"],
    "crosscheck": ["crosscheck", "scenarios/crosscheck.yaml", "--no-plots"],
}


@pytest.mark.parametrize("command", sorted(_FLYING))
def test_aircraft_option_refuses_an_unknown_name_in_one_line(tmp_path, capsys, command):
    """--aircraft NAME is --set aircraft=NAME: an unknown aircraft or a path is one line naming
    the file, the option and the field, exit 2, nothing written."""
    out = tmp_path / "out"
    extra = [] if command == "validate" else ["--out", str(out)]
    for name, reason in (("nosuch", "not found: no nosuch/coefficients.yaml"), ("../x", "not a path")):
        assert main(_FLYING[command] + extra + ["--aircraft", name]) == 2
        (line,) = errors(capsys)
        assert f"(with --aircraft): aircraft: " in line and reason in line, line
    assert not out.exists()


def test_sweep_aircraft_option_refuses_an_unknown_name_and_an_aircraft_axis(tmp_path, capsys):
    """sweep --aircraft is added to the file's set:; an unknown name is refused before any member
    flies, and a set: path that is also an axis (the axis would replace it) is refused."""
    out = tmp_path / "out"
    assert main(["sweep", "scenarios/sweeps/thresholds.yaml", "--out", str(out), "--aircraft", "nosuch"]) == 2
    (line,) = errors(capsys)
    assert "set: aircraft: not found: no nosuch/coefficients.yaml" in line
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"name: s\nbase: {PAPER_PATH}\nset: {{aircraft: ptetc_uav}}\n"
                     "axes:\n  - {path: aircraft, values: [ptetc_uav, ptetc_uav_actuated]}\n")
    assert main(["sweep", str(sweep), "--out", str(out)]) == 2
    (line,) = errors(capsys)
    assert line.endswith("set: aircraft is also an axis (give it in one place)"), line
    assert not out.exists()


def test_aircraft_option_is_set_aircraft(tmp_path, capsys):
    """The same scenario as --set aircraft=NAME (validate passes, run flies it: the same bytes),
    and a --set after it still applies; compare --resume cannot tell runs on another aircraft."""
    import argparse

    from ptetc_fdm.cli import _scenario

    ns = dict(scenario="scenarios/minimal.yaml", law=None)
    a = _scenario(argparse.Namespace(**ns, aircraft="ptetc_uav_actuated", set=["duration_s=0.2"]))
    b = _scenario(argparse.Namespace(**ns, aircraft=None, set=["aircraft=ptetc_uav_actuated", "duration_s=0.2"]))
    assert a == b and a.aircraft == "ptetc_uav_actuated" and a.duration_s == 0.2
    assert main(["validate", "scenarios/minimal.yaml", "--aircraft", "ptetc_uav_actuated"]) == 0
    assert "OK for run" in capsys.readouterr().out
    logs = []
    for option in (["--aircraft", "ptetc_uav_actuated"], ["--set", "aircraft=ptetc_uav_actuated"]):
        out = tmp_path / option[0].strip("-")
        assert main(["run", "scenarios/minimal.yaml", "--set", "duration_s=0.05", "--set", "analysis.figures=false",
                     "--out", str(out)] + option) == 0
        logs.append((out / "log.csv").read_bytes())
    assert logs[0] == logs[1]
    assert b"Tx_applied_N" in logs[0].splitlines()[0]       # the actuated aircraft's columns
    capsys.readouterr()                 # (the runs' output: a first run's compile notice on stderr)
    assert main(["compare", "scenarios/minimal.yaml", "--out", str(tmp_path / "c"), "--resume",
                 "--aircraft", "ptetc_uav"]) == 2
    assert errors(capsys) == ["ptetc: error: --resume: cannot tell earlier runs from runs with these --aircraft"]


@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_reference_outside_the_aircraft_envelope_is_one_line(tmp_path, capsys, command):
    """No trim at a commanded speed (the paper's 60 m/s on the Aerosonde): validate and run
    alike, one line naming the file and reference.speed_mps, exit 2, nothing written."""
    out = tmp_path / "out"
    argv = [command, "scenarios/aerosonde.yaml", "--set", "reference.speed_mps=40"]
    for i in range(3):          # bands that hold 40 m/s: the envelope is the one refusal
        argv += ["--set", f"uavs.{i}.bands.speed_mps={{lower: 0.0, upper: 100.0}}"]
    assert main(argv + ([] if command == "validate" else ["--out", str(out)])) == 2
    (line,) = errors(capsys)
    assert line.startswith("ptetc: error: scenarios/aerosonde.yaml: reference.speed_mps: commands 40 m/s at t = 0 s, "
                           "outside the level-flight envelope of aerosonde (13.83 .. 32.6 m/s): no trim there"), line


def test_plot_refuses_a_symlinked_out_as_every_writer_does(tmp_path, capsys):
    """Before: plot --out LINK (a symlink to a directory) wrote the figures through it, exit 0."""
    from ptetc_fdm import api
    from ptetc_fdm.scenario import schema

    scen = schema.load("scenarios/paper.yaml").with_changes({"duration_s": 0.01, "plant": "analytic",
                                                             "analysis.figures": False})
    api.run(api.build(scen), tmp_path / "run", progress=False)
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    capsys.readouterr()
    assert main(["plot", str(tmp_path / "run"), "--out", str(tmp_path / "link")]) == 2
    assert capsys.readouterr().err.strip() == f"ptetc: error: {tmp_path / 'link'}: is a symlink (give the " \
                                              "directory it points to)"
    assert list((tmp_path / "real").iterdir()) == []


def test_a_sweep_with_failed_members_says_so_on_stderr_even_quiet(tmp_path, monkeypatch, capsys):
    """Before: exit 1 with nothing on stderr under --quiet (the reasons only in members.csv).
    The engine is replaced by its counts: this is the command's report of them."""
    from ptetc_fdm.studies.sweep import engine

    counts = {"members": 4, "cached": 0, "computed": 4, "completed": 3, "stopped": 0, "failed": 1, "not_run": 0,
              "damaged": 0, "interrupted": 0}
    monkeypatch.setattr(engine, "run", lambda *a, **k: counts)
    path = tmp_path / "sw.yaml"
    path.write_text(yaml.safe_dump({"name": "t", "base": "paper", "set": {"duration_s": 0.05},
                                    "plants": ["analytic"], "members": {"count": 4}}))
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--no-report", "--quiet"]) == 1
    assert capsys.readouterr() == ("", "ptetc: 1 of 4 members failed (members.csv: status, reason)\n")


@pytest.mark.parametrize("argv, line", [
    (["compare", "scenarios/paper.yaml", "--plants", ""], "ptetc: error: --plants: unknown plant(s) ''; expected "
                                                           "analytic, jsbsim"),
    (["ladder", "scenarios/paper.yaml", "--runs", "relative,"], "ptetc: error: --runs: unknown run(s) ''; expected "),
    (["sweep", "scenarios/sweeps/thresholds.yaml", "--plants", ""], "ptetc: error: --plants: unknown plant(s) ''"),
    (["sweep", "report", "runs/none", "--out", "x"], "ptetc: error: --out: sweep report writes into the sweep "
                                                      "directory DIR itself"),
])
def test_empty_choices_and_an_ignored_out_are_refused(tmp_path, argv, line, capsys):
    """Before: --plants '' meant every plant (the sweep flew, exit 0) and sweep report --out
    was ignored (the report went into DIR, exit 0)."""
    if "--out" not in argv:
        argv = argv + ["--out", str(tmp_path / "o")]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith(line)
    assert not (tmp_path / "o").exists()


AEROSONDE_TABLE = open("aircraft/aerosonde/coefficients.yaml").read()


def _short_J(text):
    start = text.index("  J:\n    value: [")
    return text[:start] + "  J:\n    value: [0, 1" + text[text.index("]", start):]


@pytest.mark.parametrize("old,new,field", [
    ("0.375, 0.4, 0.425,", "0.375, 0.35, 0.425,", "tables.J.value[16]"),         # not monotone
    ("0.375, 0.4, 0.425,", "0.375, .nan, 0.425,", "tables.J.value[16]"),         # NaN
    (None, _short_J, "tables.J.value"),                                          # wrong length
    ("V_max: {value: 44.4,", "V_max: {value: 11.1,", "propulsion"),           # no trim thrust
    ("KV: {value: 145.0,", "KV: {value: 100.0,", "propulsion"),               # too slow a motor for 25 m/s
])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_bad_aerosonde_table_one_line_exit_2(tmp_path, capsys, command, old, new, field):
    """A malformed coefficient file: one line naming file and field, exit 2, nothing written."""
    assert old is None or old in AEROSONDE_TABLE
    folder = tmp_path / "planes" / "bad"
    folder.mkdir(parents=True)
    (folder / "coefficients.yaml").write_text(new(AEROSONDE_TABLE) if old is None
                                              else AEROSONDE_TABLE.replace(old, new, 1))
    out = tmp_path / "out"
    argv = [command, "scenarios/minimal.yaml", "--aircraft-dir", str(tmp_path / "planes"),
            "--set", "aircraft=bad"] + (["--out", str(out)] if command == "run" else [])
    assert main(argv) == 2
    lines = errors(capsys)
    assert len(lines) == 1 and f"coefficients.yaml: {field}" in lines[0], lines
    assert not out.exists()
