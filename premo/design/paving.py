"""Set inversion by interval bisection (SIVIA, thesis 3.4.2 and 6.2), frontier-batched.

Given an inclusion function ``f`` of the map from unknowns to outputs (nuisance parameters
are ``f``'s business: it must enclose the outputs for every admissible value of them) and a
target box ``Y``, :func:`pave` classifies boxes of the search box ``X0``:

inner
    ``f(box) ⊆ Y``: every point of the box reaches the target for every nuisance value;
outer
    ``f(box) ∩ Y = ∅``: no point of the box reaches the target (dropped);
boundary
    undecided and narrower than ``eps`` in every unknown (or left unprocessed when the box
    budget ran out or the run was interrupted).

Undecided wider boxes are bisected along the unknown widest relative to its ``eps``. The
whole frontier of a level is evaluated in one batched call of ``f`` (split into chunks of
``chunk`` boxes to bound memory), not box by box. Guarantee: the union of inner boxes lies
in the solution set ``{x : f(x, p) in Y for all p}``, and the union of inner and boundary
boxes contains every ``x`` in ``X0`` for which some nuisance value maps into ``Y``.

Modes: ``"plain"`` (the thesis's test with ``f``), ``"centered"`` (``f`` intersected with a
mean-value form supplied as ``centered``), ``"contract"`` (a separator supplied as
``contractor``: forward-backward contractions against the target and its complement, which
cut boxes instead of only testing them, see :mod:`premo.design.contractors`).

The engine draws nothing and installs no signal handler: it reports to a ``progress``
callback after each group of chunks and asks a ``stop`` callback between them (the command
line turns these into a progress line and Ctrl-C, :mod:`premo.cli.live`). The geometry of
the boxes it leaves is in :mod:`premo.design.boxes`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypedDict

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo import interval
from premo.design.boxes import box_difference, largest_box_in_union, points_in_boxes
from premo.design.chunks import (
    MODES,
    ChunkClassifier,
    ChunkResult,
    InclusionFunction,
    Mode,
    Separator,
    check_box,
    check_eps,
    classifier,
)
from premo.interval import Interval

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]
#: computes a group of chunks: their endpoint arrays to their results, in order
Submit = Callable[[list[tuple[Float, Float]]], list[ChunkResult]]
#: given the chunk classifier of a paving, its Submit and how many chunks to group
Runner = Callable[[ChunkClassifier], tuple[Submit, int]]

__all__ = [
    "MODES",
    "ChunkClassifier",
    "ChunkResult",
    "InclusionFunction",
    "Mode",
    "PaveOptions",
    "Paving",
    "PavingProgress",
    "Runner",
    "Separator",
    "box_difference",
    "check_box",
    "check_eps",
    "classifier",
    "in_process",
    "largest_box_in_union",
    "pave",
    "run_frontier",
]


def _total(volumes: NDArray[np.float64]) -> float:
    """Sum of box volumes; a total beyond the float range (search ranges near 1e308) is
    inf, the answer, not a warning."""
    with np.errstate(over="ignore"):
        return float(np.sum(volumes))


@dataclass(frozen=True)
class PavingProgress:
    """Where a running paving stands, handed to the ``progress`` callback of :func:`pave`.

    Attributes
    ----------
    evaluated : int
        Boxes evaluated so far.
    frontier : int
        Boxes waiting: the rest of this level and the children made for the next.
    inner, boundary : int
        Boxes classified so far.
    seconds : float
        Wall time since the paving started.
    """

    evaluated: int
    frontier: int
    inner: int
    boundary: int
    seconds: float

    @property
    def rate(self) -> float:
        """Boxes evaluated per second (0 before any time has passed)."""
        return self.evaluated / self.seconds if self.seconds > 0 else 0.0


ProgressCallback = Callable[[PavingProgress], None]
StopCallback = Callable[[], bool]


class PaveOptions(TypedDict, total=False):
    """The keyword options of :func:`pave`, for functions that pass them on."""

    mode: Mode
    contractor: Separator | None
    centered: InclusionFunction | None
    max_boxes: int | None
    progress: ProgressCallback | None
    stop: StopCallback | None
    chunk: int


@dataclass
class Paving:
    """The result of :func:`pave`.

    Attributes
    ----------
    inner : Interval, shape (k_inner, n)
        Boxes proven inside the solution set.
    boundary : Interval, shape (k_boundary, n)
        Undecided boxes (narrower than ``eps``, or unprocessed: see ``unprocessed``).
    search_box : Interval, shape (n,)
    target : Interval, shape (m,)
    eps : ndarray, shape (n,)
        Absolute widths below which a box is not bisected, per unknown (model units).
    mode : str
    evaluated : int
        Boxes evaluated (nodes of the bisection tree processed; the thesis's count of
        "subpavings").
    outer : int
        Boxes (or box pieces cut off by a contractor) proven outside.
    unprocessed : int
        Boxes of the frontier never evaluated (budget or interrupt), counted in
        ``boundary``.
    seconds : float
        Wall time.
    interrupted : bool
        The run was stopped (``stop`` answered true, or a KeyboardInterrupt came); the
        paving is still sound.
    budget_exhausted : bool
        The run stopped at ``max_boxes`` evaluations.
    levels : int
        Bisection levels processed.
    """

    inner: Interval
    boundary: Interval
    search_box: Interval
    target: Interval
    eps: Float
    mode: str
    evaluated: int
    outer: int
    unprocessed: int
    seconds: float
    interrupted: bool = False
    budget_exhausted: bool = False
    levels: int = 0
    _largest: Interval | None = field(default=None, repr=False)

    @property
    def n_inner(self) -> int:
        """Number of inner boxes."""
        return int(self.inner.shape[0])

    @property
    def n_boundary(self) -> int:
        """Number of boundary boxes (unprocessed ones included)."""
        return int(self.boundary.shape[0])

    @property
    def inner_volume(self) -> float:
        """Total volume of the inner boxes (they do not overlap but may share faces)."""
        return _total(interval.volume(self.inner)) if self.n_inner else 0.0

    @property
    def boundary_volume(self) -> float:
        """Total volume of the boundary boxes."""
        return _total(interval.volume(self.boundary)) if self.n_boundary else 0.0

    def largest_inner_box(self) -> Interval | None:
        """An axis-aligned box inscribed in the union of the inner boxes (None if none).

        See :func:`largest_box_in_union`; the result is cached.
        """
        if self._largest is None and self.n_inner:
            self._largest = largest_box_in_union(self.inner)
        return self._largest

    def contains_points(self, points: ArrayLike) -> tuple[Bool, Bool]:
        """Whether points (N, n) lie in some inner box, and in some inner or boundary box."""
        p = np.asarray(points, dtype=np.float64)
        inner = points_in_boxes(p, self.inner)
        return inner, inner | points_in_boxes(p, self.boundary)

    def _repr_html_(self) -> str:
        """Notebook form: the counts and a picture of the boxes."""
        from premo.design.paving_html import paving_html

        return paving_html(self)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo design inverse`` (boxes as endpoint lists)."""
        big = self.largest_inner_box()
        return {
            "mode": self.mode,
            "boxes": self.evaluated,
            "inner": self.n_inner,
            "boundary": self.n_boundary,
            "outer": self.outer,
            "unprocessed": self.unprocessed,
            "inner_volume": self.inner_volume,
            "boundary_volume": self.boundary_volume,
            "largest_inner_box": None
            if big is None
            else {"lo": big.lo.tolist(), "hi": big.hi.tolist()},
            "inner_boxes": {"lo": self.inner.lo.tolist(), "hi": self.inner.hi.tolist()},
            "boundary_boxes": {"lo": self.boundary.lo.tolist(), "hi": self.boundary.hi.tolist()},
            "seconds": self.seconds,
            "interrupted": self.interrupted,
            "budget_exhausted": self.budget_exhausted,
        }


