"""Tests for ptetc_fdm.expressions: values, exact derivatives, errors."""

import math

import numpy as np
import pytest

from ptetc_fdm.expressions import ExpressionError, TimeFunction, parse

RNG = np.random.default_rng(1)

# expression, python reference f(t), where t is sampled (lo, hi)
CASES = [
    ("5 + sin(0.1*t)", lambda t: 5 + np.sin(0.1 * t), (0, 40)),
    ("15*exp(-t) + 5", lambda t: 15 * np.exp(-t) + 5, (0, 40)),
    ("0.25*sin(t)", lambda t: 0.25 * np.sin(t), (0, 40)),
    ("0.4*cos(2*t)", lambda t: 0.4 * np.cos(2 * t), (0, 40)),
    ("2*t^2", lambda t: 2 * t**2, (-5, 5)),
    ("2*t**2", lambda t: 2 * t**2, (-5, 5)),
    ("-t^2", lambda t: -(t**2), (-5, 5)),
    ("2^-t", lambda t: 2.0**-t, (-3, 3)),
    ("2^3^t", lambda t: 2.0 ** (3.0**t), (-1, 1)),
    ("t^t", lambda t: t**t, (0.2, 3)),
    ("e^t - exp(t) + pi", lambda t: np.pi + 0 * t, (0, 2)),
    ("tan(t/4)", lambda t: np.tan(t / 4), (-3, 3)),
    ("log(1 + t^2)", lambda t: np.log(1 + t**2), (-5, 5)),
    ("sqrt(1 + t)", lambda t: np.sqrt(1 + t), (0, 10)),
    ("tanh(2*t - 1)", lambda t: np.tanh(2 * t - 1), (-3, 3)),
    ("abs(t - 1)", lambda t: np.abs(t - 1), (-3, 3)),
    ("min(t, 2, 4 - t)", lambda t: np.minimum(np.minimum(t, 2), 4 - t), (0, 5)),
    ("max(sin(t), cos(t))", lambda t: np.maximum(np.sin(t), np.cos(t)), (0, 10)),
    ("20 - 5*step(t - 10)", lambda t: np.where(t >= 10, 15.0, 20.0), (0, 20)),
    ("3*sign(t - 1)*t", lambda t: 3 * np.sign(t - 1) * t, (-3, 3)),
    ("(1 + t)/(2 + t^2)", lambda t: (1 + t) / (2 + t**2), (-5, 5)),
    ("1/(t + 10) - t/3/2", lambda t: 1 / (t + 10) - t / 3 / 2, (0, 5)),
    ("-(-(t)) + +t", lambda t: 2 * t, (0, 5)),
    ("1.5e-1*t + .5", lambda t: 0.15 * t + 0.5, (0, 5)),
    ("-3", lambda t: -3 + 0 * t, (0, 5)),
]


@pytest.mark.parametrize("text,ref,span", CASES, ids=[c[0] for c in CASES])
def test_value_and_derivative(text, ref, span):
    f = parse(text)
    t = RNG.uniform(*span, size=200)
    np.testing.assert_allclose(f.value(t), ref(t), rtol=1e-12, atol=1e-12)
    # central differences, skipping points next to a kink or jump
    h = 1e-6
    fd = (ref(t + h) - ref(t - h)) / (2 * h)
    second = np.abs(ref(t + h) - 2 * ref(t) + ref(t - h))
    smooth = second < 1e-6
    assert smooth.mean() > 0.9
    np.testing.assert_allclose(f.derivative(t)[smooth], fd[smooth], rtol=1e-5, atol=1e-5)


def test_step_switches_at_the_time():
    f = parse("20 - 5*step(t - 10)")
    assert f.value(9.999) == 20.0 and f.value(10.0) == 15.0 and f.value(30.0) == 15.0
    assert f.derivative(10.0) == 0.0


