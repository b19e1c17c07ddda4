"""A model of fastened plates and no joints (thesis 5.5 analyses exactly such a stack-up).

``examples/plate_stackup.yaml`` holds the three plate interfaces of
``examples/fixture_stackup.yaml`` without the stage's joints. Its bound must contain every
corner of the fixtures' error box and agree with the stage's bound at the stage's zero
configuration, where the exact joints are the identity.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import premo
from premo.cli.main import main
from premo.errors import ModelError
from premo.interval import sets

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PLATES = EXAMPLES / "plate_stackup.yaml"
STAGE = EXAMPLES / "fixture_stackup.yaml"


@pytest.fixture(scope="module")
def plates() -> premo.Chain:
    return premo.load_model(PLATES)


def _spec(**changes: Any) -> dict[str, Any]:
    spec: dict[str, Any] = {
        "name": "one plate",
        "units": {"length": "mm", "angle": "deg"},
        "joints": [],
        "tool": {"point": [1, 2, 0]},
        "fixtures": [
            {
                "name": "plate",
                "at": "base",
                "hole_diameter": 3.6,
                "screw_diameter": 3.0,
                "thread_tol": 0.1,
                "span": 89.1,
                "center": [0, 0, 0],
            }
        ],
    }
    spec.update(changes)
    return spec


def test_a_model_may_have_no_joints(plates: premo.Chain) -> None:
    model = plates.model
    assert model.n_joints == 0 and len(model.fixtures) == 3
    assert [f.at for f in model.fixtures] == ["base", "base", "base"]
    # the one configuration of a chain without joints is the empty one
    assert model.configs.shape == (1, 0)
    assert premo.load_model(_spec()).model.configs.shape == (0, 0)
    assert premo.load_model(_spec()).forward(None).shape == (1, 4, 4)
    with pytest.raises(ModelError, match=r"<dict>: configs\[0\]: 0 joint values"):
        premo.load_model(_spec(configs=[[1.0]]))


def test_one_pose_per_configuration(plates: premo.Chain) -> None:
    assert plates.forward(None).shape == (1, 4, 4)
    assert plates.forward(np.zeros((3, 0))).shape == (3, 4, 4)
    P = np.repeat(plates.nominal_parameters[None], 5, axis=0)
    assert plates.forward(np.zeros((2, 0)), parameters=P).shape == (2, 5, 4, 4)
    mc = plates.monte_carlo(np.zeros((2, 0)), samples=50, rng=3)
    assert mc.positions.shape[0] == 2


def test_bound_contains_every_corner_of_the_fixture_error_box(plates: premo.Chain) -> None:
    b = plates.bounds(None, method="auto")
    free = np.flatnonzero(plates.toleranced)
    assert len(free) == 9  # (d_x, d_y, theta) of three plates
    assert {plates.parameters[i].element for i in free} == {f.name for f in plates.model.fixtures}
    corners = np.repeat(plates.nominal_parameters[None], 2 ** len(free), axis=0)
    bits = np.array(list(itertools.product((0, 1), repeat=len(free))), dtype=bool)
    corners[:, free] = np.where(bits, plates.hi[free], plates.lo[free])
    poses = plates.forward(None, parameters=corners)[0]
    assert poses.shape == (512, 4, 4)
    assert np.all(sets.contains(b.position[0], poses[:, :3, 3]))
    assert np.all(sets.contains(b.transform[0], poses))
    mc = plates.monte_carlo(None, samples=500, rng=1)
    assert np.all(mc.outside(b.position, b.orientation_error, b.transform) == 0)


@pytest.mark.parametrize("method", ["natural", "mean-value", "auto"])
def test_same_bound_as_the_stage_at_its_zero_configuration(
    plates: premo.Chain, method: str
) -> None:
    stage = premo.load_model(STAGE)
    np.testing.assert_array_equal(stage.model.configs, [[0, 0, 0]])
    mine, theirs = plates.bounds(None, method=method), stage.bounds(None, method=method)
    np.testing.assert_array_equal(plates.forward(None), stage.forward(None))
    for field in ("position", "orientation_error", "transform"):
        a, b = getattr(mine, field), getattr(theirs, field)
        # the stage's exact joints add only rounding: the plates' bound lies inside it ...
        assert np.all(b.lo <= a.lo) and np.all(a.hi <= b.hi)
        # ... and equals it to a few ulps
        np.testing.assert_allclose(a.lo, b.lo, rtol=0, atol=1e-13)
        np.testing.assert_allclose(a.hi, b.hi, rtol=0, atol=1e-13)


def test_analyze_cli_json(plates: premo.Chain, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["analyze", str(PLATES), "--json", "--mc", "200", "--split", "0"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    (result,) = report["results"]
    assert result["config"] == []
    assert result["monte_carlo"]["outside"] == 0
    b = plates.bounds(None, method="auto")
    np.testing.assert_array_equal(result["bounds"]["position"]["lo"], b.position.lo[0])
    np.testing.assert_array_equal(result["bounds"]["position"]["hi"], b.position.hi[0])
    # the empty configuration may be given explicitly
    assert main([*argv, "--config", ""]) == 0
    (again,) = json.loads(capsys.readouterr().out)["results"]
    assert again["bounds"]["position"] == result["bounds"]["position"]


def test_analyze_cli_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", str(PLATES), "--mc", "100", "--split", "0"]) == 0
    out = capsys.readouterr().out
    assert "(no joints)" in out and "config ()" not in out


def test_design_commands(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "resolution", str(PLATES), "--accuracy", "1 mm"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "joints: a model with joints (this one has none" in err[0]
    argv = ["design", "tolerances", str(PLATES), "--target", "1 mm"]
    assert main([*argv, "--parameters", "x-axis / y-axis", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["verified"] and set(report["tolerances"]) == {
        "x-axis / y-axis.d.x",
        "x-axis / y-axis.d.y",
        "x-axis / y-axis.theta",
    }
