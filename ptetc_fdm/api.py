"""The Python API: load a scenario, change it, fly it in memory, look at the results.

    sc = load("scenarios/paper.yaml")
    res = simulate(sc.with_changes({"triggers.thrust_N.a_rel": 0.4}), plant="analytic")
    res.log, res.events       # pandas DataFrames with the columns of log.csv and events.csv
    res.summary, res.meta     # the dicts of summary.json and meta.json
    res.plot()                # the figure set as matplotlib Figures
    res.save("runs/mine")     # the run directory `ptetc run` writes

Nothing is written unless asked. ``ptetc run`` is :func:`run`. While numba compiles
(a first run), one line on stderr says so, as on the command line. docs/api.md.
"""

from __future__ import annotations

import json
from functools import cached_property
from pathlib import Path

import numpy as np

from ptetc_fdm.analysis.summary import SUMMARY_FILE, require_pyarrow, summary_of
from ptetc_fdm.control.law_types import SIGNAL_DESCRIPTIONS
from ptetc_fdm.errors import ConfigError, SimulationStopped
from ptetc_fdm.jit import announce_compilation
from ptetc_fdm.plants import make_plant
from ptetc_fdm.plants.base import OBS_DESCRIPTIONS
from ptetc_fdm.scenario import schema
from ptetc_fdm.scenario.schema import Scenario
from ptetc_fdm.sim import runner
from ptetc_fdm.sim.loop import ArrayRecorder
from ptetc_fdm.sim.precompile import log_kernels_aside
from ptetc_fdm.sim.record import read_back, write_table_csv
from ptetc_fdm.sim.rundir import RunDirectory

#: Formats of a run directory's log and events tables.
FORMATS = ("csv", "parquet")
DATA_DICTIONARY_FILE = Path(__file__).resolve().parents[1] / "docs" / "data-dictionary.md"


