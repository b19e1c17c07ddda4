"""Interval arithmetic: IEEE 1788 section 9.1 basic operations on :class:`Interval` arrays.

Each function takes intervals or numbers (exact point intervals), broadcasts like numpy and
returns an :class:`Interval` that contains the exact set image ``{f(x, y) : x in X, y in Y}``
(the hull of it, for bare intervals). Empty inputs give empty outputs.

One implementation: every operation is a compiled operation on endpoint pairs of
:mod:`premo.interval.scalar` (which rounds through :mod:`premo.interval.rounding` only),
run by a compiled loop of :mod:`premo.interval.loops` over the broadcast endpoint arrays,
or called once for two 0-d operands. A batch therefore gives the bits of its members.

The 0-d path is lean, since a single operation should cost about a microsecond: the
operands' floats are read without numpy (:func:`premo.interval.array.float_pair`), the
compiled function is called through its entry point for float arguments (skipping
numba's type dispatch) and the result is an interval of two floats.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from premo.interval import loops as lp
from premo.interval import rounding as r
from premo.interval import scalar as sc
from premo.interval.array import (
    Interval,
    IntervalLike,
    as_interval,
    float_pair,
    from_arrays,
    from_floats,
    install_operators,
)

Float = NDArray[np.float64]


class _Compiled:
    """A compiled scalar function, called through its entry point once it is compiled.

    ``call`` is first a function that compiles (or loads from the cache) the signature of
    the arguments it gets, then the compiled entry point for that signature: numba's
    dispatcher would otherwise resolve the argument types on every call, which costs
    more than the operation.
    """

    __slots__ = ("call", "dispatcher")

    def __init__(self, dispatcher: Any) -> None:
        self.dispatcher = dispatcher
        self.call: Callable[..., Any] = self._first

    def _first(self, *args: Any) -> Any:
        d = self.dispatcher
        result = d(*args)
        cres = d.overloads.get(tuple(numba.typeof(a) for a in args))
        if cres is not None:
            self.call = cres.entry_point
        return result


_ADD, _SUB, _MUL, _DIV = (_Compiled(f) for f in (sc.add_ii, sc.sub_ii, sc.mul_ii, sc.div_ii))
_SQR, _SQRT, _RECIP = (_Compiled(f) for f in (sc.sqr_i, sc.sqrt_i, sc.recip_i))


def _tight() -> bool:
    return r.get_rounding() == "tight"


def _flat(*ivs: Interval) -> tuple[tuple[int, ...], list[Float]]:
    """The broadcast shape and every endpoint array broadcast to it, flat and contiguous."""
    shape = ivs[0].shape
    if any(v.shape != shape for v in ivs[1:]):
        shape = np.broadcast_shapes(*(v.shape for v in ivs))
    out = []
    for v in ivs:
        for e in (v.lo, v.hi):
            # ravel is a view of a contiguous array and a copy of a broadcast one
            out.append(np.ravel(e if e.shape == shape else np.broadcast_to(e, shape)))
    return shape, out


def _outputs(shape: tuple[int, ...]) -> tuple[Float, Float]:
    # one allocation for both endpoint arrays (large ones cost page faults, not copies)
    both = np.empty((2, *shape))
    return both[0, ...], both[1, ...]  # views, also for shape () (both[0] is a copy there)


def _binary(x: IntervalLike, y: IntervalLike, one: _Compiled, loop: Any) -> Interval:
    """``x op y`` by ``one`` on two 0-d operands, else by ``loop`` over the arrays."""
    if type(x) is Interval and type(y) is Interval:
        al, bl = x._lo, y._lo
        if type(al) is float and type(bl) is float:  # two intervals of floats: the leanest
            lo, hi = one.call(al, x._hi, bl, y._hi, r.get_rounding() == "tight")
            return from_floats(lo, hi)
    p = float_pair(x)
    if p is not None:
        q = float_pair(y)
        if q is not None:
            lo, hi = one.call(p[0], p[1], q[0], q[1], r.get_rounding() == "tight")
            return from_floats(lo, hi)
    shape, (al, ah, bl, bh) = _flat(as_interval(x), as_interval(y))
    lo, hi = _outputs(shape)
    loop(al, ah, bl, bh, lo.reshape(-1), hi.reshape(-1), _tight())
    return from_arrays(lo, hi)


def _coded(op: int, x: IntervalLike, y: IntervalLike) -> Interval:
    """``op(x, y)`` by :func:`premo.interval.loops.binary_loop`."""
    shape, (al, ah, bl, bh) = _flat(as_interval(x), as_interval(y))
    lo, hi = _outputs(shape)
    lp.binary_loop(op, al, ah, bl, bh, lo.reshape(-1), hi.reshape(-1), _tight())
    return from_arrays(lo, hi)


def _unary(x: IntervalLike, one: _Compiled | None, op: int) -> Interval:
    """``op(x)`` by ``one`` on a 0-d operand, else by the unary loop."""
    if one is not None:
        p = float_pair(x)
        if p is not None:
            return from_floats(*one.call(p[0], p[1], r.get_rounding() == "tight"))
    shape, (xl, xh) = _flat(as_interval(x))
    lo, hi = _outputs(shape)
    lp.unary_loop(op, xl, xh, lo.reshape(-1), hi.reshape(-1), _tight())
    return from_arrays(lo, hi)


def neg(x: IntervalLike) -> Interval:
    """``-x`` (exact)."""
    return -as_interval(x)


def pos(x: IntervalLike) -> Interval:
    """``+x`` (identity)."""
    return as_interval(x)


def add(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x + y``: ``[x.lo + y.lo, x.hi + y.hi]`` rounded outward."""
    return _binary(x, y, _ADD, lp.add_loop)


