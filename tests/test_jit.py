"""Where compiled kernels are cached: beside the sources, a user cache, or nowhere; never a crash.

Each test builds a throw-away package ``ptetc_fdm`` in tmp_path holding the project's
own jit.py and a tiny kernel module, and imports it in a fresh interpreter, so the
kernels compile in about a second and nothing touches the real package's caches.
Tests run as root in CI, where chmod does not make a folder unwritable: an
unwritable folder is simulated by patching jit's writability probe (``_writable``)
to refuse it, in the child process, before any kernel is defined.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import ptetc_fdm.jit as jit

PROBE = '''\
from ptetc_fdm.jit import kernel
from ptetc_fdm.{module} import Point


@kernel
def norm1(p):
    return abs(p.x) + abs(p.y)


@kernel
def twice(x):
    return 2.0 * x
'''
POINT = "from typing import NamedTuple\n\n\nclass Point(NamedTuple):\n    x: float\n    y: float\n"
CHILD = '''\
import json, sys
import ptetc_fdm.jit as J
J.KERNEL_SOURCES = ("probe.py", "shapes.py", "geometry.py")
refused = tuple(sys.argv[1:])
if refused:
    real = J._writable
    J._writable = lambda path: not path.startswith(refused) and real(path)
from ptetc_fdm import probe
assert probe.norm1(probe.Point(3.0, -4.0)) == 7.0 and probe.twice(1.5) == 3.0
hits = sum(probe.norm1.stats.cache_hits.values()) + sum(probe.twice.stats.cache_hits.values())
print(json.dumps({"dir": J.cache_dir(probe.__file__), "hits": hits}))
'''


def make_package(root: Path, module: str = "shapes") -> Path:
    """A package ptetc_fdm with the project's jit.py, a NamedTuple in ``module``, two kernels."""
    pkg = root / "site" / "ptetc_fdm"
    pkg.mkdir(parents=True, exist_ok=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "jit.py").write_bytes(Path(jit.__file__).read_bytes())
    for name in ("shapes.py", "geometry.py"):
        (pkg / name).unlink(missing_ok=True)
    (pkg / f"{module}.py").write_text(POINT)
    (pkg / "probe.py").write_text(PROBE.format(module=module))
    return pkg


