"""Figures of thermal micro-actuators: deformed shapes, forces, modes, sweeps.

Displacements of micro-actuators are a few percent of their size, so shapes are drawn with
their displacements magnified (the factor is in the title); axes are in micrometres.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from premo.viz.figure import new_figure, save

__all__ = ["plot_deformed", "plot_forces", "plot_modes", "plot_sweep"]

_UM = 1e6


def _magnification(points: np.ndarray, disp: np.ndarray, share: float = 0.15) -> float:
    size = float(np.ptp(points, axis=0).max()) or 1.0
    peak = float(np.max(np.hypot(disp[:, 0], disp[:, 1]))) if disp.size else 0.0
    if peak == 0.0:
        return 1.0
    raw = share * size / peak
    if raw <= 1:
        return 1.0
    decade = 10 ** np.floor(np.log10(raw))
    return float(max(m for m in (1, 2, 5) if m * decade <= raw) * decade)


def _segments(points: np.ndarray, elements: np.ndarray) -> Any:
    """Element end points in um, shape (m, 2, 2), as LineCollection takes them."""
    return np.stack([points[elements[:, 0]], points[elements[:, 1]]], axis=1) * _UM


def plot_deformed(result: Any, path: str | None = None) -> Figure:
    """The deformed frame (coloured by temperature rise) over the undeformed one (grey).

    Parameters
    ----------
    result : premo.actuator.statics.StaticResult
    path : str, optional
        Write the figure here.
    """
    mesh = result.model.mesh
    n = len(mesh.points)
    disp = result.u.reshape(n, 3)[:, :2]
    mag = _magnification(mesh.points, disp)
    fig = new_figure(8.0, 5.0)
    ax = fig.add_subplot()
    ax.add_collection(
        LineCollection(_segments(mesh.points, mesh.elements), colors="0.75", linewidths=1.0)
    )
    rises = result.model.heat.element_rises
    lc = LineCollection(
        _segments(mesh.points + mag * disp, mesh.elements), cmap="inferno", linewidths=2.0
    )
    lc.set_array(rises)
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, label="temperature rise (K)")
    for a in result.model.netlist.anchors:
        x, y = mesh.points[mesh.node_index[a]] * _UM
        ax.plot(x, y, "s", color="0.3", markersize=6)
    ax.autoscale()
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    title = result.model.netlist.name
    ax.set_title(f"{title}: deformed (displacements x{mag:g}) over undeformed")
    return save(fig, path)


def plot_forces(model: Any, force: Any, path: str | None = None, points: int = 11) -> Figure:
    """Heating and cooling force (and free deflection) versus the hottest rise, as in thesis
    fig. 7.11b.

    Parameters
    ----------
    model : premo.actuator.statics.FrameModel
    force : premo.actuator.forces.ForceResult
        At the model's temperatures (the curve runs from 0 to them).
    """
    from premo.actuator.forces import forces, scaled_model

    peak = float(np.max(np.abs(model.heat.element_rises)))
    rises = np.linspace(0.0, peak, points)
    heat, cool, free = [], [], []
    for r in rises:
        if r == 0.0:
            heat.append(0.0)
            cool.append(0.0)
            free.append(0.0)
            continue
        f = forces(
            scaled_model(model, r), force.node, force.direction, second_order=force.second_order
        )
        heat.append(f.heating_force)
        cool.append(f.cooling_force)
        free.append(f.free_deflection)
    fig = new_figure(7.0, 4.5)
    ax = fig.add_subplot()
    ax.plot(rises, np.asarray(heat) * _UM, "o-", label="heating force")
    ax.plot(rises, np.asarray(cool) * _UM, "s--", label="cooling force")
    ax.set_xlabel("hottest temperature rise (K)")
    ax.set_ylabel("force (uN)")
    twin = ax.twinx()
    twin.plot(rises, np.asarray(free) * _UM, ":", color="0.4", label="free deflection")
    twin.set_ylabel("free deflection (um)")
    ax.legend(loc="upper left")
    ax.set_title(f"{model.netlist.name}: forces at {force.node}")
    return save(fig, path)


def plot_modes(modes: Any, path: str | None = None) -> Figure:
    """Every mode shape over the undeformed frame, one panel each."""
    mesh = modes.model.mesh
    count = len(modes.frequencies)
    cols = min(3, count)
    rows = int(np.ceil(count / cols))
    fig = new_figure(4.0 * cols, 3.2 * rows)
    trans = modes.translations()
    size = float(np.ptp(mesh.points, axis=0).max())
    for k in range(count):
        ax = fig.add_subplot(rows, cols, k + 1)
        shape = trans[k] / max(float(np.max(np.hypot(trans[k][:, 0], trans[k][:, 1]))), 1e-300)
        ax.add_collection(
            LineCollection(_segments(mesh.points, mesh.elements), colors="0.8", linewidths=1.0)
        )
        ax.add_collection(
            LineCollection(
                _segments(mesh.points + 0.15 * size * shape, mesh.elements),
                colors="C0",
                linewidths=1.8,
            )
        )
        ax.autoscale()
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"mode {k + 1}: {modes.frequencies[k]:,.0f} Hz", fontsize=10)
        ax.set_xlabel("x (um)", fontsize=8)
        ax.tick_params(labelsize=7)
    return save(fig, path)


_SCALES = {
    "m": (1e6, "um"),
    "N": (1e6, "uN"),
    "N/m": (1.0, "N/m"),
    "Hz": (1e-3, "kHz"),
    "K": (1.0, "K"),
    "": (1.0, ""),
}


def plot_sweep(result: Any, path: str | None = None) -> Figure:
    """Each sweep output versus the parameter, one panel per output, with units."""
    count = len(result.outputs)
    fig = new_figure(7.0, 3.0 * count)
    xlabel = result.parameter + (f" ({result.unit})" if result.unit else "")
    for k, (name, unit) in enumerate(zip(result.outputs, result.units, strict=True)):
        ax = fig.add_subplot(count, 1, k + 1)
        scale, label = _SCALES.get(unit, (1.0, unit))
        ax.plot(result.values, result.table[k] * scale, "o-", markersize=3)
        ax.set_ylabel(f"{name}" + (f" ({label})" if label else ""))
        ax.grid(True, alpha=0.3)
        ax.set_xlabel(xlabel)
    return save(fig, path)
