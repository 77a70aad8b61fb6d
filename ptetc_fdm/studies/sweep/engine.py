"""The members of a sweep on dask.distributed, each record stored the moment it arrives.

    DIR/sweep.json            the sweep: file, seed, every member's key and values
    DIR/records/<key>.json    one member's record: status, stop reason or error, summary
    DIR/logs/<key>.parquet    its decimated log (when the sweep file asks)
    DIR/members.parquet, .csv the table (table.py), rewritten at the end of every sweep
    DIR/engine.csv            per member: worker, wall time, memory, attempts (not in the table:
                              they differ from run to run)

Nothing is written before every check has passed (budget.py, directory.py, cluster.py).
A member whose record is 'completed' or 'stopped' (and sound: records.py) is done and never flown again (its key
covers the scenario and the code, keys.py); a 'failed' one is flown again by the next
sweep. A task that raises is a 'failed' record, a run that leaves its band a 'stopped'
one; a task whose worker dies is submitted once more and is 'failed' when that worker
dies too. Ctrl-C keeps every record written.
"""

from __future__ import annotations

import asyncio
import json
import logging
import os
import signal
from pathlib import Path

from distributed import WorkerPlugin

from ptetc_fdm.analysis.summary import require_pyarrow
from ptetc_fdm.studies.compare import _on_sigint
from ptetc_fdm.studies.sweep import budget, cluster as cluster_, keys, records, spec as S, table
from ptetc_fdm.studies.sweep.directory import SWEEP_FILE, SweepDirectory
from ptetc_fdm.studies.sweep.task import evaluate

RECORDS, LOGS, ENGINE_FILE = "records", "logs", "engine.csv"
#: The LocalCluster's worker settings. A task holds the GIL for its whole run, and every
#: wake-up of the worker's event loop takes it away: the statistical profiler (a stack
#: sample every 10 ms) cost a member ~15 % of its CPU time; the tick and monitors are slowed
#: from 20, 100 and 500 ms for the same reason (docs/sweeps.md, Throughput).
WORKER_CONFIG = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.tick.interval": "1s",
                 "distributed.worker.memory.monitor-interval": "1s",
                 "distributed.admin.system-monitor.interval": "5s"}
DONE = ("completed", "stopped")


class WarmUp(WorkerPlugin):
    """Worker plugin: fly each plant and law of the sweep for a few steps before any task
    (numba loads or compiles its kernels once per worker process)."""

    def __init__(self, scenario, builds):
        self.scenario = scenario.with_changes({"duration_s": 5 * scenario.dt_s})
        self.builds = builds

    def _warm(self):
        from ptetc_fdm import api
        for plant, law in self.builds:
            try:
                api.simulate(self.scenario, plant=plant, controller=law).summary
            except Exception:  # noqa: BLE001 - each member's task meets and records the same error
                pass

    async def setup(self, worker):
        # on the worker's own executor: a task waits for it, the event loop does not
        await asyncio.get_running_loop().run_in_executor(worker.executors["default"], self._warm)


def _write_json(path: Path, data) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=1, allow_nan=False) + "\n")
    os.replace(tmp, path)


def read_record(out: Path, key: str, n_uav: int | None = None) -> dict | None:
    """A stored record, or None: missing, or damaged (not a complete, well-typed record:
    records.check_record), so not done."""
    return records.load_record(Path(out) / RECORDS / f"{key}.json", key, n_uav)[0]