# ---------------------------------------------------------------------- the engine
def pave(
    f: InclusionFunction,
    search_box: Interval | ArrayLike,
    target: Interval | ArrayLike,
    eps: float | ArrayLike,
    *,
    mode: Mode = "plain",
    contractor: Separator | None = None,
    centered: InclusionFunction | None = None,
    max_boxes: int | None = None,
    progress: ProgressCallback | None = None,
    stop: StopCallback | None = None,
    chunk: int = 1 << 14,
    runner: Runner | None = None,
) -> Paving:
    """Pave ``search_box`` into inner and boundary boxes for ``f(x) in target``.

    Parameters
    ----------
    f : callable
        Inclusion function: an Interval (B, n) of unknown boxes to an Interval (B, m) that
        encloses the outputs for every point of each box and every nuisance value.
    search_box : Interval, shape (n,)
        Unknowns' search domain, in the model's units.
    target : Interval, shape (m,)
        Output box to reach.
    eps : float or array, shape (n,)
        Per-unknown absolute width below which undecided boxes are not bisected.
    mode : {"plain", "contract", "centered"}
        Test with ``f``; cut with ``contractor``; or test with ``f ∩ centered``.
    contractor : callable, optional
        Separator ``(boxes (B, n), target) -> (outer, inner)`` (both (B, n)): ``outer``
        keeps every point of a box that may reach the target, ``inner`` every point that
        may miss it (e.g. :meth:`premo.design.contractors.InverseProblem.separate`).
        Required in contract mode.
    centered : callable, optional
        A second inclusion function (for instance a mean-value form). Required in centered
        mode.
    max_boxes : int, optional
        Budget of evaluated boxes; the unprocessed frontier is then kept as boundary.
    progress : callable, optional
        Called with a :class:`PavingProgress` after each group of chunks.
    stop : callable, optional
        Asked before each group of chunks; when it answers true the paving stops there.
    chunk : int
        Largest batch handed to ``f`` at once.
    runner : callable, optional
        Where the chunks are computed: given the chunk classifier, the function that
        computes a group of chunks and how many chunks to group (default: one at a time,
        here; :mod:`premo.design.distributed` gives a Dask runner). The paving is the same.

    Returns
    -------
    Paving
        Also when stopped or interrupted (a KeyboardInterrupt in ``f`` or a callback), with
        ``interrupted`` set: the partial paving is sound.
    """
    x0, step = classifier(f, search_box, target, eps, mode, contractor, centered, max_boxes)
    submit, group = (runner or in_process)(step)
    return run_frontier(
        step,
        x0,
        chunk=chunk,
        max_boxes=max_boxes,
        progress=progress,
        stop=stop,
        submit=submit,
        group=group,
    )


