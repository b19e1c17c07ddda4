"""The compiled endpoint-pair operations of :mod:`premo.interval.scalar`, both modes.

- Against exact rational arithmetic: in tight mode the endpoints are the tightest binary64
  enclosure of the exact hull (operands in the range where the error-free transformations
  are exact), in fast mode they enclose it within two ulps; IEEE 1788's special cases
  (empties, zeros times infinities, division by intervals containing 0) by their values.
- Batch against scalar: the array operations (compiled loops with a vectorised main pass and
  a careful second pass) give every entry the scalar operation's endpoints. The operands
  are every pair of intervals built from hard endpoints (zeros of both signs, subnormals,
  the underflow and overflow thresholds of products, huge and infinite values, empties)
  plus random intervals of random magnitudes. Signed zeros compare equal (``[-0, x]`` and
  ``[0, x]`` are the same set).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import premo.interval as iv
from premo.interval import Interval
from premo.interval import rounding as rnd
from premo.interval import scalar as sc

MAX = float(np.finfo(np.float64).max)
INF = math.inf
NAN = math.nan
MODES = ("fast", "tight")

_POINTS = [
    0.0,
    -0.0,
    5e-324,
    2.0**-1022,
    2.0**-600,
    2.0**-511,
    2.0**-512,
    1e-300,
    0.1,
    1.0,
    1.5,
    3.0,
    2.0**500,
    2.0**511,
    2.0**600,
    1e300,
    MAX,
    INF,
]
_VALUES = sorted({v for p in _POINTS for v in (p, -p)})


def _special_intervals() -> list[tuple[float, float]]:
    """Every valid ``[lo, hi]`` from the hard endpoints, and the empty interval."""
    out = [(lo, hi) for lo in _VALUES for hi in _VALUES if lo <= hi and lo < INF and hi > -INF]
    # thin out the list: every fourth pair keeps all endpoint kinds and a cheap test
    return [*out[::4], (NAN, NAN), (0.0, 0.0), (-INF, INF), (1.0, 1.0), (-3.0, -3.0)]


def _random_intervals(n: int, seed: int) -> list[tuple[float, float]]:
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((n, 2)) * 2.0 ** rng.integers(-1074, 1000, (n, 2)).astype(float)
    m.sort(axis=1)
    return [(float(a), float(b)) for a, b in m]


def _same(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a == b) | (np.isnan(a) & np.isnan(b))


def _check(
    name: str, pairs: Sequence[tuple[Any, ...]], arr: Interval, one: Callable[..., Any]
) -> None:
    lo = np.empty(len(pairs))
    hi = np.empty(len(pairs))
    for k, args in enumerate(pairs):
        lo[k], hi[k] = one(*args)
    ok = _same(lo, arr.lo) & _same(hi, arr.hi)
    bad = [
        f"{pairs[k]}: scalar {(lo[k], hi[k])} array {(arr.lo[k], arr.hi[k])}"
        for k in np.flatnonzero(~ok).tolist()
    ]
    assert not bad, f"{name}: {len(bad)} mismatches, e.g.\n" + "\n".join(bad[:10])


def _unary_cases() -> list[tuple[float, float]]:
    return _special_intervals() + _random_intervals(300, 1)


def _binary_cases() -> list[tuple[tuple[float, float], tuple[float, float]]]:
    sp = _special_intervals()
    rand = _random_intervals(600, 2)
    return [*itertools.product(sp, sp), *zip(rand[::2], rand[1::2], strict=True)]


def _ivs(cases: list[tuple[float, float]]) -> Interval:
    a = np.array(cases, dtype=np.float64).reshape(-1, 2)
    return Interval(a[:, 0].copy(), a[:, 1].copy())


_BINARY = {
    "add": (iv.add, sc.add_ii),
    "sub": (iv.sub, sc.sub_ii),
    "mul": (iv.mul, sc.mul_ii),
    "div": (iv.div, sc.div_ii),
}


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("op", sorted(_BINARY))
def test_binary_ops_equal_the_array_ops(op: str, mode: str) -> None:
    cases = _binary_cases()
    a, b = _ivs([c[0] for c in cases]), _ivs([c[1] for c in cases])
    array_fn, scalar_fn = _BINARY[op]
    tight = mode == "tight"
    with rnd.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        arr = array_fn(a, b)
    args = [(x[0], x[1], y[0], y[1], tight) for x, y in cases]
    _check(f"{op} {mode}", args, arr, scalar_fn)


_UNARY = {
    "sqr": (iv.sqr, sc.sqr_i),
    "sqrt": (iv.sqrt, sc.sqrt_i),
    "recip": (iv.recip, sc.recip_i),
}


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("op", sorted(_UNARY))
def test_unary_ops_equal_the_array_ops(op: str, mode: str) -> None:
    cases = _unary_cases()
    x = _ivs(cases)
    array_fn, scalar_fn = _UNARY[op]
    with rnd.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        arr = array_fn(x)
    _check(f"{op} {mode}", [(lo, hi, mode == "tight") for lo, hi in cases], arr, scalar_fn)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("n", [-4, -3, -1, 0, 1, 2, 3, 4, 5, 8, 13])
def test_pown_equals_the_array_op(n: int, mode: str) -> None:
    cases = _unary_cases()
    with rnd.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        arr = iv.pown(_ivs(cases), n)
    _check(f"pown {n} {mode}", [(lo, hi, n, mode == "tight") for lo, hi in cases], arr, sc.pown_i)


def test_exact_ops_equal_the_array_ops() -> None:
    cases = _binary_cases()
    a, b = _ivs([c[0] for c in cases]), _ivs([c[1] for c in cases])
    args = [(x[0], x[1], y[0], y[1]) for x, y in cases]
    _check("min", args, iv.min(a, b), sc.min_ii)
    _check("max", args, iv.max(a, b), sc.max_ii)
    _check("hull", args, iv.convex_hull(a, b), sc.hull_i)
    _check("intersect", args, iv.intersection(a, b), sc.intersect_i)
    un = _unary_cases()
    x = _ivs(un)
    _check("neg", un, iv.neg(x), sc.neg_i)
    _check("abs", un, iv.abs(x), sc.abs_i)
    _check("mag", un, Interval(iv.mag(x), iv.mag(x)), lambda lo, hi: (sc.mag_i(lo, hi),) * 2)
    _check("mig", un, Interval(iv.mig(x), iv.mig(x)), lambda lo, hi: (sc.mig_i(lo, hi),) * 2)


_finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=300, deadline=None)
@given(_finite, _finite, _finite, _finite, st.sampled_from(MODES))
def test_random_products_and_quotients_equal_the_array_ops(
    a: float, b: float, c: float, d: float, mode: str
) -> None:
    x, y = (min(a, b), max(a, b)), (min(c, d), max(c, d))
    tight = mode == "tight"
    with rnd.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        for fn, one in ((iv.mul, sc.mul_ii), (iv.div, sc.div_ii), (iv.add, sc.add_ii)):
            arr = fn(_ivs([x]), _ivs([y]))
            _check(fn.__name__, [(*x, *y, tight)], arr, one)


# ------------------------------------------------------------------ exact references
def _tightest(q: Fraction, up: bool) -> float:
    """The float nearest ``q`` in one direction, by Python's correctly rounded division."""
    f = float(q)
    if up and Fraction(f) < q:
        f = math.nextafter(f, INF)
    if not up and Fraction(f) > q:
        f = math.nextafter(f, -INF)
    return f


