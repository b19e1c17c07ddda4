"""Arithmetic contexts: one algorithm, run on floats, intervals, dual numbers or graphs.

Kinematic code is written once against a :class:`Context` (``sin cos vers sqr sqrt stack
normalize ...``) and the operators ``+ - *`` that its values share. :data:`fp` evaluates it
on float64 arrays (nominal poses, Monte Carlo); :data:`iv` on interval arrays (guaranteed
bounds); :data:`premo.interval.dual.dual_ctx` on dual numbers (interval Jacobians); the
expression-graph context of :mod:`premo.design.graph` records it as a graph. This mirrors
mpmath's ``ctx_fp`` / ``ctx_iv``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval import rounding as r
from premo.interval import sets
from premo.interval.array import Interval, as_interval
from premo.interval.array import stack as istack
from premo.interval.expm import expm as interval_expm

_HALF = np.array(0.5)


class Elementwise(Protocol):
    """The elementwise part of a context: constants and the functions of one value.

    Values of a context support ``+ - *`` and unary ``-`` with each other and with Python
    floats; a Python float 0.0, 1.0 or -1.0 is an exact structural constant in every
    context (see :func:`premo.kinematics.joints.fold`).
    """

    #: a short name, for messages
    name: str

    def asarray(self, x: Any) -> Any:
        """``x`` (numbers, arrays) as a value of the context."""
        ...

    def constant(self, nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity whose nearest float is ``nominal``, known to lie in ``[lo, hi]``."""
        ...

    def sin(self, x: Any) -> Any:
        """``sin(x)``."""
        ...

    def cos(self, x: Any) -> Any:
        """``cos(x)``."""
        ...

    def sqrt(self, x: Any) -> Any:
        """``sqrt(x)``."""
        ...

    def sqr(self, x: Any) -> Any:
        """``x**2``."""
        ...

    def vers(self, x: Any) -> Any:
        """``1 - cos(x)``, without cancellation near 0."""
        ...

    def zeros_like(self, x: Any) -> Any:
        """Zeros of the shape of ``x``."""
        ...

    def fold(self, x: Any) -> Any:
        """``x`` as the Python float 0.0, 1.0 or -1.0 where it is exactly that number over
        the whole batch; else ``x`` itself (the same value either way)."""
        ...


class Context(Elementwise, Protocol):
    """What code written once needs of a number system: :class:`Elementwise`, and vectors
    and matrices of values (every context has all of it)."""

    def stack(self, xs: Sequence[Any], axis: int = -1) -> Any:
        """Values joined along a new axis (broadcast against each other)."""
        ...

    def normalize(self, v: Any) -> Any:
        """Unit vectors along the last axis (length 3)."""
        ...

    def meet(self, x: Any, other: Callable[[], Any]) -> Any:
        """``x``, intersected with ``other()`` (a second enclosure of the same quantity)
        where the context holds enclosures; ``other`` is not called otherwise."""
        ...

    def expm(self, m: Any, order: int = 5) -> Any:
        """Matrix exponential of square matrices (..., n, n) (``order``: the Taylor order
        of an interval enclosure)."""
        ...

    def batch(self, x: Any, shape: tuple[int, ...]) -> Any:
        """``x`` as the value its consumers index per element of the batch ``shape``: a
        broadcast copy on floats; on the other contexts ``x`` itself, as their consumers
        broadcast (and an exact constant stays one)."""
        ...


def unit_constant(value: Interval) -> float | None:
    """0.0, 1.0 or -1.0 if every entry of ``value`` is exactly that number, else None."""
    if value.lo.size == 0:
        return None
    c = float(value.lo.flat[0])
    if c in (0.0, 1.0, -1.0) and np.all(value.lo == c) and np.all(value.hi == c):
        return c
    return None


class FloatContext:
    """Float64 evaluation (numpy)."""

    name = "fp"

    @staticmethod
    def asarray(x: Any) -> Any:
        return np.asarray(x, dtype=np.float64)

    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    sqrt = staticmethod(np.sqrt)

    @staticmethod
    def sqr(x: Any) -> Any:
        return x * x

    @staticmethod
    def vers(x: Any) -> Any:
        """``1 - cos(x)``, computed as ``2 sin^2(x/2)`` (no cancellation near 0)."""
        s = np.sin(0.5 * x)
        return 2.0 * s * s

    @staticmethod
    def stack(xs: Sequence[Any], axis: int = -1) -> Any:
        return np.stack(np.broadcast_arrays(*xs), axis=axis)

    @staticmethod
    def normalize(v: Any) -> Any:
        """Unit vectors along the last axis."""
        return v / np.linalg.norm(v, axis=-1, keepdims=True)

    @staticmethod
    def zeros_like(x: Any) -> Any:
        return np.zeros(np.shape(x))

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity known to lie in ``[lo, hi]``: its nominal float."""
        return nominal

    @staticmethod
    def fold(x: Any) -> Any:
        # float arrays are left as they are: a batch is not searched for constants
        return x

    @staticmethod
    def meet(x: Any, other: Callable[[], Any]) -> Any:
        return x

    @staticmethod
    def expm(m: Any, order: int = 5) -> Any:
        """scipy's matrix exponential (imported on use: only this float path needs scipy)."""
        from scipy.linalg import expm

        return expm(m)

    @staticmethod
    def batch(x: Any, shape: tuple[int, ...]) -> Any:
        full = np.broadcast_shapes(np.shape(x), shape)
        return np.broadcast_to(np.asarray(x, dtype=np.float64), full).copy()


