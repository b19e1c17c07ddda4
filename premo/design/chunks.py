"""One step of the paving engine: classify a chunk of boxes and bisect its undecided ones.

:func:`classifier` checks the arguments of a paving and builds its :class:`ChunkClassifier`,
which holds what :func:`premo.design.paving.pave` was asked (inclusion function, target,
widths, mode); called on the endpoint arrays of a chunk of boxes it returns plain arrays, so
that a worker process can run it (:mod:`premo.design.distributed`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo import interval
from premo.design.boxes import box_difference
from premo.errors import PremoError
from premo.interval import Interval

Float = NDArray[np.float64]
InclusionFunction = Callable[[Interval], Interval]
Separator = Callable[[Interval, Interval], tuple[Interval, Interval]]
#: inner lo/hi, boundary lo/hi, left halves lo/hi, right halves lo/hi, outer count
ChunkResult = tuple[Float, Float, Float, Float, Float, Float, Float, Float, int]
Mode = Literal["plain", "contract", "centered"]
MODES: tuple[str, ...] = ("plain", "contract", "centered")

__all__ = [
    "MODES",
    "ChunkClassifier",
    "ChunkResult",
    "InclusionFunction",
    "Mode",
    "Separator",
    "check_box",
    "check_eps",
    "classifier",
]


@dataclass(frozen=True)
class ChunkClassifier:
    """Classify one chunk of boxes and bisect its undecided wide ones (picklable).

    Calling it with endpoint arrays (B, n) returns ``(inner_lo, inner_hi, boundary_lo,
    boundary_hi, left_lo, left_hi, right_lo, right_hi, n_outer)``.
    """

    f: InclusionFunction
    target: Interval
    eps: Float
    mode: str = "plain"
    contractor: Separator | None = None
    centered: InclusionFunction | None = None

    def __call__(self, lo: Float, hi: Float) -> ChunkResult:
        ins, und, n_out = self._classify(Interval(lo, hi))
        u_lo, u_hi = und.lo, und.hi
        e = self.eps
        # rounding of the widths is irrelevant to the choice; a width or a width / eps
        # beyond the float range is inf, which ranks first as it should
        with np.errstate(over="ignore"):
            w = u_hi - u_lo
            # column by column: reductions over a short last axis are slow in numpy
            small = w[:, 0] <= e[0]
            for j in range(1, e.shape[0]):
                small &= w[:, j] <= e[j]
            split = ~small
            ratio = w[split] / e
        left, right = _bisect(u_lo[split], u_hi[split], ratio)
        return (
            ins.lo,
            ins.hi,
            u_lo[small],
            u_hi[small],
            left[0],
            left[1],
            right[0],
            right[1],
            n_out,
        )

    def _classify(self, boxes: Interval) -> tuple[Interval, Interval, int]:
        """(inner boxes, undecided remainders, outer count) for a chunk."""
        y = self.target
        if self.mode == "contract":
            assert self.contractor is not None
            out_c, in_c = self.contractor(boxes, y)
            rem = interval.intersection(out_c, in_c)
            rem_empty = np.asarray(np.isnan(rem.lo).any(axis=-1), dtype=bool)
            out_empty = np.asarray(np.isnan(out_c.lo).any(axis=-1), dtype=bool)
            rem = Interval(
                np.where(rem_empty[:, None], np.nan, rem.lo),
                np.where(rem_empty[:, None], np.nan, rem.hi),
            )
            live = ~out_empty
            pieces, valid = box_difference(out_c[live], rem[live])
            return pieces[valid], rem[~rem_empty], int(out_empty.sum())
        ys = self.f(boxes)
        if ys.shape != (boxes.shape[0], y.shape[0]):
            raise PremoError(
                f"the inclusion function returned shape {ys.shape} for {boxes.shape[0]} boxes; "
                f"expected ({boxes.shape[0]}, {y.shape[0]}) to match the target's {y.shape[0]} "
                f"outputs"
            )
        if self.mode == "centered":
            assert self.centered is not None
            ys = interval.intersection(ys, self.centered(boxes))
        # column by column: reductions over a short last axis are slow in numpy
        is_in = np.ones(boxes.shape[0], dtype=bool)
        is_out = np.zeros(boxes.shape[0], dtype=bool)
        for j in range(y.shape[0]):
            lo_j, hi_j = ys.lo[:, j], ys.hi[:, j]
            is_in &= (lo_j >= y.lo[j]) & (hi_j <= y.hi[j])  # False where empty (NaN)
            is_out |= (hi_j < y.lo[j]) | (lo_j > y.hi[j]) | np.isnan(lo_j)
        und = ~(is_in | is_out)
        lo, hi = boxes.lo, boxes.hi
        return (
            Interval(lo[is_in], hi[is_in]),
            Interval(lo[und], hi[und]),
            int(np.count_nonzero(is_out)),
        )


def _bisect(lo: Float, hi: Float, ratio: Float) -> tuple[tuple[Float, Float], tuple[Float, Float]]:
    """Halve boxes (B, n) along the unknown of largest ``ratio``: (left, right) endpoints.

    The cut is a float between the endpoints, shared by both halves, so they tile the box.
    """
    rows = np.arange(lo.shape[0])
    comp = np.zeros(lo.shape[0], dtype=np.intp)
    best = ratio[:, 0]
    for j in range(1, ratio.shape[1]):
        better = ratio[:, j] > best
        comp[better] = j
        best = np.where(better, ratio[:, j], best)
    a, b = lo[rows, comp], hi[rows, comp]
    cut = np.minimum(np.maximum(0.5 * a + 0.5 * b, a), b)
    left_hi = hi.copy()
    left_hi[rows, comp] = cut
    right_lo = lo.copy()
    right_lo[rows, comp] = cut
    return (lo, left_hi), (right_lo, hi)


def check_box(box: Interval | ArrayLike, name: str) -> Interval:
    """A nonempty, bounded box of shape (n,) or a PremoError naming ``name``."""
    b = box if isinstance(box, Interval) else interval.as_interval(box)
    if b.ndim != 1 or b.shape[0] == 0:
        raise PremoError(f"{name} must be a box of shape (n,), got shape {b.shape}")
    if np.isnan(b.lo).any() or not (np.isfinite(b.lo).all() and np.isfinite(b.hi).all()):
        raise PremoError(f"{name} must be nonempty and bounded, got {b!r}")
    return b


def check_eps(eps: float | ArrayLike, n: int) -> Float:
    """``eps`` as positive finite widths of shape (n,), or a PremoError."""
    a = np.asarray(eps, dtype=np.float64)
    if a.ndim > 1 or a.size not in (1, n):
        raise PremoError(
            f"eps must be one width or {n} widths (one per unknown), got shape {a.shape}"
        )
    e = np.broadcast_to(a.reshape(-1)[0] if a.size == 1 else a, (n,)).copy()
    if not (np.isfinite(e).all() and (e > 0).all()):
        raise PremoError(f"eps must be positive and finite for each of the {n} unknowns, got {e}")
    return e


def classifier(
    f: InclusionFunction,
    search_box: Interval | ArrayLike,
    target: Interval | ArrayLike,
    eps: float | ArrayLike,
    mode: Mode,
    contractor: Separator | None,
    centered: InclusionFunction | None,
    max_boxes: int | None,
) -> tuple[Interval, ChunkClassifier]:
    """Check the arguments of a paving and build its chunk classifier; raises PremoError
    naming the bad argument."""
    x0 = check_box(search_box, "search_box")
    y = check_box(target, "target")
    e = check_eps(eps, x0.shape[0])
    if mode not in MODES:
        raise PremoError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
    if mode == "contract" and contractor is None:
        raise PremoError("mode 'contract' needs a contractor (a separator function)")
    if mode == "centered" and centered is None:
        raise PremoError("mode 'centered' needs a centered inclusion function")
    if max_boxes is not None and max_boxes < 1:
        raise PremoError(f"max_boxes must be a positive number of boxes, got {max_boxes}")
    return x0, ChunkClassifier(f, y, e, mode, contractor, centered)
