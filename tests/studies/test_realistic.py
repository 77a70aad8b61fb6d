"""The realistic scenario's study: limits read from the log, seeds, the table."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_actuators
from ptetc_fdm.studies import realistic as R
from ptetc_fdm.studies.actuators import APPLIED

ACT = load_actuators(coefficient_file("ptetc_uav_actuated"))


def _log(values):
    """A two-UAV log whose applied columns take ``values`` (rows x 4) for each UAV."""
    rows = []
    for uav in (1, 2):
        for k, v in enumerate(values):
            rows.append({"t_s": 0.001 * k, "uav": uav, **dict(zip(APPLIED, v))})
    return pd.DataFrame(rows)


def test_applied_limits_counts_rows_outside_and_the_fastest_step():
    inside = [[0.0, 0.0, 0.0, 0.0], [1900.0, 0.1, -0.1, np.radians(25.0)]]
    got = R.applied_limits(_log(inside), ACT, 0.001)
    assert all(got[c]["rows_outside"] == 0 for c in got)
    assert got["thrust"]["max"] == 1900.0 and got["rudder"]["max"] == pytest.approx(25.0)
    assert got["aileron"]["max_rate_per_s"] == pytest.approx(np.degrees(0.1) / 0.001)
    beyond = [[0.0, 0.0, 0.0, 0.0], [1901.0, 0.0, 0.0, -np.radians(25.1)]]
    got = R.applied_limits(_log(beyond), ACT, 0.001)
    assert got["thrust"]["rows_outside"] == 2 and got["rudder"]["rows_outside"] == 2
    assert got["aileron"]["rows_outside"] == 0


def test_drop_interval_holds_the_expected_count():
    lo, hi = R.drop_interval(10000, 0.01)
    assert lo < 100 < hi and hi - lo < 60


def test_short_realistic_runs(tmp_path):
    """150 steps of every run (the 10 Hz sensors sample after t = 0): within the limits, same
    seed same bytes, other seed other noise."""
    text = (Path("scenarios") / R.SCENARIO).read_text()
    for old, new in (("duration_s: 40.0", "duration_s: 0.15"), ("{t_s: 30.0,", "{t_s: 0.03,"),
                     ("from_s: 20.0, to_s: 22.0", "from_s: 0.01, to_s: 0.02"),
                     ("\nanalysis:\n", "\nanalysis:\n  figures: false\n")):
        assert old in text
        text = text.replace(old, new)
    scen_dir = tmp_path / "scenarios"
    scen_dir.mkdir()
    (scen_dir / R.SCENARIO).write_text(text)
    out = tmp_path / "out"
    for fn, args in R.tasks(scen_dir, out):
        assert fn(*args)["status"] == "completed"
    data = R.collect(out, scen_dir)
    assert data["same_seed_identical"] is True
    assert data["other_seed"]["values_differing"] > 0
    for r in data["runs"].values():
        assert r["t_end_s"] == pytest.approx(0.149)
        assert all(a["rows_outside"] == 0 for a in r["applied"].values())
        assert r["commands"]["sent"] > 0
    table = R.format_table(data)
    assert "byte for byte identical" in table and "| applied rudder [deg] |" in table
