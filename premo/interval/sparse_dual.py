"""Forward-mode derivatives with sparse gradients, over interval arithmetic.

A :class:`SparseDual` holds a value ``x`` (an :class:`~premo.interval.Interval`) and its
gradient as a mapping from variable index to the partial derivative, with ``None`` for an
exact 1 and a missing index for an exact 0. The chain rule then multiplies and adds only
where a derivative is neither 0 nor 1: where most values depend on few of many variables
(the nodes of an expression graph), that is most of the work saved, and no rounding step is
spent on an exact 0 or 1. :data:`sparse_dual_ctx` is the elementwise context
(:class:`~premo.interval.ctx.Elementwise`) that runs code on them; :class:`~premo.interval.
dual.Dual` is the dense variant for vector code.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.array import Interval, as_interval
from premo.interval.ctx import Elementwise, iv, unit_constant

#: a gradient: variable index to derivative (None: exactly 1; a missing index: exactly 0)
Gradient = dict[int, Interval | None]


def _dense(g: Gradient, v: int, shape: tuple[int, ...]) -> Interval:
    """Entry ``v`` of a gradient as an array (an exact 1 made explicit)."""
    e = g[v]
    if e is None:
        return Interval(np.ones(shape), np.ones(shape))
    return e


def _scale(e: Interval | None, factor: Interval) -> Interval:
    """``e * factor`` for a gradient entry (``None`` is an exact 1)."""
    return factor if e is None else e * factor


class SparseDual:
    """A value with its sparse gradient (see the module docstring)."""

    __slots__ = ("grad", "x")
    __array_ufunc__ = None

    def __init__(self, x: Interval, grad: Gradient) -> None:
        self.x = x
        self.grad = grad

    @staticmethod
    def variable(x: Interval, index: int) -> SparseDual:
        """Variable ``index`` with value ``x``: gradient exactly 1 along itself."""
        return SparseDual(x, {index: None})

    @staticmethod
    def coerce(o: Any) -> SparseDual:
        """``o`` as a SparseDual (a number or an interval: a constant)."""
        return o if isinstance(o, SparseDual) else SparseDual(as_interval(o), {})

    def dense(self, v: int) -> Interval:
        """The partial derivative along variable ``v`` as an interval of the value's shape
        (zeros when it does not depend on ``v``)."""
        if v not in self.grad:
            z = np.zeros(self.x.shape)
            return Interval(z, z.copy())
        return _dense(self.grad, v, self.x.shape)

    def _sum(self, o: Any, sign: float) -> SparseDual:
        b = SparseDual.coerce(o)
        ga, gb, shape = self.grad, b.grad, self.x.shape
        g: Gradient = {}
        for v in ga.keys() | gb.keys():
            if v not in gb:
                g[v] = ga[v]
            elif v not in ga:
                g[v] = gb[v] if sign > 0 else -_dense(gb, v, b.x.shape)
            elif sign > 0:
                g[v] = _dense(ga, v, shape) + _dense(gb, v, b.x.shape)
            else:
                g[v] = _dense(ga, v, shape) - _dense(gb, v, b.x.shape)
        return SparseDual(self.x + b.x if sign > 0 else self.x - b.x, g)

    def __add__(self, o: Any) -> SparseDual:
        return self._sum(o, 1.0)

    def __radd__(self, o: Any) -> SparseDual:
        return SparseDual.coerce(o)._sum(self, 1.0)

    def __sub__(self, o: Any) -> SparseDual:
        return self._sum(o, -1.0)

    def __rsub__(self, o: Any) -> SparseDual:
        return SparseDual.coerce(o)._sum(self, -1.0)

    def __neg__(self) -> SparseDual:
        return SparseDual(-self.x, {v: -_dense(self.grad, v, self.x.shape) for v in self.grad})

    def __mul__(self, o: Any) -> SparseDual:
        b = SparseDual.coerce(o)
        ga, gb = self.grad, b.grad
        g: Gradient = {}
        for v in ga.keys() | gb.keys():
            terms = []
            if v in ga:
                terms.append(_scale(ga[v], b.x))
            if v in gb:
                terms.append(_scale(gb[v], self.x))
            g[v] = terms[0] if len(terms) == 1 else terms[0] + terms[1]
        return SparseDual(self.x * b.x, g)

    def __rmul__(self, o: Any) -> SparseDual:
        return SparseDual.coerce(o) * self

    def chain(self, fx: Interval, dfx: Interval) -> SparseDual:
        """The sparse dual of ``f(self)`` given enclosures of ``f(x)`` and ``f'(x)``."""
        return SparseDual(fx, {v: _scale(e, dfx) for v, e in self.grad.items()})


class SparseDualContext:
    """The elementwise context of :class:`SparseDual` numbers."""

    name = "sparse dual"

    @staticmethod
    def asarray(x: Any) -> SparseDual:
        return SparseDual.coerce(x)

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity in ``[lo, hi]``: the float when it is one number, else the
        interval without gradient (a SparseDual, so that it drives the operators)."""
        c = iv.constant(nominal, lo, hi)
        return c if isinstance(c, float) else SparseDual(c, {})

    @staticmethod
    def sin(d: Any) -> SparseDual:
        a = SparseDual.coerce(d)
        return a.chain(el.sin(a.x), el.cos(a.x))

    @staticmethod
    def cos(d: Any) -> SparseDual:
        a = SparseDual.coerce(d)
        return a.chain(el.cos(a.x), -el.sin(a.x))

    @staticmethod
    def sqr(d: Any) -> SparseDual:
        a = SparseDual.coerce(d)
        return a.chain(ar.sqr(a.x), 2.0 * a.x)

    @staticmethod
    def sqrt(d: Any) -> SparseDual:
        a = SparseDual.coerce(d)
        s = ar.sqrt(a.x)
        return a.chain(s, ar.div(0.5, s))

    @staticmethod
    def vers(d: Any) -> SparseDual:
        a = SparseDual.coerce(d)
        return a.chain(iv.vers(a.x), el.sin(a.x))

    @staticmethod
    def zeros_like(x: Any) -> SparseDual:
        return SparseDual(iv.zeros_like(x.x if isinstance(x, SparseDual) else x), {})

    @staticmethod
    def fold(x: Any) -> Any:
        if isinstance(x, Interval):
            return iv.fold(x)
        if isinstance(x, SparseDual) and not x.grad:
            c = unit_constant(x.x)
            return x if c is None else c
        return x


sparse_dual_ctx: Elementwise = SparseDualContext()

__all__ = ["Gradient", "SparseDual", "SparseDualContext", "sparse_dual_ctx"]
