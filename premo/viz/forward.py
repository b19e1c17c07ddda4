"""Figures of the forward precision analysis (thesis figs. 5.3, 5.13, 5.21).

Imported lazily by :mod:`premo.cli.analyze` only; never by the maths modules. Uses the Agg
backend and writes one figure to ``path`` (format from the suffix).
"""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt
from matplotlib.patches import Rectangle


def draw_bounds_xy(
    ax: Any,
    bounds: Any,
    points: npt.NDArray[np.float64] | None = None,
    length_unit: str = "",
) -> None:
    """Draw each configuration's position bound as a box in the XY plane over its Monte
    Carlo cloud (``points``, (N, S, 3)) and mark the nominal point."""
    lo, hi = bounds.position.lo, bounds.position.hi
    n = lo.shape[0]
    colors = plt.get_cmap("viridis")(np.linspace(0.1, 0.9, max(n, 1)))
    for i in range(n):
        if points is not None:
            ax.scatter(points[i, :, 0], points[i, :, 1], s=1.5, color=colors[i], alpha=0.35, lw=0)
        w, h = hi[i, 0] - lo[i, 0], hi[i, 1] - lo[i, 1]
        ax.add_patch(Rectangle((lo[i, 0], lo[i, 1]), w, h, fill=False, ec=colors[i], lw=1.2))
        nom = bounds.nominal[i, :2, 3]
        ax.plot(nom[0], nom[1], "+", color="k", ms=6)
    span = np.concatenate([lo[:, :2], hi[:, :2]])
    pad = 0.05 * max(float(np.ptp(span[:, 0])), float(np.ptp(span[:, 1])), 1e-12)
    ax.set_xlim(float(span[:, 0].min()) - pad, float(span[:, 0].max()) + pad)
    ax.set_ylim(float(span[:, 1].min()) - pad, float(span[:, 1].max()) + pad)
    unit = f" ({length_unit})" if length_unit else ""
    ax.set_xlabel(f"x{unit}")
    ax.set_ylabel(f"y{unit}")
    ax.set_title(
        "position bounds (boxes) over Monte Carlo samples"
        if points is not None
        else "position bounds"
    )
    ax.set_aspect("equal", adjustable="box")
    ax.grid(alpha=0.3)


def draw_sensitivity(ax: Any, sens: Any) -> None:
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
    ax.set_xlabel(f"% (first-order share of the bound; {sens.size_label} reduction)")
    ax.set_title("error sources")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(axis="x", alpha=0.3)


def plot_analysis(
    bounds: Any,
    points: npt.NDArray[np.float64] | None,
    sens: Any,
    path: str,
    units: dict[str, str] | None = None,
    title: str = "",
) -> None:
    """Write the XY bound boxes (with the Monte Carlo cloud when given) and, when ``sens``
    is given, the sensitivity bars side by side to ``path``."""
    panels = 2 if sens is not None and sens.sources else 1
    fig, axes = plt.subplots(1, panels, figsize=(6.0 * panels, 5.0), squeeze=False)
    draw_bounds_xy(axes[0, 0], bounds, points, (units or {}).get("length", ""))
    if panels == 2:
        draw_sensitivity(axes[0, 1], sens)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
