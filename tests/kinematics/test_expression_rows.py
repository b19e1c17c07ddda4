"""``model check`` shows a field written over the shared parameters as its expression, with
the expression's value and range (not as ``point.x = l1 +`` with nominal 0)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from premo.cli.main import main
from premo.kinematics.model import load_model_spec

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SIVIA = EXAMPLES / "two_link_sivia.yaml"


def _spec(tool_tol: float) -> dict[str, object]:
    return {
        "name": "two links",
        "units": {"length": "mm", "angle": "rad"},
        "parameters": {"l1": {"nominal": 1, "tol": 0.001}, "l2": [0.998, 1.002]},
        "joints": [
            {"name": "t1", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]},
            {"name": "t2", "type": "revolute", "axis": [0, 0, 1], "point": ["l1", 0, 0]},
        ],
        "tool": {"point": ["l1 + 2 * l2", 0, 0], "point_tol": [tool_tol, 0, 0]},
    }


def test_expression_rows_carry_value_range_and_text() -> None:
    rows = {r.key: r for r in load_model_spec(_spec(0.0)).parameter_table()}
    tool = rows["tool.point.x"]
    assert tool.expression == "l1 + 2 * l2"
    # l1 + 2 l2 over l1 in [0.999, 1.001], l2 in [0.998, 1.002]: [2.995, 3.005]
    assert tool.nominal == pytest.approx(3.0, abs=1e-12)
    assert tool.lo == pytest.approx(2.995, abs=1e-12) and tool.lo <= 2.995
    assert tool.hi == pytest.approx(3.005, abs=1e-12) and tool.hi >= 3.005
    assert tool.tol == 0.0
    assert rows["t2.point.x"].expression == "l1"
    assert rows["t2.point.x"].nominal == pytest.approx(1.0, abs=1e-12)
    assert rows["tool.point.y"].expression == ""


def test_expression_with_its_own_tolerance() -> None:
    tool = {r.key: r for r in load_model_spec(_spec(0.01)).parameter_table()}["tool.point.x"]
    assert tool.tol == pytest.approx(0.01)
    assert tool.nominal == pytest.approx(3.0, abs=1e-12)
    assert tool.lo == pytest.approx(2.985, abs=1e-12) and tool.hi == pytest.approx(3.015, abs=1e-12)


def test_model_check_prints_the_expression(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["model", "check", str(SIVIA)]) == 0
    text = capsys.readouterr().out
    line = next(ln for ln in text.splitlines() if "point.x = l1 + l2" in ln)
    cells = [c.strip() for c in line.split("│") if c.strip()]
    assert cells[:3] == ["tool", "tool", "point.x = l1 + l2"]
    assert [float(c) for c in cells[3:5]] == pytest.approx([2.0, 1.998])
    assert "+ │" not in text
    assert main(["model", "check", str(SIVIA), "--json"]) == 0
    rows = {(r["name"], r["field"]): r for r in json.loads(capsys.readouterr().out)["parameters"]}
    assert rows[("tool", "point.x")]["expression"] == "l1 + l2"
    assert rows[("tool", "point.x")]["nominal"] == pytest.approx(2.0)
    assert rows[("tool", "point.y")]["expression"] is None
