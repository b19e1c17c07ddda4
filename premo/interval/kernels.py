"""Machinery of the interval kernels that rounds nothing itself.

- the compiled error-free transformations (TwoSum, Veltkamp's split, Dekker's product) give
  the exact error of a rounded sum or product; :mod:`premo.interval.rounding` uses its sign
  to choose the directed result, so the rounding decision stays there.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.interval.jit import kernel

Float = NDArray[np.float64]

__all__ = [
    "EFT_MAX",
    "EFT_MIN",
    "eft_ok_s",
    "two_prod_err_s",
    "two_sum_err_s",
]

# error-free products are exact when no partial product underflows or overflows
EFT_MIN = 2.0**-900
EFT_MAX = 2.0**990
_SPLIT = 134217729.0  # 2**27 + 1, Veltkamp's splitter for binary64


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
