"""Forward-mode derivatives (dual numbers) over interval arithmetic.

A :class:`Dual` holds a value ``x`` (an :class:`~premo.interval.Interval` of batch shape S)
and its gradient ``dx`` with respect to ``m`` chosen parameters (an Interval of shape
``(m,) + S``). Evaluating the chain's code (written once against a context) on duals whose
values are the parameter box gives enclosures of the partial derivatives over the whole box:
the interval Jacobian of the mean-value form

    f(X) ⊆ f(c) + sum_j  J_j(X) * (X_j - c_j).

:data:`dual_ctx` is the context that runs that code on duals.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from premo.interval import Interval, as_interval
from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.ctx import iv


def _lift(x: Any) -> Any:
    return x


class Dual:
    """A value with its gradient, both intervals (see the module docstring)."""

    __slots__ = ("dx", "x")
    __array_ufunc__ = None

    def __init__(self, x: Interval, dx: Interval | None) -> None:
        self.x = x
        self.dx = dx  # None: a constant (zero gradient)

    # ---------------------------------------------------------------- structure
    @property
    def shape(self) -> tuple[int, ...]:
        return self.x.shape

    def __getitem__(self, key: Any) -> Dual:
        k = key if isinstance(key, tuple) else (key,)
        dx = None if self.dx is None else self.dx[(slice(None), *k)]
        return Dual(self.x[key], dx)

    # ---------------------------------------------------------------- arithmetic
    @staticmethod
    def _coerce(o: Any) -> Dual:
        if isinstance(o, Dual):
            return o
        return Dual(as_interval(o), None)

    @staticmethod
    def _add_d(a: Interval | None, b: Interval | None) -> Interval | None:
        if a is None:
            return b
        if b is None:
            return a
        return ar.add(a, b)

    def __add__(self, o: Any) -> Dual:
        b = self._coerce(o)
        return Dual(ar.add(self.x, b.x), self._add_d(self.dx, b.dx))

    __radd__ = __add__

    def __neg__(self) -> Dual:
        return Dual(ar.neg(self.x), None if self.dx is None else ar.neg(self.dx))

    def __sub__(self, o: Any) -> Dual:
        return self + (-self._coerce(o))

    def __rsub__(self, o: Any) -> Dual:
        return self._coerce(o) + (-self)

    def __mul__(self, o: Any) -> Dual:
        b = self._coerce(o)
        d1 = None if self.dx is None else ar.mul(self.dx, b.x)
        d2 = None if b.dx is None else ar.mul(b.dx, self.x)
        return Dual(ar.mul(self.x, b.x), self._add_d(d1, d2))

    __rmul__ = __mul__

    def reciprocal(self) -> Dual:
        """``1 / self``: derivative ``-dx / x^2``."""
        inv = ar.div(1.0, self.x)
        return self.chain(inv, ar.neg(ar.sqr(inv)))

    def __truediv__(self, o: Any) -> Dual:
        return self * self._coerce(o).reciprocal()

    def __rtruediv__(self, o: Any) -> Dual:
        return self._coerce(o) * self.reciprocal()

    def chain(self, fx: Interval, dfx: Interval) -> Dual:
        """The dual of ``f(self)`` given ``f(x)`` and ``f'(x)`` enclosures."""
        return Dual(fx, None if self.dx is None else ar.mul(self.dx, dfx))


class DualContext:
    """Context running chain code on :class:`Dual` numbers over intervals."""

    name = "dual"

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity in ``[lo, hi]``: an interval without gradient."""
        return iv.constant(nominal, lo, hi)

    @staticmethod
    def sin(d: Dual) -> Dual:
        return d.chain(el.sin(d.x), el.cos(d.x))

    @staticmethod
    def cos(d: Dual) -> Dual:
        return d.chain(el.cos(d.x), ar.neg(el.sin(d.x)))

    @staticmethod
    def vers(d: Dual) -> Dual:
        return d.chain(iv.vers(d.x), el.sin(d.x))

    @staticmethod
    def sqr(d: Dual) -> Dual:
        return d.chain(ar.sqr(d.x), ar.mul(d.x, 2.0))

    @staticmethod
    def sqrt(d: Dual) -> Dual:
        s = ar.sqrt(d.x)
        return d.chain(s, ar.div(0.5, s))

    @staticmethod
    def stack(xs: Sequence[Any], axis: int = -1) -> Dual:
        if axis != -1:
            raise NotImplementedError("duals stack along the last axis only")
        ds = [Dual._coerce(x) for x in xs]
        shape = np.broadcast_shapes(*(d.x.shape for d in ds))
        vals = iv.stack([d.x for d in ds], axis=-1)
        m = next((d.dx.shape[0] for d in ds if d.dx is not None), None)
        if m is None:
            return Dual(vals, None)
        zero = Interval(np.zeros((m, *shape)), np.zeros((m, *shape)))
        ders = [zero if d.dx is None else d.dx.broadcast_to((m, *shape)) for d in ds]
        return Dual(vals, iv.stack(ders, axis=-1))

    @staticmethod
    def normalize(d: Dual) -> Dual:
        """``w / |w|`` along the last axis: value by the tight enclosure, derivative by
        ``(I - u u^T) dw / |w|``."""
        val = iv.normalize(d.x)
        if d.dx is None:
            return Dual(val, None)
        n2 = ar.sqr(d.x[..., 0]) + ar.sqr(d.x[..., 1]) + ar.sqr(d.x[..., 2])
        inv_n = ar.div(1.0, ar.sqrt(n2))
        u = [val[..., i] for i in range(3)]
        dw = [d.dx[..., i] for i in range(3)]
        udw = dw[0] * u[0] + dw[1] * u[1] + dw[2] * u[2]
        comps = [(dw[i] - udw * u[i]) * inv_n for i in range(3)]
        return Dual(val, iv.stack(comps, axis=-1))


dual_ctx = DualContext()


class SeedVector(Dual):
    """The seeded parameter vector: component ``i`` of a free parameter has a unit gradient,
    any other component is a constant (no gradient work downstream)."""

    __slots__ = ("free",)

    def __init__(self, x: Interval, dx: Interval, free: Sequence[int]) -> None:
        super().__init__(x, dx)
        self.free = {int(i): k for k, i in enumerate(free)}

    def __getitem__(self, key: Any) -> Dual:
        k = key if isinstance(key, tuple) else (key,)
        col = k[-1]
        if isinstance(col, (int, np.integer)) and int(col) % self.x.shape[-1] not in self.free:
            return Dual(self.x[key], None)
        return super().__getitem__(key)


def seed(box: Interval, free: Sequence[int]) -> Dual:
    """Duals for a parameter box (..., n) differentiating along the ``free`` components."""
    n = box.shape[-1]
    m = len(free)
    eye = np.zeros((m, n))
    eye[np.arange(m), list(free)] = 1.0
    shape = (m, *box.shape)
    e = np.broadcast_to(eye.reshape((m,) + (1,) * (box.ndim - 1) + (n,)), shape).copy()
    return SeedVector(box, Interval(e, e.copy()), free)


__all__ = ["Dual", "DualContext", "SeedVector", "dual_ctx", "seed"]