def in_process(step: ChunkClassifier) -> tuple[Submit, int]:
    """The default runner of :func:`pave`: each chunk computed here, one at a time."""

    def submit(jobs: list[tuple[Float, Float]]) -> list[ChunkResult]:
        return [step(lo, hi) for lo, hi in jobs]

    return submit, 1


class _Frontier:
    """The state of a breadth-first paving: what is committed, the level being evaluated
    from ``pos`` on, and the children made for the next level."""

    def __init__(self, x0: Interval) -> None:
        self.n = x0.shape[0]
        self.inner: tuple[list[Float], list[Float]] = ([], [])
        self.boundary: tuple[list[Float], list[Float]] = ([], [])
        self.n_inner = self.n_boundary = 0
        self.evaluated = self.outer = self.levels = 0
        self.lo = x0.lo[None].copy()
        self.hi = x0.hi[None].copy()
        self.next: tuple[list[Float], list[Float]] = ([], [])
        self.pos = 0

    def level_left(self) -> bool:
        """Whether boxes wait; moves on to the next level when this one is done."""
        if self.pos < self.lo.shape[0]:
            return True
        if not self.next[0]:
            return False
        self.lo, self.hi = np.concatenate(self.next[0]), np.concatenate(self.next[1])
        self.next = ([], [])
        self.pos = 0
        self.levels += 1
        return True

    def jobs(self, chunk: int, group: int, max_boxes: int | None) -> list[tuple[Float, Float]]:
        """Up to ``group`` chunks from ``pos`` on, within the budget of evaluations."""
        jobs: list[tuple[Float, Float]] = []
        start = self.pos
        while len(jobs) < group and start < self.lo.shape[0]:
            size = min(chunk, self.lo.shape[0] - start)
            if max_boxes is not None:
                size = min(size, max_boxes - self.evaluated - (start - self.pos))
                if size <= 0:
                    break
            jobs.append((self.lo[start : start + size], self.hi[start : start + size]))
            start += size
        return jobs

    def commit(self, jobs: list[tuple[Float, Float]], results: list[ChunkResult]) -> None:
        """Take the results of ``jobs`` in frontier order."""
        for (lo_c, _), res in zip(jobs, results, strict=True):
            i_lo, i_hi, b_lo, b_hi, l_lo, l_hi, r_lo, r_hi, n_out = res
            self.inner[0].append(i_lo)
            self.inner[1].append(i_hi)
            self.n_inner += i_lo.shape[0]
            self.boundary[0].append(b_lo)
            self.boundary[1].append(b_hi)
            self.n_boundary += b_lo.shape[0]
            if l_lo.shape[0]:
                self.next[0].extend([l_lo, r_lo])
                self.next[1].extend([l_hi, r_hi])
            self.outer += n_out
            self.evaluated += lo_c.shape[0]
            self.pos += lo_c.shape[0]

    def progress(self, seconds: float) -> PavingProgress:
        waiting = self.lo.shape[0] - self.pos + sum(a.shape[0] for a in self.next[0])
        return PavingProgress(self.evaluated, waiting, self.n_inner, self.n_boundary, seconds)

    def boxes(self) -> tuple[Interval, Interval, int]:
        """(inner, boundary, unprocessed): boxes never evaluated (the rest of this level and
        the children already made) are boundary."""
        rest_lo = [self.lo[self.pos :], *self.next[0]]
        rest_hi = [self.hi[self.pos :], *self.next[1]]
        empty = np.zeros((0, self.n))
        inner = Interval(
            np.concatenate([empty, *self.inner[0]]), np.concatenate([empty, *self.inner[1]])
        )
        boundary = Interval(
            np.concatenate([empty, *self.boundary[0], *rest_lo]),
            np.concatenate([empty, *self.boundary[1], *rest_hi]),
        )
        return inner, boundary, sum(a.shape[0] for a in rest_lo)


