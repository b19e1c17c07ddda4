"""Figures of SIVIA pavings (thesis figs. 6.2-6.4), re-exported by :mod:`premo.viz.design`.

The paving is zoomed to the solution set, one panel per separate piece of it (an elbow-up and
an elbow-down solution), with the unknowns' units on the axes; a paving of one unknown is
drawn as intervals on a line. :func:`plot_paving` returns its Figure and writes it to ``path``
when one is given.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from premo.viz.figure import new_figure, save
from premo.viz.scale import pretty

#: sampled solutions drawn over a paving (more hide the boxes)
PLOT_SAMPLES = 20_000

Array = npt.NDArray[np.float64]


def _hull(paving: Any) -> tuple[Array, Array]:
    """Lower and upper corner of the inner and boundary boxes (the search box if none)."""
    los = [b.lo for b in (paving.inner, paving.boundary) if b.shape[0]]
    his = [b.hi for b in (paving.inner, paving.boundary) if b.shape[0]]
    if not los:
        return np.asarray(paving.search_box.lo, float), np.asarray(paving.search_box.hi, float)
    return np.min(np.concatenate(los), axis=0), np.max(np.concatenate(his), axis=0)


def _limits(lo: float, hi: float, outer_lo: float, outer_hi: float) -> tuple[float, float]:
    """``[lo, hi]`` with a 5 % margin, kept inside the search range where that is wider."""
    pad = 0.05 * (hi - lo) if hi > lo else max(0.05 * (outer_hi - outer_lo), 1e-12)
    return max(lo - pad, min(outer_lo, lo)), min(hi + pad, max(outer_hi, hi))


def _label(name: str, unit: str) -> str:
    return f"{name} [{pretty(unit)}]" if unit and unit != "1" else name


def _draw_intervals(ax: Axes, paving: Any, points: Array | None, unit: str, name: str) -> None:
    """One unknown: inner and boundary intervals on two lines, sampled solutions on a
    third."""
    rows = {"inner": 2.0, "boundary": 1.0}
    for boxes, colour, label in (
        (paving.inner, "seagreen", "inner"),
        (paving.boundary, "gold", "boundary"),
    ):
        for a, b in zip(boxes.lo[:, 0], boxes.hi[:, 0], strict=True):
            ax.add_patch(Rectangle((a, rows[label] - 0.3), b - a, 0.6, fc=colour, ec="k", lw=0.2))
    big = paving.largest_inner_box()
    if big is not None:
        ax.add_patch(
            Rectangle(
                (big.lo[0], 1.6),
                big.hi[0] - big.lo[0],
                0.8,
                fill=False,
                ec="red",
                lw=1.0,
                label="largest inner interval",
            )
        )
        ax.legend(fontsize="small", loc="upper right")
    ticks = [2.0, 1.0]
    names = ["inner", "boundary"]
    if points is not None and len(points):
        jitter = np.random.default_rng(0).uniform(-0.25, 0.25, len(points))
        ax.scatter(points[:, 0], jitter, s=0.5, color="k", alpha=0.3, lw=0, rasterized=True)
        ticks.append(0.0)
        names.append("sampled\nsolutions")
    ax.set_yticks(ticks, names)
    ax.set_ylim(-0.6, 3.0)
    ax.set_xlabel(_label(name, unit))
    ax.grid(axis="x", alpha=0.3)


def _within(lo: Array, hi: Array, region: tuple[Array, Array] | None) -> Any:
    """Which rows of (lo, hi) (K, 2) lie in ``region`` (all when it is None)."""
    if region is None:
        return np.ones(lo.shape[0], dtype=bool)
    return np.all((lo >= region[0]) & (hi <= region[1]), axis=1)


def _draw_boxes(
    ax: Axes,
    paving: Any,
    points: Array | None,
    axes: tuple[int, int],
    region: tuple[Array, Array] | None = None,
) -> None:
    """Two unknowns (or the first two): inner and boundary boxes with sampled solutions;
    only those within ``region`` (lo, hi) of the plane when it is given."""
    from matplotlib.collections import PatchCollection

    i, j = axes
    for boxes, colour, label in (
        (paving.boundary, "gold", "boundary"),
        (paving.inner, "seagreen", "inner"),
    ):
        keep = _within(boxes.lo[:, [i, j]], boxes.hi[:, [i, j]], region)
        if not keep.any():
            continue
        rects = [
            Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j])
            for lo, hi in zip(boxes.lo[keep], boxes.hi[keep], strict=True)
        ]
        ax.add_collection(
            PatchCollection(rects, facecolor=colour, edgecolor="k", linewidth=0.1, label=label)
        )
    big = paving.largest_inner_box()
    if big is not None and _within(big.lo[None, [i, j]], big.hi[None, [i, j]], region)[0]:
        ax.add_patch(
            Rectangle(
                (big.lo[i], big.lo[j]),
                big.hi[i] - big.lo[i],
                big.hi[j] - big.lo[j],
                fill=False,
                edgecolor="red",
                linewidth=1.0,
                label="largest inner box",
            )
        )
    if points is not None and len(points):
        points = points[_within(points[:, [i, j]], points[:, [i, j]], region)]
        ax.scatter(
            points[:, i],
            points[:, j],
            s=1.2,
            color="k",
            alpha=0.5,
            lw=0,
            rasterized=True,
            zorder=3,
            label="sampled solutions",
        )
    ax.legend(fontsize="small", loc="best", markerscale=8)
    ax.grid(alpha=0.3)


def solution_regions(
    paving: Any, axes: tuple[int, int] = (0, 1), grid: int = 96, most: int = 4
) -> list[tuple[Array, Array]]:
    """Bounding boxes (lo, hi) in the plane of ``axes`` of the separate pieces of the
    paving (inner and boundary boxes), largest piece first, at most ``most``.

    The boxes are marked on a ``grid`` x ``grid`` raster of their hull and the raster's
    connected cells (8-neighbourhood) make one piece: an elbow-up and an elbow-down solution
    get a panel each instead of two specks in one.
    """
    from scipy import ndimage

    parts = [b for b in (paving.inner, paving.boundary) if b.shape[0]]
    if not parts:
        return []
    lo = np.concatenate([b.lo[:, list(axes)] for b in parts])
    hi = np.concatenate([b.hi[:, list(axes)] for b in parts])
    hlo, hhi = lo.min(axis=0), hi.max(axis=0)
    size = np.where(hhi > hlo, hhi - hlo, 1.0)
    first = np.clip(((lo - hlo) / size * grid).astype(int), 0, grid - 1)
    last = np.clip(((hi - hlo) / size * grid).astype(int), 0, grid - 1)
    # mark each box's cell range with a 2-D difference array, then integrate
    marks = np.zeros((grid + 1, grid + 1), dtype=np.int64)
    np.add.at(marks, (first[:, 0], first[:, 1]), 1)
    np.add.at(marks, (last[:, 0] + 1, first[:, 1]), -1)
    np.add.at(marks, (first[:, 0], last[:, 1] + 1), -1)
    np.add.at(marks, (last[:, 0] + 1, last[:, 1] + 1), 1)
    occupied = np.cumsum(np.cumsum(marks, axis=0), axis=1)[:grid, :grid] > 0
    labels, count = ndimage.label(occupied, structure=np.ones((3, 3)))
    piece = labels[first[:, 0], first[:, 1]]
    regions = []
    for k in range(1, count + 1):
        mine = piece == k
        if mine.any():
            regions.append((int(mine.sum()), lo[mine].min(axis=0), hi[mine].max(axis=0)))
    regions.sort(key=lambda r: -r[0])
    return [(a, b) for _, a, b in regions[:most]]


def plot_paving(
    paving: Any,
    names: Sequence[str],
    path: str | None = None,
    points: Array | None = None,
    units: Sequence[str] | None = None,
) -> Figure:
    """Inner (green) and boundary (yellow) boxes of the first two unknowns (thesis figs.
    6.2-6.4), zoomed to the solution set (one panel per separate piece of it, at most
    four), with sampled solutions (black dots) when ``points`` (K, n) are given. ``units``
    label the axes (one per unknown); one unknown is drawn as intervals on a line."""
    n = len(names)
    units = list(units) if units is not None else [""] * n
    if points is not None and len(points) > PLOT_SAMPLES:
        points = points[np.random.default_rng(0).choice(len(points), PLOT_SAMPLES, replace=False)]
    slo, shi = np.asarray(paving.search_box.lo, float), np.asarray(paving.search_box.hi, float)
    head = f"paving ({paving.mode}): {paving.n_inner} inner, {paving.n_boundary} boundary"
    if paving.n_inner + paving.n_boundary == 0:
        head += ": no solution in the search box"
    if n == 1:
        lo, hi = _hull(paving)
        fig = new_figure(7.0, 3.0)
        ax = fig.subplots()
        _draw_intervals(ax, paving, points, units[0], names[0])
        ax.set_xlim(*_limits(float(lo[0]), float(hi[0]), float(slo[0]), float(shi[0])))
        ax.set_xlabel(_label(names[0], units[0]))
        ax.set_title(head, fontsize=10)
        return save(fig, path)
    regions = solution_regions(paving) or [(slo[:2], shi[:2])]
    k = len(regions)
    fig = new_figure(6.5 if k == 1 else 4.6 * k, 5.5 if k == 1 else 4.8)
    panels = fig.subplots(1, k, squeeze=False)[0]
    for ax, (lo, hi) in zip(panels, regions, strict=True):
        _draw_boxes(ax, paving, points, (0, 1), (lo, hi) if k > 1 else None)
        ax.set_xlim(*_limits(float(lo[0]), float(hi[0]), float(slo[0]), float(shi[0])))
        ax.set_ylim(*_limits(float(lo[1]), float(hi[1]), float(slo[1]), float(shi[1])))
        ax.set_xlabel(_label(names[0], units[0]))
        ax.set_ylabel(_label(names[1], units[1]))
    if k > 1:
        head += f"; {k} separate pieces, one panel each"
    if n > 2:
        head += f"\nprojection onto ({names[0]}, {names[1]}) of {n} unknowns"
    fig.suptitle(head, fontsize=10)
    return save(fig, path)
