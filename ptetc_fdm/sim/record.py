"""Logs: preallocated arrays filled during a run, written as CSV.

A run's logs are written whatever happens: the caller writes what was
recorded up to the failure (``rows_used`` marks the end).

CSV writing. :func:`write_table_csv` writes the same bytes as
``np.savetxt(path, table, fmt=[...'%d' or '%.10g'...], delimiter=",",
header=..., comments="")`` did, about 40 times faster: a compiled formatter
(:func:`format_g10`) produces ``'%.10g' % x`` digit for digit. It rounds the
exact binary value to 10 significant digits with a double-double product by
10^k (error < 1e-20 of the scaled value); the few values it cannot decide that
way (within 1e-9 of a rounding tie, or beyond 1e+-280) are formatted by Python
itself, so every byte is Python's.
"""

from __future__ import annotations

import math
import os
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from fractions import Fraction
from pathlib import Path

import numba
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.core.extending import intrinsic

from ptetc_fdm.jit import kernel

FLOAT_FORMAT = "%.10g"


class TimeSeriesLog:
    """Rows of (time, UAV, values...) for N UAVs, every ``every``-th step."""

    def __init__(self, columns: tuple[str, ...], n_uav: int, n_steps: int, every: int = 1):
        self.columns = tuple(columns)
        self.n_uav = n_uav
        self.every = every
        self.n_samples = n_steps // every + 1
        self.t = np.empty(self.n_samples)
        self.data = np.empty((self.n_samples, n_uav, len(self.columns)))
        self.rows_used = 0

    def wants(self, k: int) -> bool:
        """Whether step k is logged."""
        return k % self.every == 0

    def record(self, t: float, values: np.ndarray) -> None:
        """Store the (N, ncol) values at time t."""
        i = self.rows_used
        self.t[i] = t
        self.data[i] = values
        self.rows_used = i + 1

    def table(self) -> tuple[tuple[str, ...], np.ndarray]:
        """Header and the 2-D table (long format: one row per time and UAV)."""
        m, n = self.rows_used, self.n_uav
        out = np.empty((m * n, 2 + len(self.columns)))
        out[:, 0] = np.repeat(self.t[:m], n)
        out[:, 1] = np.tile(np.arange(1, n + 1), m)
        out[:, 2:] = self.data[:m].reshape(m * n, -1)
        return ("t_s", "uav") + self.columns, out

    def write_csv(self, path: Path) -> None:
        header, table = self.table()
        write_table_csv(path, header, table, int_columns=(1,))


# ---------------------------------------------------------------- '%.10g' compiled
_P10_MIN, _P10_MAX = -300, 300
_E2_MIN, _E2_MAX = -1100, 1100


def _tables():
    """10^k as double-double (hi + lo, |lo| <= ulp(hi)/2) for k = -300..300; per binary
    exponent e (2^e <= a < 2^(e+1)) the decimal exponent floor(log10 2^e) and the power
    of ten above it (a >= it: one more); the digit pairs '00'..'99'."""
    hi = np.empty(_P10_MAX - _P10_MIN + 1)
    lo = np.empty_like(hi)
    for i, k in enumerate(range(_P10_MIN, _P10_MAX + 1)):
        exact = Fraction(10) ** k
        h = float(exact)
        hi[i], lo[i] = h, float(exact - Fraction(h))
    x_tab = np.empty(_E2_MAX - _E2_MIN, dtype=np.int64)
    t_tab = np.empty(_E2_MAX - _E2_MIN)
    for i, e in enumerate(range(_E2_MIN, _E2_MAX)):
        x = math.floor(e * math.log10(2.0))
        if Fraction(10) ** x > Fraction(2) ** e:          # float log10 is not exact
            x -= 1
        x_tab[i] = x
        t_tab[i] = float(Fraction(10) ** (x + 1)) if -320 < x < 307 else math.inf
    pairs = np.frombuffer("".join(f"{i:02d}" for i in range(100)).encode(), dtype=np.uint8).copy()
    return hi, lo, x_tab, t_tab, pairs


