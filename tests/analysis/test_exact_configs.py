"""Bounds enclose the pose at the exact joint values, not only at their rounded floats."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import premo


@pytest.mark.parametrize("degrees", [30, 45, 60, 89, 123.4, -170])
def test_exact_pose_inside_zero_tolerance_bound(degrees: float) -> None:
    chain = premo.load_model(
        {
            "name": "one exact revolute joint, degrees",
            "units": {"length": "mm", "angle": "deg"},
            "joints": [{"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}],
            "tool": {"point": [100, 0, 0]},
        }
    )
    b = chain.bounds([[degrees]], method="auto")
    mpmath.mp.prec = 200
    t = mpmath.mpf(degrees) * mpmath.pi / 180  # the exact angle, not the rounded float
    for axis, exact in ((0, 100 * mpmath.cos(t)), (1, 100 * mpmath.sin(t))):
        assert mpmath.mpf(b.position.lo[0, axis]) <= exact <= mpmath.mpf(b.position.hi[0, axis])
    # and the bound stays tight: a few ulps of 100 mm
    assert np.all(b.position.hi[0, :2] - b.position.lo[0, :2] < 1e-12)
