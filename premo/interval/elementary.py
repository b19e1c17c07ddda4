"""Elementary functions of intervals (IEEE 1788 section 9.1): exp log sin cos tan asin acos
atan atan2.

Endpoint values come from numpy's libm and are widened by
:func:`premo.interval.rounding.libm_down` / :func:`~premo.interval.rounding.libm_up`.
Monotone functions map endpoints; ``sin`` and ``cos`` also find the interior extrema: the
test "does the interval contain a point ``pi/2 + 2 k pi``" is made with a margin, so an
extremum is never missed (near an extremum the function is flat, so a false positive costs
nothing measurable). Trigonometric arguments beyond
:data:`~premo.interval.rounding.TRIG_MAX_ARG` give the safe enclosure ``[-1, 1]``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.array import Interval, IntervalLike, as_interval

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

_TWO_PI = 2.0 * np.pi
_EPS = 2.0**-52
_MARGIN = 8.0 * _EPS


def _restore_empty(lo: Float, hi: Float, empty: Bool) -> Interval:
    if empty.any():
        lo = np.where(empty, np.nan, lo)
        hi = np.where(empty, np.nan, hi)
    return Interval(lo, hi)


def _grid_coordinates(a: Float, b: Float, period: float) -> tuple[Float, Float, Float, Float]:
    """``u = a / period``, ``v = b / period`` and margins above their rounding errors."""
    u = a / period
    v = b / period
    margin_u = np.abs(u)
    margin_u += 1.0
    margin_u *= _MARGIN
    margin_v = np.abs(v)
    margin_v += 1.0
    margin_v *= _MARGIN
    return u, v, margin_u, margin_v


def _has_grid_point(coords: tuple[Float, Float, Float, Float], shift: float) -> NDArray[np.bool_]:
    """Whether ``[a, b]`` may contain a point ``(k + shift) * period`` (k integer).

    Decided on ``u - shift`` and ``v - shift`` (see :func:`_grid_coordinates`) with a
    margin of ``8 eps (|u| + 1)``, far above the rounding error of those expressions
    (``|shift| <= 1/2``), so a contained point is always reported (NaN: never).
    """
    u, v, mu, mv = coords
    return np.floor(v - shift + mv) >= np.ceil(u - shift - mu)


def _contains_grid_point(a: Float, b: Float, period: float, offset: float) -> Bool:
    """Whether ``[a, b]`` may contain a point ``offset + k * period`` (k integer)."""
    return _has_grid_point(_grid_coordinates(a, b, period), offset / period)


def _trig(x: IntervalLike, f: np.ufunc, max_offset: float, min_offset: float) -> Interval:
    a = as_interval(x)
    if a.size == 1:
        lo, hi = _trig_scalar(float(a.lo.flat[0]), float(a.hi.flat[0]), f, max_offset, min_offset)
        return Interval(np.full(a.shape, lo), np.full(a.shape, hi))
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        lo, hi = r.blockwise(
            lambda lo_x, hi_x: _trig_kernel(lo_x, hi_x, f, max_offset, min_offset), a.lo, a.hi
        )
    return Interval(lo, hi)


def _trig_scalar(
    lo_x: float, hi_x: float, f: np.ufunc, max_offset: float, min_offset: float
) -> tuple[float, float]:
    """:func:`_trig_kernel` on one interval in Python floats: the same operations in the
    same order (so the same bits), an order of magnitude less overhead."""
    if lo_x != lo_x:
        return math.nan, math.nan
    if abs(lo_x) > r.TRIG_MAX_ARG or abs(hi_x) > r.TRIG_MAX_ARG or hi_x - lo_x >= _TWO_PI:
        return -1.0, 1.0
    ya_lo, ya_hi = r.libm_bounds_scalar(float(f(lo_x)))
    yb_lo, yb_hi = r.libm_bounds_scalar(float(f(hi_x)))
    # sin(0) = 0 and cos(0) = 1 exactly: an exact endpoint 0 needs no libm margin
    if lo_x == 0:
        ya_lo = ya_hi = float(f(0.0))
    if hi_x == 0:
        yb_lo = yb_hi = float(f(0.0))
    if f is np.sin:
        # sin keeps the sign of its argument on (-pi, pi): clamp the libm margin to it
        ya_lo, ya_hi = _sin_sign_clamp_scalar(lo_x, ya_lo, ya_hi)
        yb_lo, yb_hi = _sin_sign_clamp_scalar(hi_x, yb_lo, yb_hi)
    u, v = lo_x / _TWO_PI, hi_x / _TWO_PI
    mu, mv = (abs(u) + 1.0) * _MARGIN, (abs(v) + 1.0) * _MARGIN
    s_max, s_min = max_offset / _TWO_PI, min_offset / _TWO_PI
    has_max = math.floor(v - s_max + mv) >= math.ceil(u - s_max - mu)
    has_min = math.floor(v - s_min + mv) >= math.ceil(u - s_min - mu)
    hi = 1.0 if has_max else min(max(ya_hi, yb_hi), 1.0)
    lo = -1.0 if has_min else max(min(ya_lo, yb_lo), -1.0)
    return lo, hi


def _sin_sign_clamp_scalar(x: float, lo: float, hi: float) -> tuple[float, float]:
    if 0.0 <= x <= 3.0:
        lo = max(lo, 0.0)
    if -3.0 <= x <= 0.0:
        hi = min(hi, 0.0)
    return lo, hi


def _sin_sign_clamp(x: Float, lo: Float, hi: Float) -> tuple[Float, Float]:
    lo = np.where((x >= 0.0) & (x <= 3.0), np.maximum(lo, 0.0), lo)
    hi = np.where((x <= 0.0) & (x >= -3.0), np.minimum(hi, 0.0), hi)
    return lo, hi


def _trig_kernel(
    lo_x: Float, hi_x: Float, f: np.ufunc, max_offset: float, min_offset: float
) -> tuple[Float, Float]:
    # empty entries (NaN) compare false here and come out as NaN bounds
    full = (np.abs(lo_x) > r.TRIG_MAX_ARG) | (np.abs(hi_x) > r.TRIG_MAX_ARG)
    full |= (hi_x - lo_x) >= _TWO_PI
    some_full = r.any_true(full)
    if some_full:
        lo_x = np.where(full, 0.0, lo_x)
        hi_x = np.where(full, 0.0, hi_x)
    ya_lo, ya_hi = r.libm_bounds(f(lo_x))
    yb_lo, yb_hi = r.libm_bounds(f(hi_x))
    # sin(0) = 0 and cos(0) = 1 exactly: an exact endpoint 0 needs no libm margin (and a
    # subnormal margin there would make every later product take the slow exact path)
    za, zb = lo_x == 0, hi_x == 0
    if r.any_true(za) or r.any_true(zb):
        f0 = float(f(0.0))
        ya_lo, ya_hi = np.where(za, f0, ya_lo), np.where(za, f0, ya_hi)
        yb_lo, yb_hi = np.where(zb, f0, yb_lo), np.where(zb, f0, yb_hi)
    if f is np.sin:
        # sin keeps the sign of its argument on (-pi, pi): clamp the libm margin to it, so
        # that [0, tiny] maps to a subset of what [0, larger] maps to (isotonicity at 0)
        ya_lo, ya_hi = _sin_sign_clamp(lo_x, ya_lo, ya_hi)
        yb_lo, yb_hi = _sin_sign_clamp(hi_x, yb_lo, yb_hi)
    coords = _grid_coordinates(lo_x, hi_x, _TWO_PI)
    has_max = _has_grid_point(coords, max_offset / _TWO_PI)
    has_min = _has_grid_point(coords, min_offset / _TWO_PI)
    hi = np.where(has_max, 1.0, np.minimum(np.maximum(ya_hi, yb_hi), 1.0))
    lo = np.where(has_min, -1.0, np.maximum(np.minimum(ya_lo, yb_lo), -1.0))
    if some_full:
        hi = np.where(full, 1.0, hi)
        lo = np.where(full, -1.0, lo)
    return lo, hi


def sin(x: IntervalLike) -> Interval:
    """``sin(x)``, with the maxima at ``pi/2 + 2 k pi`` and minima at ``-pi/2 + 2 k pi``."""
    return _trig(x, np.sin, 0.5 * np.pi, -0.5 * np.pi)


def cos(x: IntervalLike) -> Interval:
    """``cos(x)``, with the maxima at ``2 k pi`` and minima at ``pi + 2 k pi``."""
    return _trig(x, np.cos, 0.0, np.pi)


def tan(x: IntervalLike) -> Interval:
    """``tan(x)``; the whole line if ``x`` may contain a pole ``pi/2 + k pi``."""
    a = as_interval(x)
    empty = np.isnan(a.lo)
    with np.errstate(invalid="ignore"):
        full = ~((np.abs(a.lo) <= r.TRIG_MAX_ARG) & (np.abs(a.hi) <= r.TRIG_MAX_ARG))
        full |= (a.hi - a.lo) >= np.pi
        la = np.where(full | empty, 0.0, a.lo)
        hb = np.where(full | empty, 0.0, a.hi)
        full |= _contains_grid_point(la, hb, np.pi, 0.5 * np.pi)
        lo = r.libm_down(np.tan(la))
        hi = r.libm_up(np.tan(hb))
    lo = np.where(full, -np.inf, lo)
    hi = np.where(full, np.inf, hi)
    return _restore_empty(lo, hi, empty)


def exp(x: IntervalLike) -> Interval:
    """``exp(x)`` (monotone; the lower bound is at least 0)."""
    a = as_interval(x)
    with np.errstate(over="ignore", invalid="ignore"):
        lo = np.maximum(r.libm_down(np.exp(a.lo)), 0.0)
        hi = r.libm_up(np.exp(a.hi))
    # exp(+inf) and overflow to inf are exact as an upper bound; exp(-inf) = 0 exactly
    hi = np.where(a.hi == np.inf, np.inf, hi)
    return _restore_empty(lo, hi, np.isnan(a.lo))


def log(x: IntervalLike) -> Interval:
    """``log(x)`` on ``x ∩ [0, inf]``; ``log(0) = -inf``; empty where ``x <= 0`` entirely."""
    a = as_interval(x)
    empty = np.isnan(a.lo) | (a.hi <= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        lo_x = np.maximum(a.lo, 0.0)
        lo = r.libm_down(np.log(lo_x))
        hi = r.libm_up(np.log(np.where(empty, 1.0, a.hi)))
    lo = np.where(lo_x == 0, -np.inf, lo)
    hi = np.where(a.hi == np.inf, np.inf, hi)
    return _restore_empty(lo, hi, empty)


def asin(x: IntervalLike) -> Interval:
    """``asin(x)`` on ``x ∩ [-1, 1]`` (increasing)."""
    a = as_interval(x)
    empty = np.isnan(a.lo) | (a.hi < -1) | (a.lo > 1)
    with np.errstate(invalid="ignore"):
        lo_x = np.clip(a.lo, -1.0, 1.0)
        hi_x = np.clip(a.hi, -1.0, 1.0)
        lo = np.maximum(r.libm_down(np.arcsin(lo_x)), -r.HALF_PI_HI)
        hi = np.minimum(r.libm_up(np.arcsin(hi_x)), r.HALF_PI_HI)
    return _restore_empty(lo, hi, empty)


def acos(x: IntervalLike) -> Interval:
    """``acos(x)`` on ``x ∩ [-1, 1]`` (decreasing)."""
    a = as_interval(x)
    empty = np.isnan(a.lo) | (a.hi < -1) | (a.lo > 1)
    with np.errstate(invalid="ignore"):
        lo_x = np.clip(a.lo, -1.0, 1.0)
        hi_x = np.clip(a.hi, -1.0, 1.0)
        lo = np.maximum(r.libm_down(np.arccos(hi_x)), 0.0)
        hi = np.minimum(r.libm_up(np.arccos(lo_x)), r.PI_HI)
    lo = np.where(hi_x == 1.0, 0.0, lo)
    return _restore_empty(lo, hi, empty)


def atan(x: IntervalLike) -> Interval:
    """``atan(x)`` (increasing, within ``(-pi/2, pi/2)``)."""
    a = as_interval(x)
    with np.errstate(invalid="ignore"):
        lo = np.maximum(r.libm_down(np.arctan(a.lo)), -r.HALF_PI_HI)
        hi = np.minimum(r.libm_up(np.arctan(a.hi)), r.HALF_PI_HI)
    return _restore_empty(lo, hi, np.isnan(a.lo))


def atan2(y: IntervalLike, x: IntervalLike) -> Interval:
    """``atan2(y, x)``: the hull of the angles of the points of the box ``y x x``.

    Values lie in ``[-pi, pi]``; ``atan2(0, 0)`` is undefined, so ``[0, 0] x [0, 0]`` is
    empty. A box that meets the negative real axis (the branch cut) gives ``[-pi, pi]``.
    """
    yi, xi = as_interval(y), as_interval(x)
    shape = np.broadcast_shapes(yi.shape, xi.shape)
    ylo = np.broadcast_to(yi.lo, shape)
    yhi = np.broadcast_to(yi.hi, shape)
    xlo = np.broadcast_to(xi.lo, shape)
    xhi = np.broadcast_to(xi.hi, shape)
    empty = np.isnan(ylo) | np.isnan(xlo) | ((ylo == 0) & (yhi == 0) & (xlo == 0) & (xhi == 0))
    with np.errstate(invalid="ignore"):
        # the angle is monotone on each quadrant: the extreme angles of the box are at
        # its corners, unless the box meets the branch cut or contains the origin
        corners = [_corner_angle(yy, xx) for yy in (ylo, yhi) for xx in (xlo, xhi)]
        c_lo = np.minimum(
            np.minimum(corners[0][0], corners[1][0]), np.minimum(corners[2][0], corners[3][0])
        )
        c_hi = np.maximum(
            np.maximum(corners[0][1], corners[1][1]), np.maximum(corners[2][1], corners[3][1])
        )
        lo = np.maximum(c_lo, -r.PI_HI)
        hi = np.minimum(c_hi, r.PI_HI)
        # y straddles 0 strictly with x reaching negative values: the cut is crossed
        cut = (ylo < 0) & (yhi >= 0) & (xlo < 0)
        # box touches y = 0 from above or below on the negative x side: angle pi (or -pi
        # when y < 0 reaches 0 from below: atan2(-0.0, x<0) is -pi but y = 0 gives pi)
        touch_top = (ylo == 0) & (yhi > 0) & (xlo < 0)
        touch_bottom = (yhi == 0) & (ylo < 0) & (xlo < 0)
        zero_y_neg_x = (ylo == 0) & (yhi == 0) & (xlo < 0)
        origin = (ylo <= 0) & (yhi >= 0) & (xlo <= 0) & (xhi >= 0)
    hi = np.where(touch_top | zero_y_neg_x, r.PI_HI, hi)
    lo = np.where(touch_bottom, -r.PI_HI, lo)
    hi = np.where(touch_bottom, r.PI_HI, hi)  # the point y = 0, x < 0 itself has angle pi
    lo = np.where(cut, -r.PI_HI, lo)
    hi = np.where(cut, r.PI_HI, hi)
    # a box containing the origin: every angle near it is reached from the quadrants met
    o_lo, o_hi = _atan2_origin(ylo, yhi, xlo, xhi)
    lo = np.where(origin & ~cut, o_lo, lo)
    hi = np.where(origin & ~cut, o_hi, hi)
    # the quadrants met bound the angles; intersecting with them keeps widened libm values
    # from poking past pi/2 or 0 (which also keeps the result isotone)
    right, upper = xlo >= 0, ylo >= 0
    lo = np.where(right, np.maximum(lo, -r.HALF_PI_HI), lo)
    hi = np.where(right, np.minimum(hi, r.HALF_PI_HI), hi)
    lo = np.where(upper, np.maximum(lo, 0.0), lo)
    left_upper = (xhi <= 0) & (ylo > 0) | (xhi < 0) & (ylo >= 0)
    lo = np.where(left_upper, np.maximum(lo, r.HALF_PI_LO), lo)
    hi = np.where((xhi <= 0) & (yhi < 0), np.minimum(hi, -r.HALF_PI_LO), hi)
    hi = np.where((yhi < 0) | (yhi <= 0) & right, np.minimum(hi, 0.0), hi)
    return _restore_empty(lo, hi, empty)


def _corner_angle(yy: Float, xx: Float) -> tuple[Float, Float]:
    """Enclosure of the angle of the point ``(xx, yy)``; a zero ``yy`` of either sign is 0.

    Points on the axes have the exact angles 0, pi/2, pi, -pi/2: they get the tightest
    enclosures of those constants (libm's value widened would be looser, and
    ``arctan2(-0.0, x < 0) = -pi`` is the angle of no point of an interval box).
    """
    c = np.arctan2(yy, xx)
    lo, hi = r.libm_down(c), r.libm_up(c)
    on_x = yy == 0
    on_y = (xx == 0) & ~on_x
    if on_x.any() or on_y.any():
        left = xx < 0
        lo = np.where(on_x, np.where(left, r.PI_LO, 0.0), lo)
        hi = np.where(on_x, np.where(left, r.PI_HI, 0.0), hi)
        up = yy > 0
        lo = np.where(on_y, np.where(up, r.HALF_PI_LO, -r.HALF_PI_HI), lo)
        hi = np.where(on_y, np.where(up, r.HALF_PI_HI, -r.HALF_PI_LO), hi)
    return lo, hi


def _atan2_origin(ylo: Float, yhi: Float, xlo: Float, xhi: Float) -> tuple[Float, Float]:
    """Angle hull for boxes containing the origin (but not crossing the branch cut)."""
    # cases (y >= 0 half-plane or y <= 0), touching the origin
    upper = ylo >= 0
    lower = yhi <= 0
    x_left = xlo < 0
    x_right = xhi > 0
    y_up = yhi > 0
    y_down = ylo < 0
    pi_lo, pi_hi = -r.PI_HI, r.PI_HI
    hp_lo, hp_hi = -r.HALF_PI_HI, r.HALF_PI_HI
    hp_lo_pos = r.HALF_PI_LO  # below pi/2
    # upper half-plane boxes: angles from 0 (if x > 0 side) or pi/2 up to pi (if x < 0)
    u_lo = np.where(x_right, 0.0, np.where(y_up, hp_lo_pos, r.PI_LO))
    u_hi = np.where(x_left, pi_hi, np.where(y_up, hp_hi, 0.0))
    # lower half-plane: from -pi (if x < 0) or -pi/2 up to 0 (if x > 0) or -pi/2
    l_lo = np.where(x_left, pi_lo, np.where(y_down, hp_lo, 0.0))
    l_hi = np.where(x_right, 0.0, np.where(y_down, -hp_lo_pos, pi_hi))
    both = ~upper & ~lower  # y straddles 0 with x >= 0 only (x < 0 is the cut case)
    lo = np.where(upper, u_lo, np.where(lower, l_lo, hp_lo))
    hi = np.where(upper, u_hi, np.where(lower, l_hi, hp_hi))
    lo = np.where(both & ~x_right, hp_lo, lo)
    hi = np.where(both & ~x_right, hp_hi, hi)
    # a lower box [ylo, 0] x [xlo<0, ...]: y = 0 with x < 0 has angle +pi
    hi = np.where(lower & x_left & (yhi == 0), pi_hi, hi)
    return lo, hi
