"""Compiled operations of first-order Taylor models (:mod:`premo.interval.taylor`).

A model of ``n`` batch entries in ``m`` normalised parameters is six flat arrays: the centre
``cl, ch`` (n,), the coefficients ``gl, gh`` (m, n) and the remainder ``rl, rh`` (n,), the
lower and upper endpoints of intervals. Each kernel loops over the batch once and rounds
only through :mod:`premo.interval.scalar`'s endpoint-pair operations (and so through
:mod:`premo.interval.rounding`'s steps); the rounding mode is the argument ``tight``.
One call per operation keeps the per-operation cost of the models' many small arrays
(coefficients of a few configurations) to the cost of a function call.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from premo.interval import rounding as r
from premo.interval import scalar as s
from premo.interval import scalar_elem as e
from premo.interval.jit import kernel

Float = NDArray[np.float64]
Model = tuple[Float, Float, Float, Float, Float, Float]

#: the univariate functions of :func:`univariate` (``kind``)
SIN, COS, VERS, SQRT, RSQRT, RECIP = range(6)
_INF = math.inf


@kernel
def add_ii(al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """``a + b``, exactly ``a`` (or ``b``) where the other is ``[0, 0]``: most coefficients
    of a product and most remainders of a sum are exact zeros, which should cost no
    rounding step."""
    if bl == 0.0 and bh == 0.0:
        return al, ah
    if al == 0.0 and ah == 0.0:
        return bl, bh
    return s.add_ii(al, ah, bl, bh, tight)


@kernel
def spread_at(gl: Float, gh: Float, j: int, tight: bool) -> float:
    """``sum_i |g[i, j]|``, rounded up (0 without coefficients)."""
    m = gl.shape[0]
    if m == 0:
        return 0.0
    acc = s.mag_i(gl[0, j], gh[0, j])
    for i in range(1, m):
        t = s.mag_i(gl[i, j], gh[i, j])
        if t != 0.0:  # an exact zero term costs no rounding step
            acc = t if acc == 0.0 else r.add_scalar(acc, t, True, tight)
    return acc


@kernel
def ranges(
    cl: Float, ch: Float, gl: Float, gh: Float, rl: Float, rh: Float, tight: bool
) -> tuple[Float, Float, Float]:
    """Enclosures ``c + [-s, s] + r`` of the models, and the spreads ``s``: (n,) each."""
    n = cl.shape[0]
    lo, hi, sp = np.empty(n), np.empty(n), np.empty(n)
    for j in range(n):
        sj = spread_at(gl, gh, j, tight)
        a, b = add_ii(cl[j], ch[j], -sj, sj, tight)
        lo[j], hi[j] = add_ii(a, b, rl[j], rh[j], tight)
        sp[j] = sj
    return lo, hi, sp


@kernel
def add(
    a: Model,
    b: Model,
    tight: bool,
) -> Model:
    """``a + b``, part by part."""
    cal, cah, gal, gah, ral, rah = a
    cbl, cbh, gbl, gbh, rbl, rbh = b
    m, n = gal.shape
    cl, ch, rl, rh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gl, gh = np.empty((m, n)), np.empty((m, n))
    for j in range(n):
        cl[j], ch[j] = add_ii(cal[j], cah[j], cbl[j], cbh[j], tight)
        rl[j], rh[j] = add_ii(ral[j], rah[j], rbl[j], rbh[j], tight)
        for i in range(m):
            gl[i, j], gh[i, j] = add_ii(gal[i, j], gah[i, j], gbl[i, j], gbh[i, j], tight)
    return cl, ch, gl, gh, rl, rh


@kernel
def add_constant(cl: Float, ch: Float, kl: Float, kh: Float, tight: bool) -> tuple[Float, Float]:
    """The centre of ``a + k`` for a constant ``k`` (n,)."""
    n = cl.shape[0]
    lo, hi = np.empty(n), np.empty(n)
    for j in range(n):
        lo[j], hi[j] = add_ii(cl[j], ch[j], kl[j], kh[j], tight)
    return lo, hi


@kernel
def scale(a: Model, kl: Float, kh: Float, tight: bool) -> Model:
    """``a * k`` for a constant ``k`` (n,)."""
    cal, cah, gal, gah, ral, rah = a
    m, n = gal.shape
    cl, ch, rl, rh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gl, gh = np.empty((m, n)), np.empty((m, n))
    for j in range(n):
        cl[j], ch[j] = s.mul_ii(cal[j], cah[j], kl[j], kh[j], tight)
        rl[j], rh[j] = s.mul_ii(ral[j], rah[j], kl[j], kh[j], tight)
        for i in range(m):
            gl[i, j], gh[i, j] = s.mul_ii(gal[i, j], gah[i, j], kl[j], kh[j], tight)
    return cl, ch, gl, gh, rl, rh


@kernel
def bilinear(
    gal: Float, gah: Float, gbl: Float, gbh: Float, j: int, sa: float, sb: float, tight: bool
) -> tuple[float, float]:
    """Enclosure of ``La Lb = sum_i a_i b_i d_i^2 + sum_{i != k} a_i b_k d_i d_k`` at entry ``j``.

    A square term lies between 0 and ``a_i b_i``; the others sum to at most
    ``sum_i |a_i| sum_k |b_k| - sum_i |a_i b_i| <= sa sb - sum_i mig(a_i b_i)`` in magnitude.
    Where the two share parameters (entries of one rotation, a value and its own sine),
    this is tighter than ``[-sa sb, sa sb]``.
    """
    lo, hi, diag = 0.0, 0.0, 0.0
    for i in range(gal.shape[0]):
        if (gal[i, j] == 0.0 and gah[i, j] == 0.0) or (gbl[i, j] == 0.0 and gbh[i, j] == 0.0):
            continue
        dl, dh = s.mul_ii(gal[i, j], gah[i, j], gbl[i, j], gbh[i, j], tight)
        if dl < 0.0:
            lo = r.add_scalar(lo, dl, False, tight)
        if dh > 0.0:
            hi = r.add_scalar(hi, dh, True, tight)
        diag = r.add_scalar(diag, s.mig_i(dl, dh), False, tight)
    off = max(r.add_scalar(r.mul_scalar(sa, sb, True, tight), -diag, True, tight), 0.0)
    return r.add_scalar(lo, -off, False, tight), r.add_scalar(hi, off, True, tight)


@kernel
def mul(
    a: Model,
    b: Model,
    tight: bool,
) -> Model:
    """``a * b``: ``(ca + La + ra)(cb + Lb + rb) = ca cb + ca Lb + cb La + La Lb + ra B +
    rb (ca + La)``, with ``La Lb`` by :func:`bilinear` and ``B`` the range of ``b``."""
    cal, cah, gal, gah, ral, rah = a
    cbl, cbh, gbl, gbh, rbl, rbh = b
    m, n = gal.shape
    cl, ch, rl, rh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gl, gh = np.empty((m, n)), np.empty((m, n))
    for j in range(n):
        sa = spread_at(gal, gah, j, tight)
        sb = spread_at(gbl, gbh, j, tight)
        lal, lah = add_ii(cal[j], cah[j], -sa, sa, tight)
        bl, bh = add_ii(cbl[j], cbh[j], -sb, sb, tight)
        bl, bh = add_ii(bl, bh, rbl[j], rbh[j], tight)
        cl[j], ch[j] = s.mul_ii(cal[j], cah[j], cbl[j], cbh[j], tight)
        for i in range(m):
            xl, xh = s.mul_ii(gal[i, j], gah[i, j], cbl[j], cbh[j], tight)
            yl, yh = s.mul_ii(gbl[i, j], gbh[i, j], cal[j], cah[j], tight)
            gl[i, j], gh[i, j] = add_ii(xl, xh, yl, yh, tight)
        ql, qh = bilinear(gal, gah, gbl, gbh, j, sa, sb, tight)
        t1l, t1h = s.mul_ii(ral[j], rah[j], bl, bh, tight)
        t2l, t2h = s.mul_ii(rbl[j], rbh[j], lal, lah, tight)
        ul, uh = add_ii(ql, qh, t1l, t1h, tight)
        rl[j], rh[j] = add_ii(ul, uh, t2l, t2h, tight)
    return cl, ch, gl, gh, rl, rh


@kernel
def sqr(a: Model, tight: bool) -> Model:
    """``a**2``: ``(c + L + r)^2 = c^2 + 2 c L + L^2 + r (2 (c + L) + r)``, ``L^2`` in
    ``[0, s^2]``."""
    cal, cah, gal, gah, ral, rah = a
    m, n = gal.shape
    cl, ch, rl, rh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gl, gh = np.empty((m, n)), np.empty((m, n))
    for j in range(n):
        sa = spread_at(gal, gah, j, tight)
        lal, lah = add_ii(cal[j], cah[j], -sa, sa, tight)
        cl[j], ch[j] = s.sqr_i(cal[j], cah[j], tight)
        twol, twoh = 2.0 * cal[j], 2.0 * cah[j]  # doubling is exact (finite or not)
        for i in range(m):
            gl[i, j], gh[i, j] = s.mul_ii(gal[i, j], gah[i, j], twol, twoh, tight)
        wl, wh = add_ii(2.0 * lal, 2.0 * lah, ral[j], rah[j], tight)
        tl, th = s.mul_ii(ral[j], rah[j], wl, wh, tight)
        rl[j], rh[j] = add_ii(0.0, r.mul_scalar(sa, sa, True, tight), tl, th, tight)
    return cl, ch, gl, gh, rl, rh


@kernel
def _vers_i(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``1 - cos(x) = 2 sin^2(x / 2)`` (no cancellation near 0)."""
    hl, hh = s.mul_ii(xl, xh, 0.5, 0.5, tight)
    sl, sh = e.sin_i(hl, hh)
    ql, qh = s.sqr_i(sl, sh, tight)
    return 2.0 * ql, 2.0 * qh


