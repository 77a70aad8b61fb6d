"""The formation in space: a 3-D trajectory figure and a ground track of every UAV.

Both from log.csv's NED positions (x_m north, y_m east, altitude -z_m), drawn
north up and east to the right; start (circle) and end (square) marked, time ticks
(dots labelled in s) every TICKS-th of the run, the mean horizontal wind as an arrow
where there is wind.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ptetc_fdm.analysis.plots import _save, _tag, _uav_colors, fixed_layout, plt

#: Time ticks along each track: about this many over the run, at round times.
TICKS = 8
_STYLES = ["-", "--", ":", "-."]


def _tracks(runs):
    """[(run label, {uav: (t, north, east, altitude)})]."""
    out = []
    for label, log in runs:
        per = {}
        for u, rows in log.groupby("uav", sort=True):
            per[int(u)] = tuple(rows[c].to_numpy() for c in ("t_s", "x_m", "y_m")) + (-rows["z_m"].to_numpy(),)
        out.append((label, per))
    return out


def _tick_times(t_end: float) -> np.ndarray:
    """Round times (1, 2, 5 x 10^k s) about TICKS over the run, from 0."""
    if not t_end > 0:
        return np.zeros(1)
    raw = t_end / TICKS
    step = min((m * 10.0 ** np.floor(np.log10(raw)) for m in (1, 2, 5, 10)), key=lambda s: abs(s - raw))
    return np.arange(0.0, t_end + 1e-9, step)


#: Points of a drawn track at most (positions are smooth: every k-th sample, and the last).
TRACK_POINTS = 3000


def _every(t) -> np.ndarray:
    """Indices of the samples drawn: every k-th one and the last."""
    k = max(1, -(-t.shape[0] // TRACK_POINTS))
    return np.unique(np.append(np.arange(0, t.shape[0], k), t.shape[0] - 1))


def _at(t, y, times):
    return np.interp(times, t, y)


def _wind_arrow(ax, wind_ne, xlim, ylim) -> None:
    """The mean horizontal wind (north, east in m/s) as an arrow in the upper left corner,
    its length 1/6 of the view for the largest wind drawn, labelled."""
    n, e = wind_ne
    speed = float(np.hypot(n, e))
    if not speed > 0:
        return
    size = 0.15 * min(xlim[1] - xlim[0], ylim[1] - ylim[0])
    x0 = xlim[0] + 0.12 * (xlim[1] - xlim[0])
    y0 = ylim[1] - 0.15 * (ylim[1] - ylim[0])
    ax.annotate("", xy=(x0 + size * e / speed, y0 + size * n / speed), xytext=(x0, y0),
                arrowprops=dict(arrowstyle="-|>", color="0.2", lw=1.8))
    ax.text(x0, y0 - 0.05 * (ylim[1] - ylim[0]), f"wind {speed:.1g} m/s" if speed < 1 else f"wind {speed:.1f} m/s",
            fontsize=8, color="0.2", ha="left", va="top")


def _relative(per):
    """{uav: (north, east)} minus the team's mean position at each logged time."""
    n = min(len(v[0]) for v in per.values())
    mean_n = np.mean([v[1][:n] for v in per.values()], axis=0)
    mean_e = np.mean([v[2][:n] for v in per.values()], axis=0)
    return {u: (v[1][:n] - mean_n, v[2][:n] - mean_e) for u, v in per.items()}


def plot_ground_track(runs, path: Path | None, wind_ne=None):
    """Ground track (east right, north up, m, equal scales) of every UAV of every run, and
    beside it the same about the team's mean position (the formation's shape); start, end,
    time ticks and the wind arrow (``wind_ne``: mean north, east wind in m/s, or None)."""
    data = _tracks(runs)
    fig, (ax, rel) = plt.subplots(1, 2, figsize=(13, 6.5))
    fixed_layout(fig, top=0.8)
    t_end = max(float(per[u][0][-1]) for _, per in data for u in per)
    ticks = _tick_times(t_end)
    for r, (label, per) in enumerate(data):
        offsets = _relative(per)
        for (uav, (t, n, e, _)), color in zip(per.items(), _uav_colors(len(per))):
            k = _every(t)
            tt = ticks[(ticks > 0) & (ticks <= t[-1])]
            for a, (nn, ee) in ((ax, (n, e)), (rel, offsets[uav])):
                m = len(nn)
                kk = k[k < m]
                a.plot(ee[kk], nn[kk], color=color, ls=_STYLES[r % 4], lw=1.4, label=_tag(uav, label, len(runs)))
                a.plot(ee[0], nn[0], "o", color=color, ms=7, mfc="white", mew=1.6)
                a.plot(ee[-1], nn[-1], "s", color=color, ms=6)
                a.plot(_at(t[:m], ee, tt), _at(t[:m], nn, tt), ".", color=color, ms=6)
                if a is ax and r == 0 and uav == next(iter(per)):
                    for ti, xe, xn in zip(tt, _at(t[:m], ee, tt), _at(t[:m], nn, tt)):
                        a.annotate(f"{ti:g} s", (xe, xn), textcoords="offset points", xytext=(4, 4), fontsize=7)
    for a in (ax, rel):
        a.set_aspect("equal", adjustable="datalim")
        a.grid(alpha=0.3)
    ax.set_xlabel("east y [m]")
    ax.set_ylabel("north x [m]")
    rel.set_xlabel("east y - team mean [m]")
    rel.set_ylabel("north x - team mean [m]")
    ax.plot([], [], "o", color="0.3", mfc="white", ls="none", label="start")
    ax.plot([], [], "s", color="0.3", ls="none", label="end")
    if len(ticks) > 1:
        ax.plot([], [], ".", color="0.3", ls="none", label=f"every {ticks[1] - ticks[0]:g} s")
    ax.legend(loc="best", fontsize=8)
    ax.apply_aspect()           # (the limits after the equal aspect)
    if wind_ne is not None:
        _wind_arrow(ax, wind_ne, ax.get_xlim(), ax.get_ylim())
    ax.set_title("Ground track (NED origin; north up)")
    rel.set_title("About the team's mean position (the formation)")
    return _save(fig, path)


