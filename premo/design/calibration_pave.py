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


class PairSeparator:
    """The separator of a pair paving (picklable, for Dask workers)."""

    def __init__(
        self, problem: CalibrationProblem, data: Measurements, box: Interval, pair: tuple[int, int]
    ) -> None:
        self.problem, self.data, self.box, self.pair = problem, data, box, pair

    def inclusion(self, boxes: Interval) -> Interval:
        """Unused in contract mode; the engine's signature wants one."""
        return Interval(np.zeros((boxes.shape[0], 1)), np.zeros((boxes.shape[0], 1)))

    def __call__(self, boxes: Interval, target: Interval) -> tuple[Interval, Interval]:
        p, data = self.problem, self.data
        b, m, nf = boxes.shape[0], len(data), p.nf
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
        dead = np.isnan(o_lo).any(axis=(1, 2))
        new_lo = np.maximum(np.max(o_lo, axis=1), boxes.lo)
        new_hi = np.minimum(np.min(o_hi, axis=1), boxes.hi)
        dead |= np.any(~(new_lo <= new_hi), axis=1)
        new_lo[dead], new_hi[dead] = np.nan, np.nan
        return Interval(new_lo, new_hi), Interval(boxes.lo.copy(), boxes.hi.copy())


def pave_pair(
    problem: CalibrationProblem,
    data: Measurements,
    box: Interval,
    names: tuple[str, str],
    eps: NDArray[np.float64] | float | None = None,
    max_boxes: int | None = 4_000,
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
