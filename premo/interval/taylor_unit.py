"""Taylor models of a unit vector ``u = v / |v|``, by its second-order expansion (compiled).

Taylor's theorem for each component of ``u`` at a point ``v0`` of the box ``V``:

    u_i(v) = u_i(v0) + J_ij(v0) h_j + 1/2 H_ijk(xi) h_j h_k,      h = v - v0,

with ``J = (I - u u^T) / |v|`` and ``H_ijk = (3 u_i u_j u_k - d_ij u_k - d_ik u_j - d_jk u_i)
/ |v|^2`` (``d`` the Kronecker delta), ``xi`` on the segment from ``v0`` to ``v``: ``H``
enclosed over the hull of ``V`` and ``v0``, ``h_j h_k`` by the products of ``V - v0``
(squares where ``j = k``) bound the last term. Normalising the parts one by one
(``v_i * (v . v)^(-1/2)``) loses the cancellation of the length's own variation, which this
keeps: along the axis, ``u`` does not change to second order when ``v`` only stretches.
The models' linear part is ``J(v0)`` applied to those of ``v``; rounding only through
:mod:`premo.interval.scalar` (and so :mod:`premo.interval.rounding`).
"""

from __future__ import annotations

import math

import numpy as np

from premo.interval import scalar as s
from premo.interval.jit import kernel
from premo.interval.taylor_kernels import Float, Model, add_ii, spread_at


@kernel
def _centre(cl: float, ch: float) -> float:
    """A float in ``[cl, ch]``: the midpoint where it is one."""
    x = 0.5 * cl + 0.5 * ch
    return x if cl <= x <= ch else cl


@kernel
def _norm2(xl: Float, xh: Float, tight: bool) -> tuple[float, float]:
    """``sum_j x_j^2`` over three intervals."""
    al, ah = s.sqr_i(xl[0], xh[0], tight)
    for j in range(1, 3):
        bl, bh = s.sqr_i(xl[j], xh[j], tight)
        al, ah = add_ii(al, ah, bl, bh, tight)
    return al, ah


@kernel
def _quad(
    i: int, ul: Float, uh: Float, n2l: float, n2h: float, hl: Float, hh: Float, tight: bool
) -> tuple[float, float]:
    """``1/2 sum_jk H_ijk(box) h_j h_k`` (see the module docstring)."""
    ql, qh = 0.0, 0.0
    for j in range(3):
        for k in range(3):
            if j == k:
                pl, ph = s.sqr_i(hl[j], hh[j], tight)
            else:
                pl, ph = s.mul_ii(hl[j], hh[j], hl[k], hh[k], tight)
            if pl == 0.0 and ph == 0.0:
                continue
            al, ah = s.mul_ii(ul[i], uh[i], ul[j], uh[j], tight)
            al, ah = s.mul_ii(al, ah, ul[k], uh[k], tight)
            al, ah = s.mul_ii(al, ah, 3.0, 3.0, tight)
            dl, dh = 0.0, 0.0
            if i == j:
                dl, dh = add_ii(dl, dh, ul[k], uh[k], tight)
            if i == k:
                dl, dh = add_ii(dl, dh, ul[j], uh[j], tight)
            if j == k:
                dl, dh = add_ii(dl, dh, ul[i], uh[i], tight)
            al, ah = s.sub_ii(al, ah, dl, dh, tight)
            al, ah = s.div_ii(al, ah, n2l, n2h, tight)
            tl, th = s.mul_ii(al, ah, pl, ph, tight)
            ql, qh = add_ii(ql, qh, tl, th, tight)
    return s.mul_ii(ql, qh, 0.5, 0.5, tight)


@kernel
def unit(a: Model, b: Model, c: Model, tight: bool) -> tuple[Model, Model, Model]:
    """The models of ``v / |v|`` for the models ``a, b, c`` of ``v``'s components (flat, one
    batch shape); an entry whose enclosure is not finite becomes the whole line."""
    parts = (a, b, c)
    m, n = a[2].shape
    out = []
    for _ in range(3):
        out.append(
            (np.empty(n), np.empty(n), np.zeros((m, n)), np.zeros((m, n)), np.empty(n), np.empty(n))
        )
    v0, hl, hh = np.empty(3), np.empty(3), np.empty(3)
    bl, bh, ul, uh = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    u0l, u0h, vl, vh = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for e in range(n):
        for j in range(3):
            cl, ch, gl, gh, rl, rh = parts[j]
            v0[j] = _centre(cl[e], ch[e])
            sj = spread_at(gl, gh, e, tight)
            wl, wh = add_ii(cl[e], ch[e], -sj, sj, tight)
            wl, wh = add_ii(wl, wh, rl[e], rh[e], tight)
            hl[j], hh[j] = s.sub_ii(wl, wh, v0[j], v0[j], tight)
            bl[j], bh[j] = min(wl, v0[j]), max(wh, v0[j])
            vl[j], vh[j] = v0[j], v0[j]
        n0l, n0h = s.sqrt_i(*_norm2(vl, vh, tight), tight)
        n2l, n2h = _norm2(bl, bh, tight)
        nbl, nbh = s.sqrt_i(n2l, n2h, tight)
        for j in range(3):
            u0l[j], u0h[j] = s.div_ii(v0[j], v0[j], n0l, n0h, tight)
            ql, qh = s.div_ii(bl[j], bh[j], nbl, nbh, tight)
            ul[j], uh[j] = max(ql, -1.0), min(qh, 1.0)  # a unit vector's component
        for i in range(3):
            ol = out[i]
            q = _quad(i, ul, uh, n2l, n2h, hl, hh, tight)
            cil, cih, ril, rih = u0l[i], u0h[i], q[0], q[1]
            ok = True
            for j in range(3):
                pl, ph = s.mul_ii(u0l[i], u0h[i], u0l[j], u0h[j], tight)
                d = 1.0 if i == j else 0.0
                pl, ph = s.sub_ii(d, d, pl, ph, tight)
                jl, jh = s.div_ii(pl, ph, n0l, n0h, tight)
                cl, ch, gl, gh, rl, rh = parts[j]
                xl, xh = s.sub_ii(cl[e], ch[e], v0[j], v0[j], tight)
                tl, th = s.mul_ii(jl, jh, xl, xh, tight)
                cil, cih = add_ii(cil, cih, tl, th, tight)
                tl, th = s.mul_ii(jl, jh, rl[e], rh[e], tight)
                ril, rih = add_ii(ril, rih, tl, th, tight)
                for k in range(m):
                    if gl[k, e] == 0.0 and gh[k, e] == 0.0:
                        continue
                    tl, th = s.mul_ii(jl, jh, gl[k, e], gh[k, e], tight)
                    ol[2][k, e], ol[3][k, e] = add_ii(ol[2][k, e], ol[3][k, e], tl, th, tight)
                    ok = ok and math.isfinite(ol[2][k, e]) and math.isfinite(ol[3][k, e])
            ok = ok and math.isfinite(cil) and math.isfinite(cih) and math.isfinite(ril)
            ok = ok and math.isfinite(rih)
            if not ok:
                cil, cih, ril, rih = -np.inf, np.inf, 0.0, 0.0
                ol[2][:, e] = 0.0
                ol[3][:, e] = 0.0
            ol[0][e], ol[1][e], ol[4][e], ol[5][e] = cil, cih, ril, rih
    return out[0], out[1], out[2]


__all__ = ["unit"]
