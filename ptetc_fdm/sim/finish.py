"""The end of a run: summary.json, figures/ and report.html, by a child forked before the loop.

pandas and matplotlib take ~1 s to import and to draw a first figure, and a run's own
process needs neither to fly. :class:`Finisher`, started before the loop, forks a child
that imports them and draws a throw-away figure on the machine's other core while the
loop flies; when the loop ends, the run hands it the kept log columns (shared memory)
and the event times, and it writes the three results and sends back the summary.
Without fork, a second core, or with threads running (:func:`ptetc_fdm.sim.blocks.can_fork`)
the run's process does the same work itself, after the loop; likewise when the child
fails or dies (its error is then raised by the run's own attempt).
"""

from __future__ import annotations

import contextlib
import os
import signal
from multiprocessing.connection import Pipe
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.analysis.summary import KEPT_COLUMNS
from ptetc_fdm.sim.blocks import can_fork, shared_array


class RunData(NamedTuple):
    """What a run's files give back, kept in memory while it runs: ``log`` the columns of
    log.csv the summary and the figures read (:data:`ptetc_fdm.analysis.summary.KEPT_COLUMNS`,
    in the file's order) and ``events`` (t_s, uav, channel) of events.csv, as DataFrames
    equal to what pandas reads from the files."""

    log: object
    events: object


class Kept(NamedTuple):
    """The run's kept log columns, (rows, KEPT_COLUMNS) as log.csv gives them back, and
    its events as arrays (t_s as read back, uav, channel 0 thrust / 1 surfaces)."""

    columns: np.ndarray
    events: tuple


def run_data(kept: Kept) -> RunData:
    """The DataFrames of :class:`RunData` from the arrays of ``kept``."""
    import pandas as pd

    frame = pd.DataFrame({c: kept.columns[:, j] for j, c in enumerate(KEPT_COLUMNS)}, copy=False)
    frame["uav"] = frame["uav"].astype(np.int64)
    t, uav, ch = kept.events
    events = pd.DataFrame({"t_s": t, "uav": uav.astype(np.int64),
                           "channel": np.array(("thrust", "surfaces"), dtype=object)[ch]})
    return RunData(frame, events)


def finish(run: Path, data: RunData, figures: bool = True) -> dict:
    """summary.json, figures/ (unless ``figures`` is false) and report.html of the run
    directory ``run`` (meta.json written) from ``data``; returns the summary."""
    from ptetc_fdm.analysis.plots import plot_run_dir
    from ptetc_fdm.analysis.run_html import write_run_html
    from ptetc_fdm.analysis.summary import write_summary

    summary = write_summary(run, data)
    if figures:
        plot_run_dir(run, data=data)
    write_run_html(run, data=data)
    return summary


def kept_rows(n_steps: int, log_every: int, n_uav: int) -> int:
    """The rows of log.csv of a whole run (those the run keeps columns of)."""
    return len(range(0, n_steps, log_every)) * n_uav


class Finisher:
    """The child that finishes a run (module docstring); a context manager: leaving it
    ends the child if :meth:`finish` was not called.

    ``columns`` (rows, KEPT_COLUMNS) is the array the run keeps its log columns in, made
    here in shared memory before the fork, so that the child sees what the run writes
    into it."""

    def __init__(self, rows: int):
        self.columns = shared_array((rows, len(KEPT_COLUMNS)))
        self._pid = None
        if not can_fork():
            return
        to_child_r, self._to_child = Pipe(duplex=False)
        self._from_child, from_child_w = Pipe(duplex=False)
        pid = os.fork()
        if pid == 0:
            try:
                self._to_child.close()
                self._from_child.close()
                _child(self.columns, to_child_r, from_child_w)
            finally:
                os._exit(1)                     # (never back into the run's code)
        to_child_r.close()
        from_child_w.close()
        self._pid = pid

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def finish(self, run: Path, rows: int, events: tuple, figures: bool = True) -> dict:
        """The run's summary, with summary.json, figures/ (``figures``) and report.html
        written into ``run``: by the child, else here. ``rows``: the rows of ``columns`` filled."""
        if self._pid is not None:
            try:
                self._to_child.send((str(run), rows, events, figures))
                kind, value = self._from_child.recv()
                if kind == "done":
                    return value
            except (EOFError, OSError):         # (the child died: done here instead)
                pass
            finally:
                self.close()
        return finish(Path(run), run_data(Kept(self.columns[:rows], events)), figures)

    def close(self) -> None:
        """End the child (if it still waits) and reap it."""
        if self._pid is None:
            return
        pid, self._pid = self._pid, None
        for end in (self._to_child, self._from_child):
            end.close()                         # (the child reads EOF: it leaves)
        os.waitpid(pid, 0)


_ahead: list = []


@contextlib.contextmanager
def ahead(rows: int):
    """While in the block, the next :func:`started` for ``rows`` takes a Finisher forked
    now (``ptetc run`` starts it before building the run, so that its warm-up also
    overlaps the build); one not taken is ended when the block is left."""
    finisher = Finisher(rows)
    _ahead.append(finisher)
    try:
        yield finisher
    finally:
        if finisher in _ahead:
            _ahead.remove(finisher)
        finisher.close()


def started(rows: int) -> Finisher:
    """The Finisher forked :func:`ahead` for a run of ``rows`` log rows, else a new one."""
    for finisher in _ahead:
        if finisher.columns.shape[0] == rows:
            _ahead.remove(finisher)
            return finisher
    return Finisher(rows)


def warm_up() -> None:
    """Import what :func:`finish` uses and draw one small figure (fonts, the Agg
    renderer and the PNG writer loaded), writing nothing."""
    import io

    import pandas as pd

    from ptetc_fdm.analysis import plots, run_html, summary, trajectory  # noqa: F401

    pd.DataFrame({"uav": [1, 1], "t_s": [0.0, 1.0]}).groupby("uav").size()
    fig, ax = plots.plt.subplots(figsize=(2, 2))
    ax.plot([0.0, 1.0], [0.0, 1.0], label="x [m]")
    ax.legend()
    ax.set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(io.BytesIO(), dpi=plots.DPI)
    plots.plt.close(fig)


def _child(columns: np.ndarray, orders, replies) -> None:
    """The child's life: warm up, wait for the run's end (or EOF: no finish wanted),
    finish it and reply ('done', summary) or ('error', message); never returns."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)            # Ctrl-C and SIGTERM are the run's
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    code = 1
    try:
        try:
            warm_up()
        except Exception:  # noqa: BLE001 - the run's process finishes instead (and raises)
            return
        try:
            message = orders.recv()
        except (EOFError, OSError):
            code = 0
            return
        run, rows, events, figures = message
        try:
            summary = finish(Path(run), run_data(Kept(columns[:rows], events)), figures)
        except BaseException as exc:  # noqa: BLE001 - the run's process does it again and raises
            replies.send(("error", f"{type(exc).__name__}: {exc}"))
            return
        replies.send(("done", summary))
        code = 0
    finally:
        os._exit(code)
