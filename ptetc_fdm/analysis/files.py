"""The files of a run directory, read and checked: damage is a ConfigError naming the file,
the line or column and what is wrong (one line, exit status 2), never a traceback and
never a value guessed.

A CSV is checked before it is parsed: a header of unique names, every line ending with
a newline and holding one field per column (a row cut by a killed writer is reported
with its line number, not read as NaN); then every cell of a numeric column must be a
number ('nan', 'inf' are, and are accepted where a run logs them: :func:`check_finite`).
JSON files are strict: one object, UTF-8, no NaN or Infinity tokens.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ptetc_fdm.errors import ConfigError

META_FILE = "meta.json"
#: The text a CSV writer (numpy's '%g', Python's format) gives a NaN; blank only where allowed.
NAN_TOKENS = ("nan", "NaN", "NAN", "-nan")
#: Bytes read at a time when checking the lines of a CSV.
CHUNK_BYTES = 1 << 23


def _os_reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def read_header(path: Path) -> tuple[list[str], int]:
    """The column names of a CSV file and the byte offset of its first data line."""
    try:
        with open(path, "rb") as f:
            first = f.readline(1 << 20)
    except OSError as exc:
        raise ConfigError(path, "", _os_reason(exc)) from None
    if not first:
        raise ConfigError(path, "", "empty file (no header line)")
    if not first.endswith(b"\n"):
        raise ConfigError(path, "line 1", "header truncated: no end of line (file cut while written?)")
    names = first.decode("latin1").rstrip("\r\n").split(",")
    seen = set()
    for name in names:
        if not name.strip():
            raise ConfigError(path, "line 1", "empty column name in the header")
        if name in seen:
            raise ConfigError(path, f"column {name}", "appears twice in the header")
        seen.add(name)
    return names, len(first)


def check_columns(path: Path, names: list[str], expected=None, required=()) -> None:
    """The header against the writer's column tuple (``expected``: same names, same order)
    or, without it, against the columns the reader needs (``required``)."""
    want = list(expected) if expected is not None else list(required)
    missing = [c for c in want if c not in names]
    if missing:
        raise ConfigError(path, f"column {missing[0]}", "missing" + (
            f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""))
    if expected is None:
        return
    extra = [c for c in names if c not in want]
    if extra:
        raise ConfigError(path, f"column {extra[0]}", "unknown column (not written by this version)")
    for i, (have, need) in enumerate(zip(names, want)):
        if have != need:
            raise ConfigError(path, f"column {i + 1}", f"{have!r} where {need!r} belongs (columns out of order)")


def check_lines(path: Path, n_fields: int, offset: int) -> int:
    """Every line after the header ends with a newline and has ``n_fields`` fields;
    returns the number of data lines. Reads CHUNK_BYTES at a time."""
    line = 2            # 1-based number of the line being read
    commas = 0          # commas seen in the unfinished line
    last = b"\n"
    with open(path, "rb") as f:
        f.seek(offset)
        while chunk := f.read(CHUNK_BYTES):
            a = np.frombuffer(chunk, np.uint8)
            ends = np.flatnonzero(a == ord("\n"))
            at = np.flatnonzero(a == ord(","))
            if ends.size:
                counts = np.diff(np.searchsorted(at, ends), prepend=0)
                counts[0] += commas
                bad = np.flatnonzero(counts != n_fields - 1)
                if bad.size:
                    j = int(bad[0])
                    start = int(ends[j - 1]) + 1 if j else 0
                    blank = counts[j] == 0 and not chunk[start:int(ends[j])].strip() and (j or last == b"\n")
                    raise ConfigError(path, f"line {line + j}", "empty line" if blank else
                                      f"{counts[j] + 1} fields, expected {n_fields}")
                line += ends.size
                commas = at.size - int(np.searchsorted(at, ends[-1]))
            else:
                commas += at.size
            last = chunk[-1:]
    if last != b"\n":
        raise ConfigError(path, f"line {line}", "truncated: the last line has no end of line "
                                                "(cut while written: a killed run?)")
    return line - 2


def _locate_bad_cell(path: Path, columns, blank_ok: bool) -> ConfigError | None:
    """The first cell of ``columns`` that is not a number (error path only: reads as text)."""
    import pandas as pd         # (on first use: `ptetc run` reads no CSV)

    try:
        raw = pd.read_csv(path, dtype=str, usecols=list(columns), keep_default_na=False,
                          quoting=csv.QUOTE_NONE, encoding="latin1")
    except ValueError:
        return None
    allowed = set(NAN_TOKENS) | ({""} if blank_ok else set())
    for col in columns:
        text = raw[col]
        num = pd.to_numeric(text.str.strip().replace("", "x"), errors="coerce")
        bad = np.flatnonzero(num.isna().to_numpy() & ~text.isin(allowed).to_numpy())
        if bad.size:
            cell = text.iloc[int(bad[0])]
            what = "empty cell" if not cell.strip() else f"not a number: {cell[:40]!r}"
            return ConfigError(path, f"line {int(bad[0]) + 2}, column {col}", what)
    return None


def read_csv(path: Path, required=(), text=(), blank_ok: bool = False) -> pd.DataFrame:
    """A CSV written by ptetc, checked (module docstring) and with the ``required``
    columns; columns float64 except ``text``; ``blank_ok``: empty numeric cells are NaN
    (events.csv) instead of an error."""
    path = Path(path)
    names, offset = read_header(path)
    check_columns(path, names, required=required)
    try:
        check_lines(path, len(names), offset)
    except OSError as exc:
        raise ConfigError(path, "", _os_reason(exc)) from None
    numeric = [c for c in names if c not in text]
    import pandas as pd

    try:
        return pd.read_csv(path, dtype={**{c: np.float64 for c in numeric}, **{c: str for c in text}},
                           keep_default_na=False, na_values=list(NAN_TOKENS) + ([""] if blank_ok else []),
                           quoting=csv.QUOTE_NONE, encoding="latin1")
    except ValueError as exc:
        err = _locate_bad_cell(path, numeric, blank_ok)
        raise (err or ConfigError(path, "", f"cannot be read as numbers ({exc})")) from None


def check_parquet_types(path: Path, table, text=()) -> None:
    """Every column of a Parquet table (a pandas DataFrame) of the types its writer gives:
    numbers (not booleans), or text for the ``text`` columns; ConfigError naming the first
    that is not."""
    import pandas as pd
    for name in table.columns:
        col = table[name]
        if name in text:
            ok = pd.api.types.infer_dtype(col, skipna=True) in ("string", "empty")
            want = "text"
        else:
            ok = pd.api.types.is_numeric_dtype(col) and not pd.api.types.is_bool_dtype(col)
            want = "numbers"
        if not ok:
            raise ConfigError(path, f"column {name}", f"not {want} (type {col.dtype}, "
                                                      f"{pd.api.types.infer_dtype(col, skipna=True)})")


def _line_of(rows: np.ndarray) -> int:
    return int(rows[0]) + 2


def check_log_rows(path: Path, log: pd.DataFrame) -> None:
    """log.csv's row order: at every logged time one row per UAV 1..N, in order, with
    finite times increasing from one logged time to the next."""
    t, uav = log["t_s"].to_numpy(), log["uav"].to_numpy()
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column t_s", f"not finite ({t[bad[0]]})")
    bad = np.flatnonzero(~np.isfinite(uav) | (uav < 1) | (uav != np.round(uav)))
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column uav", f"{uav[bad[0]]:g} is not a UAV number (1, 2, ...)")
    ids, counts = np.unique(uav.astype(np.int64), return_counts=True)
    n = int(np.count_nonzero(counts * 2 >= counts.max()))   # UAVs of (nearly) every logged time
    want = np.arange(len(uav)) % n + 1
    bad = np.flatnonzero(uav != want)
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column uav",
                          f"UAV {uav[bad[0]]:g} where UAV {want[bad[0]]} belongs "
                          f"(each logged time has one row per UAV 1..{n}, in order)")
    if len(uav) % n:
        raise ConfigError(path, f"line {len(uav) + 1}",
                          f"the log ends after UAV {len(uav) % n} of {n} at t = {t[-1]:g} s (rows missing)")
    steps = t.reshape(-1, n)
    bad = np.flatnonzero(np.any(steps != steps[:, :1], axis=1))
    if bad.size:
        k = int(bad[0])
        raise ConfigError(path, f"lines {k * n + 2}-{k * n + n + 1}, column t_s",
                          f"UAVs 1..{n} of one logged time at different times "
                          f"({', '.join(f'{x:g}' for x in steps[k])})")
    bad = np.flatnonzero(np.diff(steps[:, 0]) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise ConfigError(path, f"line {k * n + 2}, column t_s",
                          f"{steps[k, 0]:g} after {steps[k - 1, 0]:g}: times not increasing")


def check_finite(path: Path, log: pd.DataFrame, always, until_stop, completed: bool) -> None:
    """Non-finite cells where a run can log them: never in ``always`` (references, bands);
    in ``until_stop`` (states, held inputs) only at the last logged time of a run that
    did not complete (a non-finite state stops the run at that step)."""
    n_last = int(np.count_nonzero(log["t_s"].to_numpy() == log["t_s"].iloc[-1]))
    for columns, allowed in ((always, 0), (until_stop, 0 if completed else n_last)):
        values = log[list(columns)].to_numpy()
        rows, cols = np.nonzero(~np.isfinite(values[:len(values) - allowed]))
        if rows.size:
            r, c = int(rows[0]), int(cols[0])
            why = ("references and bands are always finite" if allowed == 0 and columns is always else
                   "meta.json says the run completed; a non-finite state would have stopped it"
                   if completed else "before the last logged time; a non-finite state stops the run at once")
            raise ConfigError(path, f"line {r + 2}, column {columns[c]}", f"{values[r, c]} ({why})")


def check_log_end(path: Path, t_last: float, meta: dict) -> None:
    """A completed run's log reaches its last logged step ((n_steps - 1) // log_every
    * log_every, n_steps = duration / dt): a log cut at a row boundary is not a shorter run."""
    dt, every = meta["dt_s"], meta["log_every"]
    last = (round(meta["duration_s"] / dt) - 1) // every * every * dt
    if meta["completed"] and t_last < last - 0.5 * dt:
        raise ConfigError(path, "", f"ends at t = {t_last:g} s but meta.json says the run completed "
                                    f"(last logged time {last:g} s): rows missing")


def check_event_rows(path: Path, events: pd.DataFrame, n_uav: int, channels) -> None:
    """events.csv's rows: finite times in order, UAVs of the log, known channels."""
    t, uav = events["t_s"].to_numpy(), events["uav"].to_numpy()
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column t_s", f"not finite ({t[bad[0]]})")
    bad = np.flatnonzero(np.diff(t) < 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise ConfigError(path, f"line {k + 2}, column t_s", f"{t[k]:g} after {t[k - 1]:g}: times not increasing")
    bad = np.flatnonzero(~np.isin(uav, np.arange(1, n_uav + 1)))
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column uav",
                          f"{uav[bad[0]]:g} is not a UAV of log.csv (1..{n_uav})")
    ch = events["channel"].to_numpy()
    bad = np.flatnonzero(~np.isin(ch, list(channels)))
    if bad.size:
        raise ConfigError(path, f"line {_line_of(bad)}, column channel",
                          f"{ch[bad[0]]!r} is not a channel ({', '.join(channels)})")


