"""Construction, numeric functions, set operations and predicates (IEEE 1788 9.2-9.3, 10.5.9).

Also the splitting of boxes used by refinement and set inversion: :func:`bisect` and
:func:`subdivide` (thesis eq. 3.13), vectorized over batches of boxes.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo.interval import rounding as r
from premo.interval.array import (
    Interval,
    IntervalLike,
    as_interval,
    endpoints,
    install_operators,
)

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]


def _where_bad(mask: Bool) -> str:
    idx = np.argwhere(mask)
    shown = ", ".join(str(tuple(int(i) for i in row)) if row.size else "()" for row in idx[:5])
    more = f" and {len(idx) - 5} more" if len(idx) > 5 else ""
    return f"at index {shown}{more}"


def interval(lo: ArrayLike, hi: ArrayLike | None = None) -> Interval:
    """Make an interval array from endpoints, checking them (IEEE 1788 ``numsToInterval``).

    Parameters
    ----------
    lo, hi : array_like
        Endpoints, broadcast together; ``hi`` defaults to ``lo`` (point intervals).

    Raises
    ------
    ValueError
        Naming the offending entries, if an endpoint is NaN, ``lo > hi``, ``lo = +inf`` or
        ``hi = -inf``.
    """
    # integers a float cannot hold are enclosed outward, not rounded to nearest
    lo_a = endpoints(lo, False)
    hi_a = endpoints(lo if hi is None else hi, True)
    lo_a, hi_a = np.broadcast_arrays(lo_a, hi_a)
    nan = np.isnan(lo_a) | np.isnan(hi_a)
    if nan.any():
        raise ValueError(f"interval endpoints must not be NaN ({_where_bad(nan)})")
    inverted = lo_a > hi_a
    if inverted.any():
        i = tuple(np.argwhere(inverted)[0])
        raise ValueError(
            f"interval lower endpoint exceeds upper endpoint ({_where_bad(inverted)}: "
            f"lo={float(lo_a[i])!r} > hi={float(hi_a[i])!r})"
        )
    bad = (lo_a == np.inf) | (hi_a == -np.inf)
    if bad.any():
        raise ValueError(
            f"interval lower endpoint +inf or upper endpoint -inf is not an interval "
            f"({_where_bad(bad)})"
        )
    return Interval(lo_a.copy(), hi_a.copy())


def empty(shape: int | tuple[int, ...] = ()) -> Interval:
    """Empty intervals of the given shape."""
    return Interval(np.full(shape, np.nan), np.full(shape, np.nan))


def entire(shape: int | tuple[int, ...] = ()) -> Interval:
    """Whole real lines ``[-inf, +inf]`` of the given shape."""
    return Interval(np.full(shape, -np.inf), np.full(shape, np.inf))


def hull_of_points(x: ArrayLike, axis: int | tuple[int, ...] | None = 0) -> Interval:
    """The smallest interval array containing the points ``x`` reduced along ``axis``.

    NaN points are ignored; an all-NaN slice gives an empty interval.
    """
    a = np.asarray(x, dtype=np.float64)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return Interval(np.nanmin(a, axis=axis), np.nanmax(a, axis=axis))


# ------------------------------------------------------------------ numeric functions
def inf(x: IntervalLike) -> Float:
    """Lower endpoints; ``+inf`` for empty entries."""
    return as_interval(x).inf


def sup(x: IntervalLike) -> Float:
    """Upper endpoints; ``-inf`` for empty entries."""
    return as_interval(x).sup


def mid(x: IntervalLike) -> Float:
    """Midpoints, rounded to nearest (IEEE 1788 ``mid``).

    0 for the whole line, ``-MAX`` / ``+MAX`` for half-lines, NaN if empty. For bounded
    entries the result is the float nearest the exact midpoint and lies in the interval.
    """
    a = as_interval(x)
    lo, hi = a.lo, a.hi
    with np.errstate(invalid="ignore", over="ignore"):
        # lo + hi is exact wherever halving could round (subnormal sums are exact), so the
        # halved sum is the correctly rounded midpoint unless the sum overflows; then the
        # halves are exact and their sum is correctly rounded
        m = 0.5 * (lo + hi)
        big = ~np.isfinite(m)
        if big.any():
            m = np.where(big, 0.5 * lo + 0.5 * hi, m)
            lo_inf = lo == -np.inf
            hi_inf = hi == np.inf
            m = np.where(lo_inf & hi_inf, 0.0, m)
            m = np.where(lo_inf & ~hi_inf, -r.MAX, m)
            m = np.where(hi_inf & ~lo_inf, r.MAX, m)
    return m


def rad(x: IntervalLike) -> Float:
    """Radii: the least float ``r`` with ``[mid(x) - r, mid(x) + r]`` containing ``x``.

    Rounded up in both rounding modes (IEEE 1788 ``rad``); NaN if empty.
    """
    a = as_interval(x)
    m = mid(a)
    with np.errstate(invalid="ignore"):
        return np.maximum(r.sub_up_tightest(m, a.lo), r.sub_up_tightest(a.hi, m))


def wid(x: IntervalLike) -> Float:
    """Widths ``hi - lo`` rounded up to the nearest float above, in both rounding modes.

    IEEE 1788 ``wid``; NaN if empty.
    """
    a = as_interval(x)
    with np.errstate(invalid="ignore"):
        return r.sub_up_tightest(a.hi, a.lo)


# ------------------------------------------------------------------ set operations
def intersection(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise intersection (empty where disjoint)."""
    a, b = as_interval(x), as_interval(y)
    lo = np.maximum(a.lo, b.lo)
    hi = np.minimum(a.hi, b.hi)
    bad = lo > hi
    return Interval(np.where(bad, np.nan, lo), np.where(bad, np.nan, hi))