def plot_trajectory_3d(runs, path: Path | None, wind_ne=None):
    """3-D trajectories (east, north, altitude in m) of every UAV, start, end, time ticks,
    their shadows on the lowest altitude, and the wind arrow."""
    data = _tracks(runs)
    fig = plt.figure(figsize=(9, 7.5))
    ax = fig.add_subplot(projection="3d")
    t_end = max(float(per[u][0][-1]) for _, per in data for u in per)
    ticks = _tick_times(t_end)
    floor = min(float(np.nanmin(per[u][3])) for _, per in data for u in per)
    for r, (label, per) in enumerate(data):
        for (uav, (t, n, e, h)), color in zip(per.items(), _uav_colors(len(per))):
            k = _every(t)
            ee, nn, hh = e[k], n[k], h[k]
            ax.plot(ee, nn, hh, color=color, ls=_STYLES[r % 4], lw=1.5, label=_tag(uav, label, len(runs)))
            ax.plot(ee, nn, np.full_like(hh, floor), color=color, lw=0.6, alpha=0.35)
            ax.scatter([e[0]], [n[0]], [h[0]], marker="o", s=40, facecolor="white", edgecolor=color, linewidth=1.5)
            ax.scatter([e[-1]], [n[-1]], [h[-1]], marker="s", s=30, color=color)
            ti = ticks[(ticks > 0) & (ticks <= t[-1])]
            ax.scatter(_at(t, e, ti), _at(t, n, ti), _at(t, h, ti), marker=".", s=25, color=color)
            if r == 0 and uav == next(iter(per)):
                for k, xe, xn, xh in zip(ti, _at(t, e, ti), _at(t, n, ti), _at(t, h, ti)):
                    ax.text(xe, xn, xh, f" {k:g} s", fontsize=7)
    if wind_ne is not None and np.hypot(*wind_ne) > 0:
        xl, yl, zl = ax.get_xlim(), ax.get_ylim(), ax.get_zlim()
        speed = float(np.hypot(*wind_ne))
        size = 0.2 * min(xl[1] - xl[0], yl[1] - yl[0])
        ax.quiver(xl[0], yl[1], zl[1], size * wind_ne[1] / speed, size * wind_ne[0] / speed, 0.0,
                  color="0.2", lw=2, arrow_length_ratio=0.3)
        ax.text(xl[0], yl[1], zl[1], f"  wind {speed:.1f} m/s", fontsize=8, color="0.2")
    ax.plot([], [], "o", color="0.3", mfc="white", ls="none", label="start")
    ax.plot([], [], "s", color="0.3", ls="none", label="end")
    if len(ticks) > 1:
        ax.plot([], [], ".", color="0.3", ls="none", label=f"every {ticks[1] - ticks[0]:g} s")
    ax.set_xlabel("east y [m]")
    ax.set_ylabel("north x [m]")
    ax.set_zlabel("altitude -z [m]")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("Trajectories in space (NED origin; shadows on the lowest altitude)")
    fig.subplots_adjust(left=0.02, right=0.96, bottom=0.04, top=0.9)
    return _save(fig, path)


def mean_wind(run: Path):
    """(north, east) mean wind in m/s of a run's wind.csv, or None without one or when the
    mean is not finite (a stopped run's last rows; no arrow is drawn then)."""
    path = Path(run) / "wind.csv"
    if not path.is_file():
        return None
    from ptetc_fdm.analysis.files import read_csv

    table = read_csv(path, required=("wind_n_mps", "wind_e_mps"))
    mean = float(table["wind_n_mps"].mean()), float(table["wind_e_mps"].mean())
    return mean if np.isfinite(mean).all() else None
