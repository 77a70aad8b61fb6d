"""precompile.py: the log and trigger kernels compiled by a child process on a first run."""

import os
import subprocess
import sys

import numba
import pytest

from ptetc_fdm import jit
from ptetc_fdm.plants import make_plant
from ptetc_fdm.scenario import schema as scenario
from ptetc_fdm.sim import precompile, record, runner

pytestmark = pytest.mark.skipif(not jit.is_compiled(record.format_rows), reason="needs numba's JIT")


def test_an_empty_cache_is_cold_and_compiling_fills_it(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", "from ptetc_fdm.sim import precompile; print(precompile.cold())"],
                         env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True"]
    precompile.compile_log_kernels()         # (here: compiled or loaded in this tree's cache)
    precompile.compile_trigger_kernels()
    assert not precompile.cold()


def _calls(monkeypatch):
    """The argument types of every call of the log kernels, by kernel."""
    seen = {}
    for module, name in ((record, "format_rows"), (runner, "format_events"), (record, "format_events"),
                         (record, "_read_back_g10")):
        real = getattr(record, name)

        def spy(*args, _real=real, _name=name):
            seen.setdefault(_name, set()).add(tuple(numba.typeof(a) for a in args))
            return _real(*args)
        monkeypatch.setattr(module, name, spy)
    return seen


def test_the_child_compiles_what_a_run_calls(tmp_path, monkeypatch):
    seen = _calls(monkeypatch)
    scen = scenario.load("scenarios/paper.yaml").with_changes(duration_s=0.01)
    setup = runner.build(scen, plant="analytic")
    runner.fly(setup, make_plant("analytic", setup.params, scen.n_uav, scen.dt_s), tmp_path)
    run = {k: set(v) for k, v in seen.items()}
    seen.clear()
    precompile.compile_log_kernels()
    assert set(run) == {"format_rows", "format_events", "_read_back_g10"}
    for name, types in run.items():
        assert types <= seen[name], name


def test_a_cold_cache_starts_the_child_and_waits_for_it(monkeypatch):
    monkeypatch.setattr(precompile, "cold", lambda: True)
    monkeypatch.setattr(precompile.os, "cpu_count", lambda: 2)
    with precompile.log_kernels_aside() as child:
        assert child.args == [sys.executable, "-m", "ptetc_fdm.sim.precompile"]
    assert child.returncode == 0
    monkeypatch.setattr(precompile.os, "cpu_count", lambda: 1)
    with precompile.log_kernels_aside() as child:
        assert child is None


def _cache_files(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.suffix in (".nbi", ".nbc"))


def test_after_a_first_run_the_other_commands_compile_nothing(tmp_path):
    """'first run only': with an empty cache, a run on the analytic plant compiles (and says
    so, once; its core loads the trigger kernels its second process compiled); then validate, a run on JSBSim and a cross-check of both plants write no
    kernel into the cache and say nothing (their kernels came from the first run's child)."""
    cache = tmp_path / "cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}

    def ptetc(*args):
        r = subprocess.run([sys.executable, "-m", "ptetc_fdm", *map(str, args)], env=env, cwd=os.getcwd(),
                           capture_output=True, text=True, timeout=1200)
        assert r.returncode == 0, r.stderr
        return [line for line in r.stderr.splitlines() if "compiling kernels" in line]

    short = ("--set", "duration_s=0.01")
    assert ptetc("run", "scenarios/paper.yaml", "--plant", "analytic", *short, "--out", tmp_path / "a") == [jit.NOTICE]
    first = _cache_files(cache)
    assert any(name.startswith("plants_") and "_si_observation" in name for name in first)
    assert any("state_derivative" in name for name in first)
    # the run's core took fires and hold as the second process compiled them: the two
    # signatures of compile_trigger_kernels (shapes (N,) and (N, 3)), no third of the core's own
    for kernel in ("fires", "hold"):
        assert len([n for n in first if f".{kernel}-" in n and n.endswith(".nbc")]) == 2, (kernel, first)
    for args in (("validate", "scenarios/paper.yaml"),
                 ("run", "scenarios/paper.yaml", "--plant", "jsbsim", *short, "--out", tmp_path / "j"),
                 ("crosscheck", "scenarios/crosscheck.yaml", *short, "--no-plots", "--out", tmp_path / "x")):
        assert ptetc(*args) == [], args
        assert _cache_files(cache) == first, args
