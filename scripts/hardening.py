"""Bad inputs and faults thrown at the `ptetc` command, and what each one got back.

    python scripts/hardening.py [--out docs/hardening.md] [--jobs 2] [--only CATEGORY]

Every case runs `python -m ptetc_fdm ...` in a fresh temporary directory. A case
passes when the exit status is the expected one, stderr has no Python traceback,
every stderr line is the command's own (`ptetc: ...`, at most 20), and the
case's own check holds (e.g. no run directory left by a refused run, a stopped
run's directory complete and accepted by `ptetc analyze --check`). Writes the
table of all cases as markdown (docs/hardening.md) and exits 1 if any failed.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable, NamedTuple

import yaml

ROOT = Path(__file__).resolve().parents[1]
PAPER = yaml.safe_load((ROOT / "scenarios/paper.yaml").read_text())
CROSS = yaml.safe_load((ROOT / "scenarios/crosscheck.yaml").read_text())
DELETE = object()
SHORT_S = 0.05
TIMEOUT_S = 300


class Case(NamedTuple):
    category: str
    example: str
    setup: Callable[[Path], "Plan"]


class Plan(NamedTuple):
    """Commands to run in order (each: argv after `ptetc`, expected exit statuses), an
    optional driver for the last one (signals), and a final check -> '' or what is wrong."""

    commands: list
    check: Callable[[Path], str] | None = None
    drive: Callable[[subprocess.Popen], None] | None = None
    env: dict | None = None
    cwd: str = ""
    silent: bool = False        # the commands must print nothing at all (--quiet)


class Outcome(NamedTuple):
    case: Case
    ok: bool
    exits: list
    first_line: str
    problem: str


# ---------------------------------------------------------------- helpers
def short(base: dict, seconds: float = SHORT_S) -> dict:
    sc = copy.deepcopy(base)
    sc["duration_s"] = seconds
    return sc


def mutate(doc: dict, path: str, value) -> dict:
    """Set (or delete with DELETE) the dotted path in a copy; ``path`` 'a.b.0.c'."""
    doc = copy.deepcopy(doc)
    keys = path.split(".")
    node = doc
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = int(keys[-1]) if isinstance(node, list) else keys[-1]
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return doc


def rename(doc: dict, path: str, new: str) -> dict:
    doc = copy.deepcopy(doc)
    keys = path.split(".")
    node = doc
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    node[new] = node.pop(keys[-1])
    return doc


def write_yaml(tmp: Path, doc, name: str = "s.yaml") -> Path:
    path = tmp / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def no_dir(name: str) -> Callable[[Path], str]:
    return lambda tmp: f"{name} was created by a refused run" if (tmp / name).exists() else ""


def refused_scenario(doc_or_text, kind: str = "run") -> Callable[[Path], Plan]:
    """validate and run (or crosscheck) both refuse with exit 2; run makes no directory."""
    def setup(tmp: Path) -> Plan:
        if isinstance(doc_or_text, (bytes, str)):
            path = tmp / "s.yaml"
            (path.write_bytes if isinstance(doc_or_text, bytes) else path.write_text)(doc_or_text)
        else:
            path = write_yaml(tmp, doc_or_text)
        second = ([kind, str(path), "--out", str(tmp / "out")] +
                  (["--quiet", "--plant", "analytic"] if kind == "run" else ["--no-plots"]))
        return Plan([(["validate", str(path)], (2,)), (second, (2,))], no_dir("out"))
    return setup


def accepted_scenario(doc) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        path = write_yaml(tmp, doc)
        return Plan([(["validate", str(path)], (0,)),
                     (["run", str(path), "--plant", "analytic", "--quiet", "--out",
                       str(tmp / "out")], (0, 1))])
    return setup


def named_run(doc) -> Callable[[Path], Plan]:
    """A run with the default output path (runs/<name>-...): refused, or written under runs/."""
    def setup(tmp: Path) -> Plan:
        work = tmp / "work"
        work.mkdir()
        path = write_yaml(work, doc)

        def check(tmp):
            stray = sorted({p.name for p in tmp.iterdir()} - {"work"}) + \
                sorted({p.name for p in work.iterdir()} - {"s.yaml", "runs"})
            return f"wrote outside runs/: {stray}" if stray else ""
        return Plan([(["run", str(path), "--plant", "analytic", "--quiet"], (0, 2))], check=check,
                    cwd="work")
    return setup


def cli(argv: list, expect=(2,), files: dict | None = None) -> Callable[[Path], Plan]:
    """A command line; '{tmp}' in argv is the case's directory, '{short}' the paper scenario
    cut to 0.05 s; files written first."""
    def setup(tmp: Path) -> Plan:
        write_yaml(tmp, short(PAPER), "short.yaml")
        for name, data in (files or {}).items():
            p = tmp / name
            p.parent.mkdir(parents=True, exist_ok=True)
            (p.write_bytes if isinstance(data, bytes) else p.write_text)(data)
        return Plan([([a.replace("{short}", str(tmp / "short.yaml")).replace("{tmp}", str(tmp)) for a in argv], expect)])
    return setup


# ---------------------------------------------------------------- a real run to damage
_RUN_CACHE: dict = {}


def base_run(seconds: float = 0.3) -> Path:
    """One short analytic run of the paper scenario, made once, copied by the cases."""
    if seconds not in _RUN_CACHE:
        d = Path(tempfile.mkdtemp(prefix="ptetc-hardening-base-"))
        path = write_yaml(d, short(PAPER, seconds))
        subprocess.run([sys.executable, "-m", "ptetc_fdm", "run", str(path), "--plant", "analytic",
                        "--quiet", "--out", str(d / "run")], check=True, capture_output=True)
        _RUN_CACHE[seconds] = d / "run"
    return _RUN_CACHE[seconds]


def damaged(edit: Callable[[Path], None], expect=(2,), target: str = "dir") -> Callable[[Path], Plan]:
    """A copy of the base run, damaged by ``edit``, given to analyze (and plot)."""
    def setup(tmp: Path) -> Plan:
        import shutil
        run = tmp / "run"
        shutil.copytree(base_run(), run)
        edit(run)
        arg = str(run / "log.csv") if target == "log" else str(run)
        return Plan([(["analyze", arg], expect), (["plot", str(run), "--out", str(tmp / "fig")], expect)])
    return setup


def text_edit(name: str, fn: Callable[[str], str]) -> Callable[[Path], None]:
    def edit(run: Path) -> None:
        p = run / name
        p.write_text(fn(p.read_text()))
    return edit


def _lines(fn):
    return lambda s: "\n".join(fn(s.split("\n")))


def _cell(row: int, col: int, value: str):
    def fn(lines):
        cells = lines[row].split(",")
        cells[col] = value
        lines[row] = ",".join(cells)
        return lines
    return _lines(fn)


# ---------------------------------------------------------------- the cases
def scenario_cases() -> list[Case]:
    s = short(PAPER)
    cases = []
    values = {
        "dt_s": [0, -0.001, True, "abc", float("nan"), float("inf"), 1e308, None, [0.001], 1e-12],
        "duration_s": [0, -1.0, float("nan"), float("inf"), "forty", None, 1e308, 3600.0 * 24 * 365],
        "log_every": [0, -1, 1.5, "x", 10 ** 9, float("nan"), True],
        "uavs.0.V_mps": [0, -20.0, float("nan"), float("inf"), "fast", None, 1e308],
        "uavs.0.altitude_m": [float("nan"), -1e308, "high"],
        "uavs.0.theta_deg": [float("inf"), "x"],
        "uavs.0.bands.roll_deg": [{"abs": -5.0}, {"abs": 0.0}, {"lower": 5.0, "upper": -5.0},
                                  {"abs": "sin("}, {"abs": "foo(t)"}, {"abs": "1/(t-t)"},
                                  {"abs": "t**1e6"}, {"absolute": 5.0}, "five", {"abs": float("nan")}],
        "uavs.0.bands.speed_mps": [{"lower": 30.0, "upper": 100.0}, {"lower": 0.0, "upper": 10.0}],
        "uavs.1.bands.pitch_deg": [{"abs": "10 + sin(0.1*t"}, {"abs": "__import__('os')"}],
        "uavs": [[], None, "three", [PAPER["uavs"][0]]],
        "topology.edges": [[[1, 4]], [[1, 1]], [[0, 2]], "ring", [[1, 2, 3]], [[1, float("nan")]]],
        "topology.leader": [[], [4], [0], None, [-1], "all"],
        "reference.speed_mps": [{"initial": -20.0}, {"initial": float("nan")}, "fast",
                                {"initial": 20.0, "segments": [[0.0, 40.0, -1.0]]},
                                {"initial": 20.0, "segments": [[0.0, 140.0, 0.001]]}],
        "reference.attitude_deg": [{"roll": 90.0, "pitch": 0.0, "yaw": 0.0}, {"roll": "x"}],
        "disturbances.d_v_mps2": [["0.25*sin(t)"], ["a*t", "0", "0"], [float("nan"), 0, 0], "big"],
        "disturbances.d_w_radps2": [{9: ["0", "0", "0"]}, {2: ["0", "0"]}],
        "triggers.kind": ["sometimes", None, 3],
        "triggers.thrust_N.a_rel": [-0.6, float("nan"), float("inf"), "x"],
        "triggers.surfaces_deg.a_abs": [-1.0, float("nan")],
        "controller.gains.k21": [[[5.0], [10.0]], [[5.0, 1.0], [10.0], [5.0]], "five", [[float("nan")], [10.0], [5.0]]],
        "controller.gains.beta2": [30.0, -1.0, float("nan")],
        "controller.gains.k11": [0.0, -20.0, float("inf")],
        "controller.constants.mu": [0.0, 1.0, -0.13, float("nan")],
        "controller.constants.Tc_s": [0.0, -3.0, float("nan")],
        "controller.constants.Tf_s": [0.0, -1.0],
        "controller.switches": [[{"t_s": 10.0, "uav": 5, "gain": "k11", "value": 15.0}],
                                [{"t_s": 10.0, "uav": 2, "gain": "k99", "value": 15.0}],
                                [{"t_s": float("nan"), "uav": 2, "gain": "k11", "value": 15.0}],
                                [{"t_s": 10.0, "uav": 2, "gain": "k11", "value": "x"}]],
        "controller.rbf_speed.widths": [[0.0, 0.2, 0.1], [20.0, 0.2], [-1.0, 0.2, 0.1]],
        "controller.rbf_rate.centres": [[], "x"],
        "controller.law": ["pid"],
        "controller.surface_law": ["magic"],
        "controller.band_mapping": ["both"],
        "aircraft": ["../../../tmp/x", "/etc", "no_such_aircraft", "", "ptetc_uav/../ptetc_uav", None],
        "plant": ["xplane"],
        "environment": ["mars"],
        "analysis.settle_speed_mps": [-0.5, float("nan")],
    }
    for path, vals in values.items():
        for v in vals:
            cat = "scenario: " + path.split(".")[0]
            cases.append(Case(cat, f"{path}: {v!r}"[:90], refused_scenario(mutate(s, path, v))))
    for name in ("../escape", "a/b", "", "..", "/abs", "x\0y", "." * 300, "~user"):
        cases.append(Case("scenario: name", f"name: {name!r}"[:90], named_run(mutate(s, "name", name))))
    for path in ("dt_s", "duration_s", "uavs", "controller", "uavs.0.V_mps"):
        cases.append(Case("scenario: missing key", f"deleted {path}", refused_scenario(mutate(s, path, DELETE))))
    # fields with documented defaults (docs/scenario-reference.md): the scenario stays valid
    for path in ("reference", "controller.gains", "controller.gains.k31", "controller.constants",
                 "triggers", "disturbances", "analysis", "topology"):
        cases.append(Case("scenario: missing key", f"deleted {path} (has a default)",
                          accepted_scenario(mutate(s, path, DELETE))))
    for path, new in (("dt_s", "dt"), ("controller", "controler"), ("controller.gains.k11", "k_11"),
                      ("uavs.0.V_mps", "V"), ("triggers.thrust_N", "thrust"), ("duration_s", "Duration_s")):
        cases.append(Case("scenario: unknown key", f"{path} -> {new}", refused_scenario(rename(s, path, new))))
    cases.append(Case("scenario: unknown key", "extra top-level key 'colour'",
                      refused_scenario({**s, "colour": "red"})))
    text = yaml.safe_dump(s, sort_keys=False)
    raw = [
        ("empty file", ""), ("only a comment", "# nothing\n"), ("a YAML list", "- 1\n- 2\n"),
        ("a YAML scalar", "42\n"), ("YAML syntax error", "name: [unclosed\n"),
        ("tab indentation", text.replace("  ", "\t", 3)),
        ("binary bytes", bytes(range(256)) * 4), ("latin-1 text", ("name: caf\xe9\n" + text).encode("latin-1")),
        ("a NUL byte", "name: a\0b\n" + text), ("duplicate key dt_s", text + "dt_s: 0.5\n"),
        ("a YAML alias bomb", "a: &a [1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a]\n"
                              "c: &c [*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c]\n"
                              "e: [*d,*d,*d,*d,*d,*d,*d,*d]\n"),
        ("a python tag", "!!python/object/apply:os.system ['true']\n"),
    ]
    for label, data in raw:
        cases.append(Case("scenario: file", label, refused_scenario(data)))
    cases.append(Case("scenario: file", "no such file",
                      cli(["validate", "{tmp}/missing.yaml"]) ))
    cases.append(Case("scenario: file", "a directory", cli(["validate", "{tmp}"])))
    cases.append(Case("scenario: file", "an over-long path", cli(["validate", "{tmp}/" + "x" * 5000 + ".yaml"])))
    cases.append(Case("scenario: file", "a path through a file",
                      cli(["validate", "{tmp}/f.yaml/s.yaml"], files={"f.yaml": "x: 1\n"})))
    c = short(CROSS)
    for path, v in (("open_loop", DELETE), ("open_loop.thrust_N.trim", float("nan")),
                    ("open_loop.ramp_s", -1.0), ("crosscheck.tolerance_pct", -0.1),
                    ("open_loop.elevator_deg.doublets", [{"t_s": 3.0, "width_s": -0.5, "amplitude": 2.0}])):
        cases.append(Case("scenario: crosscheck", f"{path}: {'deleted' if v is DELETE else repr(v)}",
                          refused_scenario(mutate(c, path, v), kind="crosscheck")))
    cases.append(Case("scenario: good", "the paper scenario, 0.05 s", accepted_scenario(s)))
    cases.append(Case("scenario: good", "duration_s: '0.05' (a quoted number is that number)",
                      accepted_scenario(mutate(s, "duration_s", "0.05"))))
    return cases


def cli_cases() -> list[Case]:
    p = str(ROOT / "scenarios/paper.yaml")
    rows = [
        ([], "no subcommand"), (["fly"], "unknown subcommand"), (["run"], "missing argument"),
        (["run", p, "--plnt", "jsbsim"], "unknown option"), (["run", p, "--plant", "xplane"], "bad choice"),
        (["run", p, "--trigger", "often"], "bad trigger"), (["compare", p, "--jobs", "zero"], "non-integer --jobs"),
        (["compare", "{short}", "--jobs", "0", "--quiet", "--out", "{tmp}/c"], "--jobs 0"),
        (["compare", "{short}", "--jobs", "-3", "--quiet", "--out", "{tmp}/c"], "--jobs -3"),
        (["compare", p, "--plants", "xplane", "--out", "{tmp}/c"], "unknown --plants"),
        (["analyze", "{tmp}/nothing"], "analyze a missing path"),
        (["plot", "{tmp}/nothing"], "plot a missing path"),
        (["crosscheck", str(ROOT / "scenarios/paper.yaml"), "--out", "{tmp}/x"], "crosscheck without open_loop"),
        (["compare", str(ROOT / "scenarios/crosscheck.yaml"), "--out", "{tmp}/c"], "compare without controller"),
        (["run", str(ROOT / "scenarios/crosscheck.yaml"), "--out", "{tmp}/r"], "run without controller"),
    ]
    cases = [Case("command line", label, cli(argv)) for argv, label in rows]
    cases.append(Case("command line", "--version", cli(["--version"], expect=(0,))))
    cases.append(Case("command line", "--help", cli(["--help"], expect=(0,))))
    return cases


def analyze_cases() -> list[Case]:
    strip = lambda n: (lambda run: (run / n).unlink())
    rows = [
        ("empty log.csv", text_edit("log.csv", lambda s: "")),
        ("header only", text_edit("log.csv", lambda s: s.split("\n", 1)[0] + "\n")),
        ("truncated mid-line", text_edit("log.csv", lambda s: s[: len(s) - 37])),
        ("truncated mid-header", text_edit("log.csv", lambda s: s[:50])),
        ("a column deleted", text_edit("log.csv", _lines(lambda ls: [",".join(l.split(",")[:3] + l.split(",")[4:]) for l in ls]))),
        ("a column renamed", text_edit("log.csv", lambda s: s.replace("V_mps", "V_kmh", 1))),
        ("a text cell", text_edit("log.csv", _cell(5, 4, "abc"))),
        ("a nan cell", text_edit("log.csv", _cell(5, 4, "nan"))),
        ("an inf cell", text_edit("log.csv", _cell(5, 4, "inf"))),
        ("UAV id 7", text_edit("log.csv", _cell(5, 1, "7"))),
        ("UAV id -1", text_edit("log.csv", _cell(5, 1, "-1"))),
        ("time going back", text_edit("log.csv", _cell(30, 0, "-1"))),
        ("rows shuffled", text_edit("log.csv", _lines(lambda ls: ls[:1] + ls[1:-1][::-1] + ls[-1:]))),
        ("binary garbage", lambda run: (run / "log.csv").write_bytes(bytes(range(256)) * 50)),
        ("empty events.csv", text_edit("events.csv", lambda s: "")),
        ("events channel 'flaps'", text_edit("events.csv", lambda s: s.replace(",thrust,", ",flaps,", 1))),
        ("events UAV 9", text_edit("events.csv", _cell(1, 1, "9"))),
        ("events text time", text_edit("events.csv", _cell(1, 0, "soon"))),
        ("events truncated", text_edit("events.csv", lambda s: s[: len(s) - 5])),
        ("events.csv missing", strip("events.csv")),
        ("log.csv missing", strip("log.csv")),
        ("meta.json missing (killed run)", strip("meta.json")),
        ("meta.json corrupt", text_edit("meta.json", lambda s: s[: len(s) // 2])),
        ("meta.json a list", text_edit("meta.json", lambda s: "[1, 2]")),
        ("meta.json dt_s a string", text_edit("meta.json", lambda s: json.dumps({**json.loads(s), "dt_s": "fast"}))),
        ("meta.json settle_bands null", text_edit("meta.json", lambda s: json.dumps({**json.loads(s), "settle_bands": None}))),
        ("meta.json NaN token", text_edit("meta.json", lambda s: s.replace('"dt_s": 0.001', '"dt_s": NaN'))),
    ]
    cases = [Case("analyze/plot: damaged run", label, damaged(edit)) for label, edit in rows]
    cases.append(Case("analyze/plot: damaged run", "summary.json corrupt (analyze --check)",
                      lambda tmp: _summary_corrupt(tmp)))
    for opt, v in (("--tc", "nan"), ("--tc", "-1"), ("--settle-speed", "-1"), ("--settle-angle", "inf"),
                   ("--settle-speed", "x")):
        cases.append(Case("analyze: options", f"{opt} {v}", _analyze_opt(opt, v)))
    return cases


def _summary_corrupt(tmp: Path) -> Plan:
    import shutil
    run = tmp / "run"
    shutil.copytree(base_run(), run)
    (run / "summary.json").write_text("{not json")
    return Plan([(["analyze", str(run), "--check"], (1, 2))])


def _analyze_opt(opt, v):
    def setup(tmp: Path) -> Plan:
        return Plan([(["analyze", str(base_run()), opt, v], (2,))])
    return setup


def _complete_dir(out: Path, plant_log: bool = True) -> str:
    for name in ("log.csv", "events.csv", "meta.json", "summary.json"):
        if not (out / name).is_file():
            return f"{name} missing in {out.name}"
    r = subprocess.run([sys.executable, "-m", "ptetc_fdm", "analyze", str(out), "--check"],
                       capture_output=True, text=True)
    return "" if r.returncode == 0 else f"analyze --check exit {r.returncode}: {r.stderr.strip()[:120]}"


def _wait_for_log(tmp: Path, min_bytes: int = 200_000, limit_s: float = 120.0) -> None:
    """Until a partial run directory under tmp holds a log.csv of min_bytes (the run is flying)."""
    end = time.monotonic() + limit_s
    while time.monotonic() < end:
        logs = list(tmp.glob(".*partial*/log.csv")) + list(tmp.glob("out/log.csv"))
        if any(p.stat().st_size >= min_bytes for p in logs if p.exists()):
            return
        time.sleep(0.05)


def _long_run(tmp: Path) -> Path:
    """A scenario that flies for much longer than the case waits: 600 s, every 10th step logged."""
    return write_yaml(tmp, {**short(PAPER, 600.0), "log_every": 10})


def _signal_case(plant: str, sig: int, expect: tuple) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        path = _long_run(tmp)
        out = tmp / "out"

        def drive(proc):
            _wait_for_log(tmp)
            proc.send_signal(sig)

        def check(tmp):
            meta = json.loads((out / "meta.json").read_text()) if (out / "meta.json").is_file() else {}
            if meta.get("completed", True):
                return "the run was not interrupted mid-flight"
            return _complete_dir(out)
        return Plan([(["run", str(path), "--plant", plant, "--quiet", "--out", str(out)], expect)],
                    check=check, drive=drive)
    return setup


def _kill9_case(tmp: Path) -> Plan:
    path = _long_run(tmp)
    out = tmp / "out"

    def drive(proc):
        _wait_for_log(tmp)
        proc.kill()

    def check(tmp):
        partial = sorted(tmp.glob(".*partial*"))
        target = partial[0] if partial else out
        r = subprocess.run([sys.executable, "-m", "ptetc_fdm", "analyze", str(target)], capture_output=True, text=True)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        if (out / "meta.json").exists():
            return "a killed run left a directory that looks finished"
        if r.returncode != 2 or len(lines) != 1 or "Traceback" in r.stderr:
            return f"analyze after kill -9: exit {r.returncode}, {len(lines)} stderr lines"
        return ""
    return Plan([(["run", str(path), "--plant", "analytic", "--quiet", "--out", str(out)], (-9,))],
                check=check, drive=drive)


def _used_out(force: bool):
    def setup(tmp: Path) -> Plan:
        path = write_yaml(tmp, short(PAPER, 0.1))
        out = str(tmp / "out")
        first = (["run", str(path), "--plant", "analytic", "--quiet", "--out", out], (0,))
        second = (["run", str(path), "--plant", "jsbsim", "--quiet", "--out", out] + (["--force"] if force else []),
                  (0,) if force else (2,))

        def check(tmp):
            meta = json.loads((tmp / "out" / "meta.json").read_text())
            want = "jsbsim" if force else "analytic"
            return "" if meta.get("plant") == want else f"meta.json plant {meta.get('plant')}, expected {want}"
        return Plan([first, second], check=check)
    return setup


def _concurrent(tmp: Path) -> Plan:
    path = _long_run(tmp)
    out = tmp / "out"
    first = subprocess.Popen([sys.executable, "-m", "ptetc_fdm", "run", str(path), "--plant", "analytic",
                              "--quiet", "--out", str(out)], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
    _wait_for_log(tmp, min_bytes=1000)

    def check(tmp):
        first.send_signal(signal.SIGINT)          # the first run, stopped cleanly, must be whole
        first.wait(timeout=TIMEOUT_S)
        if first.returncode != 130:
            return f"the first run ended with {first.returncode}: {first.stderr.read()[:100]}"
        return _complete_dir(out)
    return Plan([(["run", str(path), "--plant", "analytic", "--quiet", "--out", str(out)], (2,))], check=check)


def _symlink(tmp: Path) -> Plan:
    path = write_yaml(tmp, short(PAPER, 0.1))
    out = tmp / "out"
    out.mkdir()
    victim = tmp / "victim.txt"
    victim.write_text("precious\n")
    (out / "log.csv").symlink_to(victim)

    def check(tmp):
        return "" if victim.read_text() == "precious\n" else "the symlink target was overwritten"
    return Plan([(["run", str(path), "--plant", "analytic", "--quiet", "--out", str(out), "--force"], (0, 2))],
                check=check)


def _out_is_file(tmp: Path) -> Plan:
    path = write_yaml(tmp, short(PAPER, 0.1))
    (tmp / "file").write_text("x")
    return Plan([(["run", str(path), "--plant", "analytic", "--quiet", "--out", str(tmp / "file")], (2,))])


def _out_under_file(tmp: Path) -> Plan:
    path = write_yaml(tmp, short(PAPER, 0.1))
    (tmp / "file").write_text("x")
    return Plan([(["run", str(path), "--plant", "analytic", "--quiet", "--out", str(tmp / "file" / "run")], (2,))])


def _resume_corrupt(tmp: Path) -> Plan:
    path = write_yaml(tmp, short(PAPER, 0.1))
    out = tmp / "cmp"

    first = (["compare", str(path), "--out", str(out), "--quiet", "--plants", "analytic", "--jobs", "1"], (0,))
    return Plan([first], check=lambda tmp: _resume_second(tmp, path, out))


def _resume_second(tmp, path, out) -> str:
    metas = sorted(out.glob("*/meta.json"))
    if not metas:
        return "compare wrote no run directories"
    metas[0].write_text("{corrupt")
    r = subprocess.run([sys.executable, "-m", "ptetc_fdm", "compare", str(path), "--out", str(out), "--quiet",
                        "--plants", "analytic", "--jobs", "1", "--resume"], capture_output=True, text=True)
    if r.returncode != 0 or "Traceback" in r.stderr:
        return f"--resume over a corrupt meta.json: exit {r.returncode} {r.stderr.strip()[-120:]}"
    return ""


def _big_run(tmp: Path) -> Plan:
    doc = short(PAPER, 3600.0)
    path = write_yaml(tmp, doc)
    return Plan([(["validate", str(path)], (2,)),
                 (["run", str(path), "--plant", "analytic", "--quiet", "--out", str(tmp / "out")], (2,))],
                check=no_dir("out"))


def _nan_crosscheck(tmp: Path) -> Plan:
    doc = mutate(short(CROSS, 2.0), "open_loop.thrust_N.trim", 1e30)
    path = write_yaml(tmp, doc)

    def check(tmp):
        p = tmp / "x" / "crosscheck.json"
        if not p.exists():
            return ""
        try:
            json.loads(p.read_text(), parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
        except ValueError as exc:
            return f"crosscheck.json is not strict JSON ({exc})"
        return ""
    return Plan([(["crosscheck", str(path), "--out", str(tmp / "x"), "--no-plots"], (1, 2))], check=check)


def fault_cases() -> list[Case]:
    return [
        Case("fault: signal", "SIGINT, analytic", _signal_case("analytic", signal.SIGINT, (130,))),
        Case("fault: signal", "SIGTERM, analytic", _signal_case("analytic", signal.SIGTERM, (143,))),
        Case("fault: signal", "SIGINT, jsbsim", _signal_case("jsbsim", signal.SIGINT, (130,))),
        Case("fault: signal", "SIGTERM, jsbsim", _signal_case("jsbsim", signal.SIGTERM, (143,))),
        Case("fault: signal", "kill -9, then analyze", _kill9_case),
        Case("fault: output", "a used --out", _used_out(False)),
        Case("fault: output", "a used --out with --force", _used_out(True)),
        Case("fault: output", "a concurrent run into the same --out", _concurrent),
        Case("fault: output", "log.csv in --out a symlink", _symlink),
        Case("fault: output", "--out is a file", _out_is_file),
        Case("fault: output", "--out under a file", _out_under_file),
        Case("fault: resources", "duration_s 3600 at dt 1 ms, every step logged", _big_run),
        Case("fault: crosscheck", "thrust 1e30 N (non-finite states)", _nan_crosscheck),
        Case("fault: compare", "--resume over a corrupt meta.json", _resume_corrupt),
    ]


# ---------------------------------------------------------------- sweeps and outputs
def sweep_doc(**fields) -> dict:
    return {"name": "h", "base": str(ROOT / "scenarios/paper.yaml"), "set": {"duration_s": SHORT_S},
            "plants": ["analytic"], "triggers": ["relative"], "members": {"count": 2}, **fields}


def only(*names: str) -> Callable[[Path], str]:
    """The case's directory holds nothing but ``names`` (a refused command wrote nothing)."""
    def check(tmp: Path) -> str:
        stray = sorted({p.name for p in tmp.iterdir()} - set(names) - {"short.yaml"})
        return f"left behind: {stray}" if stray else ""
    return check


