"""Compiled elementary functions and reverse operations of one interval (endpoint pairs).

Every function here is a numba kernel (:func:`premo.interval.jit.kernel`) on the two
endpoints of an interval, returning the ``(lo, hi)`` of the result; the empty interval is
``(nan, nan)``. They are the one implementation of :mod:`premo.interval.elementary` and
:mod:`premo.interval.reverse`, and are callable from other kernels (the chain, the
contractors) as well as from Python.

Technique (the same as the module docstring of :mod:`premo.interval.elementary`): the libm
value at an endpoint (glibc's, the one numba calls; its error is measured against Arb in
``tests/interval/test_libm_accuracy.py``) is widened by
:func:`~premo.interval.rounding.libm_down_scalar` /
:func:`~premo.interval.rounding.libm_up_scalar`. Monotone functions map endpoints; ``sin``
and ``cos`` also look for interior extrema with a margin far above the rounding error of the
test, so an extremum is never missed. Trigonometric arguments beyond
:data:`~premo.interval.rounding.TRIG_MAX_ARG` give ``[-1, 1]`` (the whole line for ``tan``).

The reverse operations take the rounding mode as the argument ``tight`` (a compiled kernel
cannot read :func:`premo.interval.rounding.get_rounding`); the forward elementary functions
do not depend on it.
"""

from __future__ import annotations

import math

from premo.interval import rounding as r
from premo.interval.jit import kernel
from premo.interval.scalar import div_ii, fmax_s, fmin_s, intersect_i, sqrt_i, sub_ii

__all__ = [
    "ACOS",
    "ASIN",
    "ATAN",
    "ATAN2",
    "COS",
    "EXP",
    "LOG",
    "SIN",
    "TAN",
    "acos_i",
    "asin_i",
    "atan_i",
    "cos_i",
    "cos_rev_i",
    "exp_i",
    "libm",
    "log_i",
    "mul_rev_i",
    "mul_rev_to_pair_i",
    "sin_i",
    "sin_rev_i",
    "sqr_rev_i",
    "tan_i",
]

NAN = math.nan
INF = math.inf
MAX = r.MAX
PI_LO = r.PI_LO
PI_HI = r.PI_HI
HALF_PI_LO = r.HALF_PI_LO
HALF_PI_HI = r.HALF_PI_HI
TRIG_MAX_ARG = r.TRIG_MAX_ARG
_TWO_PI = 2.0 * math.pi
_MARGIN = 8.0 * 2.0**-52
# the offsets of the extrema in periods (Python floats, as in elementary.py)
_SIN_MAX = 0.5 * math.pi / _TWO_PI
_SIN_MIN = -0.5 * math.pi / _TWO_PI
_COS_MAX = 0.0 / _TWO_PI
_COS_MIN = math.pi / _TWO_PI
_TAN_POLE = 0.5 * math.pi / math.pi


# ------------------------------------------------------------------ the libm calls
#: function numbers of :func:`libm` (and of the loops of :mod:`premo.interval.elementary`)
SIN, COS, TAN, EXP, LOG, ASIN, ACOS, ATAN, ATAN2 = range(9)


@kernel
def libm(op: int, x: float, y: float) -> float:
    """The libm value every kernel here widens: function ``op`` at ``x`` (``atan2(x, y)``).

    The one place the kernels call libm, so that ``tests/interval/test_libm_accuracy.py``
    measures exactly these values (numba lowers ``math.sin`` and the others to the C
    library's functions, glibc's on Linux, not to numpy's SIMD versions).
    """
    if op == SIN:
        return math.sin(x)
    if op == COS:
        return math.cos(x)
    if op == TAN:
        return math.tan(x)
    if op == EXP:
        return math.exp(x)
    if op == LOG:
        return math.log(x)
    if op == ASIN:
        return math.asin(x)
    if op == ACOS:
        return math.acos(x)
    if op == ATAN:
        return math.atan(x)
    return math.atan2(x, y)


# ------------------------------------------------------------------ small exact helpers
@kernel
def _min(x: float, y: float) -> float:
    """``np.minimum``: NaN propagates."""
    if x != x or y != y:
        return NAN
    return x if x <= y else y


