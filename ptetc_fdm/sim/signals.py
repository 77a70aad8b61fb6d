"""SIGINT and SIGTERM during a run: noted by a handler, acted on between two steps.

A handler that raised at once could land anywhere (half-way through handing a log
block to the log writer, say); this one only notes the signal, and the loop's
per-step hook calls :meth:`StopSignals.check`, which raises there (after calling the
caller's own handler, if there was one). A second signal of the same kind acts at
once, as it would without the handler (for a plant that hangs in a step).
"""

from __future__ import annotations

import signal
import threading

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopSignals:
    """Context manager: while active, SIGINT and SIGTERM set :attr:`signum` (the first
    one received); the handlers in force before are restored on leaving. Outside the
    main thread (where Python cannot install handlers) and for a signal that was
    ignored (SIG_IGN), nothing changes."""

    def __init__(self):
        self.signum: int | None = None
        self.raised = False          # check() raised: the run stopped for the signal
        self._old: dict[int, object] = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for s in SIGNALS:
                if signal.getsignal(s) is not signal.SIG_IGN:
                    self._old[s] = signal.signal(s, self._note)
        return self

    def __exit__(self, *exc):
        for s, old in self._old.items():
            signal.signal(s, old)
        self._old.clear()

    def _note(self, signum, frame):
        if self.signum is None:
            self.signum = signum
            return
        old = self._old.pop(signum, signal.SIG_DFL)      # the second one: as without us
        signal.signal(signum, old)
        if callable(old):
            old(signum, frame)
        else:
            signal.raise_signal(signum)

    def check(self) -> None:
        """Raise KeyboardInterrupt if a signal came (the loop ends the run there and
        keeps its logs). A handler of the caller's in force before (not Python's
        default) is called first, here, so that it hears of the signal too (e.g.
        `ptetc compare` stopping after this run); it may raise instead."""
        if self.signum is not None and not self.raised:
            self.raised = True
            old = self._old.get(self.signum)
            if callable(old) and old is not signal.default_int_handler:
                old(self.signum, None)
            raise KeyboardInterrupt

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name if self.signum is not None else ""
