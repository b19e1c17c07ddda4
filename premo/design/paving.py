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
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo import interval as iv
from premo.errors import PremoError
from premo.interval import Interval

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]
Mode = Literal["plain", "contract", "centered"]
InclusionFunction = Callable[[Interval], Interval]
Separator = Callable[[Interval, Interval], tuple[Interval, Interval]]

MODES: tuple[str, ...] = ("plain", "contract", "centered")


def _total(volumes: NDArray[np.float64]) -> float:
    """Sum of box volumes; a total beyond the float range (search ranges near 1e308) is
    inf, the answer, not a warning."""
    with np.errstate(over="ignore"):
        return float(np.sum(volumes))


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
        The run was stopped by Ctrl-C (KeyboardInterrupt); the paving is still sound.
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
        return _total(iv.volume(self.inner)) if self.n_inner else 0.0

    @property
    def boundary_volume(self) -> float:
        """Total volume of the boundary boxes."""
        return _total(iv.volume(self.boundary)) if self.n_boundary else 0.0

    @property
    def boxes_per_second(self) -> float:
        """Evaluated boxes per second of wall time."""
        return self.evaluated / self.seconds if self.seconds > 0 else float("inf")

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
        return _in_any(p, self.inner), _in_any(p, self.inner) | _in_any(p, self.boundary)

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


def _in_any(p: Float, boxes: Interval, chunk: int = 2048) -> Bool:
    out = np.zeros(p.shape[0], dtype=bool)
    if boxes.shape[0] == 0:
        return out
    for s in range(0, p.shape[0], chunk):
        q = p[s : s + chunk, None, :]
        inside = (q >= boxes.lo[None]) & (q <= boxes.hi[None])
        out[s : s + chunk] = inside.all(axis=-1).any(axis=-1)
    return out


# ---------------------------------------------------------------------- input checks
def check_box(box: Interval | ArrayLike, name: str) -> Interval:
    """A nonempty, bounded box of shape (n,) or a PremoError naming ``name``."""
    b = box if isinstance(box, Interval) else iv.as_interval(box)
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


# ---------------------------------------------------------------------- interruption
@contextmanager
def _sigint_flag() -> Iterator[list[bool]]:
    """Turn Ctrl-C into a flag checked between chunks (main thread only).

    A second Ctrl-C raises KeyboardInterrupt at once, which :func:`pave` handles too.
    """
    flag = [False]
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return
    previous = signal.getsignal(signal.SIGINT)

    def handler(signum: int, frame: Any) -> None:
        if flag[0]:
            raise KeyboardInterrupt
        flag[0] = True

    signal.signal(signal.SIGINT, handler)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


class _Progress:
    """A rich live line: evaluated boxes, boxes/s, frontier, inner and boundary counts."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled
        self._p: Any = None
        self._task: Any = None

    def __enter__(self) -> _Progress:
        if self.enabled:
            from rich.console import Console
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

            self._p = Progress(
                SpinnerColumn(),
                TextColumn("paving"),
                TextColumn("{task.fields[boxes]:>10,} boxes"),
                TextColumn("{task.fields[rate]:>12,.0f} boxes/s"),
                TextColumn("frontier {task.fields[frontier]:>9,}"),
                TextColumn("inner {task.fields[inner]:>9,}"),
                TextColumn("boundary {task.fields[boundary]:>9,}"),
                TimeElapsedColumn(),
                console=Console(stderr=True),
                transient=True,
            )
            self._p.__enter__()
            self._task = self._p.add_task(
                "pave", total=None, boxes=0, rate=0.0, frontier=1, inner=0, boundary=0
            )
        return self

    def update(self, **fields: Any) -> None:
        if self._p is not None:
            self._p.update(self._task, **fields)

    def __exit__(self, *exc: object) -> None:
        if self._p is not None:
            self._p.__exit__(None, None, None)


# ---------------------------------------------------------------------- box differences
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


# ---------------------------------------------------------------------- the engine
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
    progress: bool = True,
    chunk: int = 1 << 14,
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
    progress : bool
        Show a rich progress line on stderr (boxes, boxes per second).
    chunk : int
        Largest batch handed to ``f`` at once.

    Returns
    -------
    Paving
        Also after Ctrl-C, with ``interrupted`` set (the partial paving is sound).
    """
    x0, step = classifier(f, search_box, target, eps, mode, contractor, centered, max_boxes)
    return run_frontier(step, x0, chunk=chunk, max_boxes=max_boxes, progress=progress)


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
    """Check the arguments of a paving and build its chunk classifier (shared by
    :func:`pave` and the Dask runner); raises PremoError naming the bad argument."""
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


ChunkResult = tuple[Float, Float, Float, Float, Float, Float, Float, Float, int]
Submit = Callable[[list[tuple[Float, Float]]], list[ChunkResult]]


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
            rem = iv.intersection(out_c, in_c)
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
            ys = iv.intersection(ys, self.centered(boxes))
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


