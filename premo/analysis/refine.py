"""Adaptive refinement of the mean-value form, decided configuration by configuration.

Every round evaluates the current sub-boxes of all configurations still refining as one
flat batch of (configuration, sub-box) pairs: parameter boxes ``P`` (M, n) and
configuration enclosures ``Q`` (M, n_joints) share their leading axis, and the hull of each
configuration's sub-boxes is a segment reduction over that axis. Every decision (which
parameters to split, whether the bound still shrinks, whether the work budget is spent) is
taken from one configuration's own numbers. So a configuration's bound is the same bits
alone and in any batch, and the same on a loaded machine as on an idle one: the stopping
rule counts sub-boxes, not seconds.

Per configuration and round (``fan = 3``):

1. evaluate the natural extension and the mean-value form on each of its sub-boxes,
   intersect, hull, and intersect with the previous rounds' bound;
2. stop after the first round if the bound is within 2 % of the first-order width
   estimate ``sum_j |mid J_j| w_j`` (refinement cannot gain more than about that);
3. stop when ``patience`` rounds in a row each shrink the (relative) width by less than
   1 %, or when the next round would have more than ``max_boxes`` sub-boxes;
4. otherwise split every sub-box into ``fan`` parts along the parameter whose Jacobian
   term ``|J_j| w_j`` contributes most to the position and orientation widths, and each
   part again along the second one, if that one still matters (above 5 % of the first)
   for some sub-box of the configuration.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from premo.analysis.forms import Jacobian, Outputs, intersect, mean_value, natural_and_centre
from premo.analysis.forms import widths as output_widths
from premo.analysis.pose import N_ENTRIES, Configs, PoseOutputs, config_inputs
from premo.interval import Interval, sets
from premo.interval import arithmetic as ar
from premo.kinematics.chain import Chain

Float = npt.NDArray[np.float64]
Index = npt.NDArray[np.intp]

#: default work budget per configuration: the sub-boxes of a round times the evaluations
#: each costs (``m + 2`` for ``m`` free parameters: the box, its centre and the ``m``
#: derivative components of the mean-value form) stay within it
WORK = 4096
#: rounds in a row with less than 1 % gain before a configuration stops
PATIENCE = 2
#: parts per split
FAN = 3


def _segment_hull(outs: Outputs, starts: Index) -> Interval:
    """Hull of each configuration's rows (segments of the flat axis): (N_ENTRIES, A)."""
    lo = np.stack([o.lo for o in outs])
    hi = np.stack([o.hi for o in outs])
    # fmin / fmax skip empty (NaN) entries, as sets.hull does
    return Interval(np.fmin.reduceat(lo, starts, axis=1), np.fmax.reduceat(hi, starts, axis=1))


def _first_order_tight(
    jac: Jacobian, widths: Float, w: Float, tol: float = 0.02
) -> npt.NDArray[np.bool_]:
    """Per configuration, whether the widths ``w`` (A, 6) of the unsplit box are within
    ``tol`` of the first-order estimate ``sum_j |mid J_j| w_j`` (parameter widths
    ``widths`` (m,); Jacobians ``dx`` (m, A))."""
    est = np.zeros_like(w)
    for col, dx in enumerate(jac.measured):
        if dx is not None:
            est[:, col] = np.sum(np.abs(sets.mid(dx)) * widths[:, None], axis=0)
    # a width the linearisation misses entirely (est = 0, a second-order effect) counts,
    # unless it is below 1 % of the largest width of its group (position, orientation):
    # then splitting cannot change the group's box by more than that
    pos = np.max(w[:, :3], axis=1, keepdims=True)
    ori = np.max(w[:, 3:], axis=1, keepdims=True)
    scale = np.concatenate([np.repeat(pos, 3, axis=1), np.repeat(ori, 3, axis=1)], axis=1)
    relevant = w > 1e-2 * np.maximum(scale, 1e-300)
    ok = ~relevant | (w <= (1.0 + tol) * est)
    return np.asarray(np.all(ok, axis=1))


def _scores(jac: Jacobian, widths: Float, scale: Float) -> npt.NDArray[np.float64]:
    """Split scores (M, m): each sub-box's terms ``|J_j| w_j`` over the position and
    orientation widths, each output scaled by its configuration's first-round width
    (``scale`` (M, 6), one row per sub-box)."""
    score = np.zeros_like(widths)
    for col, dx in enumerate(jac.measured):
        if dx is not None:
            score += (ar.mag(dx) / scale[None, :, col]).T * widths
    return score


def _split(
    boxes: Interval, pick: Index, split: npt.NDArray[np.bool_], fan: int
) -> tuple[Interval, Index]:
    """Rows with ``split`` into ``fan`` parts along ``pick``; the others kept. Returns the
    new boxes and, per new row, its parent row (children follow their parent, so rows stay
    grouped by configuration)."""
    counts = np.where(split, fan, 1)
    parent = np.repeat(np.arange(boxes.shape[0]), counts)
    part = np.arange(parent.size) - np.repeat(np.cumsum(counts) - counts, counts)
    parts = sets.subdivide(boxes, fan, pick)  # (M, fan, n)
    keep = ~split[parent][:, None]
    lo = np.where(keep, boxes.lo[parent], parts.lo[parent, part])
    hi = np.where(keep, boxes.hi[parent], parts.hi[parent, part])
    return Interval(lo, hi), parent


