"""``premo actuator``: JSON keys and SI units, figures, generated netlists, warnings."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml

from premo.actuator import load_netlist
from premo.cli.main import main

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = str(REPO / "examples" / "actuators" / "chevron_issue.yaml")


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict:
    assert main(["actuator", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_solve_json_in_metres_and_radians(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, ["solve", EXAMPLE, "--temperature-rise", "100 K"])
    assert set(out["displacements"]) == {"a", "apex", "b"}
    ux, uy = out["displacements"]["apex"]
    assert abs(ux) < 1e-12
    # linear theory for 140 x 2 um, 1 deg, 100 K
    s, c = math.sin(math.radians(1)), math.cos(math.radians(1))
    ref = 2.6e-6 * 100 * 140e-6 * s / (s**2 + (2 / 140) ** 2 * c**2)
    assert uy == pytest.approx(ref, rel=1e-9)
    assert out["rotations"]["apex"] == pytest.approx(0.0, abs=1e-12)
    assert set(out["reactions"]) == {"a", "b"}
    assert out["temperatures"]["apex"] == pytest.approx(100.0)
    assert out["units"]["displacements"] == "m"
    assert out["warnings"] == []


def test_a_buckled_structure_is_a_result_with_a_warning(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["actuator", "solve", EXAMPLE, "--json"]) == 0  # 600 K: past buckling
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["buckling_factor"] < 1
    assert "buckl" in out["warnings"][0]
    assert captured.err.startswith("premo: warning: the load is")
    assert "Traceback" not in captured.err


def test_force_json_keys(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(
        capsys,
        ["force", EXAMPLE, "--node", "apex", "--direction", "0,1", "--temperature-rise", "100 K"],
    )
    for key in ("blocked_force", "heating_force", "cooling_force", "stiffness", "free_deflection"):
        assert isinstance(out[key], float)
    assert out["blocked_force"] == pytest.approx(out["stiffness"] * out["free_deflection"])
    assert out["blocked_force"] == pytest.approx(
        2 * 169e9 * 2e-6 * 2e-6 * 2.6e-6 * 100 * math.sin(math.radians(1)), rel=1e-9
    )


def test_modes_json(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, ["modes", EXAMPLE, "--count", "3"])
    assert out["unit"] == "Hz" and len(out["frequencies"]) == 3
    assert out["frequencies"] == sorted(out["frequencies"])
    assert len(out["shapes"]["apex"]) == 3


def test_sweep_json_and_plot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    fig = tmp_path / "sweep.png"
    out = _json(
        capsys,
        [
            "sweep",
            EXAMPLE,
            "--param",
            "angle",
            "--from",
            "0.5",
            "--to",
            "3 deg",
            "--num",
            "6",
            "--output",
            "deflection:apex,frequency:1",
            "--plot",
            str(fig),
        ],
    )
    assert out["parameter"] == "angle" and out["unit"] == "deg"
    assert out["values"] == pytest.approx([0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    assert out["outputs"]["deflection:apex"]["unit"] == "m"
    assert out["outputs"]["frequency:1"]["unit"] == "Hz"
    assert fig.stat().st_size > 1000


@pytest.mark.parametrize("command", ["solve", "modes"])
def test_plots_are_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    fig = tmp_path / f"{command}.png"
    assert main(["actuator", command, EXAMPLE, "--plot", str(fig)]) == 0
    assert fig.stat().st_size > 1000


def test_force_plot(tmp_path: Path) -> None:
    fig = tmp_path / "force.png"
    assert main(["actuator", "force", EXAMPLE, "--node", "apex", "--plot", str(fig)]) == 0
    assert fig.stat().st_size > 1000


@pytest.mark.parametrize("design", ["bimorph", "chevron"])
def test_new_writes_a_netlist_that_reads_back(tmp_path: Path, design: str) -> None:
    path = tmp_path / f"{design}.yaml"
    assert main(["actuator", "new", design, "-o", str(path)]) == 0
    net = load_netlist(path)
    assert len(net.anchors) == 2
    assert path.read_text(encoding="utf-8").startswith("# premo netlist")
    assert yaml.safe_load(path.read_text(encoding="utf-8"))["units"] == {"length": "um"}


def test_new_chevron_with_beams_and_options(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    assert (
        main(
            [
                "actuator",
                "new",
                "chevron",
                "--beams",
                "4",
                "--angle",
                "2 deg",
                "--l-beam",
                "200",
                "-o",
                str(path),
            ]
        )
        == 0
    )
    net = load_netlist(path)
    assert len(net.anchors) == 8
    assert net.parameters["angle"].value == pytest.approx(math.radians(2))
    assert net.nodes["apex"][0] == pytest.approx(200e-6 * math.cos(math.radians(2)))


def test_laser_bimorph_reports_cold_and_hot_arm_rises(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the heat model's T_low / T_high, to compare with the thesis's assumption of 1/4
    path = tmp_path / "laser.yaml"
    assert main(["actuator", "new", "bimorph", "--laser-power", "5 mW", "-o", str(path)]) == 0
    capsys.readouterr()
    out = _json(capsys, ["solve", str(path)])
    rises = out["mean_rises"]
    assert rises["thin"] > rises["bridge"] > rises["thick"] > rises["short"] > 0
    ratio = rises["thick"] / rises["thin"]
    assert 0.1 < ratio < 0.25  # premo: 0.18, below the thesis's 1/4
    assert out["absorbed_power"] > 0
    assert out["displacements"]["tip"][1] > 0
