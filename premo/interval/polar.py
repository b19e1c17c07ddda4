"""A certified enclosure of the orthogonal polar factor of an interval matrix.

A rotation written with rounded decimals is not orthogonal; what it stands for is its
nearest orthogonal matrix, the polar factor ``U`` of ``M = U H``. For every ``M`` with
``||M^T M - I||_2 <= delta < 1`` the singular values satisfy ``|s^2 - 1| <= delta``, so

    ||M - U||_2 = max |s - 1| = max |s^2 - 1| / (s + 1) <= delta / (1 + sqrt(1 - delta)),

and every entry of ``U`` lies within that radius of the entry of ``M``. The orthogonality
defect is enclosed over the whole box in interval arithmetic and bounded by its Frobenius
norm, so the result holds the polar factor of every matrix in the box.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from premo.interval import arithmetic as ar
from premo.interval.array import Interval

__all__ = ["orthogonality_defect", "polar_enclosure"]


def orthogonality_defect(m: Interval) -> float:
    """An upper bound of ``||M^T M - I||_2`` over the interval matrix ``m`` (n, n)."""
    n = m.shape[-1]
    total = Interval(np.zeros(()), np.zeros(()))
    for i in range(n):
        for j in range(i, n):
            if i == j:
                entry = ar.sub(ar.sum(ar.sqr(m[:, i]), axis=0), 1.0)
            else:
                entry = ar.sum(ar.mul(m[:, i], m[:, j]), axis=0)
            mag = ar.mag(entry)
            term = ar.sqr(Interval(mag, mag))
            # the off-diagonal entries appear twice in the symmetric defect matrix
            total = ar.add(total, term if i == j else ar.mul(term, 2.0))
    return float(ar.sqrt(total).hi)


def _exactly_orthogonal(a: np.ndarray) -> bool:
    """Whether the float matrix ``a`` is exactly orthogonal (rational arithmetic): it is
    then its own polar factor (a permutation with signs, or ``[[0.6, -0.8], ...]`` written
    in binary-exact entries)."""
    q = [[Fraction(float(x)) for x in row] for row in a]
    n = len(q)
    return all(
        sum((q[k][i] * q[k][j] for k in range(n)), Fraction(0)) == (1 if i == j else 0)
        for i in range(n)
        for j in range(n)
    )


def polar_enclosure(m: Interval) -> Interval:
    """Entrywise enclosure of the orthogonal polar factor of every matrix in ``m``.

    Parameters
    ----------
    m : Interval, shape (n, n)
        A box of nearly orthogonal matrices.

    Returns
    -------
    Interval, shape (n, n)
        Contains ``U`` with ``M = U H`` (``U`` orthogonal, ``H`` symmetric positive
        definite) for every ``M`` in ``m``; entries within ``[-1, 1]``.

    Raises
    ------
    ValueError
        If the defect bound reaches 1 (a matrix of the box may be singular).
    """
    if np.array_equal(m.lo, m.hi) and _exactly_orthogonal(m.lo):
        return Interval(m.lo.copy(), m.hi.copy())
    delta = orthogonality_defect(m)
    if not delta < 1.0:
        raise ValueError(f"not nearly orthogonal (defect bound {delta:.3g} >= 1)")
    d = Interval(np.array(delta), np.array(delta))
    radius = float(ar.div(d, ar.add(1.0, ar.sqrt(ar.sub(1.0, d)))).hi)
    wide = ar.add(m, Interval(np.array(-radius), np.array(radius)))
    return Interval(np.maximum(wide.lo, -1.0), np.minimum(wide.hi, 1.0))
