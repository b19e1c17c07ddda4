"""Contraction kernels of one box on a tape: what the frontier drivers run per box.

:func:`contract_box` is the whole forward-backward contractor of
:func:`premo.design.contractors.contract` on one box: :func:`~premo.design.tape.hc4` passes,
then the mean-value Gauss-Seidel step (:func:`centered_box`) and one more pass. A box is
held as an array (2, kv) of its tape variables' endpoints; :func:`load` and :func:`store`
move rows of the frontier's endpoint arrays (B, n) in and out, and :func:`scratch` makes the
work arrays a thread reuses for all its boxes.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from premo.design.tape import (
    ADD,
    CONST,
    COS,
    G_ANY,
    G_ONE,
    G_ZERO,
    MUL,
    NEG,
    SIN,
    SUB,
    VAR,
    Mark,
    TapeArrays,
    activate,
    forward,
    hc4,
)
from premo.interval import rounding as r
from premo.interval.jit import kernel
from premo.interval.scalar import add_ii, fmax_s, fmin_s, intersect_i, mul_ii, sub_ii
from premo.interval.scalar_elem import cos_i, mul_rev_i, sin_i

Float = NDArray[np.float64]

__all__ = [
    "Scratch",
    "centered_box",
    "contract_box",
    "dense",
    "gauss_seidel",
    "gradients",
    "hull_into",
    "load",
    "mid",
    "scratch",
    "store",
]

#: per-box work arrays: node values (2, N), values at the centre (2, N), gradients (2, N,
#: kv), variables (2, kv), a spare box (2, kv), the centre (kv), deltas (2, kv), terms (2, kv),
#: node marks (N,), the nodes swept (N,), all nodes (N,)
Scratch = tuple[Float, Float, Float, Float, Float, Float, Float, Float, Mark, Mark, Mark]


@kernel
def scratch(size: int, kv: int) -> Scratch:
    return (
        np.empty((2, size)),
        np.empty((2, size)),
        np.empty((2, size, kv)),
        np.empty((2, kv)),
        np.empty((2, kv)),
        np.empty(kv),
        np.empty((2, kv)),
        np.empty((2, kv)),
        np.zeros(size, dtype=np.uint8),
        np.zeros(size, dtype=np.uint8),
        np.ones(size, dtype=np.uint8),
    )


@kernel
def mid(lo: float, hi: float) -> float:
    """Midpoint rounded to nearest, as :func:`premo.interval.sets.mid`."""
    m = 0.5 * (lo + hi)
    if math.isfinite(m):
        return m
    if lo == -math.inf and hi == math.inf:
        return 0.0
    if lo == -math.inf:
        return -r.MAX
    if hi == math.inf:
        return r.MAX
    return 0.5 * lo + 0.5 * hi


@kernel
def _scaled(
    kind: int, el: float, eh: float, fl: float, fh: float, tight: bool
) -> tuple[float, float]:
    """A gradient entry times ``f`` (an exact 1 gives ``f`` itself, as the sparse duals)."""
    if kind == G_ONE:
        return fl, fh
    return mul_ii(el, eh, fl, fh, tight)


@kernel
def dense(kind: int, el: float, eh: float) -> tuple[float, float]:
    """A gradient entry as an interval (0 and 1 made explicit)."""
    if kind == G_ZERO:
        return 0.0, 0.0
    if kind == G_ONE:
        return 1.0, 1.0
    return el, eh


@kernel
def _binary_entry(
    o: int,
    kp: int,
    kq: int,
    gp: tuple[float, float],
    gq: tuple[float, float],
    p: tuple[float, float],
    q: tuple[float, float],
    tight: bool,
) -> tuple[float, float]:
    """Partial derivative of a sum, difference or product with arguments ``p, q`` whose
    entries ``gp, gq`` are of kinds ``kp, kq`` (not both zero), as the sparse duals form it."""
    if o == MUL:
        if kp:
            al, ah = _scaled(kp, gp[0], gp[1], q[0], q[1], tight)
            if not kq:
                return al, ah
        bl, bh = _scaled(kq, gq[0], gq[1], p[0], p[1], tight)
        if not kp:
            return bl, bh
        return add_ii(al, ah, bl, bh, tight)
    if kp and kq:
        al, ah = dense(kp, gp[0], gp[1])
        bl, bh = dense(kq, gq[0], gq[1])
        if o == ADD:
            return add_ii(al, ah, bl, bh, tight)
        return sub_ii(al, ah, bl, bh, tight)
    if kp:
        return gp
    if o == ADD:
        return gq
    bl, bh = dense(kq, gq[0], gq[1])
    return -bh, -bl


@kernel
def _derivative(o: int, xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """The derivative of the unary ``o`` over the argument value ``x``."""
    if o == SIN:
        return cos_i(xl, xh)
    if o == COS:
        sl, sh = sin_i(xl, xh)
        return -sh, -sl
    if o == NEG:
        return -1.0, -1.0
    return mul_ii(2.0, 2.0, xl, xh, tight)


@kernel
def gradients(
    tp: TapeArrays, vl: Float, vh: Float, gl: Float, gh: Float, act: Mark, tight: bool
) -> None:
    """Interval gradients (N, kv) into ``gl, gh`` for the node values ``vl, vh`` (N,) of a
    forward sweep; only the entries of kind :data:`G_ANY` of the nodes ``act`` marks are
    written."""
    op, a0, a1, g, twin = tp[0], tp[1], tp[2], tp[7], tp[8]
    kv = g.shape[1]
    for i in range(op.shape[0]):
        o = op[i]
        if o == VAR or o == CONST or not act[i]:
            continue
        p, q = a0[i], a1[i]
        if o == ADD or o == SUB or o == MUL:
            for v in range(kv):
                if g[i, v] == G_ANY:
                    gl[i, v], gh[i, v] = _binary_entry(
                        o,
                        g[p, v],
                        g[q, v],
                        (gl[p, v], gh[p, v]),
                        (gl[q, v], gh[q, v]),
                        (vl[p], vh[p]),
                        (vl[q], vh[q]),
                        tight,
                    )
            continue
        t = twin[i]
        if t >= 0 and act[t]:
            # the twin's value: cos(x) for a sine, sin(x) (negated) for a cosine
            dl, dh = (vl[t], vh[t]) if o == SIN else (-vh[t], -vl[t])
        else:
            dl, dh = _derivative(o, vl[p], vh[p], tight)
        for v in range(kv):
            if g[i, v] == G_ANY:
                if o == NEG:
                    # -dense(entry): exact, as the sparse duals' negation
                    el, eh = dense(g[p, v], gl[p, v], gh[p, v])
                    gl[i, v], gh[i, v] = -eh, -el
                else:
                    gl[i, v], gh[i, v] = _scaled(g[p, v], gl[p, v], gh[p, v], dl, dh, tight)


@kernel
def gauss_seidel(
    tp: TapeArrays, s: int, i: int, cl: Float, ch: Float, w: Scratch, unused: bool, tight: bool
) -> bool:
    """One output's sweep of :func:`contract_centered` over the deltas ``w[6]``; False
    where the output is proven to miss its constraint."""
    g, fc, gr, d, t = tp[7], w[1], w[2], w[6], w[7]
    kv = d.shape[1]
    for v in range(kv):
        jl, jh = dense(g[s, v], gr[0, s, v], gr[1, s, v])
        t[0, v], t[1, v] = mul_ii(jl, jh, d[0, v], d[1, v], tight)
    for j in range(kv):
        rl, rh = sub_ii(cl[i], ch[i], fc[0, s], fc[1, s], tight)
        for q in range(kv):
            if q != j:
                rl, rh = sub_ii(rl, rh, t[0, q], t[1, q], tight)
        jl, jh = dense(g[s, j], gr[0, s, j], gr[1, s, j])
        d[0, j], d[1, j] = mul_rev_i(rl, rh, jl, jh, d[0, j], d[1, j], tight)
        if d[0, j] != d[0, j]:
            return False
        t[0, j], t[1, j] = mul_ii(jl, jh, d[0, j], d[1, j], tight)
    tl, th = fc[0, s], fc[1, s]
    for q in range(kv):
        tl, th = add_ii(tl, th, t[0, q], t[1, q], tight)
    ql, _ = intersect_i(tl, th, cl[i], ch[i])
    if ql != ql:
        return False
    if unused:
        # a variable the graph does not read has a zero derivative: its Gauss-Seidel update
        # is empty unless the rest of the mean-value form can meet the constraint
        rl, rh = sub_ii(cl[i], ch[i], fc[0, s], fc[1, s], tight)
        for q in range(kv):
            rl, rh = sub_ii(rl, rh, t[0, q], t[1, q], tight)
        if not (rl <= 0.0 <= rh):
            return False
    return True


@kernel
def centered_box(
    tp: TapeArrays, x: Float, cl: Float, ch: Float, w: Scratch, unused: bool, tight: bool
) -> bool:
    """The mean-value Gauss-Seidel step of :func:`contract_centered` on the box ``x``
    (2, kv), in place; False where the box is proven to hold no solution.

    Sweeps the nodes ``w[9]`` marks (:func:`~premo.design.tape.activate`); a free output
    (``[-inf, inf]``) is skipped: its Gauss-Seidel updates are the deltas themselves.
    """
    v_, fc, gr, c, d, act = w[0], w[1], w[2], w[5], w[6], w[9]
    pt = w[4]
    kv = x.shape[1]
    forward(tp, x[0], x[1], v_[0], v_[1], w[8], act, False, tight)
    gradients(tp, v_[0], v_[1], gr[0], gr[1], act, tight)
    for v in range(kv):
        c[v] = mid(x[0, v], x[1, v])
        pt[0, v] = c[v]
        pt[1, v] = c[v]
        d[0, v], d[1, v] = sub_ii(x[0, v], x[1, v], c[v], c[v], tight)
    forward(tp, pt[0], pt[1], fc[0], fc[1], w[8], act, False, tight)
    out = tp[6]
    for i in range(out.shape[0]):
        if cl[i] == -math.inf and ch[i] == math.inf:
            continue
        if not gauss_seidel(tp, out[i], i, cl, ch, w, unused, tight):
            return False
    for v in range(kv):
        lo, hi = add_ii(c[v], c[v], d[0, v], d[1, v], tight)
        x[0, v], x[1, v] = intersect_i(x[0, v], x[1, v], lo, hi)
        if x[0, v] != x[0, v]:
            return False
    return True


@kernel
def contract_box(
    tp: TapeArrays,
    x: Float,
    cl: Float,
    ch: Float,
    w: Scratch,
    passes: int,
    primed: bool,
    centered: bool,
    unused: bool,
    tight: bool,
) -> bool:
    """:func:`contract` on one box ``x`` (2, kv), in place; False: no solution in it.

    ``primed``: ``w[0]`` already holds the natural extension on ``x`` (see
    :func:`~premo.design.tape.hc4`)."""
    v_, mk, act = w[0], w[8], w[9]
    activate(tp, cl, ch, act)
    if not hc4(tp, x[0], x[1], cl, ch, v_[0], v_[1], mk, act, passes, primed, tight):
        return False
    if centered:
        if not centered_box(tp, x, cl, ch, w, unused, tight):
            return False
        return hc4(tp, x[0], x[1], cl, ch, v_[0], v_[1], mk, act, 1, False, tight)
    return True


@kernel
def load(cols: NDArray[np.int64], lo: Float, hi: Float, fixed: Float, b: int, x: Float) -> bool:
    """Tape variables of row ``b`` into ``x`` (2, kv): a box column, or beyond the box's
    columns a fixed interval ``fixed`` (2, p); False if the row is empty anywhere."""
    n = lo.shape[1]
    for j in range(n):
        if lo[b, j] != lo[b, j]:
            return False
    for v in range(cols.shape[0]):
        c = cols[v]
        if c < n:
            x[0, v], x[1, v] = lo[b, c], hi[b, c]
        else:
            x[0, v], x[1, v] = fixed[0, c - n], fixed[1, c - n]
    return True


@kernel
def store(
    cols: NDArray[np.int64],
    lo: Float,
    hi: Float,
    b: int,
    x: Float,
    alive: bool,
    olo: Float,
    ohi: Float,
) -> None:
    """Row ``b`` of ``olo, ohi``: the box with its tape columns from ``x``, or empty."""
    n = lo.shape[1]
    for j in range(n):
        olo[b, j] = lo[b, j] if alive else math.nan
        ohi[b, j] = hi[b, j] if alive else math.nan
    if alive:
        for v in range(cols.shape[0]):
            if cols[v] < n:
                olo[b, cols[v]] = x[0, v]
                ohi[b, cols[v]] = x[1, v]


@kernel
def hull_into(
    cols: NDArray[np.int64], lo: Float, hi: Float, b: int, x: Float, part: Float, inner: Float
) -> None:
    """Row ``b`` of ``inner`` (2, B, n) widened to hold the box with tape columns ``x``."""
    n = lo.shape[1]
    part[0], part[1] = lo[b], hi[b]
    for v in range(cols.shape[0]):
        if cols[v] < n:
            part[0, cols[v]], part[1, cols[v]] = x[0, v], x[1, v]
    for j in range(n):
        inner[0, b, j] = fmin_s(inner[0, b, j], part[0, j])
        inner[1, b, j] = fmax_s(inner[1, b, j], part[1, j])
