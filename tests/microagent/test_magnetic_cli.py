"""``premo agent magnetic``: the report, the stage-precision composition, bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from premo.cli.magnetic_stage import stage_error
from premo.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
EXAMPLE = EXAMPLES / "agents" / "magnetic.yaml"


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


def _stage(tmp_path: Path, axis: str, tol_deg: float) -> Path:
    """An xy-theta stage whose only play is a revolute joint about ``axis`` (x or z)."""
    model = tmp_path / "stage.yaml"
    turn = "[0, 0, 1]" if axis == "z" else "[1, 0, 0]"
    model.write_text(
        "name: one play only\nunits: {length: mm, angle: deg}\njoints:\n"
        "  - {name: x, type: prismatic, axis: [1, 0, 0]}\n"
        "  - {name: y, type: prismatic, axis: [0, 1, 0]}\n"
        f"  - {{name: turn, type: revolute, axis: {turn}, point: [0, 0, 0],\n"
        f"     value_tol: {tol_deg}}}\n"
        "tool: {point: [0, 0, 0]}\n"
    )
    return model


def _point(x: float, y: float) -> Any:
    """``offsets`` of one equilibrium at (x, y) that no gap moves."""
    p = np.array([x, y])
    return lambda low, high: [((p, p), (p, p))]


def test_stage_rotation_error_swings_the_offset_agent(tmp_path: Path) -> None:
    """Only theta has play (1 deg): an agent on the axis does not move, one 0.47 mm off it
    swings by |r| delta at most and by the chord of the play at least."""
    model = _stage(tmp_path, "z", 1.0)
    delta = math.radians(1.0)
    on_axis = stage_error(model, _point(0.0, 0.0), 0.75e-3)
    assert on_axis["radius_m"] < 1e-15
    r = 0.47e-3
    off = stage_error(model, _point(r, 0.0), 0.75e-3)
    assert off["angle_rad"] == pytest.approx(delta, rel=1e-9)
    assert off["y_m"][1] >= r * math.sin(delta)
    assert off["y_m"][1] <= r * delta * (1 + 1e-9)
    # the x error is the cosine's, 1 - cos(delta) of r, not |r| delta
    assert off["x_m"][0] >= -r * delta**2
    assert off["radius_m"] <= math.sqrt(2) * r * delta * (1 + 1e-9)


def test_stage_tilt_moves_the_agent_through_its_height(tmp_path: Path) -> None:
    """A tilt play about x (0.1 deg) moves an agent on the driver's axis along y through its
    height above the top face: by h sin(delta) at least, h delta at most."""
    model = _stage(tmp_path, "x", 0.1)
    delta, h = math.radians(0.1), 0.75e-3
    box = stage_error(model, _point(0.0, 0.0), h)
    assert h * math.sin(delta) <= box["y_m"][1] <= h * delta * (1 + 1e-9)
    assert box["y_m"][0] == pytest.approx(-box["y_m"][1], rel=1e-9)
    assert abs(box["x_m"][0]) < 1e-18 and abs(box["x_m"][1]) < 1e-18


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
        (["AGENT"], "agent:\n  side: 2 mm\n", "agent.side"),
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


@pytest.mark.parametrize("model", ["xytheta_stage", "microassembly_5dof.yaml"])
def test_stage_error_holds_monte_carlo_poses(model: str) -> None:
    """Monte Carlo poses of the stage (every configuration, tilts and z play included) with
    the agent anywhere in its two equilibrium boxes (the horizontal minima, widened to 2 um)
    put the agent inside the guaranteed error box; and the samples reach most of it."""
    import premo
    from premo.kinematics.model import bundled_model_path

    path = bundled_model_path() if model == "xytheta_stage" else EXAMPLES / model
    h, rx = 0.75e-3, 0.477e-3
    boxes = [(np.array([rx - 1e-6, 0.0]), np.array([rx + 1e-6, 0.0]))]
    boxes.append((-boxes[0][1], -boxes[0][0]))
    box = stage_error(path, lambda low, high: [(b, b) for b in boxes], h)
    chain = premo.load_model(str(path))
    mc = chain.monte_carlo(samples=3000).transforms  # (configurations, samples, 4, 4)
    nominal = chain.bounds().nominal
    rng = np.random.default_rng(7)
    mm = 1e-3  # both models are in mm
    reached = np.zeros(2)
    for t, t0 in zip(mc, nominal, strict=True):
        sign = rng.choice([-1.0, 1.0], size=len(t))
        q = np.column_stack([sign * rng.uniform(rx - 1e-6, rx + 1e-6, len(t)), 0 * sign])
        q = np.column_stack([q, np.full(len(t), h)]) / mm
        agent = (t[:, :3, 3] + np.einsum("nij,nj->ni", t[:, :3, :3], q)) * mm
        error = (agent - (t0[:3, 3] + np.einsum("ij,nj->ni", t0[:3, :3], q)) * mm)[:, :2]
        assert (error[:, 0] >= box["x_m"][0]).all() and (error[:, 0] <= box["x_m"][1]).all()
        assert (error[:, 1] >= box["y_m"][0]).all() and (error[:, 1] <= box["y_m"][1]).all()
        assert np.hypot(*error.T).max() <= box["radius_m"]
        reached = np.maximum(reached, np.abs(error).max(axis=0))
    assert (reached > 0.5 * np.array([box["x_m"][1], box["y_m"][1]])).all()


def test_an_agent_nothing_holds_is_an_answer(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A driver without a field (1e-30 m high) holds the agent nowhere: exit 0, no
    equilibrium, no stage error to bound, and the agent is lost once the driver leaves."""
    agent = tmp_path / "agent.yaml"
    agent.write_text("driver:\n  height: 1e-30 m\n")
    path = _csv(tmp_path, "x [mm],y [mm]\n0,0\n4,0\n")
    argv = ["agent", "magnetic", str(agent), "--path", path, "--grid", "11"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["equilibria"] == [] and out["stage_error"] is None
    assert out["drive"]["lost_at_s"] is not None and out["largest_speed_m_s"] is None
    assert main(argv) == 0
    assert "holds the agent nowhere" in capsys.readouterr().out


def test_gap_play_moves_the_horizontal_minima(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A stage whose only play is 40 um in z changes the gap: the vertical agent stays on
    the axis (error 0), the horizontal minima move along x, and the error box holds their
    displacement found by an independent 2-D root search of magpylib's force at both ends."""
    from scipy.optimize import root

    from premo.microagent.magnetic import MagneticSetup, force_torque

    model = tmp_path / "z.yaml"
    model.write_text(
        "name: z play only\nunits: {length: mm, angle: rad}\njoints:\n"
        "  - {name: z, type: prismatic, axis: [0, 0, 1], value_tol: 0.04}\n"
        "tool: {point: [0, 0, 0]}\n"
    )
    path = _csv(tmp_path, "x [mm],y [mm]\n0,0\n0.5,0\n")
    argv = ["agent", "magnetic", "--path", path, "--stage", str(model), "--grid", "21", "--json"]
    boxes = {}
    for arrangement in ("vertical", "horizontal"):
        assert main([*argv, "--arrangement", arrangement]) == 0
        boxes[arrangement] = json.loads(capsys.readouterr().out)["stage_error"]
    assert boxes["vertical"]["radius_m"] < 1e-15
    assert boxes["vertical"]["z_m"] == pytest.approx([-4e-5, 4e-5], rel=1e-12)

    def minimum(gap: float) -> float:
        s = MagneticSetup(arrangement="horizontal", arena_thickness=gap)

        def lateral(u: np.ndarray) -> np.ndarray:
            return force_torque(s, (u * 1e-6)[None])[0][0, :2] * 1e3

        sol = root(lateral, [480.0, 5.0], method="hybr", options={"xtol": 1e-12, "eps": 1e-3})
        return float(sol.x[0] * 1e-6)

    x = boxes["horizontal"]["x_m"]
    for rise in (-4e-5, 4e-5):
        shift = minimum(0.5e-3 - rise) - minimum(0.5e-3)
        assert abs(shift) > 5e-6  # the effect is there: about 11 um
        assert x[0] <= shift <= x[1] and x[0] <= -shift <= x[1]  # both minima, mirrored
    assert boxes["horizontal"]["y_m"][1] < 1e-12
