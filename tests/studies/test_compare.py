"""`ptetc compare`: eight runs in parallel, the report's tables against the runs' own
summaries, the claims, and failures recorded without stopping the others."""

import csv
import json
import os
import re
from pathlib import Path

import pytest

from ptetc_fdm.studies import compare as C
from ptetc_fdm.sim import runner
from ptetc_fdm.analysis.summary import summarize
from ptetc_fdm.cli import main
from tests.analysis.test_summary import short_scenario


@pytest.fixture(scope="module")
def full(tmp_path_factory):
    """The paper scenario, 1 s, both plants, two processes (the CLI)."""
    tmp = tmp_path_factory.mktemp("compare")
    scen = short_scenario(tmp, "paper.yaml", 1.0, figures=False)      # (the compare's own figures are drawn)
    out = tmp / "cmp"
    assert main(["compare", str(scen), "--out", str(out), "--quiet"]) == 0
    return out


def _table(md: str, heading: str) -> list[list[str]]:
    """The rows of the first markdown table after a heading ('|' escaped as '\\|' kept inside)."""
    part = md.split(heading, 1)[1]
    rows = []
    for line in part.splitlines():
        if line.startswith("|"):
            cells = [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line)[1:-1]]
            rows.append(cells)
        elif rows:
            break
    return rows[2:]  # header and rule


def test_every_run_has_its_own_directory(full):
    for spec in C.plan():
        d = full / spec.name
        for name in ("log.csv", "events.csv", "meta.json", "summary.json"):
            assert (d / name).is_file(), (spec.name, name)
        meta = json.loads((d / "meta.json").read_text())
        assert (meta["plant"], meta["controller"], meta["trigger"]) == (spec.plant, spec.law, spec.trigger)
        assert meta["completed"]
        # the summaries the report used are the logs' (ptetc analyze reproduces them)
        assert summarize(d) == json.loads((d / "summary.json").read_text())
    assert len(C.plan()) == 8


def test_claims_without_their_runs_read_no_data(full):
    assert [s.name for s in C.plan(("analytic",), ("relative", "baseline"))] == \
        ["analytic-ptetc-relative", "analytic-baseline-periodic"]
    some = C.load_summaries(C.results_from_dirs(full, ("analytic",), ("relative", "periodic")))
    verdicts = {c["claim"]: c["verdict"] for c in C.evaluate_claims(some, "analytic")}
    assert verdicts["fewer events than static (fixed) triggering"] == "no data"
    assert verdicts["within the bands where the comparison controller [52] is not (Fig. 3)"] == "no data"
    assert verdicts["fewer events than periodic triggering"] != "no data"


def test_table3_matches_the_runs(full):
    md = (full / "report.md").read_text()
    rows = _table(md, "## Events (Table 3 analogue)")
    assert len(rows) == 8
    for row in rows:
        plant, label = row[0], row[1]
        law, trig = ("baseline", "periodic") if label.startswith("baseline") else \
            ("ptetc", next(t for t, n in C.TRIGGER_NAMES.items() if n == label))
        s = json.loads((full / f"{plant}-{law}-{trig}" / "summary.json").read_text())
        for i, u in enumerate(s["uavs"]):
            t, d = (int(x.replace(",", "")) for x in row[2 + i].split(" / "))
            assert (t, d) == (u["events"]["thrust"]["count"], u["events"]["surfaces"]["count"])
        paper = row[-1]
        if law == "ptetc":
            assert paper == "{:,} / {:,}".format(*C.PAPER_TABLE3[trig])
        else:
            assert paper == "-"
    # periodic sends every step: 1000 steps
    assert rows[0][2] == "1,000 / 1,000"


