"""A run's summary, computed from its log.csv and events.csv alone.

`ptetc run` writes its CSVs and then calls :func:`summarize` on them, so
`ptetc analyze` on the same directory reproduces summary.json exactly, for a
complete run and for one that stopped part-way.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

#: Tracked variables: (name, state column, reference column, display unit factor, unit).
TRACKED = (
    ("V", "V_mps", "V_d_mps", 1.0, "m/s"),
    ("phi", "phi_rad", "phi_d_rad", 180.0 / np.pi, "deg"),
    ("theta", "theta_rad", "theta_d_rad", 180.0 / np.pi, "deg"),
    ("psi", "psi_rad", "psi_d_rad", 180.0 / np.pi, "deg"),
)
CHANNELS = ("thrust", "surfaces")
SUMMARY_FILE = "summary.json"


def read_run(run: Path) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """log.csv, events.csv and meta.json of a run directory (or of log.csv's folder)."""
    run = Path(run)
    if run.is_file():
        run = run.parent
    log = pd.read_csv(run / "log.csv")
    events = pd.read_csv(run / "events.csv")
    meta = json.loads((run / "meta.json").read_text())
    return log, events, meta


def settling_time(t: np.ndarray, err: np.ndarray, band: float) -> float | None:
    """First time after which |err| <= band to the end of the log (None if it never settles)."""
    outside = np.flatnonzero(np.abs(err) > band)
    if outside.size == 0:
        return float(t[0])
    if outside[-1] == len(t) - 1:
        return None
    return float(t[outside[-1] + 1])


def band_margins(x: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Distance to the nearer band limit (negative outside the band)."""
    return np.minimum(x - lo, hi - x)


def inter_event_stats(times: np.ndarray) -> dict:
    gaps = np.diff(np.sort(times))
    if gaps.size == 0:
        return {"min_inter_event_s": None, "median_inter_event_s": None}
    return {"min_inter_event_s": float(gaps.min()), "median_inter_event_s": float(np.median(gaps))}


def summarize(run: Path) -> dict:
    """The summary of a run, from its CSV logs and meta.json only."""
    log, events, meta = read_run(run)
    bands = meta["settle_bands"]
    tc = meta["prescribed_time_s"]
    summary = {
        "scenario": meta["scenario"],
        "plant": meta["plant"],
        "environment": meta["environment"],
        "trigger": meta["trigger"],
        "controller": meta["controller"],
        "completed": meta["completed"],
        "stop_reason": meta.get("stop_reason"),
        "t_end_s": float(log["t_s"].max()),
        "settle_bands": bands,
        "prescribed_time_s": tc,
        "uavs": [],
    }
    adaptive = [c for c in log.columns if c.startswith(("lam_", "g_hat"))]
    for uav, rows in log.groupby("uav", sort=True):
        t = rows["t_s"].to_numpy()
        entry = {"uav": int(uav), "tracking": {}, "constraints": {}, "events": {}}
        for name, col, ref, scale, unit in TRACKED:
            err = (rows[col] - rows[ref]).to_numpy()
            band = bands[unit]
            ts = settling_time(t, err * scale, band)
            after_tc = np.abs(err[t >= tc]) * scale
            entry["tracking"][name] = {
                "band": band,
                "unit": unit,
                "settling_time_s": ts,
                "max_abs_error_after_settling": None if ts is None else float(np.max(np.abs(err[t >= ts]) * scale)),
                "max_abs_error_after_Tc": float(after_tc.max()) if after_tc.size else None,
                "initial_error": float(err[0] * scale),
            }
            m = band_margins(rows[col].to_numpy(), rows[f"{name}_lo_{col.split('_')[-1]}"].to_numpy(),
                             rows[f"{name}_hi_{col.split('_')[-1]}"].to_numpy()) * scale
            entry["constraints"][name] = {
                "violations": int(np.count_nonzero(m <= 0.0)),
                "worst_margin": float(m.min()),
                "unit": unit,
            }
        ev = events[events["uav"] == uav]
        for ch in CHANNELS:
            times = ev.loc[ev["channel"] == ch, "t_s"].to_numpy()
            entry["events"][ch] = {"count": int(times.size), **inter_event_stats(times)}
        entry["thrust_command_range_N"] = [float(rows["T_cmd_N"].min()), float(rows["T_cmd_N"].max())]
        entry["final_adaptive"] = {c: float(rows[c].iloc[-1]) for c in adaptive}
        summary["uavs"].append(entry)
    return summary


def write_summary(run: Path) -> dict:
    summary = summarize(run)
    (Path(run) / SUMMARY_FILE).write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def format_summary(summary: dict) -> str:
    """The summary as a plain-text table."""
    lines = [
        f"run: {summary['scenario']}  plant: {summary['plant']} ({summary['environment']})  "
        f"trigger: {summary['trigger']}  controller: {summary['controller']}",
        f"t_end = {summary['t_end_s']:.3f} s  completed: {summary['completed']}"
        + (f"  stopped: {summary['stop_reason']}" if summary["stop_reason"] else ""),
        "",
        f"{'UAV':>3} {'var':>5} {'band':>6} {'settle [s]':>10} {'max err >Tc':>11} {'viol':>5} {'margin':>8}",
    ]
    for u in summary["uavs"]:
        for name, tr in u["tracking"].items():
            c = u["constraints"][name]
            ts = "never" if tr["settling_time_s"] is None else f"{tr['settling_time_s']:.3f}"
            mx = "-" if tr["max_abs_error_after_Tc"] is None else f"{tr['max_abs_error_after_Tc']:.4f}"
            lines.append(f"{u['uav']:>3} {name:>5} {tr['band']:>4g}{tr['unit']:<3}{ts:>9} {mx:>11} "
                         f"{c['violations']:>5} {c['worst_margin']:>8.3f}")
    lines += ["", f"{'UAV':>3} {'channel':>9} {'events':>7} {'min gap [s]':>12} {'median gap [s]':>15}"]
    for u in summary["uavs"]:
        for ch, e in u["events"].items():
            mn = "-" if e["min_inter_event_s"] is None else f"{e['min_inter_event_s']:.4f}"
            md = "-" if e["median_inter_event_s"] is None else f"{e['median_inter_event_s']:.4f}"
            lines.append(f"{u['uav']:>3} {ch:>9} {e['count']:>7} {mn:>12} {md:>15}")
    return "\n".join(lines)
