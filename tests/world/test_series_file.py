"""Wind series files: every unusable one refused in one line naming the file, the line, the reason."""

import os

import numpy as np
import pytest

from ptetc_fdm.errors import ConfigError
from ptetc_fdm.world import wind as W

HEADER = ",".join(W.SERIES_COLUMNS)


def _text(steps=5, n=2, dt=0.001, t0=0.0):
    rows = [HEADER] + [f"{t0 + k * dt:.6f},{i},0,1,0,0,0,0" for k in range(steps) for i in range(1, n + 1)]
    return "\n".join(rows) + "\n"


def _cell(text, line, col, value):
    lines = text.split("\n")
    cells = lines[line - 1].split(",")
    cells[col] = value
    lines[line - 1] = ",".join(cells)
    return "\n".join(lines)


def _refused(tmp_path, text, *args, name="w.csv"):
    path = tmp_path / name
    (path.write_bytes if isinstance(text, bytes) else path.write_text)(text)
    with pytest.raises(ConfigError) as info:
        W.read_series(path, 2, *args)
    assert "\n" not in str(info.value) and str(info.value).startswith(str(path))
    return str(info.value)[len(str(path)) + 2:]


def test_a_good_series_on_the_grid_of_the_run(tmp_path):
    (tmp_path / "w.csv").write_text(_text())
    s = W.read_series(tmp_path / "w.csv", 2, 0.001, 0.005)
    assert s.t.shape == (5,) and s.wind.shape == (5, 2, 3) and (s.wind[:, :, 1] == 1.0).all()


@pytest.mark.parametrize("edit, reason", [
    (lambda t: _cell(t, 4, 2, "gale"), "line 4, column wind_n_mps: not a number: 'gale'"),
    (lambda t: _cell(t, 4, 3, "nan"), "line 4, column wind_e_mps: not a number (NaN)"),
    (lambda t: _cell(t, 4, 3, ""), "line 4, column wind_e_mps: empty cell"),
    (lambda t: _cell(t, 4, 3, "inf"), "line 4, column wind_e_mps: not a finite number of magnitude at most"),
    (lambda t: _cell(t, 4, 3, "1e300"), "line 4, column wind_e_mps: not a finite number"),
    (lambda t: _cell(t, 3, 1, "1.5"), "line 3: uav = 1.5, expected 2"),
    (lambda t: _cell(_cell(t, 6, 0, "0"), 7, 0, "0"), "line 6: t_s = 0 after 0.001: the time must increase"),
    (lambda t: _cell(t, 5, 0, "0.5"), "line 5: t_s = 0.5, not the time of the other UAVs' rows"),
    (lambda t: t.replace(",r_turb_radps", "", 1), "line 1: missing columns ['r_turb_radps']"),
    (lambda t: HEADER + "\n", "no rows"),
    (lambda t: t + "0.005,1,0,0,0,0,0,0\n", "11 rows: not one row per UAV (2) at each time"),
    (lambda t: ("caf\xe9," + t).encode("latin-1"), "line 1: not UTF-8 text"),
])
def test_bad_cells_and_rows_name_their_line(tmp_path, edit, reason):
    """Before: a text cell was an internal error (ValueError from to_numpy), a NaN a message
    without its line, a time going back accepted by the reader."""
    assert _refused(tmp_path, edit(_text())).startswith(reason)


@pytest.mark.parametrize("text, reason", [
    (_text(t0=0.5), "line 2: t_s = 0.5, expected 0: the rows must be the plant's steps of dt_s = 0.001 s"),
    (_text(dt=0.002), "line 4: t_s = 0.002, expected 0.001"),
    (_text(steps=3), "line 7: ends at t = 0.002 s: the series must cover the run's steps to t = 0.004 s"),
])
def test_a_series_off_the_grid_or_short_of_the_run_is_refused(tmp_path, text, reason):
    """Before: a grid not the plant's was refused by the plant when the run was flying (no file,
    no line; validate said OK), a late start or a short series flown as if it fitted."""
    assert _refused(tmp_path, text, 0.001, 0.005).startswith(reason)


def test_files_that_are_not_regular_are_never_opened(tmp_path):
    """A FIFO (nobody writing: reading would wait for ever), a device, a directory, nothing."""
    os.mkfifo(tmp_path / "fifo.csv")
    for path, reason in ((tmp_path / "fifo.csv", "is a FIFO, not a regular file"),
                         ("/dev/zero", "is a device, not a regular file"),
                         (tmp_path, "is a directory"), (tmp_path / "none.csv", "cannot read the wind series")):
        with pytest.raises(ConfigError, match=reason):
            W.read_series(path, 2)
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(ConfigError, match="empty file"):
        W.read_series(tmp_path / "empty.csv", 2)


def test_parquet_series_damaged_or_of_the_wrong_types(tmp_path):
    import pandas as pd

    assert _refused(tmp_path, b"PAR1garbagePAR1", name="w.parquet").startswith("not a Parquet table")
    df = pd.read_csv(pd.io.common.StringIO(_text()))
    df.to_parquet(tmp_path / "w.parquet")
    assert W.read_series(tmp_path / "w.parquet", 2, 0.001, 0.005).t.size == 5
    df.assign(wind_n_mps=df["wind_n_mps"].astype(str)).to_parquet(tmp_path / "w.parquet")
    with pytest.raises(ConfigError, match="column wind_n_mps: not numbers"):
        W.read_series(tmp_path / "w.parquet", 2)
    df.assign(wind_n_mps=np.where(df.index == 3, np.nan, 0.0)).to_parquet(tmp_path / "w.parquet")
    with pytest.raises(ConfigError, match="row 4, column wind_n_mps: not a number"):
        W.read_series(tmp_path / "w.parquet", 2)
