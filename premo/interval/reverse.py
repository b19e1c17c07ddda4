"""Reverse operations of IEEE Std 1788-2015 (section 10.5.4), the bricks of contractors.

A reverse operation answers "which inputs are consistent with this output": for a unary
``phi``, ``phi_rev(c, x)`` encloses the hull of ``{t in x : phi(t) in c}``, and for the
product ``mul_rev(b, c, x)`` encloses the hull of ``{t in x : b' t = c' for some b' in b,
c' in c}``. ``x`` defaults to the whole line (the standard's one-argument forms).
Forward-backward contractors (:mod:`premo.design.contractors`) run an expression forwards
with the ordinary operations and backwards with these.

All functions are vectorized: the arguments broadcast like numpy and every entry is
handled independently; empty arguments give empty results. Results are sound (every
consistent input is kept): endpoints are computed with the outward-rounded operations of
:mod:`premo.interval.arithmetic` and :mod:`premo.interval.elementary` (which round in
:mod:`premo.interval.rounding` only), and are at most a few ulps wider than the tightest
binary64 enclosure that the ITF1788 test suite expects.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.arithmetic import add, div, sqrt, sub
from premo.interval.array import Interval, IntervalLike, as_interval, broadcast_arrays
from premo.interval.elementary import acos, asin
from premo.interval.sets import convex_hull, intersection

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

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

_TWO_PI = Interval(2.0 * r.PI_LO, 2.0 * r.PI_HI)
_PI = Interval(r.PI_LO, r.PI_HI)


def _domain(x: IntervalLike | None, shape: tuple[int, ...]) -> Interval:
    if x is None:
        return Interval(np.full(shape, -np.inf), np.full(shape, np.inf))
    return as_interval(x)


def _common(c: IntervalLike, x: IntervalLike | None) -> tuple[Interval, Interval]:
    ci = as_interval(c)
    xi = _domain(x, ci.shape)
    ci, xi = broadcast_arrays(ci, xi)
    return ci, xi


def _mask_empty(v: Interval, mask: Bool) -> Interval:
    if mask.any():
        return Interval(np.where(mask, np.nan, v.lo), np.where(mask, np.nan, v.hi))
    return v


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
    ci, xi = _common(c, x)
    pos = intersection(ci, Interval(0.0, np.inf))
    return convex_hull(intersection(pos, xi), intersection(-pos, xi))


def sqr_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : t**2 in c}``: the two square-root branches cut by ``x``."""
    ci, xi = _common(c, x)
    root = sqrt(ci)  # sqrt of c ∩ [0, inf], rounded outward; empty where c < 0
    return convex_hull(intersection(root, xi), intersection(-root, xi))