def refused_sweep(doc=None, extra=(), files: dict | None = None, out: str = "out", keep=()) -> Callable[[Path], Plan]:
    """`ptetc sweep` refuses (exit 2) and leaves nothing but its inputs."""
    def setup(tmp: Path) -> Plan:
        path = write_yaml(tmp, doc if doc is not None else sweep_doc(), "sw.yaml")
        for name, data in (files or {}).items():
            p = tmp / name
            p.parent.mkdir(parents=True, exist_ok=True)
            if data is None:
                p.mkdir()
            elif isinstance(data, Path):
                p.symlink_to(data if data.is_absolute() else tmp / data)
            else:
                p.write_text(data)
        argv = ["sweep", str(path), "--out", str(tmp / out), "--quiet"] + [a.replace("{tmp}", str(tmp)) for a in extra]
        return Plan([(argv, (2,))], check=only("sw.yaml", *{n.split("/")[0] for n in (files or {})}, *keep))
    return setup


def _silent_peer() -> str:
    """A TCP server (a thread of this script) that accepts and never answers: not Dask."""
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(16)
    held = []
    threading.Thread(target=lambda: [held.append(srv.accept()) for _ in iter(int, 1)], daemon=True).start()
    return f"tcp://127.0.0.1:{srv.getsockname()[1]}"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _sweep_sigterm(tmp: Path) -> Plan:
    path = write_yaml(tmp, sweep_doc(set={"duration_s": 2.0}, members={"count": 40}), "sw.yaml")
    out = tmp / "out"

    def drive(proc):
        end = time.monotonic() + 240
        while not list(out.glob("records/*.json")) and time.monotonic() < end and proc.poll() is None:
            time.sleep(0.1)
        proc.send_signal(signal.SIGTERM)

    def check(tmp):
        import csv
        rows = list(csv.DictReader((out / "members.csv").open())) if (out / "members.csv").is_file() else []
        done = sum(r["status"] == "completed" for r in rows)
        return "" if rows and 0 < done < len(rows) else f"members.csv: {done} of {len(rows)} completed"
    return Plan([(["sweep", str(path), "--out", str(out), "--quiet", "--workers", "1", "--no-report"], (143,))],
                check=check, drive=drive)


