"""Figure objects without pyplot: no global state, no backend chosen at import.

The viz functions build :class:`matplotlib.figure.Figure` objects directly, return them (the
tests inspect axes limits and sizes) and save them when given a path; the file format comes
from the suffix. The command line picks the backend (:func:`premo.cli.plotting.use_backend`).
"""

from __future__ import annotations

from matplotlib.figure import Figure

#: dots per inch of every figure premo writes
DPI = 100
#: the widest and tallest figure premo writes, pixels
MAX_PIXELS = 2000


def new_figure(width: float, height: float) -> Figure:
    """A constrained-layout figure of ``width`` x ``height`` inches, at most
    :data:`MAX_PIXELS` either way."""
    limit = MAX_PIXELS / DPI
    return Figure(figsize=(min(width, limit), min(height, limit)), dpi=DPI, layout="constrained")


def save(fig: Figure, path: str | None) -> Figure:
    """Write ``fig`` to ``path`` (when given) at :data:`DPI` and return it."""
    if path:
        fig.savefig(path, dpi=DPI)
    return fig