# ------------------------------------------------------------------ sin and cos
def _periodic_rev(
    xi: Interval, pieces: list[Interval], window_lo: float, full: Bool, none: Bool
) -> Interval:
    """Hull of ``x ∩ union_k (pieces + 2 k pi)`` for enclosures ``pieces`` of one period.

    ``pieces`` lie in the period window ``[window_lo, window_lo + 2 pi]`` (up to rounding);
    ``full`` marks entries whose preimage is the whole line, ``none`` those where it is
    empty. The lower end is searched among the periods around ``x.lo`` and the upper end
    among those around ``x.hi``: the preimage is 2 pi-periodic, so if it meets ``x`` at all
    it does so within one period of either end of ``x``. An unbounded end of ``x`` is
    replaced by a stand-in two periods beyond the other end (the preimage reaches past it).
    Where both ends are unbounded, or an end lies beyond
    :data:`~premo.interval.rounding.TRIG_MAX_ARG`, the result is ``x`` itself (sound).
    """
    lo_x, hi_x = xi.lo, xi.hi
    inf_lo = lo_x == -np.inf
    inf_hi = hi_x == np.inf
    with np.errstate(invalid="ignore"):
        untrusted = (np.isfinite(lo_x) & (np.abs(lo_x) > r.TRIG_MAX_ARG)) | (
            np.isfinite(hi_x) & (np.abs(hi_x) > r.TRIG_MAX_ARG)
        )
    fallback = untrusted | (inf_lo & inf_hi) | full
    span = 4.0 * np.pi
    a = np.where(inf_lo, hi_x - span, lo_x)
    b = np.where(inf_hi, lo_x + span, hi_x)
    bad = fallback | np.isnan(lo_x)
    a = np.where(bad, 0.0, a)
    b = np.where(bad, 0.0, b)
    period = 2.0 * np.pi
    k_lo = np.floor((a - window_lo) / period)
    k_hi = np.floor((b - window_lo) / period)
    lo = np.full(xi.shape, np.inf)
    hi = np.full(xi.shape, -np.inf)
    # x's ends may be misplaced by one period by the rounding of k: look one period wider
    for j in (-1.0, 0.0, 1.0, 2.0):
        for k, toward_lo in ((k_lo + j, True), (k_hi - j, False)):
            # k * 2 pi enclosed (k is an integer-valued float)
            s_lo = r.mul_down(k, np.where(k >= 0, _TWO_PI.lo, _TWO_PI.hi))
            s_hi = r.mul_up(k, np.where(k >= 0, _TWO_PI.hi, _TWO_PI.lo))
            for p in pieces:
                p_lo = r.add_down(p.lo, s_lo)
                p_hi = r.add_up(p.hi, s_hi)
                meets = (p_hi >= a) & (p_lo <= b)  # False for empty pieces (NaN)
                if toward_lo:
                    lo = np.minimum(lo, np.where(meets, np.maximum(p_lo, a), np.inf))
                else:
                    hi = np.maximum(hi, np.where(meets, np.minimum(p_hi, b), -np.inf))
    found = lo <= hi
    lo = np.where(inf_lo | fallback, lo_x, lo)
    hi = np.where(inf_hi | fallback, hi_x, hi)
    empty = none | np.isnan(lo_x) | ~(found | fallback)
    return _mask_empty(Interval(lo, hi), empty)


def sin_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : sin(t) in c}``.

    The preimage of ``c ∩ [-1, 1]`` is ``asin(c) + 2 k pi`` and ``pi - asin(c) + 2 k pi``;
    both branches are enclosed with outward rounding and cut by ``x``.
    """
    ci, xi = _common(c, x)
    cc = intersection(ci, Interval(-1.0, 1.0))
    none = np.isnan(cc.lo) | np.isnan(xi.lo)
    full = (ci.lo <= -1.0) & (ci.hi >= 1.0)
    a = asin(cc)
    pieces = [a, sub(_PI, a)]
    return _periodic_rev(xi, pieces, -0.5 * np.pi, full, none)


def cos_rev(c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : cos(t) in c}``: branches ``+-acos(c) + 2 k pi``."""
    ci, xi = _common(c, x)
    cc = intersection(ci, Interval(-1.0, 1.0))
    none = np.isnan(cc.lo) | np.isnan(xi.lo)
    full = (ci.lo <= -1.0) & (ci.hi >= 1.0)
    a = acos(cc)
    pieces = [a, -a]
    return _periodic_rev(xi, pieces, -np.pi, full, none)


