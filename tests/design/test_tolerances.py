"""Tolerance allocation (thesis 6.3.2) on the PPR precision stage."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import premo
from premo.cli.main import main
from premo.design.guarantee import within
from premo.design.tolerances import _box, allocate_tolerances
from premo.errors import PremoError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TARGET = 0.030  # mm
THESIS = np.array([30e-6, 70e-6, 6.5e-3])  # dvx, dvy (direction components), dq (mm)


@pytest.fixture(scope="module")
def ppr() -> premo.Chain:
    return premo.load_model(EXAMPLES / "ppr_stage.yaml")


@pytest.fixture(scope="module")
def alloc(ppr: premo.Chain):
    return allocate_tolerances(ppr, TARGET, ["dvx", "dvy", "dq"])


def _sampled_errors(chain: premo.Chain, tol: np.ndarray, n: int = 4000) -> np.ndarray:
    rng = np.random.default_rng(3)
    corners = np.array(np.meshgrid(*[[-1.0, 1.0]] * 3)).reshape(3, -1).T
    unit = np.concatenate([corners, rng.uniform(-1, 1, (n, 3))])
    P = np.repeat(chain.nominal_parameters[None, :], len(unit), axis=0)
    P[:, :3] += unit * tol
    T = chain.forward(None, P)[0]
    T0 = chain.forward(None)[0]
    return T[:, :3, 3] - T0[:3, 3]


def test_allocation_is_guaranteed_and_sampling_agrees(ppr: premo.Chain, alloc) -> None:
    assert alloc.names == ("dvx", "dvy", "dq")
    assert alloc.verified
    assert np.all(np.abs(_sampled_errors(ppr, alloc.tolerances)) <= TARGET)
    # the guarantee is close to the truth: sampling breaks the target just beyond it
    assert 1.0 < alloc.sampled_violation_scale < 1.02


def test_thesis_box_is_guaranteed_and_premo_finds_more(ppr: premo.Chain) -> None:
    Q = ppr.configs_internal(None)
    assert within(ppr, _box(ppr, [0, 1, 2], THESIS, 1), Q, TARGET)[0]
    # the same shape as the thesis's box, scaled to the largest guaranteed size
    a = allocate_tolerances(
        ppr,
        TARGET,
        ["dvx", "dvy", "dq"],
        weights={"dvx": THESIS[0], "dvy": THESIS[1], "dq": THESIS[2]},
    )
    scale = a.tolerances / THESIS
    assert np.allclose(scale, scale[0])
    assert scale[0] > 1.2  # the thesis's box is conservative by this factor
    assert not within(ppr, _box(ppr, [0, 1, 2], THESIS * scale[0] * 1.05, 1), Q, TARGET)[0]


def test_cost_model_moves_budget(ppr: premo.Chain, alloc) -> None:
    # making dq ten times dearer to tighten buys it a larger tolerance
    a = allocate_tolerances(ppr, TARGET, ["dvx", "dvy", "dq"], cost={"dq": 10.0})
    assert a.tolerances[2] > alloc.tolerances[2]
    assert np.sum(np.array([1, 1, 10]) / a.tolerances) == pytest.approx(a.cost)


def test_errors(ppr: premo.Chain) -> None:
    with pytest.raises(PremoError, match="unknown parameter 'foo'"):
        allocate_tolerances(ppr, TARGET, ["foo"])
    with pytest.raises(PremoError, match="target deviation must be positive"):
        allocate_tolerances(ppr, -1.0, ["dq"])
    with pytest.raises(PremoError, match=r"cost for 'x\.value'"):
        allocate_tolerances(ppr, TARGET, ["dq"], cost={"x.value": 2.0})


def test_cli_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(
        [
            "design",
            "tolerances",
            str(EXAMPLES / "ppr_stage.yaml"),
            "--config",
            "200,400,45",
            "--target",
            "30 um",
            "--parameters",
            "dvx,dvy,dq",
            "--cost",
            "dq=1",
            "--json",
        ]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {
        *("tolerances", "unit", "cost", "verified", "feasible", "unconstrained"),
        *("committed_error", "budget_used"),
    }
    assert out["verified"] is True and out["feasible"] is True and out["unconstrained"] == []
    # the PPR stage's nominal values are exact: nothing else uses the budget
    assert out["committed_error"] == 0.0 and out["budget_used"] == 0.0
    assert out["unit"] == {"dvx": "1", "dvy": "1", "dq": "mm"}
    assert set(out["tolerances"]) == {"dvx", "dvy", "dq"}


def test_cli_bad_target(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(
        [
            "design",
            "tolerances",
            str(EXAMPLES / "ppr_stage.yaml"),
            "--target",
            "30 s",
            "--parameters",
            "dq",
        ]
    )
    assert rc == 2
    assert "--target: expected a length" in capsys.readouterr().err


def test_infeasible_target_is_an_answer(capsys: pytest.CaptureFixture[str]) -> None:
    # the micro-assembly robot's axis and joint tolerances alone move the tool by tens of
    # micrometres: no tolerance of the tool point meets 1 nm
    robot = premo.load_model(EXAMPLES / "microassembly_5dof.yaml")
    a = allocate_tolerances(robot, 1e-6, ["tool"])
    assert not a.feasible and not a.verified
    assert np.isnan(a.tolerances).all()
    # the committed budget is a guaranteed bound: at least what the joint errors alone do
    k = [robot.names.index(f"stage{i}.value") for i in (1, 2, 3)]
    corners = np.array(np.meshgrid(*[[-1.0, 1.0]] * 3)).reshape(3, -1).T
    P = np.repeat(robot.nominal_parameters[None, :], len(corners), axis=0)
    P[:, k] += corners * (robot.hi[k] - robot.lo[k]) / 2
    config = robot.model.configs[1]
    moved = robot.forward(config, P)[0][:, :3, 3] - robot.forward(config)[0][:3, 3]
    assert a.committed >= np.abs(moved).max() > 1e-6
    rc = main(
        [
            *("design", "tolerances", str(EXAMPLES / "microassembly_5dof.yaml")),
            *("--target", "1 nm", "--parameters", "tool", "--json"),
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["feasible"] is False and out["verified"] is False
    assert out["budget_used"] == pytest.approx(a.committed / 1e-6)
    assert set(out["tolerances"].values()) == {None} and out["cost"] is None


def test_parameters_that_do_not_move_the_tool_are_unconstrained(
    ppr: premo.Chain, capsys: pytest.CaptureFixture[str]
) -> None:
    # at x = y = 0, theta = 0 the misalignment of the y axis and the offset of the rotary
    # axis change nothing: sampled over +/- 1000 they leave the tool where it is
    zero = np.zeros((1, 3))
    P = np.repeat(ppr.nominal_parameters[None, :], 5, axis=0)
    for name in ("dvx", "dq"):
        P[:, ppr.names.index(name)] += np.linspace(-1e3, 1e3, 5)
    moved = ppr.forward(zero[0], P)[0][:, :3, 3] - ppr.forward(zero[0])[0][:3, 3]
    assert np.abs(moved).max() < 1e-9
    a = allocate_tolerances(ppr, TARGET, ["dvx", "dq"], configs=zero)
    assert a.feasible and a.unconstrained == ("dvx", "dq") and np.isinf(a.tolerances).all()
    # with a configuration where they matter, they are allocated as before
    both = allocate_tolerances(ppr, TARGET, ["dvx", "dq"], configs=[[0, 0, 0], [200, 400, 45]])
    assert both.unconstrained == () and np.isfinite(both.tolerances).all()
    rc = main(
        [
            *("design", "tolerances", str(EXAMPLES / "ppr_stage.yaml"), "--target", "30 um"),
            *("--parameters", "dvx,dq", "--config", "0,0,0", "--json"),
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["unconstrained"] == ["dvx", "dq"]
    assert out["tolerances"] == {"dvx": None, "dq": None}
