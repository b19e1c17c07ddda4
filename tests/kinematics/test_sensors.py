"""Encoder quantisation, a controller's tracking band and a camera's resolution in model
files, against the closed forms of a one-joint arm (tool 100 mm from the axis)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import premo
from premo.errors import ModelError
from premo.kinematics.model import load_model_spec


def _arm(tool: dict[str, Any] | None = None, **joint: Any) -> dict[str, Any]:
    j = {"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}
    j.update(joint)
    return {
        "name": "arm",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [j],
        "tool": {"point": [100, 0, 0], **(tool or {})},
    }


@pytest.mark.parametrize("theta", [0.2, -1.1])
def test_quantisation_and_tracking_add_on_the_joint(theta: float) -> None:
    """1000 counts per revolution read to pi/1000; a +- 0.5 mrad tracking band; together
    y in 100 sin(theta +- (pi/1000 + 0.5e-3))."""
    chain = premo.load_model(_arm(encoder_counts=1000, tracking_tol="0.5 mrad"))
    assert "t.tracking" in chain.names
    half = np.pi / 1000 + 0.5e-3
    b = chain.bounds(configs=[[theta]], method="auto").position
    y = 100 * np.sin([theta - half, theta + half])
    assert b.lo[0, 1] <= y[0] and b.hi[0, 1] >= y[1]
    assert b.lo[0, 1] == pytest.approx(y[0], abs=1e-9)
    assert b.hi[0, 1] == pytest.approx(y[1], abs=1e-9)


def test_prismatic_encoder_step() -> None:
    spec = {
        "name": "slide",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [{"name": "x", "type": "prismatic", "axis": [1, 0, 0], "encoder_step": "1 um"}],
        "tool": {"point": [0, 0, 0]},
    }
    b = premo.load_model(spec).bounds(configs=[[5.0]]).position
    assert b.lo[0, 0] == pytest.approx(5 - 0.0005, abs=1e-12)
    assert b.hi[0, 0] == pytest.approx(5 + 0.0005, abs=1e-12)


def test_camera_resolution_widens_the_tool_point() -> None:
    chain = premo.load_model(_arm(tool={"camera_resolution": ["10 um", "10 um", 0]}))
    b = chain.bounds(configs=[[0.0]]).position
    assert b.hi[0, 0] - b.lo[0, 0] == pytest.approx(0.010, abs=1e-12)
    assert b.hi[0, 1] - b.lo[0, 1] == pytest.approx(0.010, abs=1e-12)
    assert b.hi[0, 2] - b.lo[0, 2] == 0.0
    mc = chain.monte_carlo(samples=500, configs=[[0.0], [1.0]])
    bb = chain.bounds(configs=[[0.0], [1.0]])
    assert (mc.outside(bb.position, bb.orientation_error, bb.transform) == 0).all()


@pytest.mark.parametrize(
    ("kwargs", "field", "expected"),
    [
        ({"encoder_counts": 0}, "joints[0].encoder_counts", "counts per revolution"),
        ({"encoder_counts": 2.5}, "joints[0].encoder_counts", "whole number"),
        ({"encoder_counts": True}, "joints[0].encoder_counts", "whole number"),
        ({"tracking_tol": "-1 mrad"}, "joints[0].tracking_tol", ">= 0"),
        ({"encoder_step": "1 um"}, "joints[0].encoder_step", "unknown key"),
    ],
)
def test_bad_joint_entries(kwargs: dict[str, Any], field: str, expected: str) -> None:
    with pytest.raises(ModelError) as info:
        load_model_spec(_arm(**kwargs))
    assert field in info.value.field and expected in info.value.expected


def test_bad_camera_resolution() -> None:
    with pytest.raises(ModelError) as info:
        load_model_spec(_arm(tool={"camera_resolution": ["10 um", "1 um"]}))
    assert info.value.field == "tool.camera_resolution"
    with pytest.raises(ModelError) as info:
        load_model_spec(_arm(tool={"camera_resolution": "-1 um"}))
    assert info.value.field == "tool.camera_resolution"
