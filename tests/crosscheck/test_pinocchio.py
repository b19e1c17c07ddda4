"""Nominal forward kinematics of URDF imports against pinocchio on robots that ship inside
pip packages (example-robot-data: the UR5 and the Panda), to 1e-12 over random
configurations.

Needs the ``crosscheck`` extra (``pip install ".[crosscheck]"``) and runs only when asked:
``python -m pytest -m crosscheck`` (the default run deselects the marker, see
pyproject.toml, so that CI, which does not install pinocchio, never skips it).
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

import premo
from premo.kinematics.urdf import model_mapping, read_urdf

# the marker keeps the test out of the default run; the import waits for the test itself,
# since a module-level skip would be reported at collection even when deselected
pytestmark = pytest.mark.crosscheck


def _robot_file(tail: str) -> Path:
    files = metadata.files("example-robot-data") or []
    for f in files:
        if str(f).endswith(tail):
            return Path(str(f.locate()))
    raise AssertionError(f"example-robot-data ships no {tail}")


@pytest.mark.parametrize(
    ("tail", "base", "tip"),
    [
        ("ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"),
        ("panda_description/urdf/panda.urdf", "panda_link0", "panda_hand"),
    ],
)
def test_forward_kinematics_agrees_with_pinocchio(tail: str, base: str, tip: str) -> None:
    pinocchio = pytest.importorskip("pinocchio", reason="the crosscheck extra is not installed")
    path = _robot_file(tail)
    chain = premo.load_model(model_mapping(read_urdf(str(path), tip, base)))
    model = pinocchio.buildModelFromUrdf(str(path))
    data = model.createData()
    frame = model.getFrameId(tip)
    base_frame = model.getFrameId(base)
    names = [model.names[i] for i in range(1, model.njoints)]
    index = [names.index(j.name) for j in chain.model.joints]
    pinocchio.seed(11)
    worst = 0.0
    for _ in range(200):
        q = pinocchio.randomConfiguration(model)
        pinocchio.framesForwardKinematics(model, data, q)
        expected = data.oMf[base_frame].inverse() * data.oMf[frame]
        ours = chain.forward(np.array([[q[model.idx_qs[i + 1]] for i in index]]))[0]
        worst = max(worst, float(np.max(np.abs(ours - expected.homogeneous))))
    assert chain.n_joints in (6, 7)
    assert worst <= 1e-12, worst
