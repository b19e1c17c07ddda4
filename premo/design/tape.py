"""Expression graphs compiled to a flat tape, and the kernels that sweep it over a box.

:func:`tape_of` turns a :class:`~premo.design.graph.Function` into a :class:`Tape`: one op
code per node in topological order, the slots of its arguments, constants as endpoint
pairs, and, for each node, which variables its gradient depends on and whether that partial
derivative is structurally 1 (the sparsity pattern of :mod:`premo.interval.sparse_dual`,
fixed by the graph alone). Variables no node reads are left out of the tape (``columns``
maps the tape's variables to the function's).

The kernels here handle one box, held as endpoint arrays; the drivers that run them over a
whole frontier are :mod:`premo.design.contractors`. Every interval operation is a compiled
one of :mod:`premo.interval.scalar` and :mod:`premo.interval.scalar_elem` (which round in
:mod:`premo.interval.rounding` only), so the sweeps compute bit for bit what the
vectorised natural extension and reverse operations compute on the same node values.

:func:`forward`
    the natural interval extension, each node optionally intersected with its previous
    value (the forward sweep of a forward-backward contractor);
:func:`backward`
    the backward sweep through the reverse operations;
:func:`hc4`
    forward-backward (HC4-revise) passes on one box under output constraints (the
    gradients of the centered step are :func:`premo.design.tape_box.gradients`).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from premo.design.graph import Function
from premo.interval.jit import kernel
from premo.interval.scalar import add_ii, intersect_i, mul_ii, neg_i, sqr_i, sub_ii
from premo.interval.scalar_elem import cos_i, cos_rev_i, mul_rev_i, sin_i, sin_rev_i, sqr_rev_i

Float = NDArray[np.float64]
Int = NDArray[np.int64]

# op codes (module constants: numba freezes them into the kernels)
VAR, CONST, ADD, SUB, MUL, NEG, SIN, COS, SQR = range(9)
OPS = {"var": VAR, "const": CONST, "add": ADD, "sub": SUB, "mul": MUL}
OPS.update({"neg": NEG, "sin": SIN, "cos": COS, "sqr": SQR})
# gradient entry kinds: no dependence (exact 0), an exact 1, an interval
G_ZERO, G_ONE, G_ANY = 0, 1, 2

Mark = NDArray[np.uint8]
#: the arrays of a tape as the kernels take them: op, arg0, arg1, var, const lo, const hi,
#: outputs, gradient kinds (N, kv), twins, output subgraphs (m, N)
TapeArrays = tuple[Int, Int, Int, Int, Float, Float, Int, NDArray[np.int8], Int, NDArray[np.uint8]]

__all__ = ["Tape", "activate", "backward", "forward", "hc4", "tape_of"]


@dataclass(frozen=True)
class Tape:
    """A function's graph as flat arrays (see the module docstring).

    Attributes
    ----------
    arrays : tuple of ndarray
        ``(op, arg0, arg1, var, const_lo, const_hi, out, grad, twin)``: op codes (N,),
        argument slots (N,) (-1: none), tape variable of each ``var`` node (N,) (-1:
        none), constant endpoints (N,), output slots (m,), gradient kinds (N, kv), the
        cosine of a sine's argument and the sine of a cosine's (N,) (-1: none), the
        nodes each output depends on (m, N).
    columns : ndarray of int, shape (kv,)
        The function's variable behind each tape variable, in increasing order.
    k : int
        The function's number of variables.
    """

    arrays: TapeArrays
    columns: Int
    k: int

    @property
    def m(self) -> int:
        """Number of outputs."""
        return int(self.arrays[6].shape[0])

    @property
    def kv(self) -> int:
        """Number of variables the graph reads."""
        return int(self.columns.shape[0])


_TAPES: weakref.WeakKeyDictionary[Function, Tape] = weakref.WeakKeyDictionary()


def tape_of(function: Function) -> Tape:
    """The tape of ``function`` (built once per function object)."""
    tape = _TAPES.get(function)
    if tape is None:
        tape = _build(function)
        _TAPES[function] = tape
    return tape


def _build(function: Function) -> Tape:
    nodes = function.nodes
    used = sorted({n.index for n in nodes if n.op == "var" and n.index is not None})
    where = {c: v for v, c in enumerate(used)}
    size = len(nodes)
    op = np.array([OPS[n.op] for n in nodes], dtype=np.int64)
    args = np.full((2, size), -1, dtype=np.int64)
    var = np.full(size, -1, dtype=np.int64)
    clo = np.zeros(size)
    chi = np.zeros(size)
    for i, n in enumerate(nodes):
        for j, a in enumerate(function.args[i]):
            args[j, i] = a
        if n.op == "var":
            assert n.index is not None
            var[i] = where[n.index]
        elif n.op == "const":
            assert n.value is not None
            clo[i], chi[i] = float(n.value.lo), float(n.value.hi)
    out = np.array(function.out, dtype=np.int64)
    grad = _gradient_kinds(op, args, var, len(used))
    twin = _twins(op, args[0])
    sub = _subgraphs(args, out)
    arrays = (op, args[0].copy(), args[1].copy(), var, clo, chi, out, grad, twin, sub)
    return Tape(arrays, np.array(used, dtype=np.int64), function.k)


def _subgraphs(args: Int, out: Int) -> NDArray[np.uint8]:
    """Which nodes (columns) each output (row) depends on, itself included."""
    sub = np.zeros((out.shape[0], args.shape[1]), dtype=np.uint8)
    for j, o in enumerate(out):
        sub[j, o] = 1
        for i in range(o, -1, -1):  # arguments come before their node
            if sub[j, i]:
                for a in args[:, i]:
                    if a >= 0:
                        sub[j, a] = 1
    return sub


def _twins(op: Int, arg: Int) -> Int:
    """For a sine the cosine node of the same argument and the other way round (-1: none):
    the derivative of one is the other's value, computed once."""
    first: dict[tuple[int, int], int] = {}
    for i in range(op.shape[0]):
        if op[i] in (SIN, COS):
            first.setdefault((int(op[i]), int(arg[i])), i)
    twin = np.full(op.shape[0], -1, dtype=np.int64)
    for i in range(op.shape[0]):
        if op[i] in (SIN, COS):
            twin[i] = first.get((COS if op[i] == SIN else SIN, int(arg[i])), -1)
    return twin


