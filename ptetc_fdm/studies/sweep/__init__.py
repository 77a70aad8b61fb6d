"""`ptetc sweep`: ensembles and parameter sweeps on a Dask cluster (docs/sweeps.md).

    spec.py     the sweep file (pydantic) and its members, each a resolved scenario
    keys.py     a member's content key: the resolved scenario, the code and dependency versions
    task.py     one member flown into its record (on a worker)
    budget.py   what a sweep costs before anything is built: members, memory, disk
    directory.py the sweep directory: checked, locked, made only once the sweep flies
    cluster.py  --workers capped at the cores; --scheduler checked within a timeout
    records.py  records, sweep.json and members.* read strictly (a damaged record is never trusted)
    engine.py   the members on dask.distributed, each record stored as it arrives
    table.py    the records as one table, one row per member (Parquet and CSV)
    stats.py    means with t intervals, fractions with Wilson intervals
    report.py   report.md and figures from a sweep directory
"""

from __future__ import annotations

import sys
from pathlib import Path


def cli_sweep(args) -> int:
    """`ptetc sweep`: run (``args.target`` = [SWEEP.yaml]) or report (['report', DIR])."""
    from ptetc_fdm.errors import ConfigError

    if args.target[0] == "report" and len(args.target) == 2:
        if args.out:                    # (it would be ignored: the report goes into DIR)
            raise ConfigError("--out", "", "sweep report writes into the sweep directory DIR itself; "
                              "--out is for flying a sweep")
        return _report(Path(args.target[1]))
    if len(args.target) != 1:
        raise ConfigError("ptetc sweep", "", "expected SWEEP.yaml, or: report DIR")
    if args.workers is not None and args.workers < 1:
        raise ConfigError("--workers", "", f"must be a whole number >= 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise ConfigError("--workers", "", "the cluster at --scheduler has its own workers")
    from ptetc_fdm.sim.rundir import check_out
    from ptetc_fdm.studies.sweep import cluster, engine, spec

    if args.scheduler:
        cluster.parse_address(args.scheduler)
    if args.out:
        check_out(args.out)
    sweep = spec.load(args.target[0], _changes(args))
    out = Path(args.out) if args.out else Path("runs") / f"sweep-{sweep.spec.name}"
    check_out(out)
    workers = None
    if not args.scheduler:
        workers, warning = cluster.capped_workers(args.workers)
        if warning:
            print(f"ptetc: warning: {warning}", file=sys.stderr)
    try:
        c = engine.run(sweep, out, workers=workers, scheduler=args.scheduler, progress=not args.quiet,
                       force=getattr(args, "force", False))
    except engine.SweepInterrupted as exc:
        print(f"ptetc: interrupted by {_signame(exc.signum)} before any member flew; nothing written",
              file=sys.stderr)
        return 128 + exc.signum
    print(f"{c['members']} members: {c['cached']} done before, {c['computed']} flown; {c['completed']} completed, "
          f"{c['stopped']} stopped, {c['failed']} failed, {c['not_run']} not run"
          + (f"; {c['damaged']} damaged records flown again" if c["damaged"] else ""))
    table = "members.parquet, members.csv" if (out / "members.parquet").is_file() else "members.csv"
    print(f"wrote {out}/{table}, engine.csv, sweep.json, records/" + (", logs/" if (out / "logs").is_dir() else ""))
    if not args.no_report and c["completed"] + c["stopped"]:
        from ptetc_fdm.studies.sweep.report import REPORT, write_report

        write_report(out)
        print(f"wrote {out}/{REPORT}, report.json, figures/")
    if c["interrupted"]:
        print(f"ptetc: interrupted by {_signame(c['interrupted'])}; every finished member is kept "
              f"(run the sweep again to go on)", file=sys.stderr)
        return 128 + c["interrupted"]
    if c["failed"]:             # (their reasons are in members.csv; --quiet keeps this line)
        print(f"ptetc: {c['failed']} of {c['members']} members failed (members.csv: status, reason)",
              file=sys.stderr)
        return 1
    return 0


def _changes(args) -> dict:
    """The sweep file's changes given by --set, --aircraft, --plants, --law and --members (spec.load)."""
    from ptetc_fdm.cli import _choices, parse_settings
    from ptetc_fdm.errors import ConfigError
    from ptetc_fdm.studies.sweep.spec import PLANTS

    changes = {}
    if getattr(args, "set", None):
        changes["set"] = parse_settings(args.set)
    if getattr(args, "aircraft", None) is not None:
        changes["set"] = {"aircraft": args.aircraft, **changes.get("set", {})}
    if getattr(args, "plants", None) is not None:
        changes["plants"] = list(_choices("--plants", args.plants, PLANTS, "plant"))
    if getattr(args, "law", None):
        changes["controllers"] = list(args.law)
    if getattr(args, "members", None) is not None:
        if args.members < 1:
            raise ConfigError("--members", "", f"must be a whole number >= 1, got {args.members}")
        changes["members.count"] = args.members
    return changes


def _signame(signum: int) -> str:
    import signal

    return signal.Signals(signum).name


def _report(out: Path) -> int:
    """`ptetc sweep report DIR`: 1 when a record is damaged (listed in the report)."""
    from ptetc_fdm.studies.sweep.report import REPORT, write_report

    data = write_report(out)
    print(f"wrote {out}/{REPORT}, report.json, figures/")
    damaged = data.get("damaged") or []
    if damaged:
        first = damaged[0]
        print(f"ptetc: warning: {out}: {len(damaged)} damaged record(s), left out of the report and flown again "
              f"by the next sweep (member {first['index']}: records/{first['key']}.json: {first['reason']})",
              file=sys.stderr)
        return 1
    return 0
