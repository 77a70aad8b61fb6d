"""meta.json provenance: versions as installed, the git commit and whether the checkout
differs from it, and nulls outside a checkout."""

import json
import platform
import subprocess
from importlib import metadata

import numpy

from ptetc_fdm import provenance as P


def _git(repo, *args):
    subprocess.run(["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t", *args],
                   check=True, capture_output=True)


def test_versions_are_the_installed_ones():
    p = P.provenance()
    assert p["python"] == platform.python_version()
    assert p["numpy"] == numpy.__version__
    assert p["package"] == metadata.version("ptetc-fdm")
    for dist in ("jsbsim", "numba", "llvmlite", "pandas"):
        assert p[dist] == metadata.version(dist)
    json.dumps(p)                                   # it goes into meta.json


def test_git_state_of_a_checkout(tmp_path, monkeypatch):
    repo = tmp_path / "src"
    repo.mkdir()
    (repo / "a.txt").write_text("one\n")
    _git(repo, "init", "-q")
    _git(repo, "add", "a.txt")
    _git(repo, "commit", "-qm", "first")
    head = subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True,
                          text=True, check=True).stdout.strip()
    monkeypatch.setattr(P, "SOURCE_ROOT", repo)
    assert P.git_state() == (head, False)
    (repo / "untracked.txt").write_text("x\n")      # untracked files do not count
    assert P.git_state() == (head, False)
    (repo / "a.txt").write_text("two\n")
    assert P.git_state() == (head, True)
    assert P.provenance()["git_commit"] == head and P.provenance()["git_dirty"] is True


def test_no_checkout_gives_nulls(tmp_path, monkeypatch):
    monkeypatch.setattr(P, "SOURCE_ROOT", tmp_path)  # e.g. an installed wheel in site-packages
    assert P.git_state() == (None, None)
    p = P.provenance()
    assert p["git_commit"] is None and p["git_dirty"] is None