def fly(root: Path, *refused: str, **env) -> tuple[dict, list[str]]:
    """Import the probe in a fresh interpreter; (its report, its stderr lines). Fails on a non-zero exit."""
    clean = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    clean.update({"PYTHONPATH": str(root / "site"), "HOME": str(root / "home"),
                  "XDG_CACHE_HOME": str(root / "xdg"), **env})
    proc = subprocess.run([sys.executable, "-c", CHILD, *refused], capture_output=True, text=True,
                          env=clean, cwd=root, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    return json.loads(proc.stdout), proc.stderr.splitlines()


def index_files(folder: Path) -> list[Path]:
    return sorted(folder.rglob("*.nbi"))


def test_cache_beside_the_sources_and_reused(tmp_path):
    pkg = make_package(tmp_path)
    first, err = fly(tmp_path)
    assert Path(first["dir"]).parent == pkg / "__pycache__"
    assert Path(first["dir"]).name.startswith(jit.STAMP_PREFIX)
    assert first["hits"] == 0 and err == []
    second, err = fly(tmp_path)
    assert second == {"dir": first["dir"], "hits": 2} and err == []
    assert len(index_files(pkg / "__pycache__")) == 2


def test_read_only_install_caches_in_the_user_cache(tmp_path):
    pkg = make_package(tmp_path)
    first, err = fly(tmp_path, str(pkg))          # nothing beside the sources is writable
    user = tmp_path / "xdg" / "ptetc-fdm" / "numba"
    assert Path(first["dir"]).is_relative_to(user)
    assert len(err) == 1 and err[0].startswith("ptetc: note: ")
    assert str(pkg / "__pycache__") in err[0] and str(user) in err[0]
    assert index_files(pkg) == [] and len(index_files(user)) == 2
    second, _ = fly(tmp_path, str(pkg))
    assert second == {"dir": first["dir"], "hits": 2}


def test_without_xdg_cache_home_the_home_cache_is_used(tmp_path):
    pkg = make_package(tmp_path)
    report, err = fly(tmp_path, str(pkg), XDG_CACHE_HOME="")
    assert Path(report["dir"]).is_relative_to(tmp_path / "home" / ".cache" / "ptetc-fdm" / "numba")
    assert len(err) == 1


def test_no_writable_cache_compiles_in_memory(tmp_path):
    make_package(tmp_path)
    report, err = fly(tmp_path, "/")                 # every folder refused
    assert report == {"dir": None, "hits": 0}
    assert len(err) == 1 and "compile in memory" in err[0]
    assert index_files(tmp_path) == []
    again, _ = fly(tmp_path, "/")
    assert again["hits"] == 0


def test_numba_cache_dir_is_used_first(tmp_path):
    pkg = make_package(tmp_path)
    report, err = fly(tmp_path, NUMBA_CACHE_DIR=str(tmp_path / "nc"))
    assert Path(report["dir"]).is_relative_to(tmp_path / "nc") and err == []
    assert index_files(pkg) == []


def test_index_of_an_older_layout_is_not_read(tmp_path):
    """After the NamedTuple a kernel takes moved to another module, numba's index of the
    old layout cannot be unpickled (it names shapes.Point); the run recompiles instead of
    dying in numba's _load_index, and the old stamp's folder is removed."""
    pkg = make_package(tmp_path, "shapes")
    old, _ = fly(tmp_path)
    make_package(tmp_path, "geometry")              # the refactor: shapes.py is gone
    new, err = fly(tmp_path)
    assert new["dir"] != old["dir"] and new["hits"] == 0 and err == []
    assert [p.name for p in (pkg / "__pycache__").iterdir()] == [Path(new["dir"]).name]


_NOTICE = r"""
import sys
import numba
from ptetc_fdm.jit import announce_compilation
announce_compilation()
announce_compilation()                    # installed once
if sys.argv[1] == "compile":
    numba.njit(lambda x: x + 1)(1)
    numba.njit(lambda x: x * 2.0)(1.5)
"""


def test_one_line_while_kernels_compile_none_otherwise():
    def stderr(mode):
        return subprocess.run([sys.executable, "-c", _NOTICE, mode], capture_output=True,
                              text=True, check=True).stderr.splitlines()
    lines = stderr("compile")
    assert lines == [jit.NOTICE] and lines[0].startswith("ptetc: compiling kernels (first run only: ~")
    assert stderr("nothing") == []


def test_as_python_is_the_kernel_to_the_bit_as_plain_python():
    """as_python runs a kernel and the kernels it calls as Python: the compiled results
    to the bit (+, -, * in a fixed order), as a plain function."""
    import numpy as np

    from ptetc_fdm.aircraft.model import _inertia, inertia
    from ptetc_fdm.aircraft.params import load_params
    from ptetc_fdm.control.graph import consensus_weight_links, graph_links

    rng = np.random.default_rng(5)
    a = rng.uniform(0.1, 3.0, (7, 7)) * (rng.uniform(size=(7, 7)) < 0.5)
    np.fill_diagonal(a, 0.0)
    leader, lead, nb = rng.uniform(size=7), rng.uniform(0.1, 2.0, 7), rng.uniform(0.1, 2.0, 7)
    py_links = jit.as_python(graph_links)(a)
    py = jit.as_python(consensus_weight_links)(py_links, leader, lead, nb)
    if jit.is_compiled(graph_links):
        assert not hasattr(jit.as_python(graph_links), "py_func")
        links = graph_links(a)
        assert all(np.array_equal(x, y) for x, y in zip(py_links, links))
        assert np.array_equal(py, consensus_weight_links(links, leader, lead, nb))
    assert py.tolist() == [lead[i] * leader[i] + nb[i] * sum(a[i, j] for j in range(7) if a[i, j] != 0.0)
                           for i in range(7)]
    p = load_params()
    assert inertia(p).tolist() == [[p.Jx, 0.0, -p.Jxz], [0.0, p.Jy, 0.0], [-p.Jxz, 0.0, p.Jz]]
    assert jit.as_python(print) is print and jit.as_python(_inertia) is jit.as_python(_inertia)