# ------------------------------------------------------------------ multiplication
def mul_rev_to_pair(b: IntervalLike, c: IntervalLike) -> tuple[Interval, Interval]:
    """``{t : b' t = c' for some b' in b, c' in c}`` as two intervals (IEEE ``mulRevToPair``).

    The set is one interval, or two half-lines when ``b`` has zero strictly inside and
    ``c`` excludes zero (division by an interval containing zero). A single interval is
    returned first with the empty set second; two pieces are returned in increasing order.
    """
    bi, ci = broadcast_arrays(as_interval(b), as_interval(c))
    empty_in = np.isnan(bi.lo) | np.isnan(ci.lo)
    b0 = (bi.lo <= 0) & (bi.hi >= 0)
    c0 = (ci.lo <= 0) & (ci.hi >= 0)
    b_zero = (bi.lo == 0) & (bi.hi == 0)
    # b without zero: the ordinary quotient
    q = div(ci, bi)
    lo1, hi1 = q.lo.copy(), q.hi.copy()
    lo2 = np.full(bi.shape, np.nan)
    hi2 = np.full(bi.shape, np.nan)
    inf = np.inf
    with np.errstate(invalid="ignore", divide="ignore"):
        # c < 0 or c > 0 with zero in b: the bounds come from c's end nearest zero
        cneg = b0 & ~c0 & (ci.hi < 0)
        cpos = b0 & ~c0 & (ci.lo > 0)
        strict = (bi.lo < 0) & (bi.hi > 0)
        left0 = (bi.lo == 0) & (bi.hi > 0)
        right0 = (bi.lo < 0) & (bi.hi == 0)
        # quotients with b's endpoints (infinite divisors give exact zeros)
        cn_bh = r.div_up(ci.hi, bi.hi)  # c.hi / b.hi < 0: upper end of the left piece
        cn_bl = r.div_down(ci.hi, bi.lo)  # c.hi / b.lo > 0: lower end of the right piece
        cp_bl = r.div_up(ci.lo, bi.lo)  # c.lo / b.lo < 0
        cp_bh = r.div_down(ci.lo, bi.hi)  # c.lo / b.hi > 0
    ninf = np.full(bi.shape, -inf)
    pinf = np.full(bi.shape, inf)
    Ends = tuple[Float, Float]
    cases: list[tuple[Bool, Ends, Ends | None]] = [
        (cneg & strict, (ninf, cn_bh), (cn_bl, pinf)),
        (cneg & left0, (ninf, cn_bh), None),
        (cneg & right0, (cn_bl, pinf), None),
        (cpos & strict, (ninf, cp_bl), (cp_bh, pinf)),
        (cpos & left0, (cp_bh, pinf), None),
        (cpos & right0, (ninf, cp_bl), None),
    ]
    for m, first, second in cases:
        if not m.any():
            continue
        lo1 = np.where(m, first[0], lo1)
        hi1 = np.where(m, first[1], hi1)
        if second is not None:
            lo2 = np.where(m, second[0], lo2)
            hi2 = np.where(m, second[1], hi2)
    both0 = b0 & c0
    lo1 = np.where(both0, -inf, lo1)
    hi1 = np.where(both0, inf, hi1)
    none = empty_in | (b_zero & ~c0)
    lo1 = np.where(none, np.nan, lo1)
    hi1 = np.where(none, np.nan, hi1)
    lo2 = np.where(none, np.nan, lo2)
    hi2 = np.where(none, np.nan, hi2)
    # an infinite quotient bound is only ever reached as a limit: ±0 ends stay zeros
    lo1 = np.where(lo1 == 0, 0.0, lo1)
    hi1 = np.where(hi1 == 0, 0.0, hi1)
    lo2 = np.where(lo2 == 0, 0.0, lo2)
    hi2 = np.where(hi2 == 0, 0.0, hi2)
    return Interval(lo1, hi1), Interval(lo2, hi2)


def mul_rev(b: IntervalLike, c: IntervalLike, x: IntervalLike | None = None) -> Interval:
    """Hull of ``{t in x : b' t = c' for some b' in b, c' in c}`` (IEEE ``mulRev``).

    Tighter than ``x ∩ c / b`` when ``b`` straddles zero and ``x`` lies on one side.
    """
    bi = as_interval(b)
    if not ((bi.lo <= 0) & (bi.hi >= 0)).any():
        # no divisor contains zero: the set is the ordinary quotient (the common case of
        # a contractor's products with a nonzero factor)
        q = div(c, bi)
        return q if x is None else intersection(q, x)
    p1, p2 = mul_rev_to_pair(b, c)
    xi = _domain(x, p1.shape)
    return convex_hull(intersection(p1, xi), intersection(p2, xi))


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