class IntervalContext:
    """Interval evaluation: every result encloses the float algorithm's exact real result."""

    name = "iv"

    @staticmethod
    def asarray(x: Any) -> Interval:
        return as_interval(x)

    sin = staticmethod(el.sin)
    cos = staticmethod(el.cos)
    sqrt = staticmethod(ar.sqrt)
    sqr = staticmethod(ar.sqr)

    @staticmethod
    def vers(x: Any) -> Interval:
        """``1 - cos(x) = 2 sin^2(x/2)``: tight near 0, where ``1 - cos`` would cancel."""
        xi = as_interval(x)
        half = Interval(r.mul_down(xi.lo, _HALF), r.mul_up(xi.hi, _HALF))
        s = ar.sqr(el.sin(half))
        # doubling a number in [0, 1] is exact
        return Interval(s.lo * 2.0, s.hi * 2.0)

    @staticmethod
    def stack(xs: Sequence[Any], axis: int = -1) -> Interval:
        ivs = [as_interval(x) for x in xs]
        shape = np.broadcast_shapes(*(v.shape for v in ivs))
        return istack([v.broadcast_to(shape) if v.shape != shape else v for v in ivs], axis)

    @staticmethod
    def normalize(v: Any) -> Interval:
        """Tight enclosure of ``{w / |w| : w in v}`` along the last axis (length 3).

        Each component ``f(a, s) = a / sqrt(a^2 + s)``, with ``s`` the sum of the squares
        of the other components, increases with ``a`` and is monotone in ``s`` with the
        sign of ``-a``; its range over the box is taken at the matching corners, each
        evaluated in interval arithmetic. The box must not contain the zero vector.
        """
        vi = as_interval(v)
        sq = ar.sqr(vi)
        comps_lo = []
        comps_hi = []
        n = vi.shape[-1]
        for i in range(n):
            others = [sq[..., j] for j in range(n) if j != i]
            s = others[0]
            for o in others[1:]:
                s = ar.add(s, o)
            a = vi[..., i]
            # lower end: a at its minimum, s at the end that lowers a/sqrt(a^2+s)
            a_lo = a.lo
            s_for_lo = np.where(a_lo >= 0, s.hi, s.lo)
            a_hi = a.hi
            s_for_hi = np.where(a_hi >= 0, s.lo, s.hi)
            f_lo = _unit_component(a_lo, s_for_lo)
            f_hi = _unit_component(a_hi, s_for_hi)
            comps_lo.append(np.maximum(f_lo.lo, -1.0))
            comps_hi.append(np.minimum(f_hi.hi, 1.0))
        return Interval(np.stack(comps_lo, axis=-1), np.stack(comps_hi, axis=-1))

    @staticmethod
    def zeros_like(x: Any) -> Interval:
        z = np.zeros(np.shape(x.lo) if isinstance(x, Interval) else np.shape(x))
        return Interval(z, z)

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity known to lie in ``[lo, hi]``: that interval (an exact float
        when it is one number, so that structural 0 and 1 still fold)."""
        if lo == hi:
            return float(lo)
        return Interval(np.array(lo), np.array(hi))

    @staticmethod
    def fold(x: Any) -> Any:
        if isinstance(x, Interval):
            c = unit_constant(x)
            return x if c is None else c
        return x

    @staticmethod
    def meet(x: Any, other: Callable[[], Any]) -> Any:
        # an exact float (a structural constant) is already as tight as can be
        if not isinstance(x, Interval):
            return x
        return sets.intersection(x, other())

    @staticmethod
    def expm(m: Any, order: int = 5) -> Interval:
        """Enclosure by :func:`premo.interval.expm.expm` (Taylor order ``order``)."""
        return interval_expm(m, order=order)

    @staticmethod
    def batch(x: Any, shape: tuple[int, ...]) -> Any:
        return x


def _unit_component(a: np.ndarray, s: np.ndarray) -> Interval:
    """Enclosure of ``a / sqrt(a^2 + s)`` at the point ``(a, s)``; ``±1`` when ``s = 0``."""
    ai = Interval(a, a)
    with np.errstate(invalid="ignore", divide="ignore"):
        den = ar.sqrt(ar.add(ar.sqr(ai), Interval(s, s)))
        q = ar.div(ai, den)
    zero_s = (s == 0) & (a != 0)
    sign = np.sign(a)
    lo = np.where(zero_s, sign, q.lo)
    hi = np.where(zero_s, sign, q.hi)
    # a = 0 (and s > 0) gives exactly 0
    lo = np.where(a == 0, 0.0, lo)
    hi = np.where(a == 0, 0.0, hi)
    return Interval(np.maximum(lo, -1.0), np.minimum(hi, 1.0))


fp: Context = FloatContext()
iv: Context = IntervalContext()

__all__ = ["Context", "Elementwise", "FloatContext", "IntervalContext", "fp", "iv", "unit_constant"]
