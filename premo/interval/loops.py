"""Compiled loops of the interval core over flat endpoint arrays.

Each loop applies one operation of :mod:`premo.interval.scalar` to every entry of
C-contiguous 1-d endpoint arrays of one length (the caller broadcasts and flattens) and
writes the result endpoints into the arrays ``lo`` and ``hi`` it is given. Entry ``i`` is
the scalar operation of entry ``i``, so a batch gives the same bits as its members one by
one.

The products and squares run in two passes: the first computes every entry with the
branch-free main path (``*_main`` in :mod:`premo.interval.scalar`, which LLVM vectorises)
and marks the entries it cannot take (zero or infinite bounds, underflow, empties, ties in
tight mode); the second redoes only those with the full scalar operation, which takes the
same main path first, so both passes give the scalar's bits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval import scalar as sc
from premo.interval.jit import kernel

Float = NDArray[np.float64]

# operation codes of the loops that share one kernel (cheap, rarely hot operations)
NEG, ABS, SQRT, RECIP = 0, 1, 2, 3
MIN, MAX, DIV = 0, 1, 2


@kernel
def add_loop(al: Float, ah: Float, bl: Float, bh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = a + b`` entry by entry (:func:`premo.interval.scalar.add_ii`)."""
    if tight:
        for i in range(lo.size):
            lo[i], hi[i] = sc.add_ii(al[i], ah[i], bl[i], bh[i], True)
    else:
        for i in range(lo.size):
            lo[i], hi[i] = sc.add_ii(al[i], ah[i], bl[i], bh[i], False)


@kernel
def sub_loop(al: Float, ah: Float, bl: Float, bh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = a - b`` entry by entry (:func:`premo.interval.scalar.sub_ii`)."""
    if tight:
        for i in range(lo.size):
            lo[i], hi[i] = sc.sub_ii(al[i], ah[i], bl[i], bh[i], True)
    else:
        for i in range(lo.size):
            lo[i], hi[i] = sc.sub_ii(al[i], ah[i], bl[i], bh[i], False)


@kernel
def mul_loop(al: Float, ah: Float, bl: Float, bh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = a * b`` entry by entry (:func:`premo.interval.scalar.mul_ii`)."""
    n = lo.size
    careful = np.empty(n, dtype=np.bool_)
    count = 0
    if tight:
        for i in range(n):
            lo[i], hi[i], ok = sc.mul_tight_main(al[i], ah[i], bl[i], bh[i])
            careful[i] = not ok
            count += not ok
    else:
        for i in range(n):
            lo[i], hi[i], ok = sc.mul_fast_main(al[i], ah[i], bl[i], bh[i])
            careful[i] = not ok
            count += not ok
    if count:
        for i in range(n):
            if careful[i]:
                lo[i], hi[i] = sc.mul_ii(al[i], ah[i], bl[i], bh[i], tight)


@kernel
def sqr_loop(xl: Float, xh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = x**2`` entry by entry (:func:`premo.interval.scalar.sqr_i`)."""
    n = lo.size
    if not tight:
        for i in range(n):
            lo[i], hi[i] = sc.sqr_i(xl[i], xh[i], False)
        return
    careful = np.empty(n, dtype=np.bool_)
    count = 0
    for i in range(n):
        lo[i], hi[i], ok = sc.sqr_tight_main(xl[i], xh[i])
        careful[i] = not ok
        count += not ok
    if count:
        for i in range(n):
            if careful[i]:
                lo[i], hi[i] = sc.sqr_i(xl[i], xh[i], True)


@kernel
def binary_loop(
    op: int, al: Float, ah: Float, bl: Float, bh: Float, lo: Float, hi: Float, tight: bool
) -> None:
    """``lo, hi = op(a, b)`` for ``op`` in ``MIN MAX DIV``."""
    for i in range(lo.size):
        a0, a1, b0, b1 = al[i], ah[i], bl[i], bh[i]
        if op == MIN:
            lo[i], hi[i] = sc.min_ii(a0, a1, b0, b1)
        elif op == MAX:
            lo[i], hi[i] = sc.max_ii(a0, a1, b0, b1)
        else:
            lo[i], hi[i] = sc.div_ii(a0, a1, b0, b1, tight)


@kernel
def unary_loop(op: int, xl: Float, xh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = op(x)`` for ``op`` in ``NEG ABS SQRT RECIP``."""
    for i in range(lo.size):
        a, b = xl[i], xh[i]
        if op == NEG:
            lo[i], hi[i] = sc.neg_i(a, b)
        elif op == ABS:
            lo[i], hi[i] = sc.abs_i(a, b)
        elif op == SQRT:
            lo[i], hi[i] = sc.sqrt_i(a, b, tight)
        else:
            lo[i], hi[i] = sc.recip_i(a, b, tight)


@kernel
def pown_loop(xl: Float, xh: Float, n: int, lo: Float, hi: Float, tight: bool) -> None:
    """``lo, hi = x**n`` entry by entry (:func:`premo.interval.scalar.pown_i`)."""
    for i in range(lo.size):
        lo[i], hi[i] = sc.pown_i(xl[i], xh[i], n, tight)


@kernel
def sum_loop(xl: Float, xh: Float, lo: Float, hi: Float, tight: bool) -> None:
    """Column sums of the ``(k, m)`` endpoint arrays, every partial sum rounded outward.

    The sum runs in the order of the rows (``((x0 + x1) + x2) + ...``) for every column.
    """
    for j in range(lo.size):
        s_lo = xl[0, j]
        s_hi = xh[0, j]
        for i in range(1, xl.shape[0]):
            s_lo = r.add_scalar(s_lo, xl[i, j], False, tight)
            s_hi = r.add_scalar(s_hi, xh[i, j], True, tight)
        lo[j] = s_lo
        hi[j] = s_hi
