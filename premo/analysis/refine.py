"""Adaptive refinement that finds the culprit: branch and bound on the bound's own ends.

A configuration's bound is the hull, over its sub-boxes, of each output's enclosure on the
sub-box (the natural extension, the mean-value form and the first-order Taylor model,
intersected). Only the sub-boxes that attain the hull's ends matter: splitting any other
one cannot move the bound. So every round, per configuration:

1. each of the twelve *objectives* (the lower and upper end of the position's x, y, z and of
   the orientation's skew components) whose gap to the near-true hull (values reached
   points attain, :mod:`premo.analysis.truehull`, improved by every sub-box centre's value)
   is above its tolerance picks the sub-boxes whose end lies beyond it (at most ``CAP``,
   the furthest first);
2. each picked sub-box ranks its parameters by the second-order information of the
   mean-value form: ``w_k * wid(J_k)``, the width of parameter ``k`` times the spread of the
   output's interval derivative along it over the sub-box, summed over the objectives that
   picked it, each over its tolerance (by the symmetry of the Hessian this is parameter
   ``k``'s share of the second-order overestimation; a parameter that enters linearly,
   however strongly, has no spread and is not split);
3. the sub-box is halved along the first, and the halves again along the second where its
   share is at least :data:`SECOND` of the first's (a product of two tolerances, as the
   two tilt components of one axis).

A configuration stops when every objective's gap is within its tolerance (``target``: the
bound's width over the near-true hull's, per coordinate; coordinates whose hull is below
:data:`FLOOR` of the largest of their group, a second-order effect, get that floor as their
width), when the next round would exceed the deterministic work budget (box evaluations
times their cost, ``2 m + 3`` for the mean-value form and the Taylor model, ``m`` free
parameters; the first round, the mean-value form on the whole box, is free), when
``PATIENCE`` rounds in a row gain less than 0.5 % of the gaps, or (only if asked for) when a
wall-clock budget is spent. Without a time budget every decision is taken from the
configuration's own numbers, so its bound is the same bits alone and in any batch, on an
idle machine or a loaded one; a time budget makes the result depend on machine load.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from premo.analysis.forms import Jacobian, Outputs, intersect, mean_value, natural_and_centre
from premo.analysis.pose import N_ENTRIES, Configs, PoseOutputs, config_inputs, rotation_vector
from premo.analysis.truehull import extremes
from premo.interval import Interval, sets
from premo.interval import arithmetic as ar
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

Float = npt.NDArray[np.float64]
Index = npt.NDArray[np.intp]
#: the refinement's result: the output entries' hulls (N,), and the position and the
#: orientation error (N, 3) as the hulls of the sub-boxes' own
Refined = tuple[Outputs, Interval, Interval]

#: default work budget per configuration (box evaluations times their cost, see the module
#: docstring)
WORK = 20_000
#: default tolerance: a configuration stops once every coordinate's bound is within this
#: factor of the near-true hull's width
TARGET = 1.005
#: rounds in a row with less than 0.5 % gain before a configuration stops
PATIENCE = 4
#: a picked sub-box is split along its second parameter too where that one's score is at
#: least this fraction of the first's
SECOND = 0.25
#: sub-boxes split per configuration and round, at most
CAP = 16
#: entries of the outputs that the objectives read: position (12-14), skew (15-17)
_POSITION, _SKEW = slice(12, 15), slice(15, 18)
#: a coordinate's hull below this fraction of its group's largest counts at that fraction
FLOOR = 1e-3
#: the near-true hull's compass search stops at steps below this fraction of the widths
#: (coarser than :func:`premo.analysis.truehull.near_hull`'s: the sub-boxes' centres
#: refine it as the refinement goes)
SEARCH_STEP = 1.0 / 32


@dataclass
class _Leaves:
    """The sub-boxes of all configurations, grouped by configuration in a stable order.

    ``lo``/``hi`` (M, n) the boxes, ``own`` (M,) their configurations, ``elo``/``ehi``
    (N_ENTRIES, M) their output enclosures, ``ends`` (M, 12) the objectives' values
    (``-lo`` and ``hi`` of each measured coordinate), ``score`` (M, 6, m) the split scores.
    """

    lo: Float
    hi: Float
    own: Index
    elo: Float
    ehi: Float
    ends: Float
    score: Float
    smear: Float

    def take(self, rows: Index) -> _Leaves:
        """The leaves ``rows``, in that order."""
        return _Leaves(
            self.lo[rows],
            self.hi[rows],
            self.own[rows],
            self.elo[:, rows],
            self.ehi[:, rows],
            self.ends[rows],
            self.score[rows],
            self.smear[rows],
        )

    def join(self, other: _Leaves) -> _Leaves:
        """These leaves followed by ``other``'s."""
        cat = np.concatenate
        return _Leaves(
            cat([self.lo, other.lo]),
            cat([self.hi, other.hi]),
            cat([self.own, other.own]),
            cat([self.elo, other.elo], axis=1),
            cat([self.ehi, other.ehi], axis=1),
            cat([self.ends, other.ends]),
            cat([self.score, other.score]),
            cat([self.smear, other.smear]),
        )


