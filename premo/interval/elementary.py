"""Elementary functions of intervals (IEEE 1788 section 9.1): exp log sin cos tan asin acos
atan atan2.

Each function is a compiled loop over the endpoint-pair kernels of
:mod:`premo.interval.scalar_elem` (and :mod:`premo.interval.scalar_atan2`), the one
implementation, whose module docstring gives the technique: endpoint values come from the
libm numba calls (glibc's) and are widened by
:func:`premo.interval.rounding.libm_down_scalar` / ``libm_up_scalar``; ``sin`` and ``cos``
also find the interior extrema with a margin, so an extremum is never missed; arguments
beyond :data:`~premo.interval.rounding.TRIG_MAX_ARG` give the safe enclosure ``[-1, 1]``.

Arrays of :data:`PARALLEL_MIN` entries or more run on all cores (``numba.prange``); the
result does not depend on it (every entry is computed by the same scalar kernel).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.interval.arithmetic import _Compiled
from premo.interval.array import (
    Interval,
    IntervalLike,
    as_interval,
    float_pair,
    from_arrays,
    from_floats,
)
from premo.interval.jit import kernel

from numba import prange  # isort: skip  (after jit, which sets numba's environment)

from premo.interval.scalar_atan2 import atan2_ii
from premo.interval.scalar_elem import (
    ACOS,
    ASIN,
    ATAN,
    COS,
    EXP,
    LOG,
    SIN,
    TAN,
    acos_i,
    asin_i,
    atan_i,
    cos_i,
    exp_i,
    log_i,
    sin_i,
    tan_i,
)

Float = NDArray[np.float64]

#: entries from which the loops run in parallel (below it threads cost more than they gain)
PARALLEL_MIN = 1 << 15

# the kernels by function number, for one interval called from Python (through their
# compiled entry points: the dispatcher's type resolution costs more than the function)
_SCALAR: tuple[_Compiled, ...] = tuple(
    _Compiled(f) for f in (sin_i, cos_i, tan_i, exp_i, log_i, asin_i, acos_i, atan_i)
)


@kernel
def _unary_i(op: int, xl: float, xh: float) -> tuple[float, float]:
    """The elementary function number ``op`` of ``[xl, xh]``."""
    if op == SIN:
        return sin_i(xl, xh)
    if op == COS:
        return cos_i(xl, xh)
    if op == TAN:
        return tan_i(xl, xh)
    if op == EXP:
        return exp_i(xl, xh)
    if op == LOG:
        return log_i(xl, xh)
    if op == ASIN:
        return asin_i(xl, xh)
    if op == ACOS:
        return acos_i(xl, xh)
    return atan_i(xl, xh)


@kernel
def _unary_serial(op: int, lo: Float, hi: Float, out_lo: Float, out_hi: Float) -> None:
    for i in range(lo.size):
        out_lo[i], out_hi[i] = _unary_i(op, lo[i], hi[i])


@kernel(parallel=True)
def _unary_parallel(op: int, lo: Float, hi: Float, out_lo: Float, out_hi: Float) -> None:
    for i in prange(lo.size):
        out_lo[i], out_hi[i] = _unary_i(op, lo[i], hi[i])


@kernel
def _atan2_serial(
    ylo: Float, yhi: Float, xlo: Float, xhi: Float, out_lo: Float, out_hi: Float
) -> None:
    for i in range(ylo.size):
        out_lo[i], out_hi[i] = atan2_ii(ylo[i], yhi[i], xlo[i], xhi[i])


@kernel(parallel=True)
def _atan2_parallel(
    ylo: Float, yhi: Float, xlo: Float, xhi: Float, out_lo: Float, out_hi: Float
) -> None:
    for i in prange(ylo.size):
        out_lo[i], out_hi[i] = atan2_ii(ylo[i], yhi[i], xlo[i], xhi[i])


def flat_endpoints(*args: IntervalLike | None) -> tuple[tuple[int, ...], list[Float]]:
    """Broadcast intervals and return the shape and their endpoints as flat C arrays.

    ``None`` stands for the whole line. The arrays are ``lo, hi`` of each argument in
    order, each of ``prod(shape)`` float64 entries (copies only where needed).
    """
    ivs = [None if a is None else as_interval(a) for a in args]
    shape = np.broadcast_shapes(*(v.shape for v in ivs if v is not None))
    flat: list[Float] = []
    for v in ivs:
        if v is None:
            flat += [np.full(shape, -np.inf).ravel(), np.full(shape, np.inf).ravel()]
            continue
        for e in (v.lo, v.hi):
            e = e if e.shape == shape else np.broadcast_to(e, shape)
            flat.append(np.ascontiguousarray(e).ravel())
    return shape, flat


def run_loop(
    serial: Any, parallel: Any, shape: tuple[int, ...], n_out: int, *args: Any
) -> list[Float]:
    """Call the compiled loop ``serial`` (or ``parallel`` on large inputs) on ``args`` and
    ``n_out`` fresh output arrays of ``prod(shape)`` entries; return them shaped."""
    size = math.prod(shape)
    outs = np.empty((n_out, size))  # one allocation for all the endpoint arrays
    (parallel if size >= PARALLEL_MIN else serial)(*args, *outs)
    return [o.reshape(shape) for o in outs]


def _unary(x: IntervalLike, op: int) -> Interval:
    p = float_pair(x)
    if p is not None:  # one 0-d interval: the scalar kernel straight from Python
        return from_floats(*_SCALAR[op].call(p[0], p[1]))
    shape, (lo_x, hi_x) = flat_endpoints(x)
    lo_r, hi_r = run_loop(_unary_serial, _unary_parallel, shape, 2, op, lo_x, hi_x)
    return from_arrays(lo_r, hi_r)


def sin(x: IntervalLike) -> Interval:
    """``sin(x)``, with the maxima at ``pi/2 + 2 k pi`` and minima at ``-pi/2 + 2 k pi``."""
    return _unary(x, SIN)


def cos(x: IntervalLike) -> Interval:
    """``cos(x)``, with the maxima at ``2 k pi`` and minima at ``pi + 2 k pi``."""
    return _unary(x, COS)


def tan(x: IntervalLike) -> Interval:
    """``tan(x)``; the whole line if ``x`` may contain a pole ``pi/2 + k pi``."""
    return _unary(x, TAN)


def exp(x: IntervalLike) -> Interval:
    """``exp(x)`` (monotone; the lower bound is at least 0)."""
    return _unary(x, EXP)


def log(x: IntervalLike) -> Interval:
    """``log(x)`` on ``x ∩ [0, inf]``; ``log(0) = -inf``; empty where ``x <= 0`` entirely."""
    return _unary(x, LOG)


def asin(x: IntervalLike) -> Interval:
    """``asin(x)`` on ``x ∩ [-1, 1]`` (increasing)."""
    return _unary(x, ASIN)


def acos(x: IntervalLike) -> Interval:
    """``acos(x)`` on ``x ∩ [-1, 1]`` (decreasing)."""
    return _unary(x, ACOS)


def atan(x: IntervalLike) -> Interval:
    """``atan(x)`` (increasing, within ``(-pi/2, pi/2)``)."""
    return _unary(x, ATAN)


def atan2(y: IntervalLike, x: IntervalLike) -> Interval:
    """``atan2(y, x)``: the hull of the angles of the points of the box ``y x x``.

    Values lie in ``[-pi, pi]``; ``atan2(0, 0)`` is undefined, so ``[0, 0] x [0, 0]`` is
    empty. A box that meets the negative real axis (the branch cut) gives ``[-pi, pi]``.
    """
    shape, flat = flat_endpoints(y, x)
    lo, hi = run_loop(_atan2_serial, _atan2_parallel, shape, 2, *flat)
    return from_arrays(lo, hi)
