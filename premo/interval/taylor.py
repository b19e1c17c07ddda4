"""First-order Taylor models over interval arithmetic, and the context that runs chain code on them.

A :class:`Taylor` of batch shape S stands for every function of the box's parameters

    x = c + sum_j g_j * d_j + r,        d_j in [-1, 1],

with ``c`` (S), the coefficients ``g`` ((m,) + S) and the remainder ``r`` (S) intervals: for
each point of the box (``p_j = m_j + rad_j * d_j`` in the ``m`` free parameters) the exact
value lies in that sum for some reals of the intervals. The linear part keeps the
correlation between the quantities that share a parameter (an axis in every entry of its
rotation, a joint value in a sine and a cosine), which interval arithmetic forgets at each
operation; products of two linear parts, the Lagrange remainders of ``sin``, ``cos``,
``vers``, ``sqrt`` and ``1/x`` and of a unit axis ``v / |v|`` (its second-order expansion,
:mod:`premo.interval.taylor_unit`), and all rounding go into ``r``. Each operation is one
compiled loop over the batch (:mod:`premo.interval.taylor_kernels`) that rounds only through
:mod:`premo.interval.scalar`'s endpoint operations.

The enclosure of a Taylor model (:meth:`Taylor.range`) is ``c + [-s, s] + r`` with
``s = sum_j |g_j|``. :data:`taylor_ctx` is the :class:`~premo.interval.ctx.Context`;
:func:`seed` the parameter vector; :func:`enclose` the outputs of code written once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval import rounding as r
from premo.interval import sets
from premo.interval import taylor_kernels as tk
from premo.interval.array import Interval, as_interval
from premo.interval.ctx import Context, iv
from premo.interval.taylor_unit import unit

Float = NDArray[np.float64]


def _flat(x: Interval, shape: tuple[int, ...]) -> tuple[Float, Float]:
    """The endpoints of ``x`` broadcast to ``shape``, flat and contiguous."""
    if x.shape == shape:
        return x.lo.reshape(-1), x.hi.reshape(-1)
    lo = np.ascontiguousarray(np.broadcast_to(x.lo, shape)).reshape(-1)
    return lo, np.ascontiguousarray(np.broadcast_to(x.hi, shape)).reshape(-1)


def _tight() -> bool:
    return r.get_rounding() == "tight"


class Taylor:
    """A first-order Taylor model (see the module docstring).

    Parameters
    ----------
    parts : tuple of six ndarrays
        The flat endpoints ``cl, ch`` (n,), ``gl, gh`` (m, n) and ``rl, rh`` (n,) of the
        centre, the coefficients and the remainder (:mod:`premo.interval.taylor_kernels`).
    shape : tuple of int
        The batch shape S (``prod(S) = n``).
    """

    __slots__ = ("_range", "parts", "shape")
    __array_ufunc__ = None  # ndarray * Taylor runs Taylor.__rmul__

    def __init__(self, parts: tk.Model, shape: tuple[int, ...]) -> None:
        self.parts = parts
        self.shape = shape
        self._range: tuple[Float, Float, Float] | None = None

    @classmethod
    def build(cls, c: Interval, g: Interval, rem: Interval | None = None) -> Taylor:
        """The model of centre ``c`` (S), coefficients ``g`` ((m,) + S), remainder ``rem``."""
        shape = tuple(np.broadcast_shapes(c.shape, g.shape[1:]))
        m = g.shape[0]
        gl = np.ascontiguousarray(np.broadcast_to(g.lo, (m, *shape))).reshape(m, -1)
        gh = np.ascontiguousarray(np.broadcast_to(g.hi, (m, *shape))).reshape(m, -1)
        z = np.zeros(shape)
        rl, rh = _flat(Interval(z, z) if rem is None else rem, shape)
        return cls((*_flat(c, shape), gl, gh, rl, rh), shape)

    # ---------------------------------------------------------------- parts
    @property
    def m(self) -> int:
        """Number of parameters."""
        return int(self.parts[2].shape[0])

    @property
    def c(self) -> Interval:
        """The centre, shape S."""
        return Interval(self.parts[0].reshape(self.shape), self.parts[1].reshape(self.shape))

    @property
    def g(self) -> Interval:
        """The coefficients, shape (m,) + S."""
        full = (self.m, *self.shape)
        return Interval(self.parts[2].reshape(full), self.parts[3].reshape(full))

    @property
    def r(self) -> Interval:
        """The remainder, shape S."""
        return Interval(self.parts[4].reshape(self.shape), self.parts[5].reshape(self.shape))

    def _ranges(self) -> tuple[Float, Float, Float]:
        if self._range is None:
            self._range = tk.ranges(*self.parts, _tight())
        return self._range

    def spread(self) -> Float:
        """``sum_j |g_j|`` rounded up, shape S."""
        return self._ranges()[2].reshape(self.shape)

    def range(self) -> Interval:
        """Enclosure of the model over the box: ``c + [-s, s] + r``, shape S.

        An unbounded box gives ``inf - inf`` in the coefficients: that entry's enclosure is
        the whole line (a NaN would read as the empty set)."""
        lo, hi, _ = self._ranges()
        lost = np.isnan(lo) | np.isnan(hi)
        if lost.any():
            lo, hi = np.where(lost, -np.inf, lo), np.where(lost, np.inf, hi)
        return Interval(lo.reshape(self.shape), hi.reshape(self.shape))

    def broadcast_to(self, shape: tuple[int, ...]) -> Taylor:
        """The model of a larger batch (copies)."""
        if shape == self.shape:
            return self
        return Taylor.build(self.c.broadcast_to(shape), self.g, self.r.broadcast_to(shape))

    def __getitem__(self, key: Any) -> Taylor:
        k = key if isinstance(key, tuple) else (key,)
        return Taylor.build(self.c[key], self.g[(slice(None), *k)], self.r[key])

    # ---------------------------------------------------------------- arithmetic
    def _with(self, o: Any) -> tuple[Taylor, Any]:
        """``self`` and ``o`` on one batch shape (``o`` an Interval if not a model)."""
        if isinstance(o, Taylor):
            if o.shape == self.shape:
                return self, o
            shape = tuple(np.broadcast_shapes(self.shape, o.shape))
            return self.broadcast_to(shape), o.broadcast_to(shape)
        k = as_interval(o)
        shape = tuple(np.broadcast_shapes(self.shape, k.shape))
        return self.broadcast_to(shape), k

    def __add__(self, o: Any) -> Taylor:
        a, b = self._with(o)
        if isinstance(b, Taylor):
            return Taylor(tk.add(a.parts, b.parts, _tight()), a.shape)
        cl, ch = tk.add_constant(a.parts[0], a.parts[1], *_flat(b, a.shape), _tight())
        return Taylor((cl, ch, *a.parts[2:]), a.shape)

    __radd__ = __add__

    def __neg__(self) -> Taylor:
        cl, ch, gl, gh, rl, rh = self.parts
        return Taylor((-ch, -cl, -gh, -gl, -rh, -rl), self.shape)

    def __sub__(self, o: Any) -> Taylor:
        return self + (-o)

    def __rsub__(self, o: Any) -> Taylor:
        return (-self) + o

    def __mul__(self, o: Any) -> Taylor:
        a, b = self._with(o)
        if isinstance(b, Taylor):
            return Taylor(tk.mul(a.parts, b.parts, _tight()), a.shape)
        return Taylor(tk.scale(a.parts, *_flat(b, a.shape), _tight()), a.shape)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Taylor:
        if not isinstance(o, Taylor):
            return self * ar.div(1.0, as_interval(o))
        return self * univariate(o, tk.RECIP)

    def __rtruediv__(self, o: Any) -> Taylor:
        return univariate(self, tk.RECIP) * o

    def sqr(self) -> Taylor:
        """``self**2`` (the square of the linear part lies in ``[0, s^2]``)."""
        return Taylor(tk.sqr(self.parts, _tight()), self.shape)

    def widened(self, k: Interval) -> Taylor:
        """The model with ``k`` (batch shape S) added to its remainder."""
        rl, rh = tk.add_constant(self.parts[4], self.parts[5], *_flat(k, self.shape), _tight())
        return Taylor((*self.parts[:4], rl, rh), self.shape)


def univariate(x: Taylor, kind: int) -> Taylor:
    """``f(x)`` for a function ``kind`` of :mod:`premo.interval.taylor_kernels` (``SIN``,
    ``COS``, ``VERS``, ``SQRT``, ``RSQRT``, ``RECIP``), with its Lagrange remainder."""
    return Taylor(tk.univariate(x.parts, kind, _tight()), x.shape)


def _apply(x: Any, kind: int, interval_fn: Callable[[Any], Any]) -> Any:
    return univariate(x, kind) if isinstance(x, Taylor) else interval_fn(x)


def _shape(x: Any) -> tuple[int, ...]:
    """The batch shape of a model, an interval or a number."""
    return x.shape if isinstance(x, Taylor) else as_interval(x).shape


def _lift(x: Any, shape: tuple[int, ...], m: int) -> Taylor:
    """``x`` as a model of batch ``shape`` in ``m`` parameters (a constant: no coefficients)."""
    if isinstance(x, Taylor):
        return x.broadcast_to(shape)
    z = np.zeros((m, *shape))
    return Taylor.build(as_interval(x).broadcast_to(shape), Interval(z, z))


def _choose(take_a: Any, a: Taylor, b: Taylor) -> Taylor:
    """``a`` where ``take_a`` (S), else ``b``: both enclose the same quantity."""
    parts = tuple(np.where(take_a.reshape(-1), u, v) for u, v in zip(a.parts, b.parts, strict=True))
    return Taylor(parts, a.shape)  # type: ignore[arg-type]


class TaylorContext:
    """Context running chain code on :class:`Taylor` models (see the module docstring).

    Values that depend on no parameter stay intervals (or exact floats), so that their
    operations cost what they cost on :data:`~premo.interval.ctx.iv`.
    """

    name = "taylor"

    @staticmethod
    def asarray(x: Any) -> Any:
        return x if isinstance(x, Taylor) else as_interval(x)

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        return iv.constant(nominal, lo, hi)

    @staticmethod
    def zeros_like(x: Any) -> Interval:
        return iv.zeros_like(x.c if isinstance(x, Taylor) else x)

    @staticmethod
    def fold(x: Any) -> Any:
        if not isinstance(x, Taylor):
            return iv.fold(x)
        if any(np.any(p) for p in x.parts[2:]):
            return x
        # no linear part and no remainder: the constant it is
        return iv.fold(x.c)

    @staticmethod
    def meet(x: Any, other: Callable[[], Any]) -> Any:
        """Of two enclosures of one quantity, the one of narrower range, entry by entry."""
        if type(x) is float:
            return x
        o = other()
        if not isinstance(x, Taylor) and not isinstance(o, Taylor):
            return iv.meet(x, lambda: o)
        if type(o) is float:
            return o
        m = (x if isinstance(x, Taylor) else o).m
        shape = tuple(np.broadcast_shapes(_shape(x), _shape(o)))
        a, b = _lift(x, shape, m), _lift(o, shape, m)
        return _choose(sets.wid(a.range()) <= sets.wid(b.range()), a, b)

    @staticmethod
    def expm(m: Any, order: int = 5) -> Any:
        raise NotImplementedError("Taylor models run the closed forms (method 'rodrigues')")

    @staticmethod
    def batch(x: Any, shape: tuple[int, ...]) -> Any:
        return x

    @staticmethod
    def sin(x: Any) -> Any:
        return _apply(x, tk.SIN, el.sin)

    @staticmethod
    def cos(x: Any) -> Any:
        return _apply(x, tk.COS, el.cos)

    @staticmethod
    def vers(x: Any) -> Any:
        return _apply(x, tk.VERS, iv.vers)

    @staticmethod
    def sqrt(x: Any) -> Any:
        return _apply(x, tk.SQRT, ar.sqrt)

    @staticmethod
    def sqr(x: Any) -> Any:
        return x.sqr() if isinstance(x, Taylor) else ar.sqr(x)

    @staticmethod
    def stack(xs: Sequence[Any], axis: int = -1) -> Any:
        if axis != -1:
            raise NotImplementedError("Taylor models stack along the last axis only")
        if not any(isinstance(x, Taylor) for x in xs):
            return iv.stack(xs, axis=-1)
        return Stacked(list(xs))

    @staticmethod
    def normalize(v: Any) -> Any:
        """``w / |w|`` along the last axis (length 3), by the second-order expansion of
        :func:`premo.interval.taylor_unit.unit` at the centre (an exact zero component stays
        one)."""
        if not isinstance(v, Stacked | Taylor):
            return iv.normalize(v)
        w = v.parts if isinstance(v, Stacked) else [v[..., i] for i in range(v.shape[-1])]
        shape = tuple(np.broadcast_shapes(*(_shape(x) for x in w)))
        m = next(x.m for x in w if isinstance(x, Taylor))
        a, b, c = (_own(_lift(x, shape, m).parts) for x in w)
        outs = unit(a, b, c, _tight())
        return Stacked(
            [0.0 if _is_zero(x) else Taylor(o, shape) for x, o in zip(w, outs, strict=True)]
        )


def _own(parts: tk.Model) -> tk.Model:
    """The parts as writable contiguous arrays (one array type for a compiled tuple)."""
    return tuple(  # type: ignore[return-value]
        p if p.flags.c_contiguous and p.flags.writeable else np.array(p) for p in parts
    )


def _is_zero(x: Any) -> bool:
    return type(x) is float and x == 0.0


class Stacked:
    """Values joined along a new last axis, kept apart: ``v[..., i]`` is value ``i`` itself
    (the chain stacks an axis to normalise it and takes its components again, which on
    joined arrays would copy every coefficient twice)."""

    __slots__ = ("parts",)
    __array_ufunc__ = None

    def __init__(self, parts: list[Any]) -> None:
        self.parts = parts

    @property
    def shape(self) -> tuple[int, ...]:
        return (*np.broadcast_shapes(*(_shape(x) for x in self.parts)), len(self.parts))

    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, tuple) and len(key) == 2 and key[0] is Ellipsis:
            if isinstance(key[1], int | np.integer):
                return self.parts[int(key[1])]
        return self.model()[key]

    def model(self) -> Taylor:
        """The values as one model of batch shape ``(..., len(parts))``."""
        shape = self.shape[:-1]
        m = next(x.m for x in self.parts if isinstance(x, Taylor))
        ts = [_lift(x, shape, m) for x in self.parts]
        c = iv.stack([t.c for t in ts], axis=-1)
        g = iv.stack([t.g for t in ts], axis=-1)
        return Taylor.build(c, g, iv.stack([t.r for t in ts], axis=-1))


taylor_ctx: Context = TaylorContext()


class TaylorSeed:
    """The parameter vector (..., n) of a box as Taylor models: column ``i`` free (the
    ``k``-th of ``free``) is ``mid_i + rad_i d_k``, any other column its interval."""

    def __init__(self, box: Interval, free: Sequence[int]) -> None:
        self.box = box
        self.free = {int(i): k for k, i in enumerate(free)}
        self._cols: dict[int, Any] = {}

    @property
    def shape(self) -> tuple[int, ...]:
        return self.box.shape

    def __getitem__(self, key: Any) -> Any:
        if not (isinstance(key, tuple) and len(key) == 2 and key[0] is Ellipsis):
            raise IndexError("a Taylor seed is indexed as P[..., i]")
        i = int(key[1]) % self.box.shape[-1]
        if i not in self._cols:
            self._cols[i] = self._column(i)
        return self._cols[i]

    def _column(self, i: int) -> Any:
        col = self.box[..., i]
        if i not in self.free:
            return col
        mid = sets.mid(col)
        # the box [mid - rad, mid + rad] holds the column's interval
        rad = np.maximum(r.sub_up(col.hi, mid), r.sub_up(mid, col.lo))
        g = np.zeros((len(self.free), *col.shape))
        g[self.free[i]] = rad
        return Taylor.build(Interval(mid, mid), Interval(g, g))


def seed(box: Interval, free: Sequence[int]) -> TaylorSeed:
    """Taylor models for parameter boxes (..., n) in the ``free`` columns (:class:`TaylorSeed`)."""
    return TaylorSeed(box, free)


def enclosure(x: Any, shape: tuple[int, ...] | None = None) -> Interval:
    """The interval enclosure of a value computed on Taylor models (an interval or float as
    itself), broadcast to ``shape`` if given."""
    v = x.range() if isinstance(x, Taylor) else as_interval(x)
    return v if shape is None or v.shape == shape else v.broadcast_to(shape)


def enclose(
    f: Callable[[Context, Any], Sequence[Any]],
    box: Interval,
    free: Sequence[int],
    shape: tuple[int, ...] | None = None,
) -> list[Interval]:
    """Enclosures of the outputs of ``f(ctx, P)`` over the boxes ``box`` (..., n), by Taylor
    models in the ``free`` columns.

    ``shape``: the batch shape of the outputs when ``f`` broadcasts the boxes against more
    axes (configurations); the coefficient axis leads, so the models carry the full batch
    (as :func:`premo.interval.dual.jacobian`'s duals do).
    """
    out_shape = box.shape[:-1] if shape is None else shape
    full = box if box.shape[:-1] == out_shape else box.broadcast_to((*out_shape, box.shape[-1]))
    return [enclosure(o, out_shape) for o in f(taylor_ctx, seed(full, free))]


__all__ = [
    "Taylor",
    "TaylorContext",
    "TaylorSeed",
    "enclose",
    "enclosure",
    "seed",
    "taylor_ctx",
    "univariate",
]
