"""Notebook forms (``_repr_html_``): well-formed markup whose numbers are the object's."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import premo
import premo.interval as iv
from premo.design.paving import pave

REPO = Path(__file__).resolve().parents[2]
NUMBER = r"[-+0-9.e]+|inf|-inf"


def _tree(markup: str) -> ET.Element:
    # the forms are XHTML fragments: an XML parser accepts them (one root added)
    return ET.fromstring(f"<div>{markup}</div>")


def _cells(root: ET.Element) -> list[list[str]]:
    return [["".join(td.itertext()) for td in tr.findall("td")] for tr in root.iter("tr")][1:]


def _close(text: str, value: float) -> bool:
    return bool(np.isclose(float(text), value, rtol=5e-6, atol=0.0))


finite = st.floats(-1e12, 1e12, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(
    hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=2, max_side=5), elements=finite),
    hnp.arrays(np.float64, 1, elements=st.floats(0, 1e6)),
)
def test_interval_cells_show_lo_hi_and_width(lo: np.ndarray, w: np.ndarray) -> None:
    hi = lo + w[0]
    x = iv.interval(lo, hi)
    root = _tree(x._repr_html_())
    texts = ["".join(root.itertext())] if lo.ndim == 0 else [c for r in _cells(root) for c in r[1:]]
    assert len(texts) == lo.size
    for text, p, q in zip(texts, lo.ravel(), hi.ravel(), strict=True):
        a, b, width = re.fullmatch(
            rf"\[({NUMBER}), ({NUMBER})\] (?:\(width |w )({NUMBER})\)?", text
        ).groups()
        assert _close(a, p) and _close(b, q)
        # the width shown is that of the endpoints, to display precision
        assert abs(float(width) - (q - p)) <= 5e-6 * max(abs(p), abs(q), q - p)


def test_large_interval_arrays_are_cut_with_a_note() -> None:
    x = iv.interval(np.zeros((10, 4, 4)), np.ones((10, 4, 4)))
    root = _tree(x._repr_html_())
    assert "first 60 of 160 entries" in "".join(root.itertext())
    assert len(_cells(root)) == 60
    assert "empty" in iv.Interval(np.nan, np.nan)._repr_html_()


def test_chain_table_is_the_parameter_table() -> None:
    chain = premo.load_model(REPO / "examples" / "puma560.yaml")
    rows = _cells(_tree(chain._repr_html_()))
    table = chain.model.parameter_table()
    assert len(rows) == len(table)
    for row, ref in zip(rows, table, strict=True):
        assert row[0] == ref.name and row[7] == ref.unit
        assert _close(row[4], ref.lo)
        assert _close(row[6], ref.tol)


def test_bounds_table_and_plot() -> None:
    chain = premo.load_model(REPO / "examples" / "ppr_stage.yaml")
    configs = [[200, 400, 45], [10, 20, -30]]
    b = chain.bounds(configs)
    root = _tree(b._repr_html_())
    rows = _cells(root)
    assert len(rows) == 2
    for i, row in enumerate(rows):
        for k in range(3):
            a, c = re.findall(NUMBER, row[1 + k].replace("[", " ").replace("]", " "))[:2]
            assert _close(a, b.position.lo[i, k])
            assert _close(c, b.position.hi[i, k])
    svg = root.find("{http://www.w3.org/2000/svg}svg")
    assert svg is not None
    bars = svg.findall("{http://www.w3.org/2000/svg}rect")
    assert len(bars) == 6  # one per configuration and axis


def test_paving_counts_and_boxes() -> None:
    def disk(boxes: iv.Interval) -> iv.Interval:
        return iv.sum(iv.sqr(boxes), axis=-1)[:, None]

    paving = pave(disk, iv.interval([-2.0, -2.0], [2.0, 2.0]), iv.interval([0.0], [1.0]), 0.25)
    root = _tree(paving._repr_html_())
    rows = {r[0]: r[1] for r in _cells(root)}
    assert int(rows["inner boxes"]) == paving.n_inner > 0
    assert rows["boundary boxes"].startswith(f"{paving.n_boundary} ")
    assert _close(rows["inner volume"], paving.inner_volume)
    svg = root.find("{http://www.w3.org/2000/svg}svg")
    assert svg is not None
    rects = svg.findall("{http://www.w3.org/2000/svg}rect")
    assert len(rects) == paving.n_inner + paving.n_boundary + 1  # and the frame
    # the inner volume is inside the unit disk's area and the boundary closes the gap
    assert paving.inner_volume <= np.pi <= paving.inner_volume + paving.boundary_volume
