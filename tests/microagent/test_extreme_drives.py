"""Drives far outside the thesis range are answered, not crashed (no root search gives up)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from premo.cli.main import main


@pytest.mark.parametrize("frequency", ["1e-300", "1e-30", "1e-3"])
def test_very_slow_pulses_walk_without_a_traceback(
    frequency: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # a period of 1e300 s puts the millisecond slip ~1000 halvings into its laser phase
    argv = [
        "agent",
        "sweep",
        "--param",
        "frequency",
        "--from",
        frequency,
        "--to",
        "1",
        "--num",
        "2",
    ]
    rc = main([*argv, "--json"])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert json.loads(out)["forward_velocity"][0] >= 0.0  # it never walks backwards


def test_a_wide_crossover_range_still_finds_the_crossover(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # 6.7 decades: the grid keeps 25 points per decade, so the sign change is not stepped over
    calibrated = str(Path(__file__).resolve().parents[2] / "examples/agents/thesis_calibrated.yaml")
    assert main(["agent", "crossover", calibrated, "--from", "1e-3", "--json"]) == 0
    found = json.loads(capsys.readouterr().out)["crossover_frequency"]
    assert found == pytest.approx(1199.15, abs=0.01)  # the default range's crossover
