"""Figures of precision design results (imported lazily by :mod:`premo.cli.design`).

* :func:`plot_resolution`: a heat map of the guaranteed joint tolerance, configuration
  against joint, each cell labelled with the tolerance and the encoder counts per revolution,
  beside the ratio guaranteed / sampled bound per configuration;
* :func:`plot_tolerances`: the allocated tolerances;
* :func:`plot_paving`: a SIVIA paving zoomed to the solution set, with the unknowns' units on
  the axes; one unknown is drawn as intervals on a line.

Every function returns its :class:`matplotlib.figure.Figure` and writes it to ``path`` when
one is given.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from premo.viz.figure import new_figure, save
from premo.viz.scale import angle_unit, length_unit, pretty

#: configurations beyond which the heat map cells carry no text (too small to read)
ANNOTATE_ROWS = 60
#: sampled solutions drawn over a paving (more hide the boxes)
PLOT_SAMPLES = 20_000

Array = npt.NDArray[np.float64]


# ----------------------------------------------------------------------------- resolution
def _config_label(result: Any, k: int) -> str:
    cfg = result.configs
    if hasattr(cfg, "lo"):
        return ", ".join(
            f"{a:.3g}" if a == b else f"[{a:.3g}, {b:.3g}]"
            for a, b in zip(cfg.lo[k], cfg.hi[k], strict=True)
        )
    return ", ".join(f"{v:.3g}" for v in np.asarray(cfg)[k])


def _column_units(result: Any, model_units: dict[str, str] | None) -> list[tuple[float, str]]:
    """Display factor and unit of each joint's tolerance column."""
    tol = result.tolerance()
    angular = np.asarray(result.angular, dtype=bool)
    units = model_units or {}
    out: list[tuple[float, str] | None] = []
    for i in range(tol.shape[1]):
        finite = tol[:, i][np.isfinite(tol[:, i]) & (tol[:, i] > 0)]
        if not finite.size:
            out.append(None)  # unconstrained or infeasible throughout: no unit to pick
            continue
        size = float(np.median(finite))
        if angular[i]:
            out.append(angle_unit(size, units.get("angle", result.unit)))
        else:
            out.append(length_unit(size, units.get("length", result.unit)))
    # a column without numbers takes the unit of a column of its kind that has them
    for i, entry in enumerate(out):
        if entry is None:
            peers = [
                e for e, a in zip(out, angular, strict=True) if e is not None and a == angular[i]
            ]
            fallback = (1.0, units.get("angle" if angular[i] else "length", result.unit))
            out[i] = peers[0] if peers else fallback
    return [e for e in out if e is not None]


def _cell_text(value: float, counts: float, angular: bool) -> str:
    if np.isinf(value):
        return "any"
    if not value > 0:
        return "none"
    text = f"{value:.3g}"
    if angular and np.isfinite(counts):
        text += f"\n{int(counts)} c/rev"
    return text


