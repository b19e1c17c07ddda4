"""2-D pavings of the calibrated set for chosen pairs of free parameters.

A box hides how two parameters trade off against each other. :func:`pave_pair` paves the
pair's rectangle of the contracted box with the engine of :mod:`premo.design.paving` in
contract mode: the other free parameters are nuisance, held in their contracted intervals,
and a sub-box is cut by the forward-backward contraction of every measurement (a box that
some measurement excludes for every nuisance value is dropped). What is left, boundary
boxes down to ``eps``, holds every consistent pair: an outer approximation of the set's
projection (no inner boxes are claimed, since consistency needs *some* nuisance value).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.design.calibration import CalibrationProblem
from premo.design.calibration_data import Measurements
from premo.design.paving import Paving, pave
from premo.errors import PremoError
from premo.interval import Interval

__all__ = ["PairSeparator", "pave_pair"]


#: directions of the certified supporting half-planes of a pair's set
DIRECTIONS = 16
#: up to this many free parameters each box is also contracted by every measurement (with
#: more, the other parameters absorb any one measurement and the contraction rarely cuts)
EACH_MAX = 8


class PairSeparator:
    """The separator of a pair paving (picklable, for Dask workers).

    Two cuts, both sound: the half-planes ``u_k . (a, b) <= h_k`` that bound the pair over
    the linearised system of all the measurements (certified linear programmes, computed
    once over the contracted box, which holds every sub-box), and the forward-backward
    contraction of every measurement on each box (up to :data:`EACH_MAX` free parameters).
    """

    def __init__(
        self, problem: CalibrationProblem, data: Measurements, box: Interval, pair: tuple[int, int]
    ) -> None:
        self.problem, self.data, self.box, self.pair = problem, data, box, pair
        nf = problem.nf
        rows = problem.rows(box, data)
        system = problem.linear_system(rows, data)
        width = np.asarray(box.hi - box.lo)[list(pair)]
        angles = np.linspace(0.0, 2 * np.pi, DIRECTIONS, endpoint=False)
        # directions in the pair's plane, scaled so the polygon is round in box units
        plane = np.stack([np.cos(angles), np.sin(angles)], axis=-1) / np.where(
            width > 0, width, 1.0
        )
        dirs = np.zeros((DIRECTIONS, nf))
        dirs[:, pair[0]], dirs[:, pair[1]] = plane[:, 0], plane[:, 1]
        self.plane = plane
        self.centre = system.c[list(pair)]
        self.support = system.support(dirs)

    def inclusion(self, boxes: Interval) -> Interval:
        """Unused in contract mode; the engine's signature wants one."""
        return Interval(np.zeros((boxes.shape[0], 1)), np.zeros((boxes.shape[0], 1)))

    def __call__(self, boxes: Interval, target: Interval) -> tuple[Interval, Interval]:
        p, data = self.problem, self.data
        b, m, nf = boxes.shape[0], len(data), p.nf
        out_plane = self._outside_halfplanes(boxes)
        if nf > EACH_MAX:
            lo_d = np.where(out_plane[:, None], np.nan, boxes.lo)
            hi_d = np.where(out_plane[:, None], np.nan, boxes.hi)
            return Interval(lo_d, hi_d), Interval(boxes.lo.copy(), boxes.hi.copy())
        lo = np.repeat(self.box.lo[None, :], b, axis=0)
        hi = np.repeat(self.box.hi[None, :], b, axis=0)
        for u, col in enumerate(self.pair):
            lo[:, col], hi[:, col] = boxes.lo[:, u], boxes.hi[:, u]
        tiled = data.subset(np.tile(np.arange(m), b))
        # every measurement once per box: rows (b * m, k)
        rows = p.rows(Interval(lo[0], hi[0]), tiled)
        rows.lo[:, :nf] = np.repeat(lo, m, axis=0)
        rows.hi[:, :nf] = np.repeat(hi, m, axis=0)
        out = p.contract_rows(rows, tiled)
        cols = list(self.pair)
        o_lo = out.lo[:, cols].reshape(b, m, 2)
        o_hi = out.hi[:, cols].reshape(b, m, 2)
        dead = np.isnan(o_lo).any(axis=(1, 2)) | out_plane
        new_lo = np.maximum(np.max(o_lo, axis=1), boxes.lo)
        new_hi = np.minimum(np.min(o_hi, axis=1), boxes.hi)
        dead |= np.any(~(new_lo <= new_hi), axis=1)
        new_lo[dead], new_hi[dead] = np.nan, np.nan
        return Interval(new_lo, new_hi), Interval(boxes.lo.copy(), boxes.hi.copy())

    def _outside_halfplanes(self, boxes: Interval) -> NDArray[np.bool_]:
        """Boxes (B, 2) entirely beyond one of the half-planes (interval arithmetic)."""
        from premo import interval

        rel = boxes - Interval(self.centre, self.centre.copy())
        dead = np.zeros(boxes.shape[0], dtype=bool)
        for u, h in zip(self.plane, self.support, strict=True):
            low = interval.dot(rel, Interval(u, u.copy()), axis=-1).lo
            dead |= np.asarray(low > h)
        return dead


def pave_pair(
    problem: CalibrationProblem,
    data: Measurements,
    box: Interval,
    names: tuple[str, str],
    eps: NDArray[np.float64] | float | None = None,
    max_boxes: int | None = 2_000,
    **options: Any,
) -> Paving:
    """Pave the pair ``names`` of free parameters within ``box`` (the contracted box).

    ``eps`` defaults to 1/64 of the pair's widths; ``options`` go to
    :func:`premo.design.paving.pave` (``progress``, ``stop``), or with ``workers`` to
    :func:`premo.design.distributed.pave_distributed`.
    """
    pair = []
    for n in names:
        if n not in problem.names:
            raise PremoError(f"--pave: {n!r} is not a free parameter ({', '.join(problem.names)})")
        pair.append(problem.names.index(n))
    if pair[0] == pair[1]:
        raise PremoError(f"--pave: expected two different parameters, got {names[0]!r} twice")
    cols = (pair[0], pair[1])
    search = Interval(box.lo[list(cols)], box.hi[list(cols)])
    width = np.asarray(search.hi - search.lo)
    if eps is None:
        eps = np.where(width > 0, width / 64, 1e-300)
    sep = PairSeparator(problem, data, box, cols)
    target = Interval(np.zeros(1), np.zeros(1))
    workers = options.pop("workers", None)
    if workers is not None:
        from premo.design.distributed import pave_distributed

        return pave_distributed(
            sep.inclusion,
            search,
            target,
            eps,
            workers=workers,
            mode="contract",
            contractor=sep,
            max_boxes=max_boxes,
            chunk=128,
            **options,
        )
    # every box is contracted once per measurement: small chunks bound the memory
    return pave(
        sep.inclusion,
        search,
        target,
        eps,
        mode="contract",
        contractor=sep,
        max_boxes=max_boxes,
        chunk=128,
        **options,
    )
