"""A wind series file (CSV, or Parquet by its suffix) read into a WindSeries, or refused in
one line naming the file, the line (or row) and the reason: not a regular file (a FIFO, a
device, a directory: never opened, so never waited on), larger than MAX_BYTES, not a table
of the series columns, a cell that is not a finite number of magnitude at most 1e12, rows
not time-major over UAVs 1..N, a time column that does not advance or, when the plant's
step is given, is not that step's grid from t = 0 (a series is never interpolated), or
ends before the run's last step."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import numpy as np

from ptetc_fdm.errors import ConfigError, first_line
from ptetc_fdm.yamlfile import MAX_MAGNITUDE

#: Larger series files are refused (a 40 s run of 3 UAVs at 1 ms is ~12 MB of CSV).
MAX_BYTES = 1 << 30


def read_table(path: Path, columns: tuple, n_uav: int, dt: float | None = None,
               duration: float | None = None) -> np.ndarray:
    """(K, n_uav, len(columns)) values of ``columns`` (the first two t_s and uav), checked as
    the module says; ``dt`` and ``duration`` (s): the grid and length of the run to cover."""
    path = Path(path)
    _check_regular(path)
    data, where = (_parquet if path.suffix == ".parquet" else _csv)(path, columns)
    if data.shape[0] == 0:
        raise ConfigError(path, "", "no rows (a wind series needs one row per step and UAV)")
    if data.shape[0] % n_uav:
        raise ConfigError(path, "", f"{data.shape[0]} rows: not one row per UAV ({n_uav}) at each time")
    want = np.tile(np.arange(1, n_uav + 1), data.shape[0] // n_uav)
    bad = np.flatnonzero(data[:, 1] != want)
    if bad.size:
        i = int(bad[0])
        raise ConfigError(path, where(i), f"uav = {data[i, 1]:g}, expected {want[i]} (rows time-major "
                                          f"over UAVs 1..{n_uav} at each time)")
    t = data[:, 0].reshape(-1, n_uav)
    bad = np.flatnonzero(t != t[:, :1])
    if bad.size:
        i = int(bad[0])
        raise ConfigError(path, where(i), f"t_s = {data[i, 0]:g}, not the time of the other UAVs' rows "
                                          f"({t.flat[i - i % n_uav]:g})")
    times = t[:, 0]
    back = np.flatnonzero(np.diff(times) <= 0.0)
    if back.size:
        k = int(back[0]) + 1
        raise ConfigError(path, where(k * n_uav), f"t_s = {times[k]:g} after {times[k - 1]:g}: the time "
                                                  "must increase")
    if dt is not None:
        grid = np.arange(times.size) * dt
        off = np.flatnonzero(np.abs(times - grid) > 1e-9 + 1e-6 * dt)
        if off.size:
            k = int(off[0])
            raise ConfigError(path, where(k * n_uav), f"t_s = {times[k]:.9g}, expected {grid[k]:.9g}: the rows "
                              f"must be the plant's steps of dt_s = {dt:g} s from t = 0 (a series is not "
                              "interpolated)")
    if dt is not None and duration is not None:
        steps = int(round(duration / dt))
        if times.size < steps:
            raise ConfigError(path, where(data.shape[0] - 1), f"ends at t = {times[-1]:g} s: the series must "
                              f"cover the run's steps to t = {(steps - 1) * dt:g} s (duration_s - dt_s)")
    return data.reshape(-1, n_uav, len(columns))


def _check_regular(path: Path) -> None:
    """A regular file (following symlinks) of at most MAX_BYTES, before it is opened."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise ConfigError(path, "", f"cannot read the wind series: {exc.strerror or type(exc).__name__}") from None
    if stat.S_ISDIR(st.st_mode):
        raise ConfigError(path, "", "is a directory, not a wind series file")
    if not stat.S_ISREG(st.st_mode):
        kind = "a FIFO" if stat.S_ISFIFO(st.st_mode) else "a device" if (
            stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)) else "a socket or special file"
        raise ConfigError(path, "", f"is {kind}, not a regular file: not a wind series file")
    if st.st_size == 0:
        raise ConfigError(path, "", "empty file (a wind series needs a header and rows)")
    if st.st_size > MAX_BYTES:
        raise ConfigError(path, "", f"larger than {MAX_BYTES} bytes: not a wind series file")


