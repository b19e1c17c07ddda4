"""Figures of a calibration: the contracted intervals against the priors, and the 2-D
pavings of chosen parameter pairs with the least-squares estimate and its 3 sigma box."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from premo.viz.figure import new_figure, save
from premo.viz.scale import pretty

__all__ = ["plot_calibration"]


def _label(name: str, unit: str) -> str:
    return f"{name} [{pretty(unit)}]" if unit and unit != "1" else f"{name} [1]"


def _ratios(ax: Any, result: Any) -> None:
    ratio = result.shrink() if result.consistent else np.ones(len(result.names))
    y = np.arange(len(result.names))
    ax.barh(y, ratio, color="steelblue")
    ax.set_yticks(y, result.names, fontsize=7)
    # ratios span decades (a determined parameter shrinks 100-fold, an unseen one not at all)
    ax.set_xscale("log")
    low = float(np.min(ratio[ratio > 0])) if np.any(ratio > 0) else 1e-3
    ax.set_xlim(min(low, 0.1) / 2, 1.5)
    ax.invert_yaxis()
    ax.set_xlabel("contracted width / prior width [1]")
    state = "consistent" if result.consistent else "inconsistent"
    ax.set_title(f"{len(result.rows)} measurements, {state}")


def _pair(ax: Any, result: Any, paving: Any, names: tuple[str, str], ls: Any) -> None:
    i, j = (result.names.index(n) for n in names)
    for lo, hi in zip(paving.boundary.lo, paving.boundary.hi, strict=True):
        ax.add_patch(
            Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], fc="gold", ec="k", lw=0.2)
        )
    box = result.box
    ax.add_patch(
        Rectangle(
            (box.lo[i], box.lo[j]),
            box.hi[i] - box.lo[i],
            box.hi[j] - box.lo[j],
            fill=False,
            ec="tab:blue",
            lw=1.2,
            label="contracted box",
        )
    )
    if ls is not None:
        est = ls.estimate
        ax.plot(est[i], est[j], "r+", ms=10, label="least squares")
        lo3, hi3 = ls.box3()
        if np.all(np.isfinite([lo3[i], hi3[i], lo3[j], hi3[j]])):
            ax.add_patch(
                Rectangle(
                    (lo3[i], lo3[j]),
                    hi3[i] - lo3[i],
                    hi3[j] - lo3[j],
                    fill=False,
                    ec="r",
                    ls="--",
                    label="least squares 3 sigma",
                )
            )
    pad_x = 0.05 * float(box.hi[i] - box.lo[i])
    pad_y = 0.05 * float(box.hi[j] - box.lo[j])
    ax.set_xlim(float(box.lo[i]) - pad_x, float(box.hi[i]) + pad_x)
    ax.set_ylim(float(box.lo[j]) - pad_y, float(box.hi[j]) + pad_y)
    ax.ticklabel_format(useOffset=False)
    ax.tick_params(axis="x", labelrotation=30)
    ax.set_xlabel(_label(names[0], result.units[i]))
    ax.set_ylabel(_label(names[1], result.units[j]))
    ax.set_title("not excluded by the measurements (gold)", fontsize=9)
    ax.legend(fontsize=7, loc="best")


def plot_calibration(
    result: Any,
    pavings: Sequence[tuple[tuple[str, str], Any]] = (),
    ls: Any = None,
    path: str | None = None,
) -> Figure:
    """The width ratios of every free parameter, and one panel per paved pair (zoomed to
    the pair's contracted box)."""
    n = 1 + len(pavings)
    fig = new_figure(4.5 * n, 4.5)
    axes = fig.subplots(1, n, squeeze=False)[0]
    _ratios(axes[0], result)
    for ax, (names, paving) in zip(axes[1:], pavings, strict=True):
        _pair(ax, result, paving, names, ls)
    return save(fig, path)
