"""The `ptetc` command line."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import traceback
from pathlib import Path

from ptetc_fdm.errors import ConfigError, SimulationStopped, raise_all


def parse_settings(items) -> dict:
    """``--set key=value`` items as {dotted path: value}, each value read as YAML
    ('0.4' a number, 'baseline' a string, '[1, 2]' a list); the schema types it."""
    import yaml

    from ptetc_fdm.yamlfile import read_value

    changes = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError("--set", "", f"expected key=value, got {item!r}")
        try:
            changes[key.strip()] = read_value(text)
        except yaml.YAMLError:
            raise ConfigError("--set", key.strip(), f"not a YAML value: {text!r}") from None
    return changes


def _scenario(args):
    """The scenario file with the --set changes."""
    from ptetc_fdm.scenario import schema as sc

    scen = sc.load(args.scenario)
    law = getattr(args, "law", None)
    if law is not None and scen.controller is not None:
        scen = scen.with_changes({"controller.law": law})
    aircraft = getattr(args, "aircraft", None)
    if aircraft is not None:        # before --set, so that a --set of the aircraft's own values applies to it
        scen = _changed(scen, {"aircraft": aircraft}, "--aircraft")
    if not args.set:
        return scen
    return _changed(scen, parse_settings(args.set), "--set")


def _changed(scen, changes: dict, option: str):
    """scen.with_changes, its errors naming the file and the option that made them."""
    try:
        return scen.with_changes(changes)
    except ConfigError as exc:
        raise_all(ConfigError(f"{e.path} (with {option})", e.field, e.reason) for e in exc.errors)


def _crosscheck(args) -> int:
    from ptetc_fdm.studies.crosscheck import crosscheck, failure_line, format_table

    scen = _scenario(args)
    if scen.open_loop is None:
        raise ConfigError(scen.source, "open_loop", "ptetc crosscheck needs the open-loop inputs both plants fly")
    out = _out(args.out or Path("runs") / f"{scen.name}-crosscheck")
    if args.attribute:
        from ptetc_fdm.studies.crosscheck import attribute, format_attribution

        print(format_attribution(attribute(scen, out)))
        print(f"wrote {out}/attribution.json")
        return 0
    report = crosscheck(scen, out, environment=args.environment, plot=not args.no_plots)
    print(format_table(report))
    print(f"wrote {out}/analytic.csv, jsbsim.csv, crosscheck.json" + ("" if args.no_plots else ", overlay_uav*.png"))
    if report["pass"]:
        return 0
    print(f"ptetc: crosscheck FAIL: {failure_line(report)}", file=sys.stderr)
    return 1


def _run(args) -> int:
    from ptetc_fdm import api
    from ptetc_fdm.sim import finish, resources

    scen = _scenario(args)
    resources.check_log_size(scen, resources.max_log_bytes(args.max_log_size))
    with finish.ahead(finish.kept_rows(scen.n_steps, scen.log_every, scen.n_uav)):   # (it warms up meanwhile)
        return _run_built(args, scen, api.build(scen, plant=args.plant, trigger=args.trigger,
                                                environment=args.environment, controller=args.law))


def _run_built(args, scen, setup) -> int:
    from ptetc_fdm import api
    from ptetc_fdm.analysis.summary import format_summary, limits_line
    from ptetc_fdm.errors import RunInterrupted

    out = Path(args.out) if args.out else api.default_run_dir(setup)
    written = f"wrote {out}/log.{args.format}, events.{args.format}, meta.json, summary.json, figures/"
    try:
        summary = api.run(setup, out, format=args.format, progress=not args.quiet, force=args.force)
    except RunInterrupted as exc:
        print(f"ptetc: {exc}; logs kept in {out}", file=sys.stderr)
        return 128 + exc.signum
    except SimulationStopped as exc:
        if not args.quiet:
            print(written)
        if scen.expected == "stops":
            print(f"ptetc: run stopped, as the scenario declares (expected: stops): {exc}", file=sys.stderr)
            return 1
        raise
    except OSError as exc:      # writing failed part-way (refusals before flying are ConfigErrors)
        print(f"ptetc: error: {exc.filename or out}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(written)
        print(format_summary(summary))
        if limits_line(summary):
            print(f"ptetc: {limits_line(summary)}")
    if scen.expected == "stops":
        print("ptetc: completed, although the scenario declares that it stops (expected: stops)")
    return 0


def _out(path) -> Path:
    """An output directory checked as `ptetc run` checks its --out, before anything is
    written (no symlink, no file, not under a file: sim.rundir.check_out)."""
    from ptetc_fdm.sim.rundir import check_out

    check_out(path)
    return Path(path)


def _positive_option(name: str, value: float | None) -> float | None:
    """An option that must be a finite number > 0 (argparse's float takes 'nan', 'inf')."""
    import math

    if value is not None and not (math.isfinite(value) and value > 0):
        raise ConfigError(name, "", f"must be a finite number > 0, got {value:g}")
    return value


def _check_run_format(path) -> None:
    """A run directory's CSV headers are those the runner writes."""
    from ptetc_fdm.analysis.summary import _columns, check_columns, run_files
    from ptetc_fdm.sim.effects import MEAS_COLUMNS, NETWORK_EVENT_COLUMNS, SENT_COLUMNS
    from ptetc_fdm.sim.runner import APPLIED_COLUMNS, EVENT_COLUMNS, LOG_HEADER

    log_path, events_path = run_files(path)[:2]
    # the columns of the actuators, sensors and network, when they were on, come last
    names = set(_columns(log_path)) | set(_columns(events_path))
    check_columns(path, LOG_HEADER + tuple(c for c in APPLIED_COLUMNS + MEAS_COLUMNS + SENT_COLUMNS if c in names),
                  EVENT_COLUMNS + tuple(c for c in NETWORK_EVENT_COLUMNS if c in names))


def _analyze(args) -> int:
    import json

    import numpy as np

    from ptetc_fdm.analysis.summary import SUMMARY_FILE, compare_with_file, format_summary, run_dir, summarize

    path = Path(args.run)
    bands = {k: v for k, v in (("m/s", _positive_option("--settle-speed", args.settle_speed)),
                               ("deg", _positive_option("--settle-angle", args.settle_angle))) if v is not None}
    _positive_option("--tc", args.tc)
    _check_run_format(path)
    with np.errstate(all="ignore"):     # inf - inf in a damaged log: NaN, reported as null
        summary = summarize(path, settle_bands=bands or None, prescribed_time_s=args.tc)
    # summary.json is read (and a damaged one refused) before anything is printed
    state = None if args.write or (args.json and not args.check) else compare_with_file(summary, path)
    if args.json:
        print(json.dumps(summary, indent=2, allow_nan=False))
    else:
        print(format_summary(summary))
    if args.write:
        target = run_dir(path) / SUMMARY_FILE
        try:
            from ptetc_fdm.sim.record import open_for_writing     # never through a symlink
            with open_for_writing(target, "w") as f:
                f.write(json.dumps(summary, indent=2, allow_nan=False) + "\n")
        except OSError as exc:
            raise ConfigError(target, "", exc.strerror or type(exc).__name__) from None
        print(f"wrote {target}")
        return 0
    if not args.json:
        print(f"\nsummary.json: {state}" + (" (recomputed with other settings or from other logs)"
                                             if state == "differs" else ""))
    return 1 if (args.check and state != "identical") else 0


def _plot(args) -> int:
    import numpy as np

    from ptetc_fdm.analysis.summary import run_dir
    from ptetc_fdm.analysis.plots import plot_runs

    dirs = [run_dir(Path(r)) for r in args.runs]
    for d in dirs:
        _check_run_format(d)
    if args.out:
        out = Path(args.out)
    elif len(dirs) == 1:
        out = dirs[0] / "figures"
    else:
        out = dirs[0].parent / ("overlay-" + "-vs-".join(d.name for d in dirs))
    out = _out(out)                     # never through a symlink, as every command that writes
    labels = args.labels.split(",") if args.labels else None
    if labels is not None and len(labels) != len(dirs):
        raise ConfigError("--labels", "", f"{len(labels)} labels for {len(dirs)} runs")
    try:
        with np.errstate(all="ignore"):     # non-finite values of a stopped run are drawn as gaps
            files = plot_runs(dirs, out, labels)
    except OSError as exc:
        raise ConfigError(exc.filename or out, "", exc.strerror or type(exc).__name__) from None
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def _origin(text: str | None) -> tuple:
    """--origin LAT,LON[,H] (deg, deg, m) checked; the default origin without it."""
    import math

    from ptetc_fdm.analysis.export import DEFAULT_ORIGIN

    if text is None:
        return DEFAULT_ORIGIN
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) not in (2, 3) or not all(math.isfinite(v) for v in values):
        raise ConfigError("--origin", "", f"expected LAT,LON or LAT,LON,H (degrees, degrees, m), got {text!r}")
    if not (-90.0 < values[0] < 90.0 and -180.0 <= values[1] <= 180.0 and abs(values[2:] and values[2] or 0) < 1e5):
        raise ConfigError("--origin", "", f"latitude in (-90, 90), longitude in [-180, 180], |H| < 1e5 m; got {text!r}")
    return tuple(values) + ((0.0,) if len(values) == 2 else ())


