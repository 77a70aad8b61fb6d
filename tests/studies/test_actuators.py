"""The at-the-limits study: its runs, statistics and tables, from short analytic runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ptetc_fdm.aircraft.params import coefficient_file, load_actuators
from ptetc_fdm.scenario import schema
from ptetc_fdm.studies import actuators as A
from ptetc_fdm.studies import crosscheck as X
from ptetc_fdm.studies import results as R
from tests.analysis.test_summary import short_scenario

ACT = load_actuators(coefficient_file(A.ACTUATED))


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    """results/actuators with the analytic runs of 0.3 s, and the two actuator cross-checks of 0.2 s."""
    tmp = tmp_path_factory.mktemp("limits")
    out = tmp / "results"
    short_scenario(tmp, "paper.yaml", 0.3, figures=False).rename(tmp / "paper.yaml")
    for fn, args in A.tasks(tmp, out / R.LIMITS_DIR):
        if args[1].plant == "analytic":
            assert fn(*args)["status"] == "completed"
    for d, name in R.ACTUATOR_CROSSCHECKS.items():
        X.crosscheck(schema.load(short_scenario(tmp, name, 0.2)), out / d, plot=False)
    return out


def test_tasks_cover_every_variant_on_both_plants(tmp_path):
    runs = A.tasks(Path("scenarios"), tmp_path / "x")
    assert {(a[1].name, a[1].plant) for _, a in runs} == {(f"{v}-{p}", p) for v in A.VARIANTS for p in A.PLANTS}
    filt = [a[0] for _, a in runs if a[1].name.startswith("actuators-filter")]
    assert all(s.controller.command_filter.enabled and s.aircraft == A.ACTUATED for s in filt)
    assert all(s.aircraft == "ptetc_uav" for _, a in runs if a[1].name.startswith("ideal") for s in [a[0]])


def test_limit_statistics_are_the_log(out):
    d = out / R.LIMITS_DIR / "actuators-analytic"
    stats = A.limit_statistics(d, ACT)
    log = pd.read_csv(d / "log.csv")
    de = log["de_held_rad"].to_numpy()
    beyond = 100 * np.mean(np.abs(de) > ACT.hi[2] * (1 + 1e-9))
    assert stats["elevator"]["command_beyond_pct"] == pytest.approx(beyond)
    assert 0.0 < stats["elevator"]["command_beyond_pct"] <= 100.0     # the law asks for more than 25 deg
    assert stats["thrust"]["at_rate_limit_pct"] is None                 # no thrust rate limit
    ideal = A.limit_statistics(out / R.LIMITS_DIR / "ideal-analytic", ACT)
    assert "applied_at_limit_pct" not in ideal["elevator"]              # no actuators: no applied columns


def test_command_filter_sends_only_feasible_commands(out):
    log = pd.read_csv(out / R.LIMITS_DIR / "actuators-filter-analytic" / "log.csv")
    held = log[list(A.HELD[1:])].to_numpy()             # the surfaces (thrust is not filtered)
    lo, hi = np.array(ACT.lo[1:]), np.array(ACT.hi[1:])
    assert (held >= lo - 1e-9).all() and (held <= hi + 1e-9).all()
    # the filter moves at the rate limit at most: a sent surface command differs from the one
    # sent before by at most rate x the time between the two
    for _, rows in log.groupby("uav"):
        held, t = rows[list(A.HELD[1:])].to_numpy(), rows["t_s"].to_numpy()
        sent = np.flatnonzero(np.any(np.diff(held, axis=0) != 0.0, axis=1)) + 1
        sent = np.concatenate([[0], sent])
        jump = np.abs(np.diff(held[sent], axis=0))
        gap = np.diff(t[sent])[:, None]
        assert sent.size > 10
        assert (jump <= np.array(ACT.rate[1:]) * gap * (1 + 1e-6) + 1e-9).all()


def test_regions_render_from_the_runs(out):
    data = R.collect(out)
    table = R.region_actuator_limits(data)
    assert "| actuators-analytic | completed | 0 |" in table and "| ideal-jsbsim | missing |" in table
    cross = R.region_crosscheck_actuators(data)
    assert cross.count("PASS") == 2 and "q_radps" in cross