def load(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        A scenario YAML file (scenarios/paper.yaml), or the name of a shipped one
        ('paper', 'paper.yaml': ``ptetc scenarios`` lists them); a file of that name
        in the working directory comes first.

    Returns
    -------
    Scenario
        Immutable; :meth:`Scenario.with_changes` makes changed copies.

    Raises
    ------
    ConfigError
        Naming the file, the field and what is wrong.
    """
    return schema.load(path)


def build(scenario: Scenario, plant: str | None = None, trigger: str | None = None,
          environment: str | None = None, controller: str | None = None) -> runner.Setup:
    """Every object of a closed-loop run, sampled on its time grid (no plant yet).

    Parameters
    ----------
    scenario : Scenario
        With a ``controller`` section.
    plant : {'analytic', 'jsbsim'}, optional
        Default: the scenario's ``plant``.
    trigger : {'periodic', 'fixed', 'relative'}, optional
        Default: the scenario's ``triggers.kind`` (the baseline with ``sampling:
        periodic``: periodic).
    environment : {'matched', 'standard'}, optional
        JSBSim's environment; default: the scenario's.
    controller : str, optional
        The law: 'ptetc', 'baseline', 'package.module:Class', 'file.py:Class' or a name
        of the entry-point group ptetc_fdm.laws (docs/controllers.md); default: the
        scenario's ``controller.law``.

    Returns
    -------
    Setup
        What :func:`simulate` and :func:`run` fly.
    """
    announce_compilation()      # (one line on stderr when kernels compile, as `ptetc` says it)
    return runner.build(scenario, plant=plant, trigger=trigger, environment=environment, law=controller)


def _setup(scenario, **options) -> runner.Setup:
    if isinstance(scenario, runner.Setup):
        given = [k for k, v in options.items() if v is not None]
        if given:
            raise TypeError(f"{', '.join(given)} given with a Setup (pass them to build)")
        return scenario
    return build(scenario, **options)


def simulate(scenario: Scenario | runner.Setup, plant: str | None = None, trigger: str | None = None,
             environment: str | None = None, controller: str | None = None,
             progress: bool = False) -> Result:
    """Fly a closed-loop scenario in memory (no files).

    Parameters
    ----------
    scenario : Scenario or Setup
        A Scenario (built here with the options) or a Setup from :func:`build`.
    plant, trigger, environment, controller : str, optional
        As for :func:`build` (only with a Scenario).
    progress : bool
        A progress bar on a terminal.

    Returns
    -------
    Result
        Also for a run that stops part-way (a state leaving its band with
        ``stop_on_band_exit``, a non-finite value): ``result.completed`` is then False
        and ``result.meta["stop_reason"]`` says why; nothing is raised.

    Raises
    ------
    ConfigError
        Bad scenario or options.
    Exception
        Any other error of the plant or the law, as raised (no Result).
    """
    result = _fly(_setup(scenario, plant=plant, trigger=trigger, environment=environment,
                         controller=controller), progress)
    if result.stop is not None and not isinstance(result.stop, SimulationStopped):
        raise result.stop
    return result


def _fly(setup: runner.Setup, progress: bool) -> Result:
    """The run as a Result; whatever ended it early (any exception) in ``result.stop``."""
    announce_compilation()
    scen = setup.scenario
    rec = ArrayRecorder(setup.grid.shape[0], scen.n_uav, applied=setup.logs_applied)
    bar, tick = runner._progress(setup.grid.shape[0]) if progress else (None, None)
    stop = None
    plant = make_plant(setup.plant_kind, setup.params, scen.n_uav, scen.dt_s, setup.environment,
                       scen.aircraft, setup.actuators,
                       scen.wind_spec(), scen.n_steps)
    try:
        runner.fly_into(setup, plant, rec, None if tick is None else lambda k, *_: tick(k))
    except BaseException as exc:  # noqa: BLE001 - kept with the partial result; simulate re-raises
        stop = exc
    finally:
        plant.close()
        if bar is not None:
            bar.close()
    return Result(setup, rec, stop)


def run(scenario: Scenario | runner.Setup, out: str | Path, plant: str | None = None,
        trigger: str | None = None, environment: str | None = None, controller: str | None = None,
        format: str = "csv", progress: bool = False, force: bool = False) -> dict:
    """Fly a closed-loop scenario into a run directory, as ``ptetc run`` does.

    Parameters
    ----------
    scenario : Scenario or Setup
        As for :func:`simulate`.
    out : str or Path
        The run directory: log and events tables, meta.json, summary.json, figures/.
    plant, trigger, environment, controller : str, optional
        As for :func:`build` (only with a Scenario).
    format : {'csv', 'parquet'}
        The tables' format. CSV is written while the run goes on; Parquet (needs
        pyarrow) when it ends, from memory.
    progress : bool
        A progress bar on a terminal.
    force : bool
        Replace the run directory at ``out`` (docs/runs.md; a used ``out`` is refused
        otherwise).

    Returns
    -------
    dict
        The summary (summary.json).

    Raises
    ------
    SimulationStopped
        After writing the directory, when the run stopped part-way (``ptetc run`` exits 1).
    """
    if format not in FORMATS:
        raise ConfigError(out, "format", f"unknown format {format!r}; expected {', '.join(FORMATS)}")
    setup = _setup(scenario, plant=plant, trigger=trigger, environment=environment, controller=controller)
    if format == "csv":
        with log_kernels_aside():       # (a first run: compiled beside the loop's kernels)
            return runner.run(setup, Path(out), progress=progress, force=force)
    require_pyarrow(Path(out) / "log.parquet")
    with RunDirectory(out, force) as rd, log_kernels_aside():   # (runner.run's rules: lock, refusals, rename)
        result = _fly(setup, progress)
        result.save(rd.start(), format=format)
    if result.stop is not None:
        raise result.stop
    return result.summary


def default_run_dir(setup: runner.Setup) -> Path:
    """runs/<scenario>-<plant>-<trigger>[-baseline]: where ``ptetc run`` writes by default
    (the scenario name made one safe path component: :func:`ptetc_fdm.sim.runner.default_out`).

    Parameters
    ----------
    setup : Setup
        From :func:`build`.

    Returns
    -------
    Path
        Relative to the working directory.
    """
    return runner.default_out(setup)


class Result:
    """A closed-loop run held in memory (made by :func:`simulate`).

    Parameters
    ----------
    setup : Setup
        What was flown (``setup.scenario`` the Scenario).
    recorder : ArrayRecorder
        The run's per-step arrays (full precision).
    stop : Exception or None
        What ended the run early (a SimulationStopped), None if it completed.

    Attributes
    ----------
    meta : dict
        meta.json: scenario, plant, environment, trigger, controller, completed,
        stop_reason, ...

    Notes
    -----
    ``log`` and ``events`` hold the values the CSV files hold (10 significant digits,
    as read back), so ``summary`` equals what ``ptetc analyze`` computes from a saved
    run, CSV or Parquet. Each is computed on first use.
    """

    def __init__(self, setup: runner.Setup, recorder: ArrayRecorder, stop: Exception | None):
        self.setup = setup
        self._recorder = recorder
        self.stop = stop
        self.meta = runner._meta(setup, stop)

    def __repr__(self) -> str:
        m = self.meta
        state = "completed" if self.completed else f"stopped: {m['stop_reason']}"
        return (f"<Result {m['scenario']} on {m['plant']}, {m['controller']}/{m['trigger']}, "
                f"{self._recorder.n} steps, {state}>")

    @property
    def completed(self) -> bool:
        """Whether the run reached the end of its time grid."""
        return self.stop is None

    @cached_property
    def log(self) -> pd.DataFrame:
        """log.csv as a DataFrame: one row per logged step and UAV, columns LOG_HEADER."""
        import pandas as pd     # (on first use: `ptetc run` does without it)

        header, table = self._log_table
        frame = pd.DataFrame(read_back(table), columns=list(header), copy=False)
        frame["uav"] = frame["uav"].astype(np.int64)
        return frame

    @cached_property
    def _log_table(self):
        return runner.log_table(self.setup, self._recorder, self.setup.scenario.log_every)

    @cached_property
    def events(self) -> pd.DataFrame:
        """events.csv as a DataFrame: one row per transmission, in time order, then UAV,
        thrust before surfaces; the other channel's values NaN."""
        rec = self._recorder
        n = rec.n
        k, i, ch = np.nonzero(np.stack([rec.fired_thrust[:n], rec.fired_surf[:n]], axis=-1))
        net = "sent" in rec.extra               # with actuator links: the values sent, not held
        sent_t = rec.extra["sent"][:, :, 0] if net else rec.thrust_held
        sent_d = rec.extra["sent"][:, :, 1:] if net else rec.surf_held
        thrust = np.where(ch == 0, sent_t[k, i], np.nan)
        surf = np.where((ch == 1)[:, None], sent_d[k, i], np.nan)
        cols = runner.EVENT_COLUMNS
        import pandas as pd

        frame = pd.DataFrame({cols[0]: read_back(rec.t[k]), cols[1]: (i + 1).astype(np.int64),
                              cols[2]: np.array(["thrust", "surfaces"], dtype=object)[ch],
                              cols[3]: read_back(thrust),
                              **{c: read_back(surf[:, j]) for j, c in enumerate(cols[4:])}})
        if net:
            from ptetc_fdm.world.network import STATUS_NAMES
            status = rec.extra["net_status"][k, i, ch]
            frame["status"] = np.array(STATUS_NAMES, dtype=object)[status]
            frame["t_delivered_s"] = read_back(rec.extra["net_deliver"][k, i, ch])
        return frame

    @cached_property
    def summary(self) -> dict:
        """summary.json: settling, errors, band violations, events, effort per UAV and team."""
        return summary_of(self.log, self.events, json.loads(json.dumps(self.meta)))

    def to_pandas(self) -> dict[str, pd.DataFrame]:
        """The results as DataFrames.

        Returns
        -------
        dict
            'log' and 'events' (:attr:`log`, :attr:`events`) and 'summary': one row per
            UAV, the per-UAV entries of :attr:`summary` flattened ('tracking.V.settling_time_s', ...).
        """
        import pandas as pd

        return {"log": self.log, "events": self.events,
                "summary": pd.json_normalize(self.summary["uavs"], sep=".")}

    def save(self, out: str | Path, format: str = "csv") -> Path:
        """Write the run directory ``ptetc run`` writes: log and events tables, meta.json,
        summary.json and figures/ (none when the scenario's ``analysis.figures`` is false).

        Parameters
        ----------
        out : str or Path
            Created if needed; tables of the other format there are removed.
        format : {'csv', 'parquet'}
            CSV: the bytes ``ptetc run`` writes. Parquet (needs pyarrow): the values of
            :attr:`log` and :attr:`events`.

        Returns
        -------
        Path
            ``out``.
        """
        if format not in FORMATS:
            raise ConfigError(out, "format", f"unknown format {format!r}; expected {', '.join(FORMATS)}")
        out = Path(out)
        if format == "parquet":
            require_pyarrow(out / "log.parquet")
        out.mkdir(parents=True, exist_ok=True)
        for stem in ("log", "events"):
            for other in FORMATS:
                if other != format:
                    (out / f"{stem}.{other}").unlink(missing_ok=True)
        if format == "csv":
            header, table = self._log_table
            write_table_csv(out / "log.csv", header, table, int_columns=(1,))
            runner.write_events(out / "events.csv", self._recorder)
        else:
            self.log.to_parquet(out / "log.parquet", index=False)
            self.events.to_parquet(out / "events.parquet", index=False)
        (out / "meta.json").write_text(json.dumps(self.meta, indent=2) + "\n")
        (out / SUMMARY_FILE).write_text(json.dumps(self.summary, indent=2) + "\n")
        if self.setup.scenario.analysis.figures:
            self.plot(out / "figures")
        return out

    def plot(self, out: str | Path | None = None) -> list:
        """The figure set of ``ptetc run`` (states and bands, tracking errors, inter-event
        times, event counts, the 3-D trajectories and the ground track).

        Parameters
        ----------
        out : str or Path, optional
            A folder to write the PNG files into.

        Returns
        -------
        list
            Without ``out``: the six matplotlib Figures (open; nothing written), in the
            order of ``analysis.plots.FIGURE_FILES``. With ``out``: the paths of the files written.
        """
        from ptetc_fdm.analysis.plots import plot_run_figures

        label = self.meta["plant"]
        spec = self.setup.scenario.wind_spec()
        wind = None
        if spec is not None:
            mean = spec.deterministic(self.setup.grid[:self._recorder.n]).mean(axis=0)
            wind = (float(mean[0]), float(mean[1]))
        return plot_run_figures([(label, self.log)], [(label, self.events)],
                                None if out is None else Path(out),
                                self.meta["settle_bands"], self.meta["prescribed_time_s"], wind)


