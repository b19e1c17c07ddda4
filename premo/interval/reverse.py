"""Reverse operations of IEEE Std 1788-2015 (section 10.5.4), the bricks of contractors.

A reverse operation answers "which inputs are consistent with this output": for a unary
``phi``, ``phi_rev(c, x)`` encloses the hull of ``{t in x : phi(t) in c}``, and for the
product ``mul_rev(b, c, x)`` encloses the hull of ``{t in x : b' t = c' for some b' in b,
c' in c}``. ``x`` defaults to the whole line (the standard's one-argument forms).
Forward-backward contractors (:mod:`premo.design.contractors`) run an expression forwards
with the ordinary operations and backwards with these.

All functions are vectorized: the arguments broadcast like numpy and every entry is
handled independently; empty arguments give empty results. ``sqr_rev sin_rev cos_rev
mul_rev mul_rev_to_pair`` are compiled loops over the endpoint-pair kernels of
:mod:`premo.interval.scalar_elem` (``sqr_rev_i`` and the others, the one implementation,
which contractor kernels call directly). Results are sound (every consistent input is kept):
endpoints are rounded outward by :mod:`premo.interval.rounding` only, in the current
rounding mode, and are at most a few ulps wider than the tightest binary64 enclosure that
the ITF1788 test suite expects.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.arithmetic import add, sub
from premo.interval.array import Interval, IntervalLike, as_interval
from premo.interval.elementary import flat_endpoints, run_loop
from premo.interval.jit import kernel

from numba import prange  # isort: skip  (after jit, which sets numba's environment)

from premo.interval.scalar_elem import (
    cos_rev_i,
    mul_rev_i,
    mul_rev_to_pair_i,
    sin_rev_i,
    sqr_rev_i,
)
from premo.interval.sets import convex_hull, intersection

Float = NDArray[np.float64]

__all__ = [
    "abs_rev",
    "add_rev",
    "cos_rev",
    "mul_rev",
    "mul_rev_to_pair",
    "neg_rev",
    "sin_rev",
    "sqr_rev",
    "sub_rev1",
    "sub_rev2",
]


def _domain(x: IntervalLike | None, shape: tuple[int, ...]) -> Interval:
    if x is None:
        return Interval(np.full(shape, -np.inf), np.full(shape, np.inf))
    return as_interval(x)


# ------------------------------------------------------------------ abs and sqr
def abs_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : |t| in c}`` (exact: no rounding is involved).

    Parameters
    ----------
    c : Interval
        Output constraint; only ``c ∩ [0, inf]`` matters.
    x : Interval, optional
        Input domain (the whole line by default); broadcast against ``c``.
    """
    ci = as_interval(c)
    xi = _domain(x, ci.shape)
    pos = intersection(ci, Interval(0.0, np.inf))
    return convex_hull(intersection(pos, xi), intersection(-pos, xi))


# unary reverse operations of one loop, by number
_SQR, _SIN, _COS = 0, 1, 2


@kernel
def _unary_rev_i(
    op: int, cl: float, ch: float, xl: float, xh: float, tight: bool
) -> tuple[float, float]:
    if op == _SQR:
        return sqr_rev_i(cl, ch, xl, xh, tight)
    if op == _SIN:
        return sin_rev_i(cl, ch, xl, xh, tight)
    return cos_rev_i(cl, ch, xl, xh, tight)


@kernel
def _unary_rev_serial(
    op: int, tight: bool, cl: Float, ch: Float, xl: Float, xh: Float, lo: Float, hi: Float
) -> None:
    for i in range(lo.size):
        lo[i], hi[i] = _unary_rev_i(op, cl[i], ch[i], xl[i], xh[i], tight)


@kernel(parallel=True)
def _unary_rev_parallel(
    op: int, tight: bool, cl: Float, ch: Float, xl: Float, xh: Float, lo: Float, hi: Float
) -> None:
    for i in prange(lo.size):
        lo[i], hi[i] = _unary_rev_i(op, cl[i], ch[i], xl[i], xh[i], tight)


def _unary_rev(op: int, c: IntervalLike, x: IntervalLike | None) -> Interval:
    shape, flat = flat_endpoints(c, x)
    tight = r.get_rounding() == "tight"
    lo, hi = run_loop(_unary_rev_serial, _unary_rev_parallel, shape, 2, op, tight, *flat)
    return Interval(lo, hi)


