"""Error sources name the shared parameters of a ``parameters:`` section (l1, l2), each
its own source, instead of one source called ``parameters.``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import premo
from premo.analysis.sensitivity import sensitivity, source_groups
from premo.cli.main import main

SIVIA = Path(__file__).resolve().parents[2] / "examples" / "two_link_sivia.yaml"


def test_shared_parameters_are_sources_by_name() -> None:
    chain = premo.load_model(SIVIA)
    groups = source_groups(chain)
    assert set(groups) == {"l1", "l2"}
    assert [chain.names[i] for i in groups["l1"]] == ["l1"]
    # x = l1 cos t1 + l2 cos(t1 + t2), y likewise: at (pi/2, -pi/2) each length moves the
    # tool by its own width 0.002 (l1 along y, l2 along x), so sum |J_j| w_j = 0.002 each
    s = sensitivity(chain, np.array([[np.pi / 2, -np.pi / 2]]), k=2)
    first = {src.name: src.mean_first_order for src in s.sources}
    assert first == pytest.approx({"l1": 0.002, "l2": 0.002}, rel=1e-6)


def test_analyze_report_names_them(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(SIVIA)]) == 0
    text = capsys.readouterr().out
    assert "parameters." not in text
    names = {ln.split("│")[2].strip() for ln in text.splitlines() if ln.count("│") == 6}
    assert {"l1", "l2"} <= names
