"""Interval vectors and matrices: products, the interval 2-norm, cross product, hat/vee.

Vectors and matrices are :class:`~premo.interval.Interval` arrays whose last one or two axes
are the vector or matrix axes; leading axes are a batch and broadcast like numpy. Numbers
and float arrays are taken as exact point intervals.

Two matrix products are offered; both enclose ``{A B : A in [A], B in [B]}``.

:func:`matmul` (endpoint product)
    Entry ``(i, j)`` is the sum over ``l`` of the exact interval products
    ``[a_il] [b_lj]`` (each the hull of the four endpoint products), which in exact
    arithmetic *is* the range of the entry, because the terms share no variable. Floating
    point: the endpoint products and their sums are formed in round-to-nearest and then
    widened once by an a priori bound of all their rounding errors (Higham, *Accuracy and
    Stability of Numerical Algorithms*, 2nd ed., section 3.1): a sum of ``k`` correctly
    rounded products computed in any order is within ``gamma_k * sum_l |q_l| + k * eta``
    of the exact sum, where ``gamma_k = k u / (1 - k u)``, ``u = 2**-53`` and
    ``eta = 2**-1074`` covers underflow. ``|q_l| <= mag(a_il) mag(b_lj)``, so one bound
    ``gamma_k |A| |B|`` serves both endpoints; it is itself evaluated with the upward
    kernels of :mod:`premo.interval.rounding`. Rounding to nearest is monotone, so the
    minimum of the rounded products is the rounded minimum, which makes the scheme exact in
    its case analysis. The result is at most about ``2 gamma_k (|A| |B|)_ij`` wider than the
    exact range, whatever the rounding mode. Entries with infinite endpoints, ``0 * inf``
    or empty operands (anything where the fast path meets a non-finite number) are
    recomputed with :func:`premo.interval.mul` and :func:`premo.interval.add`, which
    implement IEEE 1788 semantics (``[0, 0] * entire = [0, 0]``; an empty term makes the
    entry empty).

:func:`matmul_midrad` (midpoint-radius product, Rump 1999)
    With ``[A] = <mA, rA>`` and ``[B] = <mB, rB>`` (midpoints and radii rounded up), the
    product is ``<mA mB, |mA| rB + rA (|mB| + rB)>`` plus the rounding error of ``mA mB``,
    each matrix product a plain float64 product (BLAS for large matrices) bounded by the
    same ``gamma_k`` argument. It costs three float products and is the fast choice for
    large matrices. Its radius overestimates the exact range's radius by at most a factor
    1.5 (S. M. Rump, "Fast and parallel interval arithmetic", BIT 39(3), 1999, for exact
    arithmetic; the rounding error terms come on top). For a point matrix times an
    interval matrix both products have the same radius; the factor 1.5 is reached when
    both factors are as wide as they are far from zero, e.g. ``[0, 2] * [0, 2]``: range
    ``[0, 4]``, midpoint-radius ``<1, 1> * <1, 1> = <1, 3>``. Blocks with infinite or
    empty entries go to the endpoint product.

Speed: both products loop over the inner dimension ``k`` only. The batch is cut into
cache-sized blocks (``2**15`` result entries) that are transposed to a batch-last layout, so
that every numpy inner loop runs along the batch, not along a length-3 or 4 matrix axis.
For batches of tiny matrices the endpoint product is the faster of the two (the
midpoint-radius product does more rounding passes); for large unbatched matrices the
midpoint-radius product, which calls BLAS, is the faster.

Assumption (besides those of :mod:`premo.interval.rounding`): numpy's float matrix product
is a classical inner-product algorithm (any summation order, with or without fused
multiply-add; not Strassen-like), which the ``gamma_k`` bound covers.
"""

from __future__ import annotations

import builtins
import functools
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval.arithmetic import _Compiled, add, mul, sqr, sqrt, sub
from premo.interval.arithmetic import sum as isum
from premo.interval.array import (
    Interval,
    IntervalLike,
    as_interval,
    from_arrays,
    install_operators,
    stack,
)
from premo.interval.elementary import PARALLEL_MIN
from premo.interval.scalar_linalg import matmul_parallel, matmul_serial
from premo.interval.sets import mid

Float = NDArray[np.float64]


def _c(x: float) -> Float:
    """A number as a 0-d float64 array (the rounding kernels take arrays)."""
    return np.asarray(x, dtype=np.float64)


_U = 2.0**-53
# up to this inner dimension a loop of broadcast products beats numpy's batched matmul
_LOOP_MAX_K = 16


