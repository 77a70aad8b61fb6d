"""runner.fly writing log.csv and events.csv block by block: the same bytes as the
whole tables written at the end."""

import numpy as np
import pytest

from ptetc_fdm.sim import record
from ptetc_fdm.sim import runner
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.errors import SimulationStopped
from ptetc_fdm.plants import make_plant
from ptetc_fdm.sim.loop import ArrayRecorder, run_closed_loop

PAPER = "scenarios/paper.yaml"


def _whole_run(setup):
    """The same run recorded whole in memory (no blocks)."""
    scen = setup.scenario
    plant = make_plant("analytic", setup.params, scen.n_uav, scen.dt_s)
    rec = ArrayRecorder(setup.grid.shape[0], scen.n_uav)
    try:
        run_closed_loop(plant, setup.controller, setup.thrust_trigger, setup.surface_trigger,
                        setup.grid, scen.initial_states(), setup.disturbances, setup.bands,
                        recorder=rec, stop_on_band_exit=scen.stop_on_band_exit)
    except SimulationStopped:
        pass
    return rec


@pytest.mark.parametrize("forked", [True, False])
@pytest.mark.parametrize("every", [1, 3])
def test_fly_streams_the_logs_of_the_whole_run(tmp_path, monkeypatch, every, forked):
    """Blocks of 7 steps (not a multiple of log_every 3), written by a forked child or
    here: the recorder holds one block, and log.csv and events.csv are those of the whole
    run written at once, byte for byte."""
    monkeypatch.setattr(runner, "LOG_BLOCK_STEPS", 7)
    monkeypatch.setattr(runner, "can_fork", lambda: forked)
    scen = scenario.load(PAPER).with_changes(duration_s=0.05, log_every=every)
    setup = runner.build(scen, plant="analytic")
    plant = make_plant("analytic", setup.params, scen.n_uav, scen.dt_s)
    rec, stop = runner.fly(setup, plant, tmp_path)
    assert stop is None and rec.n == 50 and rec.t.shape[0] == 7 and rec.start == 49
    whole = _whole_run(runner.build(scen, plant="analytic"))
    header, table = runner.log_table(setup, whole, every)
    record.write_table_csv(tmp_path / "whole.csv", header, table, int_columns=(1,))
    assert (tmp_path / "log.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert table.shape[0] == len(range(0, 50, every)) * scen.n_uav
    runner.write_events(tmp_path / "whole_events.csv", whole)
    assert (tmp_path / "events.csv").read_bytes() == (tmp_path / "whole_events.csv").read_bytes()
    assert len((tmp_path / "events.csv").read_text().splitlines()) > 50


def test_read_back_is_what_the_csv_gives(tmp_path):
    """read_back(x) == float('%.10g' % x) bit for bit, and == what pandas reads, over
    many magnitudes, ties, subnormals, huge values, zeros of both signs, nan and inf."""
    import pandas as pd

    rng = np.random.default_rng(3)
    x = np.concatenate([rng.standard_normal(20000) * 10.0 ** rng.integers(-40, 40, 20000),
                        rng.standard_normal(5000) * 10.0 ** rng.integers(-305, 305, 5000),
                        [0.0, -0.0, np.nan, np.inf, -np.inf, 1.7976931348623157e308, 5e-324,
                         1e-310, 0.5, 1e22, 1e23, 123456789.05, 0.00012345678905]])
    got = record.read_back(x)
    want = np.array([float("%.10g" % v) for v in x])
    assert np.array_equal(got.view(np.int64), want.view(np.int64))
    # the kernel decides nearly every value itself (tiny ones like 2e-18 too), not Python;
    # it leaves those beyond 1e-280 .. 1e300, as the formatter does
    todo = np.zeros(x.size, dtype=bool)
    record._read_back_g10(x, np.empty_like(x), todo)
    inside = (np.abs(x) > 1e-280) & (np.abs(x) < 1e300)
    assert todo[inside].sum() <= 2 and todo[~inside & (x != 0) & np.isfinite(x)].all()
    record.write_table_csv(tmp_path / "x.csv", ("x_m",), x)
    read = pd.read_csv(tmp_path / "x.csv")["x_m"].to_numpy()
    assert np.array_equal(read.view(np.int64), got.view(np.int64))


@pytest.mark.parametrize("source, seconds, every, law", [("paper.yaml", 3.0, 1, "ptetc"),
                                                         ("funnel.yaml", 0.3, 3, "baseline")])
def test_summary_from_memory_is_the_one_from_the_files(tmp_path, monkeypatch, source, seconds,
                                                       every, law):
    """runner.run summarises what fly kept in memory (blocks of 7 steps here); `ptetc analyze`
    (the files) gives the same dict: the paper scenario over 3 s, and a funnel run of the
    baseline that stops on a band exit, with a decimated log. The kept columns are what
    pandas reads from the files."""
    import json

    import pandas as pd

    from ptetc_fdm.analysis import summary as A
    from ptetc_fdm.sim.finish import run_data

    monkeypatch.setattr(runner, "LOG_BLOCK_STEPS", 7)
    kept = {}
    fly = runner.fly

    def keep(*args, **kwargs):
        rec, stop = fly(*args, **kwargs)
        kept["data"] = run_data(rec.kept)
        return rec, stop
    monkeypatch.setattr(runner, "fly", keep)
    scen = scenario.load(f"scenarios/{source}").with_changes(
        duration_s=seconds, log_every=every, stop_on_band_exit=True)
    setup = runner.build(scen, plant="analytic", law=law)
    out = tmp_path / "run"
    try:
        runner.run(setup, out)
        stopped = False
    except SimulationStopped:
        stopped = True
    assert stopped is (law == "baseline")
    written = json.loads((out / "summary.json").read_text())
    assert written["completed"] is not stopped
    assert A.summarize(out) == written
    log = pd.read_csv(out / "log.csv")
    assert len(log) == len(kept["data"].log) > 7 * scen.n_uav
    pd.testing.assert_frame_equal(kept["data"].log, log[list(A.KEPT_COLUMNS)], check_exact=True,
                                  check_dtype=False)           # (pandas reads all-integer columns as int)
    events = pd.read_csv(out / "events.csv")
    pd.testing.assert_frame_equal(kept["data"].events, events[["t_s", "uav", "channel"]],
                                  check_exact=True)
