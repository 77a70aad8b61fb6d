"""SIGINT and SIGTERM during a run: noted, acted on by check(), a second one at once."""

import signal

import pytest

from ptetc_fdm.sim.signals import StopSignals


def test_a_signal_is_noted_and_raised_once_by_check():
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    with StopSignals() as sigs:
        sigs.check()                                  # nothing yet
        signal.raise_signal(signal.SIGTERM)
        assert sigs.signum == signal.SIGTERM and sigs.name == "SIGTERM" and not sigs.raised
        with pytest.raises(KeyboardInterrupt):
            sigs.check()
        sigs.check()                                  # once: the run is already ending
        assert sigs.raised
    assert {s: signal.getsignal(s) for s in before} == before


def test_a_second_signal_acts_at_once():
    with pytest.raises(KeyboardInterrupt):
        with StopSignals() as sigs:
            signal.raise_signal(signal.SIGINT)
            signal.raise_signal(signal.SIGINT)       # Python's own handler: KeyboardInterrupt
    assert sigs.signum == signal.SIGINT and signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_an_ignored_signal_stays_ignored():
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with StopSignals() as sigs:
            signal.raise_signal(signal.SIGINT)
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
        assert sigs.signum is None
    finally:
        signal.signal(signal.SIGINT, old)


def test_the_callers_own_handler_hears_of_it_at_the_step_boundary():
    heard = []

    def callers(signum, frame):
        heard.append(signum)
    old = signal.signal(signal.SIGTERM, callers)
    try:
        with StopSignals() as sigs:
            signal.raise_signal(signal.SIGTERM)
            assert heard == []                        # noted only, not acted on
            with pytest.raises(KeyboardInterrupt):
                sigs.check()
            assert heard == [signal.SIGTERM]
        assert signal.getsignal(signal.SIGTERM) is callers
    finally:
        signal.signal(signal.SIGTERM, old)