# ------------------------------------------------------------------ rounding error bounds
@functools.lru_cache(maxsize=256)
def gamma(k: int) -> float:
    """Upper bound of ``gamma_k = k u / (1 - k u)``, ``u = 2**-53`` (Higham's constant).

    Raises
    ------
    ValueError
        If ``k u >= 1/2`` (no useful bound; ``k >= 2**52``).
    """
    ku = r.mul_up(_c(k), _c(_U))
    if not ku < 0.5:
        raise ValueError(f"inner dimension k={k} too large for a rounding error bound")
    return float(r.div_up(ku, r.sub_down(_c(1.0), ku)))


# ------------------------------------------------------------------ shapes and blocking
def _promote(a: Interval, b: Interval) -> tuple[Interval, Interval, bool, bool]:
    if a.ndim == 0 or b.ndim == 0:
        raise ValueError("matmul: operands must be at least 1-d (use mul for scalars)")
    va, vb = a.ndim == 1, b.ndim == 1
    if va:
        a = a.reshape(1, a.shape[0])
    if vb:
        b = b.reshape(b.shape[0], 1)
    if a.shape[-1] != b.shape[-2]:
        raise ValueError(
            f"matmul: inner dimensions differ: {a.shape[-1]} (shape {a.shape}) and "
            f"{b.shape[-2]} (shape {b.shape})"
        )
    try:
        batch = np.broadcast_shapes(a.shape[:-2], b.shape[:-2])
    except ValueError:
        raise ValueError(
            f"matmul: batch shapes {a.shape[:-2]} and {b.shape[:-2]} do not broadcast"
        ) from None
    # give both operands the same number of batch axes, so blocks slice axis 0 of each
    a = a.reshape((1,) * (len(batch) - a.ndim + 2) + a.shape)
    b = b.reshape((1,) * (len(batch) - b.ndim + 2) + b.shape)
    return a, b, va, vb


def _demote(c: Interval, va: bool, vb: bool) -> Interval:
    if vb:
        c = c[..., 0]
    if va:
        c = c[..., 0, :] if not vb else c[..., 0]
    return c


# entries of the result per block: the working arrays of one block stay in cache, which
# makes the blocked loop several times faster than whole-batch numpy passes
_BLOCK = 1 << 15


def _batch_last(x: Float) -> Float:
    """(..., n, k) -> contiguous (n, k, ...): inner loops then run along the batch."""
    if x.ndim == 2:
        return x
    return np.ascontiguousarray(np.moveaxis(x, (-2, -1), (0, 1)))