@kernel
def _max(x: float, y: float) -> float:
    """``np.maximum``: NaN propagates."""
    if x != x or y != y:
        return NAN
    return x if x >= y else y


# ------------------------------------------------------------------ sin and cos
@kernel
def _grid_hit(u: float, v: float, mu: float, mv: float, shift: float) -> bool:
    """Whether ``[a, b]`` (``u = a / period``, ``v = b / period``, margins ``mu``, ``mv``)
    may contain a point ``(k + shift) * period``: never missed (NaN: never)."""
    return math.floor(v - shift + mv) >= math.ceil(u - shift - mu)


@kernel
def _sin_clamp(x: float, lo: float, hi: float) -> tuple[float, float]:
    # sin keeps the sign of its argument on (-pi, pi): clamp the libm margin to it, so that
    # [0, tiny] maps into what [0, larger] maps to (isotonicity at 0)
    if 0.0 <= x <= 3.0:
        lo = _max(lo, 0.0)
    if -3.0 <= x <= 0.0:
        hi = _min(hi, 0.0)
    return lo, hi


@kernel
def _trig_i(xl: float, xh: float, is_sin: bool) -> tuple[float, float]:
    """``sin`` (``is_sin``) or ``cos`` of ``[xl, xh]``."""
    if xl != xl:
        return NAN, NAN
    if abs(xl) > TRIG_MAX_ARG or abs(xh) > TRIG_MAX_ARG or xh - xl >= _TWO_PI:
        return -1.0, 1.0
    op = SIN if is_sin else COS
    fa = libm(op, xl, 0.0)
    fb = libm(op, xh, 0.0)
    ya_lo, ya_hi = r.libm_down_scalar(fa), r.libm_up_scalar(fa)
    yb_lo, yb_hi = r.libm_down_scalar(fb), r.libm_up_scalar(fb)
    # sin(0) = 0 and cos(0) = 1 exactly: an exact endpoint 0 needs no libm margin (a
    # subnormal margin there would send every later product down the slow exact path)
    f0 = 0.0 if is_sin else 1.0
    if xl == 0:
        ya_lo = ya_hi = f0
    if xh == 0:
        yb_lo = yb_hi = f0
    if is_sin:
        ya_lo, ya_hi = _sin_clamp(xl, ya_lo, ya_hi)
        yb_lo, yb_hi = _sin_clamp(xh, yb_lo, yb_hi)
    u = xl / _TWO_PI
    v = xh / _TWO_PI
    mu = (abs(u) + 1.0) * _MARGIN
    mv = (abs(v) + 1.0) * _MARGIN
    has_max = _grid_hit(u, v, mu, mv, _SIN_MAX if is_sin else _COS_MAX)
    has_min = _grid_hit(u, v, mu, mv, _SIN_MIN if is_sin else _COS_MIN)
    hi = 1.0 if has_max else _min(_max(ya_hi, yb_hi), 1.0)
    lo = -1.0 if has_min else _max(_min(ya_lo, yb_lo), -1.0)
    return lo, hi


@kernel
def sin_i(xl: float, xh: float) -> tuple[float, float]:
    """``sin([xl, xh])``: maxima at ``pi/2 + 2 k pi``, minima at ``-pi/2 + 2 k pi``.

    Parameters
    ----------
    xl, xh : float
        The endpoints (NaN: empty).

    Returns
    -------
    (lo, hi) : tuple of float
        An enclosure of the image, within ``[-1, 1]``.
    """
    return _trig_i(xl, xh, True)


@kernel
def cos_i(xl: float, xh: float) -> tuple[float, float]:
    """``cos([xl, xh])``: maxima at ``2 k pi``, minima at ``pi + 2 k pi``."""
    return _trig_i(xl, xh, False)


@kernel
def tan_i(xl: float, xh: float) -> tuple[float, float]:
    """``tan([xl, xh])``; the whole line if the interval may contain a pole."""
    if xl != xl:
        return NAN, NAN
    if not (abs(xl) <= TRIG_MAX_ARG and abs(xh) <= TRIG_MAX_ARG) or xh - xl >= math.pi:
        return -INF, INF
    u = xl / math.pi
    v = xh / math.pi
    mu = (abs(u) + 1.0) * _MARGIN
    mv = (abs(v) + 1.0) * _MARGIN
    if _grid_hit(u, v, mu, mv, _TAN_POLE):
        return -INF, INF
    return r.libm_down_scalar(libm(TAN, xl, 0.0)), r.libm_up_scalar(libm(TAN, xh, 0.0))


