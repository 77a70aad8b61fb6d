"""record.py: the CSV table written while it is filled, and runner.fly writing log.csv
that way (the same bytes as the whole table written at the end)."""

import numpy as np
import pytest

from ptetc_fdm.sim import record
from ptetc_fdm.sim import runner
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.plants import make_plant

PAPER = "scenarios/paper.yaml"


def test_streamed_blocks_are_the_whole_table(tmp_path):
    rng = np.random.default_rng(1)
    table = np.column_stack([rng.standard_normal(5000) * 1e3, np.arange(5000) % 3 + 1,
                             rng.standard_normal(5000)])
    header = ("x_m", "uav", "y_m")
    record.write_table_csv(tmp_path / "whole.csv", header, table, int_columns=(1,))
    with record.StreamingTableCSV(tmp_path / "blocks.csv", header, int_columns=(1,)) as log:
        for a, b in ((0, 1), (1, 1), (1, 1777), (1777, 5000)):     # an empty block too
            log.write(lambda a=a, b=b: table[a:b])
    assert (tmp_path / "blocks.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()


def test_a_writer_error_surfaces_and_the_written_blocks_stay(tmp_path):
    table = np.arange(12.0).reshape(6, 2)

    def broken():
        raise RuntimeError("no rows")

    with pytest.raises(RuntimeError, match="no rows"):
        with record.StreamingTableCSV(tmp_path / "t.csv", ("a_m", "b_m")) as log:
            log.write(lambda: table[:3])
            log.write(broken)
    assert (tmp_path / "t.csv").read_text().splitlines() == ["a_m,b_m", "0,1", "2,3", "4,5"]


@pytest.mark.parametrize("every", [1, 3])
def test_fly_streams_the_log_of_the_whole_run(tmp_path, monkeypatch, every):
    """Blocks of 7 steps (not a multiple of log_every 3): log.csv is the table of the whole
    recorder written at once, byte for byte."""
    monkeypatch.setattr(runner, "LOG_BLOCK_STEPS", 7)
    scen = scenario.load(PAPER).with_changes(duration_s=0.05, log_every=every)
    setup = runner.build(scen, plant="analytic")
    plant = make_plant("analytic", setup.params, scen.n_uav, scen.dt_s)
    rec, stop = runner.fly(setup, plant, tmp_path)
    assert stop is None and rec.n == 50
    header, table = runner.log_table(setup, rec, every)
    record.write_table_csv(tmp_path / "whole.csv", header, table, int_columns=(1,))
    assert (tmp_path / "log.csv").read_bytes() == (tmp_path / "whole.csv").read_bytes()
    assert table.shape[0] == len(range(0, 50, every)) * scen.n_uav