def run_frontier(
    step: ChunkClassifier,
    x0: Interval,
    *,
    chunk: int = 1 << 14,
    max_boxes: int | None = None,
    progress: ProgressCallback | None = None,
    stop: StopCallback | None = None,
    submit: Submit | None = None,
    group: int = 1,
) -> Paving:
    """The breadth-first frontier loop of :func:`pave`.

    Each level's frontier is cut into chunks of ``chunk`` boxes; up to ``group`` chunks
    are handed to ``submit`` at once (sequentially by default) and their results are
    committed in frontier order, so the paving does not depend on who computed a chunk.
    ``stop`` is asked before each group, ``progress`` told after it.
    """
    if submit is None:
        submit, group = in_process(step)
    t0 = time.perf_counter()
    state = _Frontier(x0)
    interrupted = budget = False
    try:
        while True:
            if stop is not None and stop():
                interrupted = True
                break
            if not state.level_left():
                break
            jobs = state.jobs(chunk, group, max_boxes)
            if not jobs:
                budget = True
                break
            # commit in frontier order (nothing above changed the state)
            state.commit(jobs, submit(jobs))
            if progress is not None:
                progress(state.progress(time.perf_counter() - t0))
    except KeyboardInterrupt:
        interrupted = True
    inner, boundary, unprocessed = state.boxes()
    return Paving(
        inner=inner,
        boundary=boundary,
        search_box=x0,
        target=step.target,
        eps=step.eps,
        mode=step.mode,
        evaluated=state.evaluated,
        outer=state.outer,
        unprocessed=unprocessed,
        seconds=time.perf_counter() - t0,
        interrupted=interrupted,
        budget_exhausted=budget,
        levels=state.levels,
    )
