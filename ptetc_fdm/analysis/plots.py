"""Figures. Angles shown in degrees; every axis carries its unit."""

from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from ptetc_fdm.plants import OBS_NAMES  # noqa: E402

RAD2DEG = 180.0 / np.pi


def display_name(column: str) -> tuple[str, float]:
    """Column name in display units and the factor from SI: 'phi_rad' -> ('phi [deg]', 57.3)."""
    base, _, unit = column.rpartition("_")
    if unit == "rad":
        return f"{base} [deg]", RAD2DEG
    if unit == "radps":
        return f"{base} [deg/s]", RAD2DEG
    return f"{base} [{unit.replace('mps', 'm/s')}]", 1.0


#: Colours of the cross-check's two plants (and of their difference).
CROSSCHECK_COLOURS = ("C0", "C3", "k")


def plot_crosscheck(t, ref: np.ndarray, other: np.ndarray, uav: int, path: Path, env: str,
                    tolerance_pct: dict | None = None):
    """Every observed state of one UAV, analytic vs JSBSim (ref, other: (K, 15)), each
    with a panel of the difference JSBSim - analytic below it and, with ``tolerance_pct``
    ({state: delta%}), the tolerance as a band: delta% of max |analytic| (the NESC metric
    of studies/crosscheck.py). Long series as envelopes (:func:`draw_series`). With
    ``path`` None the Figure is returned open."""
    fig = plt.figure(figsize=(14, 20))
    grid = fig.add_gridspec(10, 3, height_ratios=[2, 1] * 5, hspace=0.12)
    c_ref, c_other, c_diff = CROSSCHECK_COLOURS
    first = None
    for j, name in enumerate(OBS_NAMES):
        label, k = display_name(name)
        a, b = ref[:, j], other[:, j]
        if name in ("phi_rad", "theta_rad", "psi_rad"):
            a, b = np.unwrap(a), np.unwrap(b)
        row, col = 2 * (j // 3), j % 3
        ax = fig.add_subplot(grid[row, col], sharex=first)
        first = first or ax
        dx = fig.add_subplot(grid[row + 1, col], sharex=first)
        draw_series(ax, t, a * k, c_ref, lw=2.2, label="analytic (RK4)")
        draw_series(ax, t, b * k, c_other, lw=1.0, ls="--", label=f"JSBSim ({env})")
        draw_series(dx, t, (b - a) * k, c_diff, lw=0.9, label="JSBSim - analytic")
        if tolerance_pct and name in tolerance_pct:
            with np.errstate(invalid="ignore"):
                tol = tolerance_pct[name] / 100.0 * float(np.nanmax(np.abs(a))) * k
            if np.isfinite(tol) and tol > 0:
                dx.axhspan(-tol, tol, color="g", alpha=0.12, lw=0, zorder=0,
                           label=f"tolerance {tolerance_pct[name]:g} % of max|analytic|")
                lim = max(2.5 * tol, float(np.nanmax(np.abs((b - a) * k))) * 1.15) if np.isfinite(b - a).any() else tol
                dx.set_ylim(-lim, lim)
        ax.set_ylabel(label)
        dx.set_ylabel("diff " + label[label.index("["):])
        ax.tick_params(labelbottom=False)
        for x in (ax, dx):
            x.grid(alpha=0.3)
        if j >= 12:
            dx.set_xlabel("t [s]")
        else:
            dx.tick_params(labelbottom=False)
        if j == 0:
            ax.legend(loc="best", fontsize=8)
            dx.legend(loc="best", fontsize=7)
    fig.suptitle(f"Open-loop cross-check, UAV {uav} (below each state: JSBSim - analytic, green: the tolerance)")
    fig.subplots_adjust(left=0.06, right=0.98, top=0.96, bottom=0.04, wspace=0.25)
    if path is None:
        return fig
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# --- figures of a closed-loop run (the paper's Fig. 2-5) ------------------------------

_TRACKED = (("V", "V_mps", "speed V [m/s]", 1.0), ("phi", "phi_rad", "roll phi [deg]", RAD2DEG),
            ("theta", "theta_rad", "pitch theta [deg]", RAD2DEG), ("psi", "psi_rad", "yaw psi [deg]", RAD2DEG))
_STYLES = ["-", "--", ":", "-."]
_MARKERS = ["o", "x", "^", "s"]
#: The paper's claim: consensus within 0.6 s (Section 4).
PAPER_CONSENSUS_S = 0.6


def _uav_colors(n):
    cmap = plt.get_cmap("tab10")
    return [cmap(i % 10) for i in range(n)]


def _zoom(runs, zoom_s):
    t_end = max(float(log["t_s"].max()) for _, log in runs)
    return None if zoom_s is None or zoom_s >= t_end else float(zoom_s)


def _tag(uav, run_label, n_runs):
    return f"UAV {uav}" + (f" ({run_label})" if n_runs > 1 else "")


def _per_uav(log, columns):
    """{uav: {column: array}} for the given columns (one groupby per run)."""
    cols = ["t_s"] + [c for c in columns if c != "t_s"]
    return {int(u): {c: rows[c].to_numpy() for c in cols} for u, rows in log.groupby("uav", sort=True)}


def _window(arrs, t_max):
    """The arrays of one UAV cut to t <= t_max (None: whole run)."""
    if t_max is None:
        return arrs
    n = int(np.searchsorted(arrs["t_s"], t_max, side="right"))
    return {c: v[:n] for c, v in arrs.items()}


#: Resolution of the figures written (dots per inch).
DPI = 90
#: Width in pixels of one bin of an envelope: a series with more than ENVELOPE_MIN
#: samples per bin is drawn as the band between the smallest and the largest sample of
#: each bin (every extreme kept) and the line of each bin's mean; others as a plain line.
ENVELOPE_PX = 4
ENVELOPE_MIN = 16
#: Opacity of an envelope band (translucent: the series below stay visible).
BAND_ALPHA = 0.22


def _bins(ax) -> int:
    """The number of envelope bins across ``ax`` as it will be saved (DPI)."""
    fig = ax.get_figure()
    width_px = ax.get_position().width * fig.get_figwidth() * DPI
    return max(int(width_px / ENVELOPE_PX), 50)


def envelope(t, y, bins: int):
    """(t first, t last, lo, hi, mean) of ``y`` in ``bins`` runs of equal numbers of samples, in time
    order; None when the series has no more than
    ENVELOPE_MIN * bins samples. Non-finite samples are left out (a run of them only: NaN)."""
    n = t.shape[0]
    if n <= ENVELOPE_MIN * bins:
        return None
    size = -(-n // bins)
    runs = -(-n // size)
    pad = runs * size - n
    yp = np.concatenate([np.asarray(y, float), np.full(pad, np.nan)]).reshape(runs, size)
    yp = np.where(np.isfinite(yp), yp, np.nan)
    tp = np.concatenate([t, np.full(pad, t[-1])]).reshape(runs, size)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return (tp[:, 0], tp[:, -1], np.nanmin(yp, axis=1), np.nanmax(yp, axis=1),
                np.nanmean(yp, axis=1))


def _thin(t, y, bins: int = 2000):
    """(t, y) of a line through every extreme: itself up to 2 * bins samples, else the
    smallest and the largest sample of each of ``bins`` runs of samples, in time order
    (for markers and smooth lines such as references and bands)."""
    n = t.shape[0]
    if n <= 2 * bins:
        return t, y
    size = -(-n // bins)
    padded = np.concatenate([y, np.full(bins * size - n, y[-1])]).reshape(bins, size)
    start = np.arange(bins) * size
    with np.errstate(all="ignore"):
        lo = np.minimum(start + np.nanargmin(np.where(np.isnan(padded), np.inf, padded), axis=1), n - 1)
        hi = np.minimum(start + np.nanargmax(np.where(np.isnan(padded), -np.inf, padded), axis=1), n - 1)
    idx = np.unique(np.concatenate([[0, n - 1], lo, hi]))
    return t[idx], y[idx]


def draw_series(ax, t, y, color, label=None, ls="-", lw=1.1, band=True):
    """A long series as its envelope (band, min to max per bin, and the bins' mean line),
    a short one as a line; returns whether a band was drawn."""
    env = envelope(t, y, _bins(ax)) if band else None
    if env is None:
        ax.plot(*_thin(t, y), color=color, ls=ls, lw=lw, label=label)
        return False
    t0, t1, lo, hi, mean = env
    # the band over each bin's whole time (from its first to its last sample), the mean at its middle
    ax.fill_between(np.column_stack([t0, t1]).ravel(), np.repeat(lo, 2), np.repeat(hi, 2), color=color,
                    alpha=BAND_ALPHA, lw=0)
    ax.plot(0.5 * (t0 + t1), mean, color=color, ls=ls, lw=lw, label=label)
    return True


def band_handle(color="0.45"):
    """The legend entry of the envelopes."""
    from matplotlib.patches import Patch

    return Patch(facecolor=color, alpha=BAND_ALPHA + 0.1, lw=0,
                 label=f"min-max over {ENVELOPE_PX} px (line: mean)")


def fixed_layout(fig, left=0.8, right=0.25, bottom=0.55, top=0.75, wgap=0.85, hgap=0.65):
    """Place fig's grid of axes by margins and gaps in inches: tight_layout would draw the
    whole figure once more to measure it, half of a figure's cost (issue 21)."""
    w, h = fig.get_size_inches()
    grid = fig.axes[0].get_subplotspec().get_gridspec()
    rows, cols = grid.get_geometry()
    axes_w = (w - left - right - (cols - 1) * wgap) / cols
    axes_h = (h - bottom - top - (rows - 1) * hgap) / rows
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                        wspace=wgap / axes_w, hspace=hgap / axes_h)


def _save(fig, path):
    """Write and close fig; returns path (with path None: keeps fig open and returns it)."""
    if path is None:
        return fig
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _distinct_bands(per, lo_c, hi_c):
    """[(uavs, arrays)] of the UAVs' constraint bands, UAVs with the same band together."""
    groups = []
    for uav, arrs in per.items():
        for uavs, first in groups:
            if np.array_equal(first[lo_c], arrs[lo_c]) and np.array_equal(first[hi_c], arrs[hi_c]):
                uavs.append(uav)
                break
        else:
            groups.append(([uav], arrs))
    return groups


def _uav_list(uavs) -> str:
    return ("UAV " if len(uavs) == 1 else "UAVs ") + ", ".join(str(u) for u in uavs)


def plot_states_with_bands(runs, path: Path, zoom_s: float | None = 1.0):
    """Fig. 2a-d / Fig. 3: speed and attitudes of every UAV, their references and bands.

    ``runs`` is a list of (label, log DataFrame); several runs are overlaid (solid,
    dashed, dotted...). The bands and the reference are those of the first run. With
    ``zoom_s`` a second column shows the first zoom_s seconds. Long series are drawn as
    envelopes (:func:`draw_series`)."""
    zoom = _zoom(runs, zoom_s)
    ncol = 2 if zoom else 1
    fig, axes = plt.subplots(4, ncol, figsize=(10 + 5 * (ncol - 1), 12), squeeze=False)
    cols = [c for _, col, _, _ in _TRACKED for c in (col,)]
    extra = [f"{n}_{side}_{col.split('_')[-1]}" for n, col, _, _ in _TRACKED for side in ("lo", "hi")]
    refs = [f"{col.split('_')[0]}_d_{col.split('_')[-1]}" for _, col, _, _ in _TRACKED]
    data = [(lab, _per_uav(log, cols + extra + refs)) for lab, log in runs]
    banded = False
    for row, (name, col, label, k) in enumerate(_TRACKED):
        unit = col.split("_")[-1]
        lo_c, hi_c, ref_c = f"{name}_lo_{unit}", f"{name}_hi_{unit}", refs[row]
        for j, ax in enumerate(axes[row]):
            t_max = zoom if j == 1 else None
            for r, (run_label, per) in enumerate(data):
                colors = dict(zip(per, _uav_colors(len(per))))
                for uav, arrs in per.items():
                    a = _window(arrs, t_max)
                    banded |= draw_series(ax, a["t_s"], a[col] * k, colors[uav], ls=_STYLES[r % 4], lw=1.2,
                                          label=_tag(uav, run_label, len(runs)))
                if r == 0:
                    for uavs, arrs in _distinct_bands(per, lo_c, hi_c):
                        a = _window(arrs, t_max)
                        c = colors[uavs[0]]
                        ax.plot(*_thin(a["t_s"], a[lo_c] * k), color=c, lw=1.0, alpha=0.8, ls="-.",
                                label=f"constraint band, {_uav_list(uavs)}")
                        ax.plot(*_thin(a["t_s"], a[hi_c] * k), color=c, lw=1.0, alpha=0.8, ls="-.")
                    a = _window(next(iter(per.values())), t_max)
                    ax.plot(*_thin(a["t_s"], a[ref_c] * k), color="k", lw=1.0, ls=":", label="reference")
            ax.set_ylabel(label)
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
            if t_max is not None:
                ax.set_xlim(0.0, t_max)
    for row in range(4):
        handles, labels = axes[row, 0].get_legend_handles_labels()
        if row == 0 and banded:
            handles, labels = handles + [band_handle()], labels + [band_handle().get_label()]
        keep = [i for i, lab in enumerate(labels) if row == 0 or lab.startswith("constraint")]
        axes[row, 0].legend([handles[i] for i in keep], [labels[i] for i in keep], loc="best", fontsize=7,
                            ncol=2, framealpha=0.85)
    axes[0, 0].set_title("whole run")
    if zoom:
        axes[0, 1].set_title(f"first {zoom:g} s")
    fig.suptitle("States (band: min-max of each bin, line: its mean), references and constraint bands")
    fixed_layout(fig)
    return _save(fig, path)


def plot_tracking_errors(runs, path: Path, bands: dict, tc: float, zoom_s: float | None = 1.0):
    """Fig. 2e-h: tracking errors x_i - x_d of every UAV, with the settling band, Tc and
    (in the zoom on the first ``zoom_s`` seconds) the paper's 0.6 s; long series as
    envelopes (:func:`draw_series`)."""
    from matplotlib.patches import Patch

    zoom = _zoom(runs, zoom_s)
    ncol = 2 if zoom else 1
    fig, axes = plt.subplots(4, ncol, figsize=(6.5 * ncol + 0.5, 12), squeeze=False)
    t_end = max(float(log["t_s"].max()) for _, log in runs)
    cols = [c for _, col, _, _ in _TRACKED for c in (col, f"{col.split('_')[0]}_d_{col.split('_')[-1]}")]
    data = [(lab, _per_uav(log, cols)) for lab, log in runs]
    banded = False
    for row, (name, col, label, k) in enumerate(_TRACKED):
        ref = f"{col.split('_')[0]}_d_{col.split('_')[-1]}"
        unit = "m/s" if name == "V" else "deg"
        band = bands[unit]
        for j, ax in enumerate(axes[row]):
            t_max = zoom if j == 1 else None
            for r, (run_label, per) in enumerate(data):
                for (uav, arrs), color in zip(per.items(), _uav_colors(len(per))):
                    a = _window(arrs, t_max)
                    banded |= draw_series(ax, a["t_s"], (a[col] - a[ref]) * k, color, ls=_STYLES[r % 4],
                                          lw=1.1, label=_tag(uav, run_label, len(runs)))
            ax.axhspan(-band, band, color="g", alpha=0.10, lw=0, zorder=0)
            if tc <= (zoom if j == 1 else t_end):
                ax.axvline(tc, color="r", lw=0.9, ls="--")
            if j == 1:
                ax.set_xlim(0, zoom)
                ax.axvline(PAPER_CONSENSUS_S, color="m", lw=0.9, ls="--")
            ax.grid(alpha=0.3)
            ax.set_ylabel(f"{name}_i - {name}_d [{unit}]")
            ax.set_xlabel("t [s]")
    for j in range(ncol):
        handles, labels = axes[0, j].get_legend_handles_labels()
        marks = [Patch(facecolor="g", alpha=0.25, lw=0,
                       label=f"settling band +-{bands['m/s']:g} m/s, +-{bands['deg']:g} deg")]
        marks.append(plt.Line2D([], [], color="r", lw=0.9, ls="--", label=f"Tc = {tc:g} s"))
        if j == 1:
            marks.append(plt.Line2D([], [], color="m", lw=0.9, ls="--",
                                    label=f"the paper's {PAPER_CONSENSUS_S:g} s"))
        elif banded:
            marks.append(band_handle())
        axes[0, j].legend(handles + marks, labels + [m.get_label() for m in marks], loc="best", fontsize=7,
                          ncol=2, framealpha=0.85)
    axes[0, 0].set_title("whole run")
    if zoom:
        axes[0, 1].set_title(f"first {zoom:g} s")
    fig.suptitle("Tracking errors (band: min-max of each bin, line: its mean)")
    fixed_layout(fig)
    return _save(fig, path)


def plot_inter_event_times(runs_events, path: Path):
    """Fig. 4: inter-event intervals of every UAV, thrust and surfaces (a marker per
    event up to PLOT_POINTS events, else the shortest and the longest gap of each of
    PLOT_POINTS / 2 equal runs of events, as :func:`_thin` draws lines)."""
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for ax, ch in zip(axes, ("thrust", "surfaces")):
        for r, (run_label, events) in enumerate(runs_events):
            uavs = sorted(events["uav"].unique())
            for uav, color in zip(uavs, _uav_colors(len(uavs))):
                t = np.sort(events.loc[(events["uav"] == uav) & (events["channel"] == ch), "t_s"].to_numpy())
                if t.size > 1:
                    ax.plot(*_thin(t[1:], np.diff(t) * 1e3), ls="none", marker=_MARKERS[r % 4], ms=2,
                            color=color, label=_tag(uav, run_label, len(runs_events)))
        ax.set_yscale("log")
        # plain numbers (1, 10, 100) and no minor labels: the log axis's mathtext labels cost
        # half of this figure's drawing time
        ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_ylabel(f"{ch} inter-event time [ms]")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3, which="both")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize=7, markerscale=3)
    axes[-1].xaxis.set_tick_params(labelbottom=True)
    axes[0].xaxis.set_tick_params(labelbottom=True)
    fig.suptitle("Inter-event intervals")
    fixed_layout(fig, top=0.55)
    return _save(fig, path)


def event_counts(events) -> dict:
    """{(uav, channel): count} of an events DataFrame."""
    return {(int(u), ch): int(n) for (u, ch), n in events.groupby(["uav", "channel"]).size().items()}


def plot_event_counts(counts: dict, path: Path, title: str = "Event counts"):
    """Fig. 5: event counts per UAV and channel; ``counts[label][(uav, channel)] = n``."""
    labels = list(counts)
    keys = sorted({k for c in counts.values() for k in c})
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(keys) + 2), 4.5))
    width = 0.8 / max(len(labels), 1)
    x = np.arange(len(keys))
    for r, label in enumerate(labels):
        vals = [counts[label].get(k, 0) for k in keys]
        color = plt.get_cmap("tab10")(r % 10)
        bars = ax.bar(x + (r - (len(labels) - 1) / 2) * width, vals, width, label=label,
                      color=(*color[:3], 0.45), edgecolor=color, lw=1.2)
        ax.bar_label(bars, fontsize=7)
    ax.set_xticks(x, [f"UAV {u}\n{ch}" for u, ch in keys])
    ax.set_xlabel("UAV and channel")
    ax.set_ylabel("events [count]")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    ax.set_title(title)
    fixed_layout(fig, bottom=0.8, top=0.75)
    return _save(fig, path)