def _client(workers: int | None, scheduler: str | None):
    """(client, cluster): a LocalCluster of ``workers`` processes, or the cluster at
    ``scheduler`` (ConfigError when it cannot be used: cluster.connect)."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        return cluster_.connect(scheduler), None
    # a worker's death fails its task at once (the engine retries it once, here and on any cluster);
    # the workers start with SIGINT ignored: Ctrl-C is the client's (it keeps what finished)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0, **WORKER_CONFIG}), \
            _on_sigint(signal.SIG_IGN):
        cluster = LocalCluster(n_workers=workers or cluster_.cores(), threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=":0", silence_logs=logging.CRITICAL)
    return Client(cluster), cluster


class SweepInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM before any member flew (nothing written)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


class _Signals:
    """SIGTERM acted on as SIGINT (KeyboardInterrupt) while the sweep runs; ``signum``:
    the first of the two that came. Outside the main thread nothing changes."""

    def __init__(self):
        self.signum = 0
        self._old = None

    def _on(self, signum, frame):
        self.signum = self.signum or signum
        raise KeyboardInterrupt

    def __enter__(self):
        try:
            self._old = signal.signal(signal.SIGTERM, self._on)
        except ValueError:
            self._old = None
        return self

    def __exit__(self, *exc):
        if self._old is not None:
            signal.signal(signal.SIGTERM, self._old)

    def caught(self) -> int:
        return self.signum or signal.SIGINT


def run(sweep: S.Sweep, out: str | Path, workers: int | None = None, scheduler: str | None = None,
        progress: bool = True, force: bool = False) -> dict:
    """Fly every member not done yet; write the records, the table and engine.csv.

    Parameters
    ----------
    sweep : Sweep
        From :func:`ptetc_fdm.studies.sweep.spec.load`.
    out : str or Path
        The sweep directory (created; its done records are kept). A different sweep's or a
        run's directory is refused unless ``force`` (directory.SweepDirectory).
    workers : int, optional
        Worker processes of the LocalCluster (default: the machine's cores).
    scheduler : str, optional
        Address of an existing Dask scheduler (tcp://host:port); no LocalCluster then.
    progress : bool
        A progress bar with ETA, after a line with the Dask dashboard's address.
    force : bool
        Replace a different sweep's or a run's directory at ``out``.

    Returns
    -------
    dict
        Counts: members, cached, computed, completed, stopped, failed, not_run, damaged (records
        found damaged and flown again); interrupted (0, or the signal: SIGINT, SIGTERM).

    Raises
    ------
    ConfigError
        Before anything is written: too many members (budget.py), an unusable ``out``, a
        cluster that cannot be used.
    SweepInterrupted
        SIGINT or SIGTERM before any member flew.
    """
    out = Path(out)
    budget.check_count(sweep, out)
    every = sweep.spec.logs.every if sweep.spec.logs else None
    if every:
        require_pyarrow(out / LOGS)
    with _Signals() as signals, _Connected(scheduler) as remote:
        try:
            members = S.members(sweep)
            if not scheduler:
                budget.check_members(sweep, members, workers or cluster_.cores())
            S.check_builds(sweep, members)
            mkeys = [keys.member_key(m.scenario, m.plant, m.trigger, m.controller, {"log_every": every})
                     for m in members]
        except KeyboardInterrupt:
            raise SweepInterrupted(signals.caught()) from None
        with SweepDirectory(out, force, sweep.spec.name) as folder:
            try:
                return _run(sweep, folder, out, members, mkeys, every, workers, remote, progress, signals)
            except KeyboardInterrupt:
                if folder.started:
                    raise
                raise SweepInterrupted(signals.caught()) from None


class _Connected:
    """The client of ``--scheduler``, connected first (a bad address is refused within
    cluster.TIMEOUT_S, before any member is resolved); closed on leaving. None without one."""

    def __init__(self, scheduler: str | None):
        self.scheduler, self.client = scheduler, None

    def __enter__(self):
        if self.scheduler:
            self.client = cluster_.connect(self.scheduler)
        return self.client

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()


def _run(sweep, folder, out, members, mkeys, every, workers, remote, progress, signals) -> dict:
    """run() once the directory is locked: the todo list, the cluster, then the writes."""
    found = {k: records.load_record(out / RECORDS / f"{k}.json", k, m.scenario.n_uav)
             for k, m in zip(mkeys, members)}
    todo = [(k, m) for k, m in zip(mkeys, members) if (found[k][0] or {}).get("status") not in DONE]
    todo = list({k: (k, m) for k, m in todo}.values())      # two members may resolve alike
    # member 0 of every point first, then member 1, ...: a sweep stopped part-way has
    # the same members at every point (ensembles of equal size)
    todo.sort(key=lambda km: (km[1].member, km[1].point))
    counts = {"members": len(members), "cached": len(members) - len(todo), "computed": 0, "interrupted": 0,
              "damaged": sum(1 for rec, why in found.values() if why)}
    client = cluster = None
    if todo and remote is None:
        client, cluster = _client(workers, None)                # a refusal: nothing written yet
    try:
        folder.start()
        if every:
            (out / LOGS).mkdir(exist_ok=True)
        _write_json(out / SWEEP_FILE, {"name": sweep.spec.name, "source": sweep.source, "seed": sweep.spec.seed,
                                       "spec": sweep.spec.model_dump(mode="json"),
                                       "members": [{"key": k, "index": m.index, "point": m.point,
                                                    "member": m.member, "values": m.values}
                                                   for k, m in zip(mkeys, members)]})
        engine_rows = []
        if todo:
            if _fly(sweep, out, todo, every, remote or client, progress, engine_rows, counts):
                counts["interrupted"] = signals.caught()
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    recs = [read_record(out, k, m.scenario.n_uav) for k, m in zip(mkeys, members)]
    table.write(out, members, mkeys, recs)
    table.write_engine(out / ENGINE_FILE, engine_rows)
    statuses = [(r or {}).get("status", "not run") for r in recs]
    counts.update({s.replace(" ", "_"): statuses.count(s) for s in ("completed", "stopped", "failed", "not run")})
    return counts


def _fly(sweep, out, todo, every, client, progress, engine_rows, counts) -> bool:
    """The members of ``todo`` on the cluster; True if interrupted (SIGINT, SIGTERM)."""
    from distributed import KilledWorker, as_completed
    from tqdm import tqdm

    if progress and client.dashboard_link:
        print(f"Dask dashboard: {client.dashboard_link}", flush=True)
    bar = tqdm(total=len(todo), unit="member", desc="sweep", disable=not progress, smoothing=0.1)
    try:
        builds = sorted({(m.plant, m.controller) for _, m in todo})
        client.register_plugin(WarmUp(sweep.base, builds), name="ptetc-warm-up")
        submitted = {}

        def submit(k, m, attempt):
            fut = client.submit(evaluate, m.scenario, m.plant, m.trigger, m.controller, every,
                                key=f"ptetc-member-{k}-{attempt}", pure=False)
            submitted[fut.key] = (fut, k, m, attempt)
            return fut

        pending = as_completed([submit(k, m, 1) for k, m in todo])
        for fut in pending:
            _, k, m, attempt = submitted.pop(fut.key)
            note = ""
            if fut.status == "finished":
                rec = fut.result()
                if attempt > 1:
                    note = "retried: the first worker died"
            else:
                exc = fut.exception()
                if isinstance(exc, KilledWorker) and attempt == 1:
                    bar.write(f"  member {m.index}: its worker died; retrying once")
                    pending.add(submit(k, m, 2))
                    fut.release()
                    continue
                why = "its worker died twice" if isinstance(exc, KilledWorker) else f"{type(exc).__name__}: {exc}"
                rec = {"status": "failed", "reason": why, "summary": None, "log": None, "wall_s": None, "cpu_s": None,
                       "start_s": None, "end_s": None, "worker": None, "rss_MB": None}
            fut.release()
            log = rec.pop("log")
            if log is not None:
                table.write_parquet(log, out / LOGS / f"{k}.parquet")
            engine_rows.append({"key": k, "index": m.index, "status": rec["status"], "worker": rec["worker"],
                                **{c: rec[c] for c in ("wall_s", "cpu_s", "start_s", "end_s", "rss_MB")},
                                "attempts": attempt, "note": note})
            _write_json(out / RECORDS / f"{k}.json", {"key": k, **rec, "attempts": attempt, "note": note})
            counts["computed"] += 1
            if rec["status"] == "failed":
                bar.write(f"  member {m.index}: failed: {rec['reason']}")
            bar.update(1)
    except KeyboardInterrupt:
        client.cancel([v[0] for v in submitted.values()], force=True)
        return True
    finally:
        bar.close()
    return False