# ---------------------------------------------------------------- JSON
def _no_constant(name: str):
    raise ValueError(f"{name} is not valid JSON (a non-finite number)")


def read_json(path: Path) -> dict:
    """A JSON object from a file, strictly (no NaN/Infinity, UTF-8)."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise ConfigError(path, "", _os_reason(exc)) from None
    if not data.strip():
        raise ConfigError(path, "", "empty file (no JSON)")
    try:
        obj = json.loads(data.decode("utf-8"), parse_constant=_no_constant)
    except UnicodeDecodeError:
        raise ConfigError(path, "", "not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise ConfigError(path, f"line {exc.lineno}", f"not valid JSON: {exc.msg} (column {exc.colno})") from None
    except (ValueError, RecursionError) as exc:
        raise ConfigError(path, "", str(exc) if isinstance(exc, ValueError) else "nested too deeply") from None
    if not isinstance(obj, dict):
        raise ConfigError(path, "", f"a JSON {_json_type(obj)} where an object belongs")
    return obj


def _json_type(obj) -> str:
    if obj is None or isinstance(obj, bool):
        return json.dumps(obj)
    return {list: "array", str: "string"}.get(type(obj), "number")


def _positive(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0


#: meta.json fields a summary needs: name -> (test, what it must be).
META_FIELDS = {
    **{k: (lambda x: isinstance(x, str), "a string")
       for k in ("scenario", "plant", "environment", "trigger", "controller")},
    "completed": (lambda x: isinstance(x, bool), "true or false"),
    "stop_reason": (lambda x: x is None or isinstance(x, str), "a string or null"),
    "dt_s": (_positive, "a finite number > 0"),
    "log_every": (lambda x: isinstance(x, int) and not isinstance(x, bool) and x >= 1, "an integer >= 1"),
    "duration_s": (_positive, "a finite number > 0"),
    "prescribed_time_s": (_positive, "a finite number > 0"),
    "settle_bands": (lambda x: isinstance(x, dict) and all(_positive(x.get(u)) for u in ("m/s", "deg")),
                     'an object {"m/s": > 0, "deg": > 0}'),
}


def read_meta(run: Path) -> dict:
    """meta.json of a run directory, checked against META_FIELDS; a directory whose run
    never wrote it (killed, or still running) is an incomplete run."""
    run = Path(run)
    path = run / META_FILE
    if not path.exists():
        if (run / "log.csv").exists() or (run / "events.csv").exists():
            raise ConfigError(run, "", "incomplete run (no meta.json): killed or still running?")
        raise ConfigError(run, "", "not a run directory (no meta.json, log.csv, events.csv)")
    meta = read_json(path)
    for key, (ok, what) in META_FIELDS.items():
        if key not in meta:
            raise ConfigError(path, key, "missing")
        if not ok(meta[key]):
            raise ConfigError(path, key, f"must be {what}, not {json.dumps(meta[key])[:60]}")
    return meta


#: Sections every UAV entry of a summary has.
SUMMARY_UAV_KEYS = ("uav", "tracking", "constraints", "events", "effort", "peaks")


def read_summary(path: Path, required=()) -> dict:
    """A summary.json: a JSON object with the ``required`` top-level keys, ``uavs`` a list
    of objects with the SUMMARY_UAV_KEYS."""
    summary = read_json(path)
    for key in required:
        if key not in summary:
            raise ConfigError(path, key, "missing")
    uavs = summary.get("uavs", [])
    if not isinstance(uavs, list) or not all(isinstance(u, dict) and all(k in u for k in SUMMARY_UAV_KEYS)
                                             for u in uavs):
        raise ConfigError(path, "uavs", "must be a list of per-UAV objects "
                                        f"({', '.join(SUMMARY_UAV_KEYS)})")
    return summary