def test_tracking_and_effort_tables_match_the_runs(full):
    md = (full / "report.md").read_text()
    track = _table(md, "## Tracking and constraints")
    effort = _table(md, "## Control effort")
    assert len(track) == len(effort) == 8 * 3
    for row, erow in zip(track, effort):
        s = json.loads((full / row[0] / "summary.json").read_text())
        u = s["uavs"][int(row[1]) - 1]
        assert float(row[2]) == pytest.approx(u["tracking"]["V"]["settling_time_s"], abs=5e-4)
        att = max(u["tracking"][n]["settling_time_s"] for n in ("phi", "theta", "psi"))
        assert float(row[3]) == pytest.approx(att, abs=5e-4)
        assert int(row[8].replace(",", "")) == sum(c["violations"] for c in u["constraints"].values())
        assert float(row[9]) == pytest.approx(u["constraints"]["V"]["worst_margin"], rel=1e-2)
        assert erow[0] == row[0] and erow[1] == row[1]
        assert float(erow[2]) == pytest.approx(u["effort"]["thrust_Ns"] / 1e3, rel=1e-3)
        assert float(erow[3]) == pytest.approx(u["effort"]["surfaces_deg_s"], rel=1e-3)
        assert float(erow[5]) == pytest.approx(u["peaks"]["surface_held_deg"], rel=1e-3)