def _measured(elo: Float, ehi: Float) -> tuple[Float, Float]:
    """The six measured coordinates (M, 6) of entries (N_ENTRIES, M): the position (the
    point propagation intersected with the translation, as the bounds assemble it) and the
    skew."""
    plo = np.fmax(elo[_POSITION], elo[9:12])
    phi = np.fmin(ehi[_POSITION], ehi[9:12])
    return np.concatenate([plo, elo[_SKEW]]).T, np.concatenate([phi, ehi[_SKEW]]).T


def _ends(lo: Float, hi: Float) -> Float:
    """Objective values (M, 12) of coordinates (M, 6): ``-lo`` (even), ``hi`` (odd)."""
    out = np.empty((lo.shape[0], 12))
    out[:, 0::2], out[:, 1::2] = -lo, hi
    return np.where(np.isnan(out), np.inf, out)


def _scores(jac: Jacobian, lo: Float, hi: Float, free: Sequence[int]) -> tuple[Float, Float]:
    """``w_k * wid(J_ck)`` and ``w_k * |J_ck|`` (M, 6, m) for the measured coordinates
    ``c`` of sub-boxes (the position's from the point propagation's Jacobian)."""
    w = (hi - lo)[:, free]
    spread = np.zeros((lo.shape[0], 6, len(free)))
    smear = np.zeros_like(spread)
    for c, dx in enumerate(jac.measured):
        if dx is not None:
            s, m = sets.wid(dx).T, ar.mag(dx).T  # (M, m)
            spread[:, c] = np.where(np.isfinite(s), s, 0.0) * w
            smear[:, c] = np.where(np.isfinite(m), m, 0.0) * w
    return spread, smear


def _evaluate(
    chain: Chain,
    lo: Float,
    hi: Float,
    q: Interval,
    rnom: Float,
    free: Sequence[int],
    taylor: bool,
) -> tuple[Outputs, Outputs, Jacobian]:
    """The intersected enclosures of sub-boxes (M, n) at their configurations ``q`` (M,
    n_joints), the enclosures at their centres, and the interval Jacobians."""
    boxes = Interval(lo, hi)
    shape = (lo.shape[0],)
    nat, fc = natural_and_centre(chain, boxes, q, rnom, shape, free)
    mv, jac = mean_value(chain, boxes, q, rnom, shape, fc, free)
    outs = intersect(nat, mv)
    if taylor:
        # imported on use, as forms.evaluate does: only the refinement runs it here
        from premo.analysis.taylor_form import taylor as taylor_form

        outs = intersect(outs, taylor_form(chain, boxes, q, rnom, shape, free))
    return outs, fc, jac


