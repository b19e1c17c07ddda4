"""Forward-backward contraction of boxes by an expression graph, and inverse problems on it.

``contract`` (:func:`contract`)
    the forward-backward (HC4-revise) contractor: a forward sweep
    (:meth:`Function.walk <premo.design.graph.Function.walk>` on intervals, each node
    intersected with what the previous sweeps found), the outputs cut by their
    constraints, then a backward sweep through the IEEE 1788 reverse operations of
    :mod:`premo.interval.reverse`; points removed cannot satisfy the constraints; then a
    Gauss-Seidel step on the mean-value form (:func:`contract_centered`);
``separate`` (:meth:`InverseProblem.separate`)
    the pair of contractions against the target and against its complement used by the
    paving engine: points removed by the first map outside the target for every nuisance
    value, points removed by the second inside it for every nuisance value.

The graphs themselves, their natural and centered (mean-value) forms, are
:mod:`premo.design.graph`. Everything is vectorized over the batch axis; all results are
sound enclosures (outward rounding happens in :mod:`premo.interval` only).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo import interval
from premo.design.graph import Function
from premo.interval import Interval
from premo.interval.ctx import iv
from premo.interval.reverse import cos_rev, mul_rev, sin_rev, sqr_rev

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]


def _constraints(function: Function, boxes: Interval, constraints: Interval) -> Interval:
    shape = boxes.shape[:-1]
    cons = interval.as_interval(constraints)
    if cons.shape != (*shape, function.m):
        cons = cons.broadcast_to((*shape, function.m))
    return cons


def _sweep(function: Function, boxes: Interval, known: list[Interval] | None) -> list[Interval]:
    """Node values for boxes (B, k), each of the batch shape; with ``known``, intersected
    with the values found before."""
    shape = boxes.shape[:-1]

    def narrow(i: int, v: Any) -> Interval:
        w = interval.as_interval(v)
        w = w if w.shape == shape else w.broadcast_to(shape)
        return w if known is None else interval.intersection(w, known[i])

    return function.walk(iv, [boxes[..., j] for j in range(function.k)], narrow)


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
    shape = boxes.shape[:-1]
    cons = _constraints(function, boxes, constraints)
    vals: list[Interval] | None = None
    for _ in range(passes):
        vals = _sweep(function, boxes, vals)
        for j, pos in enumerate(function.out):
            vals[pos] = interval.intersection(vals[pos], cons[..., j])
        _backward(function, vals)
        cols = [boxes[..., j] for j in range(function.k)]
        for pos, n in enumerate(function.nodes):
            if n.op == "var":
                assert n.index is not None
                cols[n.index] = interval.intersection(cols[n.index], vals[pos])
        dead = np.zeros(shape, dtype=bool)
        for v in vals:
            dead |= np.isnan(v.lo)
        boxes = _kill(interval.stack(cols, axis=-1), dead)
    if centered:
        boxes = contract_centered(function, boxes, cons)
        boxes = contract(function, boxes, cons, passes=1, centered=False)
    return boxes


def contract_centered(function: Function, boxes: Interval, constraints: Interval) -> Interval:
    """Contract boxes (B, k) with the mean-value form of ``function(x) in constraints``.

    For ``x`` in the box, ``f_i(x) = f_i(c) + sum_j J_ij (x_j - c_j)`` with ``J_ij`` in
    the interval Jacobian over the box (mean value theorem), so ``x_j - c_j`` lies in
    ``mulRev(J_ij, Y_i - f_i(c) - sum_{l != j} J_il (x_l - c_l))``: an interval
    Gauss-Seidel sweep over outputs and variables (each update used by the next).
    """
    k, m = function.k, function.m
    cons = _constraints(function, boxes, constraints)
    dead = np.asarray(np.isnan(boxes.lo).any(axis=-1), dtype=bool)
    safe = Interval(
        np.where(dead[..., None], 0.0, boxes.lo), np.where(dead[..., None], 0.0, boxes.hi)
    )
    _, jac = function.jacobian(safe)
    c = interval.mid(safe)
    pc = Interval(c, c.copy())
    fc = function.evaluate(pc)
    dx = safe - pc
    d = [dx[..., j] for j in range(k)]
    for i in range(m):
        terms = [jac[..., i, j] * d[j] for j in range(k)]
        for j in range(k):
            rest = cons[..., i] - fc[..., i]
            for q in range(k):
                if q != j:
                    rest = rest - terms[q]
            d[j] = mul_rev(jac[..., i, j], rest, d[j])
            terms[j] = jac[..., i, j] * d[j]
        total = fc[..., i]
        for q in range(k):
            total = total + terms[q]
        dead |= np.isnan(interval.intersection(total, cons[..., i]).lo)
    for j in range(k):
        dead |= np.isnan(d[j].lo)
    out = interval.intersection(safe, pc + interval.stack(d, axis=-1))
    return _kill(out, dead | np.isnan(out.lo).any(axis=-1))


def _backward(function: Function, vals: list[Interval]) -> None:
    """The backward sweep: every node's arguments narrowed by the reverse operations."""
    for pos in range(len(function.nodes) - 1, -1, -1):
        n = function.nodes[pos]
        if n.op in ("var", "const"):
            continue
        z = vals[pos]
        ai = function.args[pos]
        if n.op == "add":
            a, b = vals[ai[0]], vals[ai[1]]
            vals[ai[0]] = interval.intersection(a, z - b)
            vals[ai[1]] = interval.intersection(b, z - vals[ai[0]])
        elif n.op == "sub":
            a, b = vals[ai[0]], vals[ai[1]]
            vals[ai[0]] = interval.intersection(a, z + b)
            vals[ai[1]] = interval.intersection(b, vals[ai[0]] - z)
        elif n.op == "mul":
            a, b = vals[ai[0]], vals[ai[1]]
            vals[ai[0]] = mul_rev(b, z, a)
            vals[ai[1]] = mul_rev(vals[ai[0]], z, b)
        elif n.op == "neg":
            vals[ai[0]] = interval.intersection(vals[ai[0]], -z)
        elif n.op == "sin":
            vals[ai[0]] = sin_rev(z, vals[ai[0]])
        elif n.op == "cos":
            vals[ai[0]] = cos_rev(z, vals[ai[0]])
        elif n.op == "sqr":
            vals[ai[0]] = sqr_rev(z, vals[ai[0]])