def _refine(
    boxes: Interval,
    owner: Index,
    score: Float,
    free: Sequence[int],
    fan: int,
) -> tuple[Interval, Index]:
    """One round of splitting: the top contributor of every sub-box, then the second
    where it still matters for some sub-box of the configuration (5 % of the first)."""
    order = np.argsort(-score, axis=1, kind="stable")
    rows = np.arange(score.shape[0])
    first = np.asarray(free)[order[:, 0]]
    boxes, parent = _split(boxes, first, np.ones(len(rows), dtype=bool), fan)
    owner = owner[parent]
    if len(free) < 2:
        return boxes, owner
    second = score[rows, order[:, 1]] > 0.05 * score[rows, order[:, 0]]
    starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
    wants = np.logical_or.reduceat(second[parent], starts)  # per configuration
    split = np.repeat(wants, np.diff(np.r_[starts, owner.size]))
    pick = np.asarray(free)[order[parent, 1]]
    boxes, parent2 = _split(boxes, pick, split, fan)
    return boxes, owner[parent2]


def _evaluate(
    chain: Chain,
    boxes: Interval,
    q: Interval,
    rnom: Float,
    owner: Index,
    free: Sequence[int],
) -> tuple[Index, Interval, Jacobian]:
    """One round's evaluation of the flat batch: the segment starts (one per
    configuration), each configuration's hull of its sub-boxes' enclosures (the natural
    extension and the mean-value form intersected), and the Jacobians."""
    shape = (owner.size,)
    nat, fc = natural_and_centre(chain, boxes, q, rnom, shape, free)
    mv, jac = mean_value(chain, boxes, q, rnom, shape, fc, free)
    starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
    return starts, _segment_hull(intersect(nat, mv), starts), jac


class _Best:
    """Each configuration's bound so far, its size, and the rounds it has stalled."""

    def __init__(self, n: int) -> None:
        self.lo = np.full((N_ENTRIES, n), np.nan)
        self.hi = np.full((N_ENTRIES, n), np.nan)
        self.size = np.full(n, np.inf)
        self.stalled = np.zeros(n, dtype=np.intp)
        self.ref = np.ones((n, 6))

    def record(self, conf: Index, hull: Interval, first: bool) -> tuple[Float, Index]:
        """Take a round's hulls of the configurations ``conf`` (intersected with their
        bounds so far); return their widths (A, 6) and stalled-round counts (A,)."""
        if not first:
            hull = sets.intersection(hull, Interval(self.lo[:, conf], self.hi[:, conf]))
        w = output_widths(PoseOutputs.from_entries([hull[i] for i in range(N_ENTRIES)]))
        if first:
            self.ref = np.where(w > 0, w, 1.0)  # the first round's widths scale the later ones
        size = np.sum(w / self.ref[conf], axis=1)
        self.stalled[conf] = np.where(size < self.size[conf] * 0.99, 0, self.stalled[conf] + 1)
        self.lo[:, conf], self.hi[:, conf] = hull.lo, hull.hi
        self.size[conf] = np.minimum(size, self.size[conf])
        return w, self.stalled[conf]


def adaptive(
    chain: Chain,
    Q: Configs,
    box: Interval,
    work: int = WORK,
    patience: int = PATIENCE,
    fan: int = FAN,
) -> Outputs:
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
        Work budget: a configuration stops before a round whose sub-boxes times ``m + 2``
        (``m`` free parameters) would exceed it.
    patience : int
        Rounds in a row with less than 1 % gain before a configuration stops.
    fan : int
        Parts per split.

    Returns
    -------
    PoseOutputs of Interval, shape (N,)
        The output enclosures, each configuration's the same bits in any batch.
    """
    n = len(Q)
    qb, rnom = config_inputs(chain, Q)
    free = chain.free_columns(box.reshape(1, -1))
    widths0 = sets.wid(box[free]) if free else np.zeros(0)
    best = _Best(n)
    owner = np.arange(n)
    boxes = Interval(np.repeat(box.lo[None], n, axis=0), np.repeat(box.hi[None], n, axis=0))
    first = True
    while owner.size:
        starts, hull, jac = _evaluate(chain, boxes, qb[owner], rnom[owner], owner, free)
        conf = owner[starts]  # the configurations of this round, one per segment
        w, stalled = best.record(conf, hull, first)
        counts = np.diff(np.r_[starts, owner.size])
        done = (stalled >= patience) | (fan * fan * counts * (len(free) + 2) > work)
        if first:
            done |= _first_order_tight(jac, widths0, w)
        if not free or done.all():
            break
        rows = np.flatnonzero(np.repeat(~done, counts))
        score = _scores(jac, sets.wid(boxes[:, free]), best.ref[owner])[rows]
        boxes, owner = _refine(boxes[rows], owner[rows], score, free, fan)
        first = False
    return PoseOutputs.from_entries([Interval(best.lo[i], best.hi[i]) for i in range(N_ENTRIES)])