def test_scalars_arrays_and_constants():
    f = parse("t^2")
    assert isinstance(f.value(3), float) and f.value(3) == 9.0
    assert f.value(np.ones((2, 4))).shape == (2, 4)
    c = parse(7)
    assert c.is_constant and c.value(1.0) == 7.0 and c.derivative(1.0) == 0.0
    np.testing.assert_array_equal(c.value(np.arange(3.0)), [7, 7, 7])
    np.testing.assert_array_equal(c.derivative(np.arange(3.0)), [0, 0, 0])
    assert parse(-2.5).value(0.0) == -2.5
    assert parse("2*pi").value(0.0) == pytest.approx(2 * math.pi)
    assert parse("e").value(0.0) == pytest.approx(math.e)


def test_scaled_and_text():
    f = parse("5 + sin(0.1*t)")
    g = f.scaled(math.pi / 180)
    t = np.linspace(0, 40, 11)
    np.testing.assert_allclose(g.value(t), f.value(t) * math.pi / 180)
    np.testing.assert_allclose(g.derivative(t), f.derivative(t) * math.pi / 180)
    assert g.text == f.text == "5 + sin(0.1*t)"
    h = parse("12.5", scale=math.pi / 180)
    assert h.value(0.0) == pytest.approx(math.radians(12.5))
    assert parse(f) is f


def test_diff_gives_second_derivative():
    f = parse("sin(2*t)")
    t = np.linspace(0, 3, 7)
    np.testing.assert_allclose(f.diff().derivative(t), -4 * np.sin(2 * t), atol=1e-12)


def test_sample_reports_non_finite():
    with pytest.raises(ExpressionError, match=r"'log\(t\)': value is not finite at t = 0 s"):
        parse("log(t)").sample(np.array([0.0, 1.0]))
    with pytest.raises(ExpressionError, match="derivative is not finite at t = 0 s"):
        parse("sqrt(t)").sample(np.array([1.0, 0.0]))
    f, df = parse("t").sample(np.array([0.0, 1.0]))
    np.testing.assert_array_equal(df, [1.0, 1.0])


@pytest.mark.parametrize("text,message", [
    ("x", "unknown name 'x'"),
    ("5 + sin(x*t)", "unknown name 'x'"),
    ("__import__('os')", "unknown function '__import__'"),
    ("os.system('ls')", "unknown name 'os'"),
    ("t.real", "attribute access"),
    ("eval('1')", "unknown function 'eval'"),
    ("foo(t)", "unknown function 'foo'"),
    ("t(2)", "unknown function 't'"),
    ("", "empty expression"),
    ("   ", "empty expression"),
    ("sin", "'sin' is a function"),
    ("sin(t, t)", "sin() takes 1 argument, got 2"),
    ("max(t)", "max() takes 2 or more arguments"),
    ("(t", "syntax error at column 3: expected ')'"),
    ("t)", "syntax error at column 2: unexpected ')'"),
    ("t +", "syntax error at column 4: unexpected end"),
    ("2t", "write 2*t"),
    ("t < 2", "comparisons are not allowed"),
    ("[t]", "indexing"),
    ("'t'", "strings are not allowed"),
    ("t = 1", "assignment"),
    ("lambda: 1", "unknown name 'lambda'"),
    ("1/0", "division by zero"),
    ("t/(2-2)", "division by zero"),
    ("1e999", "too large"),
    ("(-2)^t", "positive base"),
    ("t % 2", "unexpected character '%'"),
    ("(" * 5000 + "t" + ")" * 5000, "longer than"),
    ("(" * 300 + "t" + ")" * 300, "nested too deeply"),
])
def test_errors(text, message):
    with pytest.raises(ExpressionError) as info:
        parse(text, name="bands.pitch")
    assert message in str(info.value)
    assert info.value.field == "bands.pitch"
    assert "\n" not in str(info.value)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("bad", [None, True, [1, 2], {"a": 1}, float("nan"), float("inf")])
def test_bad_types(bad):
    with pytest.raises(ExpressionError):
        parse(bad, name="k")


def test_repr_and_str():
    f = parse("2*t^2")
    assert "2*t^2" in repr(f)
    assert isinstance(str(f.diff()), str)
    assert isinstance(f, TimeFunction)


def test_longest_flat_sum_evaluates():
    text = "+".join(["t"] * 500)
    f = parse(text)
    assert f.value(2.0) == 1000.0 and f.derivative(2.0) == 500.0
