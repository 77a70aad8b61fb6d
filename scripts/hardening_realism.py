"""The cases of scripts/hardening.py on the realism sections, wind series files, coefficient
files, `ptetc aircraft`, Parquet logs, sweep files and options, every writing command's
--out, and --quiet (imported by hardening.py, whose helpers they use)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path
from typing import Callable

import hardening as H
from hardening import PAPER, ROOT, Case, Plan, only, refused_scenario, short, write_yaml


def mutate(doc: dict, path: str, value) -> dict:
    """hardening.mutate, creating the mappings missing on the way (a section left out)."""
    node = doc = H.copy.deepcopy(doc)
    keys = path.split(".")
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
    node[int(keys[-1]) if isinstance(node, list) else keys[-1]] = value
    return doc


S = short(PAPER)
ACT = mutate(S, "aircraft", "ptetc_uav_actuated")
HEADER = "t_s,uav,wind_n_mps,wind_e_mps,wind_d_mps,p_turb_radps,q_turb_radps,r_turb_radps\n"


def accepted(doc, plant: str = "analytic") -> Callable[[Path], Plan]:
    """validate and run both accept (the run completes, or stops as a run may: exit 1)."""
    def setup(tmp: Path) -> Plan:
        path = write_yaml(tmp, doc)
        return Plan([(["validate", str(path)], (0,)),
                     (["run", str(path), "--plant", plant, "--quiet", "--out", str(tmp / "out")], (0, 1))])
    return setup


def refused_on(doc, plant: str, files: dict | None = None) -> Callable[[Path], Plan]:
    """run --plant PLANT refuses (exit 2), leaving no directory; files written first."""
    def setup(tmp: Path) -> Plan:
        _write(tmp, files)
        path = write_yaml(tmp, doc)
        return Plan([(["run", str(path), "--plant", plant, "--quiet", "--out", str(tmp / "out")], (2,))],
                    H.no_dir("out"))
    return setup


def _write(tmp: Path, files: dict | None) -> None:
    """name -> text, bytes, None (a directory), 'fifo', or a Path (a symlink to it)."""
    for name, data in (files or {}).items():
        p = tmp / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if data is None:
            p.mkdir()
        elif data == "fifo":
            os.mkfifo(p)
        elif isinstance(data, Path):
            p.symlink_to(data)
        else:
            (p.write_bytes if isinstance(data, bytes) else p.write_text)(data)


def with_files(setup_of, doc, files: dict) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        _write(tmp, files)
        return setup_of(doc)(tmp)
    return setup


# ---------------------------------------------------------------- realism sections
def sensors_cases() -> list[Case]:
    att = "sensors.attitude_deg"
    doc = mutate(S, "sensors", {"attitude_deg": {"sigma": 0.05}})
    bad = {
        f"{att}.rate_hz": [0, -10.0, 2000.0, 1e308, "abc", True, float("nan"), [200.0], "1e6"],
        f"{att}.sigma": [-1.0, "x", True, float("inf"), {"deg": 1}],
        f"{att}.quantum": [-0.01, False],
        f"{att}.bias": ["big", 1e13],
        f"{att}.delay_steps": [-1, 1.5, "5", 10 ** 6, True, 51],
        f"{att}.noise": [0.1],
        "sensors.gps": [{"sigma": 1.0}],
        "sensors": ["on", [1, 2]],
    }
    cases = []
    for path, vals in bad.items():
        for v in vals:
            target = S if path == "sensors" else doc
            cases.append(Case("realism: sensors", f"{path}: {v!r}"[:90], refused_scenario(mutate(target, path, v))))
    for v in (-1, -(2 ** 40), 0.5):
        cases.append(Case("realism: sensors", f"seed: {v!r} (the noise streams' seed)",
                          refused_scenario(mutate(doc, "seed", v))))
    for path, v in ((f"{att}.rate_hz", "200"), (f"{att}.sigma", "0.05"), (f"{att}.rate_hz", 1000.0),
                    (f"{att}.rate_hz", 300.0), (f"{att}.delay_steps", 49)):
        cases.append(Case("realism: sensors", f"{path}: {v!r} (accepted)", accepted(mutate(doc, path, v))))
    return cases


def network_cases() -> list[Case]:
    a, b = "network.actuators", "network.broadcast"
    doc = mutate(S, "network", {"actuators": {"latency_s": 0.001}, "broadcast": {"rate_hz": 100.0}})
    bad = {
        f"{a}.loss": [1.5, 1.0, -0.1, True, "half"],
        f"{a}.latency_s": [-0.001, 11.0, 0.05, 1.0, float("nan")],
        f"{a}.jitter_s": [-0.01, 11.0],
        f"{a}.gilbert_elliott": [{"good_mean_s": 0.0, "bad_mean_s": 0.05},
                                 {"good_mean_s": 2.0, "bad_mean_s": 0.05, "loss_bad": 2.0},
                                 {"good_mean_s": 2.0}],
        f"{b}.rate_hz": [0, -1.0, 5000.0, "fast"],
        f"{b}.latency_s": [0.06],
        "network.failures": [[{"edge": [1, 9], "from_s": 0.01, "to_s": 0.02}],
                             [{"edge": [1, 2], "from_s": 0.03, "to_s": 0.02}],
                             [{"edge": [1, 1], "from_s": 0.0, "to_s": 0.02}],
                             [{"edge": [1, 2], "from_s": -1.0, "to_s": 0.02}]],
        "network.switches": [[{"t_s": 0.03, "topology": {"edges": [[1, 2]], "leader": [1]}},
                              {"t_s": 0.02, "topology": {"edges": [[1, 2]], "leader": [1]}}],
                             [{"t_s": 0.02, "topology": {"edges": [[1, 7]], "leader": [1]}}],
                             [{"t_s": 0.0, "topology": {"edges": [[1, 2]], "leader": [1]}}]],
        "network.actuator": [{"loss": 0.1}],
    }
    cases = []
    for path, vals in bad.items():
        for v in vals:
            cases.append(Case("realism: network", f"{path}: {v!r}"[:90], refused_scenario(mutate(doc, path, v))))
    fail_only = mutate(S, "network", {"failures": [{"edge": [1, 2], "from_s": 0.01, "to_s": 0.02}]})
    cases.append(Case("realism: network", "failures without broadcast", refused_scenario(fail_only)))
    for path, v in ((f"{a}.loss", "0.1"), (f"{a}.latency_s", "0.002"), (f"{b}.rate_hz", "100")):
        cases.append(Case("realism: network", f"{path}: {v!r} (accepted)", accepted(mutate(doc, path, v))))
    return cases


def mismatch_cases() -> list[Case]:
    bad = {"mismatch.mass": [0, -1.0, True, 1e4, float("nan"), "heavy"],
           "mismatch.inertia": ["x", 0.0],
           "mismatch.coefficients": [{"CD9": 1.2}, {"CD0": 0}, {"CD0": True}, [1.2]],
           "mismatch.weight": [1.1], "mismatch": [1.2, "off"]}
    doc = mutate(S, "mismatch", {"mass": 1.1})
    cases = [Case("realism: mismatch", f"{p}: {v!r}"[:90], refused_scenario(mutate(doc, p, v)))
             for p, vals in bad.items() for v in vals]
    for p, v in (("mismatch.mass", "1.1"), ("mismatch.coefficients", {"CD0": "1.2"}), ("mismatch.inertia", 0.8)):
        cases.append(Case("realism: mismatch", f"{p}: {v!r} (accepted)", accepted(mutate(doc, p, v))))
    return cases


def actuators_cases() -> list[Case]:
    doc = mutate(ACT, "actuators", {"surfaces": {"limit_deg": 20.0}})
    bad = {"actuators.surfaces.limit_deg": [0, -5.0, 1000.0, True, "wide", float("nan")],
           "actuators.surfaces.rate_limit_degps": [-1.0, 1e7],
           "actuators.elevator.time_constant_s": [11.0, -0.1],
           "actuators.rudder.delay_s": [-0.1, "late"],
           "actuators.thrust.max_N": [0, -10.0],
           "actuators.thrust.reverse_N": [-1.0],
           "actuators.thrust.rate_limit_Nps": [0],
           "actuators.flaps": [{"limit_deg": 10.0}],
           "actuators.surfaces.limit": [20.0]}
    cases = [Case("realism: actuators", f"{p}: {v!r}"[:90], refused_scenario(mutate(doc, p, v)))
             for p, vals in bad.items() for v in vals]
    cases.append(Case("realism: actuators", "actuators on an aircraft without an actuators section",
                      refused_scenario(mutate(S, "actuators", {"surfaces": {"limit_deg": 20.0}}))))
    for p, v in (("actuators.surfaces.limit_deg", "20"), ("actuators.thrust.max_N", "1500")):
        cases.append(Case("realism: actuators", f"{p}: {v!r} (accepted)", accepted(mutate(doc, p, v))))
    return cases


def wind_cases() -> list[Case]:
    st = "wind.steady_ned_mps"
    doc = mutate(S, "wind", {"steady_ned_mps": [0.0, 1.0, 0.0]})
    later = {"1/(t-0.03) (a pole at 0.03 s)": ["1/(t-0.03)", 0, 0],
             "sqrt(0.02-t) (NaN after 0.02 s)": [0, "sqrt(0.02-t)", 0],
             "exp(20000*t) (overflows at 0.035 s)": [0, 0, "exp(20000*t)"],
             "log(0.02-t)": ["log(0.02-t)", 0, 0],
             "1/(t-5) at t = 5 of a 6 s run": ["1/(t-5)", 0, 0],
             "tan(10*pi*t) (a pole at 0.05 s)": ["tan(10*pi*t)", 0, 0]}
    cases = []
    for label, comps in later.items():
        d = mutate(doc, st, comps)
        if "6 s run" in label:
            d = {**d, "duration_s": 6.0, "log_every": 100}
        cases.append(Case("realism: wind", f"{st}: {label}", refused_scenario(d)))
    bad = {st: [["x", 0, 0], [0, 0], ["1e13", 0, 0], [float("nan"), 0, 0], "calm", [True, 0, 0], ["1/t", 0, 0]],
           "wind.gusts": [[{"start_s": -1.0, "duration_s": 1.0, "amplitude_mps": 3.0, "direction_ned": [0, 1, 0]}],
                          [{"start_s": 0.0, "duration_s": 0.0, "amplitude_mps": 3.0, "direction_ned": [0, 1, 0]}],
                          [{"start_s": 0.0, "duration_s": 1.0, "amplitude_mps": 3.0, "direction_ned": [0, 0, 0]}],
                          [{"start_s": 0.0, "duration_s": 1.0, "amplitude_mps": 3.0, "direction_ned": [0, 1, 0]},
                           {"start_s": 0.5, "duration_s": 1.0, "amplitude_mps": 3.0, "direction_ned": [0, 1, 0]}],
                          [{"start_s": 0.0, "duration_s": 1.0, "amplitude_mps": "x", "direction_ned": [0, 1, 0]}],
                          [{"start_s": 0.0, "duration_s": 1.0, "amplitude_mps": 3.0, "direction_ned": ["a", 1, 0]}]],
           "wind.speed_mps": [5.0]}
    for p, vals in bad.items():
        for v in vals:
            cases.append(Case("realism: wind", f"{p}: {v!r}"[:90], refused_scenario(mutate(doc, p, v))))
    gust = {"start_s": "0.01", "duration_s": "0.02", "amplitude_mps": "3", "direction_ned": ["0", 1, 0]}
    cases.append(Case("realism: wind", "a gust of quoted numbers (accepted)", accepted(mutate(doc, "wind.gusts", [gust]))))
    cases.append(Case("realism: wind", f"{st}: ['5*step(t-0.02)', '1.5', 0] (accepted)",
                      accepted(mutate(doc, st, ["5*step(t-0.02)", "1.5", 0]))))
    return cases


def turbulence_cases() -> list[Case]:
    tb = "wind.turbulence"
    doc = mutate(S, "wind", {"turbulence": {"severity": "light", "seed": 3}})
    bad = {f"{tb}.seed": [-1, 2 ** 70, True, 1.5, "7", 10 ** 12 + 1],
           f"{tb}.severity": ["extreme", 3], f"{tb}.model": ["karman"],
           f"{tb}.windspeed_20ft_mps": [0, -5.0, "gale"],
           f"{tb}.scale_lengths_m": [[0.0, 1.0, 1.0], [100.0, 100.0], "long"],
           f"{tb}.intensity": [1.0]}
    cases = [Case("realism: turbulence", f"{p}: {v!r}"[:90], refused_scenario(mutate(doc, p, v)))
             for p, vals in bad.items() for v in vals]
    jl = mutate(doc, f"{tb}.scale_lengths_m", [100.0, 100.0, 50.0])
    cases.append(Case("realism: turbulence", "scale_lengths_m on --plant jsbsim", refused_on(jl, "jsbsim")))
    for p, v in ((f"{tb}.seed", 0), (f"{tb}.seed", 10 ** 12), (f"{tb}.windspeed_20ft_mps", "7.5")):
        cases.append(Case("realism: turbulence", f"{p}: {v!r} (accepted)", accepted(mutate(doc, p, v))))
    return cases


# ---------------------------------------------------------------- wind series files
def _series_text(dt: float = 0.001, steps: int = 51, n: int = 3, t0: float = 0.0, extra: str = "") -> str:
    rows = [HEADER.rstrip("\n") + extra]
    for k in range(steps):
        for i in range(1, n + 1):
            rows.append(f"{t0 + k * dt:.6f},{i},0.0,1.0,0.0,0.0,0.0,0.0" + (",7" if extra else ""))
    return "\n".join(rows) + "\n"


def _edit_row(text: str, line: int, col: int, value: str) -> str:
    lines = text.split("\n")
    cells = lines[line - 1].split(",")
    cells[col] = value
    lines[line - 1] = ",".join(cells)
    return "\n".join(lines)


def series_cases() -> list[Case]:
    doc = mutate(mutate(S, "plant", "analytic"), "wind", {"series": "w.csv"})    # (JSBSim refuses a series)
    good = _series_text()
    files = {
        "no such file": None,
        "a directory": {"w.csv": None},
        "a FIFO (nobody writes it)": {"w.csv": "fifo"},
        "a symlink to /dev/zero": {"w.csv": Path("/dev/zero")},
        "an empty file": {"w.csv": ""},
        "the header only": {"w.csv": HEADER},
        "text in a cell (line 5)": {"w.csv": _edit_row(good, 5, 2, "gale")},
        "NaN in a cell": {"w.csv": _edit_row(good, 5, 3, "nan")},
        "inf in a cell": {"w.csv": _edit_row(good, 5, 3, "inf")},
        "1e300 m/s": {"w.csv": _edit_row(good, 5, 3, "1e300")},
        "an empty cell": {"w.csv": _edit_row(good, 5, 3, "")},
        "time going back (line 8)": {"w.csv": _edit_row(_edit_row(_edit_row(good, 8, 0, "0.0"), 9, 0, "0.0"),
                                                        10, 0, "0.0")},
        "time not starting at 0": {"w.csv": _series_text(t0=0.5)},
        "a shorter series than the run": {"w.csv": _series_text(steps=10)},
        "a 2 ms grid on a 1 ms plant": {"w.csv": _series_text(dt=0.002, steps=26)},
        "2 UAVs in a 3-UAV scenario": {"w.csv": _series_text(n=2)},
        "UAV rows out of order": {"w.csv": _edit_row(_edit_row(good, 2, 1, "2"), 3, 1, "1")},
        "UAV number 1.5": {"w.csv": _edit_row(good, 2, 1, "1.5")},
        "a column missing": {"w.csv": good.replace(",r_turb_radps", "", 1)},
        "a ragged row": {"w.csv": good.replace("\n", "\n1,2\n", 3)},
        "binary garbage": {"w.csv": bytes(range(256)) * 20},
        "latin-1 header": {"w.csv": ("caf\xe9," + good).encode("latin-1")},
        "a damaged Parquet file": {"w.parquet": b"PAR1garbagePAR1"},
    }
    cases = []
    for label, fs in files.items():
        d = mutate(doc, "wind.series", "w.parquet") if fs and "w.parquet" in fs else doc
        cases.append(Case("wind series file", label, with_files(refused_scenario, d, fs or {})))
    cases.append(Case("wind series file", "a series on --plant jsbsim", refused_on(doc, "jsbsim", {"w.csv": good})))
    cases.append(Case("wind series file", "a good series (accepted)", with_files(accepted, doc, {"w.csv": good})))
    cases.append(Case("wind series file", "extra columns, as a run's wind.csv (accepted)",
                      with_files(accepted, doc, {"w.csv": _series_text(extra=",airspeed_mps")})))
    return cases


# ---------------------------------------------------------------- coefficient files
def _aircraft_copy(tmp: Path, edit: Callable[[str], str]) -> Path:
    d = tmp / "ac" / "myuav"
    d.mkdir(parents=True)
    src = ROOT / "aircraft/ptetc_uav/coefficients.yaml"
    (d / "coefficients.yaml").write_text(edit(src.read_text().replace("name: ptetc_uav", "name: myuav")))
    shutil.copy(ROOT / "aircraft/ptetc_uav/ptetc_uav.xml", d / "myuav.xml")
    return tmp / "ac"


def refused_aircraft(edit: Callable[[str], str]) -> Callable[[Path], Plan]:
    """validate, run and `ptetc aircraft` of a damaged copy of ptetc_uav all refuse, exit 2."""
    def setup(tmp: Path) -> Plan:
        ac = str(_aircraft_copy(tmp, edit))
        path = write_yaml(tmp, mutate(S, "aircraft", "myuav"))
        return Plan([(["validate", str(path), "--aircraft-dir", ac], (2,)),
                     (["run", str(path), "--plant", "analytic", "--quiet", "--aircraft-dir", ac,
                       "--out", str(tmp / "out")], (2,)),
                     (["aircraft", "myuav", "--aircraft-dir", ac, "--out", str(tmp / "card")], (2,))],
                    check=only("ac", "s.yaml"))
    return setup


def coefficient_cases() -> list[Case]:
    rep = lambda old, new: (lambda s: s.replace(old, new, 1))  # noqa: E731
    rows = [
        ("an unknown top-level key", lambda s: s + "colour: red\n"),
        ("an unknown key in an entry (valu)", rep("m: {value: 20.64,", "m: {valu: 20.64,")),
        ("an extra key in an entry", rep("m: {value: 20.64,", "m: {value: 20.64, scale: 2,")),
        ("an unknown coefficient in aero", rep("aero:\n", "aero:\n  CL9: {value: 0.1, unit: \"1\", source: x}\n")),
        ("an unknown section", lambda s: s + "propulsion:\n  kv: {value: 1, unit: \"1\", source: x}\n"),
        ("unit of m in g", rep("unit: kg,", "unit: g,")),
        ("unit of S missing", rep("{value: 1.37, unit: m^2, source: Table 1}", "{value: 1.37, source: Table 1}")),
        ("m: .nan", rep("value: 20.64", "value: .nan")),
        ("m: -20.64", rep("value: 20.64", "value: -20.64")),
        ("m: 0", rep("value: 20.64", "value: 0")),
        ("Jx: -1.607", rep("value: 1.607", "value: -1.607")),
        ("Jxz: 10 (inertia not positive definite)", rep("value: 0.59", "value: 10")),
        ("m: '20.64' (quoted)", rep("value: 20.64", "value: '20.64'")),
        ("m: true", rep("value: 20.64", "value: true")),
        ("m: [20.64]", rep("value: 20.64", "value: [20.64]")),
        ("m: 1e13", rep("value: 20.64", "value: 1e13")),
        ("rate_convention: sideways", rep("rate_convention: per_rad_s", "rate_convention: sideways")),
        ("the mass section a list", rep("mass:\n", "mass: [1, 2]\nmass_old:\n")),
        ("an empty file", lambda s: ""),
        ("name: a list", rep("name: myuav", "name: [myuav]")),
    ]
    return [Case("coefficient file", label, refused_aircraft(edit)) for label, edit in rows]


# ---------------------------------------------------------------- ptetc aircraft
def aircraft_cases() -> list[Case]:
    rows = [(["--speed", v], f"--speed {v}") for v in ("0", "-20", "nan", "inf", "1e6", "1e308", "abc", "5000", "1e-9")]
    rows += [(["--dt", v], f"--dt {v}") for v in ("0", "-0.001", "nan", "inf", "1", "10", "1e-12", "x")]
    rows += [(["no_such_aircraft"], "an unknown aircraft"), (["../aircraft/ptetc_uav"], "a path as the name"),
             (["--rate-convention", "both"], "--rate-convention both"),
             (["--aircraft-dir", "{tmp}/nothing"], "--aircraft-dir missing")]
    cases = [Case("aircraft command", label, _aircraft_cli(argv)) for argv, label in rows]
    cases.append(Case("aircraft command", "--speed 25 --dt 0.002 (accepted)", _aircraft_cli(
        ["--speed", "25", "--dt", "0.002"], (0,))))
    return cases


def _aircraft_cli(argv, expect=(2,)):
    def setup(tmp: Path) -> Plan:
        full = ["aircraft", *[a.replace("{tmp}", str(tmp)) for a in argv], "--out", str(tmp / "card")]
        return Plan([(full, expect)], check=None if expect == (0,) else only())
    return setup


# ---------------------------------------------------------------- Parquet logs
_PARQUET: dict = {}
_ONCE = threading.Lock()        # (the shared runs below are made by the first case that needs one)


def parquet_run() -> Path:
    """One short analytic run written as Parquet (log.parquet, events.parquet), made once."""
    with _ONCE:
        return _parquet_run()


def _parquet_run() -> Path:
    if "run" not in _PARQUET:
        import tempfile
        d = Path(tempfile.mkdtemp(prefix="ptetc-hardening-parquet-"))
        path = write_yaml(d, short(PAPER, 0.3))
        subprocess.run([sys.executable, "-m", "ptetc_fdm", "run", str(path), "--plant", "analytic", "--quiet",
                        "--format", "parquet", "--out", str(d / "run")], check=True, capture_output=True)
        _PARQUET["run"] = d / "run"
    return _PARQUET["run"]


def _parquet_edit(name: str, fn) -> Callable[[Path], None]:
    def edit(run: Path) -> None:
        import pandas as pd
        p = run / name
        fn(pd.read_parquet(p)).to_parquet(p, index=False)
    return edit


def damaged_parquet(edit) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        run = tmp / "run"
        shutil.copytree(parquet_run(), run)
        edit(run)
        return Plan([(["analyze", str(run)], (2,)), (["plot", str(run), "--out", str(tmp / "fig")], (2,)),
                     (["export", str(run), "--format", "csv", "--out", str(tmp / "track.csv")], (2,))],
                    check=only("run"))
    return setup


def parquet_cases() -> list[Case]:
    def col(name, fn):
        return _parquet_edit("log.parquet", lambda df: df.assign(**{name: fn(df[name])}))
    rows = [
        ("V_mps a column of strings", col("V_mps", lambda c: c.astype(str))),
        ("t_s a column of strings", col("t_s", lambda c: c.astype(str))),
        ("uav a column of strings", col("uav", lambda c: "uav" + c.astype(str))),
        ("uav a float column 1.5", col("uav", lambda c: c + 0.5)),
        ("V_mps a column of booleans", col("V_mps", lambda c: c > 20)),
        ("V_mps all null", col("V_mps", lambda c: c.where(c < -1e9))),
        ("V_mps missing", _parquet_edit("log.parquet", lambda df: df.drop(columns=["V_mps"]))),
        ("V_mps renamed", _parquet_edit("log.parquet", lambda df: df.rename(columns={"V_mps": "V_kmh"}))),
        ("the columns reordered", _parquet_edit("log.parquet", lambda df: df[list(df.columns[::-1])])),
        ("no rows", _parquet_edit("log.parquet", lambda df: df.iloc[:0])),
        ("events channel a number", _parquet_edit("events.parquet", lambda df: df.assign(channel=1))),
        ("events t_s strings", _parquet_edit("events.parquet", lambda df: df.assign(t_s=df["t_s"].astype(str)))),
        ("log.parquet not Parquet", lambda run: (run / "log.parquet").write_bytes(b"PAR1" + bytes(300) + b"PAR1")),
        ("log.parquet truncated", lambda run: (run / "log.parquet").write_bytes(
            (run / "log.parquet").read_bytes()[:500])),
        ("log.parquet empty", lambda run: (run / "log.parquet").write_bytes(b"")),
        ("log.parquet a directory", lambda run: ((run / "log.parquet").unlink(), (run / "log.parquet").mkdir())),
    ]
    return [Case("parquet log", label, damaged_parquet(edit)) for label, edit in rows]


# ---------------------------------------------------------------- sweep files and options
def sweep_file_cases() -> list[Case]:
    base = H.sweep_doc()
    docs = [
        ("an axis path that does not exist", {**base, "axes": [{"path": "triggers.thrust_N.a_rell", "values": [0.3]}]}),
        ("an axis of a realism field out of range", {**base, "axes": [
            {"path": "network.actuators.loss", "values": [0.1, 1.5]}]}),
        ("an axis of sensor rates 0", {**base, "axes": [{"path": "sensors.attitude_deg.rate_hz", "values": [0, 100]}]}),
        ("range num 0", {**base, "axes": [{"path": "triggers.thrust_N.a_rel",
                                            "range": {"start": 0.1, "stop": 0.9, "num": 0}}]}),
        ("range with num and step", {**base, "axes": [{"path": "triggers.thrust_N.a_rel",
                                                        "range": {"start": 0.1, "stop": 0.9, "num": 3, "step": 0.1}}]}),
        ("values empty", {**base, "axes": [{"path": "triggers.thrust_N.a_rel", "values": []}]}),
        ("values strings for a number", {**base, "axes": [{"path": "triggers.thrust_N.a_rel", "values": ["a", "b"]}]}),
        ("uniform low > high", {**base, "axes": [{"path": "uavs.0.V_mps", "uniform": [21.0, 19.0]}], "samples": 2}),
        ("members.count 0", {**base, "members": {"count": 0}}),
        ("members.count -1", {**base, "members": {"count": -1}}),
        ("members.count '2'", {**base, "members": {"count": "2"}}),
        ("plants [xplane]", {**base, "plants": ["xplane"]}),
        ("triggers [often]", {**base, "triggers": ["often"]}),
        ("base missing", {**base, "base": "nowhere.yaml"}),
        ("set an unknown key", {**base, "set": {"duration_s": 0.05, "colour": "red"}}),
        ("set a wind pole inside the run", {**base, "set": {"duration_s": 0.05,
                                                             "wind": {"steady_ned_mps": ["1/(t-0.03)", 0, 0]}}}),
        ("set a turbulence seed -1", {**base, "set": {"duration_s": 0.05, "wind": {"turbulence": {"seed": -1}}}}),
        ("name '../x'", {**base, "name": "../x"}),
        ("an unknown top-level key", {**base, "colour": "red"}),
        ("seed -1", {**base, "seed": -1}),
        ("perturb a path that does not exist", {**base, "members": {"count": 2, "perturb": {"uavs.*.V": {"normal": 0.1}}}}),
        ("perturb normal -1", {**base, "members": {"count": 2, "perturb": {"uavs.*.V_mps": {"normal": -1.0}}}}),
    ]
    cases = [Case("sweep file", label, H.refused_sweep(doc)) for label, doc in docs]
    for label, text in (("an empty file", ""), ("a YAML list", "- 1\n"), ("YAML syntax error", "name: [\n")):
        cases.append(Case("sweep file", label, _raw_sweep(text)))
    return cases


def _raw_sweep(text: str) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        (tmp / "sw.yaml").write_text(text)
        return Plan([(["sweep", str(tmp / "sw.yaml"), "--out", str(tmp / "out"), "--quiet"], (2,))],
                    check=only("sw.yaml"))
    return setup


def sweep_option_cases() -> list[Case]:
    rows = [
        (["--members", "0"], "--members 0"), (["--members", "-1"], "--members -1"), (["--members", "x"], "--members x"),
        (["--plants", "xplane"], "--plants xplane"), (["--plants", ""], "--plants ''"),
        (["--law", "no_such_law"], "--law no_such_law"), (["--workers", "0"], "--workers 0"),
        (["--workers", "-2"], "--workers -2"), (["--set", "duration_s"], "--set without ="),
        (["--set", "colour=red"], "--set an unknown key"), (["--set", "dt_s=[unclosed"], "--set not YAML"),
        (["--set", "network.actuators.loss=1.5"], "--set network loss 1.5"),
        (["--set", "wind.turbulence.seed=-1"], "--set turbulence seed -1"),
        (["{tmp}/sw.yaml"], "two sweep files"),
    ]
    return [Case("sweep options", label, H.refused_sweep(extra=argv)) for argv, label in rows]


# ---------------------------------------------------------------- --out of every writing command
def out_cases() -> list[Case]:
    def run_setup(tmp: Path) -> Path:
        shutil.copytree(H.base_run(), tmp / "run")
        return tmp / "run"
    commands = {
        "run": lambda tmp: ["run", str(write_yaml(tmp, S, "short.yaml")), "--plant", "analytic", "--quiet"],
        "validate-free export acmi": lambda tmp: ["export", str(run_setup(tmp)), "--format", "acmi"],
        "export csv": lambda tmp: ["export", str(run_setup(tmp)), "--format", "csv"],
        "plot": lambda tmp: ["plot", str(run_setup(tmp))],
        "notebook": lambda tmp: ["notebook"],
        "sweep report": lambda tmp: _sweep_dir(tmp),
    }
    cases = []
    for name, make in commands.items():
        label = name.replace("validate-free ", "")
        for what, out, files in (("a symlink to a file", "link", {"victim": "precious\n", "link": "victim"}),
                                 ("a symlink to a directory", "link", {"real/.keep": "", "link": "real"}),
                                 ("under a file", "f/out", {"f": "x"}),
                                 ("a dangling symlink", "link", {"link": "nowhere"})):
            cases.append(Case("output: --out", f"{label} --out {what}", _out_case(make, out, files)))
    for name in ("compare", "ladder", "breaking", "crosscheck", "aircraft", "sweep"):
        cases.append(Case("output: --out", f"{name} --out a dangling symlink", _study_out(name)))
    return cases


def _sweep_dir(tmp: Path) -> list:
    d = tmp / "swd"
    shutil.copytree(_sweep_done(), d)
    return ["sweep", "report", str(d)]


_SWEEP: dict = {}


def _sweep_done() -> Path:
    """One finished 2-member sweep (no report), made once."""
    with _ONCE:
        return _sweep_made()


def _sweep_made() -> Path:
    if "dir" not in _SWEEP:
        import tempfile
        d = Path(tempfile.mkdtemp(prefix="ptetc-hardening-sweep-"))
        path = write_yaml(d, H.sweep_doc(), "sw.yaml")
        subprocess.run([sys.executable, "-m", "ptetc_fdm", "sweep", str(path), "--out", str(d / "sw"), "--quiet",
                        "--workers", "1", "--no-report"], check=True, capture_output=True)
        _SWEEP["dir"] = d / "sw"
    return _SWEEP["dir"]


def _out_case(make, out: str, files: dict) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        for n, data in files.items():
            p = tmp / n
            p.parent.mkdir(parents=True, exist_ok=True)
            p.symlink_to(tmp / data) if n == "link" else p.write_text(data)
        before = _snapshot(tmp)
        argv = make(tmp)
        after_setup = _snapshot(tmp)
        argv = argv + ["--out", str(tmp / out)]

        def check(tmp):
            if (tmp / "victim").exists() and (tmp / "victim").read_text() != "precious\n":
                return "the symlink's target was overwritten"
            new = sorted(set(_snapshot(tmp)) - set(after_setup) - set(before))
            return f"left behind: {new[:3]}" if new else ""
        return Plan([(argv, (2,))], check=check, cwd="")
    return setup


def _snapshot(tmp: Path) -> list:
    return [str(p.relative_to(tmp)) for p in tmp.rglob("*")]


def _study_out(name: str) -> Callable[[Path], Plan]:
    from ptetc_fdm.studies.breaking import CLAIMS
    argv = {"compare": ["compare", "{short}", "--quiet"], "ladder": ["ladder", "{short}", "--quiet"],
            "breaking": ["breaking", "{short}", "--param", "triggers.thrust_N.a_rel", "--range", "0.1", "0.9",
                         "--claim", next(iter(CLAIMS)), "--quiet"],
            "crosscheck": ["crosscheck", str(ROOT / "scenarios/crosscheck.yaml"), "--no-plots"],
            "aircraft": ["aircraft"], "sweep": ["sweep", "{tmp}/sw.yaml", "--quiet"]}[name]

    def setup(tmp: Path) -> Plan:
        write_yaml(tmp, S, "short.yaml")
        write_yaml(tmp, H.sweep_doc(), "sw.yaml")
        (tmp / "link").symlink_to(tmp / "nowhere")
        full = [a.replace("{short}", str(tmp / "short.yaml")).replace("{tmp}", str(tmp)) for a in argv]
        return Plan([(full + ["--out", str(tmp / "link")], (2,))], check=only("sw.yaml", "link"))
    return setup


# ---------------------------------------------------------------- --quiet
def quiet_cases() -> list[Case]:
    """Each command with --quiet that succeeds prints nothing at all (stdout and stderr)."""
    from ptetc_fdm.studies.breaking import CLAIMS
    rows = {
        "run": ["run", "{short}", "--plant", "analytic", "--out", "{tmp}/o"],
        "compare": ["compare", "{short}", "--plants", "analytic", "--jobs", "1", "--out", "{tmp}/o"],
        "ladder": ["ladder", "{short}", "--plants", "analytic", "--runs", "relative", "--jobs", "1", "--out", "{tmp}/o"],
        "breaking": ["breaking", "{short}", "--param", "triggers.thrust_N.a_rel", "--range", "0.3", "0.6",
                     "--claim", next(iter(CLAIMS)), "--plant", "analytic", "--tol", "0.2", "--out", "{tmp}/o"],
        "sweep": ["sweep", "{tmp}/sw.yaml", "--workers", "1", "--out", "{tmp}/o"],
        "crosscheck": ["crosscheck", "{tmp}/cross.yaml", "--no-plots", "--out", "{tmp}/o"],
        "aircraft": ["aircraft", "--speed", "25", "--out", "{tmp}/o"],
        "export": ["export", "{run}", "--format", "csv", "--out", "{tmp}/track.csv"],
    }
    return [Case("quiet", f"{name} --quiet prints nothing", _quiet_case(argv)) for name, argv in rows.items()]


def _quiet_case(argv) -> Callable[[Path], Plan]:
    def setup(tmp: Path) -> Plan:
        write_yaml(tmp, short(PAPER, 0.02), "short.yaml")
        write_yaml(tmp, H.sweep_doc(), "sw.yaml")
        write_yaml(tmp, short(H.CROSS, 0.05), "cross.yaml")
        run = tmp / "run"
        if "{run}" in argv:
            shutil.copytree(H.base_run(), run)
        full = [a.replace("{short}", str(tmp / "short.yaml")).replace("{tmp}", str(tmp)).replace("{run}", str(run))
                for a in argv] + ["--quiet"]
        return Plan([(full, (0,))], silent=True)
    return setup


def realism_cases() -> list[Case]:
    return (sensors_cases() + network_cases() + mismatch_cases() + actuators_cases() + wind_cases()
            + turbulence_cases() + series_cases() + coefficient_cases() + aircraft_cases() + parquet_cases()
            + sweep_file_cases() + sweep_option_cases() + out_cases() + quiet_cases())
