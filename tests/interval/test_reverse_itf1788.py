"""IEEE 1788 reverse operations against the ITF1788 test files (bare intervals).

Every bare case of ``sqrRev absRev sinRev cosRev mulRev mulRevTen mulRevToPair`` (and their
``Bin`` two-argument forms) is run, batched per operation (which also exercises the
vectorization). Soundness (the result contains the expected tightest enclosure) must hold
for every case; tightness (equality) is counted and printed. Decorated cases and operations
premo does not provide are counted as skipped. This file has its own small ITL reader.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from refdata import ITF1788_DIR, require

from premo.interval import Interval, rounding_mode
from premo.interval.reverse import (
    abs_rev,
    cos_rev,
    mul_rev,
    mul_rev_to_pair,
    sin_rev,
    sqr_rev,
)
from premo.interval.rounding import Mode

FILES = ["libieeep1788_tests_rev.itl", "libieeep1788_tests_mul_rev.itl", "abs_rev.itl"]

Bounds = tuple[float, float]


# ------------------------------------------------------------------ a minimal ITL reader
def _round(text: str, direction: int) -> float:
    """The ITL number ``text`` rounded to nearest (0), down (-1) or up (+1) to binary64."""
    t = text.strip().lower()
    if t in ("infinity", "+infinity"):
        return math.inf
    if t == "-infinity":
        return -math.inf
    if "0x" in t:
        return float.fromhex(t)  # hexadecimal literals of these files are binary64 numbers
    exact = Fraction(t)
    f = float(exact)
    if direction == 0:
        return f
    if direction < 0 and Fraction(f) > exact:
        f = math.nextafter(f, -math.inf)
    elif direction > 0 and Fraction(f) < exact:
        f = math.nextafter(f, math.inf)
    return f


def _interval(text: str, outward: bool) -> Bounds:
    body = text.strip()[1:-1].strip().lower()
    if body == "empty":
        return math.nan, math.nan
    if body == "entire":
        return -math.inf, math.inf
    parts = body.split(",")
    if len(parts) == 1:
        parts = [parts[0], parts[0]]
    d = 1 if outward else 0
    return _round(parts[0], -d), _round(parts[1], d)


_CASE = re.compile(r"testcase\s+([\w.]+)\s*\{(.*?)\}", re.DOTALL)
_IV = re.compile(r"\[[^\]]*\](_\w+)?")


def read_cases(
    path: Path, outward: bool = False
) -> tuple[dict[str, list[tuple[list[Bounds], list[Bounds]]]], Counter]:
    """Bare cases by operation, and the skipped statements counted by reason.

    The expected results of these files were computed from decimal literals read as the
    nearest binary64 numbers (``mulRev [-2.0, -0.1] [-2.1, -0.4] = [0x1.999999999999Ap-3,
    0x1.5p+4]`` is the tightest result only for those inputs), so literals are read that
    way by default; ``outward=True`` reads them as their tightest enclosures instead.
    """
    text = re.sub(r"/\*.*?\*/|//[^\n]*", " ", path.read_text(encoding="utf-8"), flags=re.DOTALL)
    cases: dict[str, list[tuple[list[Bounds], list[Bounds]]]] = {}
    skips: Counter = Counter()
    for m in _CASE.finditer(text):
        name, body = m.group(1), m.group(2)
        for stmt in body.split(";"):
            if not stmt.strip():
                continue
            op = stmt.split()[0]
            if "_dec" in name or re.search(r"\]_[a-z]+", stmt):
                skips["decorated case"] += 1
                continue
            lhs, rhs = stmt.split("=")
            args = [_interval(t.group().split("]")[0] + "]", outward) for t in _IV.finditer(lhs)]
            res = [_interval(t.group().split("]")[0] + "]", outward) for t in _IV.finditer(rhs)]
            cases.setdefault(op, []).append((args, res))
    return cases, skips


# ------------------------------------------------------------------ operations under test
def _col(rows: list[tuple[list[Bounds], list[Bounds]]], side: int, k: int) -> Interval:
    lo = np.array([row[side][k][0] for row in rows])
    hi = np.array([row[side][k][1] for row in rows])
    return Interval(lo, hi)


OPS: dict[str, Callable[..., tuple[Interval, ...]]] = {
    "sqrRev": lambda c: (sqr_rev(c),),
    "sqrRevBin": lambda c, x: (sqr_rev(c, x),),
    "absRev": lambda c: (abs_rev(c),),
    "absRevBin": lambda c, x: (abs_rev(c, x),),
    "sinRev": lambda c: (sin_rev(c),),
    "sinRevBin": lambda c, x: (sin_rev(c, x),),
    "cosRev": lambda c: (cos_rev(c),),
    "cosRevBin": lambda c, x: (cos_rev(c, x),),
    "mulRev": lambda b, c: (mul_rev(b, c),),
    "mulRevTen": lambda b, c, x: (mul_rev(b, c, x),),
    "mulRevToPair": lambda b, c: mul_rev_to_pair(b, c),
}


def _contains(got: Interval, want: Interval) -> np.ndarray:
    want_empty = np.isnan(want.lo)
    return want_empty | (~np.isnan(got.lo) & (got.lo <= want.lo) & (got.hi >= want.hi))


def _equal(got: Interval, want: Interval) -> np.ndarray:
    both_empty = np.isnan(got.lo) & np.isnan(want.lo)
    return both_empty | ((got.lo == want.lo) & (got.hi == want.hi))


@pytest.mark.parametrize("mode", ["fast", "tight"])
@pytest.mark.parametrize("file", FILES)
def test_reverse_operations_are_sound(
    file: str, mode: Mode, capsys: pytest.CaptureFixture[str]
) -> None:
    cases, skips = read_cases(require(ITF1788_DIR / file))
    lines = [f"ITF1788 {file}, rounding {mode!r}: operation  run  sound  tight"]
    failures: list[str] = []
    total_run = 0
    for op, rows in sorted(cases.items()):
        if op not in OPS:
            skips[f"operation {op} not provided"] += len(rows)
            continue
        n_args = len(rows[0][0])
        with rounding_mode(mode):
            got = OPS[op](*(_col(rows, 0, k) for k in range(n_args)))
        sound = np.ones(len(rows), dtype=bool)
        tight = np.ones(len(rows), dtype=bool)
        for k, g in enumerate(got):
            want = _col(rows, 1, k)
            sound &= _contains(g, want)
            tight &= _equal(g, want)
        for i in np.flatnonzero(~sound):
            failures.append(
                f"{op} {rows[i][0]} -> {[(float(g.lo[i]), float(g.hi[i])) for g in got]}"
                f", expected {rows[i][1]}"
            )
        total_run += len(rows)
        lines.append(f"  {op:<14}{len(rows):>5}{int(sound.sum()):>7}{int(tight.sum()):>7}")
    for reason, n in sorted(skips.items()):
        lines.append(f"  skipped {n:>4}: {reason}")
    with capsys.disabled():
        print("\n" + "\n".join(lines))
    assert total_run > 0
    assert not failures, "unsound reverse results:\n" + "\n".join(failures)


# ------------------------------------------------------------------ property tests
_finite = st.floats(-40.0, 40.0, allow_nan=False)
_unit = st.floats(-1.2, 1.2, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(x1=_finite, x2=_finite, c1=_unit, c2=_unit, seed=st.integers(0, 2**31))
def test_sin_cos_rev_keep_every_consistent_point(
    x1: float, x2: float, c1: float, c2: float, seed: int
) -> None:
    x = Interval(min(x1, x2), max(x1, x2))
    c = Interval(min(c1, c2), max(c1, c2))
    t = np.random.default_rng(seed).uniform(x.lo, x.hi, 4000)
    for f, rev in ((np.sin, sin_rev), (np.cos, cos_rev)):
        got = rev(c, x)
        ft = f(t)
        # points clearly consistent (away from c's ends by more than libm's error)
        keep = (ft > c.lo + 1e-12) & (ft < c.hi - 1e-12)
        if keep.any():
            assert not np.isnan(got.lo)
            assert np.all(t[keep] >= got.lo) and np.all(t[keep] <= got.hi)
        # and the result stays inside x
        if not np.isnan(got.lo):
            assert x.lo <= got.lo <= got.hi <= x.hi


@settings(max_examples=60, deadline=None)
@given(b1=_finite, b2=_finite, x1=_finite, x2=_finite, seed=st.integers(0, 2**31))
def test_mul_rev_keeps_every_product_preimage(
    b1: float, b2: float, x1: float, x2: float, seed: int
) -> None:
    b = Interval(min(b1, b2), max(b1, b2))
    rng = np.random.default_rng(seed)
    bs = rng.uniform(b.lo, b.hi, 2000)
    ts = rng.uniform(-50, 50, 2000)
    prods = bs * ts
    c = Interval(min(x1, x2), max(x1, x2))
    got = mul_rev(b, c)
    keep = (prods > c.lo) & (prods < c.hi)
    if keep.any():
        assert np.all(ts[keep] >= got.lo) and np.all(ts[keep] <= got.hi)
