"""``premo analyze``: the overestimation against the near-true hull (JSON and table), and the
refinement's options ``--target-overestimation`` and ``--budget``."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cli_errors import one_line_error

from premo.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TILT = str(EXAMPLES / "uncertain_axis_tilt.yaml")


def _json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict[str, Any]:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_json_near_hull_block(capsys: pytest.CaptureFixture[str]) -> None:
    data = _json(capsys, ["analyze", TILT, "--config", "40", "--mc", "300", "--json"])
    (r,) = data["results"]
    near = r["near_hull"]
    over = near["overestimation"]
    assert len(over["position"]) == 3 and len(over["orientation_error"]) == 3
    lo, hi = np.array(near["position"]["lo"]), np.array(near["position"]["hi"])
    blo, bhi = np.array(r["bounds"]["position"]["lo"]), np.array(r["bounds"]["position"]["hi"])
    # reached points: inside the bound, and at least as wide as the sample hull
    assert np.all(blo <= lo + 1e-12) and np.all(hi <= bhi + 1e-12)
    mc = r["monte_carlo"]["hull"]
    assert np.all(lo <= np.array(mc["lo"])) and np.all(hi >= np.array(mc["hi"]))
    for v, w in zip(over["position"], r["monte_carlo"]["overestimation"], strict=True):
        assert (v is None) == (w is None)
        if v is not None:
            assert 1.0 - 1e-9 <= v <= w + 1e-12
    # without --mc there is no near-hull block
    data = _json(capsys, ["analyze", TILT, "--config", "40", "--json"])
    assert "near_hull" not in data["results"][0]


def test_target_overestimation_trades_tightness(capsys: pytest.CaptureFixture[str]) -> None:
    loose = _json(
        capsys, ["analyze", TILT, "--config", "40", "--json", "--target-overestimation", "1.3"]
    )
    tight = _json(
        capsys, ["analyze", TILT, "--config", "40", "--json", "--target-overestimation", "1.001"]
    )
    wl = np.subtract(
        loose["results"][0]["bounds"]["position"]["hi"],
        loose["results"][0]["bounds"]["position"]["lo"],
    )
    wt = np.subtract(
        tight["results"][0]["bounds"]["position"]["hi"],
        tight["results"][0]["bounds"]["position"]["lo"],
    )
    assert np.all(wt <= wl) and wt[1] < wl[1]


def test_budget_is_read_with_units(capsys: pytest.CaptureFixture[str]) -> None:
    data = _json(capsys, ["analyze", TILT, "--config", "40", "--json", "--budget", "2 s"])
    assert data["results"][0]["method"] == "auto"


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["--target-overestimation", "1"], "--target-overestimation"),
        (["--target-overestimation", "x"], "--target-overestimation"),
        (["--target-overestimation", "nan"], "--target-overestimation"),
        (["--budget", "5 kg"], "--budget"),
        (["--budget", "-1 ms"], "--budget"),
        (["--budget", "0"], "--budget"),
        (["--method", "natural", "--budget", "1 s"], "--budget"),
        (["--method", "mean-value", "--target-overestimation", "1.1"], "--target-overestimation"),
        (["--gaussian", "--budget", "1 s"], "--budget"),
    ],
)
def test_bad_refinement_options(
    capsys: pytest.CaptureFixture[str], argv: list[str], option: str
) -> None:
    line = one_line_error(capsys, ["analyze", TILT, *argv])
    assert option in line