def sub(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x - y``: ``[x.lo - y.hi, x.hi - y.lo]`` rounded outward."""
    return _binary(x, y, _SUB, lp.sub_loop)


def mul(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x * y``: the hull of the endpoint products, rounded outward.

    ``0 * inf`` counts as 0, so ``[0, 0] * entire = [0, 0]`` as IEEE 1788 requires.

    In ``"fast"`` mode the four products are formed in round-to-nearest and only their
    minimum and maximum are rounded: rounding to nearest is monotone, so the computed
    minimum is the rounded exact minimum, and one step down from it bounds the exact one.
    In ``"tight"`` mode the extreme products are rounded with their exact errors. Entries
    where a bound is 0 or NaN (exact zeros, underflow, ``0 * inf``, empty factors) are
    redone product by product (:func:`premo.interval.scalar.mul_ii`).
    """
    return _binary(x, y, _MUL, lp.mul_loop)


def div(x: IntervalLike, y: IntervalLike) -> Interval:
    """``x / y``: the hull of ``{a / b : a in x, b in y, b != 0}``.

    Division by an interval containing zero gives a half-line or the whole line, and by
    ``[0, 0]`` the empty set (IEEE 1788, set-based flavour).
    """
    p = float_pair(x)
    if p is not None:
        q = float_pair(y)
        if q is not None:
            return from_floats(*_DIV.call(p[0], p[1], q[0], q[1], _tight()))
    return _coded(lp.DIV, x, y)


def recip(x: IntervalLike) -> Interval:
    """``1 / x``."""
    return _unary(x, _RECIP, lp.RECIP)


def sqr(x: IntervalLike) -> Interval:
    """``x**2``, tight: ``sqr([-1, 2]) = [0, 4]`` (not the product ``[-2, 4]``)."""
    p = float_pair(x)
    if p is not None:
        return from_floats(*_SQR.call(p[0], p[1], _tight()))
    shape, (xl, xh) = _flat(as_interval(x))
    lo, hi = _outputs(shape)
    lp.sqr_loop(xl, xh, lo.reshape(-1), hi.reshape(-1), _tight())
    return from_arrays(lo, hi)


def sqrt(x: IntervalLike) -> Interval:
    """``sqrt(x)`` on ``x ∩ [0, inf]`` (empty where that is empty)."""
    return _unary(x, _SQRT, lp.SQRT)


def pown(x: IntervalLike, n: int) -> Interval:
    """``x**n`` for an integer ``n``: tight even and odd powers, ``x**0 = [1, 1]``.

    Negative ``n`` gives ``1 / x**|n|`` (IEEE 1788 ``pown``; ``pown([0, 0], -1)`` is empty).
    """
    shape, (xl, xh) = _flat(as_interval(x))
    lo, hi = _outputs(shape)
    lp.pown_loop(xl, xh, int(n), lo.reshape(-1), hi.reshape(-1), _tight())
    return from_arrays(lo, hi)


def _numeric(res: Float) -> Float:
    # a 0-d result as a numpy scalar, as numpy's own elementwise functions give it
    return res if res.ndim else res[()]


def mag(x: IntervalLike) -> Float:
    """Magnitude ``max |x|`` (exact; NaN for empty)."""
    return _numeric(abs(x).hi)


def mig(x: IntervalLike) -> Float:
    """Mignitude ``min |x|`` (exact; 0 when ``x`` contains zero; NaN for empty)."""
    return _numeric(abs(x).lo)


def abs(x: IntervalLike) -> Interval:
    """``|x|`` (exact)."""
    return _unary(x, None, lp.ABS)


def min(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise ``min(x, y)`` (exact)."""
    return _coded(lp.MIN, x, y)


def max(x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise ``max(x, y)`` (exact)."""
    return _coded(lp.MAX, x, y)


def fma(x: IntervalLike, y: IntervalLike, z: IntervalLike) -> Interval:
    """``x * y + z`` (two roundings; an enclosure, not the tightest)."""
    return add(mul(x, y), z)


def sum(x: IntervalLike, axis: int = -1) -> Interval:
    """Sum along ``axis``, every partial sum rounded outward."""
    a = as_interval(x)
    lo = np.moveaxis(a.lo, axis, 0)
    hi = np.moveaxis(a.hi, axis, 0)
    k, rest = lo.shape[0], lo.shape[1:]
    if k == 0:
        return Interval(np.zeros(rest), np.zeros(rest))
    out_lo, out_hi = _outputs(rest)
    lp.sum_loop(
        np.ascontiguousarray(lo.reshape(k, -1)),
        np.ascontiguousarray(hi.reshape(k, -1)),
        out_lo.reshape(-1),
        out_hi.reshape(-1),
        _tight(),
    )
    return from_arrays(out_lo, out_hi)


install_operators(add=add, sub=sub, mul=mul, div=div, pown=pown, abs=abs)
# integers beyond 2**53 become endpoints through rounding's directed conversions
install_operators(fraction_down=r.fraction_down, fraction_up=r.fraction_up)
