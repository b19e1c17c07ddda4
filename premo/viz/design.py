"""Figures of precision design results (matplotlib, imported lazily by the CLI)."""

from __future__ import annotations

from typing import Any

import numpy as np


def plot_resolution(result: Any, path: str) -> None:
    """Bar chart: guaranteed and sampled tolerance per configuration and joint."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tol = result.tolerance()
    up = result.sampled_tolerance()
    n, m = tol.shape
    fig, ax = plt.subplots(figsize=(max(6.0, 0.4 * n * m), 4.0))
    x = np.arange(n)
    width = 0.8 / m
    for i, j in enumerate(result.joints):
        ax.bar(x + i * width, tol[:, i], width, label=f"{j} guaranteed")
        ax.plot(x + i * width, up[:, i], "k_", markersize=10)
    ax.set_xlabel("configuration")
    ax.set_ylabel(f"tolerance [{result.unit}]")
    ax.set_title("guaranteed joint tolerances (bars) and sampled upper bounds (ticks)")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_tolerances(alloc: Any, path: str) -> None:
    """Bar chart of allocated tolerances (log scale: their units differ)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    labels = [f"{n} [{u}]" for n, u in zip(alloc.names, alloc.units, strict=True)]
    ax.bar(labels, alloc.tolerances)
    ax.set_yscale("log")
    ax.set_ylabel("guaranteed tolerance (+/-)")
    ax.set_title("allocated tolerances")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_paving(paving: Any, names: Any, path: str, points: Any = None) -> None:
    """Inner (green) and boundary (yellow) boxes of the first two unknowns (thesis figs
    6.2-6.4), with sampled solutions (black dots) when ``points`` (K, n) are given."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(figsize=(6.0, 5.0))
    i, j = 0, 1 if len(names) > 1 else 0
    for boxes, color, label in (
        (paving.boundary, "gold", "boundary"),
        (paving.inner, "seagreen", "inner"),
    ):
        rects = [
            Rectangle((lo[i], lo[j]), hi[i] - lo[i], max(hi[j] - lo[j], 1e-12))
            for lo, hi in zip(boxes.lo, boxes.hi, strict=True)
        ]
        ax.add_collection(
            PatchCollection(rects, facecolor=color, edgecolor="k", linewidth=0.1, label=label)
        )
    big = paving.largest_inner_box()
    if big is not None:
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
        ax.plot(points[:, i], points[:, j], "k.", markersize=1.0, label="sampled solutions")
    sb = paving.search_box
    ax.set_xlim(sb.lo[i], sb.hi[i])
    ax.set_ylim(sb.lo[j], sb.hi[j])
    both = (
        np.concatenate([paving.inner.lo, paving.boundary.lo])
        if (paving.n_inner + paving.n_boundary)
        else None
    )
    if both is not None and len(both):
        allhi = np.concatenate([paving.inner.hi, paving.boundary.hi])
        ax.set_xlim(both[:, i].min(), allhi[:, i].max())
        ax.set_ylim(both[:, j].min(), allhi[:, j].max())
    ax.set_xlabel(names[i])
    ax.set_ylabel(names[j])
    ax.set_title(f"paving ({paving.mode}): {paving.n_inner} inner, {paving.n_boundary} boundary")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