def _export(args) -> int:
    from ptetc_fdm.analysis.export import FORMATS, export_run

    if args.format not in FORMATS:
        raise ConfigError("--format", "", f"unknown format {args.format!r}; expected {', '.join(FORMATS)}")
    _check_run_format(Path(args.run))
    out = export_run(Path(args.run), args.format, Path(args.out) if args.out else None, args.force,
                     _origin(args.origin))
    print(f"wrote {out}")
    return 0


def _choices(option: str, value: str | None, allowed: tuple, what: str) -> tuple:
    """A comma-separated option's values (all allowed ones when not given), each checked."""
    chosen = tuple(value.split(",")) if value is not None else allowed
    bad = [c or "''" for c in chosen if c not in allowed]       # ('' and 'a,,b' too: nothing is chosen)
    if bad:
        raise ConfigError(option, "", f"unknown {what}(s) {', '.join(bad)}; expected {', '.join(allowed)}")
    return chosen


def _study_options(p, suffix: str) -> None:
    """The options compare and ladder share (parsed back by :func:`_study`)."""
    p.add_argument("scenario")
    p.add_argument("--out", help=f"output directory (default runs/<name>-{suffix})")
    p.add_argument("--jobs", type=int, default=2, help="parallel runs (default 2; 1: in this process)")
    p.add_argument("--plants", help="comma-separated subset of analytic,jsbsim (default both)")
    p.add_argument("--report-only", action="store_true",
                   help="do not run: write the report from the run directories already in --out")
    _quiet_option(p)
    _law_option(p)
    _aircraft_dir_option(p)
    _add_set(p)


