"""Safe time expressions in t (seconds) with exact derivatives, without eval.

A small recursive-descent parser builds a tree; d/dt is a second tree built
symbolically, so ``derivative`` is exact (no finite differences).

Grammar (usual precedence; ``^`` and ``**`` are the same, right-associative,
and bind tighter than unary minus: ``-t^2`` is ``-(t^2)``)::

    expr  := term (('+' | '-') term)*
    term  := unary (('*' | '/') unary)*
    unary := ('-' | '+') unary | power
    power := atom (('^' | '**') unary)?
    atom  := number | 't' | 'pi' | 'e' | name '(' expr (',' expr)* ')' | '(' expr ')'

Functions: sin cos tan exp log sqrt abs tanh sign min max step.
``log`` is natural. ``step(x)`` is the Heaviside function (1 for x >= 0,
else 0) and ``sign`` the sign; both have derivative 0, so
``"20 - 5*step(t - 10)"`` is 20 before t = 10 s and 15 from then on.
``abs``, ``min`` and ``max`` have kinks: their derivative is the one-sided
value of the branch that is active (``sign(u) u'`` for abs; the first argument
wins ties in min/max). ``min``/``max`` take two or more arguments.

Where a function is undefined (``log`` of a negative number, ``1/t`` at 0) the
value is nan or inf without a warning; :meth:`TimeFunction.sample` raises
:class:`ExpressionError` there.
"""

from __future__ import annotations

import math
import numbers
import re
from typing import Callable

import numpy as np

__all__ = ["ExpressionError", "TimeFunction", "parse", "FUNCTIONS", "CONSTANTS"]


class ExpressionError(ValueError):
    """A bad expression; ``str(err)`` is the one-line reason, ``err.field`` the name passed to parse."""

    def __init__(self, reason: str, field: str = ""):
        self.reason = reason
        self.field = field
        super().__init__(reason)


CONSTANTS = {"pi": math.pi, "e": math.e}


# --------------------------------------------------------------------------- nodes

class _Node:
    """An expression tree node: ``ev(t)`` evaluates, ``diff()`` returns d/dt as a node."""

    prec = 100  # precedence used only for printing

    def ev(self, t):  # pragma: no cover - abstract
        raise NotImplementedError

    def diff(self) -> "_Node":  # pragma: no cover - abstract
        raise NotImplementedError


class _Const(_Node):
    def __init__(self, value: float):
        self.value = float(value)
        self.prec = 3 if self.value < 0 else 100

    def ev(self, t):
        return self.value

    def diff(self):
        return _ZERO

    def __str__(self):
        if self.value == math.pi:
            return "pi"
        if self.value == math.e:
            return "e"
        text = repr(self.value)
        return text[:-2] if text.endswith(".0") else text


_ZERO = _Const(0.0)
_ONE = _Const(1.0)


class _T(_Node):
    def ev(self, t):
        return t

    def diff(self):
        return _ONE

    def __str__(self):
        return "t"


def _is(node: _Node, value: float) -> bool:
    return isinstance(node, _Const) and node.value == value


def _fold(value) -> _Const:
    """A constant made by folding; a non-finite one means the text is wrong."""
    value = float(value)
    if not math.isfinite(value):
        raise ExpressionError(f"a constant part evaluates to {value}")
    return _Const(value)


class _Binary(_Node):
    op = "?"

    def __init__(self, a: _Node, b: _Node):
        self.a, self.b = a, b

    def __str__(self):
        left = _wrap(self.a, self.prec, right=False, op=self.op)
        right = _wrap(self.b, self.prec, right=True, op=self.op)
        return f"{left} {self.op} {right}" if self.prec == 1 else f"{left}{self.op}{right}"


def _wrap(node: _Node, prec: int, right: bool, op: str) -> str:
    text = str(node)
    need = node.prec < prec or (node.prec == prec and (
        (right and op in "-/") or (not right and op == "^")))
    return f"({text})" if need else text


class _Add(_Binary):
    op, prec = "+", 1

    def ev(self, t):
        return self.a.ev(t) + self.b.ev(t)

    def diff(self):
        return add(self.a.diff(), self.b.diff())


class _Sub(_Binary):
    op, prec = "-", 1

    def ev(self, t):
        return self.a.ev(t) - self.b.ev(t)

    def diff(self):
        return sub(self.a.diff(), self.b.diff())


class _Mul(_Binary):
    op, prec = "*", 2

    def ev(self, t):
        return self.a.ev(t) * self.b.ev(t)

    def diff(self):
        return add(mul(self.a.diff(), self.b), mul(self.a, self.b.diff()))


