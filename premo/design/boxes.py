"""Geometry of unions of axis-aligned boxes, as the paving engine leaves them.

Boxes are :class:`~premo.interval.Interval` rows ``(k, n)``. :func:`box_difference` peels a
box minus a sub-box into slabs (the contractor mode of :func:`premo.design.paving.pave`
keeps them as inner boxes); :func:`largest_box_in_union` inscribes one large box in a union
(the thesis's joint-resolution rule reads its sides); :func:`points_in_boxes` tests points
against a union.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from premo.interval import Interval

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]
#: cells covered by boxes in a grid block ``[a, b)`` of cell indices
CellCount = Callable[[list[int], list[int]], int]

__all__ = ["box_difference", "largest_box_in_union", "points_in_boxes"]


def points_in_boxes(points: Float, boxes: Interval, chunk: int = 2048) -> Bool:
    """Whether each point (N, n) lies in some box of ``boxes`` (k, n), faces included."""
    out = np.zeros(points.shape[0], dtype=bool)
    if boxes.shape[0] == 0:
        return out
    for s in range(0, points.shape[0], chunk):
        q = points[s : s + chunk, None, :]
        inside = (q >= boxes.lo[None]) & (q <= boxes.hi[None])
        out[s : s + chunk] = inside.all(axis=-1).any(axis=-1)
    return out


def box_difference(x: Interval, z: Interval) -> tuple[Interval, Bool]:
    """Pieces of ``x - z`` for batches of boxes with ``z ⊆ x`` (or ``z`` empty).

    Returns
    -------
    pieces : Interval, shape (B, 2 n, n)
        Up to ``2 n`` boxes per row whose union with ``z`` is ``x`` (slabs peeled one
        unknown at a time); they share faces with ``z`` only.
    valid : ndarray of bool, shape (B, 2 n)
        Which pieces have positive volume.
    """
    n = x.shape[1]
    z_empty = np.isnan(z.lo[:, 0])
    zlo = np.where(z_empty[:, None], x.hi, z.lo)  # empty z: the first slab is all of x
    zhi = np.where(z_empty[:, None], x.hi, z.hi)
    lo = np.repeat(x.lo[:, None, :], 2 * n, axis=1)
    hi = np.repeat(x.hi[:, None, :], 2 * n, axis=1)
    for i in range(n):
        # dims before i are cut to z, dim i is the slab below / above z, dims after stay x
        lo[:, 2 * i : 2 * i + 2, :i] = zlo[:, None, :i]
        hi[:, 2 * i : 2 * i + 2, :i] = zhi[:, None, :i]
        lo[:, 2 * i, i] = x.lo[:, i]
        hi[:, 2 * i, i] = zlo[:, i]
        lo[:, 2 * i + 1, i] = zhi[:, i]
        hi[:, 2 * i + 1, i] = x.hi[:, i]
    if z_empty.any():
        # only the first slab (all of x) is kept for rows with empty z
        lo[z_empty, 0] = x.lo[z_empty]
        hi[z_empty, 0] = x.hi[z_empty]
    valid = np.asarray((hi > lo).all(axis=-1), dtype=bool)
    if z_empty.any():
        valid[z_empty] = False
        valid[z_empty, 0] = True
    return Interval(lo, hi), valid


def largest_box_in_union(boxes: Interval, seeds: int = 16, max_cells: int = 20_000_000) -> Interval:
    """A large axis-aligned box inscribed in the union of ``boxes`` (k, n).

    Method: the cut points of all boxes split space into a grid of cells, each either
    covered by some box or not (every box is a union of cells). Starting from each of the
    ``seeds`` largest boxes, the candidate is grown one grid line at a time by a fully
    covered slab (coverage is read in O(2^n) from a summed-area table) until no face can
    move outward, once choosing the slab that adds the most volume and once the slab that
    grows its side the least relatively; the largest result is returned.

    Guarantee: the result lies in the union (only fully covered cells are added). It is
    locally maximal (no face can be pushed out), not necessarily the global maximum. When
    the grid around a seed would exceed ``max_cells`` cells, the grid is restricted to a
    window around the seed (doubled while the result touches the window and the budget
    allows).
    """
    lo, hi = boxes.lo, boxes.hi
    vol = np.prod(hi - lo, axis=1)
    order = np.argsort(-vol)[: max(1, seeds)]
    best: tuple[float, Float, Float] = (-1.0, lo[order[0]], hi[order[0]])
    for s in order:
        cand = _grow_from(lo, hi, lo[s], hi[s], max_cells)
        v = float(np.prod(cand[1] - cand[0]))
        if v > best[0]:
            best = (v, cand[0], cand[1])
    return Interval(best[1].copy(), best[2].copy())


def _grow_from(lo: Float, hi: Float, slo: Float, shi: Float, max_cells: int) -> tuple[Float, Float]:
    n = lo.shape[1]
    width = shi - slo
    all_lo = lo.min(axis=0)
    all_hi = hi.max(axis=0)
    factor = 4.0
    result = (slo, shi)
    while True:
        wlo = np.maximum(slo - factor * width, all_lo)
        whi = np.minimum(shi + factor * width, all_hi)
        sel = ((lo < whi) & (hi > wlo)).all(axis=1)
        clo = np.maximum(lo[sel], wlo)
        chi = np.minimum(hi[sel], whi)
        cuts = [np.unique(np.concatenate([clo[:, d], chi[:, d]])) for d in range(n)]
        cells = int(np.prod([max(len(c) - 1, 1) for c in cuts]))
        if cells > max_cells:
            break
        result = _grow_on_grid(clo, chi, cuts, slo, shi)
        whole = bool(np.all(wlo <= all_lo) and np.all(whi >= all_hi))
        touches = bool(
            np.any((result[0] <= wlo) & (wlo > all_lo))
            or np.any((result[1] >= whi) & (whi < all_hi))
        )
        if whole or not touches:
            break
        factor *= 2.0
    return result


def _cell_counter(lo: Float, hi: Float, cuts: list[Float]) -> CellCount:
    """Covered cells of any grid block, read from a summed-area table of the coverage."""
    n = len(cuts)
    covered = np.zeros(tuple(len(c) - 1 for c in cuts), dtype=bool)
    i0 = [np.searchsorted(cuts[d], lo[:, d]) for d in range(n)]
    i1 = [np.searchsorted(cuts[d], hi[:, d]) for d in range(n)]
    for row in range(lo.shape[0]):
        covered[tuple(slice(i0[d][row], i1[d][row]) for d in range(n))] = True
    # summed-area table with a zero border: S[i] = number of covered cells below index i
    sat = covered.astype(np.int64)
    for d in range(n):
        sat = np.cumsum(sat, axis=d)
    sat = np.pad(sat, [(1, 0)] * n)

    def count(a: list[int], b: list[int]) -> int:
        total = 0
        for corner in range(1 << n):
            idx = []
            sign = 1
            for d in range(n):
                if corner >> d & 1:
                    idx.append(a[d])
                    sign = -sign
                else:
                    idx.append(b[d])
            total += sign * int(sat[tuple(idx)])
        return total

    return count


def _grow_on_grid(
    lo: Float, hi: Float, cuts: list[Float], slo: Float, shi: Float
) -> tuple[Float, Float]:
    n = len(cuts)
    count = _cell_counter(lo, hi, cuts)
    a0 = [int(np.searchsorted(cuts[d], slo[d])) for d in range(n)]
    b0 = [int(np.searchsorted(cuts[d], shi[d])) for d in range(n)]
    widths = [np.diff(c) for c in cuts]
    best: tuple[float, list[int], list[int]] = (-1.0, a0, b0)
    # two growth rules from the same seed: the slab adding the most volume, and the slab
    # growing its side the least relatively (which keeps the box from running off along
    # one long arm of the union); the larger result wins
    for rule in ("gain", "thin"):
        a, b = list(a0), list(b0)
        while (move := _best_move(count, widths, a, b, rule)) is not None:
            d, step = move
            if step < 0:
                a[d] -= 1
            else:
                b[d] += 1
        vol = float(np.prod([np.sum(widths[d][a[d] : b[d]]) for d in range(n)]))
        if vol > best[0]:
            best = (vol, a, b)
    _, a, b = best
    return (
        np.array([cuts[d][a[d]] for d in range(n)]),
        np.array([cuts[d][b[d]] for d in range(n)]),
    )


def _best_move(
    count: CellCount, widths: list[Float], a: list[int], b: list[int], rule: str
) -> tuple[int, int] | None:
    """The fully covered one-cell slab on a face of block ``[a, b)`` that ``rule`` ranks
    first, as (dimension, -1 below or +1 above), or None when no face can move."""
    n = len(widths)
    best_key, best_move = -np.inf, None
    side = [float(np.sum(widths[d][a[d] : b[d]])) for d in range(n)]
    for d in range(n):
        ncross = int(np.prod([b[j] - a[j] for j in range(n) if j != d]))
        cross = float(np.prod([side[j] for j in range(n) if j != d]))
        for step in (-1, 1):
            if (step < 0 and a[d] == 0) or (step > 0 and b[d] == widths[d].shape[0]):
                continue
            sa, sb = list(a), list(b)
            if step < 0:
                sa[d], sb[d] = a[d] - 1, a[d]
                w = float(widths[d][a[d] - 1])
            else:
                sa[d], sb[d] = b[d], b[d] + 1
                w = float(widths[d][b[d]])
            key = w * cross if rule == "gain" else -w / max(side[d], 1e-300)
            if key > best_key and count(sa, sb) == ncross:
                best_key, best_move = key, (d, step)
    return best_move
