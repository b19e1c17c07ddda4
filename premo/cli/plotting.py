"""The command line's choice of matplotlib backend.

The library's figure modules (:mod:`premo.viz`) never choose a backend, so they work inside
notebooks and GUI programs; the command line only writes files, so it asks for the
non-interactive Agg backend before the first figure module is imported.
"""

from __future__ import annotations


def use_backend() -> None:
    """Select matplotlib's file-only Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
