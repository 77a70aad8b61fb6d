"""The shipped folders, ``aircraft/`` and ``scenarios/``: in place in a source tree, else package data.

A clean clone and an editable install read the repository's own top-level folders;
an installed wheel carries copies of them in ``ptetc_fdm/_data/`` (written by the
build step in setup.py), found with importlib.resources (docs/install.md).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

#: The repository, when the package runs from a source tree.
PROJECT_ROOT = Path(__file__).resolve().parents[1]
#: The folders that ship with the package.
SHIPPED = ("aircraft", "scenarios")


def shipped_dirs(folder: str) -> list[Path]:
    """The existing copies of a shipped folder, in search order.

    Parameters
    ----------
    folder : str
        'aircraft' or 'scenarios'.

    Returns
    -------
    list of Path
        The source tree's folder (only when the package runs from a source tree:
        ``pyproject.toml`` beside it), then the installed package data's.
    """
    if folder not in SHIPPED:
        raise ValueError(f"not a shipped folder: {folder!r} (one of {SHIPPED})")
    found = []
    if (PROJECT_ROOT / "pyproject.toml").is_file():
        found.append(PROJECT_ROOT / folder)
    found.append(Path(str(resources.files("ptetc_fdm").joinpath("_data", folder))))
    return [d for d in found if d.is_dir()]


def data_path(relative: str) -> Path:
    """A shipped file or folder, e.g. ``data_path("scenarios/paper.yaml")``.

    Raises FileNotFoundError when no copy of the folder holds it.
    """
    folder, _, rest = relative.partition("/")
    if ".." in Path(rest).parts or Path(rest).is_absolute():
        raise ValueError(f"not a path inside the shipped folders: {relative!r}")
    for base in shipped_dirs(folder):
        if (base / rest).exists():
            return base / rest
    raise FileNotFoundError(f"{relative} is not shipped with ptetc_fdm")