def _entries(outs: Outputs) -> tuple[Float, Float]:
    """Entries (N_ENTRIES, M) of outputs of batch (M,)."""
    return np.stack([o.lo for o in outs]), np.stack([o.hi for o in outs])


def _hull(leaves: _Leaves, n: int) -> tuple[Float, Float]:
    """Each configuration's hull of its sub-boxes' entries, (N_ENTRIES, n)."""
    starts = np.flatnonzero(np.r_[True, leaves.own[1:] != leaves.own[:-1]])
    conf = leaves.own[starts]
    lo, hi = np.full((N_ENTRIES, n), np.nan), np.full((N_ENTRIES, n), np.nan)
    # fmin / fmax skip empty (NaN) entries, as sets.hull does
    lo[:, conf] = np.fmin.reduceat(leaves.elo, starts, axis=1)
    hi[:, conf] = np.fmax.reduceat(leaves.ehi, starts, axis=1)
    return lo, hi


def _leaves(
    chain: Chain,
    lo: Float,
    hi: Float,
    own: Index,
    qb: Interval,
    rnom: Float,
    free: Sequence[int],
    taylor: bool,
) -> tuple[_Leaves, Float]:
    """Evaluated sub-boxes, and the objective values (M, 12) their centres reach (a lower
    bound on each objective's maximum over the box: the centre is in it)."""
    outs, fc, jac = _evaluate(chain, lo, hi, qb[own], rnom[own], free, taylor)
    elo, ehi = _entries(outs)
    mlo, mhi = _measured(elo, ehi)
    clo, chi = _measured(*_entries(fc))
    # the centre's exact value lies in [clo, chi]: the objectives reach -chi and clo there
    reached = np.empty((lo.shape[0], 12))
    reached[:, 0::2], reached[:, 1::2] = -chi, clo
    reached = np.where(np.isnan(reached), -np.inf, reached)
    spread, smear = _scores(jac, lo, hi, free)
    leaves = _Leaves(lo, hi, own, elo, ehi, _ends(mlo, mhi), spread, smear)
    return leaves, reached


def _segment_max(values: Float, own: Index, n: int) -> tuple[Float, Index]:
    """Per configuration and column, the largest value over its rows and the first row
    attaining it: (n, C) each (rows grouped by configuration)."""
    starts = np.flatnonzero(np.r_[True, own[1:] != own[:-1]])
    best = np.full((n, values.shape[1]), -np.inf)
    best[own[starts]] = np.maximum.reduceat(values, starts, axis=0)
    hit = values == best[own]
    rows = np.arange(own.size)
    first = np.where(hit, rows[:, None], own.size)
    arg = np.full((n, values.shape[1]), -1, dtype=np.intp)
    arg[own[starts]] = np.minimum.reduceat(first, starts, axis=0)
    return best, arg


def _tolerance(inner: Float, target: float) -> Float:
    """Allowed gap per objective (n, 12): ``(target - 1) / 2`` of the coordinate's
    near-true hull width, at least :data:`FLOOR` of its group's largest."""
    width = np.maximum(inner[:, 0::2] + inner[:, 1::2], 0.0)  # hi - lo, (n, 6)
    width = np.where(np.isfinite(width), width, 0.0)
    for g in (slice(0, 3), slice(3, 6)):
        top = np.max(width[:, g], axis=1, keepdims=True)
        width[:, g] = np.maximum(width[:, g], FLOOR * top)
    allow = 0.5 * (target - 1.0) * np.repeat(width, 2, axis=1)
    # a coordinate that nothing moves (an exact constant) needs no refinement
    return np.where(allow > 0, allow, np.inf)