class _Div(_Binary):
    op, prec = "/", 2

    def ev(self, t):
        return self.a.ev(t) / self.b.ev(t)

    def diff(self):
        # (a/b)' = a'/b - a b' / b^2
        return sub(div(self.a.diff(), self.b),
                   div(mul(self.a, self.b.diff()), power(self.b, _Const(2.0))))


class _Pow(_Binary):
    op, prec = "^", 4

    def ev(self, t):
        return np.power(self.a.ev(t), self.b.ev(t))

    def diff(self):
        a, b = self.a, self.b
        if isinstance(b, _Const):  # c u^(c-1) u'
            return mul(mul(b, power(a, _fold(b.value - 1.0))), a.diff())
        if isinstance(a, _Const):  # c^v log(c) v'
            if a.value <= 0.0:
                raise ExpressionError("a power with an exponent in t needs a positive base")
            return mul(mul(self, _fold(np.log(a.value))), b.diff())
        # u^v (v' log u + v u'/u)
        return mul(self, add(mul(b.diff(), call("log", a)), div(mul(b, a.diff()), a)))


class _Neg(_Node):
    prec = 3

    def __init__(self, a: _Node):
        self.a = a

    def ev(self, t):
        return -self.a.ev(t)

    def diff(self):
        return neg(self.a.diff())

    def __str__(self):
        inner = str(self.a)
        return f"-({inner})" if self.a.prec < 4 else f"-{inner}"


def _where_le(a, b, x, y):
    return np.where(a <= b, x, y)


def _where_ge(a, b, x, y):
    return np.where(a >= b, x, y)


def _step(x):
    return np.where(x >= 0.0, 1.0, 0.0)


# name -> (numpy function, number of arguments or None for 2+)
_FUNCS: dict[str, tuple[Callable, int | None]] = {
    "sin": (np.sin, 1), "cos": (np.cos, 1), "tan": (np.tan, 1),
    "exp": (np.exp, 1), "log": (np.log, 1), "sqrt": (np.sqrt, 1),
    "abs": (np.abs, 1), "tanh": (np.tanh, 1), "sign": (np.sign, 1),
    "step": (_step, 1), "min": (np.minimum, None), "max": (np.maximum, None),
}
# internal helpers for derivatives of min/max; never reachable from text
_INTERNAL: dict[str, tuple[Callable, int]] = {"_where_le": (_where_le, 4), "_where_ge": (_where_ge, 4)}

FUNCTIONS = tuple(_FUNCS)


class _Call(_Node):
    def __init__(self, name: str, args: list[_Node]):
        self.name, self.args = name, args
        self.fn = (_FUNCS.get(name) or _INTERNAL[name])[0]

    def ev(self, t):
        return self.fn(*(a.ev(t) for a in self.args))

    def diff(self):
        n, args = self.name, self.args
        if n in ("step", "sign"):
            return _ZERO
        if n in ("min", "max"):
            a, b = args
            return call("_where_le" if n == "min" else "_where_ge", a, b, a.diff(), b.diff())
        if n.startswith("_where"):
            a, b, x, y = args
            return call(n, a, b, x.diff(), y.diff())
        (u,) = args
        du = u.diff()
        if _is(du, 0.0):
            return _ZERO
        if n == "sin":
            inner = call("cos", u)
        elif n == "cos":
            inner = neg(call("sin", u))
        elif n == "tan":
            inner = div(_ONE, power(call("cos", u), _Const(2.0)))
        elif n == "exp":
            inner = self
        elif n == "log":
            return div(du, u)
        elif n == "sqrt":
            return div(du, mul(_Const(2.0), self))
        elif n == "abs":
            inner = call("sign", u)
        elif n == "tanh":
            inner = sub(_ONE, power(self, _Const(2.0)))
        else:  # pragma: no cover - table and branches kept in step
            raise AssertionError(n)
        return mul(inner, du)

    def __str__(self):
        return f"{self.name}({', '.join(str(a) for a in self.args)})"


# ----------------------------------------------------- constructors with folding

def add(a: _Node, b: _Node) -> _Node:
    if isinstance(a, _Const) and isinstance(b, _Const):
        return _fold(a.value + b.value)
    if _is(a, 0.0):
        return b
    if _is(b, 0.0):
        return a
    return _Add(a, b)


def sub(a: _Node, b: _Node) -> _Node:
    if isinstance(a, _Const) and isinstance(b, _Const):
        return _fold(a.value - b.value)
    if _is(b, 0.0):
        return a
    if _is(a, 0.0):
        return neg(b)
    return _Sub(a, b)


def mul(a: _Node, b: _Node) -> _Node:
    if isinstance(a, _Const) and isinstance(b, _Const):
        return _fold(a.value * b.value)
    if _is(a, 0.0) or _is(b, 0.0):
        return _ZERO
    if _is(a, 1.0):
        return b
    if _is(b, 1.0):
        return a
    return _Mul(a, b)


