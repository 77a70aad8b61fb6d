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
