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

from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from premo.viz.figure import new_figure, save
from premo.viz.paving import plot_paving, solution_regions
from premo.viz.scale import angle_unit, length_unit, pretty

__all__ = ["plot_paving", "plot_resolution", "plot_tolerances", "solution_regions"]

#: configurations beyond which the heat map cells carry no text (too small to read)
ANNOTATE_ROWS = 60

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
