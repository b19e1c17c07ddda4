"""The precision map of ``premo analyze --grid``: the guaranteed error bound as a heat map
over the configuration grid and over the nominal tool positions, the region where the
required accuracy is guaranteed marked."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from premo.analysis.grid import PrecisionMap
from premo.viz import scale
from premo.viz.figure import new_figure, save

__all__ = ["AXES", "plot_precision_map"]

#: the workspace axes a map may be drawn over
AXES = ("xy", "xz", "yz")


def _scale(pmap: PrecisionMap, length_unit: str) -> tuple[float, str]:
    """Factor and label of the bound's display unit."""
    largest = float(np.max(pmap.bound))
    if pmap.quantity == "orientation":
        return scale.angle_unit(largest, "rad")
    return scale.length_unit(largest, length_unit)


def plot_precision_map(
    pmap: PrecisionMap,
    units: dict[str, str],
    axes: str = "xy",
    title: str = "",
    path: str | None = None,
) -> Figure:
    """Left: the bound over the configuration grid (two swept joints), with the accuracy
    contour; right: the bound at the nominal tool positions over the plane ``axes``, the
    configurations where the accuracy is guaranteed circled."""
    length = units["length"]
    factor, unit = _scale(pmap, length)
    unit = scale.pretty(unit)
    value = pmap.bound * factor
    label = (
        f"guaranteed {'position' if pmap.quantity == 'position' else 'orientation'} error "
        f"bound ({unit})"
    )
    two = len(pmap.axes) == 2
    fig = new_figure(12.0 if two else 6.5, 5.0)
    grid_ax, work_ax = fig.subplots(1, 2) if two else (None, fig.subplots(1, 1))
    lo, hi = float(value.min()), float(value.max())
    if grid_ax is not None:
        _grid_panel(fig, grid_ax, pmap, units, value, factor, unit, label)
    i, j = ("xyz".index(axes[0]), "xyz".index(axes[1]))
    dots = work_ax.scatter(
        pmap.nominal[:, i], pmap.nominal[:, j], c=value, s=8, vmin=lo, vmax=hi, cmap="viridis"
    )
    good = pmap.guaranteed
    if pmap.accuracy is not None and good.any():
        work_ax.scatter(
            pmap.nominal[good, i],
            pmap.nominal[good, j],
            s=30,
            facecolors="none",
            edgecolors="tab:red",
            linewidths=0.8,
            label=f"accuracy {pmap.accuracy * factor:.4g} {unit} guaranteed",
        )
        work_ax.legend(loc="best")
    work_ax.set_xlabel(f"{axes[0]} ({length})")
    work_ax.set_ylabel(f"{axes[1]} ({length})")
    work_ax.set_aspect("equal", adjustable="datalim")
    work_ax.set_title("nominal tool positions" + _accuracy_note(pmap, factor, unit))
    if not two:
        fig.colorbar(dots, ax=work_ax, label=label)
    fig.suptitle(title)
    return save(fig, path)


def _grid_panel(
    fig: Figure,
    ax: Any,
    pmap: PrecisionMap,
    units: dict[str, str],
    value: np.ndarray,
    factor: float,
    unit: str,
    label: str,
) -> None:
    """The bound over the grid of the two swept joints, with the accuracy contour."""
    a, b = pmap.axes
    lo, hi = float(value.min()), float(value.max())
    grid = value.reshape(pmap.shape).T
    image = ax.pcolormesh(a.values(), b.values(), grid, shading="nearest", vmin=lo, vmax=hi)
    if pmap.accuracy is not None and a.n > 1 and b.n > 1:
        level = pmap.accuracy * factor
        if lo < level < hi:
            ax.contour(a.values(), b.values(), grid, [level], colors="white")
    ax.set_xlabel(f"{a.name} ({_joint_unit(pmap, a.name, units)})")
    ax.set_ylabel(f"{b.name} ({_joint_unit(pmap, b.name, units)})")
    ax.set_title("configurations" + _accuracy_note(pmap, factor, unit))
    fig.colorbar(image, ax=ax, label=label)


def _joint_unit(pmap: PrecisionMap, name: str, units: dict[str, str]) -> str:
    return units.get(f"joint:{name}", units["angle"])


def _accuracy_note(pmap: PrecisionMap, factor: float, unit: str) -> str:
    if pmap.accuracy is None:
        return ""
    good = int(pmap.guaranteed.sum())
    return f" ({good} of {pmap.bound.size} within {pmap.accuracy * factor:.4g} {unit})"
