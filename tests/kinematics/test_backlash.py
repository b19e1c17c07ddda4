"""Backlash in model files: a dead band on the joint value, an interval when the direction
of approach is unknown and the signed shift when it is given; against the closed form of a
one-joint arm and used by analysis, design and Monte Carlo unchanged."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

import premo
from premo.errors import ModelError
from premo.kinematics.model import load_model_spec

BAND = 2e-3  # rad, full width of the dead band


def _arm(**joint: Any) -> dict[str, Any]:
    j = {"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}
    j.update(joint)
    return {
        "name": "arm",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [j],
        "tool": {"point": [100, 0, 0]},
    }


@pytest.mark.parametrize("theta", [0.3, 1.0, -0.7])
def test_unknown_direction_is_the_band(theta: float) -> None:
    """The tool at angle theta +- b/2: y in [100 sin(theta - b/2), 100 sin(theta + b/2)]."""
    chain = premo.load_model(_arm(backlash="2 mrad", value_tol="0.5 mrad"))
    assert "t.backlash" in chain.names
    b = chain.bounds(configs=[[theta]], method="auto").position
    half = BAND / 2 + 0.5e-3
    y = 100 * np.sin([theta - half, theta + half])
    x = 100 * np.cos([theta - half, theta + half])
    assert b.lo[0, 1] <= y.min() and b.hi[0, 1] >= y.max()
    assert b.lo[0, 1] == pytest.approx(y.min(), abs=1e-9)
    assert b.hi[0, 1] == pytest.approx(y.max(), abs=1e-9)
    assert b.lo[0, 0] == pytest.approx(x.min(), abs=1e-9)


@pytest.mark.parametrize(("approach", "sign"), [("increasing", -1.0), ("decreasing", 1.0)])
def test_known_direction_is_the_signed_shift(approach: str, sign: float) -> None:
    chain = premo.load_model(_arm(backlash="2 mrad", approach=approach))
    theta = 0.4
    b = chain.bounds(configs=[[theta]], method="auto").position
    shifted = theta + sign * BAND / 2
    assert b.lo[0, 1] <= 100 * np.sin(shifted) <= b.hi[0, 1]
    assert b.hi[0, 1] - b.lo[0, 1] < 1e-9
    nominal = chain.forward([[theta]])[0, :3, 3]
    assert nominal[1] == pytest.approx(100 * np.sin(shifted), abs=1e-12)


def test_parameter_table_and_monte_carlo() -> None:
    model = load_model_spec(_arm(backlash="0.1 deg"))
    rows = [r for r in model.parameter_table() if r.field == "backlash"]
    assert len(rows) == 1 and rows[0].unit == "rad"
    assert rows[0].hi == pytest.approx(np.pi / 180 * 0.05)
    chain = premo.load_model(_arm(backlash="0.1 deg"))
    b = chain.bounds(configs=[[0.2], [1.2]])
    mc = chain.monte_carlo(samples=2000, configs=[[0.2], [1.2]])
    assert (mc.outside(b.position, b.orientation_error, b.transform) == 0).all()


def test_design_resolution_keeps_the_backlash() -> None:
    """The encoder synthesis replaces the joint's value tolerance, not its backlash: a
    backlash that alone uses part of the budget leaves a smaller encoder tolerance."""
    from premo.design.resolution import synthesize_resolution

    accuracy = 0.2  # mm at 100 mm: 2 mrad of joint error
    plain = synthesize_resolution(premo.load_model(_arm(value_tol="1 mrad")), accuracy, [[0.5]])
    worn = synthesize_resolution(
        premo.load_model(_arm(value_tol="1 mrad", backlash="2 mrad")), accuracy, [[0.5]]
    )
    t_plain, t_worn = plain.tolerance()[0, 0], worn.tolerance()[0, 0]
    # closed form: y = 100 sin(0.5 + d) binds; the largest |d| keeping |dy| <= 0.2 mm
    s = np.sin(0.5)
    budget = min(np.arcsin(s + 2e-3) - 0.5, 0.5 - np.arcsin(s - 2e-3))
    assert t_plain == pytest.approx(budget, rel=1e-3)
    assert t_worn == pytest.approx(budget - BAND / 2, rel=1e-3)


@pytest.mark.parametrize(
    ("joint", "field", "expected"),
    [
        ({"backlash": "-1 mrad"}, "joints[0].backlash", ">= 0"),
        ({"backlash": "1 mm"}, "joints[0].backlash", "angle"),
        ({"backlash": "1 mrad", "approach": "up"}, "joints[0].approach", "increasing"),
        ({"approach": "increasing"}, "joints[0].approach", "a backlash to go with it"),
    ],
)
def test_bad_backlash(joint: dict[str, Any], field: str, expected: str) -> None:
    with pytest.raises(ModelError) as info:
        load_model_spec(copy.deepcopy(_arm(**joint)))
    assert info.value.field == field and expected in info.value.expected
