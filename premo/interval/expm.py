"""Interval matrix exponential: Taylor polynomial, remainder bound, scaling and squaring.

The method of the source thesis, section 4.5 (eqs. 4.25-4.31, after Goldsztejn): for an
interval matrix ``[A]`` (shape ``(..., n, n)``),

1. scale: ``[S] = [A] / 2**alpha``;
2. Taylor polynomial of order ``k`` by Horner's scheme,
   ``H([S], k) = I + [S] (I + [S]/2 (... (I + [S]/k)))`` (eq. 4.29), an interval
   evaluation, so it contains ``H(S, k)`` for every ``S in [S]``;
3. remainder: for every ``S`` with ``||S||_inf <= s < k + 2``, every entry of
   ``exp(S) - H(S, k)`` is at most ``rho(s, k) = s**(k+1) / ((k+1)! (1 - s/(k+2)))`` in
   magnitude (eq. 4.26), so ``exp(S) in H([S], k) + rho [-1, 1]`` (eqs. 4.27-4.28), with
   ``s`` an upper bound of ``max_i sum_j mag([S]_ij)``;
4. square ``alpha`` times (eq. 4.30): ``exp(A) = exp(A / 2**alpha) ** (2**alpha)``, each
   squaring an interval matrix product, which contains the square of every member.

Every step is an interval operation of :mod:`premo.interval` (outward rounded in
:mod:`premo.interval.rounding`) and ``rho`` is evaluated with the upward kernels, so the
result contains ``exp(A)`` for every real ``A in [A]``: in particular
``scipy.linalg.expm`` of every point matrix inside, up to scipy's own rounding error.

The condition ``k + 2 > ||[S]||_inf`` (thesis eq. 4.27) is enforced: with ``squarings``
given explicitly and the condition violated, :func:`expm` raises ``ValueError``; with
``squarings=None`` (the default) it picks the number of squarings itself, the smallest
``alpha`` for which the scaled norm satisfies the condition and ``rho`` is below
``2**-53`` (so that the truncation error is at the level of float rounding).

Width. Each squaring roughly doubles the radius accumulated so far, and the Horner
evaluation of an interval matrix overestimates more the higher its order (dependency
effect). Measured with the automatic scaling: for point 4x4 matrices with entries in
[-3, 3] the median width is 7500, 900, 220 ulps of the largest entry for k = 6, 10, 16
(worst of 300 samples at k = 10: 3300 ulps); for 3x3 twists ``hat(w)`` with radii 1e-3,
k = 10 gives the narrowest result of k = 6, 10, 16, 24, hence the default. A fixed small
``(k, alpha)`` such as the thesis's ``(5, 5)`` is sound but can be much wider when
``||A||`` is large. ``scipy.linalg.expm`` is itself off by up to about ``1e-12``
relative on some matrices (``[[2, 2], [2, 2]]``), which is why the tests compare point
matrices with 200-bit mpmath and use scipy at the corners of matrices with real radii.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.array import Interval, IntervalLike, as_interval
from premo.interval.linalg import matmul, norm_inf_upper

Float = NDArray[np.float64]


def _c(x: float) -> Float:
    """A number as a 0-d float64 array (the rounding kernels take arrays)."""
    return np.asarray(x, dtype=np.float64)


#: default Taylor order (thesis examples use k = 5; 10 needs fewer squarings at 2**-53)
DEFAULT_ORDER = 10
#: target bound of the truncation error when ``squarings`` is chosen automatically
RHO_TARGET = 2.0**-53
_MAX_AUTO_SQUARINGS = 1100  # 2**1100 > any finite float norm


def remainder_bound(norm: Float | float, order: int) -> Float:
    """Upper bound ``rho(s, k)`` of the Taylor remainder entries (thesis eq. 4.26).

    Parameters
    ----------
    norm : float or ndarray
        Upper bounds ``s`` of ``||S||_inf``; each must satisfy ``s < order + 2``.
    order : int
        Taylor order ``k >= 0``.

    Returns
    -------
    ndarray
        ``s**(k+1) / ((k+1)! (1 - s/(k+2)))`` rounded up; ``inf`` where ``s >= k + 2``
        (no bound).
    """
    s = np.asarray(norm, dtype=np.float64)
    # s**(k+1) / (k+1)! as a product of the factors s / i, each rounded up (all >= 0)
    num = np.ones_like(s)
    for i in range(1, order + 2):
        num = r.mul_up(num, r.div_up(s, _c(i)))
    den = r.sub_down(_c(1.0), r.div_up(s, _c(order + 2)))
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(den > 0, r.div_up(num, np.where(den > 0, den, 1.0)), np.inf)
    return np.asarray(rho, dtype=np.float64)


def _div_pos(x: Interval, j: int) -> Interval:
    """``x / j`` for a positive integer ``j`` (monotone: endpoint by endpoint)."""
    if j == 1:
        return x
    d = _c(float(j))
    return Interval(r.div_down(x.lo, d), r.div_up(x.hi, d))


def _add_identity(x: Interval) -> Interval:
    """``x + I``: only the diagonal changes (adding the exact zeros elsewhere is a no-op)."""
    n = x.shape[-1]
    d = np.arange(n)
    lo, hi = x.lo.copy(), x.hi.copy()
    one = _c(1.0)
    lo[..., d, d] = r.add_down(lo[..., d, d], one)
    hi[..., d, d] = r.add_up(hi[..., d, d], one)
    return Interval(lo, hi)


def _auto_squarings(norm: float, order: int) -> int:
    for alpha in range(_MAX_AUTO_SQUARINGS):
        s = float(r.mul_up(_c(norm), _c(2.0**-alpha)))
        if s < order + 2 and float(remainder_bound(s, order)) <= RHO_TARGET:
            return alpha
    raise ValueError(f"expm: no scaling found for norm {norm!r}")  # pragma: no cover


def expm(a: IntervalLike, order: int = DEFAULT_ORDER, squarings: int | None = None) -> Interval:
    """Enclosure of ``{exp(A) : A in a}`` for interval matrices (thesis eq. 4.31).

    Parameters
    ----------
    a : Interval or array_like, shape (..., n, n)
        Interval matrices; leading axes are a batch (evaluated together, vectorized).
        Entries must be bounded. Numbers are exact point matrices.
    order : int, default 10
        Taylor order ``k >= 1`` of the Horner polynomial (eq. 4.29).
    squarings : int or None, default None
        Number of squarings ``alpha >= 0`` (the matrix is scaled by ``2**-alpha``). ``None``
        chooses the smallest ``alpha`` with ``k + 2 > ||a||_inf / 2**alpha`` and a remainder
        bound ``rho <= 2**-53``, one ``alpha`` for the whole batch (its largest norm).

    Returns
    -------
    Interval, shape (..., n, n)
        Contains ``exp(A)`` for every real matrix ``A`` in ``a``. Batch members with an
        empty entry give all-empty matrices.

    Raises
    ------
    ValueError
        If ``a`` is not a batch of square matrices, has unbounded entries, ``order < 1``,
        ``squarings < 0``, or ``squarings`` is given and ``(k + 2) > ||a / 2**alpha||_inf``
        fails for some batch member (thesis eq. 4.27).
    """
    ai = as_interval(a)
    if ai.ndim < 2 or ai.shape[-1] != ai.shape[-2]:
        raise ValueError(f"expm: expected square matrices, shape (..., n, n), got {ai.shape}")
    if int(order) != order or order < 1:
        raise ValueError(f"expm: order must be an integer >= 1, got {order!r}")
    if squarings is not None and (int(squarings) != squarings or squarings < 0):
        raise ValueError(f"expm: squarings must be an integer >= 0 or None, got {squarings!r}")
    order = int(order)
    norm = norm_inf_upper(ai)
    empty = np.isnan(norm)
    if np.isinf(norm).any():
        raise ValueError("expm: the interval matrix has unbounded entries (no enclosure)")
    if empty.any():
        # compute on the others; empty members are restored at the end
        ai = Interval(
            np.where(empty[..., None, None], 0.0, ai.lo),
            np.where(empty[..., None, None], 0.0, ai.hi),
        )
        norm = np.where(empty, 0.0, norm)
    worst = float(np.max(norm)) if norm.size else 0.0
    if squarings is None:
        alpha = _auto_squarings(worst, order)
    else:
        alpha = int(squarings)
    scale = _c(2.0**-alpha)
    s_norm = r.mul_up(norm, scale)
    bad = ~(s_norm < order + 2)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        raise ValueError(
            f"expm: the condition (k+2) > ||S||_inf of the remainder bound fails: "
            f"k={order}, ||S||_inf <= {float(s_norm[idx])!r} after {alpha} squarings "
            f"(batch index {idx}); raise order or squarings, or pass squarings=None"
        )
    # scale > 0, so endpoint by endpoint (exact unless the result underflows)
    s = ai if alpha == 0 else Interval(r.mul_down(ai.lo, scale), r.mul_up(ai.hi, scale))
    # Horner: H = I + S/k, then H = I + (S/j) H for j = k-1, ..., 1 (eq. 4.29)
    h = _add_identity(_div_pos(s, order))
    for j in range(order - 1, 0, -1):
        h = _add_identity(matmul(_div_pos(s, j), h))
    rho = remainder_bound(s_norm, order)[..., None, None]
    x = Interval(r.sub_down(h.lo, rho), r.add_up(h.hi, rho))
    for _ in range(alpha):
        x = matmul(x, x)
    if empty.any():
        e = empty[..., None, None]
        x = Interval(np.where(e, np.nan, x.lo), np.where(e, np.nan, x.hi))
    return x
