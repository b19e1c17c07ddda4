"""Forward-backward contraction of boxes by an expression graph, and inverse problems on it.

``contract`` (:func:`contract`)
    the forward-backward (HC4-revise) contractor: a forward sweep (the natural extension,
    each node intersected with what the previous sweeps found), the outputs cut by their
    constraints, then a backward sweep through the IEEE 1788 reverse operations; points
    removed cannot satisfy the constraints; then a Gauss-Seidel step on the mean-value
    form (:func:`contract_centered`);
``separate`` (:meth:`InverseProblem.separate`)
    the pair of contractions against the target and against its complement used by the
    paving engine: points removed by the first map outside the target for every nuisance
    value, points removed by the second inside it for every nuisance value.

The graph is compiled once into a flat tape (:mod:`premo.design.tape`) and every batch of
boxes is contracted by one compiled kernel call, box by box, on all cores for a large
batch: the sweeps, the centered step and, for :meth:`InverseProblem.separate`, the natural
test and the up to ``2 m + 1`` contractions of a box, without a pass through Python per
node or per constraint. All results are sound enclosures; endpoints are rounded in
:mod:`premo.interval.rounding` only (through :mod:`premo.interval.scalar`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np
from numpy.typing import NDArray

from premo import interval
from premo.design.graph import Function
from premo.design.tape import Tape, TapeArrays, activate, forward, tape_of
from premo.design.tape_box import centered_box, contract_box, hull_into, load, scratch, store
from premo.interval import Interval
from premo.interval import rounding as r
from premo.interval.jit import kernel

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

#: batches at least this large are split over the cores (below, a thread pool costs more
#: than it saves)
PARALLEL_MIN = 1024


# ---------------------------------------------------------------------- frontier drivers
@kernel
def _contract_rows(
    tp: TapeArrays,
    cols: NDArray[np.int64],
    lo: Float,
    hi: Float,
    cons: Float,
    flags: NDArray[np.int64],
    tight: bool,
    olo: Float,
    ohi: Float,
    start: int,
    stop: int,
) -> None:
    """:func:`contract` on rows ``start:stop`` of boxes ``lo, hi`` (B, k) under
    constraints ``cons`` (2, B, m); ``flags`` = (passes, centered, unused, mode)."""
    w = scratch(tp[0].shape[0], cols.shape[0])
    x = w[3]
    fixed = np.empty((2, 0))
    passes, centered, unused, mode = flags[0], flags[1] != 0, flags[2] != 0, flags[3]
    for b in range(start, stop):
        alive = load(cols, lo, hi, fixed, b, x)
        if alive:
            cl, ch = cons[0, b], cons[1, b]
            if mode == 0:
                alive = contract_box(tp, x, cl, ch, w, passes, False, centered, unused, tight)
            else:
                activate(tp, cl, ch, w[9])
                alive = centered_box(tp, x, cl, ch, w, unused, tight)
        store(cols, lo, hi, b, x, alive, olo, ohi)


@kernel(parallel=True)
def _contract_parallel(
    tp: TapeArrays,
    cols: NDArray[np.int64],
    lo: Float,
    hi: Float,
    cons: Float,
    flags: NDArray[np.int64],
    tight: bool,
    olo: Float,
    ohi: Float,
    parts: int,
) -> None:
    step = (lo.shape[0] + parts - 1) // parts
    for p in numba.prange(parts):
        stop = min(lo.shape[0], (p + 1) * step)
        _contract_rows(tp, cols, lo, hi, cons, flags, tight, olo, ohi, p * step, stop)


def _parts(batch: int) -> int:
    """How many pieces a batch is split into (1: run here, in this thread)."""
    return 1 if batch < PARALLEL_MIN else numba.get_num_threads()


def _run_contract(
    function: Function, boxes: Interval, constraints: Interval, flags: list[int]
) -> Interval:
    tape = tape_of(function)
    lo = np.ascontiguousarray(boxes.lo, dtype=np.float64)
    hi = np.ascontiguousarray(boxes.hi, dtype=np.float64)
    if lo.ndim != 2 or lo.shape[1] != function.k:
        raise ValueError(f"boxes of shape (B, {function.k}) expected, got {lo.shape}")
    b, m = lo.shape[0], function.m
    cons = interval.as_interval(constraints)
    c = np.empty((2, b, m))
    c[0], c[1] = np.broadcast_to(cons.lo, (b, m)), np.broadcast_to(cons.hi, (b, m))
    flags[2] = int(tape.kv < tape.k)
    f = np.array(flags, dtype=np.int64)
    olo, ohi = np.empty_like(lo), np.empty_like(hi)
    tight = r.get_rounding() == "tight"
    parts = _parts(b)
    if parts == 1:
        _contract_rows(tape.arrays, tape.columns, lo, hi, c, f, tight, olo, ohi, 0, b)
    else:
        _contract_parallel(tape.arrays, tape.columns, lo, hi, c, f, tight, olo, ohi, parts)
    return Interval(olo, ohi)


def contract(
    function: Function,
    boxes: Interval,
    constraints: Interval,
    passes: int = 3,
    centered: bool = True,
) -> Interval:
    """Forward-backward contraction of boxes (B, k) under ``function(x) in constraints``.

    Parameters
    ----------
    function : Function
    boxes : Interval, shape (B, k)
    constraints : Interval, shape (m,) or (B, m)
        Output constraints (use ``[-inf, inf]`` for an unconstrained output).
    passes : int
        Forward-backward sweeps (each contracts further or changes nothing).
    centered : bool
        Follow the sweeps with :func:`contract_centered` and one more sweep. The
        forward-backward sweeps treat each occurrence of a variable apart; the centered
        step sees the joint first-order dependence, which is what narrows small boxes.

    Returns
    -------
    Interval, shape (B, k)
        Sub-boxes that keep every point of ``boxes`` satisfying the constraints; rows
        proven infeasible are empty.
    """
    return _run_contract(function, boxes, constraints, [passes, int(centered), 0, 0])


def contract_centered(function: Function, boxes: Interval, constraints: Interval) -> Interval:
    """Contract boxes (B, k) with the mean-value form of ``function(x) in constraints``.

    For ``x`` in the box, ``f_i(x) = f_i(c) + sum_j J_ij (x_j - c_j)`` with ``J_ij`` in
    the interval Jacobian over the box (mean value theorem, forward-mode derivatives with
    the sparsity of :mod:`premo.interval.sparse_dual`), so ``x_j - c_j`` lies in
    ``mulRev(J_ij, Y_i - f_i(c) - sum_{l != j} J_il (x_l - c_l))``: an interval
    Gauss-Seidel sweep over outputs and variables (each update used by the next).
    """
    return _run_contract(function, boxes, constraints, [0, 1, 0, 1])


# ---------------------------------------------------------------------- separation
@kernel
def _separate_rows(
    tp: TapeArrays,
    cols: NDArray[np.int64],
    lo: Float,
    hi: Float,
    fixed: Float,
    tgt: Float,
    unused: bool,
    tight: bool,
    out: Float,
    start: int,
    stop: int,
) -> None:
    """:meth:`InverseProblem.separate` on rows ``start:stop`` of the unknown boxes ``lo,
    hi`` (B, n), the nuisance box ``fixed`` (2, p) and the target ``tgt`` (2, m): the outer
    boxes into ``out[0:2]``, the inner ones into ``out[2:4]`` (each (B, n))."""
    m = tp[6].shape[0]
    w = scratch(tp[0].shape[0], cols.shape[0])
    x, x0, v_ = w[3], np.empty((2, cols.shape[0])), w[0]
    nat, part, v0 = np.empty((2, m)), np.empty((2, lo.shape[1])), np.empty_like(v_)
    cl, ch = np.empty(m), np.empty(m)
    for b in range(start, stop):
        store(cols, lo, hi, b, x, False, out[2], out[3])
        alive = load(cols, lo, hi, fixed, b, x0)
        alive = alive and forward(tp, x0[0], x0[1], v_[0], v_[1], w[8], w[10], False, tight)
        inside, outside = alive, not alive
        for j in range(m):
            nat[0, j], nat[1, j] = v_[0, tp[6][j]], v_[1, tp[6][j]]
            inside = inside and nat[0, j] >= tgt[0, j] and nat[1, j] <= tgt[1, j]
            outside = outside or nat[1, j] < tgt[0, j] or nat[0, j] > tgt[1, j]
        if outside or inside:
            store(cols, lo, hi, b, x0, inside, out[0], out[1])
            store(cols, lo, hi, b, x0, outside, out[2], out[3])
            continue
        v0[:] = v_
        x[:] = x0
        alive = contract_box(tp, x, tgt[0], tgt[1], w, 3, True, True, unused, tight)
        store(cols, lo, hi, b, x, alive, out[0], out[1])
        for j in range(m):
            for side in range(2):
                if (nat[0, j] > tgt[0, j]) if side == 0 else (nat[1, j] < tgt[1, j]):
                    continue  # the image does not reach this half-space of the complement
                cl[:] = -math.inf
                ch[:] = math.inf
                if side == 0:
                    ch[j] = tgt[0, j]
                else:
                    cl[j] = tgt[1, j]
                x[:] = x0
                v_[:] = v0
                if contract_box(tp, x, cl, ch, w, 3, True, True, unused, tight):
                    hull_into(cols, lo, hi, b, x, part, out[2:4])


@kernel(parallel=True)
def _separate_parallel(
    tp: TapeArrays,
    cols: NDArray[np.int64],
    lo: Float,
    hi: Float,
    fixed: Float,
    tgt: Float,
    unused: bool,
    tight: bool,
    out: Float,
    parts: int,
) -> None:
    step = (lo.shape[0] + parts - 1) // parts
    for p in numba.prange(parts):
        stop = min(lo.shape[0], (p + 1) * step)
        _separate_rows(tp, cols, lo, hi, fixed, tgt, unused, tight, out, p * step, stop)


# ---------------------------------------------------------------------- inverse problems
@dataclass
class InverseProblem:
    """``f(x, p)`` with unknowns ``x`` (n) and nuisance parameters ``p`` held as intervals.

    The variables of ``function`` are the ``n`` unknowns followed by the nuisance
    parameters, whose admissible values are the box ``nuisance``. The methods take batches
    of unknown boxes (B, n) and are what :func:`premo.design.paving.pave` calls:
    :meth:`inclusion` (natural form), :meth:`centered` (mean-value form) and
    :meth:`separate` (forward-backward contractions, :func:`contract`).
    """

    function: Function
    n: int
    nuisance: Interval = field(default_factory=lambda: Interval(np.zeros(0), np.zeros(0)))
    _tape: Tape = field(init=False, repr=False, compare=False)
    _fixed: Float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.n + self.nuisance.shape[-1] != self.function.k:
            raise ValueError(
                f"the function has {self.function.k} variables, but {self.n} unknowns and "
                f"{self.nuisance.shape[-1]} nuisance parameters were given"
            )
        self._tape = tape_of(self.function)
        self._fixed = np.stack([np.asarray(self.nuisance.lo), np.asarray(self.nuisance.hi)])
        self._fixed = np.ascontiguousarray(self._fixed.reshape(2, -1), dtype=np.float64)

    def _full(self, boxes: Interval) -> Interval:
        b = boxes.shape[0]
        p = self.nuisance.shape[-1]
        if p == 0:
            return boxes
        nuis = Interval(
            np.broadcast_to(self.nuisance.lo, (b, p)), np.broadcast_to(self.nuisance.hi, (b, p))
        )
        return interval.concatenate([boxes, nuis], axis=-1)

    def inclusion(self, boxes: Interval) -> Interval:
        """Natural enclosure of ``{f(x, p) : x in box, p in nuisance}``: (B, m)."""
        cols = [Interval(boxes.lo[:, j], boxes.hi[:, j]) for j in range(self.n)]
        cols += [self.nuisance[j] for j in range(self.nuisance.shape[-1])]
        outs = self.function.evaluate_columns(cols)
        return Interval(np.stack([o.lo for o in outs], -1), np.stack([o.hi for o in outs], -1))

    def centered(self, boxes: Interval) -> Interval:
        """Mean-value enclosure over unknowns and nuisance: (B, m)."""
        return self.function.centered(self._full(boxes))

    def separate(self, boxes: Interval, target: Interval) -> tuple[Interval, Interval]:
        """Outer and inner contractions of boxes (B, n) for the target box (m,).

        A box whose natural image lies in the target is inner whole, one whose image misses
        it outer whole; the others are contracted (:func:`contract`) against the target
        and against each closed half-space of its complement that their image reaches (the
        contraction against the others would be empty).

        Returns
        -------
        outer : Interval, shape (B, n)
            Keeps every ``x`` of the box with ``f(x, p) in target`` for some ``p``: what it
            removes is outside the solution set.
        inner : Interval, shape (B, n)
            Keeps every ``x`` with ``f(x, p)`` outside the interior of the target for some
            ``p`` (hull over the 2 m closed half-spaces of the complement): what it removes
            maps into the target for every nuisance value, so is inside the solution set.
        """
        tape = self._tape
        lo = np.ascontiguousarray(boxes.lo, dtype=np.float64)
        hi = np.ascontiguousarray(boxes.hi, dtype=np.float64)
        tgt = interval.as_interval(target)
        t = np.ascontiguousarray(np.stack([tgt.lo, tgt.hi]).reshape(2, -1), dtype=np.float64)
        b = lo.shape[0]
        out = np.empty((4, b, self.n))
        unused = tape.kv < tape.k
        tight = r.get_rounding() == "tight"
        parts = _parts(b)
        args = (tape.arrays, tape.columns, lo, hi, self._fixed, t, unused, tight, out)
        if parts == 1:
            _separate_rows(*args, 0, b)
        else:
            _separate_parallel(*args, parts)
        return Interval(out[0], out[1]), Interval(out[2], out[3])


__all__ = ["PARALLEL_MIN", "InverseProblem", "contract", "contract_centered"]
