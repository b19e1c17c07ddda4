"""Compiled interval operations on endpoint pairs: the building blocks of every kernel.

Each function takes the endpoints of one or two intervals as floats and returns the
endpoints ``(lo, hi)`` of the result. Semantics are those of :mod:`premo.interval.arithmetic`
(IEEE 1788, set-based flavour, bare intervals): an empty interval is ``(nan, nan)``,
``0 * inf`` is 0 for endpoint products, unbounded endpoints are ``+-inf``, and division by
an interval containing zero gives the hull of the quotient set (a half-line, the whole line,
or empty for ``[0, 0]``). Endpoints are rounded only by the compiled steps of
:mod:`premo.interval.rounding`; the rounding mode is the argument ``tight`` (``True`` for
``"tight"``), read once in Python with :func:`premo.interval.rounding.get_rounding`, since a
compiled kernel freezes the globals it reads.

All are :func:`premo.interval.jit.kernel` functions, callable from other kernels (where
numba inlines the call) and from Python.
"""

from __future__ import annotations

import math

from premo.interval import rounding as r
from premo.interval.jit import kernel
from premo.interval.kernels import eft_ok_s, two_prod_err_s

__all__ = [
    "abs_i",
    "add_ii",
    "div_ii",
    "fmax_s",
    "fmin_s",
    "hull_i",
    "intersect_i",
    "mag_i",
    "max_ii",
    "mig_i",
    "min_ii",
    "mul_fast_main",
    "mul_ii",
    "mul_tight_main",
    "neg_i",
    "pown_i",
    "recip_i",
    "sqr_i",
    "sqr_tight_main",
    "sqrt_i",
    "sub_ii",
]

_NAN = math.nan
_INF = math.inf
# products of two magnitudes in [2**-511, MAX] (or 0) never underflow to a nonzero 0
_NO_UNDERFLOW = 2.0**-511
_MAX = float(r.MAX)


# ---------------------------------------------------------------------------------------
# float helpers with numpy's NaN rules
# ---------------------------------------------------------------------------------------
@kernel
def fmin_s(x: float, y: float) -> float:
    """``np.fmin`` of two floats: NaN is ignored unless both are NaN."""
    if x != x:
        return y
    if y != y:
        return x
    return x if x <= y else y


@kernel
def fmax_s(x: float, y: float) -> float:
    """``np.fmax`` of two floats."""
    if x != x:
        return y
    if y != y:
        return x
    return x if x >= y else y


@kernel
def _min_nan(x: float, y: float) -> float:
    # np.minimum: NaN propagates (x when x is NaN, y when y is); a select, no branch
    return x if (x <= y) | (x != x) else y


@kernel
def _max_nan(x: float, y: float) -> float:
    # np.maximum: NaN propagates
    return x if (x >= y) | (x != x) else y


# ---------------------------------------------------------------------------------------
# exact operations
# ---------------------------------------------------------------------------------------
@kernel
def neg_i(xl: float, xh: float) -> tuple[float, float]:
    """``-x`` (exact; empty stays empty)."""
    return -xh, -xl


@kernel
def mag_i(xl: float, xh: float) -> float:
    """Magnitude ``max |x|`` (NaN for empty)."""
    return _max_nan(-xl, xh)


@kernel
def mig_i(xl: float, xh: float) -> float:
    """Mignitude ``min |x|`` (0 when ``x`` contains 0; NaN for empty)."""
    return _max_nan(_max_nan(xl, -xh), 0.0)


@kernel
def abs_i(xl: float, xh: float) -> tuple[float, float]:
    """``|x|`` (exact)."""
    return mig_i(xl, xh), mag_i(xl, xh)


@kernel
def min_ii(al: float, ah: float, bl: float, bh: float) -> tuple[float, float]:
    """Elementwise ``min(a, b)`` (exact; empty if either is)."""
    return _min_nan(al, bl), _min_nan(ah, bh)


@kernel
def max_ii(al: float, ah: float, bl: float, bh: float) -> tuple[float, float]:
    """Elementwise ``max(a, b)`` (exact; empty if either is)."""
    return _max_nan(al, bl), _max_nan(ah, bh)


@kernel
def hull_i(al: float, ah: float, bl: float, bh: float) -> tuple[float, float]:
    """Interval hull of the union of ``a`` and ``b`` (an empty operand is ignored)."""
    return fmin_s(al, bl), fmax_s(ah, bh)


@kernel
def intersect_i(al: float, ah: float, bl: float, bh: float) -> tuple[float, float]:
    """``a ∩ b``: empty (NaN, NaN) where disjoint or where either is empty."""
    lo = _max_nan(al, bl)
    hi = _min_nan(ah, bh)
    if lo > hi or lo != lo or hi != hi:
        return _NAN, _NAN
    return lo, hi


