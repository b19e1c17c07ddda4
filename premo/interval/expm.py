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
``2**-53`` (so that the truncation error is at the level of float rounding). It chooses
for each matrix of a batch on its own: a member's enclosure is the same bits alone and in
any batch.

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

import functools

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


def _scaled_ok(s: Float, order: int) -> NDArray[np.bool_]:
    """Where a scaled norm bound ``s`` meets the automatic choice's conditions."""
    return (s < order + 2) & (remainder_bound(s, order) <= RHO_TARGET)


@functools.lru_cache(maxsize=64)
def _largest_ok_norm(order: int, mode: str) -> float:
    """The largest float ``s`` with ``s < k + 2`` and ``rho(s, k) <= RHO_TARGET``.

    Both conditions are monotone in ``s`` (the bound is a product and quotient of
    rounded-up factors, and rounding is monotone), so they hold exactly for the floats up
    to this one; bisection on the bit patterns of the positive floats finds it. ``mode``
    keys the cache by the rounding mode, which the upward kernels depend on.
    """
    lo, hi = 0, int(np.float64(order + 2).view(np.int64))  # ok(0) holds, ok(k + 2) fails
    while hi - lo > 1:
        m = (lo + hi) // 2
        if bool(_scaled_ok(np.asarray(m, dtype=np.int64).view(np.float64), order)):
            lo = m
        else:
            hi = m
    return float(np.asarray(lo, dtype=np.int64).view(np.float64))


def _auto_squarings(norm: Float, order: int) -> NDArray[np.int64]:
    """Per matrix, the smallest ``alpha`` whose scaled norm ``norm * 2**-alpha`` (rounded
    up) meets the conditions of :func:`_largest_ok_norm`.

    Chosen matrix by matrix, so that a member's enclosure does not depend on the other
    members of its batch. A first guess from the binary exponents is corrected by at
    most a step or two each way (the test is monotone in ``alpha``).
    """
    s_max = _largest_ok_norm(order, r.get_rounding())
    nrm = np.asarray(norm, dtype=np.float64)
    guess = np.ceil(np.log2(np.where(nrm > 0, nrm, 1.0)) - np.log2(s_max))
    alpha = np.clip(guess, 0, _MAX_AUTO_SQUARINGS).astype(np.int64)

    def fits(a: NDArray[np.int64]) -> NDArray[np.bool_]:
        return np.asarray(r.mul_up(nrm, np.ldexp(1.0, -a)) <= s_max)

    for _ in range(_MAX_AUTO_SQUARINGS):
        short = ~fits(alpha)
        if not short.any():
            break
        alpha = np.where(short, alpha + 1, alpha)
    for _ in range(_MAX_AUTO_SQUARINGS):
        less = np.maximum(alpha - 1, 0)
        over = (alpha > 0) & fits(less)
        if not over.any():
            break
        alpha = np.where(over, less, alpha)
    return alpha


def _square_each(x: Interval, alpha: NDArray[np.int64]) -> Interval:
    """Square each matrix of the batch ``alpha`` times (its own count).

    Round ``j`` squares only the members with ``alpha > j``: the others are final, and a
    member's result is that of the same squarings run on it alone.
    """
    lo, hi = x.lo, x.hi
    for j in range(int(alpha.max()) if alpha.size else 0):
        need = alpha > j
        if need.all():
            y = matmul(Interval(lo, hi), Interval(lo, hi))
            lo, hi = y.lo, y.hi
            continue
        sub = Interval(lo[need], hi[need])
        y = matmul(sub, sub)
        lo, hi = lo.copy(), hi.copy()
        lo[need], hi[need] = y.lo, y.hi
    return Interval(lo, hi)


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
        bound ``rho <= 2**-53``, for each matrix of the batch on its own (so a member's
        enclosure does not depend on the others in its batch).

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
    if squarings is None:
        alpha = _auto_squarings(norm, order)
    else:
        alpha = np.full(norm.shape, int(squarings), dtype=np.int64)
    scale = np.ldexp(1.0, -alpha)  # exact powers of two (0 beyond 2**-1074)
    s_norm = r.mul_up(norm, scale)
    bad = ~(s_norm < order + 2)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0]) if bad.ndim else ()
        raise ValueError(
            f"expm: the condition (k+2) > ||S||_inf of the remainder bound fails: "
            f"k={order}, ||S||_inf <= {float(s_norm[idx])!r} after {int(alpha[idx])} "
            f"squarings (batch index {idx}); raise order or squarings, or pass squarings=None"
        )
    # scale > 0, so endpoint by endpoint (exact unless the result underflows); members
    # that need no scaling keep their entries as they are
    sc = scale[..., None, None]
    unscaled = (alpha == 0)[..., None, None]
    s = Interval(
        np.where(unscaled, ai.lo, r.mul_down(ai.lo, sc)),
        np.where(unscaled, ai.hi, r.mul_up(ai.hi, sc)),
    )
    # Horner: H = I + S/k, then H = I + (S/j) H for j = k-1, ..., 1 (eq. 4.29)
    h = _add_identity(_div_pos(s, order))
    for j in range(order - 1, 0, -1):
        h = _add_identity(matmul(_div_pos(s, j), h))
    rho = remainder_bound(s_norm, order)[..., None, None]
    x = _square_each(Interval(r.sub_down(h.lo, rho), r.add_up(h.hi, rho)), alpha)
    if empty.any():
        e = empty[..., None, None]
        x = Interval(np.where(e, np.nan, x.lo), np.where(e, np.nan, x.hi))
    return x