def _sweep_report_damaged(name: str, text: str) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        d = tmp / "sw"
        (d / "records").mkdir(parents=True)
        meta = {"name": "h", "source": "sw.yaml", "seed": 0, "spec": sweep_doc(), "members": []}
        (d / "sweep.json").write_text(json.dumps(meta))
        (d / "members.csv").write_text("index,point,member,key,plant,trigger,controller,status,reason\n")
        (d / name).write_text(text)
        return Plan([(["sweep", "report", str(d)], (2,))],
                    check=lambda tmp: "report written" if (d / "report.md").exists() else "")
    return setup


def sweep_cases() -> list[Case]:
    base = sweep_doc()
    rows = [
        ("members.count: true (a boolean)", refused_sweep({**base, "members": {"count": True}})),
        ("seed: false", refused_sweep({**base, "seed": False})),
        ("logs.every: true", refused_sweep({**base, "logs": {"every": True}})),
        ("base: a sweep file", refused_sweep({**base, "base": "inner.yaml"},
                                             files={"inner.yaml": yaml.safe_dump(sweep_doc())})),
        ("a 10000 x 10000 grid x 100 members", refused_sweep({**base, "members": {"count": 100}, "axes": [
            {"path": "triggers.thrust_N.a_rel", "range": {"start": 0.1, "stop": 0.9, "num": 10000}},
            {"path": "triggers.thrust_N.a_abs", "range": {"start": 0.5, "stop": 2.0, "num": 10000}}]})),
        ("members.count 100000 x 2 triggers", refused_sweep({**base, "triggers": ["fixed", "relative"],
                                                             "members": {"count": 100000}})),
        ("a member of 36000 s (~39 GB in flight)", refused_sweep({**base, "set": {"duration_s": 36000.0}},
                                                                extra=["--workers", "1"])),
        ("--scheduler foo", refused_sweep(extra=["--scheduler", "foo"])),
        ("--scheduler tcp://127.0.0.1:99999", refused_sweep(extra=["--scheduler", "tcp://127.0.0.1:99999"])),
        ("--scheduler, nothing listening", lambda tmp: refused_sweep(
            extra=["--scheduler", f"tcp://127.0.0.1:{_free_port()}"])(tmp)),
        ("--scheduler, a peer that never answers", lambda tmp: refused_sweep(
            extra=["--scheduler", _silent_peer()])(tmp)),
        ("--scheduler with --workers", refused_sweep(extra=["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"])),
        ("--out a symlink", refused_sweep(files={"real": None, "link": Path("real")}, out="link")),
        ("--out a file", refused_sweep(files={"f": "x"}, out="f")),
        ("--out under a file", refused_sweep(files={"f": "x"}, out="f/out")),
        ("--out under a directory not there yet (then refused)", refused_sweep(
            extra=["--scheduler", "foo"], out="a/b/out")),
        ("--out a run directory", refused_sweep(files={"out/meta.json": "{}", "out/log.csv": "t_s\n"})),
        ("--out another sweep's directory", refused_sweep(files={"out/sweep.json": '{"name": "other"}',
                                                                 "out/records/x.json": "{}"})),
        ("--out a directory of other files, --force", refused_sweep(files={"out/thesis.tex": "x"}, extra=["--force"])),
    ]
    cases = [Case("sweep: refused", label, setup) for label, setup in rows]
    for name, text, label in (("sweep.json", "{", "sweep.json not JSON"),
                              ("sweep.json", '{"name": 3}', "sweep.json name a number"),
                              ("members.csv", "a,b\n1,2\n", "members.csv without its columns"),
                              ("members.parquet", "PAR1", "members.parquet damaged")):
        cases.append(Case("sweep: report", label, _sweep_report_damaged(name, text)))
    cases.append(Case("sweep: report", "a missing directory", cli(["sweep", "report", "{tmp}/nothing"])))
    cases.append(Case("fault: signal", "SIGTERM mid-sweep", _sweep_sigterm))
    return cases