# ------------------------------------------------------------------ exp and log
@kernel
def exp_i(xl: float, xh: float) -> tuple[float, float]:
    """``exp([xl, xh])`` (increasing; the lower bound is at least 0)."""
    if xl != xl:
        return NAN, NAN
    lo = _max(r.libm_down_scalar(libm(EXP, xl, 0.0)), 0.0)
    # exp(+inf) and an overflow to inf are exact as upper bounds
    hi = INF if xh == INF else r.libm_up_scalar(libm(EXP, xh, 0.0))
    return lo, hi


@kernel
def log_i(xl: float, xh: float) -> tuple[float, float]:
    """``log`` of ``[xl, xh] ∩ [0, inf]``; ``log(0) = -inf``; empty where ``xh <= 0``."""
    if xl != xl or xh <= 0:
        return NAN, NAN
    lo = -INF if xl <= 0 else r.libm_down_scalar(libm(LOG, xl, 0.0))
    hi = INF if xh == INF else r.libm_up_scalar(libm(LOG, xh, 0.0))
    return lo, hi


# ------------------------------------------------------------------ inverse trigonometric
@kernel
def _clip_unit(x: float) -> float:
    return -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)


@kernel
def asin_i(xl: float, xh: float) -> tuple[float, float]:
    """``asin`` of ``[xl, xh] ∩ [-1, 1]`` (increasing)."""
    if xl != xl or xh < -1 or xl > 1:
        return NAN, NAN
    lo = _max(r.libm_down_scalar(libm(ASIN, _clip_unit(xl), 0.0)), -HALF_PI_HI)
    hi = _min(r.libm_up_scalar(libm(ASIN, _clip_unit(xh), 0.0)), HALF_PI_HI)
    return lo, hi


@kernel
def acos_i(xl: float, xh: float) -> tuple[float, float]:
    """``acos`` of ``[xl, xh] ∩ [-1, 1]`` (decreasing; ``acos(1) = 0`` exactly)."""
    if xl != xl or xh < -1 or xl > 1:
        return NAN, NAN
    hx = _clip_unit(xh)
    lo = 0.0 if hx == 1.0 else _max(r.libm_down_scalar(libm(ACOS, hx, 0.0)), 0.0)
    hi = _min(r.libm_up_scalar(libm(ACOS, _clip_unit(xl), 0.0)), PI_HI)
    return lo, hi


@kernel
def atan_i(xl: float, xh: float) -> tuple[float, float]:
    """``atan([xl, xh])`` (increasing, within ``[-pi/2, pi/2]`` enclosed)."""
    if xl != xl:
        return NAN, NAN
    lo = _max(r.libm_down_scalar(libm(ATAN, xl, 0.0)), -HALF_PI_HI)
    hi = _min(r.libm_up_scalar(libm(ATAN, xh, 0.0)), HALF_PI_HI)
    return lo, hi


