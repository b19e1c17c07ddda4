"""``premo agent magnetic``: the report, the stage-precision composition, bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from premo.cli.magnetic_stage import stage_error
from premo.cli.main import main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "agents" / "magnetic.yaml"


def _csv(tmp_path: Path, text: str) -> str:
    path = tmp_path / "path.csv"
    path.write_text(text)
    return str(path)


def test_json_report_on_a_csv_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _csv(tmp_path, "# a straight line\nx [mm],y [mm],theta [deg]\n0,0,0\n4,0,0\n")
    argv = ["agent", "magnetic", str(EXAMPLE), "--path", path, "--speed", "5 mm/s", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["arrangement"] == "vertical" and len(out["equilibria"]) == 1
    assert out["drive"]["followed"] and out["drive"]["max_error_m"] < 1e-3
    assert out["largest_speed_m_s"] > 5e-3
    box = out["stage_error"]
    assert box["x_m"][0] < 0 < box["x_m"][1]


def test_horizontal_report_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    figure = tmp_path / "drive.png"
    argv = ["agent", "magnetic", "--arrangement", "horizontal", "--plot", str(figure)]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert text.count("equilibrium at") == 2 and "largest speed" in text
    assert "snap at t = " in text  # the two minima at the default 1 mm/s
    assert figure.stat().st_size > 0


def _stage(tmp_path: Path, theta_tol_deg: float) -> Path:
    model = tmp_path / "stage.yaml"
    model.write_text(
        "name: theta play only\nunits: {length: mm, angle: deg}\njoints:\n"
        "  - {name: x, type: prismatic, axis: [1, 0, 0]}\n"
        "  - {name: y, type: prismatic, axis: [0, 1, 0]}\n"
        "  - {name: theta, type: revolute, axis: [0, 0, 1], point: [0, 0, 0],\n"
        f"     value_tol: {theta_tol_deg}}}\n"
        "tool: {point: [0, 0, 0]}\n"
    )
    return model


def test_stage_rotation_error_swings_the_offset_agent(tmp_path: Path) -> None:
    """Only the theta joint has play (1 deg): an agent on the axis does not move, one 0.47 mm
    off it swings by |r| delta at most and by the chord of the play at least."""
    model = _stage(tmp_path, 1.0)
    delta = math.radians(1.0)
    on_axis = stage_error(model, np.zeros(2))
    assert on_axis["radius_m"] < 1e-15
    r = 0.47e-3
    off = stage_error(model, np.array([r, 0.0]))
    assert off["angle_rad"] == pytest.approx(delta, rel=1e-9)
    assert off["y_m"][1] >= r * math.sin(delta)
    assert off["y_m"][1] <= r * delta * (1 + 1e-9)
    assert off["radius_m"] <= math.sqrt(2) * r * delta * (1 + 1e-9)


@pytest.mark.parametrize(
    ("extra", "text", "needle"),
    [
        (["--speed", "0"], None, "--speed"),
        (["--speed", "3 kg"], None, "--speed"),
        (["--path", "PATH"], "x [mm],y [mm]\n0,0\n15,0\n", "row 3"),
        (["--path", "PATH"], "t [s],x [mm]\n0,0\n1,0\n", "header"),
        (["--path", "PATH"], "x [mm],y [mm]\n0,0\n", "two way points"),
        (["--path", "PATH"], "x [mm],y [mm]\n0,0\n1,nan\n", "row 3"),
        (["AGENT"], "agent:\n  side: 0 um\n", "agent.side"),
        (["AGENT"], "contact:\n  static_friction: 0.1\n  kinetic_friction: 0.2\n", "kinetic"),
        (["AGENT"], "driver:\n  diameter: 2 kg\n", "driver.diameter"),
        (["AGENT"], "arrangement: diagonal\n", "arrangement"),
        (["AGENT"], "agnet: {}\n", "agnet"),
    ],
)
def test_bad_input_is_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    extra: list[str],
    text: str | None,
    needle: str,
) -> None:
    argv = ["agent", "magnetic"]
    for word in extra:
        if word in ("PATH", "AGENT"):
            target = tmp_path / ("path.csv" if word == "PATH" else "agent.yaml")
            target.write_text(text or "")
            argv.append(str(target))
        else:
            argv.append(word)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0]


def test_stage_error_holds_monte_carlo_poses() -> None:
    """Every sampled pose of the bundled stage puts an agent 0.47 mm off the driver's axis
    inside the guaranteed box."""
    import premo
    from premo.kinematics.model import bundled_model_path

    model = bundled_model_path()
    r = np.array([0.47e-3, 0.0])
    box = stage_error(model, r)
    chain = premo.load_model(str(model))
    t = chain.monte_carlo(samples=4000).transforms[0]
    nominal = chain.bounds().nominal[0]
    mm = 1e-3
    agent = t[:, :2, 3] * mm + t[:, :2, :2] @ r
    error = agent - (nominal[:2, 3] * mm + nominal[:2, :2] @ r)
    assert (error[:, 0] >= box["x_m"][0]).all() and (error[:, 0] <= box["x_m"][1]).all()
    assert (error[:, 1] >= box["y_m"][0]).all() and (error[:, 1] <= box["y_m"][1]).all()
    assert np.hypot(*error.T).max() <= box["radius_m"]
    # the box is not loose: the samples reach most of it
    assert np.abs(error[:, 0]).max() > 0.5 * box["x_m"][1]
