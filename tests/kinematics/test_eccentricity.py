"""Eccentricity of a revolute joint: the axis point turns on a circle with the joint angle.
Against a hand computation with scipy rotations, and the bounds against samples."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import premo
from premo.errors import ModelError
from premo.interval.ctx import fp
from premo.kinematics.eccentricity import basis
from premo.kinematics.model import load_model_spec


def _arm(**joint: Any) -> dict[str, Any]:
    j = {"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [5, 0, 0]}
    j.update(joint)
    return {
        "name": "arm",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [j],
        "tool": {"point": [100, 0, 0]},
    }


def test_position_against_a_hand_computation() -> None:
    chain = premo.load_model(_arm(eccentricity="0.02 mm", eccentricity_phase="0.3 rad"))
    u, v = basis(np.array([0.0, 0.0, 1.0]))
    for theta in (0.0, 0.7, -2.1):
        q = np.array([5.0, 0, 0]) + 0.02 * (
            np.cos(theta + 0.3) * np.array(u) + np.sin(theta + 0.3) * np.array(v)
        )
        expected = Rotation.from_rotvec([0, 0, theta]).apply(np.array([100.0, 0, 0]) - q) + q
        got = np.array(
            [float(c) for c in chain.position(fp, chain.nominal_parameters, np.array([theta]))]
        )
        assert np.allclose(got, expected, atol=1e-12)


def test_unknown_phase_bounds_hold_the_circle() -> None:
    """Radius 20 um, any phase: the tool stays within 2 r of its nominal point (the axis
    point moves by r, and the rotation about it moves the tool by at most r more), and
    every sampled phase lies in the bounds."""
    chain = premo.load_model(_arm(eccentricity="0.02 mm"))
    names = chain.names
    theta = 0.9
    b = chain.bounds(configs=[[theta]], method="auto").position
    p = chain.nominal_parameters
    ia = names.index("t.eccentricity_phase")
    for a in np.linspace(-np.pi, np.pi, 41):
        p[ia] = a
        got = np.array([float(c) for c in chain.position(fp, p, np.array([theta]))])
        assert np.all(b.lo[0] <= got) and np.all(got <= b.hi[0])
    nominal = chain.forward([[theta]])[0, :3, 3]
    assert np.all(b.hi[0] - nominal <= 2 * 0.02 + 1e-6)


def test_bad_eccentricity() -> None:
    with pytest.raises(ModelError) as info:
        load_model_spec(_arm(eccentricity="-1 um"))
    assert info.value.field == "joints[0].eccentricity"
    with pytest.raises(ModelError) as info:
        load_model_spec(_arm(eccentricity_phase="1 rad"))
    assert "to go with it" in info.value.expected
