"""Micro-assembly task checks: the thesis's peg-in-hole (5.3), closed forms on one-joint toys,
shared joints against the naive sum of absolute bounds, the control modes."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import Phase, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import premo
from premo.analysis.sensitivity import sensitivity
from premo.design.taskcheck import REL_TOL, check_task
from premo.design.taskfile import load_task
from premo.design.taskpose import (
    corners,
    draw,
    error_bound,
    nominal_pose,
    pair,
    sampled_errors,
    world,
)
from premo.errors import PremoError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# thesis 5.3 (text after fig. 5.12 and fig. 5.14): the pick needs a lateral gripping
# tolerance of 0.084 mm, the insertion 4.2 mrad about x and y and 2.2 mrad about z
THESIS_PICK_LATERAL_MM = 0.084
THESIS_TILT_MRAD = 4.2
THESIS_TWIST_MRAD = 2.2


def _write(tmp: Path, name: str, data: dict[str, Any]) -> Path:
    path = tmp / name
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def _toy(tmp: Path, joint: dict[str, Any], task: dict[str, Any]) -> Path:
    """A one-joint model and a task on it, written to ``tmp``."""
    model = {"name": "toy", "units": {"length": "mm", "angle": "rad"}, "joints": [joint]}
    model["tool"] = {"point": [0, 0, 0]}
    _write(tmp, "toy.yaml", model)
    base = {"name": "toy task", "model": "toy.yaml", "units": {"length": "mm", "angle": "rad"}}
    return _write(tmp, "task.yaml", base | task)


def _gripper_task(capture: dict[str, Any], part: dict[str, Any] | None = None) -> dict[str, Any]:
    return {
        "tool": {"position": [0, 0, 0], "capture": {"type": "gripper", **capture}},
        "parts": {"part": {"link": "j", **(part or {"position": [0, 0, 0]})}},
        "steps": [{"name": "pick", "operation": "pick", "config": [0], "part": "part"}],
        "monte_carlo": {"samples": 20000, "seed": 3},
    }


def test_thesis_peg_in_hole_reproduces_the_needed_tolerances() -> None:
    result = check_task(load_task(EXAMPLES / "tasks" / "peg_in_hole.yaml"), samples=500)
    steps = {s.step.name: s for s in result.steps}
    pick, insert = steps["pick up"], steps["insert"]
    assert all(s.guaranteed for s in result.steps)
    assert pick.mode is not None and pick.mode.mode == "open-loop"
    assert insert.mode is not None and insert.mode.mode == "open-loop"
    # premo's bound is tighter than the thesis's (27 refinements in INTLAB): within 5 % of
    # it and not above; and above what corner and random samples reach
    for c in ("x", "y"):
        assert 0.95 * THESIS_PICK_LATERAL_MM < pick.needed[c] <= THESIS_PICK_LATERAL_MM
        assert pick.sampled_needed[c] <= pick.needed[c] <= 1.001 * pick.sampled_needed[c]
    for c in ("rx", "ry"):
        assert 0.9 * THESIS_TILT_MRAD < 1e3 * insert.needed[c] <= THESIS_TILT_MRAD
    assert 0.9 * THESIS_TWIST_MRAD < 1e3 * insert.needed["rz"] <= THESIS_TWIST_MRAD
    assert pick.yield_ == 1.0 and insert.yield_ == 1.0
    # the gripper is fixed at the origin: the pick's error is the peg's absolute error, as
    # premo analyze bounds it at the pick configuration (the model's tool is the peg)
    b = premo.load_model(EXAMPLES / "microassembly_5dof.yaml").bounds(method="mean-value")
    pos = b.position[1]
    np.testing.assert_allclose(pick.errors.lo[:3], pos.lo - b.nominal[1, :3, 3], atol=2e-6)
    np.testing.assert_allclose(pick.errors.hi[:3], pos.hi - b.nominal[1, :3, 3], atol=2e-6)
    np.testing.assert_allclose(pick.errors.hi[3:], b.orientation_error.hi[1], rtol=1e-6)
    # and its dominant source is the one the sensitivity ranking puts first, with the same
    # first-order share of the position bound
    move = steps["move to pick"]
    ranking = sensitivity(premo.load_model(EXAMPLES / "microassembly_5dof.yaml"), b.configs[1:])
    shares = {src.name: src.mean_first_order for src in ranking.sources}
    assert move.dominant is not None and move.dominant.name == ranking.dominant().name
    total = sum(shares.values())
    assert move.dominant.share == pytest.approx(shares[move.dominant.name] / total, rel=0.02)


def test_camera_rescues_the_tight_insertion() -> None:
    task = load_task(EXAMPLES / "tasks" / "camera_insertion.yaml")
    result = check_task(task, samples=2000)
    pick, insert = result.steps
    assert pick.guaranteed and pick.mode is not None and pick.mode.mode == "open-loop"
    # the vacuum tip's radius: the support lines of the lateral error (the stage-3 turn moves
    # x and y together) come within 3 % of the samples, far inside the x, y box's corner
    r, seen = pick.needed["radius"], pick.sampled_needed["radius"]
    corner = math.hypot(pick.needed["x"], pick.needed["y"]) / 2
    assert seen <= r <= 1.03 * seen and r < 0.85 * corner
    assert not insert.guaranteed
    assert insert.mode is not None and insert.mode.mode == "closed-loop"
    assert "open loop fails" in insert.mode.reason and "calibrated fails" in insert.mode.reason
    # what is left: the camera's +/- 4 um and the linear stages' +/- 1 um (and the x/y
    # axis misalignments over the correction, far below a nanometre here)
    left = insert.mode.errors
    assert 0.005 <= max(-left.lo[0], left.hi[0]) < 0.0051
    # open loop, a hole of +/- 10 um catches only part of the peg's +/- 41 um spread
    assert insert.yield_ is not None and 0.3 < insert.yield_ < 0.95


def test_errors_of_every_move_survive_calibration_and_correction(tmp_path: Path) -> None:
    """A 30 um backlash on a correcting stage changes with every move: neither calibration
    nor the camera's correction removes it, so the insertion's closed-loop error grows by
    its half band (15 um, to 20 um in y) and the +/- 10 um hole is no longer guaranteed."""
    model = yaml.safe_load((EXAMPLES / "microassembly_5dof.yaml").read_text(encoding="utf-8"))
    model["joints"][0]["backlash"] = "30 um"
    task = yaml.safe_load((EXAMPLES / "tasks" / "camera_insertion.yaml").read_text("utf-8"))
    task["model"] = str(_write(tmp_path, "loose.yaml", model))
    (_, insert) = check_task(load_task(_write(tmp_path, "task.yaml", task)), samples=200).steps
    assert insert.mode is not None and insert.mode.mode == "infeasible"
    assert "closed loop fails: y error up to +/-0.02 mm" in insert.mode.reason


def test_one_prismatic_joint_margins_and_needed_tolerances_are_exact(tmp_path: Path) -> None:
    t, c = 0.002, 0.01  # joint error +/- t along x; capture 0.01 mm full width
    joint = {"name": "j", "type": "prismatic", "axis": [1, 0, 0], "value_tol": t}
    task = load_task(_toy(tmp_path, joint, _gripper_task({"lateral": c})))
    (step,) = check_task(task, samples=20000).steps
    assert step.errors.lo[0] == pytest.approx(-t, rel=1e-12)
    assert step.errors.hi[0] == pytest.approx(t, rel=1e-12)
    assert step.errors.hi[1] == 0.0 and step.errors.lo[1] == 0.0
    assert step.to_dict({})["margin"]["x"] == pytest.approx(c / 2 - t, rel=1e-9)
    assert step.needed["x"] == pytest.approx(2 * t, rel=2 * REL_TOL)
    assert step.needed["x"] >= 2 * t
    # the yield of a normal joint error with t = 3 sigma inside +/- c/2
    sigma = t / 3
    p = math.erf(min(c / 2, 10 * t) / (sigma * math.sqrt(2)))
    assert step.yield_ == pytest.approx(p, abs=1e-3)


def test_one_revolute_joint_closed_forms(tmp_path: Path) -> None:
    r, d = 5.0, 0.003  # part 5 mm from the axis; joint error +/- 3 mrad
    joint: dict[str, Any] = {"name": "j", "type": "revolute", "axis": [0, 0, 1]}
    joint.update(point=[0, 0, 0], value_tol=d)
    capture = {"lateral": 0.04, "angular": 0.007}
    task = load_task(_toy(tmp_path, joint, _gripper_task(capture, {"position": [r, 0, 0]})))
    (step,) = check_task(task, samples=100).steps
    # y = r sin(e), x = r (cos(e) - 1), the rotation e about z, for e in [-d, d]
    assert step.needed["y"] == pytest.approx(2 * r * math.sin(d), rel=1e-6)
    assert step.needed["x"] >= 2 * r * (1 - math.cos(d))
    assert step.needed["rz"] == pytest.approx(2 * d, rel=1e-6)
    margin = step.to_dict({})["margin"]
    assert margin["y"] == pytest.approx(0.02 - r * math.sin(d), rel=1e-6)
    assert margin["rz"] == pytest.approx((0.0035 - d) * 1e3, rel=1e-5)
    assert step.guaranteed and step.mode is not None and step.mode.mode == "open-loop"


def test_dominant_source_and_how_much_tighter(tmp_path: Path) -> None:
    # joint error +/- 4 um and part placement +/- 1 um along x, capture +/- 3 um: the joint
    # dominates, and it must shrink to +/- 2 um, a factor 2
    joint = {"name": "j", "type": "prismatic", "axis": [1, 0, 0], "value_tol": 0.004}
    part = {"position": [0, 0, 0], "position_tol": [0.001, 0, 0]}
    task = load_task(_toy(tmp_path, joint, _gripper_task({"lateral": 0.006}, part)))
    (step,) = check_task(task, samples=100).steps
    assert not step.guaranteed
    assert step.mode is not None and step.mode.mode == "infeasible"
    assert "no calibration" in step.mode.reason and "no camera" in step.mode.reason
    assert step.dominant is not None and step.dominant.name == "j.value"
    assert step.dominant.share == pytest.approx(0.8, rel=1e-6)
    assert step.dominant.tighter_by == pytest.approx(2.0, rel=2e-3)


def test_calibration_removes_the_repeatable_tilt(tmp_path: Path) -> None:
    # the hole's tilt of +/- 2 mrad comes from stage 3's axis misalignment (repeatable): a
    # +/- 1 mrad tilt capture fails open loop, and passes once calibrated
    data = yaml.safe_load((EXAMPLES / "tasks" / "peg_in_hole.yaml").read_text())
    data["model"] = str(EXAMPLES / "microassembly_5dof.yaml")
    data["parts"]["hole"]["capture"]["tilt"] = 2
    data["steps"] = data["steps"][3:]
    path = _write(tmp_path, "task.yaml", data)
    (step,) = check_task(load_task(path), samples=100).steps
    assert step.mode is not None and step.mode.mode == "infeasible"
    data["sensing"] = {"calibration": {"length": "1 um", "angle": "0.01 mrad"}}
    (step,) = check_task(load_task(_write(tmp_path, "task.yaml", data)), samples=100).steps
    assert step.mode is not None and step.mode.mode == "calibrated"
    assert max(-step.mode.errors.lo[3], step.mode.errors.hi[3]) < 1e-4


SHARED: dict[str, Any] = {
    "name": "common stage",
    "units": {"length": "mm", "angle": "rad"},
    "joints": [
        {"name": "x", "type": "prismatic", "axis": [[0.999, 1], [-0.01, 0.01], 0]},
        {"name": "t", "type": "revolute", "axis": [[-0.002, 0.002], 0, 1], "point": [0, 0, 0]},
    ],
    "tool": {"point": [0, 0, 0]},
}


@settings(max_examples=8, deadline=None, phases=[Phase.explicit, Phase.generate])
@given(
    tol=st.floats(1e-4, 2e-2),
    q=st.floats(-20.0, 20.0),
    angle=st.floats(-1.5, 1.5),
    seed=st.integers(0, 2**16),
)
def test_shared_joints_tighter_than_the_naive_sum(
    tmp_path_factory: pytest.TempPathFactory, tol: float, q: float, angle: float, seed: int
) -> None:
    # the tool rides on the prismatic stage x, the part on the rotary stage t above it: the
    # stage's error moves both, and cancels in their relative pose
    tmp = tmp_path_factory.mktemp("common_stage")
    model = {**SHARED, "joints": [dict(j) for j in SHARED["joints"]]}
    model["joints"][0]["value_tol"] = tol
    model["joints"][1]["value_tol"] = tol / 10
    _write(tmp, "m.yaml", model)
    task = {
        "name": "common-stage task",
        "model": "m.yaml",
        "units": {"length": "mm", "angle": "rad"},
        "tool": {"link": "x", "position": [0, 3, 1], "capture": {"type": "gripper"}},
        "parts": {"p": {"link": "t", "position": [2, 0, 0], "position_tol": tol / 5}},
        "steps": [{"name": "s", "operation": "pick", "config": [q, angle], "part": "p"}],
    }
    t = load_task(_write(tmp, "t.yaml", task))
    step = t.steps[0]
    lo, hi = t.box()
    rel = error_bound(t, step.config, pair(t, step), lo, hi).errors
    a, b = pair(t, step)
    alone = [error_bound(t, step.config, (world(), p), lo, hi).errors for p in (a, b)]
    naive = np.sum([np.maximum(-e.lo[:3], e.hi[:3]) for e in alone], axis=0)
    half = np.maximum(-rel.lo[:3], rel.hi[:3])
    # the stage's own error (along x) is counted twice by the sum and not at all here
    assert np.all(half <= naive * (1 + 1e-9)) and half[0] < naive[0] - tol
    rng = np.random.default_rng(seed)
    X = np.concatenate(
        [
            draw(t, lo, hi, 400, rng, "uniform"),
            corners(lo, hi, [int(c) for c in np.flatnonzero(t.toleranced())]),
        ]
    )
    e = sampled_errors(t, step.config, (a, b), X[:4096])
    assert np.all(e >= rel.lo) and np.all(e <= rel.hi)
    # independently: the stage x cancels; the part turns with t about its axis through the
    # origin, the tool stays at (0, 3, 1) on x: t_rel = R(w, angle + e) p - (0, 3, 1)
    col = {n: i for i, n in enumerate(t.names())}
    w = X[:, [col[f"t.axis.{c}"] for c in "xyz"]]
    turn = w / np.linalg.norm(w, axis=1, keepdims=True) * (angle + X[:, [col["t.value"]]])
    p = X[:, [col[f"p.position.{c}"] for c in "xyz"]]
    moved = Rotation.from_rotvec(turn).apply(p) - X[:, [col[f"tool.position.{c}"] for c in "xyz"]]
    nominal = Rotation.from_rotvec([0, 0, angle]).apply([2.0, 0, 0]) - [0, 3, 1]
    np.testing.assert_allclose(e[:, :3], moved - nominal, atol=1e-12)


def test_tool_frame_and_euler_angles_against_the_forward_kinematics(tmp_path: Path) -> None:
    # a part on the table exactly where the Puma's tool frame is at a configuration (its
    # rotation as Rz Ry Rx angles from scipy): the nominal relative pose is the identity,
    # and every sample of the wrist joints' errors lies in the guaranteed box
    chain_path = EXAMPLES / "puma560.yaml"
    q = [0.3, -0.5, 2.0, 0.4, 0.7, -0.2]
    g = premo.load_model(chain_path).forward(q)[0]
    rz, ry, rx = Rotation.from_matrix(g[:3, :3]).as_euler("ZYX")
    task = {
        "name": "tool frame",
        "model": str(chain_path),
        "units": {"length": "mm", "angle": "rad"},
        "tool": {"link": "tool", "position": [0, 0, 0], "rotation_tol": 1e-4},
        "parts": {
            "widget": {"position": [0, 0, 0]},
            "fixture": {
                "position": [float(v) for v in g[:3, 3]],
                "rotation": [float(rx), float(ry), float(rz)],
                "capture": {"type": "seat", "lateral": 0.5, "angular": "1 mrad"},
            },
        },
        "steps": [
            {"name": "p", "operation": "place", "config": q, "part": "widget", "into": "fixture"}
        ],
    }
    t = load_task(_write(tmp_path, "t.yaml", task))
    step = t.steps[0]
    paths = pair(t, step)
    rot, pos = nominal_pose(t, step.config, paths)
    np.testing.assert_allclose(rot, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(pos, 0.0, atol=1e-9)
    lo, hi = t.box()
    bound = error_bound(t, step.config, paths, lo, hi).errors
    X = draw(t, lo, hi, 2000, np.random.default_rng(5), "uniform")
    e = sampled_errors(t, step.config, paths, X)
    assert np.all(e >= bound.lo) and np.all(e <= bound.hi)
    (check,) = check_task(t, samples=200).steps
    assert check.capture is not None and check.capture.kind == "seat"
    assert check.mode is not None and check.mode.mode == "open-loop"


def test_a_configuration_beyond_the_joint_limits_is_refused(tmp_path: Path) -> None:
    joint = {"name": "j", "type": "prismatic", "axis": [1, 0, 0], "limits": [-5, 5]}
    task = _gripper_task({"lateral": 0.01})
    task["steps"][0]["config"] = ["7 mm"]
    limit = r"steps\[0\]\.config\[0\]: .*limits of joint 'j', \[-5, 5\] mm"
    with pytest.raises(PremoError, match=limit):
        load_task(_toy(tmp_path, joint, task))
    task["steps"][0]["config"] = ["5 mm"]
    assert load_task(_toy(tmp_path, joint, task)).steps[0].config.model[0, 0] == 5.0