# ------------------------------------------------------------------ reverse operations
@kernel
def sqr_rev_i(cl: float, ch: float, xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """Hull of ``{t in x : t**2 in c}``: the two square-root branches cut by ``x``.

    Parameters
    ----------
    cl, ch : float
        The output constraint ``c`` (only ``c ∩ [0, inf]`` matters).
    xl, xh : float
        The input domain ``x`` (``-inf, inf`` for the whole line).
    tight : bool
        The rounding mode of the square roots (``get_rounding() == "tight"``).

    Returns
    -------
    (lo, hi) : tuple of float
        The contracted ``x`` (NaN: empty).
    """
    rl, rh = sqrt_i(cl, ch, tight)  # the root of c ∩ [0, inf] (NaN: empty)
    pl, ph = intersect_i(rl, rh, xl, xh)
    nl, nh = intersect_i(-rh, -rl, xl, xh)
    return fmin_s(pl, nl), fmax_s(ph, nh)


@kernel
def _k_times_two_pi(k: float, up: bool, tight: bool) -> float:
    """``k * 2 pi`` rounded one way (``k`` an integer-valued float; ``2 pi`` enclosed)."""
    if up:
        return r.mul_scalar(k, 2.0 * PI_HI if k >= 0 else 2.0 * PI_LO, True, tight)
    return r.mul_scalar(k, 2.0 * PI_LO if k >= 0 else 2.0 * PI_HI, False, tight)


@kernel
def _periodic_rev(
    xl: float,
    xh: float,
    p1l: float,
    p1h: float,
    p2l: float,
    p2h: float,
    window_lo: float,
    tight: bool,
) -> tuple[float, float]:
    """Hull of ``x ∩ union_k (p + 2 k pi)`` over two pieces ``p`` of one period.

    The pieces lie in ``[window_lo, window_lo + 2 pi]`` (up to rounding); a NaN piece is
    empty. The preimage is 2 pi-periodic, so if it meets ``x`` it does so within one period
    of either end: the lower end is searched among the periods around ``xl`` and the upper
    end among those around ``xh``, one period wider than needed (the rounding of ``k``).
    An unbounded end is replaced by a stand-in two periods beyond the other one; where both
    are unbounded, or an end lies beyond :data:`~premo.interval.rounding.TRIG_MAX_ARG`,
    the result is ``x`` itself (sound). The caller handles empty and full preimages.
    """
    inf_lo = xl == -INF
    inf_hi = xh == INF
    if (
        (math.isfinite(xl) and abs(xl) > TRIG_MAX_ARG)
        or (math.isfinite(xh) and abs(xh) > TRIG_MAX_ARG)
        or (inf_lo and inf_hi)
    ):
        return xl, xh
    span = 4.0 * math.pi
    a = xh - span if inf_lo else xl
    b = xl + span if inf_hi else xh
    k_lo = math.floor((a - window_lo) / _TWO_PI)
    k_hi = math.floor((b - window_lo) / _TWO_PI)
    lo = INF
    hi = -INF
    for j in (-1.0, 0.0, 1.0, 2.0):
        # the periods around the lower end: the lowest point of a piece that meets x
        k = k_lo + j
        s_lo = _k_times_two_pi(k, False, tight)
        s_hi = _k_times_two_pi(k, True, tight)
        for pl, ph in ((p1l, p1h), (p2l, p2h)):
            q_lo = r.add_scalar(pl, s_lo, False, tight)
            q_hi = r.add_scalar(ph, s_hi, True, tight)
            if q_hi >= a and q_lo <= b:  # false for an empty piece (NaN)
                lo = _min(lo, _max(q_lo, a))
        # and around the upper end: the highest point
        k = k_hi - j
        s_lo = _k_times_two_pi(k, False, tight)
        s_hi = _k_times_two_pi(k, True, tight)
        for pl, ph in ((p1l, p1h), (p2l, p2h)):
            q_lo = r.add_scalar(pl, s_lo, False, tight)
            q_hi = r.add_scalar(ph, s_hi, True, tight)
            if q_hi >= a and q_lo <= b:
                hi = _max(hi, _min(q_hi, b))
    if not lo <= hi:
        return NAN, NAN
    return (xl if inf_lo else lo), (xh if inf_hi else hi)


@kernel
def sin_rev_i(cl: float, ch: float, xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """Hull of ``{t in x : sin(t) in c}`` (IEEE 1788 ``sinRev``).

    The preimage of ``c ∩ [-1, 1]`` is ``asin(c) + 2 k pi`` and ``pi - asin(c) + 2 k pi``;
    both branches are enclosed with outward rounding and cut by ``x``.

    Parameters
    ----------
    cl, ch : float
        The output constraint ``c``.
    xl, xh : float
        The input domain ``x`` (``-inf, inf`` for the whole line).
    tight : bool
        The rounding mode of the basic operations (``get_rounding() == "tight"``).

    Returns
    -------
    (lo, hi) : tuple of float
        The contracted ``x`` (NaN: empty).
    """
    ccl, cch = intersect_i(cl, ch, -1.0, 1.0)
    if ccl != ccl or xl != xl:
        return NAN, NAN
    if cl <= -1.0 and ch >= 1.0:
        return xl, xh
    al, ah = asin_i(ccl, cch)
    bl, bh = sub_ii(PI_LO, PI_HI, al, ah, tight)
    return _periodic_rev(xl, xh, al, ah, bl, bh, -0.5 * math.pi, tight)


@kernel
def cos_rev_i(cl: float, ch: float, xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """Hull of ``{t in x : cos(t) in c}``: branches ``+-acos(c) + 2 k pi`` (see
    :func:`sin_rev_i` for the arguments)."""
    ccl, cch = intersect_i(cl, ch, -1.0, 1.0)
    if ccl != ccl or xl != xl:
        return NAN, NAN
    if cl <= -1.0 and ch >= 1.0:
        return xl, xh
    al, ah = acos_i(ccl, cch)
    return _periodic_rev(xl, xh, al, ah, -ah, -al, -math.pi, tight)


# ------------------------------------------------------------------ multiplication
@kernel
def _plus_zero(v: float) -> float:
    # an infinite quotient bound is only reached as a limit: a -0.0 end is the zero 0.0
    return 0.0 if v == 0 else v


@kernel
def mul_rev_to_pair_i(
    bl: float, bh: float, cl: float, ch: float, tight: bool
) -> tuple[float, float, float, float]:
    """``{t : b' t = c' for some b' in b, c' in c}`` as two intervals (``mulRevToPair``).

    Returns
    -------
    (lo1, hi1, lo2, hi2) : tuple of float
        One interval and the empty set, or, when ``b`` has zero strictly inside and ``c``
        excludes zero, two half-lines in increasing order.
    """
    if bl != bl or cl != cl:
        return NAN, NAN, NAN, NAN
    lo2 = hi2 = NAN
    if not (bl <= 0 and bh >= 0):
        lo1, hi1 = div_ii(cl, ch, bl, bh, tight)
    elif cl <= 0 and ch >= 0:
        lo1, hi1 = -INF, INF
    elif bl == 0 and bh == 0:
        return NAN, NAN, NAN, NAN
    elif ch < 0:  # the bounds come from c's end nearest zero
        if bl == 0:
            lo1, hi1 = -INF, r.div_scalar(ch, bh, True, tight)
        elif bh == 0:
            lo1, hi1 = r.div_scalar(ch, bl, False, tight), INF
        else:
            lo1, hi1 = -INF, r.div_scalar(ch, bh, True, tight)
            lo2, hi2 = r.div_scalar(ch, bl, False, tight), INF
    elif bl == 0:  # c > 0
        lo1, hi1 = r.div_scalar(cl, bh, False, tight), INF
    elif bh == 0:
        lo1, hi1 = -INF, r.div_scalar(cl, bl, True, tight)
    else:
        lo1, hi1 = -INF, r.div_scalar(cl, bl, True, tight)
        lo2, hi2 = r.div_scalar(cl, bh, False, tight), INF
    return _plus_zero(lo1), _plus_zero(hi1), _plus_zero(lo2), _plus_zero(hi2)


@kernel
def mul_rev_i(
    cl: float, ch: float, al: float, ah: float, bl: float, bh: float, tight: bool
) -> tuple[float, float]:
    """The new enclosure of ``b`` given ``c = a * b``: the hull of
    ``{t in b : a' t = c' for some a' in a, c' in c}`` (IEEE ``mulRev(a, c, b)``).

    Parameters
    ----------
    cl, ch : float
        The product ``c``.
    al, ah : float
        The known factor ``a``.
    bl, bh : float
        The factor to contract (``-inf, inf`` for the whole line).
    tight : bool
        The rounding mode of the quotients.

    Returns
    -------
    (lo, hi) : tuple of float
        The contracted ``b`` (NaN: empty); tighter than ``b ∩ c / a`` when ``a``
        straddles zero and ``b`` lies on one side.
    """
    if not (al <= 0 and ah >= 0):
        # the common case of a contractor's product with a nonzero factor
        ql, qh = div_ii(cl, ch, al, ah, tight)
        return intersect_i(ql, qh, bl, bh)
    lo1, hi1, lo2, hi2 = mul_rev_to_pair_i(al, ah, cl, ch, tight)
    p1l, p1h = intersect_i(lo1, hi1, bl, bh)
    p2l, p2h = intersect_i(lo2, hi2, bl, bh)
    return fmin_s(p1l, p2l), fmax_s(p1h, p2h)
