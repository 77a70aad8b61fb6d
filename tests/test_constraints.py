"""constraints.txt pins every distribution the project needs, transitive ones included."""

import re
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]


def _pins() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "constraints.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            m = re.fullmatch(r"([A-Za-z0-9._-]+)==([A-Za-z0-9.+!-]+)", line.strip())
            assert m, f"not an exact pin: {line!r}"
            name = canonicalize_name(m.group(1))
            assert name not in pins, f"pinned twice: {name}"
            pins[name] = m.group(2)
    return pins


def _closure(extras=("test",)) -> set[str]:
    """The names of ptetc-fdm's requirements (with the given extras), recursively, as
    installed here."""
    seen, todo = set(), [("ptetc-fdm", set(extras))]
    while todo:
        dist, ex = todo.pop()
        for spec in metadata.requires(dist) or []:
            req = Requirement(spec)
            if req.marker is not None and not any(req.marker.evaluate({"extra": e}) for e in ex | {""}):
                continue
            name = canonicalize_name(req.name)
            if name not in seen:
                seen.add(name)
                todo.append((req.name, set(req.extras)))
    return seen


def test_every_requirement_is_pinned():
    pins = _pins()
    missing = _closure() - set(pins)
    assert not missing, f"not in constraints.txt: {sorted(missing)}"


def test_the_declared_dependencies_are_pinned_within_their_ranges():
    pins = _pins()
    for spec in metadata.requires("ptetc-fdm"):
        req = Requirement(spec)
        assert req.specifier.contains(pins[canonicalize_name(req.name)]), (spec, pins[canonicalize_name(req.name)])