def test_report_csv_has_one_row_per_run_and_uav(full):
    with open(full / "report.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 8 * 3
    for row in rows:
        s = json.loads((full / row["run"] / "summary.json").read_text())
        u = s["uavs"][int(row["uav"]) - 1]
        assert int(row["thrust_events"]) == u["events"]["thrust"]["count"]
        assert float(row["int_abs_T_Ns"]) == u["effort"]["thrust_Ns"]
        assert float(row["phi_worst_margin_deg"]) == u["constraints"]["phi"]["worst_margin"]


def test_claims_table_and_baseline_statement(full):
    md = (full / "report.md").read_text()
    report = json.loads((full / "report.json").read_text())
    claims = _table(md, "## The paper's claims")
    names = [r[0] for r in claims]
    assert names[:6] == ["consensus within 0.6 s", "states within their bands",
                         "fewer events than periodic triggering", "fewer events than static (fixed) triggering",
                         "no Zeno behaviour", "all signals bounded"]
    for plant in C.PLANTS:
        verdicts = {c["claim"]: c["verdict"] for c in report["claims"][plant]}
        assert verdicts["fewer events than periodic triggering"] == "holds"
        assert verdicts["no Zeno behaviour"].startswith("holds")
        assert verdicts["states within their bands"] == "holds"
        assert not any(v == "no data" for v in verdicts.values())
    # the Table 2 start: neither controller leaves a band, and the report says so plainly
    assert "the baseline does not leave any band" in md
    assert md.count("**the baseline does not leave any band**") == 2
    for _, rel in [(None, f) for f in report["figures"]]:
        assert (full / rel).is_file()
    assert {"figures/fig3_states_analytic.png", "figures/fig5_events_jsbsim.png",
            "figures/plants_states.png"} <= set(report["figures"])


def test_stopped_and_failed_runs_are_recorded_and_the_others_go_on(tmp_path, monkeypatch):
    """Funnel start with stop_on_band_exit: the baseline leaves its speed band and stops;
    one run fails for another reason; the report records both and still has the rest."""
    scen = short_scenario(tmp_path, "funnel.yaml", 0.4, stop_on_band_exit="true")
    real_run = runner.run

    def flaky(setup, out, progress=False, **kw):
        if Path(out).name == "analytic-ptetc-fixed":
            raise RuntimeError("disk full (test)")
        return real_run(setup, out, progress, **kw)

    monkeypatch.setattr(runner, "run", flaky)
    stale = tmp_path / "cmp" / "analytic-ptetc-fixed"       # left by an earlier comparison
    stale.mkdir(parents=True)
    (stale / "summary.json").write_text("{}")
    report = C.compare(scen, tmp_path / "cmp", jobs=1, plants=("analytic",), progress=False)
    assert not (stale / "summary.json").exists()
    status = {r["name"]: r["status"] for r in report["runs"]}
    assert status == {"analytic-ptetc-periodic": "completed", "analytic-ptetc-fixed": "failed",
                      "analytic-ptetc-relative": "completed", "analytic-baseline-periodic": "stopped"}
    md = (tmp_path / "cmp" / "report.md").read_text()
    assert "disk full (test)" in md and "left its band" in md and "no summary" not in md
    verdicts = {c["claim"]: c["verdict"] for c in report["claims"]["analytic"]}
    assert verdicts["fewer events than static (fixed) triggering"] == "no data"
    assert verdicts["fewer events than periodic triggering"] == "holds"
    assert verdicts["states within their bands"] == "holds"
    assert verdicts["within the bands where the comparison controller [52] is not (Fig. 3)"] == "holds"
    assert "**the baseline leaves a band**" in md
    # --report-only rebuilds the same report from the directories
    again = C.compare(scen, tmp_path / "cmp", plants=("analytic",), report_only=True)
    assert [c["verdict"] for c in again["claims"]["analytic"]] == \
        [c["verdict"] for c in report["claims"]["analytic"]]
    assert [c["measured"] for c in again["claims"]["analytic"]][:3] == \
        [c["measured"] for c in report["claims"]["analytic"]][:3]
    # --resume keeps the finished runs and runs only the failed one
    monkeypatch.setattr(runner, "run", real_run)
    res = C.run_all(scen, tmp_path / "cmp", jobs=1, plants=("analytic",), progress=False, resume=True)
    assert [r["status"] for r in res] == ["completed", "completed", "completed", "stopped"]
    assert sum("kept from an earlier run" in r["message"] for r in res) == 3


def test_bad_input_to_compare(tmp_path, capsys):
    assert main(["compare", "scenarios/crosscheck.yaml", "--out", str(tmp_path)]) == 2
    assert main(["compare", "scenarios/paper.yaml", "--plants", "xplane", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("ptetc: error:") == 2


# ---------------------------------------------------------------- faults
def test_a_killed_worker_fails_only_its_own_run(tmp_path, monkeypatch):
    """SIGKILL from inside a run: that run is retried once in a fresh process, fails if
    killed again; the runs beside it are neither failed nor run twice."""
    from tests.studies import workers

    monkeypatch.setattr(C, "run_one", workers.killing)
    out = tmp_path / "cmp"
    res = C.run_all(short_scenario(tmp_path, "paper.yaml", 0.2), out, jobs=2, plants=("analytic",),
                    progress=False)
    assert {r["name"]: (r["status"], r["message"]) for r in res} == {
        "analytic-ptetc-periodic": ("completed", "attempt 1"),
        "analytic-ptetc-fixed": ("failed", "worker process died (killed by SIGKILL) twice"),
        "analytic-ptetc-relative": ("completed", "attempt 2 (retried: the first worker process died)"),
        "analytic-baseline-periodic": ("completed", "attempt 1")}
    assert {p.name: p.read_text() for p in out.glob("*.attempts")} == {
        "analytic-ptetc-periodic.attempts": "1", "analytic-ptetc-fixed.attempts": "2",
        "analytic-ptetc-relative.attempts": "2", "analytic-baseline-periodic.attempts": "1"}


def test_ctrl_c_terminates_the_workers_and_reports_what_finished(tmp_path, monkeypatch, capsys):
    """Ctrl-C (a KeyboardInterrupt in the parent while it waits, the periodic run done and
    two workers hanging): workers terminated, the rest 'not run', the report written, exit 130."""
    from tests.studies import workers

    out = tmp_path / "cmp"
    real_wait = C.wait
    calls = []

    def interrupted_wait(conns):
        calls.append(len(conns))
        if len(calls) == 2:
            while len(list(out.glob("*.pid"))) < 2:      # both hanging workers are running
                real_wait(conns, timeout=0.05)
            raise KeyboardInterrupt
        return real_wait(conns)

    monkeypatch.setattr(C, "run_one", workers.hanging)
    monkeypatch.setattr(C, "wait", interrupted_wait)
    scen = short_scenario(tmp_path, "paper.yaml", 0.2)
    assert main(["compare", str(scen), "--out", str(out), "--plants", "analytic", "--quiet"]) == 130
    err = capsys.readouterr().err
    assert err.startswith("ptetc: interrupted; the report covers the finished runs (not run: ")
    report = json.loads((out / "report.json").read_text())
    assert {r["name"]: r["status"] for r in report["runs"]} == {
        "analytic-ptetc-periodic": "completed", "analytic-ptetc-fixed": "not run",
        "analytic-ptetc-relative": "not run", "analytic-baseline-periodic": "not run"}
    pids = [int(p.read_text()) for p in out.glob("*.pid")]
    assert len(pids) == 2
    for pid in pids:
        with pytest.raises(ProcessLookupError):      # terminated and reaped
            os.kill(pid, 0)
    assert "| not run |" in (out / "report.md").read_text()


def test_ctrl_c_in_this_process_stops_the_comparison(tmp_path, monkeypatch):
    """--jobs 1: a run that catches Ctrl-C and stops cleanly is kept; the next ones are not run."""
    from tests.studies import workers

    monkeypatch.setattr(C, "run_one", workers.interrupted_here)
    res = C.run_all(short_scenario(tmp_path, "paper.yaml", 0.2), tmp_path / "cmp", jobs=1,
                    plants=("analytic",), progress=False)
    assert [r["status"] for r in res] == ["completed", "stopped", "not run", "not run"]


def test_resume_reruns_damaged_and_incomplete_directories(tmp_path, monkeypatch):
    """--resume: a corrupt meta.json or summary.json, or none (a killed run): run again;
    the sound directory kept. The report over damaged directories: one note each."""
    from ptetc_fdm.analysis import plots

    monkeypatch.setattr(plots, "plot_run_dir", lambda run, out=None, data=None: [])    # each run's own figures
    scen = short_scenario(tmp_path, "paper.yaml", 0.2)
    out = tmp_path / "cmp"
    C.run_all(scen, out, jobs=1, plants=("analytic",), progress=False)
    (out / "analytic-ptetc-periodic" / "meta.json").write_text('{"scenario": "paper", "plant": ')
    (out / "analytic-ptetc-fixed" / "summary.json").write_text("[]")
    (out / "analytic-ptetc-relative" / "meta.json").unlink()          # as if killed
    kept = (out / "analytic-baseline-periodic" / "log.csv").stat().st_mtime_ns
    res = C.run_all(scen, out, jobs=1, plants=("analytic",), progress=False, resume=True)
    assert [r["status"] for r in res] == ["completed"] * 4
    assert [("kept from an earlier run" in r["message"]) for r in res] == [False, False, False, True]
    assert (out / "analytic-baseline-periodic" / "log.csv").stat().st_mtime_ns == kept
    for r in res:
        assert summarize(r["dir"]) == json.loads((Path(r["dir"]) / "summary.json").read_text())
    # the report of damaged directories: each one line in the runs table, never a traceback
    (out / "analytic-ptetc-fixed" / "meta.json").write_text("null")
    (out / "analytic-ptetc-relative" / "summary.json").write_text("{")
    report = C.compare(scen, out, plants=("analytic",), report_only=True)
    runs = {r["name"]: r for r in report["runs"]}
    assert runs["analytic-ptetc-fixed"]["status"] == "failed"
    assert "a JSON null where an object belongs" in runs["analytic-ptetc-fixed"]["message"]
    assert "recomputed from the logs" in runs["analytic-ptetc-relative"]["message"]


def test_resume_reruns_an_interrupted_run(tmp_path, monkeypatch):
    """--resume: a run whose meta.json says it was interrupted (Ctrl-C, SIGTERM) or failed is
    not done; a stopped one (band exit) is."""
    from ptetc_fdm.analysis import plots

    monkeypatch.setattr(plots, "plot_run_dir", lambda run, out=None, data=None: [])
    scen = short_scenario(tmp_path, "paper.yaml", 0.2)
    out = tmp_path / "cmp"
    C.run_all(scen, out, jobs=1, plants=("analytic",), progress=False)
    for name, status in (("analytic-ptetc-periodic", "interrupted"), ("analytic-ptetc-fixed", "failed"),
                         ("analytic-ptetc-relative", "stopped")):
        meta_path = out / name / "meta.json"
        meta = json.loads(meta_path.read_text())
        meta_path.write_text(json.dumps({**meta, "status": status, "completed": False}))
    res = C.run_all(scen, out, jobs=1, plants=("analytic",), progress=False, resume=True)
    assert [("kept from an earlier run" in r["message"]) for r in res] == [False, False, True, True]