def _bisect(lo: Float, hi: Float, k: Index) -> tuple[Float, Float]:
    """Each box (R, n) halved along its parameter ``k`` (R,): (2R, n), halves in order.
    The cut is shared by both halves and lies inside the box."""
    i = np.arange(k.size)
    cut = 0.5 * lo[i, k] + 0.5 * hi[i, k]
    lo2, hi2 = np.repeat(lo, 2, axis=0), np.repeat(hi, 2, axis=0)
    hi2[2 * i, k] = cut
    lo2[2 * i + 1, k] = cut
    return lo2, hi2


def _children(
    leaves: _Leaves, rows: Index, cand: Index, free: Sequence[int]
) -> tuple[Float, Float, Index]:
    """The picked rows' boxes halved along their first candidate, and those halves again
    along the second where it has one (``cand[:, 1] >= 0``): the boxes (sum counts, n),
    contiguous per row, and the counts (2 or 4) per row."""
    par = np.asarray(free)
    lo, hi = _bisect(leaves.lo[rows], leaves.hi[rows], par[cand[:, 0]])
    if cand.shape[1] < 2:
        return lo, hi, np.full(rows.size, 2)
    again = np.repeat(cand[:, 1] >= 0, 2)
    k2 = np.repeat(cand[:, 1], 2)[again]
    lo4, hi4 = _bisect(lo[again], hi[again], par[k2])
    counts = np.where(again, 2, 1)
    src = np.repeat(np.arange(lo.shape[0]), counts)
    out_lo, out_hi = lo[src], hi[src]
    # rows split twice: their entries replaced by the quarters, in order
    pos = np.flatnonzero(np.repeat(again, counts))
    out_lo[pos], out_hi[pos] = lo4, hi4
    return out_lo, out_hi, np.where(cand[:, 1] >= 0, 4, 2)


class _State:
    """Per configuration: the best objective values reached (``inner``), the allowed gaps,
    the work spent, the stalled rounds and whether it still refines."""

    def __init__(self, inner: Float, target: float) -> None:
        self.inner = inner
        self.target = target
        self.allow = _tolerance(inner, target)
        n = inner.shape[0]
        self.spent = np.zeros(n)
        self.stalled = np.zeros(n, dtype=np.intp)
        self.gap = np.full(n, np.inf)
        self.active = np.ones(n, dtype=bool)

    def reach(self, own: Index, reached: Float) -> None:
        """Take the values ``reached`` (M, 12) at points of configurations ``own``."""
        np.maximum.at(self.inner, own, reached)

    def open(self, upper: Float) -> npt.NDArray[np.bool_]:
        """The objectives still above tolerance (n, 12) given the bounds' ends; updates the
        stalled-round counts."""
        gap = np.maximum(upper - self.inner, 0.0)
        is_open = gap > self.allow
        total = np.sum(
            np.where(is_open, gap / np.where(np.isfinite(self.allow), self.allow, 1.0), 0.0), axis=1
        )
        self.stalled = np.where(total < 0.995 * self.gap, 0, self.stalled + 1)
        self.gap = np.minimum(total, self.gap)
        return is_open & self.active[:, None]


