"""Forward-mode derivatives (dual numbers) over interval arithmetic, and the mean-value form.

A :class:`Dual` holds a value ``x`` (an :class:`~premo.interval.Interval` of batch shape S)
and its gradient ``dx`` with respect to ``m`` chosen parameters (an Interval of shape
``(m,) + S``). Evaluating code written once against a context
(:class:`~premo.interval.ctx.Context`) on duals whose values are a parameter box gives
enclosures of the partial derivatives over the whole box: the interval Jacobian of the
mean-value form

    f(X) ⊆ f(c) + sum_j  J_j(X) * (X_j - c_j)

(:func:`mean_value`; :func:`jacobian` and :func:`linear_terms` are its parts). :data:`dual_ctx`
is the context that runs that code on duals.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.array import Interval, as_interval, concatenate
from premo.interval.ctx import Context, iv, unit_constant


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
    def asarray(x: Any) -> Dual:
        return Dual._coerce(x)

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity in ``[lo, hi]``: an interval without gradient."""
        return iv.constant(nominal, lo, hi)

    @staticmethod
    def zeros_like(x: Any) -> Dual:
        return Dual(iv.zeros_like(x.x if isinstance(x, Dual) else x), None)

    @staticmethod
    def fold(x: Any) -> Any:
        if isinstance(x, Interval):
            return iv.fold(x)
        if not isinstance(x, Dual):
            return x
        if x.dx is not None:
            if not (np.all(x.dx.lo == 0.0) and np.all(x.dx.hi == 0.0)):
                return x
            # a known zero gradient: dropped, so products with it skip the gradient work
            x = Dual(x.x, None)
        c = unit_constant(x.x)
        return x if c is None else c

    @staticmethod
    def meet(x: Any, other: Any) -> Any:
        # the second enclosure would narrow the value but not its gradient; not worth it
        return x

    @staticmethod
    def expm(d: Any, order: int = 5) -> Dual:
        """``exp(A)`` with the derivative ``L(A, dA)``, the upper right block of
        ``exp([[A, dA], [0, A]])`` (the Fréchet derivative), both enclosed."""
        a = Dual._coerce(d)
        val = iv.expm(a.x, order=order)
        if a.dx is None:
            return Dual(val, None)
        n = a.x.shape[-1]
        xa = a.x.broadcast_to(a.dx.shape)
        zero = iv.zeros_like(xa)
        top = concatenate([xa, a.dx], axis=-1)  # (m, ..., n, 2n)
        big = concatenate([top, concatenate([zero, xa], axis=-1)], axis=-2)
        return Dual(val, iv.expm(big, order=order)[..., :n, n:])

    @staticmethod
    def batch(x: Any, shape: tuple[int, ...]) -> Any:
        return x

    @staticmethod
    def sin(d: Dual) -> Dual:
        d = Dual._coerce(d)  # a constant (an expression's sin(1)) has no gradient
        return d.chain(el.sin(d.x), el.cos(d.x))

    @staticmethod
    def cos(d: Dual) -> Dual:
        d = Dual._coerce(d)
        return d.chain(el.cos(d.x), ar.neg(el.sin(d.x)))

    @staticmethod
    def vers(d: Dual) -> Dual:
        d = Dual._coerce(d)
        return d.chain(iv.vers(d.x), el.sin(d.x))

    @staticmethod
    def sqr(d: Dual) -> Dual:
        d = Dual._coerce(d)
        return d.chain(ar.sqr(d.x), ar.mul(d.x, 2.0))

    @staticmethod
    def sqrt(d: Dual) -> Dual:
        d = Dual._coerce(d)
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


dual_ctx: Context = DualContext()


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


def gradient(x: Any) -> Interval | None:
    """The gradient (m, ...) of a value computed on duals; None for a value that does not
    depend on the seeded parameters (a constant, a plain float or interval)."""
    return x.dx if isinstance(x, Dual) else None


#: code written once against a context: ``f(ctx, P)`` gives outputs for parameters ``P``
Evaluation = Callable[[Context, Any], Sequence[Any]]


