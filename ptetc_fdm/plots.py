"""Figures. Angles shown in degrees; every axis carries its unit."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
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


def plot_crosscheck(t, ref: np.ndarray, other: np.ndarray, uav: int, path: Path, env: str) -> None:
    """Overlay of every observed state, analytic vs JSBSim, for one UAV (ref, other: (K, 15))."""
    fig, axes = plt.subplots(5, 3, figsize=(13, 14), sharex=True)
    for j, (ax, name) in enumerate(zip(axes.ravel(), OBS_NAMES)):
        label, k = display_name(name)
        a, b = ref[:, j], other[:, j]
        if name in ("phi_rad", "theta_rad", "psi_rad"):
            a, b = np.unwrap(a), np.unwrap(b)
        ax.plot(t, a * k, lw=1.6, label="analytic (RK4)")
        ax.plot(t, b * k, lw=1.0, ls="--", label=f"JSBSim ({env})")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    axes[0, 0].legend(loc="best", fontsize=8)
    fig.suptitle(f"Open-loop cross-check, UAV {uav}")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


# --- figures of a closed-loop run (the paper's Fig. 2, 4, 5) -------------------------

_TRACKED = (("V", "V_mps", "speed V [m/s]", 1.0), ("phi", "phi_rad", "roll phi [deg]", RAD2DEG),
            ("theta", "theta_rad", "pitch theta [deg]", RAD2DEG), ("psi", "psi_rad", "yaw psi [deg]", RAD2DEG))


def _uav_colors(n):
    cmap = plt.get_cmap("tab10")
    return [cmap(i % 10) for i in range(n)]


def plot_states_with_bands(runs, path: Path) -> None:
    """Fig. 2a-d: speed and attitudes of every UAV, their references and bands.

    ``runs`` is a list of (label, log DataFrame); several runs are overlaid
    (solid, dashed, dotted...)."""
    fig, axes = plt.subplots(4, 1, figsize=(10, 12), sharex=True)
    styles = ["-", "--", ":", "-."]
    for ax, (name, col, label, k) in zip(axes, _TRACKED):
        for r, (run_label, log) in enumerate(runs):
            uavs = sorted(log["uav"].unique())
            for uav, color in zip(uavs, _uav_colors(len(uavs))):
                rows = log[log["uav"] == uav]
                t = rows["t_s"].to_numpy()
                unit = col.split("_")[-1]
                tag = f"UAV {uav}" + (f" ({run_label})" if len(runs) > 1 else "")
                ax.plot(t, rows[col] * k, color=color, ls=styles[r % 4], lw=1.2, label=tag)
                if r == 0:
                    ax.plot(t, rows[f"{name}_lo_{unit}"] * k, color=color, lw=0.8, alpha=0.5, ls="-.")
                    ax.plot(t, rows[f"{name}_hi_{unit}"] * k, color=color, lw=0.8, alpha=0.5, ls="-.")
            if r == 0:
                rows = log[log["uav"] == uavs[0]]
                ax.plot(rows["t_s"], rows[f"{col.split('_')[0]}_d_{col.split('_')[-1]}"] * k,
                        color="k", lw=1.0, ls=":", label="reference")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best", fontsize=8, ncol=2)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("States, references (dotted) and constraint bands (dash-dot)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_tracking_errors(runs, path: Path, bands: dict, tc: float) -> None:
    """Fig. 2e-h: tracking errors x_i - x_d of every UAV, with the settling band and Tc."""
    fig, axes = plt.subplots(4, 2, figsize=(13, 12), sharex="col")
    styles = ["-", "--", ":", "-."]
    for row, (name, col, label, k) in enumerate(_TRACKED):
        ref = f"{col.split('_')[0]}_d_{col.split('_')[-1]}"
        band = bands["m/s" if name == "V" else "deg"]
        for r, (run_label, log) in enumerate(runs):
            uavs = sorted(log["uav"].unique())
            for uav, color in zip(uavs, _uav_colors(len(uavs))):
                rows = log[log["uav"] == uav]
                tag = f"UAV {uav}" + (f" ({run_label})" if len(runs) > 1 else "")
                for ax in axes[row]:
                    ax.plot(rows["t_s"], (rows[col] - rows[ref]) * k, color=color, ls=styles[r % 4],
                            lw=1.1, label=tag)
        unit = "m/s" if name == "V" else "deg"
        for j, ax in enumerate(axes[row]):
            ax.axhspan(-band, band, color="g", alpha=0.12, lw=0)
            ax.axvline(tc, color="r", lw=0.8, ls="--")
            ax.grid(alpha=0.3)
            if j == 1:
                ax.set_xlim(0, min(2 * tc, float(runs[0][1]["t_s"].max())))
        axes[row, 0].set_ylabel(f"{name}_i - {name}_d [{unit}]")
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[0, 0].set_title("whole run")
    axes[0, 1].set_title(f"first {2 * tc:g} s (green: settling band, red: Tc)")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_inter_event_times(runs_events, path: Path) -> None:
    """Fig. 4: inter-event intervals of every UAV, thrust and surfaces."""
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    markers = ["o", "x", "^", "s"]
    for ax, ch in zip(axes, ("thrust", "surfaces")):
        for r, (run_label, events) in enumerate(runs_events):
            uavs = sorted(events["uav"].unique())
            for uav, color in zip(uavs, _uav_colors(len(uavs))):
                t = np.sort(events.loc[(events["uav"] == uav) & (events["channel"] == ch), "t_s"].to_numpy())
                if t.size > 1:
                    tag = f"UAV {uav}" + (f" ({run_label})" if len(runs_events) > 1 else "")
                    ax.plot(t[1:], np.diff(t) * 1e3, ls="none", marker=markers[r % 4], ms=2,
                            color=color, label=tag)
        ax.set_yscale("log")
        ax.set_ylabel(f"{ch} inter-event time [ms]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(loc="best", fontsize=8, markerscale=3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Inter-event intervals")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_event_counts(counts: dict, path: Path) -> None:
    """Fig. 5: event counts per UAV and channel; ``counts[label][(uav, channel)] = n``."""
    labels = list(counts)
    keys = sorted({k for c in counts.values() for k in c})
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(keys) + 2), 4.5))
    width = 0.8 / max(len(labels), 1)
    x = np.arange(len(keys))
    for r, label in enumerate(labels):
        vals = [counts[label].get(k, 0) for k in keys]
        bars = ax.bar(x + (r - (len(labels) - 1) / 2) * width, vals, width, label=label)
        ax.bar_label(bars, fontsize=7)
    ax.set_xticks(x, [f"UAV {u}\n{ch}" for u, ch in keys])
    ax.set_ylabel("events [count]")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    ax.set_title("Event counts")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_run_figures(runs, runs_events, outdir: Path, bands: dict, tc: float) -> list[Path]:
    """The whole figure set for one run or an overlay of several; returns the files."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    files = [outdir / "states_bands.png", outdir / "tracking_errors.png",
             outdir / "inter_event_times.png", outdir / "event_counts.png"]
    plot_states_with_bands(runs, files[0])
    plot_tracking_errors(runs, files[1], bands, tc)
    plot_inter_event_times(runs_events, files[2])
    counts = {label: {(int(u), ch): int(n) for (u, ch), n in ev.groupby(["uav", "channel"]).size().items()}
              for label, ev in runs_events}
    plot_event_counts(counts, files[3])
    return files


def plot_run_dir(run: Path, out: Path | None = None) -> list[Path]:
    """The figure set of one run directory, into run/figures (or ``out``)."""
    from ptetc_fdm.analysis import read_run

    log, events, meta = read_run(run)
    return plot_run_figures([(meta["plant"], log)], [(meta["plant"], events)],
                            out or Path(run) / "figures", meta["settle_bands"], meta["prescribed_time_s"])
