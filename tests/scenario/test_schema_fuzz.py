"""Property-based fuzzing of the scenario loader through `ptetc validate`: mutations of the
shipped scenarios (deleted and renamed keys, wrong types, non-finite and extreme numbers,
random expressions) give exit 0, or exit 2 with one line per problem, never a traceback."""

import copy
import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ptetc_fdm.cli import main


def _base(path):
    data = yaml.safe_load(open(path))
    data["duration_s"] = 0.2                  # build() samples the grid: keep each example cheap
    data.pop("log_every", None)
    return data


BASES = [_base(f"scenarios/{name}.yaml") for name in ("paper", "funnel", "crosscheck", "minimal")]


def _paths(node, prefix=()):
    """Every (path) to a value in nested dicts and lists."""
    out = []
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        out.append(prefix + (key,))
        out.extend(_paths(value, prefix + (key,)))
    return out


NUMBERS = st.sampled_from([0, -1, 1, 0.5, 3, 1e-6, -1e-9, 1e12 + 1, -1e13, 1e308, -1e308, math.nan,
                           math.inf, -math.inf, 10 ** 30, 2 ** 63])
ATOMS = st.sampled_from(["t", "pi", "e", "1", "0", "-1", "1e308", "0.5", "1e-300"])
EXPRESSIONS = st.recursive(
    ATOMS,
    lambda inner: st.one_of(
        st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "^"]), inner).map(lambda x: f"({x[0]} {x[1]} {x[2]})"),
        st.tuples(st.sampled_from(["sin", "cos", "exp", "log", "sqrt", "tan", "abs", "step", "nosuch"]), inner)
        .map(lambda x: f"{x[0]}({x[1]})")),
    max_leaves=6) | st.text(alphabet="t()+-*/^.,0123456789eax_[]'\"", max_size=12)
VALUES = st.one_of(NUMBERS, EXPRESSIONS, st.sampled_from([None, True, False, "", [], {}, [1, 2], {"a": 1},
                                                          [[0, 0, 0]] * 4, "abc"]))


@st.composite
def mutated(draw):
    data = yaml.safe_load(yaml.safe_dump(draw(st.sampled_from(BASES))))
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(data)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        key = path[-1]
        action = draw(st.sampled_from(["delete", "rename", "replace", "replace", "replace"]))
        if action == "delete":
            del parent[key]
        elif action == "rename" and isinstance(parent, dict):
            parent[str(key) + draw(st.sampled_from(["x", "_", "s", " "]))] = parent.pop(key)
        else:
            parent[key] = copy.deepcopy(draw(VALUES))   # sampled constants are shared
    return data


@settings(max_examples=200, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=mutated())
def test_validate_never_tracebacks(tmp_path, capsys, data):
    path = tmp_path / "fuzz.yaml"
    path.write_text(yaml.dump(data, Dumper=yaml.CSafeDumper, allow_unicode=True))
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    if code == 0:
        assert out.startswith(f"{path}: OK for ") and not err
    else:
        assert code == 2
        lines = err.splitlines()
        assert 1 <= len(lines) <= 20, err
        for line in lines:
            assert line.startswith(f"ptetc: error: {path}"), err
        assert "Traceback" not in err