def _pick(
    leaves: _Leaves,
    is_open: npt.NDArray[np.bool_],
    inner: Float,
    allow: Float,
    cap: int,
) -> tuple[Index, npt.NDArray[np.bool_], Index]:
    """The sub-boxes to split (R,): those whose end of an open objective lies more than
    its tolerance beyond the near-true hull, at most ``cap`` per configuration (the
    furthest beyond, in tolerances); which objectives each one violates (R, 12); and its
    two split parameters (R, 2), indices into the free ones, by its second-order scores
    (the second -1 where its score is below :data:`SECOND` of the first's)."""
    own = leaves.own
    over = (leaves.ends - inner[own]) / allow[own]  # (M, 12), in tolerances
    viol = (over > 1.0) & is_open[own]
    worst = np.max(np.where(viol, over, 0.0), axis=1)
    hit = np.flatnonzero(worst > 0)
    order = hit[np.lexsort((-worst[hit], own[hit]))]  # by configuration, furthest first
    first = np.flatnonzero(np.r_[True, own[order][1:] != own[order][:-1]])
    rank = np.arange(order.size) - np.repeat(first, np.diff(np.r_[first, order.size]))
    rows = np.sort(order[rank < cap])
    mask = viol[rows]
    weight = np.where(mask, 1.0 / allow[leaves.own[rows]], 0.0)
    per_coord = weight[:, 0::2] + weight[:, 1::2]  # (R, 6)
    score = np.einsum("rc,rcm->rm", per_coord, leaves.score[rows])
    smear = np.einsum("rc,rcm->rm", per_coord, leaves.smear[rows])
    top = np.max(score, axis=1, keepdims=True)
    # the smear only orders what the spread leaves tied (a linear box: split its largest)
    key = score + 1e-9 * np.maximum(top, 1e-300) * smear / np.maximum(
        np.max(smear, axis=1, keepdims=True), 1e-300
    )
    order = np.argsort(-key, axis=1, kind="stable")
    if order.shape[1] < 2:
        return rows, mask, order[:, :1]
    # the second too, where its share is comparable (a product of two tolerances)
    ranked = np.take_along_axis(score, order[:, :2], axis=1)
    second = np.where(ranked[:, 1] >= SECOND * ranked[:, 0], order[:, 1], -1)
    return rows, mask, np.stack([order[:, 0], second], axis=1)


def _narrow(kids: _Leaves, parent: _Leaves) -> _Leaves:
    """The halves' enclosures intersected with their parents' (each half's image lies in
    its parent's), with their objective values recomputed."""
    elo, ehi = np.maximum(kids.elo, parent.elo), np.minimum(kids.ehi, parent.ehi)
    ends = _ends(*_measured(elo, ehi))
    return _Leaves(kids.lo, kids.hi, kids.own, elo, ehi, ends, kids.score, kids.smear)


def _replace(leaves: _Leaves, rows: Index, kids: _Leaves, counts: Index) -> _Leaves:
    """The leaves with each picked row replaced by its children (``counts`` of them, in
    order in ``kids``), in place: the order stays grouped by configuration."""
    m = leaves.own.size
    per = np.ones(m, dtype=np.intp)
    per[rows] = counts
    src = np.repeat(np.arange(m), per)
    starts = np.cumsum(per) - per
    offset = np.arange(src.size) - np.repeat(starts, per)  # position among the children
    picked = np.repeat(np.isin(np.arange(m), rows), per)
    first_kid = np.zeros(m, dtype=np.intp)
    first_kid[rows] = np.cumsum(counts) - counts
    src = np.where(picked, m + np.repeat(first_kid, per) + offset, src)
    return leaves.join(kids).take(src)


def _result(leaves: _Leaves, n: int) -> Refined:
    """The hulls over each configuration's sub-boxes: of the output entries, and of the
    position and orientation error assembled per sub-box (tighter than assembled from the
    entries' hulls: a sub-box's rotation-vector factor spans its own narrow angle range)."""

    lo, hi = _hull(leaves, n)
    outs = PoseOutputs.from_entries([Interval(lo[i], hi[i]) for i in range(N_ENTRIES)])
    plo, phi = _measured(leaves.elo, leaves.ehi)
    skew = Interval(leaves.elo[_SKEW].T, leaves.ehi[_SKEW].T)
    rv = rotation_vector(skew, Interval(leaves.elo[18], leaves.ehi[18]))
    starts = np.flatnonzero(np.r_[True, leaves.own[1:] != leaves.own[:-1]])
    conf = leaves.own[starts]
    both = []
    for a, b in ((plo[:, :3], phi[:, :3]), (rv.lo, rv.hi)):
        out_lo, out_hi = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
        out_lo[conf] = np.fmin.reduceat(a, starts, axis=0)
        out_hi[conf] = np.fmax.reduceat(b, starts, axis=0)
        both.append(Interval(out_lo, out_hi))
    return outs, both[0], both[1]


