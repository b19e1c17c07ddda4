"""Netlist files: units, parameters and expressions; bad input is one line and exit 2."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import yaml
from actuator_docs import chevron_pair

from premo.actuator import load_netlist
from premo.actuator.reader import written_value
from premo.cli.main import main
from premo.errors import ModelError

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "actuators" / "chevron_issue.yaml"


def test_issue_example_reads_in_si_units() -> None:
    net = load_netlist(EXAMPLE)
    angle = math.radians(1)
    assert net.nodes["apex"] == pytest.approx((140e-6 * math.cos(angle), 140e-6 * math.sin(angle)))
    assert net.beams[0].width == pytest.approx(2e-6)
    assert net.beams[0].thickness == pytest.approx(2e-6)
    assert net.beams[0].temperature_rise == 600.0
    assert net.material.E == 169e9 and net.material.alpha == pytest.approx(2.6e-6)
    assert net.loads == (("apex", (0.0, 0.0)),)
    assert net.parameters["angle"].unit == "deg"


def test_parameters_change_every_expression() -> None:
    net = load_netlist(EXAMPLE)
    wider = net.with_parameters({"angle": 2.0, "L": 100})
    assert wider.nodes["apex"] == pytest.approx(
        (100e-6 * math.cos(math.radians(2)), 100e-6 * math.sin(math.radians(2)))
    )
    assert net.with_parameters({"angle": "0.05 rad"}).nodes["apex"][1] == pytest.approx(
        140e-6 * math.sin(0.05)
    )
    assert written_value(net, "angle", "0.5 deg", "--from") == pytest.approx(0.5)
    assert written_value(net, "angle", "0.01 rad", "--from") == pytest.approx(math.degrees(0.01))


def test_parameters_may_use_earlier_parameters() -> None:
    doc = chevron_pair()
    doc["parameters"] = {"L": 750, "half": "L/2", "angle": "2 deg"}
    doc["nodes"]["apex"] = ["2*half*cos(angle)", "L*sin(angle)"]
    assert load_netlist(doc).nodes["apex"][0] == pytest.approx(750e-6 * math.cos(math.radians(2)))


def test_units_of_the_file_apply_to_bare_numbers() -> None:
    doc = chevron_pair()
    doc["units"] = {"length": "mm", "force": "mN"}
    doc["parameters"]["L"] = 0.75
    doc["beams"][0]["width"] = doc["beams"][1]["width"] = 0.006
    doc["loads"] = [{"node": "apex", "force": [0, 2]}]
    net = load_netlist(doc)
    assert net.beams[0].width == pytest.approx(6e-6)
    assert net.loads[0][1] == pytest.approx((0.0, 2e-3))


def _write(tmp_path: Path, doc: dict[str, Any]) -> str:
    path = tmp_path / "net.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return str(path)


def _edit(change: str) -> dict[str, Any]:
    doc = chevron_pair()
    if change == "unknown node":
        doc["beams"][1]["to"] = "q"
    elif change == "zero width":
        doc["beams"][0]["width"] = 0
    elif change == "no anchor":
        doc["anchors"] = []
    elif change == "unknown key":
        doc["beams"][0]["widht"] = 3
    elif change == "unit":
        doc["material"]["E"] = "169 GK"
    elif change == "dimension":
        doc["beams"][0]["width"] = "2 K"
    elif change == "bare material":
        doc["material"]["alpha"] = 2.6e-6
    elif change == "expression":
        doc["nodes"]["apex"][0] = "L*cos(angel)"
    elif change == "unanchored":
        doc["nodes"].update({"c": [0, 100], "d": [100, 100]})
        doc["beams"].append({"from": "c", "to": "d", "width": 2})
    elif change == "elements":
        doc["beams"][0]["elements"] = 0
    return doc


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        ("unknown node", "beams[1].to", "a node name"),
        ("zero width", "beams[0].width", "> 0"),
        ("no anchor", "anchors", "at least one clamped node"),
        ("unknown key", "beams[0].widht", "did you mean 'width'"),
        ("unit", "material.E", "169 GK"),
        ("dimension", "beams[0].width", "another dimension"),
        ("bare material", "material.alpha", "unit stated"),
        ("expression", "nodes.apex[0]", "unknown name 'angel'"),
        ("unanchored", "anchors", "mechanism"),
        ("elements", "beams[0].elements", "whole number"),
    ],
)
def test_bad_netlists_are_one_line_naming_file_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: str, field: str, words: str
) -> None:
    path = _write(tmp_path, _edit(change))
    assert main(["actuator", "solve", path]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert f"{path}: {field}: " in lines[0]
    assert words in lines[0]


def test_in_memory_errors_name_the_dict() -> None:
    with pytest.raises(ModelError, match=r"^<dict>: anchors: expected at least one"):
        load_netlist(_edit("no anchor"))


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["force", str(EXAMPLE), "--node", "zz"], "--node: expected a node"),
        (["force", str(EXAMPLE), "--node", "a"], "--node: expected a node that is not an anchor"),
        (["force", str(EXAMPLE), "--node", "apex", "--direction", "0,0"], "--direction"),
        (["solve", str(EXAMPLE), "--temperature-rise", "3 m"], "--temperature-rise: expected"),
        (
            [
                "sweep",
                str(EXAMPLE),
                "--param",
                "nope",
                "--from",
                "1",
                "--to",
                "2",
                "--output",
                "deflection:apex",
            ],
            "--param: expected a parameter",
        ),
        (
            [
                "sweep",
                str(EXAMPLE),
                "--param",
                "angle",
                "--from",
                "1 m",
                "--to",
                "2",
                "--output",
                "deflection:apex",
            ],
            "--from: expected",
        ),
        (
            [
                "sweep",
                str(EXAMPLE),
                "--param",
                "angle",
                "--from",
                "1",
                "--to",
                "2",
                "--output",
                "deflection:a",
            ],
            "--output: deflection needs a free node",
        ),
        (["modes", str(EXAMPLE), "--count", "0"], "--count: expected a positive"),
        (["new", "chevron", "--w-beam", "0"], "expected a value > 0"),
        (["new", "bimorph", "--elements", "x"], "--elements: expected a whole number"),
        (["solve", "missing.yaml"], "missing.yaml: (file): expected an existing netlist file"),
    ],
)
def test_bad_options_are_one_line(
    capsys: pytest.CaptureFixture[str], argv: list[str], words: str
) -> None:
    assert main(["actuator", *argv]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert words in lines[0]