def _gradient_kinds(op: Int, args: Int, var: Int, kv: int) -> NDArray[np.int8]:
    """Which partial derivatives of each node are 0, exactly 1 or an interval: the keys of
    the sparse duals' gradients, with their ``None`` (an exact 1), fixed by the graph."""
    g = np.zeros((op.shape[0], kv), dtype=np.int8)
    for i in range(op.shape[0]):
        o, a, b = op[i], args[0, i], args[1, i]
        if o == VAR:
            g[i, var[i]] = G_ONE
        elif o in (ADD, SUB):
            for v in range(kv):
                ka, kb = g[a, v], g[b, v]
                if ka and kb:
                    g[i, v] = G_ANY
                elif ka:
                    g[i, v] = ka
                elif kb:
                    # a subtrahend's exact 1 becomes -1, an interval
                    g[i, v] = kb if o == ADD else G_ANY
        elif o == MUL:
            g[i] = np.where((g[a] > 0) | (g[b] > 0), G_ANY, G_ZERO)
        elif o != CONST:
            g[i] = np.where(g[a] > 0, G_ANY, G_ZERO)
    return g


# ---------------------------------------------------------------------- sweeps
@kernel
def _apply(o: int, al: float, ah: float, bl: float, bh: float, tight: bool) -> tuple[float, float]:
    """The forward operation ``o`` on argument values ``a`` (and ``b``)."""
    if o == ADD:
        return add_ii(al, ah, bl, bh, tight)
    if o == SUB:
        return sub_ii(al, ah, bl, bh, tight)
    if o == MUL:
        return mul_ii(al, ah, bl, bh, tight)
    if o == NEG:
        return neg_i(al, ah)
    if o == SIN:
        return sin_i(al, ah)
    if o == COS:
        return cos_i(al, ah)
    return sqr_i(al, ah, tight)


@kernel
def forward(
    tp: TapeArrays,
    xl: Float,
    xh: Float,
    vl: Float,
    vh: Float,
    mk: Mark,
    act: Mark,
    known: bool,
    tight: bool,
) -> bool:
    """Node values (N,) into ``vl, vh`` for the tape variables ``xl, xh`` (kv,).

    With ``known``, each new value is intersected with the one ``vl, vh`` held before (the
    forward sweep of a contractor), and ``mk`` (N,) marks the nodes that this narrowed
    (the others are the image of their arguments; without ``known`` none is marked).
    Only the nodes ``act`` (N,) marks are computed (a set closed under arguments).
    Returns False as soon as a value is empty (the box then holds no solution), leaving
    the later nodes unset.
    """
    op, a0, a1, var, clo, chi = tp[0], tp[1], tp[2], tp[3], tp[4], tp[5]
    for i in range(op.shape[0]):
        mk[i] = 0
        if not act[i]:
            continue
        o = op[i]
        if o == VAR:
            lo, hi = xl[var[i]], xh[var[i]]
        elif o == CONST:
            lo, hi = clo[i], chi[i]
        else:
            p, q = a0[i], a1[i]
            bl = vl[q] if q >= 0 else 0.0
            bh = vh[q] if q >= 0 else 0.0
            lo, hi = _apply(o, vl[p], vh[p], bl, bh, tight)
        if known:
            nl, nh = intersect_i(lo, hi, vl[i], vh[i])
            if nl != lo or nh != hi:
                mk[i] = 1
            lo, hi = nl, nh
        if lo != lo:
            return False
        vl[i] = lo
        vh[i] = hi
    return True


