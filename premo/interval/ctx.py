"""Arithmetic contexts: one algorithm, run on floats or on intervals.

Kinematic code is written once against the small set of functions of a context
(``sin cos vers sqr sqrt stack normalize ...``) and the operators ``+ - *`` that numpy arrays
and :class:`~premo.interval.Interval` share. :data:`fp` evaluates it on float64 arrays
(nominal poses, Monte Carlo); :data:`iv` on interval arrays (guaranteed bounds). This mirrors
mpmath's ``ctx_fp`` / ``ctx_iv``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval import rounding as rnd
from premo.interval.array import Interval, as_interval
from premo.interval.array import stack as istack

_HALF = np.array(0.5)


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
        half = Interval(rnd.mul_down(xi.lo, _HALF), rnd.mul_up(xi.hi, _HALF))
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


fp = FloatContext()
iv = IntervalContext()

__all__ = ["FloatContext", "IntervalContext", "fp", "iv"]