def convex_hull(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise interval hull of the union."""
    a, b = as_interval(x), as_interval(y)
    return Interval(np.fmin(a.lo, b.lo), np.fmax(a.hi, b.hi))


def hull(x: IntervalLike, axis: int | tuple[int, ...] | None = 0) -> Interval:
    """Interval hull of the entries of ``x`` reduced along ``axis`` (empties ignored)."""
    a = as_interval(x)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return Interval(np.nanmin(a.lo, axis=axis), np.nanmax(a.hi, axis=axis))


# ------------------------------------------------------------------ predicates
def is_empty(x: IntervalLike) -> Bool:
    """True where the entry is the empty set."""
    return np.isnan(as_interval(x).lo)


def is_entire(x: IntervalLike) -> Bool:
    """True where the entry is the whole real line."""
    a = as_interval(x)
    return (a.lo == -np.inf) & (a.hi == np.inf)


def is_singleton(x: IntervalLike) -> Bool:
    """True where the entry is a single real number."""
    a = as_interval(x)
    return a.lo == a.hi


def subset(x: IntervalLike, y: IntervalLike) -> Bool:
    """True where ``x`` is a subset of ``y`` (the empty set is a subset of everything)."""
    a, b = as_interval(x), as_interval(y)
    return np.isnan(a.lo) | ((b.lo <= a.lo) & (a.hi <= b.hi))


def interior(x: IntervalLike, y: IntervalLike) -> Bool:
    """True where ``x`` lies in the topological interior of ``y``."""
    a, b = as_interval(x), as_interval(y)
    left = (b.lo < a.lo) | (b.lo == -np.inf)
    right = (a.hi < b.hi) | (b.hi == np.inf)
    return np.isnan(a.lo) | (left & right)


def disjoint(x: IntervalLike, y: IntervalLike) -> Bool:
    """True where ``x`` and ``y`` have no common point."""
    a, b = as_interval(x), as_interval(y)
    return np.isnan(a.lo) | np.isnan(b.lo) | (a.hi < b.lo) | (b.hi < a.lo)


def equal(x: IntervalLike, y: IntervalLike) -> Bool:
    """True where ``x`` and ``y`` are the same set."""
    a, b = as_interval(x), as_interval(y)
    both_empty = np.isnan(a.lo) & np.isnan(b.lo)
    return both_empty | ((a.lo == b.lo) & (a.hi == b.hi))


def contains(x: IntervalLike, point: ArrayLike) -> Bool:
    """True where the real number ``point`` lies in ``x`` (IEEE 1788 ``isMember``)."""
    a = as_interval(x)
    p = np.asarray(point, dtype=np.float64)
    return (a.lo <= p) & (p <= a.hi) & np.isfinite(p)


# ------------------------------------------------------------------ splitting boxes
def widest_component(x: IntervalLike) -> NDArray[np.intp]:
    """Index of the widest component along the last axis of a batch of boxes (..., n)."""
    w = wid(x)
    return np.argmax(np.where(np.isnan(w), -1.0, w), axis=-1)


def _split_points(lo: Float, hi: Float, k: int) -> Float:
    """``k + 1`` nondecreasing cut points from ``lo`` to ``hi`` (last axis new)."""
    t = np.arange(k + 1, dtype=np.float64) / k
    finite = np.isfinite(lo) & np.isfinite(hi)
    lo_f = np.where(finite, lo, 0.0)[..., None]
    hi_f = np.where(finite, hi, 0.0)[..., None]
    pts = lo_f * (1.0 - t) + hi_f * t
    pts[..., 0] = lo
    pts[..., -1] = hi
    # unbounded components are cut at their midpoint only
    if not finite.all():
        m = mid(Interval(lo, hi))[..., None]
        inner = np.broadcast_to(m, pts.shape)
        pts = np.where(finite[..., None], pts, inner)
        pts[..., 0] = lo
        pts[..., -1] = hi
    # rounding must not make the cuts go backwards, or the parts would not tile [lo, hi]
    return np.maximum.accumulate(np.minimum(pts, hi[..., None]), axis=-1)


def subdivide(x: IntervalLike, k: int, i: int | ArrayLike | None = None) -> Interval:
    """Split a batch of boxes into ``k`` equal parts along one component (thesis eq. 3.13).

    Parameters
    ----------
    x : Interval, shape (..., n)
        Boxes; the last axis holds the components.
    k : int
        Number of parts (>= 1).
    i : int or array of int, shape (...), optional
        Component to split, per box; the widest by default.

    Returns
    -------
    Interval, shape (..., k, n)
        The parts; their union is the box, and consecutive parts share a cut point.
    """
    if k < 1:
        raise ValueError(f"subdivide needs k >= 1 parts, got {k}")
    a = as_interval(x)
    if a.ndim == 0:
        a = a.reshape(1)
    comp = widest_component(a) if i is None else np.broadcast_to(np.asarray(i), a.shape[:-1])
    comp = np.asarray(comp, dtype=np.intp)
    sel_lo = np.take_along_axis(a.lo, comp[..., None], axis=-1)[..., 0]
    sel_hi = np.take_along_axis(a.hi, comp[..., None], axis=-1)[..., 0]
    pts = _split_points(sel_lo, sel_hi, k)  # (..., k+1)
    out_lo = np.repeat(a.lo[..., None, :], k, axis=-2)
    out_hi = np.repeat(a.hi[..., None, :], k, axis=-2)
    onehot = np.arange(a.shape[-1]) == comp[..., None]  # (..., n)
    onehot = np.broadcast_to(onehot[..., None, :], out_lo.shape)
    out_lo = np.where(onehot, pts[..., :-1, None], out_lo)
    out_hi = np.where(onehot, pts[..., 1:, None], out_hi)
    return Interval(out_lo, out_hi)


def bisect(x: IntervalLike, i: int | ArrayLike | None = None) -> tuple[Interval, Interval]:
    """Split a batch of boxes (..., n) in two along component ``i`` (the widest by default).

    Returns
    -------
    left, right : Interval, shape (..., n)
        The halves; ``left.hi[i] == right.lo[i]`` is the cut point.
    """
    parts = subdivide(x, 2, i)
    return parts[..., 0, :], parts[..., 1, :]


def volume(x: IntervalLike) -> Float:
    """Volume of boxes (..., n): the product of the widths, rounded up."""
    w = wid(x)
    v = w[..., 0]
    for j in range(1, w.shape[-1]):
        v = r.mul_up(v, w[..., j])
    return v


install_operators(mid=mid, rad=rad, wid=wid)
