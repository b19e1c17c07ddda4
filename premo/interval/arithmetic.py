"""Interval arithmetic: IEEE 1788 section 9.1 basic operations on :class:`Interval` arrays.

Each function takes intervals or numbers (exact point intervals), broadcasts like numpy and
returns an :class:`Interval` that contains the exact set image ``{f(x, y) : x in X, y in Y}``
(the hull of it, for bare intervals). Endpoints are rounded outward by the kernels of
:mod:`premo.interval.rounding` and nowhere else. Empty inputs give empty outputs.
"""

from __future__ import annotations

import builtins

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.array import Interval, IntervalLike, as_interval, install_operators

Float = NDArray[np.float64]


def _empty_mask(*xs: Interval) -> NDArray[np.bool_]:
    m = np.isnan(xs[0].lo)
    for x in xs[1:]:
        m = m | np.isnan(x.lo)
    return m


def _restore_empty(res: Interval, mask: NDArray[np.bool_]) -> Interval:
    if r.any_true(mask):
        res.lo = np.where(mask, np.nan, res.lo)
        res.hi = np.where(mask, np.nan, res.hi)
    return res


def neg(x: IntervalLike) -> Interval:
    """``-x`` (exact)."""
    xi = as_interval(x)
    return Interval(-xi.hi, -xi.lo)


def pos(x: IntervalLike) -> Interval:
    """``+x`` (identity)."""
    return as_interval(x)


def _one(a: Interval, b: Interval) -> tuple[float, float, float, float, tuple[int, ...]] | None:
    """The four endpoints as Python floats and the result shape, if both hold one interval
    and the mode is ``"fast"`` (the scalar paths repeat the array kernels bit for bit)."""
    if a.lo.size != 1 or b.lo.size != 1 or r.get_rounding() != "fast":
        return None
    shape = a.shape if a.shape == b.shape else np.broadcast_shapes(a.shape, b.shape)
    return float(a.lo.flat[0]), float(a.hi.flat[0]), float(b.lo.flat[0]), float(b.hi.flat[0]), shape


def _shaped(lo: float, hi: float, shape: tuple[int, ...]) -> Interval:
    if shape == ():
        return Interval(lo, hi)
    return Interval(np.full(shape, lo), np.full(shape, hi))


def _fmin(x: float, y: float) -> float:
    """``np.fmin`` of two floats (NaN ignored unless both are)."""
    if x != x:
        return y
    return x if (x <= y or y != y) else y


def _fmax(x: float, y: float) -> float:
    """``np.fmax`` of two floats."""
    if x != x:
        return y
    return x if (x >= y or y != y) else y