FIGURE_FILES = ("states_bands.png", "tracking_errors.png", "inter_event_times.png", "event_counts.png",
                "trajectory_3d.png", "ground_track.png")


def plot_run_figures(runs, runs_events, outdir: Path | None, bands: dict, tc: float, wind_ne=None,
                     title: str = "") -> list:
    """The whole figure set for one run or an overlay of several; returns the files (with
    ``outdir`` None: the open matplotlib Figures, nothing written). ``wind_ne``: the mean
    (north, east) wind in m/s for the arrow of the trajectory figures (None: none); ``title``
    a line under each figure's title (the run: scenario, plant, law). Written files are drawn
    two at a time where the machine can (:func:`_draw`)."""
    from ptetc_fdm.analysis.trajectory import plot_ground_track, plot_trajectory_3d

    if outdir is None:
        files = [None] * len(FIGURE_FILES)
    else:
        Path(outdir).mkdir(parents=True, exist_ok=True)
        files = [Path(outdir) / name for name in FIGURE_FILES]
    jobs = [lambda: _titled(plot_states_with_bands(runs, None), files[0], title),
            lambda: _titled(plot_tracking_errors(runs, None, bands, tc), files[1], title),
            lambda: _titled(plot_inter_event_times(runs_events, None), files[2], title),
            lambda: _titled(plot_event_counts({label: event_counts(ev) for label, ev in runs_events}, None),
                            files[3], title),
            lambda: _titled(plot_trajectory_3d(runs, None, wind_ne), files[4], title),
            lambda: _titled(plot_ground_track(runs, None, wind_ne), files[5], title)]
    if outdir is None:
        return [job() for job in jobs]
    _draw(jobs[1:3] + jobs[5:], jobs[0:1] + jobs[3:5])      # (about half of the drawing time each)
    return files


