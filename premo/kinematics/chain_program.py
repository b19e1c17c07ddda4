"""The chain as a program of the fused kernel (:mod:`premo.kinematics.chain_kernel`).

:func:`fused` gathers, from a :class:`~premo.kinematics.chain.Chain` and interval parameter
boxes, what its elements need as entries of the kernel, with the decisions the generic code
takes over the whole batch (folding exactly known entries to the floats 0, 1, -1) taken the
same way, here, once per call; the kernel then evaluates the pose and the point for every
element of the batch. Everything here is vectorised over the parameter boxes only; what
depends on the configurations is left to the kernel, except an eccentric joint's moving axis
point (computed by the generic code on the batch, then read by the kernel).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from premo.interval import Interval
from premo.interval import rounding as r
from premo.interval.ctx import iv
from premo.interval.jit import kernel
from premo.interval.scalar import add_ii, div_ii, sqr_i, sqrt_i
from premo.kinematics import chain_kernel as K
from premo.kinematics import joints as J

if TYPE_CHECKING:
    from premo.kinematics.layout import Field

#: a :class:`premo.kinematics.chain.Chain` (which imports this module)
Chain = Any

__all__ = ["Program", "compile_inline_helpers", "fused", "unit_axes"]

Float = npt.NDArray[np.float64]
Entry = Any  # a Python float (exact) or an Interval


class Program:
    """The kernel's tables for parameter boxes ``P`` (..., n) and configurations ``Q``
    (..., n_joints), and the element rows added to it (see the kernel's docstring)."""

    def __init__(self, P: Interval, Q: Interval) -> None:
        self.pshape = P.shape[:-1]
        self.shape = np.broadcast_shapes(self.pshape, Q.shape[:-1])
        self.kp = math.prod(self.pshape)
        self.p = P
        self.p_lo = np.ascontiguousarray(P.lo.reshape(self.kp, P.shape[-1]))
        self.p_hi = np.ascontiguousarray(P.hi.reshape(self.kp, P.shape[-1]))
        kq = math.prod(Q.shape[:-1])
        self.q_lo = np.ascontiguousarray(Q.lo.reshape(kq, Q.shape[-1]))
        self.q_hi = np.ascontiguousarray(Q.hi.reshape(kq, Q.shape[-1]))
        self.pidx = _rows(self.pshape, self.shape)
        self.qidx = _rows(Q.shape[:-1], self.shape)
        self.ent: list[tuple[int, int]] = []
        self.consts: list[float] = []
        self.tables: dict[int, tuple[list[Float], list[Float]]] = {
            K.ASRC: ([], []),
            K.XSRC: ([], []),
        }
        self.rows: list[list[int]] = []

    # ------------------------------------------------------------------ entries
    def _new(self, src: int, col: int) -> int:
        self.ent.append((src, col))
        return len(self.ent) - 1

    def const(self, c: float) -> int:
        """An exact Python float of the generic code."""
        self.consts.append(c)
        return self._new(K.CONST, len(self.consts) - 1)

    def column(self, i: int, folded: Entry) -> int:
        """Parameter column ``i`` as the generic code holds it (``folded``: a float, or the
        column itself)."""
        return self.const(folded) if isinstance(folded, float) else self._new(K.PSRC, i)

    def config(self, k: int) -> int:
        """Configuration column ``k``."""
        return self._new(K.QSRC, k)

    def entry(self, x: Entry) -> int:
        """Any entry: a float, or an Interval broadcasting to the batch."""
        if not isinstance(x, Interval):
            return self.const(float(x))
        if np.broadcast_shapes(x.shape, self.pshape) == self.pshape:
            src, shape = K.ASRC, self.pshape
        else:
            src, shape = K.XSRC, self.shape
        lo_t, hi_t = self.tables[src]
        lo_t.append(np.broadcast_to(x.lo, shape).reshape(-1))
        hi_t.append(np.broadcast_to(x.hi, shape).reshape(-1))
        return self._new(src, len(lo_t) - 1)

    def add_row(
        self, kind: int, entries: Sequence[int], pitch: int = -1, theta: Sequence[int] = ()
    ) -> None:
        """An element: FIXED with its 12 entries, or a joint with axis (and point), pitch and
        the terms of its angle."""
        row = [-1] * K.WIDTH
        row[0] = kind
        row[1 : 1 + len(entries)] = entries
        row[7] = pitch if kind != K.FIXED else row[7]
        if len(theta) > K.WIDTH - K.THETA:
            raise ValueError(f"a joint angle of at most {K.WIDTH - K.THETA} terms")
        row[K.THETA : K.THETA + len(theta)] = theta
        self.rows.append(row)

    # ------------------------------------------------------------------ evaluation
    def _table(self, src: int, n: int) -> tuple[Float, Float]:
        lo_t, hi_t = self.tables[src]
        if not lo_t:
            return np.zeros((1, 1)), np.zeros((1, 1))
        return np.stack(lo_t), np.stack(hi_t)

    def run(self, span: tuple[int, int, int, int]) -> list[Entry]:
        """The 15 outputs (pose ``R``, ``t``, point) as the generic code would hold them:
        exact floats, or Intervals of the batch shape."""
        a = self._table(K.ASRC, self.kp)
        x = self._table(K.XSRC, len(self.pidx))
        tabs = (self.p_lo, self.p_hi, self.q_lo, self.q_hi, a[0], a[1], x[0], x[1])
        prog = np.array(self.rows, dtype=np.int64).reshape(-1, K.WIDTH)
        ent = np.array(self.ent, dtype=np.int64).reshape(-1, 2)
        consts = np.array([*self.consts, 0.0])
        lo, hi, codes = K.run(prog, ent, consts, tabs, self.pidx, self.qidx, span)
        out: list[Entry] = []
        for i in range(15):
            if codes[i]:
                out.append(float(lo[i, 0]))
            else:
                out.append(Interval(lo[i].reshape(self.shape), hi[i].reshape(self.shape)))
        return out


def _rows(shape: tuple[int, ...], full: tuple[int, ...]) -> npt.NDArray[np.int64]:
    """For each element of the batch ``full`` (flattened), its row in a table of ``shape``."""
    idx = np.arange(math.prod(shape), dtype=np.int64).reshape(shape)
    return np.ascontiguousarray(np.broadcast_to(idx, full).reshape(-1))


# ----------------------------------------------------------------------------- gathering
def _vec(chain: Chain, P: Interval, field: Field) -> list[tuple[Entry, int | None]]:
    """Chain._vec: each component folded, with its parameter column where it is one."""
    out: list[tuple[Entry, int | None]] = []
    env: dict[str, Any] | None = None
    for i, e in zip(field.index, field.exprs, strict=True):
        c = P[..., i]
        if e is None:
            out.append((iv.fold(c), i))
            continue
        if env is None:
            env = {name: P[..., k] for name, k in chain._named.items()}
        out.append((iv.fold(e.evaluate(iv, env) + c), None))
    return out


def _ids(prog: Program, comps: Sequence[tuple[Entry, int | None]]) -> list[int]:
    return [prog.entry(v) if i is None else prog.column(i, v) for v, i in comps]


def _axis(prog: Program, chain: Chain, P: Interval, field: Field) -> list[int]:
    """The joint's unit axis (Chain._joint_parts, then folded as joints.py folds it)."""
    comps = [v for v, _ in _vec(chain, P, field)]
    if all(type(c) is float for c in comps) and sorted(abs(c) for c in comps) == [0, 0, 1]:
        return [prog.const(c) for c in comps]
    lo = np.empty((prog.kp, 3))
    hi = np.empty((prog.kp, 3))
    for i, c in enumerate(comps):
        ci = c if isinstance(c, Interval) else Interval(np.array(c), np.array(c))
        lo[:, i] = np.broadcast_to(ci.lo, prog.pshape).reshape(-1)
        hi[:, i] = np.broadcast_to(ci.hi, prog.pshape).reshape(-1)
    nl, nh = unit_axes(lo, hi)
    shape = prog.pshape
    return [
        prog.entry(iv.fold(Interval(nl[:, i].reshape(shape), nh[:, i].reshape(shape))))
        for i in range(3)
    ]


def _joint(
    prog: Program, chain: Chain, P: Interval, Q: Interval, k: int, entry: dict[str, Any]
) -> None:
    w = _axis(prog, chain, P, entry["axis"])
    terms = [prog._new(K.PSRC, entry["value"])]
    terms += [prog._new(K.PSRC, extra) for extra in entry.get("extras", ())]
    terms.append(prog.config(k))
    if entry["spec"].type == "prismatic":
        prog.add_row(K.PRISMATIC, w, theta=terms)
        return
    point = _vec(chain, P, entry["point"])
    if "eccentricity" in entry:
        from premo.kinematics.eccentricity import offset

        # the axis point turns with the joint: computed on the batch by the generic code
        value = P[..., entry["value"]]
        for extra in entry.get("extras", ()):
            value = value + P[..., extra]
        theta = value + Q[..., k]
        r, a, u, v = entry["eccentricity"]
        shift = offset(iv, P[..., r], P[..., a], theta, u, v)
        q = [prog.entry(iv.fold(point[i][0] + shift[i])) for i in range(3)]
        terms = [prog.entry(theta)]
    else:
        q = _ids(prog, point)
    pitch = _ids(prog, _vec(chain, P, entry["pitch"])[:1])[0] if "pitch" in entry else -1
    prog.add_row(K.REVOLUTE, [*w, *q], pitch=pitch, theta=terms)


def fused(chain: Chain, P: Interval, Q: Interval, span: tuple[int, int, int, int]) -> list[Entry]:
    """The pose and the point of ``chain`` for parameter boxes ``P`` and configurations
    ``Q`` by the fused kernel.

    ``span`` indexes the chain's elements (:meth:`Chain._elements`, then the tool's own
    transform as the last one): the pose composes elements ``span[0]:span[1]``; the point
    starts at the translation of element ``span[3]`` (the tool: the tool point) and moves
    back through elements ``span[2]:span[3]`` (``span[3] = -1``: no point). Returns the 15
    outputs of :meth:`Program.run`.
    """
    prog = Program(P, Q)
    for kind, item in chain._elements():
        if kind == "fixture":
            c = J.constants(iv, item["spec"].center_box)
            rot, t = J.fixture(iv, P[..., item["dx"]], P[..., item["dy"]], P[..., item["phi"]], c)
            prog.add_row(K.FIXED, [prog.entry(x) for x in (*rot[0], *rot[1], *rot[2], *t)])
        else:
            _joint(prog, chain, P, Q, *item)
    box = chain.model.tool.rotation_box
    rot_ids = [prog.entry(x) for x in J.constants(iv, box)]
    prog.add_row(K.FIXED, [*rot_ids, *_ids(prog, _vec(chain, P, chain._tool))])
    return prog.run(span)


# ----------------------------------------------------------------------------- unit axes
@kernel
def _unit_component(a: float, s: float, tight: bool) -> tuple[float, float]:
    """ctx._unit_component: ``a / sqrt(a^2 + s)`` at the point ``(a, s)``, clamped."""
    ql, qh = sqr_i(a, a, tight)
    ql, qh = add_ii(ql, qh, s, s, tight)
    dl, dh = sqrt_i(ql, qh, tight)
    lo, hi = div_ii(a, a, dl, dh, tight)
    if s == 0 and a != 0:
        lo = hi = 1.0 if a > 0 else -1.0
    if a == 0:
        lo = hi = 0.0
    # np.maximum / np.minimum: NaN propagates
    lo = lo if (lo != lo or lo >= -1.0) else -1.0
    hi = hi if (hi != hi or hi <= 1.0) else 1.0
    return lo, hi


@kernel
def _unit_axes(lo: Float, hi: Float, out_lo: Float, out_hi: Float, tight: bool) -> None:
    sql = np.empty(3)
    sqh = np.empty(3)
    for row in range(lo.shape[0]):
        for i in range(3):
            sql[i], sqh[i] = sqr_i(lo[row, i], hi[row, i], tight)
        for i in range(3):
            j, k = (1, 2) if i == 0 else ((0, 2) if i == 1 else (0, 1))
            s_lo, s_hi = add_ii(sql[j], sqh[j], sql[k], sqh[k], tight)
            a_lo, a_hi = lo[row, i], hi[row, i]
            f_lo = _unit_component(a_lo, s_hi if a_lo >= 0 else s_lo, tight)[0]
            f_hi = _unit_component(a_hi, s_lo if a_hi >= 0 else s_hi, tight)[1]
            out_lo[row, i] = f_lo if (f_lo != f_lo or f_lo >= -1.0) else -1.0
            out_hi[row, i] = f_hi if (f_hi != f_hi or f_hi <= 1.0) else 1.0


def unit_axes(lo: Float, hi: Float) -> tuple[Float, Float]:
    """:meth:`premo.interval.ctx.IntervalContext.normalize` of boxes of vectors (K, 3),
    bit for bit: the tight enclosure of ``{w / |w|}`` per box, returned as ``(lo, hi)``."""
    lo = np.ascontiguousarray(lo, dtype=np.float64)
    hi = np.ascontiguousarray(hi, dtype=np.float64)
    out_lo, out_hi = np.empty_like(lo), np.empty_like(hi)
    _unit_axes(lo, hi, out_lo, out_hi, r.get_rounding() == "tight")
    return out_lo, out_hi


def compile_inline_helpers(tight: bool) -> None:
    """Call the helpers numba inlines into the kernels once each, so that they also exist
    as kernels of their own (the assembly test reads every registered kernel's code)."""
    a = (0.5, 1.0, False)
    K._smul(*a, *a, tight), K._sadd(*a, *a, tight), K._ssub(*a, *a, tight), K._ssqr(*a, tight)
    K._sm(a, a, tight), K._sa(a, a, tight), K._ss(a, a, tight), K._sq(a, tight), K._neg(a)
    K._val(np.ones(1), np.ones(1), np.zeros(1, dtype=np.int64), 0)