def add(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x + y``: ``[x.lo + y.lo, x.hi + y.hi]`` rounded outward."""
    a, b = as_interval(x), as_interval(y)
    one = _one(a, b)
    if one is not None:
        al, ah, bl, bh, shape = one
        return _shaped(r.sum_step_down_scalar(al + bl), r.sum_step_up_scalar(ah + bh), shape)
    if r.get_rounding() == "fast":
        with np.errstate(invalid="ignore", over="ignore"):
            return Interval(*r.blockwise(_add_fast, a.lo, b.lo, a.hi, b.hi))
    return Interval(r.add_down(a.lo, b.lo), r.add_up(a.hi, b.hi))


def _add_fast(al: Float, bl: Float, ah: Float, bh: Float) -> tuple[Float, Float]:
    return r.sum_step_down(al + bl), r.sum_step_up(ah + bh)


def sub(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x - y``: ``[x.lo - y.hi, x.hi - y.lo]`` rounded outward."""
    a, b = as_interval(x), as_interval(y)
    one = _one(a, b)
    if one is not None:
        al, ah, bl, bh, shape = one
        return _shaped(r.sum_step_down_scalar(al + -bh), r.sum_step_up_scalar(ah + -bl), shape)
    if r.get_rounding() == "fast":
        with np.errstate(invalid="ignore", over="ignore"):
            return Interval(*r.blockwise(_add_fast, a.lo, -b.hi, a.hi, -b.lo))
    return Interval(r.sub_down(a.lo, b.hi), r.sub_up(a.hi, b.lo))


def _mul_each(a: Interval, b: Interval) -> Interval:
    """Product with every endpoint product rounded on its own (the tightest, and the
    reference for the special cases: ``0 * inf``, zeros, underflow, empty factors)."""
    al, ah, bl, bh = a.lo, a.hi, b.lo, b.hi
    lo = np.minimum(
        np.minimum(r.mul_down(al, bl), r.mul_down(al, bh)),
        np.minimum(r.mul_down(ah, bl), r.mul_down(ah, bh)),
    )
    hi = np.maximum(
        np.maximum(r.mul_up(al, bl), r.mul_up(al, bh)),
        np.maximum(r.mul_up(ah, bl), r.mul_up(ah, bh)),
    )
    # an empty factor times [0, 0] would otherwise read as the exact zero product
    return _restore_empty(Interval(lo, hi), _empty_mask(a, b))


_NO_UNDERFLOW = 2.0**-511  # products of two such magnitudes are normal numbers


def _zero_or_safe(x: Float) -> NDArray[np.bool_]:
    """Where ``x`` is 0 or finite and large enough that no product with another such
    number underflows (then a product is 0 exactly when a factor is)."""
    ax = np.abs(x)
    return (x == 0) | ((ax >= _NO_UNDERFLOW) & (ax <= r.MAX))


def _mul_fast(al: Float, ah: Float, bl: Float, bh: Float) -> tuple[Float, Float, Float]:
    p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
    lo = np.fmin(np.fmin(p1, p2), np.fmin(p3, p4))  # fmin: 0 * inf = NaN is ignored
    hi = np.fmax(np.fmax(p1, p2), np.fmax(p3, p4))
    regular = np.abs(lo * hi) > 0  # false where a bound is 0 or NaN (or lo*hi underflows)
    lo_s, hi_s = r.step_down(lo), r.step_up(hi)
    if not r.all_true(regular):
        # a bound of 0 is the exact zero product when nothing can underflow and every
        # factor is finite: keep it, instead of redoing the entry product by product
        safe = _zero_or_safe(al) & _zero_or_safe(ah) & _zero_or_safe(bl) & _zero_or_safe(bh)
        lo_s = np.where(safe & (lo == 0), 0.0, lo_s)
        hi_s = np.where(safe & (hi == 0), 0.0, hi_s)
        regular = regular | safe
    return lo_s, hi_s, regular


def mul(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x * y``: the hull of the endpoint products, rounded outward.

    ``0 * inf`` counts as 0, so ``[0, 0] * entire = [0, 0]`` as IEEE 1788 requires.

    In ``"fast"`` mode the four products are formed in round-to-nearest and only their
    minimum and maximum are rounded: rounding to nearest is monotone, so the computed
    minimum is the rounded exact minimum, and one step down from it bounds the exact one.
    Entries where a bound is 0 or NaN (exact zeros, underflow, ``0 * inf``, empty
    factors) are redone product by product.
    """
    a, b = as_interval(x), as_interval(y)
    one = _one(a, b)
    if one is not None:
        al, ah, bl, bh, shape = one
        p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
        plo = _fmin(_fmin(p1, p2), _fmin(p3, p4))
        phi = _fmax(_fmax(p1, p2), _fmax(p3, p4))
        if builtins.abs(plo * phi) > 0:
            return _shaped(r.step_down_scalar(plo), r.step_up_scalar(phi), shape)
    if r.get_rounding() != "fast":
        return _mul_each(a, b)
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        lo, hi, regular = r.blockwise(_mul_fast, a.lo, a.hi, b.lo, b.hi)
        if not r.all_true(regular):
            each = _mul_each(a, b)
            lo = np.where(regular, lo, each.lo)
            hi = np.where(regular, hi, each.hi)
        return Interval(lo, hi)


def _div_nonzero(a: Interval, b: Interval) -> tuple[Float, Float]:
    """Endpoint quotients for divisors not containing zero (``inf/inf`` dropped).

    In ``"fast"`` mode, as in :func:`mul`, the quotients are formed in round-to-nearest and
    only their hull is rounded; entries with a 0 or NaN bound are redone one by one.
    """
    if r.get_rounding() == "fast":
        with np.errstate(invalid="ignore", over="ignore", under="ignore", divide="ignore"):
            q1, q2, q3, q4 = a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi
            lo = np.fmin(np.fmin(q1, q2), np.fmin(q3, q4))
            hi = np.fmax(np.fmax(q1, q2), np.fmax(q3, q4))
            special = ~(np.abs(lo * hi) > 0)
            lo, hi = r.step_down(lo), r.step_up(hi)
            if not r.any_true(special):
                return lo, hi
            each_lo, each_hi = _div_each(a, b)
            return np.where(special, each_lo, lo), np.where(special, each_hi, hi)
    return _div_each(a, b)


def _div_each(a: Interval, b: Interval) -> tuple[Float, Float]:
    """Endpoint quotients, each rounded on its own (``inf/inf`` dropped)."""
    with np.errstate(invalid="ignore"):
        qs_lo = [r.div_down(p, q) for p in (a.lo, a.hi) for q in (b.lo, b.hi)]
        qs_hi = [r.div_up(p, q) for p in (a.lo, a.hi) for q in (b.lo, b.hi)]
    # inf/inf is NaN; the other quotients already bound that corner of the set image
    lo = np.fmin(np.fmin(qs_lo[0], qs_lo[1]), np.fmin(qs_lo[2], qs_lo[3]))
    hi = np.fmax(np.fmax(qs_hi[0], qs_hi[1]), np.fmax(qs_hi[2], qs_hi[3]))
    return lo, hi


def div(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x / y``: the hull of ``{a / b : a in x, b in y, b != 0}``.

    Division by an interval containing zero gives a half-line or the whole line, and by
    ``[0, 0]`` the empty set (IEEE 1788, set-based flavour).
    """
    a, b = as_interval(x), as_interval(y)
    if a.shape != b.shape:
        shape = np.broadcast_shapes(a.shape, b.shape)
        a, b = (v if v.shape == shape else v.broadcast_to(shape) for v in (a, b))
    lo, hi = _div_nonzero(a, b)
    bz = (b.lo <= 0) & (b.hi >= 0)
    if r.any_true(bz):
        inf = np.inf
        a_zero = (a.lo == 0) & (a.hi == 0)
        # a may touch zero: [0, 3] / [0, 2] = [0, inf], not the whole line
        a_pos = (a.lo >= 0) & ~a_zero
        a_neg = (a.hi <= 0) & ~a_zero
        b_zero = (b.lo == 0) & (b.hi == 0)
        b_lo0 = (b.lo == 0) & (b.hi > 0)
        b_hi0 = (b.lo < 0) & (b.hi == 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            z_lo = np.select(
                [b_zero, a_zero, a_pos & b_lo0, a_neg & b_hi0, a_neg & b_lo0, a_pos & b_hi0],
                [np.nan, 0.0, r.div_down(a.lo, b.hi), r.div_down(a.hi, b.lo), -inf, -inf],
                -inf,
            )
            z_hi = np.select(
                [b_zero, a_zero, a_pos & b_lo0, a_neg & b_hi0, a_neg & b_lo0, a_pos & b_hi0],
                [np.nan, 0.0, inf, inf, r.div_up(a.hi, b.hi), r.div_up(a.lo, b.lo)],
                inf,
            )
        lo = np.where(bz, z_lo, lo)
        hi = np.where(bz, z_hi, hi)
    return _restore_empty(Interval(lo, hi), _empty_mask(a, b))


def recip(x: IntervalLike) -> Interval:
    """``1 / x``."""
    return div(1.0, x)


def sqr(x: IntervalLike) -> Interval:
    """``x**2``, tight: ``sqr([-1, 2]) = [0, 4]`` (not the product ``[-2, 4]``)."""
    a = as_interval(x)
    if a.lo.size == 1 and r.get_rounding() == "fast":
        xlo, xhi = float(a.lo.flat[0]), float(a.hi.flat[0])
        if xlo != xlo:
            return a.copy()
        m_lo, m_hi = builtins.max(builtins.max(xlo, -xhi), 0.0), builtins.max(-xlo, xhi)
        # the square of an exact 0 is an exact 0 (other squares may underflow)
        up = 0.0 if m_hi == 0 else r.step_up_nonneg_scalar(m_hi * m_hi)
        return _shaped(r.step_down_nonneg_scalar(m_lo * m_lo), up, a.shape)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        if r.get_rounding() == "fast":
            return Interval(*r.blockwise(_sqr_fast, a.lo, a.hi))
        lo_m, hi_m = mig(a), mag(a)
        return Interval(np.maximum(r.mul_down(lo_m, lo_m), 0.0), r.mul_up(hi_m, hi_m))


def _sqr_fast(lo: Float, hi: Float) -> tuple[Float, Float]:
    lo_m = np.maximum(np.maximum(lo, -hi), 0.0)  # mig
    hi_m = np.maximum(-lo, hi)  # mag
    # a square is >= 0: its bounds step without sign tests, and are cut at 0
    up = r.step_up_nonneg(hi_m * hi_m)
    zero = hi_m == 0  # the square of an exact 0 is an exact 0
    if r.any_true(zero):
        up = np.where(zero, 0.0, up)
    return r.step_down_nonneg(lo_m * lo_m), up


def sqrt(x: IntervalLike) -> Interval:
    """``sqrt(x)`` on ``x ∩ [0, inf]`` (empty where that is empty)."""
    a = as_interval(x)
    lo = np.maximum(a.lo, 0.0)
    ok = a.hi >= 0
    res = Interval(r.sqrt_down(lo), r.sqrt_up(a.hi))
    return _restore_empty(res, ~ok | np.isnan(a.lo))


def _pow_pos(v: Float, n: int, up: bool) -> Float:
    """Directed ``v**n`` for ``v >= 0`` (binary powering, every product rounded)."""
    result = np.ones_like(v)
    base = v
    k = n
    f = r.mul_up if up else r.mul_down
    while k:
        if k & 1:
            result = f(result, base)
        k >>= 1
        if k:
            base = f(base, base)
    return result


def pown(x: IntervalLike, n: int) -> Interval:
    """``x**n`` for an integer ``n``: tight even and odd powers, ``x**0 = [1, 1]``.

    Negative ``n`` gives ``1 / x**|n|`` (IEEE 1788 ``pown``; ``pown([0, 0], -1)`` is empty).
    """
    a = as_interval(x)
    n = int(n)
    empty = np.isnan(a.lo)
    if n == 0:
        return _restore_empty(Interval(np.ones(a.shape), np.ones(a.shape)), empty)
    if n < 0:
        return recip(pown(a, -n))
    if n == 1:
        return a
    if n % 2 == 0:
        lo_m, hi_m = mig(a), mag(a)
        lo = np.maximum(_pow_pos(lo_m, n, False), 0.0)  # an even power is never negative
        return _restore_empty(Interval(lo, _pow_pos(hi_m, n, True)), empty)
    # odd: monotone increasing; powers of |endpoint| with the sign put back
    lo_abs = np.abs(a.lo)
    hi_abs = np.abs(a.hi)
    lo = np.where(a.lo >= 0, _pow_pos(lo_abs, n, False), -_pow_pos(lo_abs, n, True))
    hi = np.where(a.hi >= 0, _pow_pos(hi_abs, n, True), -_pow_pos(hi_abs, n, False))
    return _restore_empty(Interval(lo, hi), empty)


def mag(x: IntervalLike) -> Float:
    """Magnitude ``max |x|`` (exact; NaN for empty)."""
    a = as_interval(x)
    return np.maximum(-a.lo, a.hi)  # = max(|lo|, |hi|) since lo <= hi


def mig(x: IntervalLike) -> Float:
    """Mignitude ``min |x|`` (exact; 0 when ``x`` contains zero; NaN for empty)."""
    a = as_interval(x)
    # lo if x >= 0, -hi if x <= 0, else both are negative and the answer is 0
    return np.maximum(np.maximum(a.lo, -a.hi), 0.0)


def abs(x: IntervalLike) -> Interval:
    """``|x|`` (exact)."""
    a = as_interval(x)
    return Interval(mig(a), mag(a))


def min(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise ``min(x, y)`` (exact)."""
    a, b = as_interval(x), as_interval(y)
    return Interval(np.minimum(a.lo, b.lo), np.minimum(a.hi, b.hi))


def max(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise ``max(x, y)`` (exact)."""
    a, b = as_interval(x), as_interval(y)
    return Interval(np.maximum(a.lo, b.lo), np.maximum(a.hi, b.hi))


def fma(x: IntervalLike, y: IntervalLike, z: IntervalLike) -> Interval:
    """``x * y + z`` (two roundings; an enclosure, not the tightest)."""
    return add(mul(x, y), z)


def sum(x: IntervalLike, axis: int = -1) -> Interval:
    """Sum along ``axis``, every partial sum rounded outward."""
    a = as_interval(x)
    lo = np.moveaxis(a.lo, axis, 0)
    hi = np.moveaxis(a.hi, axis, 0)
    if lo.shape[0] == 0:
        return Interval(np.zeros(lo.shape[1:]), np.zeros(lo.shape[1:]))
    s_lo, s_hi = lo[0], hi[0]
    for i in builtins.range(1, lo.shape[0]):
        s_lo = r.add_down(s_lo, lo[i])
        s_hi = r.add_up(s_hi, hi[i])
    return Interval(s_lo, s_hi)


install_operators(add=add, sub=sub, mul=mul, div=div, pown=pown, abs=abs)