def _titled(fig, path, title: str):
    """fig with ``title`` after its title (or, with none, as its title above the axes'
    titles), then :func:`_save`."""
    if title:
        sup = fig.get_suptitle()
        fig.suptitle(f"{sup}: {title}" if sup else title)
    return _save(fig, path)


def run_title(meta: dict) -> str:
    """'scenario, plant (environment), trigger, law NAME' of a run's meta (its params when
    they are short, else their count: meta.json has them)."""
    from ptetc_fdm.analysis.summary import law_label
    from ptetc_fdm.control.laws import short_name

    env = "" if meta.get("plant") != "jsbsim" else f" ({meta.get('environment')})"
    law = law_label({**meta, "controller": short_name(str(meta.get("controller")))})
    if len(law) > 40:
        law = f"{short_name(str(meta.get('controller')))} ({len(meta['law_params'])} params)"
    return f"{meta.get('scenario')}, {meta.get('plant')}{env}, {meta.get('trigger')}, law {law}"


def _draw(mine, aside) -> None:
    """Run the drawing jobs ``mine`` and ``aside`` (each writes one file), ``aside`` in a
    forked child while this process runs ``mine`` (matplotlib draws on one core).
    Without a second core or fork, or with other threads running (a fork would copy
    their locks), all here; and here again what the child did not finish (its errors
    then raised as usual)."""
    import os
    import threading

    if not hasattr(os, "fork") or (os.cpu_count() or 1) < 2 or threading.active_count() > 1:
        for job in mine + aside:
            job()
        return
    pid = os.fork()
    if pid == 0:                                # the child: draw, then leave without cleanup
        code = 1
        try:
            for job in aside:
                job()
            code = 0
        finally:
            os._exit(code)
    try:
        for job in mine:
            job()
    finally:
        _, status = os.waitpid(pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        for job in aside:
            job()


def run_labels(metas: list[dict], dirs: list[Path]) -> list[str]:
    """Labels telling runs apart: the meta fields that differ (plant, trigger, controller,
    scenario), else the directory names."""
    keys = [k for k in ("scenario", "plant", "environment", "controller", "trigger")
            if len({str(m.get(k)) for m in metas}) > 1]
    if not keys or len(metas) == 1:
        return [metas[0].get("plant", Path(dirs[0]).name)] if len(metas) == 1 else [Path(d).name for d in dirs]
    labels = [", ".join(str(m.get(k)) for k in keys) for m in metas]
    return labels if len(set(labels)) == len(labels) else [Path(d).name for d in dirs]


def plot_run_dir(run: Path, out: Path | None = None, data=None) -> list[Path]:
    """The figure set of one run directory, into run/figures (or ``out``); from ``data``
    (the ``log`` and ``events`` the run kept in memory, with the directory's meta.json)
    instead of the CSVs when given."""
    if data is None:
        return plot_runs([run], out or Path(run) / "figures")
    import json

    from ptetc_fdm.analysis.trajectory import mean_wind

    meta = json.loads((Path(run) / "meta.json").read_text())
    label = run_labels([meta], [Path(run)])[0]
    return plot_run_figures([(label, data.log)], [(label, data.events)], out or Path(run) / "figures",
                            meta["settle_bands"], meta["prescribed_time_s"], mean_wind(run), run_title(meta))


def plot_runs(runs: list[Path], out: Path, labels: list[str] | None = None) -> list[Path]:
    """The figure set of one run or the overlays of several run directories, into ``out``."""
    from ptetc_fdm.analysis.summary import read_run, run_dir
    from ptetc_fdm.analysis.trajectory import mean_wind

    dirs = [run_dir(r) for r in runs]
    data = [read_run(d) for d in dirs]
    metas = [m for _, _, m in data]
    labels = labels or run_labels(metas, dirs)
    return plot_run_figures([(lab, log) for lab, (log, _, _) in zip(labels, data)],
                            [(lab, ev) for lab, (_, ev, _) in zip(labels, data)],
                            out, metas[0]["settle_bands"], metas[0]["prescribed_time_s"], mean_wind(dirs[0]),
                            run_title(metas[0]) if len(metas) == 1 else "")
