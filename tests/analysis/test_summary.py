"""Summaries from the logs alone: `ptetc analyze` reproduces summary.json exactly (complete,
stopped and baseline runs), the definitions by hand, and `ptetc plot`."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ptetc_fdm.analysis import summary as A
from ptetc_fdm.cli import main

ROOT = Path(__file__).resolve().parents[2]


def short_scenario(tmp: Path, source: str, seconds: float, figures: bool = True, **replace) -> Path:
    """A copy of a scenario file with another duration (and other top-level lines replaced);
    ``figures`` false: its runs draw no figures (where a test does not look at them)."""
    text = (ROOT / "scenarios" / source).read_text()
    text = re.sub(r"(?m)^duration_s:.*$", f"duration_s: {seconds}", text)
    if not figures:
        text, n = re.subn(r"(?m)^analysis:[ \t]*$", "analysis:\n  figures: false", text)
        text += "" if n else "\nanalysis:\n  figures: false\n"
    for key, value in replace.items():
        if re.search(rf"(?m)^{key}:", text):
            text = re.sub(rf"(?m)^{key}:.*$", f"{key}: {value}", text)
        else:
            text += f"\n{key}: {value}\n"
    path = tmp / f"{Path(source).stem}-{seconds:g}s.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Four small runs: prescribed-time (relative), baseline, a stopped run, log_every 3."""
    tmp = tmp_path_factory.mktemp("runs")
    paper = short_scenario(tmp, "paper.yaml", 0.3, figures=False)
    stop = short_scenario(tmp, "funnel.yaml", 0.3, figures=False, stop_on_band_exit="true")
    every = short_scenario(tmp, "paper.yaml", 0.2, figures=False, log_every=3)
    out = {}
    for name, args, rc in (("ptetc", [str(paper), "--plant", "analytic"], 0),
                           ("baseline", [str(paper), "--plant", "analytic", "--controller", "baseline"], 0),
                           ("stopped", [str(stop), "--controller", "baseline"], 1),
                           ("every", [str(every), "--plant", "analytic", "--trigger", "fixed"], 0)):
        d = tmp / name
        assert main(["run", *args, "--out", str(d), "--quiet"]) == rc
        out[name] = d
    return out


