"""`make results`: the regions of the docs rendered from real (short) runs, the region
markers, and the committed docs' regions well-formed."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.scenario import schema
from ptetc_fdm.studies import compare as C
from ptetc_fdm.studies import crosscheck as X
from ptetc_fdm.studies import results as R
from tests.analysis.test_summary import short_scenario

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    """A results directory with the analytic half of a 0.2 s paper comparison and a
    0.2 s cross-check (the layout make results writes)."""
    tmp = tmp_path_factory.mktemp("results")
    out = tmp / "results"
    C.compare(short_scenario(tmp, "paper.yaml", 0.2, figures=False), out / "paper-matched", jobs=1,
              plants=("analytic",), progress=False)
    X.crosscheck(schema.load(short_scenario(tmp, "crosscheck.yaml", 0.2)), out / "crosscheck-matched",
                 plot=False)
    return out


def _rows(md: str) -> list[list[str]]:
    return [[c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
            for line in md.splitlines() if line.startswith("|")][2:]


def test_collect_reads_the_run_directories(out):
    data = R.collect(out)
    run = data["runs"]["paper-matched/analytic-ptetc-relative"]
    assert run["status"] == "completed"
    assert run["summary"] == json.loads((out / "paper-matched" / "analytic-ptetc-relative"
                                         / "summary.json").read_text())
    assert data["runs"]["paper-standard/jsbsim-ptetc-relative"]["status"] == "missing"
    assert data["provenance"]["numpy"] == np.__version__
    assert set(data["claims"]) == {"paper-matched"}
    json.dumps(data)


def test_paper_table_cells_are_the_summaries(out):
    data = R.collect(out)
    rows = _rows(R.region_paper_table(data))
    assert len(rows) == 9
    for row in rows[:3]:
        s = data["runs"][f"paper-matched/analytic-ptetc-{row[1]}"]["summary"]
        u = [x["events"] for x in s["uavs"]]
        assert row[0] == "analytic"
        assert (row[2], row[3]) == (f"{u[0]['thrust']['count']:,}", f"{u[0]['surfaces']['count']:,}")
        assert row[4] == f"{u[1]['thrust']['count']:,} / {u[1]['surfaces']['count']:,}"
        assert row[7] == f"{s['team']['violations']:,}"
        assert row[8] == f"{s['team']['settling_time_s']:.3f}"
    assert rows[0][2] == "200"                       # periodic: every step of 0.2 s
    assert all(c == "-" for row in rows[3:] for c in row[2:])   # JSBSim not run here
    assert "chaotic" in R.region_paper_table(data)


def test_crosscheck_line_is_the_report(out):
    data = R.collect(out)
    rep = data["crosscheck"]["matched"]
    line = R.region_crosscheck_matched(data)
    worst_q = max(u["states"]["q_radps"]["delta_pct"] for u in rep["uavs"])
    assert f"q {worst_q:.2g}," in line
    assert ("PASS" in line) == rep["pass"]
    assert R.region_crosscheck_standard(data) == "no data"


def test_fill_rewrites_only_the_regions(out, tmp_path):
    data = R.collect(out)
    doc = tmp_path / "doc.md"
    prose = "Hand-written prose.\n\n"
    doc.write_text(prose + "<!-- results:begin paper-table -->\nstale 892 / 3,541\n<!-- results:end paper-table -->\n"
                   "\nMore prose.\n<!-- results:begin provenance -->\n<!-- results:end provenance -->\n")
    assert R.update_docs(data, [doc]) == [str(doc)]
    text = doc.read_text()
    assert text.startswith(prose) and "\nMore prose.\n" in text and "stale" not in text
    assert R.region_paper_table(data) in text
    assert data["provenance"]["git_commit"] is None or data["provenance"]["git_commit"][:10] in text
    assert R.update_docs(data, [doc]) == []          # idempotent
    assert doc.read_text() == text


@pytest.mark.parametrize("text, what", [
    ("<!-- results:begin nonsense -->\n<!-- results:end nonsense -->", "unknown region"),
    ("<!-- results:begin paper-table -->\n", "not closed"),
    ("<!-- results:begin paper-table -->\n<!-- results:begin provenance -->\n"
     "<!-- results:end provenance -->\n<!-- results:end paper-table -->", "not closed"),
    ("<!-- results:begin paper-table -->\n<!-- results:end provenance -->", "closes region"),
    ("text\n<!-- results:end paper-table -->", "without its begin"),
])
def test_malformed_regions_are_refused(text, what):
    with pytest.raises(ConfigError, match=what):
        R.find_regions(text, "doc.md")


def test_bad_region_is_one_line_and_exit_2(tmp_path, capsys):
    doc = tmp_path / "doc.md"
    doc.write_text("<!-- results:begin nonsense -->\n<!-- results:end nonsense -->\n")
    assert R.main(["--render-only", "--out", str(tmp_path), str(doc)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"ptetc: error: {doc}: results:begin nonsense: unknown region")
    assert R.main(["--render-only", "--out", str(tmp_path), str(tmp_path / "none.md")]) == 2


def test_committed_docs_regions_are_well_formed():
    names = set()
    for f in DOCS:
        names |= {name for name, _, _ in R.find_regions(f.read_text(), str(f))}
    assert names == set(R.REGIONS), f"regions in no doc: {set(R.REGIONS) - names}"


def test_elevator_zigzag(tmp_path):
    """Found where the step-to-step change starts alternating to the end (about a
    non-zero trim, too); None when it does not last min_steps."""
    import pandas as pd

    k = np.arange(400)
    de = 0.1 + np.where(k < 250, 0.001 * k, 0.25 + 0.002 * (1 + k / 100) * (-1.0) ** k)
    cols = {"t_s": k * 1e-3, "uav": 2, "V_mps": 50 + k * 0.01, "theta_rad": 0.01, "theta_d_rad": 0.0,
            "de_held_rad": de}
    pd.DataFrame(cols).to_csv(tmp_path / "log.csv", index=False)
    a = R.elevator_zigzag(tmp_path, 2)
    assert a["t_s"] == pytest.approx(0.249) and a["V_mps"] == pytest.approx(52.49)
    k1 = 249 + int(np.argmax(np.abs(np.degrees(np.diff(de[249:]))) > 0.5))
    assert k1 > 249
    a = R.elevator_zigzag(tmp_path, 2, visible_deg=0.5)
    assert a["visible_t_s"] == pytest.approx(k1 * 1e-3)
    assert a["visible_deg"] == pytest.approx(np.degrees(de[k1:k1 + 4]).tolist())
    assert a["last_step_deg"] == pytest.approx(abs(np.degrees(de[-1] - de[-2])))
    assert a["final_pitch_error_deg"] == pytest.approx(np.degrees(0.01))
    assert R.elevator_zigzag(tmp_path, 2, min_steps=200) is None


def test_as_written_changes_tf_and_the_cap_only():
    scen = schema.load(ROOT / "scenarios" / "paper.yaml")
    w = R.as_written(scen)
    assert (w.controller.constants.Tf_s, w.controller.gain_cap) == (1.0, 0.0)
    a, b = scen.model_dump(), w.model_dump()
    a["controller"]["constants"]["Tf_s"] = 1.0
    a["controller"]["gain_cap"] = 0.0
    assert a == b


def test_a_refused_run_keeps_its_reason_in_the_compare_report(tmp_path, monkeypatch):
    """make results writes each compare group's report from its runs' results: the baseline,
    refused before it writes anything (it takes no broadcast), is 'failed' with the refusal."""
    scen = short_scenario(tmp_path, "paper.yaml", 0.05, figures=False,
                          network="{broadcast: {rate_hz: 100, latency_s: 0.005}}")
    plants = ("analytic",)
    monkeypatch.setattr(R, "GROUPS", {"net": (scen.name, None, plants)})
    monkeypatch.setattr(R, "tasks", lambda scenarios, out: [
        (C.run_one, (str(scen), spec, str(out / "net" / spec.name), None)) for spec in C.plan(plants)])
    monkeypatch.setattr(R, "run_sweeps", lambda *a: None)
    R.run_everything(tmp_path, tmp_path / "out", jobs=2)
    md = (tmp_path / "out" / "net" / "report.md").read_text()
    line = next(x for x in md.splitlines() if x.startswith("| [analytic-baseline-periodic]"))
    assert "failed" in line and "the baseline does not receive its neighbours through the network" in line
    assert "not a run directory" not in line and "no summary" not in line
