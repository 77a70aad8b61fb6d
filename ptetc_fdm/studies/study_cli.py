"""The command line of a study module (`python -m ptetc_fdm.studies.<study>`): fly its
tasks two at a time in separate processes, collect their directories into one JSON
file and print the study's table."""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Callable


def _call(task):
    fn, args = task
    return fn(*args)


def study_main(argv, prog: str, description: str, default_out: str, scenario_file: str,
               tasks: Callable, collect: Callable, result_file: str, format_table: Callable) -> int:
    """Parse --out, --scenarios, --jobs, --collect-only; fly ``tasks(scenarios, out)``
    (each a (function, args) pair returning a dict with dir, status, message), then write
    ``collect(out, scenarios)`` to out/result_file and print ``format_table`` of it."""
    ap = argparse.ArgumentParser(prog=prog, description=description)
    ap.add_argument("--out", default=default_out)
    ap.add_argument("--scenarios", default=None, help=f"folder of {scenario_file} (default: the shipped one)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--collect-only", action="store_true", help="no runs: read the run directories")
    args = ap.parse_args(argv)
    from ptetc_fdm.data import shipped_dirs

    scenarios = Path(args.scenarios) if args.scenarios else shipped_dirs("scenarios")[0]
    out = Path(args.out)
    if args.collect_only and not out.is_dir():
        print(f"ptetc: error: {out}: no such directory (run the study without --collect-only first)",
              file=sys.stderr)
        return 2
    if not args.collect_only:
        with ProcessPoolExecutor(max_workers=args.jobs, mp_context=get_context("spawn")) as pool:
            for res in pool.map(_call, tasks(scenarios, out)):
                print(f"{res['dir']}: {res['status']} {res['message']}", flush=True)
    data = collect(out, scenarios)
    try:
        (out / result_file).write_text(json.dumps(data, indent=2) + "\n")
    except OSError as exc:
        print(f"ptetc: error: {out / result_file}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    print(format_table(data))
    return 0