# ---------------------------------------------------------------------------------------
# rounded operations
# ---------------------------------------------------------------------------------------
@kernel
def add_ii(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """``a + b``: ``[al + bl, ah + bh]`` rounded outward."""
    return r.add_scalar(al, bl, False, tight), r.add_scalar(ah, bh, True, tight)


@kernel
def sub_ii(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """``a - b``: ``[al - bh, ah - bl]`` rounded outward."""
    return r.add_scalar(al, -bh, False, tight), r.add_scalar(ah, -bl, True, tight)


@kernel
def _zero_or_safe(x: float) -> bool:
    # 0, or finite and large enough that its product with another such number is normal
    ax = abs(x)
    return x == 0 or (ax >= _NO_UNDERFLOW and ax <= _MAX)


@kernel
def _mul_each(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """Every endpoint product rounded on its own (the reference for the special cases)."""
    if al != al or bl != bl:
        return _NAN, _NAN
    lo = _min_nan(
        _min_nan(r.mul_scalar(al, bl, False, tight), r.mul_scalar(al, bh, False, tight)),
        _min_nan(r.mul_scalar(ah, bl, False, tight), r.mul_scalar(ah, bh, False, tight)),
    )
    hi = _max_nan(
        _max_nan(r.mul_scalar(al, bl, True, tight), r.mul_scalar(al, bh, True, tight)),
        _max_nan(r.mul_scalar(ah, bl, True, tight), r.mul_scalar(ah, bh, True, tight)),
    )
    return lo, hi


@kernel(inline=True)
def mul_fast_main(al: float, ah: float, bl: float, bh: float) -> tuple[float, float, bool]:
    """Fast-mode product of the regular entries, branch-free: ``(lo, hi, ok)``.

    The four products are formed in round-to-nearest and only their minimum and maximum
    are stepped outward (rounding to nearest is monotone, so one step from the computed
    extreme bounds the exact one). ``ok`` is false where a bound is 0 or NaN or a product
    is NaN (``0 * inf``): those entries need :func:`mul_ii`'s careful path. Where ``ok``
    holds, the selects below equal ``np.fmin`` / ``np.fmax``.
    """
    p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
    m12 = p1 if p1 < p2 else p2
    m34 = p3 if p3 < p4 else p4
    lo = m12 if m12 < m34 else m34
    x12 = p1 if p1 > p2 else p2
    x34 = p3 if p3 > p4 else p4
    hi = x12 if x12 > x34 else x34
    # p - p is NaN for a NaN or infinite product (an infinite one is a regular bound too,
    # but then the NaN test only sends a rare entry to the careful path)
    finite = (p1 - p1) + (p2 - p2) + (p3 - p3) + (p4 - p4) == 0
    ok = (abs(lo * hi) > 0) & finite  # & and |, not and/or: branches stop vectorisation
    return r.step_down_scalar(lo), r.step_up_scalar(hi), ok


@kernel(inline=True)
def mul_tight_main(al: float, ah: float, bl: float, bh: float) -> tuple[float, float, bool]:
    """Tight-mode product of the regular entries, branch-free: ``(lo, hi, ok)``.

    The minimum and maximum of the four nearest products are found with their factors, and
    only those two products are rounded with their exact (Dekker) errors. Where the
    extreme is attained by one product only, every other product rounds to a larger float,
    so its exact value is larger than the extreme's rounding: the result is the correctly
    rounded hull. ``ok`` is false for ties, zero or NaN bounds, non-finite products and
    products outside the range where the error-free product is exact.
    """
    p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
    c12 = p1 <= p2
    m12 = p1 if c12 else p2
    f12 = bl if c12 else bh
    c34 = p3 <= p4
    m34 = p3 if c34 else p4
    f34 = bl if c34 else bh
    c = m12 <= m34
    lo = m12 if c else m34
    la = al if c else ah
    lb = f12 if c else f34
    d12 = p1 >= p2
    x12 = p1 if d12 else p2
    g12 = bl if d12 else bh
    d34 = p3 >= p4
    x34 = p3 if d34 else p4
    g34 = bl if d34 else bh
    d = x12 >= x34
    hi = x12 if d else x34
    ha = al if d else ah
    hb = g12 if d else g34
    e_lo = two_prod_err_s(la, lb, lo)
    e_hi = two_prod_err_s(ha, hb, hi)
    n_lo = (p1 == lo) + (p2 == lo) + (p3 == lo) + (p4 == lo)
    n_hi = (p1 == hi) + (p2 == hi) + (p3 == hi) + (p4 == hi)
    finite = (p1 - p1) + (p2 - p2) + (p3 - p3) + (p4 - p4) + (e_lo - e_lo) + (e_hi - e_hi) == 0
    ok = (
        finite
        & (n_lo == 1)
        & (n_hi == 1)
        & eft_ok_s(lo, la, lb)
        & eft_ok_s(hi, ha, hb)
        & (abs(lo * hi) > 0)
    )
    return r.directed_scalar(lo, e_lo, True, False), r.directed_scalar(hi, e_hi, True, True), ok


@kernel
def mul_ii(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """``a * b``: the hull of the endpoint products, rounded outward (``0 * inf = 0``).

    Regular entries take :func:`mul_fast_main` / :func:`mul_tight_main`; the others (zero
    or infinite bounds, underflow, ties in tight mode, empties) are redone product by
    product, except in fast mode where no product can underflow: there a 0 bound is the
    exact zero product.
    """
    if tight:
        lo, hi, ok = mul_tight_main(al, ah, bl, bh)
        if ok:
            return lo, hi
        return _mul_each(al, ah, bl, bh, True)
    lo, hi, ok = mul_fast_main(al, ah, bl, bh)
    if ok:
        return lo, hi
    p1, p2, p3, p4 = al * bl, al * bh, ah * bl, ah * bh
    pl = fmin_s(fmin_s(p1, p2), fmin_s(p3, p4))  # fmin: 0 * inf = NaN is ignored
    ph = fmax_s(fmax_s(p1, p2), fmax_s(p3, p4))
    if abs(pl * ph) > 0:
        return r.step_down_scalar(pl), r.step_up_scalar(ph)
    if _zero_or_safe(al) and _zero_or_safe(ah) and _zero_or_safe(bl) and _zero_or_safe(bh):
        lo_s = 0.0 if pl == 0 else r.step_down_scalar(pl)
        hi_s = 0.0 if ph == 0 else r.step_up_scalar(ph)
        return lo_s, hi_s
    return _mul_each(al, ah, bl, bh, False)


@kernel
def _div_each(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """Endpoint quotients each rounded on its own (``inf / inf`` = NaN dropped by fmin)."""
    lo = fmin_s(
        fmin_s(r.div_scalar(al, bl, False, tight), r.div_scalar(al, bh, False, tight)),
        fmin_s(r.div_scalar(ah, bl, False, tight), r.div_scalar(ah, bh, False, tight)),
    )
    hi = fmax_s(
        fmax_s(r.div_scalar(al, bl, True, tight), r.div_scalar(al, bh, True, tight)),
        fmax_s(r.div_scalar(ah, bl, True, tight), r.div_scalar(ah, bh, True, tight)),
    )
    return lo, hi


@kernel
def _div_nonzero(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    # divisor without 0: as in mul, fast mode rounds only the hull of the nearest quotients
    if tight:
        return _div_each(al, ah, bl, bh, True)
    q1, q2, q3, q4 = al / bl, al / bh, ah / bl, ah / bh
    lo = fmin_s(fmin_s(q1, q2), fmin_s(q3, q4))
    hi = fmax_s(fmax_s(q1, q2), fmax_s(q3, q4))
    if abs(lo * hi) > 0:
        return r.step_down_scalar(lo), r.step_up_scalar(hi)
    return _div_each(al, ah, bl, bh, False)


@kernel
def _div_zero(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    # divisor containing 0 (bl <= 0 <= bh), dividend nonempty: the hull of the quotient set
    if bl == 0 and bh == 0:
        return _NAN, _NAN
    a_zero = al == 0 and ah == 0
    if a_zero:
        return 0.0, 0.0
    # a may touch zero: [0, 3] / [0, 2] = [0, inf], not the whole line
    a_pos = al >= 0
    a_neg = ah <= 0
    b_lo0 = bl == 0  # and bh > 0
    b_hi0 = bh == 0  # and bl < 0
    if a_pos and b_lo0:
        return r.div_scalar(al, bh, False, tight), _INF
    if a_neg and b_hi0:
        return r.div_scalar(ah, bl, False, tight), _INF
    if a_neg and b_lo0:
        return -_INF, r.div_scalar(ah, bh, True, tight)
    if a_pos and b_hi0:
        return -_INF, r.div_scalar(al, bl, True, tight)
    return -_INF, _INF


@kernel
def div_ii(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """``a / b``: the hull of ``{x / y : x in a, y in b, y != 0}``, rounded outward.

    Division by an interval containing 0 gives a half-line or the whole line, and by
    ``[0, 0]`` the empty set (IEEE 1788, set-based flavour).
    """
    if al != al or bl != bl:
        return _NAN, _NAN
    if bl <= 0 and bh >= 0:
        return _div_zero(al, ah, bl, bh, tight)
    return _div_nonzero(al, ah, bl, bh, tight)


@kernel
def recip_i(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``1 / x`` (:func:`div_ii` with the point dividend 1)."""
    return div_ii(1.0, 1.0, xl, xh, tight)


@kernel(inline=True)
def sqr_tight_main(xl: float, xh: float) -> tuple[float, float, bool]:
    """Tight-mode square of the regular entries, branch-free: ``(lo, hi, ok)``.

    ``mig**2`` and ``mag**2`` rounded with their exact errors; ``ok`` is false where an
    error-free square is not exact (a nonzero mignitude or the magnitude out of range).
    """
    m_lo = mig_i(xl, xh)
    m_hi = mag_i(xl, xh)
    p_lo = m_lo * m_lo
    p_hi = m_hi * m_hi
    e_lo = two_prod_err_s(m_lo, m_lo, p_lo)
    e_hi = two_prod_err_s(m_hi, m_hi, p_hi)
    lo = r.directed_scalar(p_lo, e_lo, True, False)
    ok_lo = (m_lo == 0) | (eft_ok_s(p_lo, m_lo, m_lo) & (e_lo - e_lo == 0))
    ok = ok_lo & eft_ok_s(p_hi, m_hi, m_hi) & (e_hi - e_hi == 0)
    return (lo if m_lo != 0 else 0.0), r.directed_scalar(p_hi, e_hi, True, True), ok


@kernel
def sqr_i(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``x**2``, tight: ``sqr([-1, 2]) = [0, 4]`` (not the product ``[-2, 4]``).

    Fast mode is branch-free (an empty operand gives NaN through every step).
    """
    if tight:
        lo, hi, ok = sqr_tight_main(xl, xh)
        if ok:
            return lo, hi
        if xl != xl:
            return _NAN, _NAN
        m_lo = mig_i(xl, xh)
        m_hi = mag_i(xl, xh)
        lo = r.mul_scalar(m_lo, m_lo, False, True)
        return (lo if lo > 0.0 else 0.0), r.mul_scalar(m_hi, m_hi, True, True)
    m_lo = mig_i(xl, xh)
    m_hi = mag_i(xl, xh)
    # a square is >= 0: its bounds step without sign tests; the square of an exact 0 is 0
    hi = 0.0 if m_hi == 0 else r.step_up_nonneg_scalar(m_hi * m_hi)
    return r.step_down_nonneg_scalar(m_lo * m_lo), hi


@kernel
def sqrt_i(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``sqrt(x)`` on ``x ∩ [0, inf]`` (empty where that is empty)."""
    if xl != xl or not xh >= 0:
        return _NAN, _NAN
    lo = xl if xl > 0.0 else 0.0
    return r.sqrt_scalar(lo, False, tight), r.sqrt_scalar(xh, True, tight)


@kernel
def _pow_pos(v: float, n: int, up: bool, tight: bool) -> float:
    # directed v**n for v >= 0 by binary powering, every product rounded
    result = 1.0
    base = v
    k = n
    while k:
        if k & 1:
            result = r.mul_scalar(result, base, up, tight)
        k >>= 1
        if k:
            base = r.mul_scalar(base, base, up, tight)
    return result


@kernel
def _pown_pos_i(xl: float, xh: float, n: int, tight: bool) -> tuple[float, float]:
    # x**n for n >= 2 and nonempty x
    if n % 2 == 0:
        lo = _pow_pos(mig_i(xl, xh), n, False, tight)
        return (lo if lo > 0.0 else 0.0), _pow_pos(mag_i(xl, xh), n, True, tight)
    # odd: monotone increasing; powers of |endpoint| with the sign put back
    if xl >= 0:
        lo = _pow_pos(xl, n, False, tight)
    else:
        lo = -_pow_pos(-xl, n, True, tight)
    if xh >= 0:
        hi = _pow_pos(xh, n, True, tight)
    else:
        hi = -_pow_pos(-xh, n, False, tight)
    return lo, hi


@kernel
def pown_i(xl: float, xh: float, n: int, tight: bool) -> tuple[float, float]:
    """``x**n`` for an integer ``n`` (IEEE 1788 ``pown``; ``pown([0, 0], -1)`` is empty).

    Negative ``n`` gives ``1 / x**|n|``.
    """
    if xl != xl:
        return _NAN, _NAN
    if n == 0:
        return 1.0, 1.0
    k = -n if n < 0 else n
    if k == 1:
        pl, ph = xl, xh
    else:
        pl, ph = _pown_pos_i(xl, xh, k, tight)
    if n < 0:
        return recip_i(pl, ph, tight)
    return pl, ph