def _blocked(core: Callable[[Interval, Interval], Interval], a: Interval, b: Interval) -> Interval:
    """Apply ``core`` (batch-last layout) to blocks of the leading batch axis."""
    batch = np.broadcast_shapes(a.shape[:-2], b.shape[:-2])
    if not batch:
        return core(a, b)
    n, m = a.shape[-2], b.shape[-1]
    lo = np.empty((*batch, n, m))
    hi = np.empty((*batch, n, m))
    per_row = n * m * math.prod(batch[1:])
    rows = builtins.max(1, _BLOCK // builtins.max(per_row, 1))
    for start in range(0, batch[0], rows):
        sl = slice(start, start + rows)
        ab = a if a.shape[0] == 1 else a[sl]
        bb = b if b.shape[0] == 1 else b[sl]
        c = core(
            Interval(_batch_last(ab.lo), _batch_last(ab.hi)),
            Interval(_batch_last(bb.lo), _batch_last(bb.hi)),
        )
        lo[sl] = np.moveaxis(c.lo, (0, 1), (-2, -1))
        hi[sl] = np.moveaxis(c.hi, (0, 1), (-2, -1))
    return Interval(lo, hi)


# ------------------------------------------------------------------ products
# The cores below take and return the batch-last layout: a is (n, k, ...), b is (k, m, ...)
# and the result (n, m, ...), batch axes broadcasting.
def _bl_shape(sa: tuple[int, ...], sb: tuple[int, ...]) -> tuple[int, ...]:
    return np.broadcast_shapes((sa[0], 1, *sa[2:]), (1, sb[1], *sb[2:]))


def _out_shape(a: Interval, b: Interval) -> tuple[int, ...]:
    return _bl_shape(a.shape, b.shape)


def _matmul_careful(a: Interval, b: Interval) -> Interval:
    """Endpoint product with every operation rounded by the interval kernels."""
    shape = _out_shape(a, b)
    acc = Interval(np.zeros(shape), np.zeros(shape))
    for j in range(a.shape[1]):
        acc = add(acc, mul(a[:, j, None], b[None, j]))
    return acc


def _float_matmul(x: Float, y: Float) -> Float:
    """Float matrix product in round-to-nearest (batch-last; classical algorithm)."""
    if x.ndim == 2 and y.ndim == 2:
        return np.matmul(x, y)  # BLAS
    if x.shape[1] > _LOOP_MAX_K:
        xs, ys = np.moveaxis(x, (0, 1), (-2, -1)), np.moveaxis(y, (0, 1), (-2, -1))
        return np.moveaxis(np.matmul(xs, ys), (-2, -1), (0, 1))
    # numpy's matmul handles a batch of tiny matrices slowly; broadcasting along the
    # (contiguous) batch and looping over the tiny inner axis is several times faster
    shape = _bl_shape(x.shape, y.shape)
    out = np.zeros(shape)
    t = np.empty(shape)
    for j in range(x.shape[1]):
        np.multiply(x[:, j, None], y[None, j], out=t)
        out += t
    return out


@functools.lru_cache(maxsize=256)
def _bound_constants(k: int) -> tuple[float, float, float, float]:
    """Rounded-up constants of the error bounds for inner dimension ``k`` (cached).

    ``(gamma_k / (1 - gamma_k), (c + 1) k eta)`` for the endpoint product
    (:mod:`premo.interval.scalar_linalg`) and
    ``(1 / (1 - gamma_k), (2 c' + 1) k eta)`` for the midpoint-radius radius.
    """
    g = _c(gamma(k))
    keta = _c(k * r.ETA)
    den = r.sub_down(_c(1.0), g)
    c = r.div_up(g, den)
    # c * (P + k eta) + k eta <= c * P + (c + 1) k eta; the constant term is tiny
    const = r.mul_up(r.add_up(c, _c(1.0)), keta)
    c_mr = r.div_up(_c(1.0), den)
    const_mr = r.mul_up(r.add_up(r.mul_up(_c(2.0), c_mr), _c(1.0)), keta)
    return float(c), float(const), float(c_mr), float(const_mr)


def matmul(a: IntervalLike, b: IntervalLike) -> Interval:
    """Sound interval matrix product with numpy's ``matmul`` shape rules.

    Parameters
    ----------
    a : Interval or array_like, shape (..., n, k) or (k,)
    b : Interval or array_like, shape (..., k, m) or (k,)
        Leading (batch) axes broadcast; a 1-d operand is a vector (its axis is dropped
        from the result, as in numpy).

    Returns
    -------
    Interval, shape (..., n, m)
        Contains ``A B`` for every ``A in a``, ``B in b``; each entry is the exact range of
        the entry widened by at most about ``2 gamma_k (|A| |B|)_ij`` (module docstring).
        An entry whose terms include an empty interval is empty.

    Raises
    ------
    ValueError
        If an operand is 0-d, the inner dimensions differ or the batch shapes do not
        broadcast.
    """
    ai, bi = as_interval(a), as_interval(b)
    if ai.ndim == 2 and bi.ndim == 2 and ai.shape[1] == bi.shape[0]:
        return _matmul_one(ai, bi)
    ai, bi, va, vb = _promote(ai, bi)
    batch = np.broadcast_shapes(ai.shape[:-2], bi.shape[:-2])
    n, k = ai.shape[-2:]
    size = math.prod(batch)
    a3, b3 = _batch3(ai, batch, size), _batch3(bi, batch, size)
    lo, hi = _matmul_run(*a3, *b3, size, n, k)
    m = bi.shape[-1]
    return _demote(from_arrays(lo.reshape(*batch, n, m), hi.reshape(*batch, n, m)), va, vb)


def _matmul_one(a: Interval, b: Interval) -> Interval:
    """One matrix product: the lean path (no batch axes to work out; the compiled entry
    point called directly, on C arrays of the one signature it was compiled for)."""
    (n, k), m = a.shape, b.shape[1]
    c, const, _, _ = _bound_constants(k)
    out = np.empty((2, 1, n, m))
    ends = [np.ascontiguousarray(e)[None] for e in (a.lo, a.hi, b.lo, b.hi)]
    _MATMUL_ONE.call(*ends, c, const, r.get_rounding() == "tight", out)
    return from_arrays(out[0, 0], out[1, 0])


_MATMUL_ONE = _Compiled(matmul_serial)


def _batch3(x: Interval, batch: tuple[int, ...], size: int) -> tuple[Float, Float]:
    """Endpoints of a batch of matrices as C arrays (1 or ``size``, rows, cols)."""
    rows, cols = x.shape[-2:]
    if math.prod(x.shape[:-2]) == 1:
        size = 1
    elif x.shape[:-2] != batch:
        x = x.broadcast_to((*batch, rows, cols))
    return (
        np.ascontiguousarray(x.lo).reshape(size, rows, cols),
        np.ascontiguousarray(x.hi).reshape(size, rows, cols),
    )


def _matmul_run(
    alo: Float, ahi: Float, blo: Float, bhi: Float, size: int, n: int, k: int
) -> tuple[Float, Float]:
    """The compiled product of endpoint arrays (1 or ``size``, n, k) x (1 or ``size``, k, m)."""
    m = blo.shape[2]
    c, const, _, _ = _bound_constants(k)
    out = np.empty((2, size, n, m))
    kern = matmul_parallel if size * n * m >= PARALLEL_MIN else matmul_serial
    kern(alo, ahi, blo, bhi, c, const, r.get_rounding() == "tight", out)
    return out[0], out[1]


def _mid_rad(x: Interval) -> tuple[Float, Float]:
    """Midpoints and radii rounded up: ``[m - r, m + r]`` contains ``x`` (finite ``x``)."""
    m = mid(x)
    return m, np.maximum(r.sub_up(x.hi, m), r.sub_up(m, x.lo))


def _midrad_core(a: Interval, b: Interval) -> Interval:
    k = a.shape[1]
    with np.errstate(invalid="ignore", over="ignore", under="ignore"):
        ma, ra = _mid_rad(a)
        mb, rb = _mid_rad(b)
        abs_mb = np.abs(mb)
        g = _c(gamma(k))
        # |M - mA mB| <= gamma_k |mA||mB| + k eta is folded into the first product
        w1 = r.add_up(r.mul_up(g, abs_mb), rb)
        w2 = r.add_up(abs_mb, rb)
        m = _float_matmul(ma, mb)
        p = _float_matmul(np.abs(ma), w1)
        q = _float_matmul(ra, w2)
        # exact |mA| w1 + rA w2 + k eta <= (P + Q + 2 k eta) / (1 - gamma_k) + k eta
        _, _, c, const = _bound_constants(k)
        rad_c = r.add_up(r.mul_up(_c(c), r.add_up(p, q)), _c(const))
        lo = r.sub_down(m, rad_c)
        hi = r.add_up(m, rad_c)
    # entry (i, j) rests on row i of a and column j of b only: where those hold an
    # infinity or an empty entry, or the result overflows, it is redone term by term
    # (entry by entry, so that a batch member does not depend on the others)
    rows = np.all(np.isfinite(a.lo) & np.isfinite(a.hi), axis=1, keepdims=True)
    cols = np.all(np.isfinite(b.lo) & np.isfinite(b.hi), axis=0, keepdims=True)
    ok = rows & cols & np.isfinite(lo) & np.isfinite(hi)
    if ok.all():
        return Interval(lo, hi)
    careful = _matmul_careful(a, b)
    return Interval(np.where(ok, lo, careful.lo), np.where(ok, hi, careful.hi))


def matmul_midrad(a: IntervalLike, b: IntervalLike) -> Interval:
    """Fast midpoint-radius interval matrix product (Rump 1999; INTLAB's default).

    Parameters
    ----------
    a : Interval or array_like, shape (..., n, k) or (k,)
    b : Interval or array_like, shape (..., k, m) or (k,)

    Returns
    -------
    Interval, shape (..., n, m)
        Contains ``A B`` for every ``A in a``, ``B in b``. Its radius is at most 1.5 times
        the radius of the exact range, plus rounding error terms of order
        ``gamma_k (|mid a| |mid b| + ...)`` (module docstring). Blocks with unbounded or
        empty entries are computed by the endpoint product instead.

    Raises
    ------
    ValueError
        As :func:`matmul`.
    """
    ai, bi, va, vb = _promote(as_interval(a), as_interval(b))
    return _demote(_blocked(_midrad_core, ai, bi), va, vb)


def dot(a: IntervalLike, b: IntervalLike, axis: int = -1) -> Interval:
    """Interval dot product ``sum_i a_i b_i`` along ``axis`` (batch axes broadcast).

    Each product is a tight interval product and each partial sum is rounded outward.
    """
    return isum(mul(a, b), axis=axis)


def norm2(x: IntervalLike, axis: int = -1) -> Interval:
    """Interval 2-norm ``sqrt(sum_i x_i**2)`` along ``axis`` (thesis eq. 4.8).

    The squares are tight (``sqr([-1, 2]) = [0, 4]``), so the result contains ``||v||_2``
    for every ``v`` in ``x`` and is inclusion isotonic; for a point vector it is a few ulps
    wide.
    """
    return sqrt(isum(sqr(x), axis=axis))


def cross(a: IntervalLike, b: IntervalLike) -> Interval:
    """Interval cross product of 3-vectors, shape (..., 3) x (..., 3) -> (..., 3).

    Each component ``a_i b_j - a_j b_i`` is evaluated in interval arithmetic, so the result
    contains ``u x v`` for all ``u in a``, ``v in b``.

    Raises
    ------
    ValueError
        If the last axis of an operand is not of length 3.
    """
    ai, bi = as_interval(a), as_interval(b)
    _check3(ai, "cross")
    _check3(bi, "cross")
    a1, a2, a3 = ai[..., 0], ai[..., 1], ai[..., 2]
    b1, b2, b3 = bi[..., 0], bi[..., 1], bi[..., 2]
    return stack(
        [
            sub(mul(a2, b3), mul(a3, b2)),
            sub(mul(a3, b1), mul(a1, b3)),
            sub(mul(a1, b2), mul(a2, b1)),
        ],
        axis=-1,
    )


def _check3(x: Interval, name: str) -> None:
    if x.ndim == 0 or x.shape[-1] != 3:
        raise ValueError(f"{name}: expected 3-vectors, shape (..., 3), got shape {x.shape}")


def hat(w: IntervalLike) -> Interval:
    """Skew-symmetric (hat) matrices of 3-vectors, shape (..., 3) -> (..., 3, 3).

    ``hat(w) @ v == cross(w, v)``; exact (only negations).

    Raises
    ------
    ValueError
        If the last axis is not of length 3.
    """
    wi = as_interval(w)
    _check3(wi, "hat")
    zero = Interval(np.zeros(wi.shape[:-1]), np.zeros(wi.shape[:-1]))
    w1, w2, w3 = wi[..., 0], wi[..., 1], wi[..., 2]
    rows = [
        stack([zero, -w3, w2], axis=-1),
        stack([w3, zero, -w1], axis=-1),
        stack([-w2, w1, zero], axis=-1),
    ]
    return stack(rows, axis=-2)


def vee(s: IntervalLike) -> Interval:
    """Inverse of :func:`hat`: ``(s_32, s_13, s_21)``, shape (..., 3, 3) -> (..., 3).

    The other off-diagonal entries and the diagonal are not read (no skew-symmetry check).

    Raises
    ------
    ValueError
        If the last two axes are not 3 x 3.
    """
    si = as_interval(s)
    if si.ndim < 2 or si.shape[-2:] != (3, 3):
        raise ValueError(f"vee: expected 3x3 matrices, shape (..., 3, 3), got shape {si.shape}")
    return stack([si[..., 2, 1], si[..., 0, 2], si[..., 1, 0]], axis=-1)


def eye(n: int, batch_shape: tuple[int, ...] = ()) -> Interval:
    """Point identity matrices, shape ``batch_shape + (n, n)``."""
    e = np.broadcast_to(np.eye(n), (*batch_shape, n, n)).copy()
    return Interval(e, e.copy())


identity = eye


def norm_inf_upper(x: IntervalLike) -> Float:
    """Upper bound of the infinity norm ``max_i sum_j mag(x_ij)``, shape (..., n, m) -> (...).

    An upper bound of ``||A||_inf`` for every ``A`` in ``x`` (NaN where ``x`` has an empty
    entry).
    """
    xi = as_interval(x)
    if xi.ndim < 2:
        raise ValueError(f"norm_inf_upper: expected matrices, shape (..., n, m), got {xi.shape}")
    m = np.maximum(np.abs(xi.lo), np.abs(xi.hi))
    s = np.zeros(m.shape[:-1])
    for j in range(m.shape[-1]):
        s = r.add_up(s, m[..., j])
    # np.max propagates NaN, so an empty entry makes the norm NaN
    if m.shape[-2] == 0:
        return np.zeros(m.shape[:-2])
    return np.asarray(np.max(s, axis=-1), dtype=np.float64)


install_operators(matmul=matmul)
