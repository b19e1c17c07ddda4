"""Figure of a task check: per step, the guaranteed error box against the capture region,
with the Monte Carlo cloud (lateral errors, and the tilts)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from premo.design.taskcheck import StepCheck, TaskCheck
from premo.viz.figure import new_figure, save
from premo.viz.scale import PRETTY

__all__ = ["plot_task"]


def _panel(ax: Axes, check: StepCheck, axes: tuple[int, int], scale: float, unit: str) -> None:
    """One plane of one step: the capture region, the error box, the samples."""
    i, j = axes
    e, cap = check.errors, check.capture
    mc = check.samples[:, [i, j]] * scale
    ax.plot(mc[:, 0], mc[:, 1], ".", ms=1.5, color="tab:gray", alpha=0.5, label="Monte Carlo")
    lo, hi = e.lo[[i, j]] * scale, e.hi[[i, j]] * scale
    box = Rectangle(
        tuple(lo), *(hi - lo), fill=False, color="tab:blue", lw=1.5, label="guaranteed, open loop"
    )
    ax.add_patch(box)
    reach = np.abs(np.concatenate([lo, hi, mc.min(0), mc.max(0)])).max()
    mode = check.mode
    if mode is not None and mode.mode in ("calibrated", "closed-loop"):
        m_lo, m_hi = mode.errors.lo[[i, j]] * scale, mode.errors.hi[[i, j]] * scale
        ax.add_patch(
            Rectangle(
                tuple(m_lo),
                *(m_hi - m_lo),
                fill=False,
                color="tab:red",
                lw=1.5,
                label=f"guaranteed, {mode.mode}",
            )
        )
    if cap is not None and cap.radius is not None and axes == (0, 1):
        r = check.bound.radius * scale
        ax.add_patch(Circle((0, 0), r, fill=False, color="tab:blue", ls=":", label="radius bound"))
    if cap is not None:
        half = cap.half[[i, j]] * scale
        if np.all(np.isfinite(half)):
            ax.add_patch(
                Rectangle(
                    tuple(-half),
                    *(2 * half),
                    fill=False,
                    color="tab:green",
                    ls="--",
                    lw=1.5,
                    label="capture",
                )
            )
            reach = max(reach, float(half.max()))
        if cap.radius is not None and axes == (0, 1):
            r = cap.radius * scale
            ax.add_patch(Circle((0, 0), r, fill=False, color="tab:green", ls="--", label="capture"))
            reach = max(reach, r)
    lim = 1.15 * reach if reach > 0 else 1.0
    names = ("x", "y", "z", "about x", "about y", "about z")
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[i]} error ({unit})")
    ax.set_ylabel(f"{names[j]} error ({unit})")


def plot_task(result: TaskCheck, path: str | None = None) -> Figure:
    """Per step (columns): lateral error (top) and tilt (bottom); the guaranteed open-loop
    box (blue; a vacuum tip's radius bound dotted), the box of the mode needed where that
    is calibrated or closed loop (red), the capture region (green, dashed) and the Monte
    Carlo samples (grey, open loop)."""
    steps = result.steps
    length = result.task.units["length"]
    # lengths in micrometres when the model is in mm or m: the errors are microns
    factor, unit = {"mm": (1e3, "um"), "m": (1e6, "um")}.get(length, (1.0, length))
    fig = new_figure(3.2 * len(steps), 6.4)
    grid = fig.subplots(2, len(steps), squeeze=False)
    for k, check in enumerate(steps):
        top, bottom = grid[0][k], grid[1][k]
        _panel(top, check, (0, 1), factor, PRETTY.get(unit, unit))
        _panel(bottom, check, (3, 4), 1e3, "mrad")
        mode = check.mode.mode if check.mode is not None else "move"
        yield_ = "" if check.yield_ is None else f", open-loop yield {100 * check.yield_:.1f} %"
        top.set_title(f"{check.step.name}\n{mode}{yield_}", fontsize=9)
    for k, check in enumerate(steps):
        if check.capture is not None:  # the legend where the capture region is drawn too
            grid[0][k].legend(loc="upper left", fontsize=6)
    fig.suptitle(result.task.name, fontsize=10)
    return save(fig, path)