@kernel
def _rsqrt_i(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``1 / sqrt(x)``."""
    ql, qh = s.sqrt_i(xl, xh, tight)
    return s.recip_i(ql, qh, tight)


@kernel
def _scaled_pown(xl: float, xh: float, k: int, f: float, tight: bool) -> tuple[float, float]:
    """``f * x**k``."""
    pl, ph = s.pown_i(xl, xh, k, tight)
    return s.mul_ii(pl, ph, f, f, tight)


@kernel
def parts(
    kind: int, x0: float, wl: float, wh: float, tight: bool
) -> tuple[float, float, float, float, float, float]:
    """``f(x0)``, ``f'(x0)`` and ``f''`` over ``[wl, wh]``, enclosed, for function ``kind``."""
    if kind == SIN:
        f0l, f0h = e.sin_i(x0, x0)
        f1l, f1h = e.cos_i(x0, x0)
        f2l, f2h = s.neg_i(*e.sin_i(wl, wh))
    elif kind == COS:
        f0l, f0h = e.cos_i(x0, x0)
        f1l, f1h = s.neg_i(*e.sin_i(x0, x0))
        f2l, f2h = s.neg_i(*e.cos_i(wl, wh))
    elif kind == VERS:
        f0l, f0h = _vers_i(x0, x0, tight)
        f1l, f1h = e.sin_i(x0, x0)
        f2l, f2h = e.cos_i(wl, wh)
    elif kind == SQRT:
        f0l, f0h = s.sqrt_i(x0, x0, tight)
        f1l, f1h = s.div_ii(0.5, 0.5, f0l, f0h, tight)
        ql, qh = _rsqrt_i(wl, wh, tight)
        f2l, f2h = _scaled_pown(ql, qh, 3, -0.25, tight)
    elif kind == RSQRT:
        f0l, f0h = _rsqrt_i(x0, x0, tight)
        f1l, f1h = _scaled_pown(f0l, f0h, 3, -0.5, tight)
        ql, qh = _rsqrt_i(wl, wh, tight)
        f2l, f2h = _scaled_pown(ql, qh, 5, 0.75, tight)
    else:  # RECIP
        f0l, f0h = s.recip_i(x0, x0, tight)
        f1l, f1h = s.neg_i(*s.sqr_i(f0l, f0h, tight))
        ql, qh = s.recip_i(wl, wh, tight)
        f2l, f2h = _scaled_pown(ql, qh, 3, 2.0, tight)
    return f0l, f0h, f1l, f1h, f2l, f2h


@kernel
def univariate(a: Model, kind: int, tight: bool) -> Model:
    """``f(a)`` by Taylor's theorem at ``x0`` in the centre, with the Lagrange remainder.

    ``f(x) = f(x0) + f'(x0) (x - x0) + f''(xi) / 2 (x - x0)^2``, ``xi`` between ``x0`` and
    ``x``, both in the range ``W`` of ``a``: ``f''(W) / 2 (W - x0)^2`` encloses the last
    term and ``x - x0`` is the model ``a`` with centre ``c - x0``. Where an enclosure is
    not finite or not defined, the entry becomes the whole line (a constant).
    """
    cal, cah, gal, gah, ral, rah = a
    m, n = gal.shape
    cl, ch, rl, rh = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gl, gh = np.zeros((m, n)), np.zeros((m, n))
    for j in range(n):
        sa = spread_at(gal, gah, j, tight)
        wl, wh = add_ii(cal[j], cah[j], -sa, sa, tight)
        wl, wh = add_ii(wl, wh, ral[j], rah[j], tight)
        x0 = 0.5 * cal[j] + 0.5 * cah[j]
        if not (cal[j] <= x0 <= cah[j]):
            x0 = cal[j]
        # xi lies between x0 and x: in the hull of x0 and the range (a remainder need not
        # hold 0, so the range need not hold the centre)
        f0l, f0h, f1l, f1h, f2l, f2h = parts(kind, x0, min(wl, x0), max(wh, x0), tight)
        dl, dh = s.sub_ii(wl, wh, x0, x0, tight)
        ql, qh = s.sqr_i(dl, dh, tight)
        hl, hh = s.mul_ii(f2l, f2h, 0.5, 0.5, tight)
        ul, uh = s.mul_ii(hl, hh, ql, qh, tight)
        vl, vh = s.mul_ii(ral[j], rah[j], f1l, f1h, tight)
        rl[j], rh[j] = add_ii(ul, uh, vl, vh, tight)
        xl, xh = s.sub_ii(cal[j], cah[j], x0, x0, tight)
        yl, yh = s.mul_ii(xl, xh, f1l, f1h, tight)
        cl[j], ch[j] = add_ii(f0l, f0h, yl, yh, tight)
        ok = math.isfinite(x0) and math.isfinite(rl[j]) and math.isfinite(rh[j])
        ok = ok and math.isfinite(cl[j]) and math.isfinite(ch[j])
        for i in range(m):
            gl[i, j], gh[i, j] = s.mul_ii(gal[i, j], gah[i, j], f1l, f1h, tight)
            ok = ok and math.isfinite(gl[i, j]) and math.isfinite(gh[i, j])
        if not ok:
            cl[j], ch[j], rl[j], rh[j] = -_INF, _INF, 0.0, 0.0
            for i in range(m):
                gl[i, j], gh[i, j] = 0.0, 0.0
    return cl, ch, gl, gh, rl, rh


__all__ = [
    "COS",
    "RECIP",
    "RSQRT",
    "SIN",
    "SQRT",
    "VERS",
    "add",
    "add_constant",
    "mul",
    "parts",
    "ranges",
    "scale",
    "spread_at",
    "sqr",
    "univariate",
]
