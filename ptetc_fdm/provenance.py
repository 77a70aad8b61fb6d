"""What produced a result: the versions that can change its numbers, and the git commit.

meta.json of every run carries :func:`provenance` (event counts of the event-triggered
law move with the last bits of numpy's and numba's arithmetic, docs/results.md).
"""

from __future__ import annotations

import os
import platform
import subprocess
from importlib import metadata
from ptetc_fdm.data import PROJECT_ROOT

#: Distributions whose version is recorded (the project's own first).
DISTRIBUTIONS = ("ptetc-fdm", "jsbsim", "numpy", "numba", "llvmlite", "pandas")
#: The checkout the package was imported from, if it is one (a wheel install is not).
SOURCE_ROOT = PROJECT_ROOT


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def _git(*args: str) -> str | None:
    """Output of a read-only git command in SOURCE_ROOT; None if git is missing or fails."""
    try:
        done = subprocess.run(["git", "-C", str(SOURCE_ROOT), *args], capture_output=True, text=True,
                              timeout=10, env={**os.environ, "GIT_OPTIONAL_LOCKS": "0"})
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


def git_state() -> tuple[str | None, bool | None]:
    """(commit, dirty) of the checkout the package runs from; (None, None) outside one.

    dirty: a tracked file differs from the commit (untracked files do not count)."""
    if not (SOURCE_ROOT / ".git").exists():
        return None, None
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no")
    if commit is None or status is None:
        return None, None
    return commit.strip(), bool(status.strip())


def provenance() -> dict:
    """Versions and git state for meta.json.

    Returns
    -------
    dict
        ``python`` and one key per :data:`DISTRIBUTIONS` entry (the project's as
        ``package``): version strings, None where not installed; ``git_commit`` (40 hex
        digits) and ``git_dirty`` (bool), both None outside a git checkout.
    """
    out = {"package": _version(DISTRIBUTIONS[0]), "python": platform.python_version()}
    out.update({d: _version(d) for d in DISTRIBUTIONS[1:]})
    out["git_commit"], out["git_dirty"] = git_state()
    return out