def _kill(boxes: Interval, dead: Bool) -> Interval:
    """Rows marked ``dead`` made empty in every column."""
    if not dead.any():
        return boxes
    return Interval(
        np.where(dead[..., None], np.nan, boxes.lo), np.where(dead[..., None], np.nan, boxes.hi)
    )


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

    def __post_init__(self) -> None:
        if self.n + self.nuisance.shape[-1] != self.function.k:
            raise ValueError(
                f"the function has {self.function.k} variables, but {self.n} unknowns and "
                f"{self.nuisance.shape[-1]} nuisance parameters were given"
            )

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
        m = self.function.m
        full = self._full(boxes)
        n = self.n
        tgt = interval.as_interval(target)
        nat = self.function.evaluate(full)
        inside = np.ones(boxes.shape[0], dtype=bool)
        outside = np.zeros(boxes.shape[0], dtype=bool)
        for j in range(m):
            inside &= (nat.lo[:, j] >= tgt.lo[j]) & (nat.hi[:, j] <= tgt.hi[j])
            outside |= (nat.hi[:, j] < tgt.lo[j]) | (nat.lo[:, j] > tgt.hi[j])
            outside |= np.isnan(nat.lo[:, j])
        groups = _constraint_groups(nat, tgt, ~(inside | outside))
        idx = np.concatenate([g[1] for g in groups])
        cons = Interval(
            np.concatenate([np.broadcast_to(g[2], (len(g[1]), m)) for g in groups]),
            np.concatenate([np.broadcast_to(g[3], (len(g[1]), m)) for g in groups]),
        )
        out = contract(self.function, full[idx], cons)[:, :n]
        # outer: the box where inside, empty where outside, contracted where undecided
        o_lo = np.where(outside[:, None], np.nan, boxes.lo)
        o_hi = np.where(outside[:, None], np.nan, boxes.hi)
        # inner: empty where inside (all proven), the box where outside, else the hull
        i_lo = np.where(outside[:, None], boxes.lo, np.nan)
        i_hi = np.where(outside[:, None], boxes.hi, np.nan)
        start = 0
        for g in groups:
            rows = g[1]
            part = out[start : start + len(rows)]
            start += len(rows)
            if g[0] < 0:
                o_lo[rows], o_hi[rows] = part.lo, part.hi
            else:
                i_lo[rows] = np.fmin(i_lo[rows], part.lo)
                i_hi[rows] = np.fmax(i_hi[rows], part.hi)
        return Interval(o_lo, o_hi), Interval(i_lo, i_hi)


Group = tuple[int, NDArray[np.intp], Float, Float]


def _constraint_groups(nat: Interval, tgt: Interval, open_: Bool) -> list[Group]:
    """The contractions :meth:`InverseProblem.separate` runs, as (output or -1, rows,
    constraint lo, hi): only the constraints a box's natural image ``nat`` (B, m) can meet,
    the target for the undecided (``open_``) boxes, and each half-space of its complement
    for the undecided boxes whose image reaches it (elsewhere that contraction is empty)."""
    m = nat.shape[-1]
    groups: list[Group] = [(-1, np.flatnonzero(open_), tgt.lo, tgt.hi)]
    for j in range(m):
        for side in (0, 1):
            reach = nat.lo[:, j] <= tgt.lo[j] if side == 0 else nat.hi[:, j] >= tgt.hi[j]
            lo_c = np.full(m, -np.inf)
            hi_c = np.full(m, np.inf)
            if side == 0:
                hi_c[j] = tgt.lo[j]
            else:
                lo_c[j] = tgt.hi[j]
            groups.append((j, np.flatnonzero(open_ & reach), lo_c, hi_c))
    return groups


__all__ = ["InverseProblem", "contract", "contract_centered"]
