"""The interval array type: closed real intervals held as two float64 endpoint arrays.

An :class:`Interval` of shape ``S`` is a box of ``prod(S)`` closed real intervals
``[lo, hi]``; it broadcasts, indexes, slices and reshapes like a numpy array, and a scalar
interval is a 0-d array. Semantics follow IEEE Std 1788-2015, set-based flavour, bare
intervals: an entry is either a nonempty closed interval of reals with endpoints in
``[-inf, +inf]`` (``lo <= hi``, ``lo < +inf``, ``hi > -inf``) or the empty set, stored as
``lo = hi = NaN``. NaN never denotes anything else: every operation maps nonempty inputs to
non-NaN outputs.

Floats and float arrays mixed with intervals are taken as exact point intervals (the binary64
number itself: write ``interval("0.1")``-style decimal input through
:func:`premo.interval.interval` with an explicit enclosure if the decimal matters).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from fractions import Fraction
from typing import Any, SupportsIndex, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

Float = NDArray[np.float64]
IntervalLike = Union["Interval", ArrayLike]


def _operand(other: object) -> bool:
    """Whether ``other`` is something interval arithmetic takes (an interval, an array, a
    number or a nested sequence of them). Any other type (a dual number, a graph node)
    gets ``NotImplemented``, so that its own reflected operator runs: an interval
    constant times a dual is then a dual, not a failed conversion."""
    return isinstance(other, Interval | np.ndarray | np.generic | int | float | list | tuple)


#: number types kept as floats by a 0-d interval (their float() is numpy's conversion)
_SCALARS = frozenset({float, int, np.float64})
#: every integer of at most this magnitude is a float
_EXACT_INT = 2**53


def _int_bound(v: int, up: bool) -> float:
    """The integer ``v`` as an endpoint: itself where a float holds it, else the float
    next to it on the side of ``up`` (rounding to nearest would lose the guarantee)."""
    if -_EXACT_INT <= v <= _EXACT_INT:
        return float(v)
    # the directed conversions are rounding's, installed like the operators
    q = Fraction(v)
    return OPERATORS.fraction_up(q) if up else OPERATORS.fraction_down(q)


def _has_big_int(x: object) -> bool:
    if isinstance(x, (list, tuple)):
        return any(_has_big_int(v) for v in x)
    return isinstance(x, (int, np.integer)) and not -_EXACT_INT <= int(x) <= _EXACT_INT


def endpoints(x: ArrayLike, up: bool) -> NDArray[np.float64]:
    """``x`` as float64 endpoints, integers enclosed outward (see :func:`_int_bound`)."""
    if type(x) is np.ndarray and x.dtype == np.float64:
        return x
    if isinstance(x, (list, tuple)) and not _has_big_int(x):
        return np.asarray(x, dtype=np.float64)
    a = np.asarray(x, dtype=object) if isinstance(x, (list, tuple)) else np.asarray(x)
    if a.dtype.kind in "iu" and not ((a > _EXACT_INT) | (a < -_EXACT_INT)).any():
        return a.astype(np.float64)
    if a.dtype.kind not in "iuO":
        return np.asarray(a, dtype=np.float64)
    flat = [
        _int_bound(int(v), up) if isinstance(v, (int, np.integer)) else float(v) for v in a.ravel()
    ]
    return np.array(flat, dtype=np.float64).reshape(a.shape)


class Interval:
    """An array of closed real intervals (IEEE 1788 bare intervals).

    Parameters
    ----------
    lo, hi : array_like
        Endpoints, broadcast to a common shape. No validation is done here: use
        :func:`premo.interval.interval` for user input (it rejects ``lo > hi`` and NaN).

    Attributes
    ----------
    lo, hi : ndarray of float64, shape S
        Lower and upper endpoints (NaN, NaN for an empty entry).
    """

    # A 0-d interval made from two numbers keeps them as Python floats in ``_lo`` and
    # ``_hi`` and makes its endpoint arrays only when they are read: an operation on two
    # such intervals then costs one compiled call and no numpy array (see
    # :mod:`premo.interval.arithmetic`).
    __slots__ = ("_hi", "_lo")
    # make numpy defer to Interval's reflected operators (ndarray + Interval -> Interval)
    __array_ufunc__ = None

    _lo: Float | float
    _hi: Float | float

    def __init__(self, lo: ArrayLike, hi: ArrayLike) -> None:
        if type(lo) in _SCALARS and type(hi) in _SCALARS:
            self._lo = _int_bound(lo, False) if type(lo) is int else float(lo)  # type: ignore[arg-type]
            self._hi = _int_bound(hi, True) if type(hi) is int else float(hi)  # type: ignore[arg-type]
            return
        lo_a = endpoints(lo, False)
        hi_a = endpoints(hi, True)
        if lo_a.shape != hi_a.shape:
            lo_a, hi_a = np.broadcast_arrays(lo_a, hi_a)
            lo_a, hi_a = lo_a.copy(), hi_a.copy()
        self._lo = lo_a
        self._hi = hi_a

    def _arrays(self) -> tuple[Float, Float]:
        lo, hi = self._lo, self._hi
        if type(lo) is float:
            lo = self._lo = np.array(lo)
            hi = self._hi = np.array(hi)
        return lo, hi  # type: ignore[return-value]

    @property
    def lo(self) -> Float:
        """Lower endpoints, float64 array of the interval's shape (NaN where empty)."""
        lo = self._lo
        return self._arrays()[0] if type(lo) is float else lo  # type: ignore[return-value]

    @lo.setter
    def lo(self, value: Float) -> None:
        self._arrays()
        self._lo = value

    @property
    def hi(self) -> Float:
        """Upper endpoints, float64 array of the interval's shape (NaN where empty)."""
        hi = self._hi
        return self._arrays()[1] if type(hi) is float else hi  # type: ignore[return-value]

    @hi.setter
    def hi(self, value: Float) -> None:
        self._arrays()
        self._hi = value

    # ---------------------------------------------------------------- array protocol
    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the array of intervals."""
        lo = self._lo
        return () if type(lo) is float else lo.shape  # type: ignore[union-attr]

    @property
    def ndim(self) -> int:
        """Number of array dimensions."""
        lo = self._lo
        return 0 if type(lo) is float else lo.ndim  # type: ignore[union-attr]

    @property
    def size(self) -> int:
        """Number of intervals."""
        lo = self._lo
        return 1 if type(lo) is float else lo.size  # type: ignore[union-attr]

    @property
    def T(self) -> Interval:
        """Transpose (reversed axes)."""
        return Interval(self.lo.T, self.hi.T)

    def __len__(self) -> int:
        return len(self.lo)

    def __iter__(self) -> Iterator[Interval]:
        for i in range(len(self)):
            yield self[i]

    def __getitem__(self, key: Any) -> Interval:
        return Interval(self.lo[key], self.hi[key])

    def __setitem__(self, key: Any, value: IntervalLike) -> None:
        v = as_interval(value)
        self.lo[key] = v.lo
        self.hi[key] = v.hi

    def reshape(self, *shape: SupportsIndex | Sequence[SupportsIndex]) -> Interval:
        """Return the same intervals with a new shape (numpy's rules)."""
        return Interval(self.lo.reshape(*shape), self.hi.reshape(*shape))

    def transpose(self, *axes: int) -> Interval:
        """Permute the axes (numpy's rules)."""
        return Interval(self.lo.transpose(*axes), self.hi.transpose(*axes))

    def swapaxes(self, a: int, b: int) -> Interval:
        """Interchange two axes."""
        return Interval(self.lo.swapaxes(a, b), self.hi.swapaxes(a, b))

    def ravel(self) -> Interval:
        """Flattened copy."""
        return Interval(self.lo.ravel(), self.hi.ravel())

    def squeeze(self, axis: int | tuple[int, ...] | None = None) -> Interval:
        """Remove axes of length one."""
        return Interval(self.lo.squeeze(axis), self.hi.squeeze(axis))

    def copy(self) -> Interval:
        """A copy with its own endpoint arrays."""
        return Interval(self.lo.copy(), self.hi.copy())

    def broadcast_to(self, shape: tuple[int, ...]) -> Interval:
        """Broadcast to ``shape`` (a copy, writable)."""
        return Interval(
            np.broadcast_to(self.lo, shape).copy(), np.broadcast_to(self.hi, shape).copy()
        )

    def __repr__(self) -> str:
        if self.ndim == 0:
            return f"Interval({float(self.lo)!r}, {float(self.hi)!r})"
        return f"Interval(lo={np.array2string(self.lo)}, hi={np.array2string(self.hi)})"

    def _repr_html_(self) -> str:
        """Notebook form: ``[lo, hi]`` with the width, a table for arrays
        (:mod:`premo.interval.html`)."""
        return OPERATORS.html(self)

    # equality of intervals as sets is premo.interval.equal; == would be ambiguous
    __hash__ = None  # type: ignore[assignment]

    # ---------------------------------------------------------------- operators
    # (the functions behind them are installed by the modules that define them: see
    # :class:`Operators`)
    def __neg__(self) -> Interval:
        lo, hi = self._lo, self._hi
        if type(lo) is float:
            return from_floats(-hi, -lo)  # type: ignore[arg-type]
        return Interval(-self.hi, -self.lo)

    def __pos__(self) -> Interval:
        return self

    def __add__(self, other: IntervalLike) -> Interval:
        if type(other) is not Interval and not _operand(other):
            return NotImplemented
        return OPERATORS.add(self, other)

    def __radd__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.add(other, self)

    def __sub__(self, other: IntervalLike) -> Interval:
        if type(other) is not Interval and not _operand(other):
            return NotImplemented
        return OPERATORS.sub(self, other)

    def __rsub__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.sub(other, self)

    def __mul__(self, other: IntervalLike) -> Interval:
        if type(other) is not Interval and not _operand(other):
            return NotImplemented
        return OPERATORS.mul(self, other)

    def __rmul__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.mul(other, self)

    def __truediv__(self, other: IntervalLike) -> Interval:
        if type(other) is not Interval and not _operand(other):
            return NotImplemented
        return OPERATORS.div(self, other)

    def __rtruediv__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.div(other, self)

    def __pow__(self, n: int) -> Interval:
        if isinstance(n, (int, np.integer)):
            return OPERATORS.pown(self, int(n))
        return NotImplemented

    def __abs__(self) -> Interval:
        return OPERATORS.abs(self)

    def __matmul__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.matmul(self, other)

    def __rmatmul__(self, other: IntervalLike) -> Interval:
        if not _operand(other):
            return NotImplemented
        return OPERATORS.matmul(other, self)

    # ---------------------------------------------------------------- numeric accessors
    @property
    def inf(self) -> Float:
        """Lower endpoints as IEEE 1788 ``inf``: ``+inf`` if empty, ``-0.0`` for a zero."""
        lo = self.lo
        return np.where(np.isnan(lo), np.inf, np.where(lo == 0, -0.0, lo))

    @property
    def sup(self) -> Float:
        """Upper endpoints as IEEE 1788 ``sup``: ``-inf`` if empty, ``+0.0`` for a zero."""
        hi = self.hi
        return np.where(np.isnan(hi), -np.inf, hi + 0.0)

    @property
    def mid(self) -> Float:
        """Midpoints (see :func:`premo.interval.sets.mid`)."""
        return OPERATORS.mid(self)

    @property
    def rad(self) -> Float:
        """Radii, rounded up: ``[mid - rad, mid + rad]`` contains the interval."""
        return OPERATORS.rad(self)

    @property
    def wid(self) -> Float:
        """Widths, rounded up."""
        return OPERATORS.wid(self)


class Operators:
    """The functions behind :class:`Interval`'s operators and numeric properties.

    This module is the bottom of the package: every other module builds on the type, so it
    imports none of them. The modules that implement the operations install them here
    when they are loaded (:func:`install_operators`), and ``import premo.interval`` loads
    them all, so an :class:`Interval` never exists without its operators.
    """

    add: Callable[[IntervalLike, IntervalLike], Interval]
    sub: Callable[[IntervalLike, IntervalLike], Interval]
    mul: Callable[[IntervalLike, IntervalLike], Interval]
    div: Callable[[IntervalLike, IntervalLike], Interval]
    pown: Callable[[IntervalLike, int], Interval]
    abs: Callable[[IntervalLike], Interval]
    matmul: Callable[[IntervalLike, IntervalLike], Interval]
    mid: Callable[[IntervalLike], Float]
    rad: Callable[[IntervalLike], Float]
    wid: Callable[[IntervalLike], Float]
    html: Callable[[Interval], str]
    fraction_down: Callable[[Fraction], float]
    fraction_up: Callable[[Fraction], float]


#: the installed operations (one instance: a plain attribute read per operator call)
OPERATORS = Operators()


def install_operators(**functions: Callable[..., Any]) -> None:
    """Install the functions behind the operators, by the names of :class:`Operators`.

    Raises
    ------
    ValueError
        For a name :class:`Operators` does not declare.
    """
    for name, fn in functions.items():
        if name not in Operators.__annotations__:
            raise ValueError(f"Interval has no operator slot {name!r}")
        setattr(OPERATORS, name, fn)


_new = object.__new__


def from_floats(lo: float, hi: float) -> Interval:
    """The 0-d interval ``[lo, hi]`` of two Python floats (no check, no numpy array)."""
    x: Interval = _new(Interval)
    x._lo = lo
    x._hi = hi
    return x


def from_arrays(lo: Float, hi: Float) -> Interval:
    """The interval of two float64 endpoint arrays of one shape (taken as they are)."""
    x: Interval = _new(Interval)
    x._lo = lo
    x._hi = hi
    return x


def float_pair(x: object) -> tuple[float, float] | None:
    """The endpoints of a 0-d interval or of a number as floats, else ``None``.

    The lean path of the 0-d operations: no numpy call for an interval made from numbers.

    Raises
    ------
    ValueError
        If ``x`` is a NaN number (as :func:`as_interval`).
    """
    if type(x) is Interval:
        lo, hi = x._lo, x._hi
        if type(lo) is float:
            return lo, hi  # type: ignore[return-value]
        if lo.ndim == 0:  # type: ignore[union-attr]
            return float(lo), float(hi)
        return None
    if type(x) is int:
        return _int_bound(x, False), _int_bound(x, True)
    if type(x) is float:
        v = x
        if v != v:
            raise ValueError("cannot make a point interval of NaN")
        return v, v
    return None


def as_interval(x: IntervalLike) -> Interval:
    """Return ``x`` as an :class:`Interval`; numbers become exact point intervals.

    Raises
    ------
    ValueError
        If ``x`` holds NaN (NaN is not a number premo can enclose).
    """
    if isinstance(x, Interval):
        return x
    lo, hi = endpoints(x, False), endpoints(x, True)
    if np.isnan(lo).any():
        raise ValueError("cannot make a point interval of NaN")
    return Interval(lo, hi)


def stack(arrays: Sequence[IntervalLike], axis: int = 0) -> Interval:
    """Join intervals (or numbers) along a new axis, like :func:`numpy.stack`."""
    ivs = [as_interval(a) for a in arrays]
    return Interval(np.stack([v.lo for v in ivs], axis), np.stack([v.hi for v in ivs], axis))


def concatenate(arrays: Sequence[IntervalLike], axis: int = 0) -> Interval:
    """Join intervals (or numbers) along an existing axis, like :func:`numpy.concatenate`."""
    ivs = [as_interval(a) for a in arrays]
    return Interval(
        np.concatenate([v.lo for v in ivs], axis), np.concatenate([v.hi for v in ivs], axis)
    )


def where(cond: ArrayLike, x: IntervalLike, y: IntervalLike) -> Interval:
    """Elementwise choice ``x if cond else y``, like :func:`numpy.where`."""
    xi, yi = as_interval(x), as_interval(y)
    c = np.asarray(cond, dtype=bool)
    return Interval(np.where(c, xi.lo, yi.lo), np.where(c, xi.hi, yi.hi))


def broadcast_arrays(*args: IntervalLike) -> list[Interval]:
    """Broadcast intervals against each other, like :func:`numpy.broadcast_arrays`."""
    ivs = [as_interval(a) for a in args]
    shape = np.broadcast_shapes(*(v.shape for v in ivs))
    return [v if v.shape == shape else v.broadcast_to(shape) for v in ivs]
