"""Compiled batched interval matrix product (the kernel of :func:`premo.interval.linalg.matmul`).

Entry ``(i, j)`` of ``A B`` is the sum over ``l`` of the interval products
``[a_il] [b_lj]``. The endpoint products and their sums are formed in round-to-nearest and
widened once by the a priori bound ``c * sum_l mag(a_il) mag(b_lj) + const`` of all their
rounding errors (constants from :func:`premo.interval.linalg._bound_constants`, the
analysis in the module docstring of :mod:`premo.interval.linalg`), evaluated with the
upward steps of :mod:`premo.interval.rounding`. An entry where that meets a non-finite
number (infinite endpoints, ``0 * inf``, empty operands, overflow) is recomputed term by
term with :func:`premo.interval.scalar.mul_ii` and :func:`~premo.interval.scalar.add_ii`
(IEEE 1788 semantics). Every entry depends on its own row and column only, so a batch
gives the same bits as its members one by one, and the same bits as the numpy
implementation this replaces.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.jit import kernel

from numba import prange  # isort: skip  (after jit, which sets numba's environment)

from premo.interval.scalar import add_ii, mul_ii

Float = NDArray[np.float64]

__all__ = ["matmul_block", "matmul_parallel", "matmul_serial"]


@kernel
def _careful_entry(
    alo: Float, ahi: Float, blo: Float, bhi: Float, ia: int, ib: int, i: int, j: int, tight: bool
) -> tuple[float, float]:
    """Entry ``(i, j)`` with every operation rounded by the interval kernels."""
    lo, hi = 0.0, 0.0
    for q in range(alo.shape[2]):
        pl, ph = mul_ii(alo[ia, i, q], ahi[ia, i, q], blo[ib, q, j], bhi[ib, q, j], tight)
        lo, hi = add_ii(lo, hi, pl, ph, tight)
    return lo, hi


@kernel
def matmul_block(
    alo: Float,
    ahi: Float,
    blo: Float,
    bhi: Float,
    c: float,
    const: float,
    tight: bool,
    out: Float,
    start: int,
    stop: int,
) -> None:
    """``out[:, t] = a[t] @ b[t]`` for ``start <= t < stop``: endpoint arrays of shapes
    (batch_a, n, k), (batch_b, k, m) (a batch of 1 broadcasts) and ``out`` of shape
    (2, batch, n, m), the lower then the upper endpoints.

    ``c`` and ``const`` are the rounded-up constants of the error bound for the inner
    dimension ``k``; ``tight`` the rounding mode of the bound's steps.
    """
    step_a = 1 if alo.shape[0] > 1 else 0
    step_b = 1 if blo.shape[0] > 1 else 0
    for t in range(start, stop):
        ia, ib = t * step_a, t * step_b
        for i in range(out.shape[2]):
            for j in range(out.shape[3]):
                s_lo = 0.0
                s_hi = 0.0
                mag = 0.0
                for q in range(alo.shape[2]):
                    xl, xh = alo[ia, i, q], ahi[ia, i, q]
                    yl, yh = blo[ib, q, j], bhi[ib, q, j]
                    p1, p2, p3, p4 = xl * yl, xl * yh, xh * yl, xh * yh
                    # min and max of correctly rounded products are the rounded min and max
                    s_lo += min(min(p1, p2), min(p3, p4))
                    s_hi += max(max(p1, p2), max(p3, p4))
                    # mag(a_iq) mag(b_qj): an infinite endpoint makes it inf or NaN
                    # (inf * 0), an empty term (NaN, NaN) NaN: such entries are redone
                    mag += max(-xl, xh) * max(-yl, yh)
                err = r.add_scalar(r.mul_scalar(c, mag, True, tight), const, True, tight)
                lo = r.add_scalar(s_lo, -err, False, tight)
                hi = r.add_scalar(s_hi, err, True, tight)
                if not (math.isfinite(lo) and math.isfinite(hi) and math.isfinite(mag)):
                    # infinities, 0 * inf, empties or overflow: IEEE 1788 term by term
                    lo, hi = _careful_entry(alo, ahi, blo, bhi, ia, ib, i, j, tight)
                out[0, t, i, j] = lo
                out[1, t, i, j] = hi


@kernel
def matmul_serial(
    alo: Float,
    ahi: Float,
    blo: Float,
    bhi: Float,
    c: float,
    const: float,
    tight: bool,
    out: Float,
) -> None:
    """``out = a @ b`` over the whole batch (see :func:`matmul_block`)."""
    matmul_block(alo, ahi, blo, bhi, c, const, tight, out, 0, out.shape[1])


#: matrices per parallel task
_CHUNK = 1024


@kernel(parallel=True)
def matmul_parallel(
    alo: Float,
    ahi: Float,
    blo: Float,
    bhi: Float,
    c: float,
    const: float,
    tight: bool,
    out: Float,
) -> None:
    """:func:`matmul_serial` with chunks of the batch spread over the cores."""
    size = out.shape[1]
    for p in prange((size + _CHUNK - 1) // _CHUNK):
        stop = min(size, (p + 1) * _CHUNK)
        matmul_block(alo, ahi, blo, bhi, c, const, tight, out, p * _CHUNK, stop)
