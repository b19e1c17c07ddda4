"""The fused compiled product of exponentials: Rodrigues and the composition in one pass.

:meth:`premo.kinematics.chain.Chain.pose` and :meth:`~premo.kinematics.chain.Chain.position`
on interval parameter boxes run here. The chain (``chain.py``) gathers, vectorised over the
parameter boxes, what depends on the parameters alone (joint axes, axis points, pitches,
fixture transforms, the tool), as *entries*; one compiled kernel then evaluates, for each
element of the batch, every joint's Rodrigues formula (sine and versine of its angle, the
rotation and ``I - R``) and the product of the chain's transforms, base to tool for the pose
and tool to base for the point (:func:`premo.kinematics.joints.revolute_apply`).

The kernel repeats :mod:`premo.kinematics.joints` operation for operation (the same
structural shortcuts for exact 0, 1 and -1, the same operand order, the same interval
operations of :mod:`premo.interval.scalar` and :mod:`premo.interval.scalar_elem`), so its
enclosures are those of the generic code bit for bit; only the per-operation passes over
memory are gone.

Entries
-------
An entry is a row of ``ent`` (int64, (n, 2)): ``(source, column)``, with sources

- ``CONST``: an exact Python float of the generic code (``consts[column]``): a structural
  constant (0, 1, -1 and the exact sums and products of such), skipped as joints.py skips it;
- ``PSRC``: column ``column`` of the parameter endpoints, row ``pidx[b]``;
- ``QSRC``: column ``column`` of the configuration endpoints, row ``qidx[b]``;
- ``ASRC``: row ``column`` of a table of entries computed per parameter box, ``pidx[b]``;
- ``XSRC``: row ``column`` of a table of entries of the full batch, ``b``.

Elements
--------
A row of ``prog`` (int64, (n_elements, WIDTH)): ``kind`` then entry numbers (``-1``: none):

- ``FIXED``: ``R`` (9, row by row) and ``t`` (3): a fixture or the tool, computed outside;
- ``REVOLUTE``: axis (3), axis point (3), pitch, then the terms of the joint angle (summed
  left to right, as ``value + extras + q`` in chain.py);
- ``PRISMATIC``: axis (3), then the angle's terms at the same place.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from premo.interval import rounding as r
from premo.interval.jit import kernel

from numba import prange as numba_prange  # isort: skip  (after jit, which sets its environment)

from premo.interval.scalar import add_ii, intersect_i, mul_ii, sqr_i, sub_ii
from premo.interval.scalar_elem import sin_i

__all__ = [
    "ASRC",
    "CONST",
    "FIXED",
    "PRISMATIC",
    "PSRC",
    "QSRC",
    "REVOLUTE",
    "THETA",
    "WIDTH",
    "XSRC",
    "run",
]

CONST, PSRC, QSRC, ASRC, XSRC = 0, 1, 2, 3, 4
FIXED, REVOLUTE, PRISMATIC = 0, 1, 2
#: where the angle's terms start in a joint's row, and the row width
THETA = 8
WIDTH = 16
#: batch elements per task of the parallel loop (scratch is allocated once per task)
CHUNK = 256
#: batches from this size on run on all cores
PARALLEL_MIN = 2**14

Float = npt.NDArray[np.float64]
Int = npt.NDArray[np.int64]
#: an entry in the kernel: ``(lo, hi, exact)``, ``exact`` for a float of the generic code
T3 = tuple[float, float, bool]
V3 = tuple[T3, T3, T3]
M9 = tuple[T3, T3, T3, T3, T3, T3, T3, T3, T3]


# ----------------------------------------------------------------------------- structure
# The small helpers are inlined at numba's level: a call between kernels is not inlined by
# LLVM (each kernel is its own library), and these run a hundred times per element.
# (lo, hi, exact): ``exact`` marks a Python float of the generic code (lo == hi); the
# helpers follow joints.mul / add / sub / sqr and ctx.meet exactly.
@kernel(inline=True)
def _smul(
    al: float, ah: float, ac: bool, bl: float, bh: float, bc: bool, tight: bool
) -> tuple[float, float, bool]:
    if (ac and al == 0.0) or (bc and bl == 0.0):
        return 0.0, 0.0, True
    if ac and al == 1.0:
        return bl, bh, bc
    if bc and bl == 1.0:
        return al, ah, ac
    if ac and al == -1.0:
        return -bh, -bl, bc
    if bc and bl == -1.0:
        return -ah, -al, ac
    if ac and bc:
        p = al * bl  # two Python floats, as the generic code multiplies them
        return p, p, True
    lo, hi = mul_ii(al, ah, bl, bh, tight)
    return lo, hi, False


@kernel(inline=True)
def _sadd(
    al: float, ah: float, ac: bool, bl: float, bh: float, bc: bool, tight: bool
) -> tuple[float, float, bool]:
    if ac and al == 0.0:
        return bl, bh, bc
    if bc and bl == 0.0:
        return al, ah, ac
    if ac and bc:
        s = al + bl
        return s, s, True
    lo, hi = add_ii(al, ah, bl, bh, tight)
    return lo, hi, False


@kernel(inline=True)
def _ssub(
    al: float, ah: float, ac: bool, bl: float, bh: float, bc: bool, tight: bool
) -> tuple[float, float, bool]:
    if bc and bl == 0.0:
        return al, ah, ac
    if ac and al == 0.0:
        return -bh, -bl, bc
    if ac and bc:
        d = al - bl
        return d, d, True
    lo, hi = sub_ii(al, ah, bl, bh, tight)
    return lo, hi, False


@kernel(inline=True)
def _ssqr(xl: float, xh: float, xc: bool, tight: bool) -> tuple[float, float, bool]:
    if xc and (xl == 0.0 or xl == 1.0):
        return xl, xh, True
    if xc and xl == -1.0:
        return 1.0, 1.0, True
    lo, hi = sqr_i(xl, xh, tight)
    return lo, hi, False


@kernel(inline=True)
def _sm(a: T3, b: T3, tight: bool) -> T3:
    return _smul(a[0], a[1], a[2], b[0], b[1], b[2], tight)


@kernel(inline=True)
def _sa(a: T3, b: T3, tight: bool) -> T3:
    return _sadd(a[0], a[1], a[2], b[0], b[1], b[2], tight)


@kernel(inline=True)
def _ss(a: T3, b: T3, tight: bool) -> T3:
    return _ssub(a[0], a[1], a[2], b[0], b[1], b[2], tight)


@kernel(inline=True)
def _sq(a: T3, tight: bool) -> T3:
    return _ssqr(a[0], a[1], a[2], tight)


@kernel(inline=True)
def _neg(a: T3) -> T3:
    return -a[1], -a[0], a[2]


@kernel
def _dot3(a0: T3, a1: T3, a2: T3, b0: T3, b1: T3, b2: T3, tight: bool) -> T3:
    """``add(add(mul(a0, b0), mul(a1, b1)), mul(a2, b2))``: a row of joints.matvec /
    matmul."""
    return _sa(_sa(_sm(a0, b0, tight), _sm(a1, b1, tight), tight), _sm(a2, b2, tight), tight)


@kernel
def _matvec(m: M9, x: V3, tight: bool) -> V3:
    return (
        _dot3(m[0], m[1], m[2], x[0], x[1], x[2], tight),
        _dot3(m[3], m[4], m[5], x[0], x[1], x[2], tight),
        _dot3(m[6], m[7], m[8], x[0], x[1], x[2], tight),
    )


@kernel
def _compose(ra: M9, ta: V3, rb: M9, tb: V3, tight: bool) -> tuple[M9, V3]:
    """joints.compose: ``(ra, ta) * (rb, tb)``."""
    rt = _matvec(ra, tb, tight)
    rot = (
        _dot3(ra[0], ra[1], ra[2], rb[0], rb[3], rb[6], tight),
        _dot3(ra[0], ra[1], ra[2], rb[1], rb[4], rb[7], tight),
        _dot3(ra[0], ra[1], ra[2], rb[2], rb[5], rb[8], tight),
        _dot3(ra[3], ra[4], ra[5], rb[0], rb[3], rb[6], tight),
        _dot3(ra[3], ra[4], ra[5], rb[1], rb[4], rb[7], tight),
        _dot3(ra[3], ra[4], ra[5], rb[2], rb[5], rb[8], tight),
        _dot3(ra[6], ra[7], ra[8], rb[0], rb[3], rb[6], tight),
        _dot3(ra[6], ra[7], ra[8], rb[1], rb[4], rb[7], tight),
        _dot3(ra[6], ra[7], ra[8], rb[2], rb[5], rb[8], tight),
    )
    t = (_sa(rt[0], ta[0], tight), _sa(rt[1], ta[1], tight), _sa(rt[2], ta[2], tight))
    return rot, t


# ----------------------------------------------------------------------------- Rodrigues
@kernel
def _vers(xl: float, xh: float, tight: bool) -> tuple[float, float]:
    """``1 - cos(x) = 2 sin^2(x / 2)`` as IntervalContext.vers computes it."""
    hl = r.mul_scalar(xl, 0.5, False, tight)
    hh = r.mul_scalar(xh, 0.5, True, tight)
    sl, sh = sin_i(hl, hh)
    ql, qh = sqr_i(sl, sh, tight)
    # doubling a number in [0, 1] is exact
    return ql * 2.0, qh * 2.0


@kernel
def _unit_term(v: T3, sj: T3, sk: T3, si: T3, tight: bool) -> T3:
    """``mul(v, meet(add(sj, sk), sub(1, si)))`` (joints._unit_complement)."""
    a = _sa(sj, sk, tight)
    if not a[2]:
        o = _ss((1.0, 1.0, True), si, tight)
        lo, hi = intersect_i(a[0], a[1], o[0], o[1])
        a = (lo, hi, False)
    return _sm(v, a, tight)


@kernel
def _rodrigues(w: V3, thl: float, thh: float, tight: bool) -> tuple[M9, M9]:
    """joints.rotation_from_axis_angle: the rotation and ``I - R`` (row by row) for the
    unit axis ``w`` and the angle ``[thl, thh]``."""
    sl, sh = sin_i(thl, thh)
    vl, vh = _vers(thl, thh, tight)
    s, v = (sl, sh, False), (vl, vh, False)
    wx, wy, wz = w
    sx, sy, sz = _sq(wx, tight), _sq(wy, tight), _sq(wz, tight)
    d0 = _unit_term(v, sy, sz, sx, tight)
    d1 = _unit_term(v, sx, sz, sy, tight)
    d2 = _unit_term(v, sx, sy, sz, tight)
    vxy = _sm(v, _sm(wx, wy, tight), tight)
    vxz = _sm(v, _sm(wx, wz, tight), tight)
    vyz = _sm(v, _sm(wy, wz, tight), tight)
    swx, swy, swz = _sm(s, wx, tight), _sm(s, wy, tight), _sm(s, wz, tight)
    one = (1.0, 1.0, True)
    rot = (
        _ss(one, d0, tight), _ss(vxy, swz, tight), _sa(vxz, swy, tight),
        _sa(vxy, swz, tight), _ss(one, d1, tight), _ss(vyz, swx, tight),
        _ss(vxz, swy, tight), _sa(vyz, swx, tight), _ss(one, d2, tight),
    )  # fmt: skip
    imr = (
        d0, _ss(swz, vxy, tight), _ss(_neg(vxz), swy, tight),
        _ss(_neg(vxy), swz, tight), d1, _ss(swx, vyz, tight),
        _ss(swy, vxz, tight), _ss(_neg(vyz), swx, tight), d2,
    )  # fmt: skip
    return rot, imr


# ----------------------------------------------------------------------------- elements
@kernel(inline=True)
def _val(vl: Float, vh: Float, vc: Int, k: int) -> T3:
    return vl[k], vh[k], vc[k] != 0


@kernel
def _element(
    row: Int, vl: Float, vh: Float, vc: Int, tight: bool
) -> tuple[M9, V3, V3, V3, float, float, float, float]:
    """Element ``row`` of the program: ``(R, t)``, and for a joint its axis, axis point,
    angle ``[lo, hi]`` and ``pitch * angle`` (the point's move needs them)."""
    zero = (0.0, 0.0, True)
    z3 = (zero, zero, zero)
    if row[0] == FIXED:
        rot = (
            _val(vl, vh, vc, row[1]), _val(vl, vh, vc, row[2]), _val(vl, vh, vc, row[3]),
            _val(vl, vh, vc, row[4]), _val(vl, vh, vc, row[5]), _val(vl, vh, vc, row[6]),
            _val(vl, vh, vc, row[7]), _val(vl, vh, vc, row[8]), _val(vl, vh, vc, row[9]),
        )  # fmt: skip
        t = (_val(vl, vh, vc, row[10]), _val(vl, vh, vc, row[11]), _val(vl, vh, vc, row[12]))
        return rot, t, z3, z3, 0.0, 0.0, 0.0, 0.0
    w = (_val(vl, vh, vc, row[1]), _val(vl, vh, vc, row[2]), _val(vl, vh, vc, row[3]))
    # the angle: its terms summed left to right (value + extras + configuration)
    tl, th = vl[row[THETA]], vh[row[THETA]]
    for k in range(THETA + 1, WIDTH):
        if row[k] < 0:
            break
        tl, th = add_ii(tl, th, vl[row[k]], vh[row[k]], tight)
    theta = (tl, th, False)
    if row[0] == PRISMATIC:
        one = (1.0, 1.0, True)
        eye = (one, zero, zero, zero, one, zero, zero, zero, one)
        t = (_sm(theta, w[0], tight), _sm(theta, w[1], tight), _sm(theta, w[2], tight))
        return eye, t, w, z3, tl, th, 0.0, 0.0
    q = (_val(vl, vh, vc, row[4]), _val(vl, vh, vc, row[5]), _val(vl, vh, vc, row[6]))
    rot, imr = _rodrigues(w, tl, th, tight)
    t = _matvec(imr, q, tight)
    hl = hh = 0.0
    if row[7] >= 0:
        hl, hh = mul_ii(vl[row[7]], vh[row[7]], tl, th, tight)
        ht = (hl, hh, False)
        t = (
            _sa(t[0], _sm(ht, w[0], tight), tight),
            _sa(t[1], _sm(ht, w[1], tight), tight),
            _sa(t[2], _sm(ht, w[2], tight), tight),
        )
    return rot, t, w, q, tl, th, hl, hh


@kernel
def _shift(x: T3, th: T3, w: T3, tight: bool) -> T3:
    """``x + theta * w`` by the interval operators (constants as point intervals)."""
    ml, mh = mul_ii(th[0], th[1], w[0], w[1], tight)
    lo, hi = add_ii(x[0], x[1], ml, mh, tight)
    return lo, hi, False


@kernel
def _move_point(
    kind: int, pitch: bool, rot: M9, t: V3, w: V3, q: V3, th: T3, ht: T3, p: V3, tight: bool
) -> V3:
    """The point ``p`` moved by one element (Chain.position's loop body)."""
    if kind == FIXED:  # joints.apply: R p + t
        rp = _matvec(rot, p, tight)
        return _sa(rp[0], t[0], tight), _sa(rp[1], t[1], tight), _sa(rp[2], t[2], tight)
    if kind == PRISMATIC:  # p + theta * w, plain interval operations
        return (
            _shift(p[0], th, w[0], tight),
            _shift(p[1], th, w[1], tight),
            _shift(p[2], th, w[2], tight),
        )
    # joints.revolute_apply: R (p - q) + q (+ pitch theta w)
    rel = (_ss(p[0], q[0], tight), _ss(p[1], q[1], tight), _ss(p[2], q[2], tight))
    o = _matvec(rot, rel, tight)
    o = (_sa(o[0], q[0], tight), _sa(o[1], q[1], tight), _sa(o[2], q[2], tight))
    if pitch:
        o = (
            _sa(o[0], _sm(ht, w[0], tight), tight),
            _sa(o[1], _sm(ht, w[1], tight), tight),
            _sa(o[2], _sm(ht, w[2], tight), tight),
        )
    return o


@kernel
def _values(
    ent: Int,
    consts: Float,
    tabs: tuple[Float, Float, Float, Float, Float, Float, Float, Float],
    pr: int,
    qr: int,
    b: int,
    vl: Float,
    vh: Float,
) -> None:
    """Every entry's endpoints for batch element ``b`` into ``vl``, ``vh``."""
    p_lo, p_hi, q_lo, q_hi, a_lo, a_hi, x_lo, x_hi = tabs
    for e in range(ent.shape[0]):
        src, col = ent[e, 0], ent[e, 1]
        if src == CONST:
            vl[e] = vh[e] = consts[col]
        elif src == PSRC:
            vl[e], vh[e] = p_lo[pr, col], p_hi[pr, col]
        elif src == QSRC:
            vl[e], vh[e] = q_lo[qr, col], q_hi[qr, col]
        elif src == ASRC:
            vl[e], vh[e] = a_lo[col, pr], a_hi[col, pr]
        else:
            vl[e], vh[e] = x_lo[col, b], x_hi[col, b]


@kernel
def _evaluate(
    prog: Int, vl: Float, vh: Float, vc: Int, span: Int, out_lo: Float, out_hi: Float,
    codes: Int, b: int, tight: bool,
) -> None:  # fmt: skip
    """One batch element: the elements, the pose, the point (see :func:`_run`)."""
    zero = (0.0, 0.0, True)
    one = (1.0, 1.0, True)
    rot: M9 = (one, zero, zero, zero, one, zero, zero, zero, one)
    t: V3 = (zero, zero, zero)
    first = True
    for e in range(span[0], span[1]):
        re, te, _, _, _, _, _, _ = _element(prog[e], vl, vh, vc, tight)
        if first:
            rot, t, first = re, te, False
        else:
            rot, t = _compose(rot, t, re, te, tight)
    for i in range(9):
        out_lo[i, b], out_hi[i, b] = rot[i][0], rot[i][1]
        if b == 0:
            codes[i] = rot[i][2]
    for i in range(3):
        out_lo[9 + i, b], out_hi[9 + i, b] = t[i][0], t[i][1]
        if b == 0:
            codes[9 + i] = t[i][2]
    if span[3] < 0:
        return
    p = _element(prog[span[3]], vl, vh, vc, tight)[1]
    for e in range(span[3] - 1, span[2] - 1, -1):
        re, te, w, q, tl, th, hl, hh = _element(prog[e], vl, vh, vc, tight)
        kind = prog[e, 0]
        pitch = kind == REVOLUTE and prog[e, 7] >= 0
        p = _move_point(kind, pitch, re, te, w, q, (tl, th, False), (hl, hh, False), p, tight)
    for i in range(3):
        out_lo[12 + i, b], out_hi[12 + i, b] = p[i][0], p[i][1]
        if b == 0:
            codes[12 + i] = p[i][2]


@kernel
def _chunk(
    c: int,
    prog: Int,
    ent: Int,
    consts: Float,
    tabs: tuple[Float, Float, Float, Float, Float, Float, Float, Float],
    pidx: Int,
    qidx: Int,
    span: Int,
    out: tuple[Float, Float, Int],
    tight: bool,
) -> None:
    """Batch elements ``c * CHUNK`` to ``(c + 1) * CHUNK`` (see :func:`run`)."""
    n_ent = ent.shape[0]
    vl = np.empty(n_ent)
    vh = np.empty(n_ent)
    vc = np.zeros(n_ent, dtype=np.int64)
    for e in range(n_ent):
        vc[e] = 1 if ent[e, 0] == CONST else 0
    for b in range(c * CHUNK, min(pidx.shape[0], (c + 1) * CHUNK)):
        _values(ent, consts, tabs, pidx[b], qidx[b], b, vl, vh)
        _evaluate(prog, vl, vh, vc, span, out[0], out[1], out[2], b, tight)


@kernel
def _run_serial(
    prog: Int,
    ent: Int,
    consts: Float,
    tabs: tuple[Float, Float, Float, Float, Float, Float, Float, Float],
    pidx: Int,
    qidx: Int,
    span: Int,
    out: tuple[Float, Float, Int],
    tight: bool,
) -> None:
    for c in range((pidx.shape[0] + CHUNK - 1) // CHUNK):
        _chunk(c, prog, ent, consts, tabs, pidx, qidx, span, out, tight)


@kernel(parallel=True)
def _run_parallel(
    prog: Int,
    ent: Int,
    consts: Float,
    tabs: tuple[Float, Float, Float, Float, Float, Float, Float, Float],
    pidx: Int,
    qidx: Int,
    span: Int,
    out: tuple[Float, Float, Int],
    tight: bool,
) -> None:
    for c in numba_prange((pidx.shape[0] + CHUNK - 1) // CHUNK):
        _chunk(c, prog, ent, consts, tabs, pidx, qidx, span, out, tight)


def run(
    prog: Int,
    ent: Int,
    consts: Float,
    tabs: tuple[Float, Float, Float, Float, Float, Float, Float, Float],
    pidx: Int,
    qidx: Int,
    span: tuple[int, int, int, int],
) -> tuple[Float, Float, Int]:
    """Evaluate a program (see the module docstring) over the batch ``pidx``/``qidx``.

    Returns
    -------
    lo, hi : ndarray, shape (15, B)
        The pose ``R`` (9, row by row) and ``t`` (3), then the point (3).
    codes : ndarray of int64, shape (15,)
        1 where an output is an exact float of the generic code (then ``lo == hi`` is it).
    """
    nb = pidx.shape[0]
    out_lo = np.empty((15, nb))
    out_hi = np.empty((15, nb))
    codes = np.zeros(15, dtype=np.int64)
    spans = np.array(span, dtype=np.int64)
    # the threads pay off on large batches only (and a loaded machine makes them wait)
    loop = _run_parallel if nb >= PARALLEL_MIN else _run_serial
    loop(prog, ent, consts, tabs, pidx, qidx, spans, (out_lo, out_hi, codes),
         r.get_rounding() == "tight")  # fmt: skip
    return out_lo, out_hi, codes
