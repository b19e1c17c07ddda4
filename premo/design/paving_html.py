"""Notebook form (``_repr_html_``) of a :class:`premo.design.paving.Paving`: its counts and
volumes, and an inline SVG of its boxes projected on the first two unknowns (inner boxes
green, boundary boxes amber). This module does not import the paving module (the paving
imports it when a notebook asks)."""

from __future__ import annotations

from typing import Any

import numpy as np

from premo.interval.html import boxes_svg, fmt, interval_text, table

INNER = "#2e8b57"
BOUNDARY = "#f0b400"


def paving_html(paving: Any) -> str:
    """The summary table, then the boxes (unknowns 0 and 1) where there are two or more."""
    box = paving.search_box
    status = (
        "interrupted"
        if paving.interrupted
        else "budget exhausted"
        if paving.budget_exhausted
        else "complete"
    )
    rows = [
        ["inner boxes", str(paving.n_inner)],
        ["boundary boxes", f"{paving.n_boundary} ({paving.unprocessed} unprocessed)"],
        ["outer boxes", str(paving.outer)],
        ["boxes evaluated", str(paving.evaluated)],
        ["inner volume", fmt(paving.inner_volume)],
        ["boundary volume", fmt(paving.boundary_volume)],
        ["search box", ", ".join(interval_text(a, b) for a, b in zip(box.lo, box.hi, strict=True))],
        ["mode", f"{paving.mode}, {status}, {paving.seconds:.3g} s"],
    ]
    out = table(["paving", ""], rows, "SIVIA paving (model units)")
    if box.lo.shape[-1] >= 2:
        groups = [
            (BOUNDARY, paving.boundary.lo[:, :2], paving.boundary.hi[:, :2]),
            (INNER, paving.inner.lo[:, :2], paving.inner.hi[:, :2]),
        ]
        groups = [(c, np.asarray(a), np.asarray(b)) for c, a, b in groups]
        out += boxes_svg(groups, ("unknown 0", "unknown 1"))
    return out