@pytest.mark.parametrize("name", ["ptetc", "baseline", "stopped", "every"])
def test_analyze_reproduces_summary_json_exactly(runs, name, capsys):
    d = runs[name]
    written = json.loads((d / "summary.json").read_text())
    assert A.summarize(d) == written
    assert A.summarize(d / "log.csv") == written
    assert main(["analyze", str(d), "--check"]) == 0
    out = capsys.readouterr().out
    assert "summary.json: identical" in out and "UAV" in out
    assert main(["analyze", str(d / "log.csv"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == written


def test_stopped_run_is_summarized_up_to_the_stop(runs):
    s = json.loads((runs["stopped"] / "summary.json").read_text())
    assert s["completed"] is False and "left its band" in s["stop_reason"]
    assert s["controller"] == "baseline" and s["trigger"] == "periodic"
    assert s["t_end_s"] < 0.3
    assert s["team"]["violations"] >= 1
    viol = [c for u in s["uavs"] for c in u["constraints"].values() if c["violations"]]
    assert viol and all(c["worst_margin"] <= 0 and c["first_violation_s"] <= s["t_end_s"] for c in viol)
    # baseline: the transformation's signals are NaN in the log, None in the summary
    assert all(v is None for u in s["uavs"] for v in u["final_adaptive"].values())
    log = pd.read_csv(runs["stopped"] / "log.csv")
    assert log["Phi_v_spm"].isna().all() and log["T_cmd_N"].iloc[:-3].notna().all()


def test_summary_has_no_nan_and_round_trips(runs):
    for d in runs.values():
        text = (d / "summary.json").read_text()
        assert "NaN" not in text and "Infinity" not in text


def test_summary_numbers_by_hand(runs):
    d = runs["every"]
    s = A.summarize(d)
    log = pd.read_csv(d / "log.csv")
    ev = pd.read_csv(d / "events.csv")
    meta = json.loads((d / "meta.json").read_text())
    assert meta["log_every"] == 3 and s["log_every"] == 3
    u1 = log[log["uav"] == 1]
    # events: counted from events.csv
    assert s["uavs"][0]["events"]["thrust"]["count"] == int(((ev.uav == 1) & (ev.channel == "thrust")).sum())
    # effort: each logged row held until the next, the last for dt * log_every (completed run)
    t = u1["t_s"].to_numpy()
    w = np.append(np.diff(t), meta["dt_s"] * 3)
    assert s["uavs"][0]["effort"]["thrust_Ns"] == pytest.approx(np.sum(np.abs(u1["Tx_held_N"]) * w), rel=1e-12)
    surf = sum(np.sum(np.abs(u1[c]) * w) for c in ("da_held_rad", "de_held_rad", "dr_held_rad")) * 180 / np.pi
    assert s["uavs"][0]["effort"]["surfaces_deg_s"] == pytest.approx(surf, rel=1e-12)
    # tracking and constraints
    err = (u1["theta_rad"] - u1["theta_d_rad"]).to_numpy() * 180 / np.pi
    assert s["uavs"][0]["tracking"]["theta"]["max_abs_error"] == pytest.approx(np.abs(err).max())
    m = np.minimum(u1["V_mps"] - u1["V_lo_mps"], u1["V_hi_mps"] - u1["V_mps"])
    assert s["uavs"][0]["constraints"]["V"]["worst_margin"] == pytest.approx(m.min())
    assert s["team"]["events"]["surfaces"] == int((ev.channel == "surfaces").sum())


def test_settling_and_gap_definitions():
    t = np.arange(6) * 0.1
    assert A.settling_time(t, np.array([2.0, 1.0, 0.2, 0.6, 0.1, 0.0]), 0.5) == pytest.approx(0.4)
    assert A.settling_time(t, np.zeros(6), 0.5) == 0.0
    assert A.settling_time(t, np.array([0, 0, 0, 0, 0, 1.0]), 0.5) is None
    assert A.settling_time(t, np.array([0, 0, np.nan, 0, 0, 0.0]), 0.5) == pytest.approx(0.3)
    st = A.inter_event_stats(np.array([0.0, 0.001, 0.002, 0.010]), dt=0.001)
    assert st["min_inter_event_s"] == pytest.approx(0.001)
    assert st["one_step_share"] == pytest.approx(2 / 3)
    assert A.inter_event_stats(np.array([0.5]))["min_inter_event_s"] is None
    assert A.clean({"a": float("nan"), "b": (np.float64(1.5), np.int64(2)), "c": np.inf}) == \
        {"a": None, "b": [1.5, 2], "c": None}


def test_a_run_without_meta_json_is_incomplete(runs, tmp_path, capsys):
    """A killed run (log.csv and events.csv, no meta.json) is never summarized as a run."""
    d = tmp_path / "killed"
    d.mkdir()
    for name in ("log.csv", "events.csv"):
        shutil.copy(runs["ptetc"] / name, d / name)
    assert main(["analyze", str(d)]) == 2
    assert main(["plot", str(d / "log.csv")]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.splitlines() == [f"ptetc: error: {d}: incomplete run (no meta.json): killed or still running?"] * 2


def test_options_override_meta_json(runs, capsys):
    tight = A.summarize(runs["ptetc"], settle_bands={"deg": 0.001}, prescribed_time_s=0.1)
    assert tight["settle_bands"] == {"m/s": 0.5, "deg": 0.001}
    assert tight["uavs"][1]["tracking"]["phi"]["max_abs_error_after_Tc"] is not None
    assert main(["analyze", str(runs["ptetc"]), "--tc", "0.1", "--check"]) == 1
    assert "summary.json: differs" in capsys.readouterr().out


def test_analyze_bad_path_is_one_line_error(tmp_path, capsys):
    assert main(["analyze", str(tmp_path / "nowhere")]) == 2
    assert main(["analyze", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("ptetc: error:") == 2


def test_plot_one_run_and_an_overlay(runs, tmp_path, capsys):
    assert main(["plot", str(runs["ptetc"]), "--out", str(tmp_path / "one")]) == 0
    files = sorted(p.name for p in (tmp_path / "one").glob("*.png"))
    assert files == sorted(["states_bands.png", "tracking_errors.png", "inter_event_times.png",
                            "event_counts.png", "trajectory_3d.png", "ground_track.png"])
    assert main(["plot", str(runs["ptetc"]), str(runs["baseline"] / "log.csv"),
                 "--out", str(tmp_path / "two")]) == 0
    assert len(list((tmp_path / "two").glob("*.png"))) == 6
    assert main(["plot", str(runs["ptetc"]), str(runs["baseline"]), "--labels", "a"]) == 2
    assert main(["plot", str(tmp_path)]) == 2


def test_overlay_labels_say_what_differs():
    from ptetc_fdm.analysis.plots import run_labels
    metas = [{"plant": "analytic", "controller": "ptetc", "trigger": "relative"},
             {"plant": "jsbsim", "controller": "ptetc", "trigger": "relative"}]
    assert run_labels(metas, ["a", "b"]) == ["analytic", "jsbsim"]
    metas[1]["plant"] = "analytic"
    assert run_labels(metas, ["a", "b"]) == ["a", "b"]
    metas[1]["trigger"] = "fixed"
    assert run_labels(metas, ["a", "b"]) == ["relative", "fixed"]


def test_plots_have_units_on_every_axis(runs, tmp_path, monkeypatch):
    import matplotlib.pyplot as plt

    from ptetc_fdm.analysis import plots
    seen = []
    real_close = plt.close

    def spy(fig=None):
        if fig is not None and hasattr(fig, "axes"):
            seen.append(fig)
        return None

    monkeypatch.setattr(plots.plt, "close", spy)
    monkeypatch.setattr("os.cpu_count", lambda: 1)     # every figure drawn here (none in a child)
    plots.plot_runs([runs["ptetc"], runs["baseline"]], tmp_path)
    assert len(seen) == 6
    for fig in seen:
        for ax in fig.axes:
            assert re.search(r"\[.+\]", ax.get_ylabel()), ax.get_ylabel()
            xl = ax.get_xlabel()
            assert re.search(r"\[.+\]", xl) or xl == "UAV and channel", xl
        real_close(fig)