def draw_tolerance_map(ax: Axes, result: Any, model_units: dict[str, str] | None) -> Any:
    """The heat map of guaranteed tolerances (rows: configurations, columns: joints);
    returns the image for a colour bar."""
    tol = result.tolerance()
    counts = result.counts_per_revolution()
    n, m = tol.shape
    columns = _column_units(result, model_units)
    shown = tol * np.array([f for f, _ in columns])[None, :]
    same_unit = len({u for _, u in columns}) == 1
    finite = np.isfinite(shown) & (shown > 0)
    colour = np.where(finite, shown, np.nan)
    if not same_unit:
        # columns in different units: colour by the share of each column's largest value
        peak = np.nanmax(np.where(finite, shown, -np.inf), axis=0)
        colour = colour / np.where(peak > 0, peak, 1.0)[None, :]
    image = ax.imshow(
        np.ma.masked_invalid(colour),
        aspect="auto",
        cmap=colormaps["viridis"].with_extremes(bad="0.85"),
        interpolation="nearest",
        extent=(-0.5, m - 0.5, n - 0.5, -0.5),
    )
    if n <= ANNOTATE_ROWS:
        low, high = (
            np.nanmin(colour) if finite.any() else 0.0,
            np.nanmax(colour) if finite.any() else 1.0,
        )
        for k in range(n):
            for i in range(m):
                c = colour[k, i]
                dark = np.isfinite(c) and c < low + 0.55 * (high - low)
                ax.text(
                    i,
                    k,
                    _cell_text(shown[k, i], counts[k, i], bool(result.angular[i])),
                    ha="center",
                    va="center",
                    fontsize=6.5 if n > 20 else 8,
                    color="white" if dark else "black",
                    linespacing=0.95,
                )
    ax.set_xticks(
        range(m), [f"{j}\n[{pretty(u)}]" for j, (_, u) in zip(result.joints, columns, strict=True)]
    )
    step = max(1, n // 40)
    rows = list(range(0, n, step))
    ax.set_yticks(rows, [f"{k + 1}: {_config_label(result, k)}" for k in rows], fontsize=7)
    ax.set_ylabel("no.: configuration (model units)", fontsize=8)
    ax.set_xlim(-0.5, m - 0.5)
    ax.set_ylim(n - 0.5, -0.5)
    ax.tick_params(axis="x", labelsize=8, top=True, labeltop=True, bottom=False, labelbottom=False)
    return image, same_unit, columns


def draw_ratio(ax: Axes, result: Any) -> None:
    """Guaranteed / sampled tolerance per configuration (1 = the guarantee is exact)."""
    n = len(result.scale)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.asarray(result.scale, dtype=float) / np.asarray(
            result.sampled_upper, dtype=float
        )
    ok = np.isfinite(ratio) & (ratio > 0)
    y = np.arange(n)
    ax.plot(ratio[ok], y[ok], "o", color="tab:blue", ms=3)
    low = float(np.min(ratio[ok])) if ok.any() else 0.9
    span = max(1.0 - low, 1e-4)
    ax.set_xlim(max(0.0, low - 0.15 * span), 1.0 + 0.15 * span)
    ax.axvline(1.0, color="k", lw=0.6)
    ax.set_ylim(n - 0.5, -0.5)
    ax.set_yticks([])
    ax.ticklabel_format(axis="x", useOffset=False)
    ax.xaxis.set_major_locator(MaxNLocator(3))
    ax.set_title("guaranteed / sampled\nbound (1: exact)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(axis="x", alpha=0.3)


def plot_resolution(
    result: Any, path: str | None = None, units: dict[str, str] | None = None, title: str = ""
) -> Figure:
    """Heat map of the guaranteed joint tolerances (configuration x joint) with the encoder
    counts per revolution, and the guarantee's ratio to the sampled bound."""
    n, m = result.tolerance().shape
    row = 0.34 if n <= ANNOTATE_ROWS else max(0.08, 16.0 / n)
    fig = new_figure(4.2 + 1.25 * m + 2.2, 1.9 + row * n)
    heat, side = fig.subplots(1, 2, width_ratios=[1.25 * m + 2.6, 1.6], sharey=False)
    image, same_unit, columns = draw_tolerance_map(heat, result, units)
    draw_ratio(side, result)
    bar = fig.colorbar(image, ax=side, location="right", fraction=0.25, pad=0.05)
    bar.set_label(
        f"guaranteed tolerance ± [{pretty(columns[0][1])}]"
        if same_unit
        else "tolerance / column maximum",
        fontsize=8,
    )
    bar.ax.tick_params(labelsize=7)
    acc = f" ± {result.accuracy:g} {(units or {}).get('length', '')}".rstrip()
    fig.suptitle(
        (f"{title}: " if title else "") + f"joint tolerances that guarantee{acc} on each axis",
        fontsize=10,
    )
    return save(fig, path)


# ----------------------------------------------------------------------------- tolerances
def plot_tolerances(alloc: Any, path: str | None = None) -> Figure:
    """Bar chart of allocated tolerances (log scale: their units differ)."""
    fig = new_figure(6.0, 4.0)
    ax = fig.subplots()
    labels = [f"{n} [{pretty(u)}]" for n, u in zip(alloc.names, alloc.units, strict=True)]
    ax.bar(labels, alloc.tolerances)
    ax.set_yscale("log")
    ax.set_ylabel("guaranteed tolerance (±)")
    ax.set_title("allocated tolerances")
    return save(fig, path)


# ----------------------------------------------------------------------------- pavings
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