def run_frontier(
    step: ChunkClassifier,
    x0: Interval,
    *,
    chunk: int = 1 << 14,
    max_boxes: int | None = None,
    progress: bool = True,
    submit: Submit | None = None,
    group: int = 1,
) -> Paving:
    """The breadth-first frontier loop shared by :func:`pave` and the Dask runner.

    Each level's frontier is cut into chunks of ``chunk`` boxes; up to ``group`` chunks
    are handed to ``submit`` at once (sequentially by default) and their results are
    committed in frontier order, so the paving does not depend on who computed a chunk.
    """
    if submit is None:

        def submit(jobs: list[tuple[Float, Float]]) -> list[ChunkResult]:
            return [step(lo, hi) for lo, hi in jobs]

    n = x0.shape[0]
    t0 = time.perf_counter()
    inner_lo: list[Float] = []
    inner_hi: list[Float] = []
    bnd_lo: list[Float] = []
    bnd_hi: list[Float] = []
    n_inner = n_bnd = 0
    evaluated = outer = levels = 0
    frontier_lo = x0.lo[None].copy()
    frontier_hi = x0.hi[None].copy()
    next_lo: list[Float] = []
    next_hi: list[Float] = []
    pos = 0
    interrupted = budget = False

    with _Progress(progress) as bar, _sigint_flag() as stop:
        try:
            while True:
                if stop[0]:
                    interrupted = True
                    break
                if pos >= frontier_lo.shape[0]:
                    if not next_lo:
                        break
                    frontier_lo = np.concatenate(next_lo)
                    frontier_hi = np.concatenate(next_hi)
                    next_lo, next_hi = [], []
                    pos = 0
                    levels += 1
                jobs: list[tuple[Float, Float]] = []
                start = pos
                while len(jobs) < group and start < frontier_lo.shape[0]:
                    size = min(chunk, frontier_lo.shape[0] - start)
                    if max_boxes is not None:
                        size = min(size, max_boxes - evaluated - (start - pos))
                        if size <= 0:
                            break
                    jobs.append(
                        (frontier_lo[start : start + size], frontier_hi[start : start + size])
                    )
                    start += size
                if not jobs:
                    budget = True
                    break
                results = submit(jobs)
                # commit in frontier order (nothing above changed the state)
                for (lo_c, _), res in zip(jobs, results, strict=True):
                    i_lo, i_hi, b_lo, b_hi, l_lo, l_hi, r_lo, r_hi, n_out = res
                    inner_lo.append(i_lo)
                    inner_hi.append(i_hi)
                    n_inner += i_lo.shape[0]
                    bnd_lo.append(b_lo)
                    bnd_hi.append(b_hi)
                    n_bnd += b_lo.shape[0]
                    if l_lo.shape[0]:
                        next_lo += [l_lo, r_lo]
                        next_hi += [l_hi, r_hi]
                    outer += n_out
                    evaluated += lo_c.shape[0]
                    pos += lo_c.shape[0]
                dt = time.perf_counter() - t0
                bar.update(
                    boxes=evaluated,
                    rate=evaluated / dt if dt > 0 else 0.0,
                    frontier=frontier_lo.shape[0] - pos + sum(a.shape[0] for a in next_lo),
                    inner=n_inner,
                    boundary=n_bnd,
                )
        except KeyboardInterrupt:
            interrupted = True

    # unprocessed boxes (rest of this level and the children already made) are boundary
    rest_lo = [frontier_lo[pos:], *next_lo]
    rest_hi = [frontier_hi[pos:], *next_hi]
    unprocessed = sum(a.shape[0] for a in rest_lo)
    empty = np.zeros((0, n))
    inner = Interval(np.concatenate([empty, *inner_lo]), np.concatenate([empty, *inner_hi]))
    boundary = Interval(
        np.concatenate([empty, *bnd_lo, *rest_lo]), np.concatenate([empty, *bnd_hi, *rest_hi])
    )
    return Paving(
        inner=inner,
        boundary=boundary,
        search_box=x0,
        target=step.target,
        eps=step.eps,
        mode=step.mode,
        evaluated=evaluated,
        outer=outer,
        unprocessed=unprocessed,
        seconds=time.perf_counter() - t0,
        interrupted=interrupted,
        budget_exhausted=budget,
        levels=levels,
    )


# ---------------------------------------------------------------------- largest inner box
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


def _grow_on_grid(
    lo: Float, hi: Float, cuts: list[Float], slo: Float, shi: Float
) -> tuple[Float, Float]:
    n = len(cuts)
    shape = tuple(len(c) - 1 for c in cuts)
    covered = np.zeros(shape, dtype=bool)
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

    a0 = [int(np.searchsorted(cuts[d], slo[d])) for d in range(n)]
    b0 = [int(np.searchsorted(cuts[d], shi[d])) for d in range(n)]
    widths = [np.diff(c) for c in cuts]
    best: tuple[float, list[int], list[int]] = (-1.0, a0, b0)
    # two growth rules from the same seed: the slab adding the most volume, and the slab
    # growing its side the least relatively (which keeps the box from running off along
    # one long arm of the union); the larger result wins
    for rule in ("gain", "thin"):
        a, b = list(a0), list(b0)
        while True:
            best_key, best_move = -np.inf, None
            side = [float(np.sum(widths[d][a[d] : b[d]])) for d in range(n)]
            for d in range(n):
                ncross = int(np.prod([b[j] - a[j] for j in range(n) if j != d]))
                cross = float(np.prod([side[j] for j in range(n) if j != d]))
                for step in (-1, 1):
                    if (step < 0 and a[d] == 0) or (step > 0 and b[d] == shape[d]):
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
            if best_move is None:
                break
            d, step = best_move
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