def adaptive(
    chain: Chain,
    Q: Configs,
    box: Interval,
    work: int = WORK,
    patience: int = PATIENCE,
    *,
    target: float = TARGET,
    time_budget: float | None = None,
    cap: int = CAP,
) -> Refined:
    """Adaptive refinement for configurations Q (N, nj) (see the module docstring).

    Parameters
    ----------
    chain : Chain
    Q : Configurations or ndarray, shape (N, n_joints)
        With the enclosures of their exact values (:meth:`Chain.configurations`), or
        internal floats taken as exact.
    box : Interval, shape (n_parameters,)
        The parameter box.
    work : int
        Work budget per configuration: it stops before a round whose box evaluations
        would take its spending above this (the first round, the mean-value form on the
        whole box, is free: ``work=0`` is that form).
    patience : int
        Rounds in a row with less than 0.5 % gain before a configuration stops.
    target : float
        Stop once every coordinate's bound is within this factor (> 1) of the near-true
        hull's width.
    time_budget : float, optional
        Seconds per configuration (all of the batch's together): refinement stops when
        they are spent. The result then depends on machine load.
    cap : int
        Sub-boxes split per configuration and round, at most.

    Returns
    -------
    outputs : PoseOutputs of Interval, shape (N,)
        The output enclosures; without ``time_budget`` each configuration's are the same
        bits in any batch.
    position, orientation_error : Interval, shape (N, 3)
        Their hulls over the sub-boxes, each assembled on its sub-box.
    """
    n = len(Q)
    deadline = None if time_budget is None else time.perf_counter() + time_budget * n
    qb, rnom = config_inputs(chain, Q)
    free = chain.free_columns(box.reshape(1, -1))
    lo, hi = np.repeat(box.lo[None], n, axis=0), np.repeat(box.hi[None], n, axis=0)
    own = np.arange(n)
    unit = 2 * len(free) + 3  # a box's mean-value form and Taylor model
    # below one unit of work: the mean-value form on the whole box alone
    leaves, reached = _leaves(chain, lo, hi, own, qb, rnom, free, bool(free) and work >= unit)
    if not free or work < unit:
        return _result(leaves, n)
    internal = Q.internal if isinstance(Q, Configurations) else np.asarray(Q, dtype=np.float64)
    inner, _, _ = extremes(chain, internal, samples=64, starts=2, skew=True, min_step=SEARCH_STEP)
    state = _State(inner, target)
    state.spent[:] = unit
    state.reach(own, reached)
    while True:
        upper, _ = _segment_max(leaves.ends, leaves.own, n)
        is_open = state.open(upper)
        state.active &= is_open.any(axis=1) & (state.stalled < patience)
        is_open &= state.active[:, None]
        if not is_open.any() or (deadline is not None and time.perf_counter() > deadline):
            break
        rows, _, cand = _pick(leaves, is_open, state.inner, state.allow, cap)
        counts = np.where(cand[:, -1] >= 0, 2 * cand.shape[1], 2)
        cost = np.bincount(leaves.own[rows], weights=counts * unit, minlength=n)
        afford = state.spent + cost <= work
        state.active &= afford
        keep = afford[leaves.own[rows]]
        if not keep.any():
            break
        rows, cand, counts = rows[keep], cand[keep], counts[keep]
        state.spent += np.where(afford, cost, 0)
        lo2, hi2, counts = _children(leaves, rows, cand, free)
        own2 = np.repeat(leaves.own[rows], counts)
        kids, reached = _leaves(chain, lo2, hi2, own2, qb, rnom, free, True)
        state.reach(own2, reached)
        kids = _narrow(kids, leaves.take(np.repeat(rows, counts)))
        leaves = _replace(leaves, rows, kids, counts)
    return _result(leaves, n)
