"""Figures of the forward precision analysis (thesis figs. 5.3, 5.13, 5.21).

Imported lazily by :mod:`premo.cli.analyze` only. :func:`plot_analysis` draws

* the workspace overview: the nominal positions (numbered configurations) with their
  bound boxes in the XY plane, in the model's length unit;
* the error ranking (thesis fig. 5.13) beside it, when a sensitivity result is given;
* below, one small multiple per configuration: the position bound *relative to the nominal
  position*, in the unit that makes it readable (um for a micrometre box of a model in mm),
  in the XY and XZ projections, over the Monte Carlo cloud. Both projections of one
  configuration share their limits, so a flat axis (a planar stage) shows as a line.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from premo.viz.figure import new_figure, save
from premo.viz.scale import length_unit, pretty

#: configurations drawn as small multiples (the rest are named in the figure)
MAX_MULTIPLES = 27
#: small multiples per row
COLUMNS = 9
#: side of one small multiple, inches
PANEL = 2.05
#: margin around the largest error in a small multiple
MARGIN = 1.15
#: an error box narrower than this fraction of the positions is only outward rounding
ROUNDING_LEVEL = 1e-12

Array = npt.NDArray[np.float64]


def _relative_errors(bounds: Any) -> tuple[Array, Array, Array]:
    """Nominal positions (N, 3) and the bound relative to them, lo and hi (N, 3)."""
    nominal = np.asarray(bounds.nominal[:, :3, 3], dtype=float)
    lo = np.asarray(bounds.position.lo, dtype=float) - nominal
    hi = np.asarray(bounds.position.hi, dtype=float) - nominal
    return nominal, lo, hi


def draw_overview(ax: Axes, bounds: Any, length: str = "") -> None:
    """Nominal XY positions, numbered from 1, with their bound boxes (model length unit)."""
    nominal, lo, hi = _relative_errors(bounds)
    plo, phi = nominal + lo, nominal + hi
    for i in range(nominal.shape[0]):
        ax.add_patch(
            Rectangle(
                (plo[i, 0], plo[i, 1]),
                phi[i, 0] - plo[i, 0],
                phi[i, 1] - plo[i, 1],
                fill=False,
                ec="tab:red",
                lw=0.8,
            )
        )
        ax.annotate(
            str(i + 1),
            (float(nominal[i, 0]), float(nominal[i, 1])),
            xytext=(3, 3),
            textcoords="offset points",
            fontsize=7,
        )
    ax.plot(nominal[:, 0], nominal[:, 1], "k+", ms=6, label="nominal")
    span = np.concatenate([plo[:, :2], phi[:, :2]])
    low, high = span.min(axis=0), span.max(axis=0)
    centre = 0.5 * (low + high)
    reach = float(np.max(np.abs(span))) if span.size else 1.0
    # square limits, so that the equal aspect needs no change of limits
    half = 0.53 * max(float(np.max(high - low)), 0.05 * reach, 1e-9)
    ax.set_xlim(float(centre[0]) - half, float(centre[0]) + half)
    ax.set_ylim(float(centre[1]) - half, float(centre[1]) + half)
    unit = f" [{pretty(length)}]" if length else ""
    ax.set_xlabel(f"x{unit}")
    ax.set_ylabel(f"y{unit}")
    ax.set_aspect("equal", adjustable="box")
    ax.set_title("workspace: nominal positions (numbered configurations)", fontsize=10)
    ax.grid(alpha=0.3)


def draw_error_panel(
    ax: Axes,
    axes: tuple[int, int],
    lo: Array,
    hi: Array,
    cloud: Array | None,
    half: float,
) -> None:
    """One projection of one configuration's error box (already scaled and relative to the
    nominal position), over its Monte Carlo cloud; limits ``[-half, half]`` both ways."""
    i, j = axes
    if cloud is not None and len(cloud):
        ax.scatter(
            cloud[:, i], cloud[:, j], s=0.6, color="tab:blue", alpha=0.35, lw=0, rasterized=True
        )
    ax.add_patch(
        Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False, ec="tab:red", lw=1.1)
    )
    ax.plot([0.0], [0.0], "k+", ms=5)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal", adjustable="box")
    ax.tick_params(labelsize=6, length=2, pad=1)
    ax.xaxis.set_major_locator(MaxNLocator(4))
    ax.yaxis.set_major_locator(MaxNLocator(5))
    ax.grid(alpha=0.25, lw=0.5)


def _panel_half(lo: Array, hi: Array) -> float:
    """Half side of the square limits that hold the box with a margin (1 if it is a point)."""
    reach = float(max(np.max(np.abs(lo)), np.max(np.abs(hi))))
    return MARGIN * reach if reach > 0 else 1.0


def draw_error_grid(
    fig: Any,
    bounds: Any,
    points: Array | None,
    length: str,
) -> str:
    """Fill the (sub)figure ``fig`` with the per-configuration error panels; return the
    display unit."""
    nominal, lo, hi = _relative_errors(bounds)
    n = min(nominal.shape[0], MAX_MULTIPLES)
    largest = float(max(np.max(np.abs(lo[:n])), np.max(np.abs(hi[:n])))) if n else 0.0
    factor, label = length_unit(largest, length)
    shown = pretty(label)
    cols = min(n, COLUMNS)
    bands = -(-n // cols)
    grid = fig.subplots(2 * bands, cols, squeeze=False)
    for cfg in range(bands * cols):
        band, col = divmod(cfg, cols)
        for xz in (False, True):
            ax = grid[2 * band + int(xz), col]
            if cfg >= n:
                ax.set_visible(False)
                continue
            rel_lo, rel_hi = lo[cfg] * factor, hi[cfg] * factor
            cloud = None
            if points is not None:
                cloud = (np.asarray(points[cfg], dtype=float) - nominal[cfg]) * factor
            half = _panel_half(rel_lo, rel_hi)
            draw_error_panel(ax, (0, 2) if xz else (0, 1), rel_lo, rel_hi, cloud, half)
            ax.set_ylabel(f"Δ{'z' if xz else 'y'} [{shown}]", fontsize=7, labelpad=1)
            if xz:
                ax.set_xlabel(f"Δx [{shown}]", fontsize=7, labelpad=1)
            else:
                ax.set_title(f"config {cfg + 1}", fontsize=8, pad=2)
    return label


def draw_sensitivity(ax: Axes, sens: Any) -> None:
    """Grouped horizontal bars per error source, in rank order (top = dominant): its share
    of the summed first-order contributions, and the bound-size reduction from splitting
    it alone (thesis fig. 5.13)."""
    sources = list(sens.sources)[::-1]
    names = [s.name for s in sources]
    fo = np.array([s.mean_first_order for s in sources], dtype=float)
    total = float(np.nansum(fo))
    share = 100.0 * fo / total if total > 0 else np.zeros_like(fo)
    red = [100.0 * s.mean_reduction for s in sources]
    y = np.arange(len(names))
    ax.barh(y + 0.2, share, height=0.4, color="tab:blue", label="first-order share")
    ax.barh(y - 0.2, red, height=0.4, color="tab:orange", label=f"reduction, split in {sens.k}")
    ax.set_yticks(y, names, fontsize=8)
    ax.set_xlim(0.0, 105.0)
    ax.set_xlabel(f"% (first-order share of the bound; {sens.size_label} reduction)")
    ax.set_title("error sources", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(axis="x", alpha=0.3)


def plot_analysis(
    bounds: Any,
    points: Array | None,
    sens: Any,
    path: str | None = None,
    units: dict[str, str] | None = None,
    title: str = "",
) -> Figure:
    """The analysis figure: workspace overview, error ranking (when ``sens`` has sources)
    and the per-configuration error boxes over the Monte Carlo cloud (``points``, (N, S, 3),
    model units, or ``None``). Written to ``path`` when given; returned."""
    length = (units or {}).get("length", "")
    n = min(int(bounds.position.lo.shape[0]), MAX_MULTIPLES)
    cols = max(min(n, COLUMNS), 1)
    bands = -(-n // cols) if n else 0
    top_h = 4.2
    width = max(cols * PANEL, 11.0 if sens is not None and sens.sources else 6.0)
    fig = new_figure(width, top_h + 2 * bands * PANEL + 0.6)
    top, bottom = fig.subfigures(2, 1, height_ratios=[top_h, max(2 * bands * PANEL, 0.1)])  # type: ignore[misc]
    with_sens = sens is not None and bool(sens.sources)
    over = top.subplots(1, 2 if with_sens else 1, squeeze=False)
    draw_overview(over[0, 0], bounds, length)
    if with_sens:
        draw_sensitivity(over[0, 1], sens)
    if n:
        label = draw_error_grid(bottom, bounds, points, length)
        total = int(bounds.position.lo.shape[0])
        note = f" (first {n} of {total})" if total > n else ""
        cloud = " over the Monte Carlo samples" if points is not None else ""
        nominal, lo, hi = _relative_errors(bounds)
        reach = float(max(np.max(np.abs(lo)), np.max(np.abs(hi))))
        if reach <= ROUNDING_LEVEL * max(float(np.max(np.abs(nominal))), 1.0):
            note += "\nwidths at rounding level: the model has no tolerances"
        bottom.suptitle(
            f"error box relative to the nominal position [{pretty(label)}]{cloud}\n"
            f"XY (upper) and XZ (lower) per configuration{note}",
            fontsize=9,
        )
    if title:
        fig.suptitle(title, fontsize=11)
    return save(fig, path)