_P10_HI, _P10_LO, _X_TAB, _T_TAB, _PAIRS = _tables()
_SPLIT = 134217729.0                  # 2^27 + 1 (Veltkamp)
_ZERO, _DOT, _MINUS, _PLUS, _E = ord("0"), ord("."), ord("-"), ord("+"), ord("e")
_COMMA, _NEWLINE = ord(","), ord("\n")
_M32 = 0xFFFFFFFF
#: Most bytes one value takes ('-1.234567891e-100'), separator excluded.
MAX_VALUE_BYTES = 17


def _product_error_dekker(a, b, p):
    """a * b - p exactly, for p = fl(a * b) (Dekker's product; no FMA)."""
    c = _SPLIT * a
    ah = c - (c - a)
    al = a - ah
    c = _SPLIT * b
    bh = c - (c - b)
    bl = b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


if numba.config.DISABLE_JIT:
    _product_error = _product_error_dekker
else:
    @intrinsic
    def _fma(typingctx, a, b, c):
        """llvm.fma: a * b + c with one rounding (a libm call where the CPU has no FMA)."""
        sig = types.float64(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            d = ir.DoubleType()
            fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
            return builder.call(fn, args)
        return sig, codegen

    @kernel
    def _product_error(a, b, p):
        """a * b - p exactly, for p = fl(a * b) (one fused multiply-add)."""
        return _fma(a, b, -p)


@kernel(inline=True)
def _ten_digits(a, bits):
    """a > 0 (``bits`` its IEEE bits) rounded to 10 significant digits: (D, X, ok) with
    a ~ D 10^(X - 9), 10^9 <= D < 10^10, half to even on the exact binary value. ok is
    False when the double-double product cannot decide (within 1e-9 of a tie), a is
    within an ulp of a power of ten, or out of range: Python formats those."""
    if not (1e-280 < a < 1e300):
        return np.int64(0), 0, False
    j = ((bits >> 52) & 0x7FF) - 1023 - _E2_MIN
    x = _X_TAB[j] + np.int64(a >= _T_TAB[j])
    k = 9 - x - _P10_MIN
    h = _P10_HI[k]
    p = a * h                              # a 10^(9 - x) = p + lo, |error| < 1e-20 p
    lo = _product_error(a, h, p) + a * _P10_LO[k]
    d = np.int64(p)                        # floor: 1e9 <= p < 1e10
    frac = (p - d) + lo
    ok = (abs(frac - 0.5) > 1e-9) & (p < 1e10) & (p + lo >= 1e9)
    d += np.int64(frac > 0.5) - np.int64(frac < -0.5)      # (branch-free)
    if d >= 10000000000:
        d = np.int64(1000000000)
        x += 1
    return d, x, ok


@kernel(inline=True)
def _put5(buf, pos, n):
    """n < 100000 as five digits (multiplications only: n 2^32 / 10^4, then pairs)."""
    t = n * 429497
    buf[pos] = _ZERO + (t >> 32)
    t = (t & _M32) * 100
    h = 2 * (t >> 32)
    buf[pos + 1] = _PAIRS[h]
    buf[pos + 2] = _PAIRS[h + 1]
    t = (t & _M32) * 100
    h = 2 * (t >> 32)
    buf[pos + 3] = _PAIRS[h]
    buf[pos + 4] = _PAIRS[h + 1]


@kernel(inline=True)
def format_g10(x, bits, buf, pos):
    """Write '%.10g' % x at buf[pos:] (``bits``: x's IEEE bits as int64); returns the new
    position, or -1 where Python must format x (see the module docstring)."""
    return _format_g10(x, bits, buf, pos)[0]


@kernel(inline=True)
def _format_g10(x, bits, buf, pos):
    """format_g10, also returning the ten digits D and the exponent X it wrote
    (D = 0 for nan, 0 and inf, which read back as themselves)."""
    if x != x:
        buf[pos] = ord("n")
        buf[pos + 1] = ord("a")
        buf[pos + 2] = ord("n")
        return pos + 3, np.int64(0), 0
    if x == 0.0:
        if bits < 0:
            buf[pos] = _MINUS
            pos += 1
        buf[pos] = _ZERO
        return pos + 1, np.int64(0), 0
    if x < 0.0:
        buf[pos] = _MINUS
        pos += 1
        x = -x
    if x == math.inf:
        buf[pos] = ord("i")
        buf[pos + 1] = ord("n")
        buf[pos + 2] = ord("f")
        return pos + 3, np.int64(0), 0
    d, e, ok = _ten_digits(x, bits)
    if not ok:
        return -1, d, e
    return _put_digits(d, e, buf, pos), d, e


@kernel(inline=True)
def _put_digits(d, e, buf, pos):
    """Write D 10^(X - 9) (10^9 <= D < 10^10) as '%.10g' writes it at buf[pos:]; the new position."""
    hi = d // 100000
    lo = d - 100000 * hi
    if -4 <= e < 0:                              # 0.000ddd
        buf[pos] = _ZERO
        buf[pos + 1] = _DOT
        for i in range(-e - 1):
            buf[pos + 2 + i] = _ZERO
        q = pos + 1 - e
        _put5(buf, q, hi)
        _put5(buf, q + 5, lo)
        q += 10
        while buf[q - 1] == _ZERO:               # trailing zeros (never all ten)
            q -= 1
        return q
    _put5(buf, pos + 1, hi)                      # the ten digits one byte to the right
    _put5(buf, pos + 6, lo)
    q = pos + 11
    while buf[q - 1] == _ZERO:
        q -= 1
    if 0 <= e < 10:                              # ddd[.ddd]: move the integer part left
        for i in range(e + 1):
            buf[pos + i] = buf[pos + 1 + i]
        if q <= pos + e + 2:                     # nothing after the point
            return pos + e + 1
        buf[pos + e + 1] = _DOT
        return q
    buf[pos] = buf[pos + 1]                      # d[.ddd]e+XX
    buf[pos + 1] = _DOT
    if q <= pos + 2:
        q = pos + 1
    buf[q] = _E
    buf[q + 1] = _MINUS if e < 0 else _PLUS
    q += 2
    if e < 0:
        e = -e
    if e >= 100:
        buf[q] = _ZERO + e // 100
        q += 1
        e %= 100
    buf[q] = _PAIRS[2 * e]
    buf[q + 1] = _PAIRS[2 * e + 1]
    return q + 2


@kernel(inline=True)
def format_int(x, buf, pos):
    """Write '%d' % x (x a float: truncated toward zero, as Python's int()); -1 for
    nan, inf or |x| >= 4.6e18, which Python must format (or refuse)."""
    if not abs(x) < 4.6e18:
        return -1
    v = np.int64(x)
    if v < 0:
        buf[pos] = _MINUS
        pos += 1
        v = -v
    n = 1
    t = v
    while t >= 10:
        t //= 10
        n += 1
    for i in range(n - 1, -1, -1):
        buf[pos + i] = _ZERO + v % 10
        v //= 10
    return pos + n


@kernel
def format_rows(table, bits, is_int, r0, r1, buf, ov_index, ov_start, ov_blob, keep, kept, todo):
    """Rows r0..r1-1 of table (``bits`` = table.view(int64)) as CSV lines into buf;
    returns (bytes written, -1) or, at the first value Python must format, (0, its flat
    index). Values whose flat index is in ov_index (sorted) are copied from
    ov_blob[ov_start[m]:ov_start[m + 1]] instead. Column c with keep[c] = j >= 0 is also
    read back as the CSV gives it (float('%.10g' % x)) into kept[r, j], from the digits
    just written; todo[r, j] marks the values left to Python."""
    ncol = table.shape[1]
    pos = 0
    o = np.searchsorted(ov_index, r0 * ncol)
    n_ov = ov_index.shape[0]
    for r in range(r0, r1):
        for c in range(ncol):
            j = keep[c]
            if o < n_ov and ov_index[o] == r * ncol + c:
                for b in range(ov_start[o], ov_start[o + 1]):
                    buf[pos] = ov_blob[b]
                    pos += 1
                o += 1
                if j >= 0:
                    todo[r, j] = True
            else:
                x = table[r, c]
                if is_int[c]:
                    p = format_int(x, buf, pos)
                    if j >= 0:
                        kept[r, j], ok = _read_back_1(x, bits[r, c])
                        todo[r, j] = not ok
                else:
                    p, d, e = _format_g10(x, bits[r, c], buf, pos)
                    if j >= 0:
                        kept[r, j], ok = (x, True) if d == 0 else _digits_value(d, e, x < 0.0)
                        todo[r, j] = not ok
                if p < 0:
                    return 0, r * ncol + c
                pos = p
            buf[pos] = _COMMA if c + 1 < ncol else _NEWLINE
            pos += 1
    return pos, -1


@kernel(inline=True)
def _put_text(buf, pos, text):
    for i in range(text.shape[0]):
        buf[pos + i] = text[i]
    return pos + text.shape[0]


_THRUST_TXT = np.frombuffer(b",thrust,", dtype=np.uint8).copy()
_SURF_TXT = np.frombuffer(b",surfaces,,", dtype=np.uint8).copy()
_THRUST_END = np.frombuffer(b",,,\n", dtype=np.uint8).copy()


@kernel
def format_events(t, fired_thrust, fired_surf, thrust, surf, n_rows, buf):
    """The lines of events.csv (no header) for rows k < n_rows: per step, per UAV, its
    thrust event 't,uav,thrust,Tx,,,' then its surface event 't,uav,surfaces,,da,de,dr'
    (the order of ptetc_fdm.sim.runner.write_events). Returns bytes written, or -1 when a
    value needs Python."""
    tb = t.view(np.int64)
    hb = thrust.view(np.int64)
    sb = surf.view(np.int64)
    pos = 0
    for k in range(n_rows):
        for i in range(fired_thrust.shape[1]):
            for ch in range(2):
                if (fired_thrust[k, i] if ch == 0 else fired_surf[k, i]) == 0:
                    continue
                # the time, then the value(s) sent: one call of the (inlined) formatter,
                # which is most of what compiling this kernel costs
                for m in range(2 if ch == 0 else 4):
                    if m == 0:
                        x, bits = t[k], tb[k]
                    elif ch == 0:
                        x, bits = thrust[k, i], hb[k, i]
                    else:
                        x, bits = surf[k, i, m - 1], sb[k, i, m - 1]
                    pos = format_g10(x, bits, buf, pos)
                    if pos < 0:
                        return -1
                    if m == 0:
                        buf[pos] = _COMMA
                        pos = format_int(float(i + 1), buf, pos + 1)
                        pos = _put_text(buf, pos, _THRUST_TXT if ch == 0 else _SURF_TXT)
                    elif ch == 0:
                        pos = _put_text(buf, pos, _THRUST_END)
                    else:
                        buf[pos] = _COMMA if m < 3 else _NEWLINE
                        pos += 1
    return pos


def _python_format(value: float, integer: bool) -> bytes:
    return (("%d" if integer else FLOAT_FORMAT) % value).encode("latin1")


class _Overrides:
    """Values formatted by Python, by flat index, as the arrays format_rows takes."""

    def __init__(self):
        self.items: dict[int, bytes] = {}
        self.arrays = self._pack()

    def add(self, flat: int, text: bytes):
        self.items[flat] = text
        self.arrays = self._pack()

    def _pack(self):
        keys = sorted(self.items)
        blobs = [self.items[k] for k in keys]
        start = np.zeros(len(keys) + 1, dtype=np.int64)
        start[1:] = np.cumsum([len(b) for b in blobs]) if blobs else []
        blob = np.frombuffer(b"".join(blobs), dtype=np.uint8) if blobs else np.zeros(0, np.uint8)
        return np.array(keys, dtype=np.int64), start, blob


def _format_chunk(table, bits, is_int, r0, r1, keep, kept, todo) -> memoryview:
    """Rows r0..r1-1 as CSV bytes (the compiled formatter; Python for the values it
    leaves), the kept columns read back into kept[r0:r1] (format_rows)."""
    ncol = table.shape[1]
    buf = np.empty((r1 - r0) * ncol * (MAX_VALUE_BYTES + 1) + 32, dtype=np.uint8)
    over = _Overrides()
    while True:
        n, bad = format_rows(table, bits, is_int, r0, r1, buf, *over.arrays, keep, kept, todo)
        if bad < 0:
            break
        r, c = divmod(int(bad), ncol)
        over.add(int(bad), _python_format(table[r, c], bool(is_int[c])))
    for r, j in np.argwhere(todo[r0:r1]):          # (rare: what the kernel leaves to Python)
        c = np.flatnonzero(keep == j)[0]
        kept[r0 + r, j] = float(FLOAT_FORMAT % table[r0 + r, c])
    return memoryview(buf)[:n]


def format_table(table: np.ndarray, int_columns=(), chunk_values: int = 1 << 20,
                 threads: int | None = None, keep=(), kept: np.ndarray | None = None):
    """The CSV lines of a float table (no header), as a sequence of bytes chunks in order.

    Chunks of about ``chunk_values`` values are formatted on up to ``threads`` threads
    (default: the machine's cores, at most 4; the compiled formatter releases the GIL).
    With ``keep`` (column indices), ``kept`` (rows, len(keep)) receives those
    columns as the CSV gives them back (:func:`read_back`, from the digits written)."""
    table = np.asarray(table, dtype=np.float64)
    if table.ndim == 1:
        table = table.reshape(-1, 1)
    table = np.ascontiguousarray(table)
    nrow, ncol = table.shape
    is_int = np.zeros(ncol, dtype=np.bool_)
    for j in int_columns:
        is_int[j] = True
    keep_at = np.full(ncol, -1, dtype=np.int64)
    keep_at[list(keep)] = np.arange(len(keep))
    if kept is None:
        kept = np.empty((0, 0))
    todo = np.zeros(kept.shape, dtype=np.bool_)
    bits = table.view(np.int64)
    rows = max(1, chunk_values // max(ncol, 1))
    starts = range(0, nrow, rows)
    threads = min(4, os.cpu_count() or 1) if threads is None else max(1, threads)
    args = (table, bits, is_int)
    more = (keep_at, kept, todo)
    if threads == 1 or len(starts) < 2:
        for r0 in starts:
            yield _format_chunk(*args, r0, min(nrow, r0 + rows), *more)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        pending = deque()
        for r0 in starts:
            pending.append(pool.submit(_format_chunk, *args, r0, min(nrow, r0 + rows), *more))
            if len(pending) > threads:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()


def write_table_csv(path: Path, header, table: np.ndarray, int_columns=()) -> None:
    """Write a float table with a header; integer columns written as integers ('%d'),
    the others as '%.10g'. The bytes are those of np.savetxt with these formats."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        f.write((",".join(header) + "\n").encode("latin1"))
        for chunk in format_table(table, int_columns):
            f.write(chunk)


def open_for_writing(path: Path, mode: str = "wb"):
    """open(path, mode) for writing ('wb' or 'w'), never through a symlink (O_NOFOLLOW:
    a symlink at ``path`` raises OSError ELOOP)."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    return os.fdopen(fd, mode)


def savetxt_reference(path: Path, header, table: np.ndarray, int_columns=()) -> None:
    """What write_table_csv writes, by np.savetxt (slow; for the tests)."""
    fmt = ["%d" if j in int_columns else FLOAT_FORMAT for j in range(len(header))]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, table, fmt=fmt, delimiter=",", header=",".join(header), comments="")


# ---------------------------------------------------------------- the values a CSV holds
#: 10^k as the nearest double, k = 0..22 (each exact).
_EXACT_P10 = np.array([10.0 ** k for k in range(23)])


@kernel(inline=True)
def _digits_value(d, e, negative):
    """(float('%.10g' % x), ok) of the ten digits D and exponent X of x (_ten_digits):
    the digit string M times 10^E, correctly rounded. With |E| <= 22 that is one exact
    operation; else M (10^E as double-double), whose rounding is decided unless the
    value lies within 2^-90 of the midpoint of two doubles: ok False then (left to
    Python; tiny values such as 2e-18 would otherwise all be)."""
    z = 0                                  # the trailing zeros '%g' drops
    keep = 9 - e if 0 <= e < 10 else 9     # (never digits before the point)
    while z < keep and d % 10 == 0:
        d //= 10
        z += 1
    p = e - 9 + z
    m = float(d)                           # (exact: d < 10^10)
    if -22 <= p <= 22:
        m = m * _EXACT_P10[p] if p >= 0 else m / _EXACT_P10[-p]
        return (-m if negative else m), True
    if not _P10_MIN <= p <= _P10_MAX:
        return 0.0, False
    h = _P10_HI[p - _P10_MIN]
    a = m * h
    err = _product_error(m, h, a) + m * _P10_LO[p - _P10_MIN]     # M 10^E = a + err (+ < 2^-100)
    r = a + err
    res = (a - r) + err                    # M 10^E - r (Fast2Sum: |a| >= |err|)
    gap = np.nextafter(r, math.inf) - r if res > 0.0 else r - np.nextafter(r, 0.0)
    if abs(abs(res) - 0.5 * gap) <= r * 8.077935669463161e-28:      # 2^-90: near a tie
        return 0.0, False
    return (-r if negative else r), True


@kernel(inline=True)
def _read_back_1(v, bits):
    """(float('%.10g' % v), ok) of one value (``bits`` its IEEE bits); ok False where
    Python must do it."""
    if v != v or v == 0.0 or abs(v) == math.inf:
        return v, True
    d, e, ok = _ten_digits(abs(v), bits)
    if not ok:
        return 0.0, False
    return _digits_value(d, e, v < 0.0)


@kernel
def _read_back_g10(x, out, todo):
    """out = each value of x as '%.10g' and read back (:func:`_read_back_1`); todo marks
    the values left to Python."""
    bits = x.view(np.int64)
    for i in range(x.shape[0]):
        out[i], ok = _read_back_1(x[i], bits[i])
        todo[i] = not ok


def read_back(values: np.ndarray, chunk_values: int = 1 << 20) -> np.ndarray:
    """The values a CSV of this module holds: each float as ``float('%.10g' % x)``, what
    pandas reads back from the file (a new float64 array of the same shape). Chunks of
    ``chunk_values`` on up to 4 threads (the kernel releases the GIL)."""
    x = np.ascontiguousarray(values, dtype=np.float64)
    flat = x.reshape(-1)
    out = np.empty_like(flat)
    todo = np.zeros(flat.shape[0], dtype=np.bool_)
    parts = [slice(i, i + chunk_values) for i in range(0, flat.shape[0], chunk_values)]
    if len(parts) == 1:                  # (a run's block of event times: no threads to start)
        _read_back_g10(flat, out, todo)
    else:
        with ThreadPoolExecutor(max_workers=min(4, os.cpu_count() or 1)) as pool:
            for done in [pool.submit(_read_back_g10, flat[p], out[p], todo[p]) for p in parts]:
                done.result()
    for i in np.flatnonzero(todo):
        out[i] = float(FLOAT_FORMAT % flat[i])
    return out.reshape(x.shape)
