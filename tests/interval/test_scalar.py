"""The compiled endpoint-pair operations of :mod:`premo.interval.scalar` against the array
operations of :mod:`premo.interval` (both modes): the same endpoints, value for value.

The operands are every pair of intervals built from a list of hard endpoints (zeros of both
signs, subnormals, the underflow and overflow thresholds of products, huge and infinite
values, empties) plus random intervals of random magnitudes. Signed zeros are compared as
equal: ``[-0, x]`` and ``[0, x]`` are the same set, and numpy's own ``fmin`` does not fix the
sign of a zero result.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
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