def _law_option(p) -> None:
    p.add_argument("--law", "--controller", dest="law", metavar="LAW",
                   help="the law: ptetc, baseline, package.module:Class, file.py:Class or a registered "
                        "name (default: the scenario's controller.law; docs/controllers.md)")


def _study(args, what: str, suffix: str):
    """The scenario, output directory and plants of a study over many runs (compare, ladder)."""
    from ptetc_fdm.studies.compare import PLANTS

    if args.jobs < 1:
        raise ConfigError("--jobs", "", f"must be a whole number >= 1, got {args.jobs}")
    scen = _scenario(args)
    if scen.controller is None:
        raise ConfigError(args.scenario, "controller", f"a {what} needs a controller section")
    out = _out(args.out or Path("runs") / f"{scen.name}-{suffix}")
    return scen, out, _choices("--plants", args.plants, PLANTS, "plant")


def _compare(args) -> int:
    from ptetc_fdm.studies.compare import REPORT_FILE, compare, format_claims

    scen, out, plants = _study(args, "comparison", "compare")
    if (args.set or args.aircraft) and args.resume:       # meta.json does not record the changes
        raise ConfigError("--resume", "", "cannot tell earlier runs from runs with these "
                          + ("--set changes" if args.set else "--aircraft"))
    report = compare(scen if args.set or args.law or args.aircraft else args.scenario, out, jobs=args.jobs, environment=args.environment,
                     plants=plants, progress=not args.quiet, report_only=args.report_only,
                     resume=args.resume)
    print(format_claims(report))
    print(f"wrote {out}/{REPORT_FILE}, report.csv, report.json, figures/ and one directory per run")
    not_run = [r["name"] for r in report["runs"] if r["status"] == "not run"]
    if not_run:
        print(f"ptetc: interrupted; the report covers the finished runs (not run: {', '.join(not_run)})",
              file=sys.stderr)
        return 130
    failed = [r["name"] for r in report["runs"] if r["status"] == "failed"]
    if failed:
        print(f"ptetc: failed runs: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


def _ladder(args) -> int:
    from ptetc_fdm.studies.compare import KINDS
    from ptetc_fdm.studies.ladder import LADDER_FILE, format_ladder, ladder

    scen, out, plants = _study(args, "ladder", "ladder")
    kinds = _choices("--runs", args.runs, KINDS, "run")
    report = ladder(scen, out, jobs=args.jobs, plants=plants, progress=not args.quiet,
                    report_only=args.report_only, kinds=kinds)
    print(format_ladder(report, plants))
    print(f"wrote {out}/{LADDER_FILE}, ladder.json and one comparison per rung")
    return 0


def _sweep(args) -> int:
    """`ptetc sweep SWEEP.yaml` flies a sweep; `ptetc sweep report DIR` writes its report."""
    from ptetc_fdm.studies.sweep import cli_sweep

    return cli_sweep(args)


def _validate(args) -> int:
    """Every check `run` (controller) and `crosscheck` (open_loop) make, without flying."""
    from ptetc_fdm.aircraft.params import coefficient_file, load_params
    from ptetc_fdm.sim import resources, runner

    scen = _scenario(args)
    if scen.controller is None and scen.open_loop is None:
        raise ConfigError(scen.source, "controller", "neither a controller (for ptetc run) nor open_loop "
                                                     "(for ptetc crosscheck) is given")
    if scen.controller is not None:
        resources.check_log_size(scen, resources.max_log_bytes(args.max_log_size))
        runner.build(scen, trigger=args.trigger, law=args.law)
    else:
        load_params(coefficient_file(scen.aircraft), scen.rate_convention)
    from ptetc_fdm.studies.card import scenario_warning

    warning = scenario_warning(scen)
    if warning:
        print(f"ptetc: warning: {warning}", file=sys.stderr)
    uses = " and ".join(c for c, s in (("run", scen.controller), ("crosscheck", scen.open_loop)) if s)
    uavs = f"{scen.n_uav} UAV" + ("s" if scen.n_uav != 1 else "")
    print(f"{args.scenario}: OK for {uses} ({uavs}, {scen.n_steps} steps of {scen.dt_s} s)")
    return 0


def _aircraft(args) -> int:
    """The aircraft card: trim, modes, integrator margins (ptetc_fdm.studies.card)."""
    from ptetc_fdm.aircraft.params import RATE_CONVENTIONS
    from ptetc_fdm.studies import card

    dt = _positive_option("--dt", args.dt)
    convs = (args.rate_convention,) if args.rate_convention else RATE_CONVENTIONS
    out = _out(args.out or Path("runs") / f"aircraft-{args.name}")
    built = card.build(args.name, tuple(args.speed or card.default_speeds(args.name)), convs, dt)
    files = card.write(built, out)
    print(card.markdown(built), end="")
    print(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def _scenarios(args) -> int:
    """The shipped scenario files, then the shipped sweep files (scenarios/sweeps/)."""
    from ptetc_fdm.data import data_path

    base = data_path("scenarios")
    for pattern in ("*.yaml", "sweeps/*.yaml"):
        for path in sorted(base.glob(pattern)):
            print(path)
    return 0


def _notebook(args) -> int:
    """Write the example notebook (examples/notebook.py, shipped with the package)."""
    from ptetc_fdm.data import data_path
    from ptetc_fdm.sim.record import open_for_writing

    out = Path(args.out)
    if out.exists() and not args.force:
        raise ConfigError(out, "", "exists (--force replaces it)")
    try:
        with open_for_writing(out, "wb") as f:       # never through a symlink
            f.write(data_path("examples/notebook.py").read_bytes())
    except OSError as exc:
        raise ConfigError(out, "", exc.strerror or type(exc).__name__) from None
    print(f"wrote {out} (run it: python {out})")
    return 0


def _breaking(args) -> int:
    from ptetc_fdm.studies import breaking as B

    scen = _scenario(args)
    out = _out(args.out or Path("runs") / f"{scen.name}-breaking")
    bad = [p for p in args.plant or () if p not in B.C.PLANTS]
    if bad:
        raise ConfigError("--plant", "", f"unknown plant {bad[0]!r}; expected {', '.join(B.C.PLANTS)}")

    if args.jobs < 1:
        raise ConfigError("--jobs", "", f"must be a whole number >= 1, got {args.jobs}")

    def report(plant, p):
        if args.quiet:
            return
        if args.members:
            print(f"{plant}: {args.param} = {p['value']:.6g}: {p['holding']} of {p['members']} members hold "
                  f"(P = {B._fraction(p)})", flush=True)
        else:
            print(f"{plant}: {args.param} = {p['value']:.6g}: {'holds' if p['holds'] else 'fails'} "
                  f"({B.format_metric(p['metric'])}, {p['status']})", flush=True)
    data = B.breaking_point(scen, args.param, args.range[0], args.range[1], args.claim,
                            plants=tuple(args.plant or B.C.PLANTS), tol=args.tol, threshold=args.threshold,
                            report=report, members=args.members, jobs=args.jobs)
    B.write(data, out)
    for run in data["plants"].values():
        print(B.verdict_line(run))
    print(f"wrote {out}/{B.BREAKING_FILE}, {B.REPORT_FILE}")
    return 0


def _aircraft_dir_option(p, aircraft: bool = True) -> None:
    """--aircraft-dir, and (``aircraft``) --aircraft NAME: the scenario flown on another airframe."""
    p.add_argument("--aircraft-dir", action="append", default=[], metavar="DIR",
                   help="a folder of aircraft (<name>/coefficients.yaml), searched first; repeatable")
    if aircraft:
        p.add_argument("--aircraft", metavar="NAME",
                       help="fly the scenario on this aircraft (as --set aircraft=NAME; e.g. aerosonde)")


def _quiet_option(p) -> None:
    p.add_argument("--quiet", action="store_true", help="print nothing but errors (no progress bar, "
                                                         "report, summary or compile notice)")


def _add_set(p) -> None:
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="change a scenario field: a dotted path (triggers.thrust_N.a_rel, "
                        "uavs.1.V_mps) and a YAML value; repeatable")


class UsageError(Exception):
    """A bad command line: ``str()`` is the one line printed after 'ptetc: error: '."""


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as one line and a --help hint (no usage dump)."""

    def error(self, message):
        command = self.prog.split(" ", 1)[1] + ": " if " " in self.prog else ""
        raise UsageError(f"{command}{message} (see {self.prog} --help)")


def build_parser() -> argparse.ArgumentParser:
    from ptetc_fdm import __version__

    parser = _Parser(prog="ptetc", description=__doc__)
    parser.add_argument("--version", action="version", version=f"ptetc {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("crosscheck", help="open-loop inputs through both plants, compared")
    p.add_argument("scenario")
    p.add_argument("--out", help="output directory (default runs/<name>-crosscheck)")
    p.add_argument("--environment", choices=("matched", "standard"),
                   help="JSBSim environment (default: the scenario's)")
    p.add_argument("--no-plots", action="store_true", help="skip the overlay figures")
    p.add_argument("--attribute", action="store_true",
                   help="go from the matched to the standard environment one effect at a time")
    _quiet_option(p)
    _aircraft_dir_option(p)
    _add_set(p)
    p.set_defaults(func=_crosscheck)

    p = sub.add_parser("run", help="fly a closed-loop scenario")
    p.add_argument("scenario")
    p.add_argument("--plant", choices=("analytic", "jsbsim"), help="default: the scenario's")
    p.add_argument("--trigger", choices=("periodic", "fixed", "relative"), help="default: the scenario's")
    p.add_argument("--environment", choices=("matched", "standard"), help="JSBSim environment")
    p.add_argument("--out", help="output directory (default runs/<name>-<plant>-<trigger>)")
    _law_option(p)
    p.add_argument("--force", action="store_true",
                   help="replace the run directory at --out (never a directory that is not one)")
    _quiet_option(p)
    p.add_argument("--max-log-size", metavar="SIZE",
                   help="refuse a run whose log.csv would be larger (bytes, or with k, M, G, T; "
                        "default $PTETC_MAX_LOG_BYTES, else 2G)")
    _aircraft_dir_option(p)
    p.add_argument("--format", choices=("csv", "parquet"), default="csv",
                   help="log and events tables (default csv; parquet needs pyarrow)")
    _add_set(p)
    p.set_defaults(func=_run)

    p = sub.add_parser("analyze", help="a run's summary recomputed from its log.csv and events.csv")
    p.add_argument("run", help="run directory (or its log.csv)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--check", action="store_true", help="exit 1 unless it equals the run's summary.json")
    p.add_argument("--write", action="store_true", help="(re)write the run's summary.json")
    p.add_argument("--settle-speed", type=float, help="settling band in m/s (default: meta.json's, else 0.5)")
    p.add_argument("--settle-angle", type=float, help="settling band in deg (default: meta.json's, else 0.5)")
    p.add_argument("--tc", type=float, help="Tc in s for the errors after Tc (default: meta.json's, else 3)")
    p.set_defaults(func=_analyze)

    p = sub.add_parser("plot", help="the figure set of one run, or overlays of several")
    p.add_argument("runs", nargs="+", help="run directories (or their log.csv)")
    p.add_argument("--out", help="output folder (default: RUN/figures for one run, "
                                 "<parent>/overlay-<a>-vs-<b> for several)")
    p.add_argument("--labels", help="comma-separated legend labels, one per run "
                                    "(default: what differs in meta.json)")
    p.set_defaults(func=_plot)

    p = sub.add_parser("export", help="a run for other tools: a Tacview ACMI replay or a CSV geodetic track")
    p.add_argument("run", help="run directory (or its log.csv)")
    p.add_argument("--format", required=True, metavar="FORMAT",
                   help="acmi (Tacview 2.2 text; zip-compressed when --out ends in .zip.acmi) or csv")
    p.add_argument("--out", help="output file (default RUN/replay.txt.acmi or RUN/track.csv)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file (never a symlink)")
    p.add_argument("--origin", metavar="LAT,LON[,H]",
                   help="geodetic position of the NED origin, deg, deg, m (default 0,0,0: JSBSim's start point)")
    _quiet_option(p)
    p.set_defaults(func=_export)

    p = sub.add_parser("compare", help="{analytic, jsbsim} x {periodic, fixed, relative} and the "
                                       "baseline, with a report")
    _study_options(p, "compare")
    p.add_argument("--environment", choices=("matched", "standard"), help="JSBSim environment")
    p.add_argument("--resume", action="store_true",
                   help="keep the runs already finished in --out (same scenario), run the others")
    p.set_defaults(func=_compare)

    p = sub.add_parser("ladder", help="the paper's claims rung by rung: ideal, + actuators, + sensors, + network, "
                                      "+ mismatch (a comparison each), with a report")
    _study_options(p, "ladder")
    p.add_argument("--runs", help="comma-separated subset of periodic,fixed,relative,baseline per rung "
                                  "(default all; e.g. relative,periodic halves the cost: the claims "
                                  "without their runs read 'no data')")
    p.set_defaults(func=_ladder)

    from ptetc_fdm.studies.breaking import CLAIMS

    p = sub.add_parser("breaking", help="bisect one parameter for the value where a claim stops holding")
    p.add_argument("scenario")
    p.add_argument("--param", required=True, metavar="PATH",
                   help="the dotted path of a number (actuators.surfaces.rate_limit_degps)")
    p.add_argument("--range", required=True, nargs=2, type=float, metavar=("LO", "HI"), help="the bracket")
    p.add_argument("--claim", required=True, choices=tuple(CLAIMS), help="what must hold (docs/breaking.md)")
    p.add_argument("--plant", action="append", metavar="PLANT",
                   help="analytic or jsbsim; repeatable (default both)")
    p.add_argument("--tol", type=float, help="width of the final bracket (default (HI - LO) / 32)")
    p.add_argument("--threshold", type=float, help="the bound of the *-after-tc claims (default: the "
                   "settling band)")
    p.add_argument("--out", help="output folder (default runs/<name>-breaking)")
    _quiet_option(p)
    p.add_argument("--members", type=int, default=0, metavar="M",
                   help="fly each probe as M members (seeds from the scenario's seed) and bisect where "
                        "P(claim holds) crosses 50 %% (default 0: one run per probe)")
    p.add_argument("--jobs", type=int, default=2, help="members flown at a time (default 2)")
    _law_option(p)
    _aircraft_dir_option(p)
    _add_set(p)
    p.set_defaults(func=_breaking)

    p = sub.add_parser("sweep", help="a sweep or ensemble on a Dask cluster (SWEEP.yaml); "
                                     "`ptetc sweep report DIR`: its report")
    p.add_argument("target", nargs="+", metavar="SWEEP.yaml | report DIR")
    p.add_argument("--out", help="sweep directory (default runs/sweep-<name>)")
    p.add_argument("--workers", type=int, help="worker processes of the local cluster (default: the cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler (tcp://host:port)")
    p.add_argument("--no-report", action="store_true", help="do not write the report after the sweep")
    p.add_argument("--force", action="store_true",
                   help="replace a different sweep's or a run's directory at --out (never anything else)")
    p.add_argument("--members", type=int, metavar="M", help="members per point (replaces members.count)")
    p.add_argument("--plants", help="comma-separated subset of analytic,jsbsim (replaces plants:)")
    p.add_argument("--law", action="append", metavar="LAW",
                   help="a law to fly, as controller.law (docs/controllers.md); repeatable (replaces controllers:)")
    _quiet_option(p)
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="change a field of every member (added to the sweep file's set:); repeatable")
    p.add_argument("--aircraft", metavar="NAME",
                   help="fly every member on this aircraft (as --set aircraft=NAME)")
    p.set_defaults(func=_sweep)

    p = sub.add_parser("validate", help="check a scenario file: every check of run and crosscheck, no flight")
    p.add_argument("scenario")
    p.add_argument("--trigger", choices=("periodic", "fixed", "relative"),
                   help="check for this trigger, as `run --trigger` (default: the scenario's)")
    _law_option(p)
    p.add_argument("--max-log-size", metavar="SIZE", help="as for run: refuse a log.csv larger than this")
    _add_set(p)
    _aircraft_dir_option(p)
    p.set_defaults(func=_validate)

    p = sub.add_parser("aircraft", help="the aircraft card: straight level trim, linear modes and "
                                        "integrator margins at given speeds")
    p.add_argument("name", nargs="?", default="ptetc_uav", help="aircraft name (default ptetc_uav)")
    p.add_argument("--speed", type=float, action="append", metavar="V",
                   help="airspeed in m/s; repeatable (default 20, 30, 40, 50, 60; with a propeller: the envelope's "
                        "edges and every 5 m/s between)")
    p.add_argument("--rate-convention", choices=("per_rad_s", "nondimensional"),
                   help="only this rate convention (default both)")
    p.add_argument("--dt", type=float, default=0.001, help="plant step for the integrator margins, s (default 0.001)")
    p.add_argument("--out", help="output folder for card.md, card.json, poles.png (default runs/aircraft-<name>)")
    _quiet_option(p)
    _aircraft_dir_option(p, aircraft=False)
    p.set_defaults(func=_aircraft)

    p = sub.add_parser("scenarios", help="list the scenario and sweep files shipped with the package "
                                         "(run, load and a sweep's base: also take their names)")
    p.set_defaults(func=_scenarios)
    p = sub.add_parser("notebook", help="write the example notebook (the Python API, percent format) "
                                        "into the working directory")
    p.add_argument("--out", default="ptetc-notebook.py", help="file to write (default ptetc-notebook.py)")
    p.add_argument("--force", action="store_true", help="replace an existing file")
    p.set_defaults(func=_notebook)
    parser.commands = sub.choices       # name -> subparser, for errors found after parsing
    return parser


def _parse(argv: list[str] | None) -> argparse.Namespace:
    """Parsed arguments; an unknown option is named with its subcommand (UsageError)."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        what = "unknown option" if extra[0].startswith("-") else "unexpected argument"
        parser.commands[args.command].error(f"{what} {extra[0]}")
    return args


@contextlib.contextmanager
def _quiet():
    """--quiet: nothing on stdout while in the block, from this process or its children
    (file descriptor 1 on the null device; sys.stdout too, for a caller's capture), and no
    compile notice; errors and warnings stay on stderr."""
    from ptetc_fdm.jit import no_compile_notice

    sys.stdout.flush()
    saved = None
    with open(os.devnull, "w") as null, contextlib.redirect_stdout(null), no_compile_notice():
        try:
            saved = os.dup(1)
            os.dup2(null.fileno(), 1)
        except OSError:                     # no descriptor 1 (a daemon): sys.stdout alone
            saved = None
        try:
            yield
        finally:
            if saved is not None:
                os.dup2(saved, 1)
                os.close(saved)


def main(argv: list[str] | None = None) -> int:
    from ptetc_fdm.aircraft.params import searching
    from ptetc_fdm.jit import announce_compilation

    try:
        args = _parse(argv)
    except UsageError as exc:
        print(f"ptetc: error: {exc}", file=sys.stderr)
        return 2
    announce_compilation()
    quiet = _quiet() if getattr(args, "quiet", False) else contextlib.nullcontext()
    try:
        with searching(getattr(args, "aircraft_dir", [])), quiet:
            return args.func(args)
    except ConfigError as exc:
        for err in exc.errors:
            print(f"ptetc: error: {err}", file=sys.stderr)
        return 2
    except SimulationStopped as exc:
        print(f"ptetc: run stopped: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("ptetc: interrupted; logs written so far are kept", file=sys.stderr)
        return 130
    except BrokenPipeError:             # `ptetc analyze ... | head`: the reader left
        sys.stderr.close()
        return 141
    except Exception as exc:            # a bug or an unforeseen fault: one line, never a traceback
        if os.environ.get("PTETC_TRACEBACK"):
            raise
        where = traceback.extract_tb(exc.__traceback__)[-1]
        print(f"ptetc: internal error: {type(exc).__name__}: {' '.join(str(exc).split())} "
              f"(at {Path(where.filename).name}:{where.lineno}; PTETC_TRACEBACK=1 shows the traceback)",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