def div(a: _Node, b: _Node) -> _Node:
    if isinstance(b, _Const) and b.value == 0.0:
        raise ExpressionError("division by zero")
    if isinstance(a, _Const) and isinstance(b, _Const):
        return _fold(a.value / b.value)
    if _is(a, 0.0):
        return _ZERO
    if _is(b, 1.0):
        return a
    return _Div(a, b)


def power(a: _Node, b: _Node) -> _Node:
    if isinstance(a, _Const) and isinstance(b, _Const):
        with np.errstate(all="ignore"):
            return _fold(np.power(np.float64(a.value), b.value))
    if _is(b, 0.0):
        return _ONE
    if _is(b, 1.0):
        return a
    return _Pow(a, b)


def neg(a: _Node) -> _Node:
    if isinstance(a, _Const):
        return _Const(-a.value)
    if isinstance(a, _Neg):
        return a.a
    return _Neg(a)


def call(name: str, *args: _Node) -> _Node:
    node = _Call(name, list(args))
    if all(isinstance(a, _Const) for a in args):
        with np.errstate(all="ignore"):
            return _fold(node.ev(0.0))
    return node


# -------------------------------------------------------------------- tokenizer

_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z_0-9]*)
  | (?P<op>\*\*|[-+*/^(),])
""", re.VERBOSE)

_HINTS = {
    ".": "attribute access ('.') is not allowed",
    "'": "strings are not allowed", '"': "strings are not allowed",
    "[": "indexing ('[') is not allowed", "=": "assignment and comparison are not allowed",
    "<": "comparisons are not allowed (use step(x))", ">": "comparisons are not allowed (use step(x))",
}


def _tokenize(text: str) -> list[tuple[str, str, int]]:
    """(kind, text, column) tokens; an unknown character becomes a 'bad' token."""
    tokens, pos = [], 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            tokens.append(("bad", text[pos], pos + 1))
            break
        if m.lastgroup != "ws":
            tokens.append((m.lastgroup, m.group(), pos + 1))
        pos = m.end()
    tokens.append(("end", "", len(text) + 1))
    return tokens


class _Parser:
    def __init__(self, text: str):
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0

    def peek(self):
        return self.tokens[self.i]

    def take(self):
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def fail(self, tok, what: str | None = None):
        kind, value, col = tok
        if kind == "bad":
            hint = _HINTS.get(value, f"unexpected character {value!r}")
            raise ExpressionError(f"{hint} at column {col} in {self.text!r}")
        if what is None:
            what = "unexpected end of expression" if kind == "end" else f"unexpected {value!r}"
        raise ExpressionError(f"syntax error at column {col}: {what} in {self.text!r}")

    def expect(self, value: str):
        tok = self.take()
        if tok[1] != value or tok[0] not in ("op",):
            got = "end of expression" if tok[0] == "end" else repr(tok[1])
            self.fail(tok, f"expected {value!r}, got {got}")

    def parse(self) -> _Node:
        node = self.expr()
        tok = self.peek()
        if tok[0] != "end":
            prev = self.tokens[self.i - 1]
            if prev[0] == "num" and tok[0] == "name":
                self.fail(tok, f"unexpected {tok[1]!r} (write {prev[1]}*{tok[1]})")
            self.fail(tok)
        return node

    def expr(self):
        node = self.term()
        while self.peek()[1] in ("+", "-") and self.peek()[0] == "op":
            op = self.take()[1]
            node = (add if op == "+" else sub)(node, self.term())
        return node

    def term(self):
        node = self.unary()
        while self.peek()[1] in ("*", "/") and self.peek()[0] == "op":
            op = self.take()[1]
            node = (mul if op == "*" else div)(node, self.unary())
        return node

    def unary(self):
        tok = self.peek()
        if tok[0] == "op" and tok[1] in ("-", "+"):
            self.take()
            inner = self.unary()
            return neg(inner) if tok[1] == "-" else inner
        return self.power()

    def power(self):
        base = self.atom()
        tok = self.peek()
        if tok[0] == "op" and tok[1] in ("^", "**"):
            self.take()
            return power(base, self.unary())
        return base

    def atom(self):
        tok = self.take()
        kind, value, col = tok
        if kind == "num":
            if not math.isfinite(float(value)):
                raise ExpressionError(f"the number {value} is too large in {self.text!r}")
            return _Const(float(value))
        if kind == "op" and value == "(":
            node = self.expr()
            self.expect(")")
            return node
        if kind == "name":
            is_call = self.peek()[1] == "("
            if value in _FUNCS:
                if not is_call:
                    raise ExpressionError(f"'{value}' is a function: write {value}(...) in {self.text!r}")
                return self.call(value)
            if is_call:
                raise ExpressionError(
                    f"unknown function '{value}' (allowed: {', '.join(FUNCTIONS)}) in {self.text!r}")
            if value == "t":
                return _T()
            if value in CONSTANTS:
                return _Const(CONSTANTS[value])
            raise ExpressionError(f"unknown name '{value}' (use t, pi, e) in {self.text!r}")
        self.fail(tok)

    def call(self, name: str) -> _Node:
        self.expect("(")
        args = [self.expr()]
        while self.peek()[1] == "," and self.peek()[0] == "op":
            self.take()
            args.append(self.expr())
        self.expect(")")
        nargs = _FUNCS[name][1]
        if nargs is None:
            if len(args) < 2:
                raise ExpressionError(f"{name}() takes 2 or more arguments, got {len(args)} in {self.text!r}")
            node = args[0]
            for other in args[1:]:
                node = call(name, node, other)
            return node
        if len(args) != nargs:
            raise ExpressionError(f"{name}() takes {nargs} argument, got {len(args)} in {self.text!r}")
        return call(name, *args)


# ----------------------------------------------------------------- public API

class TimeFunction:
    """f(t) and its exact derivative, vectorised over t (s); ``text`` is what the user wrote."""

    def __init__(self, node: _Node, text: str, scale: float = 1.0):
        self._node = node
        self._dnode = node.diff()
        self.text = text
        self.scale = scale

    @property
    def is_constant(self) -> bool:
        """True when f does not depend on t."""
        return isinstance(self._node, _Const)

    def _eval(self, node: _Node, t):
        arr = np.asarray(t, dtype=float)
        with np.errstate(all="ignore"):
            out = node.ev(arr)
        out = np.broadcast_to(np.asarray(out, dtype=float), arr.shape)
        return float(out) if arr.ndim == 0 else np.array(out)

    def value(self, t):
        """f(t): a float for a scalar t, else an array shaped like t."""
        return self._eval(self._node, t)

    def derivative(self, t):
        """df/dt (1/s times the unit of f), shaped like value."""
        return self._eval(self._dnode, t)

    def sample(self, t):
        """(f(t), f'(t)); raises ExpressionError at the first t where either is not finite."""
        f, df = self.value(t), self.derivative(t)
        for what, arr in (("value", f), ("derivative", df)):
            bad = ~np.isfinite(np.asarray(arr))
            if bad.any():
                t_bad = np.broadcast_to(np.asarray(t, dtype=float), np.shape(bad))[bad].flat[0]
                raise ExpressionError(f"{self.text!r}: {what} is not finite at t = {t_bad:g} s")
        return f, df

    def scaled(self, k: float) -> "TimeFunction":
        """k f(t) (e.g. k = pi/180 for degrees -> rad); ``text`` is kept."""
        return TimeFunction(mul(_fold(k), self._node), self.text, self.scale * float(k))

    def diff(self) -> "TimeFunction":
        """The derivative as a TimeFunction."""
        return TimeFunction(self._dnode, f"d/dt({self.text})", self.scale)

    def __str__(self):
        return str(self._node)

    def __repr__(self):
        extra = f", scale={self.scale!r}" if self.scale != 1.0 else ""
        return f"TimeFunction({self.text!r}{extra})"


MAX_LENGTH = 1000


def parse(spec, name: str = "", scale: float = 1.0) -> TimeFunction:
    """A number, an expression in t, or a TimeFunction -> TimeFunction times ``scale``.

    Raises ExpressionError (a ValueError) whose message says what is wrong;
    ``name`` is stored as ``err.field`` for the caller's ``file: field:`` prefix.
    """
    try:
        if isinstance(spec, TimeFunction):
            tf = spec
        elif isinstance(spec, numbers.Real) and not isinstance(spec, bool):
            value = float(spec)
            if not math.isfinite(value):
                raise ExpressionError(f"the number {value} is not finite")
            tf = TimeFunction(_Const(value), repr(spec))
        elif isinstance(spec, str):
            text = spec.strip()
            if not text:
                raise ExpressionError("empty expression")
            if len(text) > MAX_LENGTH:
                raise ExpressionError(f"expression longer than {MAX_LENGTH} characters")
            try:
                tf = TimeFunction(_Parser(text).parse(), text)
            except RecursionError:
                raise ExpressionError(f"expression nested too deeply: {text[:40]!r}...") from None
            except ExpressionError as err:
                if err.reason.endswith(f"in {text!r}"):
                    raise
                raise ExpressionError(f"{err.reason} in {text!r}") from None
        else:
            raise ExpressionError(
                f"expected a number or an expression in t, got {type(spec).__name__}")
        return tf if scale == 1.0 else tf.scaled(scale)
    except ExpressionError as err:
        err.field = name
        raise
