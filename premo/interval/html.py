"""Rich HTML forms of premo's objects for notebooks (``_repr_html_``): tables and small SVGs.

Jupyter shows an object by its ``_repr_html_`` where it has one. The pieces here (escaped
tables, a bar chart of intervals drawn as plain SVG) are what the interval, chain, bounds
and paving forms are made of; they need no plotting library, so that every layer can use
them (an inline SVG is text, like the table). ``Interval._repr_html_`` is installed from
here (:func:`premo.interval.array.install_operators`); the other forms take their objects
as they come, without importing their types.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.interval.array import install_operators

#: an interval array larger than this shows its first entries and a note
MAX_CELLS = 60
STYLE = "border-collapse:collapse;font-size:0.85em"
CELL = "border:1px solid #ccc;padding:1px 6px;text-align:right;font-family:monospace"


def fmt(value: float) -> str:
    """A number with six significant digits (``-`` for NaN)."""
    return "-" if np.isnan(value) else f"{value:.6g}"


def table(head: Sequence[str], rows: Sequence[Sequence[str]], caption: str = "") -> str:
    """An HTML table; ``head`` and ``rows`` are plain text (escaped here)."""
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    th = "".join(f'<th style="{CELL}">{html.escape(h)}</th>' for h in head)
    body = "".join(
        "<tr>" + "".join(f'<td style="{CELL}">{html.escape(c)}</td>' for c in r) + "</tr>"
        for r in rows
    )
    return f'<table style="{STYLE}">{cap}<thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>'


def interval_text(lo: float, hi: float) -> str:
    """``[lo, hi]`` with six significant digits; ``empty`` for the empty set."""
    if np.isnan(lo):
        return "empty"
    return f"[{fmt(lo)}, {fmt(hi)}]"


def interval_html(lo: npt.NDArray[np.float64], hi: npt.NDArray[np.float64]) -> str:
    """An interval array as HTML: a scalar inline, a vector or matrix as a table of
    ``[lo, hi]`` cells with their widths; higher ranks and large arrays show the first
    :data:`MAX_CELLS` entries, flattened, with a note."""
    lo, hi = np.asarray(lo), np.asarray(hi)
    width = hi - lo
    if lo.ndim == 0:
        w = "" if np.isnan(lo) else f" <small>(width {fmt(float(width))})</small>"
        return f"<code>{interval_text(float(lo), float(hi))}</code>{w}"
    note = f"Interval, shape {lo.shape}"
    flat = lo.ndim > 2 or lo.size > MAX_CELLS
    if flat:
        note += f"; the first {min(lo.size, MAX_CELLS)} of {lo.size} entries, flattened"
        lo, hi, width = (a.reshape(-1)[:MAX_CELLS] for a in (lo, hi, width))
    grid = lo.reshape(lo.shape[0], -1) if lo.ndim == 2 else lo.reshape(-1, 1)
    rows = []
    for i in range(grid.shape[0]):
        cells = []
        for j in range(grid.shape[1]):
            k = (i, j) if lo.ndim == 2 else (i,)
            cells.append(f"{interval_text(float(lo[k]), float(hi[k]))} w {fmt(float(width[k]))}")
        rows.append([str(i), *cells])
    head = ["", *(str(j) for j in range(grid.shape[1]))]
    return table(head, rows, note)


def interval_bars(
    labels: Sequence[str],
    lo: Sequence[float],
    hi: Sequence[float],
    title: str,
    unit: str,
) -> str:
    """An inline SVG: one horizontal bar per interval on a shared, labelled axis."""
    n = len(labels)
    left, right, row, top = 150, 20, 18, 22
    span_w = 300
    finite = [v for v in (*lo, *hi) if np.isfinite(v)]
    a, b = (min(finite), max(finite)) if finite else (0.0, 1.0)
    if b <= a:
        a, b = a - 0.5 * (abs(a) or 1.0), b + 0.5 * (abs(b) or 1.0)

    def x(v: float) -> float:
        return left + span_w * (v - a) / (b - a)

    height = top + row * n + 30
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{left + span_w + right}" '
        f'height="{height}" font-size="11" font-family="sans-serif">',
        f'<text x="{left}" y="14">{html.escape(title)}</text>',
    ]
    for i, (label, p, q) in enumerate(zip(labels, lo, hi, strict=True)):
        y = top + row * i
        parts.append(
            f'<text x="{left - 6}" y="{y + 12}" text-anchor="end">{html.escape(label)}</text>'
        )
        if np.isfinite(p) and np.isfinite(q):
            w = max(x(q) - x(p), 1.0)
            parts.append(
                f'<rect x="{x(p):.2f}" y="{y + 3}" width="{w:.2f}" height="{row - 6}" '
                'fill="#1f4e9c"><title>' + html.escape(interval_text(p, q)) + "</title></rect>"
            )
    base = top + row * n + 4
    parts.append(f'<line x1="{left}" x2="{left + span_w}" y1="{base}" y2="{base}" stroke="#444"/>')
    for v, anchor in ((a, "start"), (b, "end")):
        parts.append(f'<text x="{x(v):.2f}" y="{base + 14}" text-anchor="{anchor}">{fmt(v)}</text>')
    parts.append(
        f'<text x="{left + span_w / 2}" y="{base + 24}" text-anchor="middle">'
        f"{html.escape(unit)}</text></svg>"
    )
    return "".join(parts)


def boxes_svg(
    groups: Sequence[tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64]]],
    labels: tuple[str, str],
    limit: int = 3000,
) -> str:
    """An inline SVG of 2-D boxes: ``groups`` of (colour, lo, hi), arrays of shape (k, 2),
    drawn in order (at most ``limit`` boxes per group) with labelled axes."""
    drawn = [(c, lo[:limit], hi[:limit]) for c, lo, hi in groups if lo.shape[0]]
    if not drawn:
        return "<p>(no boxes)</p>"
    allo = np.concatenate([g[1] for g in drawn])
    allhi = np.concatenate([g[2] for g in drawn])
    a, b = allo.min(axis=0), allhi.max(axis=0)
    span = np.where(b > a, b - a, 1.0)
    size, pad = 280.0, 40.0

    def px(v: Any, k: int) -> Any:
        t = (v - a[k]) / span[k] * size
        return pad + t if k == 0 else pad + size - t

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{size + 2 * pad}" '
        f'height="{size + 2 * pad}" font-size="11" font-family="sans-serif">'
    ]
    for colour, lo, hi in drawn:
        x0, x1 = px(lo[:, 0], 0), px(hi[:, 0], 0)
        y0, y1 = px(hi[:, 1], 1), px(lo[:, 1], 1)
        for i in range(lo.shape[0]):
            parts.append(
                f'<rect x="{x0[i]:.2f}" y="{y0[i]:.2f}" width="{max(x1[i] - x0[i], 0.3):.2f}" '
                f'height="{max(y1[i] - y0[i], 0.3):.2f}" fill="{colour}" stroke="none"/>'
            )
    parts.append(
        f'<rect x="{pad}" y="{pad}" width="{size}" height="{size}" fill="none" stroke="#444"/>'
        f'<text x="{pad + size / 2}" y="{size + pad + 28}" text-anchor="middle">'
        f"{html.escape(labels[0])}: {fmt(a[0])} to {fmt(b[0])}</text>"
        f'<text x="12" y="{pad + size / 2}" text-anchor="middle" transform="rotate(-90 12 '
        f'{pad + size / 2})">{html.escape(labels[1])}: {fmt(a[1])} to {fmt(b[1])}</text></svg>'
    )
    return "".join(parts)


install_operators(html=lambda x: interval_html(x.lo, x.hi))