def output_cases() -> list[Case]:
    """Every command that writes refuses an unusable --out, as `ptetc run` does."""
    commands = {
        "compare": ["compare", "{short}", "--quiet"],
        "ladder": ["ladder", "{short}", "--quiet"],
        "breaking": ["breaking", "{short}", "--param", "triggers.thrust_N.a_rel", "--range", "0.1", "0.9",
                     "--claim", "bands", "--quiet"],
        "crosscheck": ["crosscheck", str(ROOT / "scenarios/crosscheck.yaml"), "--no-plots"],
        "aircraft": ["aircraft"],
    }
    from ptetc_fdm.studies.breaking import CLAIMS

    commands["breaking"][commands["breaking"].index("--claim") + 1] = next(iter(CLAIMS))
    cases = []
    for name, argv in commands.items():
        for label, out, files in (("a symlink", "link", {"real/.keep": "", "link": Path("real")}),
                                  ("a file", "f", {"f": "x"}), ("under a file", "f/out", {"f": "x"})):
            def setup(tmp, argv=argv, out=out, files=files):
                write_yaml(tmp, short(PAPER), "short.yaml")
                for n, data in files.items():
                    p = tmp / n
                    p.parent.mkdir(parents=True, exist_ok=True)
                    p.symlink_to(tmp / data) if isinstance(data, Path) else p.write_text(data)
                full = [a.replace("{short}", str(tmp / "short.yaml")) for a in argv] + ["--out", str(tmp / out)]
                return Plan([(full, (2,))], check=only(*{n.split("/")[0] for n in files}))
            cases.append(Case("fault: output", f"{name} --out {label}", setup))
    return cases


