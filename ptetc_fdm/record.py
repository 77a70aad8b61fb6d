"""Logs: preallocated arrays filled during a run, written as CSV.

A run's logs are written whatever happens: the caller writes what was
recorded up to the failure (``rows_used`` marks the end).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

FLOAT_FORMAT = "%.10g"


class TimeSeriesLog:
    """Rows of (time, UAV, values...) for N UAVs, every ``every``-th step."""

    def __init__(self, columns: tuple[str, ...], n_uav: int, n_steps: int, every: int = 1):
        self.columns = tuple(columns)
        self.n_uav = n_uav
        self.every = every
        self.n_samples = n_steps // every + 1
        self.t = np.empty(self.n_samples)
        self.data = np.empty((self.n_samples, n_uav, len(self.columns)))
        self.rows_used = 0

    def wants(self, k: int) -> bool:
        """Whether step k is logged."""
        return k % self.every == 0

    def record(self, t: float, values: np.ndarray) -> None:
        """Store the (N, ncol) values at time t."""
        i = self.rows_used
        self.t[i] = t
        self.data[i] = values
        self.rows_used = i + 1

    def table(self) -> tuple[tuple[str, ...], np.ndarray]:
        """Header and the 2-D table (long format: one row per time and UAV)."""
        m, n = self.rows_used, self.n_uav
        out = np.empty((m * n, 2 + len(self.columns)))
        out[:, 0] = np.repeat(self.t[:m], n)
        out[:, 1] = np.tile(np.arange(1, n + 1), m)
        out[:, 2:] = self.data[:m].reshape(m * n, -1)
        return ("t_s", "uav") + self.columns, out

    def write_csv(self, path: Path) -> None:
        header, table = self.table()
        write_table_csv(path, header, table, int_columns=(1,))


def write_table_csv(path: Path, header, table: np.ndarray, int_columns=()) -> None:
    """Write a float table with a header; integer columns written as integers."""
    fmt = ["%d" if j in int_columns else FLOAT_FORMAT for j in range(len(header))]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, table, fmt=fmt, delimiter=",", header=",".join(header), comments="")