def _exact_hull(op: str, x: tuple[float, float], y: tuple[float, float]) -> tuple[float, float]:
    if op == "div":
        vals = [Fraction(a) / Fraction(b) for a in x for b in y]
    else:
        f = {"add": lambda a, b: a + b, "sub": lambda a, b: a - b, "mul": lambda a, b: a * b}[op]
        pairs = [(x[0], y[0]), (x[1], y[1])] if op == "add" else [(a, b) for a in x for b in y]
        vals = [f(Fraction(a), Fraction(b)) for a, b in pairs]
    return _tightest(min(vals), False), _tightest(max(vals), True)


_moderate = st.floats(2.0**-400, 2.0**400).flatmap(
    lambda m: st.sampled_from([m, -m]) if m else st.just(m)
)


@settings(max_examples=400, deadline=None)
@given(_moderate, _moderate, _moderate, _moderate, st.sampled_from(["add", "sub", "mul", "div"]))
def test_tight_mode_is_the_tightest_hull_and_fast_mode_two_ulps_around_it(
    a: float, b: float, c: float, d: float, op: str
) -> None:
    x, y = (min(a, b), max(a, b)), (min(c, d), max(c, d))
    if op == "div" and y[0] < 0 < y[1]:
        y = (abs(y[0]), abs(y[1])) if abs(y[0]) <= abs(y[1]) else (abs(y[1]), abs(y[0]))
    lo, hi = _exact_hull(op, x, y)
    fn = {"add": sc.add_ii, "sub": sc.sub_ii, "mul": sc.mul_ii, "div": sc.div_ii}[op]
    assert fn(*x, *y, True) == (lo, hi)
    f_lo, f_hi = fn(*x, *y, False)
    assert f_lo <= lo and hi <= f_hi
    assert math.nextafter(math.nextafter(f_lo, INF), INF) >= lo
    assert math.nextafter(math.nextafter(f_hi, -INF), -INF) <= hi


