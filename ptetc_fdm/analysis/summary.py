"""A run's summary, computed from its log.csv and events.csv alone.

`ptetc run` writes its CSVs and then calls :func:`summarize` on them, so
`ptetc analyze` on the same directory reproduces summary.json exactly, for a
complete run and for one that stopped part-way. meta.json supplies what the
CSVs cannot (names, the settling bands, Tc, whether the run completed); a
directory without it is an incomplete run (killed, or still running) and is
refused, as is any damaged file (:mod:`ptetc_fdm.analysis.files`).

Every number is a plain float, int or None (never NaN), so the summary is valid
JSON and equal to itself after a round trip. Definitions (docs/analysis.md):

- tracking error x_i - x_d (V in m/s, angles in deg), per UAV and variable;
  settling time: the first logged time after which |error| <= band to the end of
  the log (None: not settled at the end; a non-finite error counts as outside);
- constraint margin min(x - lo, hi - x) (negative outside); a violation is a
  logged row with margin <= 0;
- events from events.csv; inter-event gaps; one_step_share: the fraction of gaps
  of one control step (< 1.5 dt);
- effort: integral over the run of |Tx| (N s) and of |delta_a| + |delta_e| + |delta_r|
  (deg s) of the held (applied) values, each logged row held for the time to the
  next row (the last row for dt * log_every if the run completed, else not at all);
- peaks: largest |held| and |commanded| values and body rates;
- command_limits: the commands' team range per channel (T_cmd_N, *_cmd_rad) against the
  limits meta.json gives (the aircraft's actuators, else its actuated twin's) and the
  channels whose commands leave them (None without limits in meta.json: the text report
  then says "no plausible limits known").
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ptetc_fdm.aircraft.limits import NO_LIMITS
from ptetc_fdm.analysis import files
from ptetc_fdm.control.law_types import SIGNAL_NAMES
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.plants import OBS_NAMES

RAD2DEG = 180.0 / np.pi
#: Tracked variables: (name, state column, reference column, display unit factor, unit).
TRACKED = (
    ("V", "V_mps", "V_d_mps", 1.0, "m/s"),
    ("phi", "phi_rad", "phi_d_rad", RAD2DEG, "deg"),
    ("theta", "theta_rad", "theta_d_rad", RAD2DEG, "deg"),
    ("psi", "psi_rad", "psi_d_rad", RAD2DEG, "deg"),
)
CHANNELS = ("thrust", "surfaces")
SURFACES = (("aileron", "da"), ("elevator", "de"), ("rudder", "dr"))
SUMMARY_FILE = "summary.json"
_REFS = tuple(ref for _, _, ref, _, _ in TRACKED)
_BANDS = tuple(f"{name}_{side}_{col.split('_')[-1]}" for name, col, *_ in TRACKED for side in ("lo", "hi"))
_HELD = ("Tx_held_N",) + tuple(f"{s}_held_rad" for _, s in SURFACES)
#: The columns of log.csv a summary reads (sim.runner.LOG_HEADER has them all, and more).
LOG_REQUIRED = ("t_s", "uav") + OBS_NAMES + _REFS + _BANDS + _HELD + ("T_cmd_N",) + tuple(
    f"{s}_cmd_rad" for _, s in SURFACES)
#: Columns always finite in a log (references, bands), and finite up to a stop (states, held inputs).
LOG_FINITE, LOG_FINITE_UNTIL_STOP = _REFS + _BANDS, OBS_NAMES + _HELD
#: The columns of events.csv a summary reads (sim.runner.EVENT_COLUMNS has them all).
EVENT_REQUIRED = ("t_s", "uav", "channel")
#: The top-level keys of every summary (summary.json is checked for them).
SUMMARY_KEYS = ("scenario", "plant", "environment", "trigger", "controller", "completed", "stop_reason",
                "stop_category", "t_end_s", "dt_s", "log_every", "settle_bands", "prescribed_time_s", "uavs", "team",
                "command_limits")
#: Keys newer than the summary.json of older run directories: not required when one is
#: read (``ptetc analyze`` then says "differs"; ``--write`` brings it up to date).
NEWER_KEYS = ("stop_category", "command_limits")
#: The columns of log.csv the summary and the figures read, in the file's order (a run
#: keeps these in memory, as the file gives them back, instead of reading log.csv again):
#: LOG_REQUIRED and the adaptive estimates.
KEPT_COLUMNS = LOG_REQUIRED[:-4] + tuple(
    c for c in SIGNAL_NAMES if c == "T_cmd_N" or c.endswith("_cmd_rad") or c.startswith(("lam_", "g_hat")))


#: The stop categories, each with the words of meta.json's stop_reason that make it
#: (sim.loop's one-line stops; a user law's stops start "law NAME"; "other": a failed run).
STOP_CATEGORIES = (("law", "law "), ("signal", "interrupted"), ("band", " left its band "),
                   ("transform_domain", " left its transform domain "), ("non_finite", " is not finite "))


def stop_category(reason: str | None) -> str | None:
    """The category of a stop_reason: one of :data:`STOP_CATEGORIES`' names or 'other';
    None for a run that completed (no reason)."""
    if reason is None:
        return None
    for name, words in STOP_CATEGORIES:
        if reason.startswith(words) if name in ("law", "signal") else words in reason:
            return name
    return "other"


def run_dir(path: Path) -> Path:
    """The run directory of a directory or of a file inside it (log.csv, meta.json, ...)."""
    path = Path(path)
    return path.parent if path.is_file() or path.suffix in (".csv", ".json", ".parquet") else path


def run_files(run: Path) -> tuple[Path, Path, dict]:
    """log.csv and events.csv (else log.parquet and events.parquet, ``ptetc run --format
    parquet``) of a run directory (or of a file's folder) and its checked meta.json;
    ConfigError for a missing directory, an incomplete run, a missing file."""
    run = run_dir(run)
    if not run.is_dir():
        raise ConfigError(run, "", "no such run directory" if not run.exists() else "not a directory")
    meta = files.read_meta(run)
    fmt = "csv" if (run / "log.csv").is_file() or not (run / "log.parquet").is_file() else "parquet"
    for name in (f"log.{fmt}", f"events.{fmt}"):
        if not (run / name).is_file():
            raise ConfigError(run / name, "", "not found (the run directory is incomplete)")
    return run / f"log.{fmt}", run / f"events.{fmt}", meta


def require_pyarrow(path) -> None:
    """Raise a ConfigError naming ``path`` unless pyarrow (Parquet) is installed."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise ConfigError(path, "", "Parquet needs pyarrow: pip install 'ptetc-fdm[parquet]'") from None


def _read_table(path: Path, required=(), **csv_options) -> pd.DataFrame:
    """A run's table: files.read_csv, or a Parquet file with the ``required`` columns."""
    if path.suffix == ".csv":
        return files.read_csv(path, required=required, **csv_options)
    require_pyarrow(path)
    try:
        import pandas as pd      # (imported where used: `ptetc run` has its frames built in a child)

        table = pd.read_parquet(path)
    except Exception as exc:            # noqa: BLE001 - a damaged file raises what pyarrow raises
        raise ConfigError(path, "", f"not a readable Parquet file ({type(exc).__name__}: {exc})") from None
    files.check_columns(path, [str(c) for c in table.columns], required=required)
    files.check_parquet_types(path, table, csv_options.get("text", ()))
    return table


def _columns(path: Path) -> list[str]:
    if path.suffix == ".csv":
        return files.read_header(path)[0]
    require_pyarrow(path)
    import pyarrow.parquet as pq
    try:
        return list(pq.read_schema(path).names)
    except Exception as exc:            # noqa: BLE001 - as _read_table
        raise ConfigError(path, "", f"not a readable Parquet file ({type(exc).__name__}: {exc})") from None


def check_columns(run: Path, log_columns, event_columns) -> None:
    """The headers of log.csv and events.csv against the writer's column tuples
    (sim.runner.LOG_HEADER, EVENT_COLUMNS): same names in the same order."""
    for path, expected in zip(run_files(run)[:2], (log_columns, event_columns)):
        files.check_columns(path, _columns(path), expected)


def read_run(run: Path, settle_bands: dict | None = None,
             prescribed_time_s: float | None = None) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """log.csv, events.csv and meta.json of a run directory (or of log.csv's folder), checked.

    Raises ConfigError (file, line or column, reason) for an incomplete run or a damaged
    file. Given arguments override meta.json (``settle_bands`` may give one unit only:
    {'m/s': 0.2})."""
    log_path, events_path, meta = run_files(run)
    log = _read_table(log_path, required=LOG_REQUIRED)
    if log.empty:
        raise ConfigError(log_path, "", "no data rows (header only)")
    files.check_log_rows(log_path, log)
    files.check_finite(log_path, log, LOG_FINITE, LOG_FINITE_UNTIL_STOP, meta["completed"])
    files.check_log_end(log_path, float(log["t_s"].iloc[-1]), meta)
    log["uav"] = log["uav"].astype(np.int64)
    events = _read_table(events_path, required=EVENT_REQUIRED, text=("channel", "status"), blank_ok=True)
    files.check_event_rows(events_path, events, int(log["uav"].max()), CHANNELS)
    events["uav"] = events["uav"].astype(np.int64)
    if settle_bands:
        meta["settle_bands"] = {**meta["settle_bands"], **settle_bands}
    if prescribed_time_s is not None:
        meta["prescribed_time_s"] = float(prescribed_time_s)
    return log, events, meta


# ---------------------------------------------------------------- small pieces
def _finite_max(x) -> float | None:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(x.max()) if x.size else None


def _finite_min(x) -> float | None:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(x.min()) if x.size else None


def clean(obj):
    """Recursively: NaN and +-inf to None, numpy scalars to Python, tuples to lists."""
    if isinstance(obj, dict):
        return {k: clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return obj


def settling_time(t: np.ndarray, err: np.ndarray, band: float) -> float | None:
    """First time after which |err| <= band to the end of the log (None if it never settles;
    a non-finite error counts as outside)."""
    outside = np.flatnonzero(~(np.abs(err) <= band))
    if outside.size == 0:
        return float(t[0])
    if outside[-1] == len(t) - 1:
        return None
    return float(t[outside[-1] + 1])


def band_margins(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Distance to the nearer band limit (negative outside the band)."""
    return np.minimum(x - lo, hi - x)


def inter_event_stats(times: np.ndarray, dt: float | None = None) -> dict:
    """min and median gap (s) and the share of one-step gaps (< 1.5 dt; None without dt)."""
    gaps = np.diff(np.sort(np.asarray(times, dtype=float)))
    if gaps.size == 0:
        return {"min_inter_event_s": None, "median_inter_event_s": None, "one_step_share": None}
    share = None if not dt else float(np.mean(gaps < 1.5 * dt))
    return {"min_inter_event_s": float(gaps.min()), "median_inter_event_s": float(np.median(gaps)),
            "one_step_share": share}


def hold_widths(t: np.ndarray, last: float) -> np.ndarray:
    """How long each logged row's held value acts: the time to the next row, ``last`` for the last."""
    w = np.empty_like(t, dtype=float)
    w[:-1] = np.diff(t)
    if t.size:
        w[-1] = last
    return w


def _integral(values: np.ndarray, widths: np.ndarray) -> float:
    v = np.abs(values)
    ok = np.isfinite(v)
    return float(np.sum(v[ok] * widths[ok]))


# ---------------------------------------------------------------- the summary
def summarize(run: Path, settle_bands: dict | None = None,
              prescribed_time_s: float | None = None) -> dict:
    """The summary of a run, from its logs (and meta.json when present) only."""
    return summary_of(*read_run(run, settle_bands, prescribed_time_s))


def summary_of(log: pd.DataFrame, events: pd.DataFrame, meta: dict) -> dict:
    """The summary of a run's log (at least :data:`KEPT_COLUMNS`), events (t_s, uav,
    channel) and meta (as :func:`read_run` gives them)."""
    bands = meta["settle_bands"]
    tc = meta["prescribed_time_s"]
    dt = meta.get("dt_s")
    every = meta.get("log_every", 1) or 1
    completed = meta.get("completed")
    last_width = dt * every if (completed and dt) else 0.0
    summary = {
        "scenario": meta["scenario"],
        "plant": meta["plant"],
        "environment": meta["environment"],
        "trigger": meta["trigger"],
        "controller": meta["controller"],
        **({"law_params": meta["law_params"]} if meta.get("law_params") else {}),
        "completed": completed,
        "stop_reason": meta.get("stop_reason"),
        "stop_category": stop_category(meta.get("stop_reason")),
        "t_end_s": float(log["t_s"].max()) if len(log) else None,
        "dt_s": dt,
        "log_every": every,
        "settle_bands": bands,
        "prescribed_time_s": tc,
        "uavs": [],
    }
    adaptive = [c for c in log.columns if c.startswith(("lam_", "g_hat"))]
    for uav, rows in log.groupby("uav", sort=True):
        t = rows["t_s"].to_numpy()
        entry = {"uav": int(uav), "tracking": {}, "constraints": {}, "events": {}}
        for name, col, ref, scale, unit in TRACKED:
            err = (rows[col] - rows[ref]).to_numpy() * scale
            band = bands[unit]
            ts = settling_time(t, err, band)
            entry["tracking"][name] = {
                "band": band,
                "unit": unit,
                "settling_time_s": ts,
                "max_abs_error_after_settling": None if ts is None else _finite_max(np.abs(err[t >= ts])),
                "max_abs_error_after_Tc": _finite_max(np.abs(err[t >= tc])),
                "max_abs_error": _finite_max(np.abs(err)),
                "initial_error": float(err[0]),
            }
            si = col.split("_")[-1]
            m = band_margins(rows[col].to_numpy(), rows[f"{name}_lo_{si}"].to_numpy(),
                             rows[f"{name}_hi_{si}"].to_numpy()) * scale
            bad = np.isfinite(m) & (m <= 0.0)
            worst = _finite_min(m)
            entry["constraints"][name] = {
                "violations": int(np.count_nonzero(bad)),
                "first_violation_s": float(t[bad][0]) if bad.any() else None,
                "worst_margin": worst,
                "worst_margin_time_s": None if worst is None else float(t[np.argmin(np.where(np.isfinite(m), m, np.inf))]),
                "unit": unit,
            }
        entry["violations_total"] = sum(c["violations"] for c in entry["constraints"].values())
        ev = events[events["uav"] == uav]
        for ch in CHANNELS:
            times = ev.loc[ev["channel"] == ch, "t_s"].to_numpy()
            entry["events"][ch] = {"count": int(times.size), **inter_event_stats(times, dt)}
        widths = hold_widths(t, last_width)
        held_d = rows[[f"{s}_held_rad" for _, s in SURFACES]].to_numpy() * RAD2DEG
        cmd_d = rows[[f"{s}_cmd_rad" for _, s in SURFACES]].to_numpy() * RAD2DEG
        entry["effort"] = {
            "thrust_Ns": _integral(rows["Tx_held_N"].to_numpy(), widths),
            "surfaces_deg_s": float(sum(_integral(held_d[:, j], widths) for j in range(3))),
            **{f"{name}_deg_s": _integral(held_d[:, j], widths) for j, (name, _) in enumerate(SURFACES)},
        }
        obs_cols = list(log.columns[2:log.columns.get_loc("V_d_mps")])
        held_cols = ["Tx_held_N"] + [f"{s}_held_rad" for _, s in SURFACES]
        rates = rows[["p_radps", "q_radps", "r_radps"]].to_numpy() * RAD2DEG
        entry["peaks"] = {
            "thrust_held_N": _finite_max(np.abs(rows["Tx_held_N"].to_numpy())),
            "thrust_cmd_N": _finite_max(np.abs(rows["T_cmd_N"].to_numpy())),
            "surface_held_deg": _finite_max(np.abs(held_d)),
            "surface_cmd_deg": _finite_max(np.abs(cmd_d)),
            "rate_degps": _finite_max(np.abs(rates)),
            "finite": bool(np.all(np.isfinite(rows[obs_cols + held_cols].to_numpy()))),
        }
        entry["thrust_command_range_N"] = [_finite_min(rows["T_cmd_N"]), _finite_max(rows["T_cmd_N"])]
        entry["command_ranges"] = {"thrust_N": entry["thrust_command_range_N"], **{
            f"{name}_deg": [_finite_min(cmd_d[:, j]), _finite_max(cmd_d[:, j])]
            for j, (name, _) in enumerate(SURFACES)}}
        entry["final_adaptive"] = {c: float(rows[c].iloc[-1]) for c in adaptive}
        summary["uavs"].append(entry)
    summary["team"] = team_summary(summary)
    summary["command_limits"] = command_limits(summary["uavs"], meta.get("command_limits"))
    return clean(summary)


def command_limits(uavs: list, limits: dict | None) -> dict | None:
    """The team's command range per channel against ``limits`` (meta.json's
    ``command_limits``: source and [lo, hi] per channel, N and deg): {source, limits,
    commanded, exceeded (the channels whose commands leave their limits)}."""
    if not limits:
        return None
    out = {"source": limits["source"], "limits": {}, "commanded": {}, "exceeded": []}
    for ch in ("thrust", "aileron", "elevator", "rudder"):
        key = ch + ("_N" if ch == "thrust" else "_deg")
        lo, hi = limits[ch]
        ranges = [u["command_ranges"][key] for u in uavs]
        cmin = min((r[0] for r in ranges if r[0] is not None), default=None)
        cmax = max((r[1] for r in ranges if r[1] is not None), default=None)
        out["limits"][key] = [lo, hi]
        out["commanded"][key] = [cmin, cmax]
        if (cmin is not None and cmin < lo) or (cmax is not None and cmax > hi):
            out["exceeded"].append(ch)
    return out


def limits_line(summary: dict) -> str | None:
    """One line naming the commands beyond their plausible limits (None: all within, or no limits)."""
    cl = summary.get("command_limits")
    if not cl or not cl["exceeded"]:
        return None
    parts = []
    for ch in cl["exceeded"]:
        key = ch + ("_N" if ch == "thrust" else "_deg")
        unit = key.rsplit("_", 1)[1]
        (cmin, cmax), (lo, hi) = cl["commanded"][key], cl["limits"][key]
        parts.append(f"{ch} {quantity(cmin)} .. {quantity(cmax)} {unit} (limits {lo:g} .. {hi:g})")
    return f"commands beyond the plausible limits, {cl['source']}: " + "; ".join(parts)


def quantity(x) -> str:
    """A peak for a sentence: thousands as whole numbers with separators, else 4 digits ('-': None)."""
    if x is None:
        return "-"
    return f"{x:,.0f}" if abs(x) >= 1000.0 else f"{x:.4g}"


def team_summary(summary: dict) -> dict:
    """Over all UAVs: the latest settling time (None if some variable never settles), the
    largest errors after settling and after Tc per unit, violations, smallest margins and
    events per channel."""
    uavs = summary["uavs"]
    out = {"settling_time_s": None, "max_abs_error_after_settling": {}, "max_abs_error_after_Tc": {},
           "violations": 0, "worst_margin": {}, "events": {ch: 0 for ch in CHANNELS}}
    if not uavs:
        return out
    ts = [tr["settling_time_s"] for u in uavs for tr in u["tracking"].values()]
    out["settling_time_s"] = None if any(s is None for s in ts) else max(ts)
    for unit in ("m/s", "deg"):
        for key in ("max_abs_error_after_settling", "max_abs_error_after_Tc"):
            vals = [tr[key] for u in uavs for tr in u["tracking"].values()
                    if tr["unit"] == unit and tr[key] is not None]
            out[key][unit] = max(vals) if vals else None
        vals = [c["worst_margin"] for u in uavs for c in u["constraints"].values()
                if c["unit"] == unit and c["worst_margin"] is not None]
        out["worst_margin"][unit] = min(vals) if vals else None
    out["violations"] = sum(c["violations"] for u in uavs for c in u["constraints"].values())
    for ch in CHANNELS:
        out["events"][ch] = sum(u["events"][ch]["count"] for u in uavs)
    return out


def write_summary(run: Path, data=None) -> dict:
    """summary.json of a run directory, from its files, or from ``data`` (the
    ``log`` and ``events`` a run kept in memory, with the directory's meta.json): the
    same dict either way."""
    if data is None:
        summary = summarize(run)
    else:
        summary = summary_of(data.log, data.events, files.read_meta(run_dir(run)))
    (run_dir(run) / SUMMARY_FILE).write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def read_summary(run: Path) -> dict:
    """A run's summary.json, checked (a JSON object with SUMMARY_KEYS but NEWER_KEYS)."""
    return files.read_summary(run_dir(run) / SUMMARY_FILE, tuple(k for k in SUMMARY_KEYS if k not in NEWER_KEYS))


def compare_with_file(summary: dict, run: Path) -> str:
    """'identical', 'differs' or 'absent': the summary against the run's summary.json
    (ConfigError if that file is damaged)."""
    if not (run_dir(run) / SUMMARY_FILE).exists():
        return "absent"
    return "identical" if read_summary(run) == summary else "differs"


# ---------------------------------------------------------------- the table
def _f(x, fmt: str, none: str = "-") -> str:
    return none if x is None else format(x, fmt)


def law_label(summary: dict) -> str:
    """The law's name with its params, e.g. ``lqr.py:LQR (q_V=1.0)`` (a summary or meta)."""
    params = summary.get("law_params") or {}
    inner = ", ".join(f"{k}={json.dumps(v)}" for k, v in params.items())
    return summary["controller"] + (f" ({inner})" if inner else "")


def format_summary(summary: dict) -> str:
    """The summary as plain-text tables."""
    stop = summary.get("stop_reason")
    lines = [
        f"run: {summary['scenario']}  plant: {summary['plant']} ({summary['environment']})  "
        f"trigger: {summary['trigger']}  controller: {law_label(summary)}",
        f"t_end = {_f(summary['t_end_s'], '.3f')} s  completed: {summary['completed']}"
        + (f"  stopped ({summary.get('stop_category')}): {stop}" if stop else ""),
        f"settling bands: {summary['settle_bands']['m/s']:g} m/s, {summary['settle_bands']['deg']:g} deg;"
        f"  Tc = {summary['prescribed_time_s']:g} s",
        "",
        f"{'UAV':>3} {'var':>5} {'unit':>4} {'settle [s]':>10} {'max err >settle':>15} {'max err >Tc':>11} "
        f"{'viol':>6} {'margin':>9}",
    ]
    for u in summary["uavs"]:
        for name, tr in u["tracking"].items():
            c = u["constraints"][name]
            lines.append(
                f"{u['uav']:>3} {name:>5} {tr['unit']:>4} {_f(tr['settling_time_s'], '.3f', 'never'):>10} "
                f"{_f(tr['max_abs_error_after_settling'], '.4f'):>15} {_f(tr['max_abs_error_after_Tc'], '.4f'):>11} "
                f"{c['violations']:>6} {_f(c['worst_margin'], '.3f'):>9}")
    lines += ["", f"{'UAV':>3} {'channel':>9} {'events':>7} {'min gap [s]':>12} {'median gap [s]':>15} "
                  f"{'1-step gaps':>11}"]
    for u in summary["uavs"]:
        for ch, e in u["events"].items():
            share = "-" if e["one_step_share"] is None else f"{100 * e['one_step_share']:.1f} %"
            lines.append(f"{u['uav']:>3} {ch:>9} {e['count']:>7} {_f(e['min_inter_event_s'], '.4f'):>12} "
                         f"{_f(e['median_inter_event_s'], '.4f'):>15} {share:>11}")
    lines += ["", f"{'UAV':>3} {'int|T| [kN s]':>14} {'int|delta| [deg s]':>19} {'peak |T| [N]':>13} "
                  f"{'peak |delta| [deg]':>19} {'peak |w| [deg/s]':>17} {'finite':>6}"]
    for u in summary["uavs"]:
        e, p = u["effort"], u["peaks"]
        lines.append(f"{u['uav']:>3} {e['thrust_Ns'] / 1e3:>14.3f} {e['surfaces_deg_s']:>19.2f} "
                     f"{_f(p['thrust_held_N'], '.1f'):>13} {_f(p['surface_held_deg'], '.2f'):>19} "
                     f"{_f(p['rate_degps'], '.2f'):>17} {str(p['finite']):>6}")
    cl = summary.get("command_limits")
    if cl:
        rng = "; ".join(f"{key.rsplit('_', 1)[0]} {quantity(c[0])} .. {quantity(c[1])} {key.rsplit('_', 1)[1]} "
                        f"(limits {lim[0]:g} .. {lim[1]:g})" for key, c, lim in
                        ((k, cl["commanded"][k], cl["limits"][k]) for k in cl["commanded"]))
        lines += ["", f"commanded (T_cmd_N, *_cmd_rad): {rng}; limits: {cl['source']}"]
    elif summary["uavs"] and all("command_ranges" in u for u in summary["uavs"]):
        ranges = [u["command_ranges"] for u in summary["uavs"]]
        parts = []
        for key in ranges[0]:
            lo = min((r[key][0] for r in ranges if r[key][0] is not None), default=None)
            hi = max((r[key][1] for r in ranges if r[key][1] is not None), default=None)
            name, unit = key.rsplit("_", 1)
            parts.append(f"{name} {quantity(lo)} .. {quantity(hi)} {unit}")
        lines += ["", f"commanded (T_cmd_N, *_cmd_rad): {'; '.join(parts)}; {NO_LIMITS}"]
    team = summary.get("team")
    if team:
        lines += ["", f"team: settling {_f(team['settling_time_s'], '.3f', 'never')} s, "
                      f"violations {team['violations']}, events thrust {team['events']['thrust']}, "
                      f"surfaces {team['events']['surfaces']}"]
    return "\n".join(lines)
