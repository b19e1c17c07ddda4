"""Machinery of the interval kernels that rounds nothing itself.

- the compiled error-free transformations (TwoSum, Veltkamp's split, Dekker's product) give
  the exact error of a rounded sum or product; :mod:`premo.interval.rounding` uses its sign
  to choose the directed result, so the rounding decision stays there;
- :func:`any_true` / :func:`all_true` test masks without numpy's 0-d overhead, and
  :func:`blockwise` runs numpy code on cache-sized blocks of large arrays (for the numpy
  code outside the interval core).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.interval.jit import kernel

Float = NDArray[np.float64]

__all__ = [
    "BLOCK",
    "EFT_MAX",
    "EFT_MIN",
    "all_true",
    "any_true",
    "blockwise",
    "eft_ok_s",
    "two_prod_err_s",
    "two_sum_err_s",
]

#: elements per block (measured best: its temporaries stay in L1/L2 and in malloc's heap)
BLOCK = 8192
# error-free products are exact when no partial product underflows or overflows
EFT_MIN = 2.0**-900
EFT_MAX = 2.0**990
_SPLIT = 134217729.0  # 2**27 + 1, Veltkamp's splitter for binary64


def blockwise(kernel: Callable[..., tuple[Any, ...]], *arrays: Any) -> tuple[Any, ...]:
    """Run an elementwise ``kernel`` on large same-shape arrays block by block.

    An interval operation is a dozen elementwise passes over its operands; on arrays much
    larger than the cache each pass streams through main memory and allocates a full-size
    temporary. Run on blocks of :data:`BLOCK` elements, the passes stay in cache and the
    temporaries are small. Small or broadcast operands are passed to ``kernel`` whole.
    ``kernel`` must be elementwise (entry ``i`` of each result depends on entry ``i`` of
    the operands only), so both ways give the same bits.
    """
    a0 = arrays[0]
    size = a0.size
    if size < 4 * BLOCK or any(a.shape != a0.shape for a in arrays):
        return kernel(*arrays)
    flats = [np.ravel(a) for a in arrays]
    first = kernel(*(f[:BLOCK] for f in flats))
    outs = [np.empty(size, dtype=np.asarray(r).dtype) for r in first]
    for o, r in zip(outs, first, strict=True):
        o[:BLOCK] = r
    for i in range(BLOCK, size, BLOCK):
        res = kernel(*(f[i : i + BLOCK] for f in flats))
        for o, r in zip(outs, res, strict=True):
            o[i : i + BLOCK] = r
    return tuple(o.reshape(a0.shape) for o in outs)


def any_true(m: NDArray[np.bool_] | np.bool_) -> bool:
    """``m.any()``, without the cost numpy's method has on 0-d values."""
    if isinstance(m, np.ndarray) and m.ndim:
        return bool(m.any())
    return bool(m)


def all_true(m: NDArray[np.bool_] | np.bool_) -> bool:
    """``m.all()``, without the cost numpy's method has on 0-d values."""
    if isinstance(m, np.ndarray) and m.ndim:
        return bool(m.all())
    return bool(m)


# ---------------------------------------------------------------------------------------
# error-free transformations of floats, for the compiled kernels
# ---------------------------------------------------------------------------------------
@kernel
def two_sum_err_s(a: float, b: float, s: float) -> float:
    """The exact error ``a + b - s`` of the rounded sum ``s`` (Knuth's TwoSum)."""
    z = s - a
    return (a - (s - z)) + (b - z)


@kernel
def two_prod_err_s(a: float, b: float, p: float) -> float:
    """The exact error ``a * b - p`` of the rounded product ``p`` (Dekker's product with
    Veltkamp's split), valid where :func:`eft_ok_s` holds."""
    c = _SPLIT * a
    ah = c - (c - a)
    al = a - ah
    d = _SPLIT * b
    bh = d - (d - b)
    bl = b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


@kernel
def eft_ok_s(p: float, a: float, b: float) -> bool:
    """Whether the error-free product of ``a`` and ``b`` with rounded result ``p`` is exact
    (no partial product underflows or overflows)."""
    ap = abs(p)
    # & instead of and: no branches, so that loops calling it vectorise
    return (ap >= EFT_MIN) & (ap <= EFT_MAX) & (abs(a) <= EFT_MAX) & (abs(b) <= EFT_MAX)
