"""Encoder resolution synthesis (thesis 6.3.3) on the Puma 560 wrist centre."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import premo
from premo.cli.main import main
from premo.design.resolution import synthesize_resolution, verify
from premo.errors import PremoError
from premo.interval import Interval

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ACCURACY = 0.1  # mm


@pytest.fixture(scope="module")
def puma() -> premo.Chain:
    return premo.load_model(EXAMPLES / "puma560.yaml")


@pytest.fixture(scope="module")
def result(puma: premo.Chain):
    configs = puma.model.configs[[0, 3, 7]]  # thesis configurations 1, 4 and 8
    return synthesize_resolution(puma, ACCURACY, configs, joints=["theta1", "theta2", "theta3"])


def test_guaranteed_tolerance_holds_under_sampling(puma: premo.Chain, result) -> None:
    # joint errors at the corners and inside the guaranteed box never break the accuracy
    rng = np.random.default_rng(7)
    Q = puma.configs_internal(result.configs)
    for k in range(len(Q)):
        tol = result.scale[k] * result.weights
        corners = np.array(np.meshgrid(*[[-1, 1]] * 3)).reshape(3, -1).T
        unit = np.concatenate([corners, rng.uniform(-1, 1, (500, 3))])
        P = np.repeat(puma.nominal_parameters[None, :], len(unit), axis=0)
        for i, name in enumerate(("theta1", "theta2", "theta3")):
            P[:, puma.names.index(f"{name}.value")] += unit[:, i] * tol[i]
        T = puma.forward(result.configs[k], P)[0]
        T0 = puma.forward(result.configs[k])[0]
        assert np.all(np.abs(T[:, :3, 3] - T0[:3, 3]) <= ACCURACY)


def test_guarantee_within_one_percent_of_sampled_bound(result) -> None:
    ratio = result.scale / result.sampled_upper
    assert np.all(ratio <= 1.0)
    assert np.all(ratio >= 0.99)


def test_encoder_counts(result) -> None:
    counts = result.counts_per_revolution()
    expected = np.ceil(np.pi / (result.scale[:, None] * result.weights))
    np.testing.assert_array_equal(counts, expected)
    assert np.all(result.bits() == np.ceil(np.log2(counts)))


def test_thesis_table_6_3_first_configuration(puma: premo.Chain, result) -> None:
    # thesis: 0.0873 mrad on joints 1-3 at configuration 1; premo's continuous answer is
    # slightly larger (the thesis tested multiples of 0.005 deg = 0.0873 mrad)
    tol = result.tolerance()[0]
    assert np.all(tol >= 0.0873e-3)
    assert np.all(tol <= 0.0873e-3 * 1.1)


def test_thesis_values_that_do_not_hold(puma: premo.Chain) -> None:
    # thesis table 6.3 allows (0.0873, 0.0873, 0.1745) mrad at configuration 4; premo
    # cannot guarantee it, and sampling finds a violation: the published value is too large
    Q = puma.configs_internal(puma.model.configs[[3]])
    tol = np.array([0.0873, 0.0873, 0.1745]) * 1e-3
    assert not verify(puma, Q, [0, 1, 2], tol, np.array([1.0]), ACCURACY)[0]


def test_weighted_and_box(puma: premo.Chain) -> None:
    box = Interval(np.array([[0.0, -0.8, 1.5, 0, 0, 0]]), np.array([[0.1, -0.7, 1.6, 0, 0, 0]]))
    r_box = synthesize_resolution(
        puma, ACCURACY, box, joints=["theta1", "theta2", "theta3"], weights={"theta3": 2.0}
    )
    r_pt = synthesize_resolution(
        puma,
        ACCURACY,
        np.array([[0.05, -0.75, 1.55, 0, 0, 0]]),
        joints=["theta1", "theta2", "theta3"],
        weights={"theta3": 2.0},
    )
    tol = r_box.tolerance()[0]
    assert tol[2] == pytest.approx(2 * tol[0])
    # a guarantee over the whole box cannot be looser than at a point inside it
    assert r_box.scale[0] <= r_pt.scale[0] * (1 + 1e-9)


def test_bad_input_messages(puma: premo.Chain) -> None:
    with pytest.raises(PremoError, match="unknown joint 'elbow'"):
        synthesize_resolution(puma, ACCURACY, joints=["elbow"])
    with pytest.raises(PremoError, match="accuracy must be positive"):
        synthesize_resolution(puma, 0.0)
    with pytest.raises(PremoError, match="weight for 'theta5'"):
        synthesize_resolution(puma, ACCURACY, joints=["theta1"], weights={"theta5": 1.0})


def test_cli_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(
        [
            "design",
            "resolution",
            str(EXAMPLES / "puma560.yaml"),
            "--accuracy",
            "100 um",
            "--joints",
            "theta1,theta2,theta3",
            "--config",
            "0,-0.7853981633974483,1.5707963267948966,0,0,0",
            "--json",
        ]
    )
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"model", "units", "accuracy", "feasible", "results"}
    row = out["results"][0]
    assert set(row) == {
        "config",
        "feasible",
        "tolerance",
        "unit",
        "unconstrained",
        "counts_per_revolution",
        "bits",
        "sampled_upper_bound",
        "committed_error",
        "budget_used",
    }
    # the geometry is exact and the wrist joints turn about the wrist centre: only
    # rounding uses the budget
    assert out["feasible"] is True and row["feasible"] is True and row["unconstrained"] == []
    assert 0 <= row["budget_used"] < 1e-9
    assert row["unit"] == "rad"
    assert out["accuracy"] == pytest.approx(0.1)
    assert row["tolerance"]["theta1"] <= row["sampled_upper_bound"]["theta1"]


def test_cli_errors(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["design", "resolution", str(EXAMPLES / "puma560.yaml"), "--accuracy", "1 kg"])
    assert rc == 2
    assert "--accuracy: expected a length" in capsys.readouterr().err
    rc = main(
        [
            "design",
            "resolution",
            str(EXAMPLES / "puma560.yaml"),
            "--accuracy",
            "1 um",
            "--config",
            "1,2",
        ]
    )
    assert rc == 2
    assert "needs 6 comma-separated joint values" in capsys.readouterr().err


def _nuisance_corner_error(puma: premo.Chain, config: np.ndarray, joints: list[str]) -> float:
    """Largest sampled position error on any axis with ``joints`` exact and every other
    joint value at the corners of its model tolerance (an independent lower bound)."""
    k = [
        puma.names.index(f"{j}.value")
        for j in puma.model.joint_names
        if j not in joints
        and puma.hi[puma.names.index(f"{j}.value")] > puma.lo[puma.names.index(f"{j}.value")]
    ]
    corners = np.array(np.meshgrid(*[[-1.0, 1.0]] * len(k))).reshape(len(k), -1).T
    P = np.repeat(puma.nominal_parameters[None, :], len(corners), axis=0)
    P[:, k] += corners * (puma.hi[k] - puma.lo[k]) / 2
    T = puma.forward(config, P)[0]
    T0 = puma.forward(config)[0]
    return float(np.abs(T[:, :3, 3] - T0[:3, 3]).max())


def test_infeasible_when_the_other_joints_use_the_budget(puma: premo.Chain) -> None:
    # theta2 and theta3 keep their +/- 0.0873 mrad: at 1 um the budget is gone before
    # theta1 gets any tolerance
    configs = puma.model.configs[[0, 3]]
    r = synthesize_resolution(puma, 1e-3, configs, joints=["theta1"])
    assert not r.feasible.any()
    assert np.isnan(r.tolerance()).all() and np.isnan(r.counts_per_revolution()).all()
    for k in range(2):
        sampled = _nuisance_corner_error(puma, configs[k], ["theta1"])
        assert sampled > 1e-3
        # the committed budget is a guaranteed bound: never below what sampling reaches
        assert r.committed[k] >= sampled
        assert r.committed[k] <= sampled * 1.01


def test_nearly_used_budget_still_gets_a_guaranteed_tolerance(puma: premo.Chain) -> None:
    config = puma.model.configs[[0]]
    committed = synthesize_resolution(puma, 1e-3, config, joints=["theta1"]).committed[0]
    accuracy = committed * (1 + 1e-4)
    r = synthesize_resolution(puma, accuracy, config, joints=["theta1"])
    assert r.feasible[0]
    tol = float(r.tolerance()[0, 0])
    # far below the sampled bound (which ignores the other joints), yet positive and verified
    assert 0 < tol < 1e-3 * float(r.sampled_tolerance()[0, 0])
    assert verify(puma, puma.configs_internal(config), [0], np.array([tol]), np.ones(1), accuracy)[
        0
    ]
    assert np.isfinite(r.counts_per_revolution()[0, 0])


def test_a_joint_that_does_not_move_the_tool_is_unconstrained(puma: premo.Chain) -> None:
    configs = puma.model.configs[[0, 3, 7]]
    # the wrist joints turn about the wrist centre: sampled over the full circle, the tool
    # point stays put to rounding
    P = np.repeat(puma.nominal_parameters[None, :], 64, axis=0)
    P[:, puma.names.index("theta4.value")] += np.linspace(-np.pi, np.pi, 64)
    moved = puma.forward(configs[0], P)[0][:, :3, 3] - puma.forward(configs[0])[0][:3, 3]
    assert np.abs(moved).max() < 1e-9
    # with theta1-3 at their +/- 0.0873 mrad the budget holds at 0.2 mm
    alone = synthesize_resolution(puma, 2 * ACCURACY, configs, joints=["theta4"])
    assert alone.unconstrained.all() and alone.feasible.all()
    assert np.isinf(alone.tolerance()).all()
    assert np.isnan(alone.counts_per_revolution()).all()
    every = synthesize_resolution(puma, ACCURACY, configs)
    assert every.unconstrained[:, 3:].all() and not every.unconstrained[:, :3].any()
    arm = synthesize_resolution(puma, ACCURACY, configs, joints=["theta1", "theta2", "theta3"])
    np.testing.assert_allclose(every.tolerance()[:, :3], arm.tolerance(), rtol=2e-3)


def test_extreme_weights_leave_one_joint_to_carry_the_budget(puma: premo.Chain) -> None:
    # theta1 weighted 1e308 times theta2 and theta3: they get subnormal tolerances (found
    # by the halving search far below the bisection's bracket), and theta1 a tolerance as
    # close to its sampled bound as in the unweighted design
    config = np.array([[0.0, -np.pi / 4, np.pi / 2, 0, 0, 0]])
    joints = ["theta1", "theta2", "theta3"]
    r = synthesize_resolution(puma, ACCURACY, config, joints=joints, weights={"theta1": 1e308})
    tol, sampled = r.tolerance()[0], r.sampled_tolerance()[0]
    assert 0.99 * sampled[0] <= tol[0] <= sampled[0]
    assert 0 < tol[1] == tol[2] < 1e-300
    Q = puma.configs_internal(config)
    assert verify(puma, Q, [0, 1, 2], r.weights, r.scale, ACCURACY)[0]
    assert not verify(puma, Q, [0, 1, 2], r.weights, 1.01 * r.sampled_upper, ACCURACY)[0]