@kernel
def _narrow(
    o: int,
    zl: float,
    zh: float,
    pl: float,
    ph: float,
    ql: float,
    qh: float,
    tight: bool,
) -> tuple[float, float, float, float]:
    """Arguments ``p`` (and ``q``) of a node of value ``z`` narrowed by the reverse of
    ``o``: the new ``(pl, ph, ql, qh)`` (NaN: empty)."""
    if o == ADD:
        pl, ph = intersect_i(pl, ph, *sub_ii(zl, zh, ql, qh, tight))
        ql, qh = intersect_i(ql, qh, *sub_ii(zl, zh, pl, ph, tight))
    elif o == SUB:
        pl, ph = intersect_i(pl, ph, *add_ii(zl, zh, ql, qh, tight))
        ql, qh = intersect_i(ql, qh, *sub_ii(pl, ph, zl, zh, tight))
    elif o == MUL:
        pl, ph = mul_rev_i(zl, zh, ql, qh, pl, ph, tight)
        ql, qh = mul_rev_i(zl, zh, pl, ph, ql, qh, tight)
    elif o == NEG:
        pl, ph = intersect_i(pl, ph, -zh, -zl)
    elif o == SIN:
        pl, ph = sin_rev_i(zl, zh, pl, ph, tight)
    elif o == COS:
        pl, ph = cos_rev_i(zl, zh, pl, ph, tight)
    else:
        pl, ph = sqr_rev_i(zl, zh, pl, ph, tight)
    return pl, ph, ql, qh


@kernel
def backward(tp: TapeArrays, vl: Float, vh: Float, mk: Mark, tight: bool) -> bool:
    """The backward sweep: every node's arguments narrowed by the reverse operations,
    from the outputs down; False as soon as a value is empty.

    Only marked nodes (``mk``: narrowed since they were computed from their arguments)
    are reversed: the value of an unmarked node contains the image of its arguments, so
    a sound reverse operation, which returns a subset of the argument containing every
    consistent point, returns the argument itself, bit for bit. An argument the reverse
    operation narrows is marked in turn.
    """
    op, a0, a1 = tp[0], tp[1], tp[2]
    for i in range(op.shape[0] - 1, -1, -1):
        o = op[i]
        if o == VAR or o == CONST or not mk[i]:
            continue
        p, q = a0[i], a1[i]
        pl, ph = vl[p], vh[p]
        ql = vl[q] if q >= 0 else 0.0
        qh = vh[q] if q >= 0 else 0.0
        nl, nh, ml, mh = _narrow(o, vl[i], vh[i], pl, ph, ql, qh, tight)
        if p == q:
            # the same node twice (x * x): both narrowings hold for it
            nl, nh = intersect_i(nl, nh, ml, mh)
        if nl != nl or (q >= 0 and ml != ml):
            return False
        if nl != pl or nh != ph:
            vl[p], vh[p], mk[p] = nl, nh, 1
        if q >= 0 and q != p and (ml != ql or mh != qh):
            vl[q], vh[q], mk[q] = ml, mh, 1
    return True


@kernel
def activate(tp: TapeArrays, cl: Float, ch: Float, act: Mark) -> None:
    """Mark in ``act`` (N,) the nodes of the outputs constrained by ``[cl, ch]`` (m,).

    An output left free (``[-inf, inf]``) is never narrowed, and a node that no
    constrained output depends on narrows nothing: the sweeps skip them, with the same
    result (their values are images of nonempty boxes, never empty).
    """
    sub = tp[9]
    act[:] = 0
    for j in range(cl.shape[0]):
        if cl[j] > -math.inf or ch[j] < math.inf:
            for i in range(act.shape[0]):
                act[i] |= sub[j, i]


@kernel
def hc4(
    tp: TapeArrays,
    xl: Float,
    xh: Float,
    cl: Float,
    ch: Float,
    vl: Float,
    vh: Float,
    mk: Mark,
    act: Mark,
    passes: int,
    primed: bool,
    tight: bool,
) -> bool:
    """Forward-backward passes on the box ``xl, xh`` (kv,) under ``out in [cl, ch]`` (m,).

    Each pass: the forward sweep (after the first, each node intersected with what the
    previous pass left), the outputs cut by their constraints, the backward sweep, and the
    variables intersected with their nodes. A pass that narrows nothing ends the passes
    (every later one would repeat it). ``primed``: ``vl, vh`` already hold the first
    forward sweep (the natural extension on the box), which is then not redone. Only the
    nodes ``act`` marks (see :func:`activate`) are swept. The box is narrowed in place;
    returns False when it is proven to hold no solution (its contents are then
    meaningless).
    """
    op, var, out = tp[0], tp[3], tp[6]
    for p in range(passes):
        if p == 0 and primed:
            mk[:] = 0
        elif not forward(tp, xl, xh, vl, vh, mk, act, p > 0, tight):
            return False
        for j in range(out.shape[0]):
            s = out[j]
            if not act[s]:
                continue
            lo, hi = intersect_i(vl[s], vh[s], cl[j], ch[j])
            if lo != lo:
                return False
            if lo != vl[s] or hi != vh[s]:
                mk[s] = 1
            vl[s], vh[s] = lo, hi
        if not mk.any():
            break
        if not backward(tp, vl, vh, mk, tight):
            return False
        for i in range(op.shape[0]):
            if op[i] == VAR and act[i]:
                v = var[i]
                xl[v], xh[v] = intersect_i(xl[v], xh[v], vl[i], vh[i])
                if xl[v] != xl[v]:
                    return False
    return True