def _csv(path: Path, columns: tuple):
    import pandas as pd

    try:
        with open(path, "rb") as f:
            header = f.readline(1 << 16).decode("utf-8")
    except OSError as exc:
        raise ConfigError(path, "", f"cannot read the wind series: {exc.strerror or type(exc).__name__}") from None
    except UnicodeDecodeError:
        raise ConfigError(path, "line 1", "not UTF-8 text: not a wind series CSV") from None
    names = header.rstrip("\r\n").split(",")
    _check_names(path, names, "line 1")
    try:
        text = pd.read_csv(path, dtype=str, keep_default_na=False, usecols=list(columns), encoding="utf-8")
    except (ValueError, UnicodeDecodeError, OSError) as exc:   # (pandas' ParserError is a ValueError)
        raise ConfigError(path, "", f"not a CSV table: {first_line(exc)}") from None
    where = lambda i: f"line {i + 2}"  # noqa: E731  (line 1 is the header)
    data = np.empty((len(text), len(columns)))
    for j, c in enumerate(columns):
        cells = text[c].fillna("")
        values = pd.to_numeric(cells.str.strip(), errors="coerce").to_numpy(dtype=float)
        _check_values(path, values, c, lambda i: cells.iloc[i], where)
        data[:, j] = values
    return data, where


def _parquet(path: Path, columns: tuple):
    import pandas as pd

    try:
        df = pd.read_parquet(path)
    except ImportError:
        raise ConfigError(path, "", "Parquet needs pyarrow: pip install 'ptetc-fdm[parquet]'") from None
    except Exception as exc:            # noqa: BLE001 - a damaged file raises what the reader raises
        raise ConfigError(path, "", f"not a Parquet table: {type(exc).__name__}: {first_line(exc)}") from None
    _check_names(path, [str(c) for c in df.columns], "")
    where = lambda i: f"row {i + 1}"  # noqa: E731
    data = np.empty((len(df), len(columns)))
    for j, c in enumerate(columns):
        col = df[c]
        if not pd.api.types.is_numeric_dtype(col) or pd.api.types.is_bool_dtype(col):
            raise ConfigError(path, f"column {c}", f"not numbers (type {col.dtype})")
        values = col.to_numpy(dtype=float, na_value=np.nan)
        _check_values(path, values, c, lambda i: col.iloc[i], where)
        data[:, j] = values
    return data, where


def _check_names(path: Path, names: list, where: str) -> None:
    from ptetc_fdm.world.wind import SERIES_COLUMNS

    missing = [c for c in SERIES_COLUMNS if c not in names]
    if missing:
        raise ConfigError(path, where, f"missing columns {missing} (a wind series has {', '.join(SERIES_COLUMNS)})")
    twice = sorted({c for c in names if names.count(c) > 1})
    if twice:
        raise ConfigError(path, where, f"column {twice[0]} appears twice")


def _check_values(path: Path, values: np.ndarray, column: str, cell, where) -> None:
    bad = np.flatnonzero(~(np.abs(values) <= MAX_MAGNITUDE))
    if bad.size:
        i = int(bad[0])
        shown = str(cell(i)).strip()
        if not np.isnan(values[i]):
            what = f"not a finite number of magnitude at most {MAX_MAGNITUDE:g}: {shown[:40]!r}"
        elif shown.lower() in ("nan", "none", "<na>"):
            what = "not a number (NaN)"
        else:
            what = f"not a number: {shown[:40]!r}" if shown else "empty cell"
        raise ConfigError(path, f"{where(i)}, column {column}", what)
