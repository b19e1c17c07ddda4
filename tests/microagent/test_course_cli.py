"""``premo agent course`` and ``premo agent address``: reports, figures, refusals."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_errors import one_line_error as _error
from matplotlib import animation

from premo.cli.main import main
from premo.microagent.address import address
from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
EIGHT = str(EXAMPLES / "courses" / "nist_figure8.yaml")
SLOW = str(EXAMPLES / "address" / "slow_cooling.yaml")
FAST = str(EXAMPLES / "address" / "fast_cooling.yaml")


def test_json_plot_and_animation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    figure, movie = tmp_path / "course.png", tmp_path / "course.gif"
    argv = ["agent", "course", "--course", EIGHT, "--time-limit", "5 s", "--seed", "2"]
    assert main([*argv, "--json", "--plot", str(figure), "--animate", str(movie)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {
        *("completed", "reason", "time", "gates", "path_length", "max_cross_track_error"),
        *("drive", "units"),
    }
    # far too short for any agent of eq. 7.4 to reach the first gate, 1.4 mm away
    assert out["completed"] is False and "time limit of 5 s" in out["reason"]
    assert out["time"] == pytest.approx(5.0, abs=0.05) and out["gates"] == []
    assert out["units"] == {"time": "s", "path_length": "m", "max_cross_track_error": "m"}
    low, high = out["drive"]["frequency"]
    assert 0 < low <= high and out["drive"]["units"]["frequency"] == "Hz"
    assert figure.stat().st_size > 0 and movie.read_bytes()[:6] in (b"GIF87a", b"GIF89a")


def test_a_symmetric_agent_cannot_turn_and_says_so(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["agent", "course", "--symmetric", "--course", EIGHT, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["completed"] is False and "cannot turn" in out["reason"]
    assert out["gates"] == [] and out["path_length"] == 0.0
    assert main(["agent", "course", "--symmetric", "--course", EIGHT]) == 0
    assert "not completed: the agent cannot turn" in capsys.readouterr().out


def _course(tmp_path: Path, text: str) -> str:
    path = tmp_path / "course.yaml"
    path.write_text(text)
    return str(path)


FIELD = "field: {width: 4 mm, height: 3 mm}\nstart: {x: 1 mm, y: 1 mm, heading: 0 deg}\n"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (FIELD + "gates: []\nspeed: 3\n", "course.yaml: speed: unknown key 'speed'"),
        (
            FIELD + "gates:\n  - {name: a, left: [2 mm, 5 mm], right: [2 mm, 1 mm]}\n",
            "course.yaml: gates[0].left: expected a point inside the field",
        ),
        (
            "field: {width: 4 mm, height: 3 mm}\nstart: {x: 5 mm, y: 1 mm, heading: 0 deg}\n"
            "gates:\n  - {name: a, left: [2 mm, 2 mm], right: [2 mm, 1 mm]}\n",
            "course.yaml: start: expected a point inside the field",
        ),
        (
            FIELD + "gates:\n  - {name: a, left: [2 mm, 1.2 mm], right: [2 mm, 1 mm]}\n",
            "course.yaml: gates[0]: gate 'a' is unreachable: 200 um wide",
        ),
        (FIELD + "gates: [\n", "expected well-formed YAML"),
    ],
)
def test_bad_course_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, words: str
) -> None:
    line = _error(capsys, ["agent", "course", "--course", _course(tmp_path, text)])
    assert words in line


def test_a_gate_no_plan_reaches_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # passed eastwards 0.2 mm before the east wall: every turn after it leaves the field
    text = (
        "field: {width: 6 mm, height: 5 mm}\nstart: {x: 3 mm, y: 2.5 mm, heading: 0 deg}\n"
        "gates:\n  - {name: g, left: [5.8 mm, 3 mm], right: [5.8 mm, 2.4 mm]}\n"
        "  - {name: h, left: [3 mm, 4 mm], right: [3.6 mm, 4 mm]}\n"
    )
    line = _error(capsys, ["agent", "course", "--course", _course(tmp_path, text)])
    assert "course.yaml: gates[1]: gate 'h' is unreachable" in line and "leaves the field" in line


def test_binary_and_missing_course_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    binary = tmp_path / "course.yaml"
    binary.write_bytes(b"\x00\x01field")
    assert "course.yaml" in _error(capsys, ["agent", "course", "--course", str(binary)])
    missing = str(tmp_path / "none.yaml")
    assert "none.yaml" in _error(capsys, ["agent", "course", "--course", missing])


@pytest.mark.parametrize(
    ("option", "value", "words"),
    [
        ("--pose-noise", "-1 um", "--pose-noise: expected a value of at least 0"),
        ("--latency", "2 kg", "--latency"),
        ("--camera-fps", "0", "--camera-fps: expected a positive frame rate"),
        ("--time-limit", "nan", "--time-limit"),
        ("--camera-fps", "1 MHz", "camera frames"),
        ("--animate", "movie.avi", "--animate 'movie.avi': expected a file name ending in .gif"),
        ("--plot", "figure.xyz", "--plot 'figure.xyz'"),
    ],
)
def test_bad_options(
    capsys: pytest.CaptureFixture[str], option: str, value: str, words: str
) -> None:
    assert words in _error(capsys, ["agent", "course", "--course", EIGHT, option, value])


def test_mp4_needs_ffmpeg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    movie = tmp_path / "run.mp4"
    argv = ["agent", "course", "--course", EIGHT, "--time-limit", "20 s", "--animate", str(movie)]
    if animation.writers.is_available("ffmpeg"):
        assert main(argv) == 0 and movie.stat().st_size > 0
    else:
        assert "writing .mp4 needs ffmpeg" in _error(capsys, argv)


def test_address_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["agent", "address", SLOW, FAST, "--distance", "0.5 mm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["agents"] == ["slow-cooling", "fast-cooling"]
    rows = {row["agent"]: row for row in out["selectivity"]}
    fast = rows["fast-cooling"]
    assert fast["selective"] and fast["others"]["slow-cooling"] <= 0.2
    assert out["plan"]["reached"] == {"slow-cooling": True, "fast-cooling": True}
    assert out["plan"]["goal"]["fast-cooling"] == pytest.approx(5e-4)
    assert main(["agent", "address", SLOW, FAST]) == 0
    assert "plan (" in capsys.readouterr().out


def test_the_same_agent_twice_is_numbered(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["agent", "address", FAST, FAST, "--num", "20", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["agents"] == ["fast-cooling", "fast-cooling (2)"]
    # two identical agents: neither can be singled out
    assert not any(row["selective"] for row in out["selectivity"])


def test_address_refusals(capsys: pytest.CaptureFixture[str]) -> None:
    assert "at least two agent files" in _error(capsys, ["agent", "address", SLOW])
    assert "--fraction" in _error(capsys, ["agent", "address", SLOW, FAST, "--fraction", "1.5"])
    assert "--distance" in _error(capsys, ["agent", "address", SLOW, FAST, "--distance", "-1 mm"])


def test_the_plan_brings_each_agent_to_its_goal() -> None:
    """Checked against each agent's periodic steady state at the plan's frequencies."""
    agents = [Agent(load_agent(SLOW)), Agent(load_agent(FAST))]
    goals = [0.4e-3, 0.7e-3]
    result = address(agents, np.geomspace(100.0, 10_000.0, 40), goals, fraction=0.25)
    assert result.reached.all()
    for agent, goal in zip(agents, goals, strict=True):
        moved = sum(agent.with_drive(frequency=f).steady_velocity()[0] * t for f, t in result.steps)
        assert moved == pytest.approx(goal, rel=1e-6)
    for i in np.flatnonzero(result.selective):
        f = result.frequencies[result.best[i]]
        speeds = [a.with_drive(frequency=f).steady_velocity()[0] for a in agents]
        assert max(np.delete(speeds, i)) <= 0.25 * speeds[i] * (1 + 1e-9)
