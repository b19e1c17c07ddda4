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