def sqr_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : t**2 in c}``: the two square-root branches cut by ``x``.

    Parameters
    ----------
    c : Interval
        Output constraint; only ``c ∩ [0, inf]`` matters.
    x : Interval, optional
        Input domain (the whole line by default); broadcast against ``c``.
    """
    return _unary_rev(_SQR, c, x)


def sin_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : sin(t) in c}``.

    The preimage of ``c ∩ [-1, 1]`` is ``asin(c) + 2 k pi`` and ``pi - asin(c) + 2 k pi``;
    both branches are enclosed with outward rounding and cut by ``x``, searched within
    one period of either end of ``x`` (:func:`premo.interval.scalar_elem.sin_rev_i`).
    Where an end of ``x`` lies beyond :data:`~premo.interval.rounding.TRIG_MAX_ARG`, or
    both are unbounded, the result is ``x`` itself (sound).
    """
    return _unary_rev(_SIN, c, x)


def cos_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : cos(t) in c}``: branches ``+-acos(c) + 2 k pi``."""
    return _unary_rev(_COS, c, x)


# ------------------------------------------------------------------ multiplication
@kernel
def _pair_serial(
    tight: bool,
    bl: Float,
    bh: Float,
    cl: Float,
    ch: Float,
    l1: Float,
    h1: Float,
    l2: Float,
    h2: Float,
) -> None:
    for i in range(l1.size):
        l1[i], h1[i], l2[i], h2[i] = mul_rev_to_pair_i(bl[i], bh[i], cl[i], ch[i], tight)


@kernel(parallel=True)
def _pair_parallel(
    tight: bool,
    bl: Float,
    bh: Float,
    cl: Float,
    ch: Float,
    l1: Float,
    h1: Float,
    l2: Float,
    h2: Float,
) -> None:
    for i in prange(l1.size):
        l1[i], h1[i], l2[i], h2[i] = mul_rev_to_pair_i(bl[i], bh[i], cl[i], ch[i], tight)


@kernel
def _mul_rev_serial(
    tight: bool,
    cl: Float,
    ch: Float,
    al: Float,
    ah: Float,
    bl: Float,
    bh: Float,
    lo: Float,
    hi: Float,
) -> None:
    for i in range(lo.size):
        lo[i], hi[i] = mul_rev_i(cl[i], ch[i], al[i], ah[i], bl[i], bh[i], tight)


@kernel(parallel=True)
def _mul_rev_parallel(
    tight: bool,
    cl: Float,
    ch: Float,
    al: Float,
    ah: Float,
    bl: Float,
    bh: Float,
    lo: Float,
    hi: Float,
) -> None:
    for i in prange(lo.size):
        lo[i], hi[i] = mul_rev_i(cl[i], ch[i], al[i], ah[i], bl[i], bh[i], tight)


def mul_rev_to_pair(b: IntervalLike, c: IntervalLike) -> tuple[Interval, Interval]:
    """``{t : b' t = c' for some b' in b, c' in c}`` as two intervals (IEEE ``mulRevToPair``).

    The set is one interval, or two half-lines when ``b`` has zero strictly inside and
    ``c`` excludes zero (division by an interval containing zero). A single interval is
    returned first with the empty set second; two pieces are returned in increasing order.
    """
    shape, flat = flat_endpoints(b, c)
    tight = r.get_rounding() == "tight"
    l1, h1, l2, h2 = run_loop(_pair_serial, _pair_parallel, shape, 4, tight, *flat)
    return Interval(l1, h1), Interval(l2, h2)


def mul_rev(b: IntervalLike, c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : b' t = c' for some b' in b, c' in c}`` (IEEE ``mulRev``).

    Tighter than ``x ∩ c / b`` when ``b`` straddles zero and ``x`` lies on one side.
    """
    shape, flat = flat_endpoints(c, b, x)
    tight = r.get_rounding() == "tight"
    lo, hi = run_loop(_mul_rev_serial, _mul_rev_parallel, shape, 2, tight, *flat)
    return Interval(lo, hi)


# ------------------------------------------------------------------ sums and negation
def add_rev(c: IntervalLike, b: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """``{t in x : t + b' = c' for some b' in b, c' in c}`` enclosed: ``x ∩ (c - b)``."""
    ci = as_interval(c)
    return intersection(sub(ci, b), _domain(x, ci.shape))


def sub_rev1(c: IntervalLike, b: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """First argument of a difference, ``t - b' = c'``: ``x ∩ (c + b)``."""
    ci = as_interval(c)
    return intersection(add(ci, b), _domain(x, ci.shape))


def sub_rev2(c: IntervalLike, a: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Second argument of a difference, ``a' - t = c'``: ``x ∩ (a - c)``."""
    ci = as_interval(c)
    return intersection(sub(a, ci), _domain(x, ci.shape))


def neg_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """``{t in x : -t in c}``: ``x ∩ -c`` (exact)."""
    ci = as_interval(c)
    return intersection(-ci, _domain(x, ci.shape))
