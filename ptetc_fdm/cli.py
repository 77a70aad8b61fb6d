"""The `ptetc` command line."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ptetc_fdm.errors import ConfigError, SimulationStopped


def _crosscheck(args) -> int:
    from ptetc_fdm import scenario as sc
    from ptetc_fdm.crosscheck import crosscheck, format_table

    scen = sc.load(args.scenario)
    out = Path(args.out) if args.out else Path("runs") / f"{scen.name}-crosscheck"
    if args.attribute:
        from ptetc_fdm.crosscheck import attribute, format_attribution

        print(format_attribution(attribute(scen, out)))
        print(f"wrote {out}/attribution.json")
        return 0
    report = crosscheck(scen, out, environment=args.environment, plot=not args.no_plots)
    print(format_table(report))
    print(f"wrote {out}/analytic.csv, jsbsim.csv, crosscheck.json" + ("" if args.no_plots else ", overlay_uav*.png"))
    return 0 if report["pass"] else 1


def _run(args) -> int:
    from ptetc_fdm import runner
    from ptetc_fdm import scenario as sc
    from ptetc_fdm.analysis import format_summary

    scen = sc.load(args.scenario)
    setup = runner.build(scen, plant=args.plant, trigger=args.trigger, environment=args.environment)
    out = Path(args.out) if args.out else Path("runs") / f"{scen.name}-{setup.plant_kind}-{setup.thrust_trigger.name}"
    try:
        summary = runner.run(setup, out, progress=not args.quiet)
    finally:
        print(f"wrote {out}/log.csv, events.csv, meta.json, summary.json, figures/")
    print(format_summary(summary))
    return 0


def _validate(args) -> int:
    from ptetc_fdm import scenario as sc

    scen = sc.load(args.scenario)
    print(f"{args.scenario}: OK ({scen.n_uav} UAVs, {scen.n_steps} steps of {scen.dt_s} s)")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ptetc", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("crosscheck", help="open-loop inputs through both plants, compared")
    p.add_argument("scenario")
    p.add_argument("--out", help="output directory (default runs/<name>-crosscheck)")
    p.add_argument("--environment", choices=("matched", "standard"),
                   help="JSBSim environment (default: the scenario's)")
    p.add_argument("--no-plots", action="store_true", help="skip the overlay figures")
    p.add_argument("--attribute", action="store_true",
                   help="go from the matched to the standard environment one effect at a time")
    p.set_defaults(func=_crosscheck)

    p = sub.add_parser("run", help="fly a closed-loop scenario")
    p.add_argument("scenario")
    p.add_argument("--plant", choices=("analytic", "jsbsim"), help="default: the scenario's")
    p.add_argument("--trigger", choices=("periodic", "fixed", "relative"), help="default: the scenario's")
    p.add_argument("--environment", choices=("matched", "standard"), help="JSBSim environment")
    p.add_argument("--out", help="output directory (default runs/<name>-<plant>-<trigger>)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)

    p = sub.add_parser("validate", help="check a scenario file")
    p.add_argument("scenario")
    p.set_defaults(func=_validate)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f"ptetc: error: {exc}", file=sys.stderr)
        return 2
    except SimulationStopped as exc:
        print(f"ptetc: run stopped: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("ptetc: interrupted; logs written so far are kept", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