# ---------------------------------------------------------------- running
def run_case(case: Case) -> Outcome:
    with tempfile.TemporaryDirectory(prefix="ptetc-hardening-") as d:
        tmp = Path(d)
        try:
            plan = case.setup(tmp)
        except Exception as exc:                      # the harness's own failure, reported as such
            return Outcome(case, False, [], "", f"set-up failed: {exc!r}")
        exits, first, problem = [], "", ""
        env = {**os.environ, **(plan.env or {})}
        for i, (argv, expect) in enumerate(plan.commands):
            last = i == len(plan.commands) - 1
            proc = subprocess.Popen([sys.executable, "-m", "ptetc_fdm", *argv], cwd=tmp / plan.cwd, env=env,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                    errors="replace")
            if last and plan.drive is not None:
                plan.drive(proc)
            try:
                out, err = proc.communicate(timeout=TIMEOUT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                out, err = proc.communicate()
                problem = problem or f"timed out after {TIMEOUT_S} s"
            exits.append(proc.returncode)
            lines = [l for l in err.splitlines() if l.strip()]
            first = first or (lines[0].replace(str(tmp), "<tmp>").replace(str(ROOT), "<repo>")
                              if lines else "")
            if proc.returncode not in expect:
                problem = problem or f"`{argv[0] if argv else ''}` exit {proc.returncode}, expected {expect}"
            if "Traceback" in err:
                problem = problem or "a traceback"
            elif "internal error" in err:
                problem = problem or "an internal error"
            elif plan.silent and (out.strip() or err.strip()):
                problem = problem or f"printed with --quiet: {(out.strip() or err.strip()).splitlines()[0][:80]}"
            elif proc.returncode != 0 and proc.returncode != -9:
                if not lines:
                    problem = problem or "no message"
                elif len(lines) > 20 or any(not l.startswith("ptetc") for l in lines):
                    problem = problem or f"{len(lines)} stderr lines, not all ptetc's own"
        if not problem and plan.check is not None:
            problem = plan.check(tmp)
        return Outcome(case, not problem, exits, first, problem)


def write_table(path: Path, outcomes: list[Outcome]) -> None:
    n_ok = sum(o.ok for o in outcomes)
    cats: dict = {}
    for o in outcomes:
        c = cats.setdefault(o.case.category, [0, 0])
        c[0] += 1
        c[1] += o.ok
    lines = [
        "# Hardening: bad inputs and faults",
        "",
        "<!-- Generated by `python scripts/hardening.py` (make hardening); do not edit by hand. -->",
        "",
        f"{len(outcomes)} cases, {n_ok} as required (right exit status, the command's own one-line "
        "messages, no traceback, nothing lost or mixed), "
        f"{len(outcomes) - n_ok} not. Each case runs `python -m ptetc_fdm` in a fresh directory; "
        "scenario cases are the shipped paper scenario (0.05 s) with one change, given to both "
        "`validate` and `run` (both must refuse, and `run` must leave no directory). Sweep cases give "
        "`ptetc sweep` a sweep file of that scenario (2 members, analytic plant) with one change, or an "
        "unusable `--out` or `--scheduler`: it must refuse before anything is written (no `records/`, no "
        "`sweep.json`, nothing beside the case's inputs); `sweep report` is given damaged sweep directories. "
        "The output cases give every command that writes (compare, ladder, breaking, crosscheck, aircraft; "
        "sweep above; run in the faults) a symlinked `--out`, a file, a path under a file. "
        "The realism cases (scripts/hardening_realism.py) change one field of the sensors, network, "
        "mismatch, actuators, wind or turbulence sections (validate and run must both refuse it, or both "
        "accept it where the case says so: a quoted number is a number), give the scenario a damaged wind "
        "series file (a FIFO, /dev/zero, text, NaN, a time column off the run's grid, on JSBSim), damage a "
        "copy of the aircraft's coefficient file (validate, run and `ptetc aircraft` all refuse it), give "
        "`ptetc aircraft` speeds and steps without a meaningful card, damage a Parquet run (analyze, plot "
        "and export refuse it), give sweeps bad files and options, give `export`, `plot`, `notebook`, "
        "`sweep report` and `run` a symlinked, dangling or under-a-file `--out` (nothing written, no "
        "target overwritten), and run every study command with `--quiet`, which must print nothing. No "
        "case may end in an internal error.",
        "",
        "| category | cases | as required |",
        "|---|---|---|",
    ]
    lines += [f"| {c} | {v[0]} | {v[1]} |" for c, v in cats.items()]
    lines += ["", "| category | example | exit statuses | first stderr line | outcome |", "|---|---|---|---|---|"]
    for o in outcomes:
        ex = o.case.example.replace("|", "\\|").replace("\0", "\\0")
        first = o.first_line.replace("|", "\\|")[:110]
        lines.append(f"| {o.case.category} | `{ex}` | {', '.join(map(str, o.exits))} | {first} | "
                     f"{'ok' if o.ok else 'FAIL: ' + o.problem.replace('|', '/')} |")
    path.write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "docs/hardening.md"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", help="run only the categories containing this text (several: separated by '|')")
    args = ap.parse_args(argv)
    # Started in the background by a shell without job control, this process ignores SIGINT
    # and so would every `ptetc` it starts (an ignored signal survives exec): the SIGINT
    # cases would then see runs that never stop. A handler here is reset to the default in them.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    sys.modules.setdefault("hardening", sys.modules[__name__])     # (its helpers, for the module below)
    from hardening_realism import realism_cases

    cases = (scenario_cases() + cli_cases() + analyze_cases() + fault_cases() + sweep_cases() + output_cases()
             + realism_cases())
    if args.only:
        cases = [c for c in cases if any(part in c.category for part in args.only.split("|"))]
    base_run()
    with ThreadPoolExecutor(args.jobs) as pool:
        outcomes = list(pool.map(run_case, cases))
    write_table(Path(args.out), outcomes)
    bad = [o for o in outcomes if not o.ok]
    for o in bad:
        print(f"FAIL {o.case.category}: {o.case.example}: {o.problem}", file=sys.stderr)
    print(f"{len(outcomes)} cases, {len(outcomes) - len(bad)} as required; wrote {args.out}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