def data_dictionary() -> pd.DataFrame:
    """Every column of log.csv and events.csv with its unit and meaning.

    Returns
    -------
    DataFrame
        Columns file, column, unit, meaning; log.csv's columns in their order, then
        events.csv's.
    """
    import pandas as pd

    from ptetc_fdm.sim import effects

    known = {**runner.LOG_DESCRIPTIONS, **OBS_DESCRIPTIONS, **SIGNAL_DESCRIPTIONS, **effects.DESCRIPTIONS}
    rows = [("log.csv", c, *known[c]) for c in runner.LOG_HEADER + runner.APPLIED_COLUMNS
                                                + effects.MEAS_COLUMNS + effects.SENT_COLUMNS]
    events = {**runner.EVENT_DESCRIPTIONS, **effects.EVENT_DESCRIPTIONS}
    rows.append(("log.csv", runner.LAW_SIGNAL_COLUMN, *runner.LAW_SIGNAL_DESCRIPTION))
    rows += [("events.csv", c, *events[c]) for c in runner.EVENT_COLUMNS + effects.NETWORK_EVENT_COLUMNS]
    rows += [("wind.csv", c, *runner.WIND_DESCRIPTIONS[c]) for c in runner.WIND_COLUMNS]
    return pd.DataFrame(rows, columns=["file", "column", "unit", "meaning"])