def _broadcast(x: Any, shape: tuple[int, ...]) -> Interval:
    v = x if isinstance(x, Interval) else Interval(np.asarray(x, float), np.asarray(x, float))
    return v if v.shape == shape else v.broadcast_to(shape)


def jacobian(
    f: Evaluation, box: Interval, free: Sequence[int], shape: tuple[int, ...] | None = None
) -> list[Interval | None]:
    """Interval Jacobians of the outputs of ``f`` over the boxes ``box`` (..., n) along the
    ``free`` columns: per output (m, *shape), or None where it does not depend on them.

    ``shape`` is the batch shape of the outputs when ``f`` broadcasts the boxes against
    something larger (configurations): the gradient axis leads, so every dual must carry
    the full batch shape for numpy's trailing-axis broadcasting to line the batch axes up.
    """
    full = box if shape is None else box.broadcast_to((*shape, box.shape[-1]))
    out: list[Interval | None] = []
    m = len(free)
    for d in f(dual_ctx, seed(full, free)):
        dx = gradient(d)
        if dx is not None and shape is not None and dx.shape != (m, *shape):
            dx = dx.broadcast_to((m, *shape))
        out.append(dx)
    return out


def linear_terms(
    jac: Sequence[Interval | None], box: Interval, centre: Interval, free: Sequence[int]
) -> list[Interval | None]:
    """``sum_j J_j (X_j - c_j)`` over the ``free`` columns, per output (None where ``J`` is).

    ``jac`` as from :func:`jacobian`; ``box`` and ``centre`` (..., n), whose batch axes are
    the trailing ones of the Jacobians' (sub-boxes after configurations).
    """
    delta = ar.sub(box[..., list(free)], centre[..., list(free)])  # (..., m)
    delta_m = delta.transpose(delta.ndim - 1, *range(delta.ndim - 1))  # (m, ...)
    out: list[Interval | None] = []
    for dx in jac:
        if dx is None:
            out.append(None)
            continue
        dm = delta_m.reshape(
            delta_m.shape[:1] + (1,) * (dx.ndim - delta_m.ndim) + delta_m.shape[1:]
        )
        out.append(ar.sum(ar.mul(dx, dm), axis=0))
    return out


def mean_value(
    f: Evaluation,
    box: Interval,
    centre: Interval,
    free: Sequence[int],
    shape: tuple[int, ...] | None = None,
    fc: Sequence[Interval] | None = None,
) -> tuple[list[Interval], list[Interval | None]]:
    """The mean-value form of every output of ``f`` on the boxes ``box``, and the Jacobians.

    Parameters
    ----------
    f : callable
        ``f(ctx, P)``: the outputs for parameters ``P`` on context ``ctx``.
    box : Interval, shape (..., n)
    centre : Interval, shape (..., n)
        The expansion points: in ``box``, and equal to it outside the ``free`` columns (the
        mean value theorem in the free columns then holds for every value of the others).
    free : sequence of int
        The columns to differentiate along.
    shape : tuple, optional
        The batch shape of the outputs (see :func:`jacobian`); ``box``'s by default.
    fc : sequence of Interval, optional
        ``f`` at ``centre`` on intervals, if already computed.

    Returns
    -------
    value : list of Interval
        ``f(c) + sum_j J_j(X) (X_j - c_j)`` per output, batch shape ``shape``.
    jacobian : list of Interval or None
        Per output (m, *shape), or None where it does not depend on the free columns.
    """
    out_shape = box.shape[:-1] if shape is None else shape
    if fc is None:
        fc = [_broadcast(o, out_shape) for o in f(iv, centre)]
    if not free:
        return list(fc), [None] * len(fc)
    jac = jacobian(f, box, free, shape)
    terms = linear_terms(jac, box, centre, free)
    return [f0 if t is None else ar.add(f0, t) for f0, t in zip(fc, terms, strict=True)], jac


__all__ = [
    "Dual",
    "DualContext",
    "Evaluation",
    "SeedVector",
    "dual_ctx",
    "gradient",
    "jacobian",
    "linear_terms",
    "mean_value",
    "seed",
]
