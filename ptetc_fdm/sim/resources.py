"""What a run will cost before it flies: the size of its log and the memory it needs.

:func:`estimate` counts from the scenario alone (steps, UAVs, columns, ``log_every``);
:func:`check_log_size` refuses a run whose log.csv would exceed a limit, with one line
that names ``duration_s`` and ``log_every`` (``ptetc run`` and ``ptetc validate`` call
it before anything is written). The limit: ``--max-log-size`` on the command line, else
the environment variable PTETC_MAX_LOG_BYTES, else DEFAULT_MAX_LOG_BYTES; a size is a
number of bytes with an optional suffix k, M, G or T (powers of 1000).
"""

from __future__ import annotations

import os
import re
from typing import NamedTuple

from ptetc_fdm.aircraft.params import coefficient_file, load_actuators, load_propulsion
from ptetc_fdm.errors import ConfigError
from ptetc_fdm.sim.runner import KEPT_COLUMNS, log_columns

#: The default limit of log.csv: 2 GB, what a laptop's disk and an editor can take.
DEFAULT_MAX_LOG_BYTES = 2_000_000_000
ENV_MAX_LOG_BYTES = "PTETC_MAX_LOG_BYTES"
#: Mean bytes per value of log.csv, separator included ('%.10g': at most 18; the
#: paper scenario's log has 13.1).
LOG_BYTES_PER_VALUE = 13.5
#: Memory of a run that does not depend on its length: the interpreter, numpy, numba's
#: kernels, pandas and matplotlib (~200 MB), and the blocks of recorder and inputs.
RAM_BASE_BYTES = 250_000_000
#: Memory per grid step kept for the whole run: the time grid and the references.
RAM_PER_STEP_BYTES = 72
_SUFFIX = {"": 1, "k": 10 ** 3, "m": 10 ** 6, "g": 10 ** 9, "t": 10 ** 12}


class Estimate(NamedTuple):
    """A run's steps, logged rows (one per logged step and UAV), log.csv bytes and peak
    memory (bytes; the log's rows kept for the summary included, events not)."""

    steps: int
    log_rows: int
    log_bytes: int
    ram_bytes: int


def estimate(scenario) -> Estimate:
    """The estimate for a scenario (:class:`ptetc_fdm.scenario.schema.Scenario`); the
    columns are those the logger writes (:func:`ptetc_fdm.sim.runner.log_columns`)."""
    steps = scenario.n_steps
    every = scenario.log_every
    rows = -(-steps // every) * scenario.n_uav
    table = coefficient_file(scenario.aircraft)
    columns = log_columns(scenario, load_actuators(table) is not None or load_propulsion(table) is not None)
    log_bytes = int(rows * len(columns) * LOG_BYTES_PER_VALUE)
    ram = RAM_BASE_BYTES + RAM_PER_STEP_BYTES * steps + 8 * len(KEPT_COLUMNS) * rows
    return Estimate(steps, rows, log_bytes, ram)


def parse_size(text: str, where: str) -> int:
    """'2G', '500M', '1e9', '123456' -> bytes; ConfigError(where, '', ...) otherwise."""
    m = re.fullmatch(r"\s*([0-9]+(?:\.[0-9]*)?(?:[eE][0-9]+)?)\s*([kKmMgGtT]?)[bB]?\s*", str(text))
    if not m:
        raise ConfigError(where, "", f"{text!r} is not a size (bytes, or a number with k, M, G or T)")
    value = float(m.group(1)) * _SUFFIX[m.group(2).lower()]
    if not 0 < value < 1e18:
        raise ConfigError(where, "", f"{text!r}: the size must be positive and below 1e18 bytes")
    return int(value)


def max_log_bytes(option: str | None = None) -> int:
    """The limit: ``option`` (from --max-log-size), else $PTETC_MAX_LOG_BYTES, else the default."""
    if option is not None:
        return parse_size(option, "--max-log-size")
    env = os.environ.get(ENV_MAX_LOG_BYTES)
    if env is not None:
        return parse_size(env, ENV_MAX_LOG_BYTES)
    return DEFAULT_MAX_LOG_BYTES


def _human(n: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


def check_log_size(scenario, limit: int | None = None) -> Estimate:
    """The estimate, or ConfigError (one line naming duration_s and log_every, the
    estimate and the limit) when log.csv would exceed ``limit`` (default :func:`max_log_bytes`)."""
    limit = max_log_bytes() if limit is None else limit
    est = estimate(scenario)
    if est.log_bytes > limit:
        every_needed = -(-est.log_bytes * scenario.log_every // limit)
        raise ConfigError(
            scenario.source, "log_every",
            f"duration_s {scenario.duration_s:g} at dt_s {scenario.dt_s:g} with log_every "
            f"{scenario.log_every} gives a log.csv of ~{_human(est.log_bytes)} ({est.log_rows} rows; "
            f"run memory ~{_human(est.ram_bytes)}), over the limit of {_human(limit)}: raise "
            f"log_every to {every_needed} or more, shorten duration_s, or raise the limit "
            f"(--max-log-size, ${ENV_MAX_LOG_BYTES})")
    return est
