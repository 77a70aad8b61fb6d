"""Reading a YAML input file (scenario, coefficient table) that is refused, in one line,
whatever is wrong with it: not there, a directory, unreadable, too big, not UTF-8, bad
YAML, a key given twice, empty, not a mapping, or holding a number that is not finite
or beyond any quantity used here (:func:`bad_numbers`)."""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import yaml

from ptetc_fdm.errors import ConfigError

#: Larger input files are refused (a scenario is a few kB).
MAX_BYTES = 1_000_000
#: Numbers of larger magnitude are refused: no quantity here comes near, and products
#: of such numbers overflow (1e308 squared is inf).
MAX_MAGNITUDE = 1e12
#: At most this many values are looked at (YAML aliases can expand a small file a lot).
MAX_VALUES = 100_000


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader (libyaml's when there) refusing a key given twice in one mapping
    (safe_load keeps the last)."""


def _mapping(loader, node, deep=False):
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
            seen.add(key)
        except TypeError:                   # an unhashable key: the constructor says so
            break
        if duplicate:
            raise yaml.constructor.ConstructorError(
                None, None, f"key {key!r} given twice", key_node.start_mark)
    return loader.construct_mapping(node, deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)
# YAML 1.1 (PyYAML) reads 1e-3 and 1e308 as strings (a float needs a dot there); here
# they are numbers, as in YAML 1.2 and JSON.
_UniqueKeyLoader.yaml_implicit_resolvers = {
    k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_UniqueKeyLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def read_mapping(path: Path | str, what: str) -> dict:
    """The top-level mapping of the YAML file ``path``; ``what`` names it in errors
    ('scenario file'). Raises ConfigError (field '') for every reason the file is unusable."""
    path = Path(path)
    try:
        if path.is_dir():
            raise ConfigError(path, "", f"is a directory, not a {what}")
        if not path.is_file():
            raise ConfigError(path, "", f"{what} not found")
        if path.stat().st_size > MAX_BYTES:
            raise ConfigError(path, "", f"larger than {MAX_BYTES} bytes: not a {what}")
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(_short(path), "", f"cannot read the {what}: {os.strerror(exc.errno) if exc.errno else exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(path, "", f"not a UTF-8 text file (byte 0x{data[exc.start]:02x} at offset {exc.start})") from None
    try:
        raw = yaml.load(text, Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or getattr(exc, "reason", None) or str(exc) or "invalid YAML"
        raise ConfigError(path, "", f"YAML syntax error{where}: {problem}") from None
    except RecursionError:
        raise ConfigError(path, "", "YAML nested too deeply") from None
    except ValueError as exc:               # e.g. an integer of more than 4300 digits
        raise ConfigError(path, "", f"YAML value not readable: {exc}") from None
    if raw is None:
        raise ConfigError(path, "", f"the {what} is empty")
    if not isinstance(raw, dict):
        raise ConfigError(path, "", f"expected a mapping of fields at the top level, got {_kind(raw)}")
    return raw


def read_value(text: str):
    """One YAML value from a string (a command-line ``--set``), read as the files are:
    ``1e-3`` is a number. Raises yaml.YAMLError."""
    return yaml.load(text, Loader=_UniqueKeyLoader)


def bad_numbers(data, loc: tuple = ()) -> list[tuple[tuple, str]]:
    """(location, reason) of every number in ``data`` (nested dicts and lists) that is
    not finite or larger in magnitude than MAX_MAGNITUDE; booleans are not numbers here.
    Beyond MAX_VALUES values, that alone (location ()) is the answer."""
    found: list[tuple[tuple, str]] = []
    stack = [(loc, data)]
    seen = 0
    while stack:
        where, value = stack.pop()
        seen += 1
        if seen > MAX_VALUES:
            return [((), f"more than {MAX_VALUES} values (YAML aliases expanding?)")]
        if isinstance(value, dict):
            stack.extend((where + (k,), v) for k, v in reversed(list(value.items())))
        elif isinstance(value, (list, tuple)):
            stack.extend((where + (i,), v) for i, v in reversed(list(enumerate(value))))
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            if isinstance(value, float) and not math.isfinite(value):
                found.append((where, f"not a finite number (got {value})"))
            elif abs(value) > MAX_MAGNITUDE:
                shown = f"{value:g}" if isinstance(value, float) else f"an integer of {len(str(abs(value)))} digits"
                found.append((where, f"magnitude above {MAX_MAGNITUDE:g} (got {shown})"))
    return found


def _kind(value) -> str:
    return {list: "a list", str: "a string", bool: "a boolean", int: "a number", float: "a number"}.get(
        type(value), f"a {type(value).__name__}")


def _short(path: Path) -> str:
    text = str(path)
    return text if len(text) <= 200 else text[:100] + "..." + text[-60:]
