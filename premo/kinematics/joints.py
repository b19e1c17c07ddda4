"""Rigid transforms of the chain's elements, written once for floats and intervals.

Every function takes an arithmetic context (:class:`premo.interval.ctx.Context`: floats,
intervals, dual numbers or an expression graph) and works entry by entry: a rotation is a
3x3 nested list of entries and a vector a list of three, each entry an array (or interval
array) of the batch shape. Keeping the entries apart lets a shared subexpression
(``vers * wx * wy``) be computed once and lets the interval version skip the structural
zeros of a 4x4 matrix.

Conventions (space frame, zero configuration; Murray, Li and Sastry's product of
exponentials as in thesis chapter 4): a revolute joint rotates by its joint value about the
unit axis ``w`` through ``q``; a prismatic joint translates by its joint value along ``w``;
a helical joint does both, advancing ``pitch * angle`` along ``w``. A fixture error is
``Trans(d) Rot_z(phi about c)`` (thesis eqs. 5.1-5.4).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from premo.interval.ctx import Context

Entry = Any  # an ndarray or an Interval of the batch shape, or an exact Python float
Vec = list[Entry]
Mat = list[list[Entry]]


# Structural constants. A Python float 0.0 or 1.0 in a matrix or vector (identity rotations
# of prismatic joints, the z row of a fixture, exactly known axis components) is exact; the
# helpers below skip products and sums with them, which costs nothing on floats and saves
# most of the work (and a rounding step each) on intervals. They only ever return an
# operand or an exact zero, so they cannot loosen or invalidate an enclosure.
def _is(x: Entry, c: float) -> bool:
    return type(x) is float and x == c


def fold(ctx: Context, x: Entry) -> Entry:
    """An entry that is exactly 0, 1 or -1 over the whole batch, as that float.

    The same set, so nothing is lost; it lets the helpers below skip the work (exactly
    known axis components and axis points are mostly such constants). Each context
    recognises its own constants (:meth:`~premo.interval.ctx.Context.fold`).

    Folding skips rounding steps, so it changes bits: it is applied only to entries that
    depend on the parameters alone (axes, points, the tool point, fixtures), never to
    configuration-dependent ones, whose fold would be decided over the whole batch.
    """
    return ctx.fold(x)


def fold_vec(ctx: Context, v: Vec) -> Vec:
    """:func:`fold` on each entry."""
    return [ctx.fold(x) for x in v]


def mul(a: Entry, b: Entry) -> Entry:
    """``a * b``, exact and free when either factor is the float 0.0, 1.0 or -1.0."""
    if _is(a, 0.0) or _is(b, 0.0):
        return 0.0
    if _is(a, 1.0):
        return b
    if _is(b, 1.0):
        return a
    if _is(a, -1.0):
        return -b
    if _is(b, -1.0):
        return -a
    return a * b


def add(a: Entry, b: Entry) -> Entry:
    """``a + b``, exact and free when either term is the float 0.0."""
    if _is(a, 0.0):
        return b
    if _is(b, 0.0):
        return a
    return a + b


def sub(a: Entry, b: Entry) -> Entry:
    """``a - b``, exact and free when ``b`` is the float 0.0 (or ``a`` is, as ``-b``)."""
    if _is(b, 0.0):
        return a
    if _is(a, 0.0):
        return -b
    return a - b


def sqr(ctx: Context, x: Entry) -> Entry:
    """``x**2`` by the context; exact for the floats 0.0, 1.0 and -1.0."""
    if _is(x, 0.0) or _is(x, 1.0):
        return x
    if _is(x, -1.0):
        return 1.0
    return ctx.sqr(x)


def rotation_from_axis_angle(ctx: Context, w: Vec, theta: Entry) -> tuple[Mat, Mat]:
    """Rodrigues' formula for a unit axis: ``R = I + sin(t) W + (1 - cos(t)) W^2``.

    Parameters
    ----------
    ctx : context
    w : list of 3 entries
        Unit axis (for intervals: an enclosure of the unit axes).
    theta : entry
        Rotation angle, rad.

    Returns
    -------
    R : 3x3 entries
        The rotation (thesis eqs. 4.6 and 4.13, written with ``W^2 = w w^T - I``, valid for
        unit ``w``, so that the diagonal is ``1 - vers * (1 - w_i^2)`` with no cancellation).
    I_minus_R : 3x3 entries
        ``I - R``, computed directly (it multiplies the axis point).
    """
    s = ctx.sin(theta)
    v = ctx.vers(theta)
    wx, wy, wz = w
    sx, sy, sz = sqr(ctx, wx), sqr(ctx, wy), sqr(ctx, wz)
    d0 = mul(v, _unit_complement(ctx, sy, sz, sx))
    d1 = mul(v, _unit_complement(ctx, sx, sz, sy))
    d2 = mul(v, _unit_complement(ctx, sx, sy, sz))
    vxy = mul(v, mul(wx, wy))
    vxz = mul(v, mul(wx, wz))
    vyz = mul(v, mul(wy, wz))
    swx, swy, swz = mul(s, wx), mul(s, wy), mul(s, wz)
    rot = [
        [sub(1.0, d0), sub(vxy, swz), add(vxz, swy)],
        [add(vxy, swz), sub(1.0, d1), sub(vyz, swx)],
        [sub(vxz, swy), add(vyz, swx), sub(1.0, d2)],
    ]
    i_minus_r = [
        [d0, sub(swz, vxy), sub(-vxz, swy)],
        [sub(-vxy, swz), d1, sub(swx, vyz)],
        [sub(swy, vxz), sub(-vyz, swx), d2],
    ]
    return rot, i_minus_r


def _unit_complement(ctx: Context, sj: Entry, sk: Entry, si: Entry) -> Entry:
    """``w_j^2 + w_k^2``, which equals ``1 - w_i^2`` for a unit ``w``.

    On intervals both forms enclose the same number for every unit axis of the box, so
    their intersection does too; it is much tighter than either where the axis direction
    is uncertain (the sum forgets that the components lie on the sphere).
    """
    return ctx.meet(add(sj, sk), lambda: sub(1.0, si))


def constants(ctx: Context, box: Any) -> list[Entry]:
    """The entries of a fixed model box (flattened) as constants of ``ctx``: the nominal
    floats for float evaluation, the enclosures for interval evaluation."""
    lo, hi, mid = (
        np.asarray(a, dtype=np.float64).reshape(-1) for a in (box.lo, box.hi, box.nominal)
    )
    return [ctx.constant(float(m), float(a), float(b)) for m, a, b in zip(mid, lo, hi, strict=True)]


def matvec(m: Mat, x: Vec) -> Vec:
    """``m @ x`` for 3x3 entries and a 3-vector."""
    return [add(add(mul(m[i][0], x[0]), mul(m[i][1], x[1])), mul(m[i][2], x[2])) for i in range(3)]


def matmul(a: Mat, b: Mat) -> Mat:
    """``a @ b`` for 3x3 entries."""
    return [
        [
            add(add(mul(a[i][0], b[0][j]), mul(a[i][1], b[1][j])), mul(a[i][2], b[2][j]))
            for j in range(3)
        ]
        for i in range(3)
    ]


def identity() -> Mat:
    """The 3x3 identity as entries (exact floats)."""
    return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def revolute(
    ctx: Context, w: Vec, q: Vec, theta: Entry, pitch: Entry | None = None
) -> tuple[Mat, Vec]:
    """Screw motion about axis ``w`` through ``q`` by ``theta`` (thesis eqs. 4.16, 4.23).

    Returns ``(R, t)`` with ``t = (I - R) q + pitch * theta * w``.
    """
    w, q = fold_vec(ctx, w), fold_vec(ctx, q)
    rot, imr = rotation_from_axis_angle(ctx, w, theta)
    t = matvec(imr, q)
    if pitch is not None:
        ht = pitch * theta
        t = [add(t[i], mul(ht, w[i])) for i in range(3)]
    return rot, t


def revolute_apply(
    ctx: Context, w: Vec, q: Vec, theta: Entry, p: Vec, pitch: Entry | None = None
) -> Vec:
    """Move the point ``p`` by the screw motion: ``R (p - q) + q (+ pitch theta w)``.

    The same map as :func:`revolute`, arranged so that ``q`` enters once per component
    (tighter in interval arithmetic than ``R p + (I - R) q``).
    """
    # p is not folded: past the first joint it depends on the configurations, and a fold
    # decided over the whole batch would make one configuration's bits depend on the
    # others (the tool point it starts from is folded where the chain builds it)
    w, q = fold_vec(ctx, w), fold_vec(ctx, q)
    rot, _ = rotation_from_axis_angle(ctx, w, theta)
    rel = [sub(p[i], q[i]) for i in range(3)]
    out = matvec(rot, rel)
    out = [add(out[i], q[i]) for i in range(3)]
    if pitch is not None:
        ht = pitch * theta
        out = [add(out[i], mul(ht, w[i])) for i in range(3)]
    return out


def prismatic(ctx: Context, w: Vec, d: Entry) -> tuple[Mat, Vec]:
    """Translation by ``d`` along the unit axis ``w`` (thesis eq. 4.20)."""
    w = fold_vec(ctx, w)
    return identity(), [mul(d, w[0]), mul(d, w[1]), mul(d, w[2])]


def fixture(ctx: Context, dx: Entry, dy: Entry, phi: Entry, c: Vec) -> tuple[Mat, Vec]:
    """Fixture error ``Trans(d) Rot_z(phi about c)``: ``x -> Rz (x - c) + c + d``."""
    # a fixture depends on the parameters only, so folding its exact zeros (no play) is
    # the same decision for every configuration of a batch
    dx, dy = ctx.fold(dx), ctx.fold(dy)
    s = ctx.fold(ctx.sin(phi))
    v = ctx.fold(ctx.vers(phi))
    cz = sub(1.0, v)
    rot = [[cz, -s, 0.0], [s, cz, 0.0], [0.0, 0.0, 1.0]]
    # t = (I - Rz) c + d
    t = [
        add(add(mul(v, c[0]), mul(s, c[1])), dx),
        add(sub(mul(v, c[1]), mul(s, c[0])), dy),
        0.0,
    ]
    return rot, t


def compose(a: tuple[Mat, Vec], b: tuple[Mat, Vec]) -> tuple[Mat, Vec]:
    """``a * b`` for rigid transforms given as ``(R, t)``."""
    ra, ta = a
    rb, tb = b
    # tb is not folded: a joint's translation depends on the configurations (see
    # revolute_apply); the parameter-only entries come folded from their source
    rt = matvec(ra, tb)
    return matmul(ra, rb), [add(rt[i], ta[i]) for i in range(3)]


def apply(transform: tuple[Mat, Vec], p: Vec) -> Vec:
    """``R p + t``."""
    rot, t = transform
    rp = matvec(rot, p)
    return [add(rp[i], t[i]) for i in range(3)]


def screw_expm(
    ctx: Context, w: Vec, q: Vec, theta: Entry, pitch: Entry | None = None, order: int = 5
) -> tuple[Mat, Vec]:
    """Screw motion as the matrix exponential of the twist (thesis eq. 4.31, method 2).

    The twist is ``S = [[hat(w) theta, v theta], [0, 0]]`` with ``v = -w x q + pitch w``;
    its exponential is the context's (:meth:`~premo.interval.ctx.Context.expm`: on
    intervals enclosed with Taylor order ``order``, remainder bound, scaling and
    squaring; on floats scipy's).
    """
    wx, wy, wz = w
    v = [wz * q[1] - wy * q[2], wx * q[2] - wz * q[0], wy * q[0] - wx * q[1]]  # -w x q
    if pitch is not None:
        v = [v[i] + pitch * w[i] for i in range(3)]
    zero = 0.0 * theta
    rows = [
        [zero, -wz * theta, wy * theta, v[0] * theta],
        [wz * theta, zero, -wx * theta, v[1] * theta],
        [-wy * theta, wx * theta, zero, v[2] * theta],
        [zero, zero, zero, zero],
    ]
    mat = ctx.stack([ctx.stack(r, axis=-1) for r in rows], axis=-2)
    e = ctx.expm(mat, order=order)
    return [[e[..., i, j] for j in range(3)] for i in range(3)], [e[..., i, 3] for i in range(3)]