def data_dictionary_markdown() -> str:
    """docs/data-dictionary.md: :func:`data_dictionary` as Markdown tables."""
    table = data_dictionary()
    lines = ["# Data dictionary: the columns of log.csv, events.csv and wind.csv", "",
             "Generated by `python -m ptetc_fdm.api` from the column tuples and their",
             "descriptions in the code (plants.OBS_DESCRIPTIONS, control.law_types.SIGNAL_DESCRIPTIONS,",
             "sim.runner.LOG_DESCRIPTIONS, EVENT_DESCRIPTIONS and WIND_DESCRIPTIONS); a test fails when this file is",
             "stale. SI units; the suffix of a column name is its unit (`_mps` m/s, `_radps` rad/s,",
             "`_spm` s/m, `_s2pm2` s^2/m^2, `_pm` 1/m, `_prad` 1/rad). Parquet runs",
             "(`ptetc run --format parquet`) hold the same columns and values.", ""]
    for name, rows in table.groupby("file", sort=False):
        intro = {"log.csv": "one row per logged step and UAV (every `log_every`-th step)",
                 "events.csv": "one row per transmission of a channel by a UAV",
                 "wind.csv": "only under wind (a `wind:` section; docs/wind.md), one row per logged "
                             "step and UAV; the cross-check's wind.csv has its first eight columns"}[name]
        lines += [f"## {name}: {intro}", "", "| column | unit | meaning |", "|---|---|---|"]
        lines += [f"| `{r.column}` | {r.unit or '-'} | {r.meaning} |" for r in rows.itertuples()]
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    DATA_DICTIONARY_FILE.write_text(data_dictionary_markdown())
    print(f"wrote {DATA_DICTIONARY_FILE}")