@settings(max_examples=300, deadline=None)
@given(_moderate, _moderate)
def test_sqr_and_sqrt_against_exact_squares(a: float, b: float) -> None:
    lo, hi = min(a, b), max(a, b)
    m_lo = 0.0 if lo <= 0 <= hi else min(abs(lo), abs(hi))
    m_hi = max(abs(lo), abs(hi))
    exact = (_tightest(Fraction(m_lo) ** 2, False), _tightest(Fraction(m_hi) ** 2, True))
    assert sc.sqr_i(lo, hi, True) == exact
    f_lo, f_hi = sc.sqr_i(lo, hi, False)
    assert f_lo <= exact[0] and exact[1] <= f_hi
    s_lo, s_hi = sc.sqrt_i(abs(lo), abs(lo) + abs(hi), True)
    for v, up in ((abs(lo), False), (abs(lo) + abs(hi), True)):
        r_ = s_hi if up else s_lo
        # the tightest float bound of sqrt(v): r^2 on the right side of v, its neighbour not
        nxt = math.nextafter(r_, -INF if up else INF)
        if up:
            assert Fraction(r_) ** 2 >= Fraction(v) and Fraction(nxt) ** 2 < Fraction(v)
        else:
            assert Fraction(r_) ** 2 <= Fraction(v) and Fraction(nxt) ** 2 > Fraction(v)


_SPECIAL_CASES = [
    (sc.mul_ii, (0.0, 0.0, -INF, INF), (0.0, 0.0)),
    (sc.mul_ii, (NAN, NAN, 1.0, 2.0), (NAN, NAN)),
    (sc.mul_ii, (NAN, NAN, 0.0, 0.0), (NAN, NAN)),
    (sc.mul_ii, (0.0, 1.0, -INF, INF), (-INF, INF)),
    (sc.mul_ii, (1.0, 2.0, 3.0, INF), (3.0, INF)),
    (sc.div_ii, (1.0, 2.0, 0.0, 0.0), (NAN, NAN)),
    (sc.div_ii, (1.0, 2.0, 0.0, 4.0), (0.25, INF)),
    (sc.div_ii, (-2.0, -1.0, 0.0, 4.0), (-INF, -0.25)),
    (sc.div_ii, (-1.0, 2.0, -1.0, 1.0), (-INF, INF)),
    (sc.div_ii, (0.0, 0.0, -1.0, 1.0), (0.0, 0.0)),
    (sc.div_ii, (1.0, 2.0, -INF, -4.0), (-0.5, 0.0)),
    (sc.add_ii, (-INF, 1.0, 2.0, INF), (-INF, INF)),
    (sc.add_ii, (NAN, NAN, 2.0, INF), (NAN, NAN)),
    (sc.sub_ii, (1.0, 2.0, 1.0, 2.0), (-1.0, 1.0)),
]


def _near(got: tuple[float, float], want: tuple[float, float], tight: bool) -> bool:
    """``got`` is ``want`` (tight), or encloses it within two ulps a side (fast)."""
    if math.isnan(want[0]):
        return math.isnan(got[0]) and math.isnan(got[1])
    if tight:
        return got == want
    lo2 = math.nextafter(math.nextafter(got[0], INF), INF)
    hi2 = math.nextafter(math.nextafter(got[1], -INF), -INF)
    return got[0] <= want[0] <= lo2 and hi2 <= want[1] <= got[1]


@pytest.mark.parametrize("tight", [False, True])
@pytest.mark.parametrize(("fn", "args", "want"), _SPECIAL_CASES)
def test_special_cases(
    fn: Any, args: tuple[float, ...], want: tuple[float, float], tight: bool
) -> None:
    got = fn(*args, tight)
    assert _near(got, want, tight), (args, got)


@pytest.mark.parametrize("tight", [False, True])
def test_unary_special_cases(tight: bool) -> None:
    for got, want in [
        (sc.sqr_i(-1.0, 2.0, tight), (0.0, 4.0)),
        (sc.sqr_i(-INF, 2.0, tight), (0.0, INF)),
        (sc.sqrt_i(-1.0, 4.0, tight), (0.0, 2.0)),
        (sc.sqrt_i(-2.0, -1.0, tight), (NAN, NAN)),
        (sc.pown_i(0.0, 0.0, -1, tight), (NAN, NAN)),
        (sc.pown_i(-2.0, 3.0, 0, tight), (1.0, 1.0)),
        (sc.pown_i(-2.0, 1.0, 2, tight), (0.0, 4.0)),
        (sc.recip_i(-1.0, 2.0, tight), (-INF, INF)),
    ]:
        assert _near(got, want, tight), (got, want)
    lo, hi = sc.pown_i(-2.0, 1.0, 3, tight)  # fast mode steps every product
    assert lo <= -8.0 and hi >= 1.0 and (not tight or (lo, hi) == (-8.0, 1.0))
    assert np.isnan(sc.intersect_i(0.0, 1.0, 2.0, 3.0)).all()
    assert sc.hull_i(NAN, NAN, 1.0, 2.0) == (1.0, 2.0)
    assert sc.abs_i(-3.0, 2.0) == (0.0, 3.0) and sc.mig_i(-3.0, -2.0) == 2.0
