"""Monte Carlo sampling: shapes, corners, given parameters, all-prismatic chains."""

from __future__ import annotations

import numpy as np

import premo
from premo.analysis.montecarlo import rotation_vectors, sample_parameters


def xy_stage() -> premo.Chain:
    return premo.load_model(
        {
            "name": "XY stage",
            "units": {"length": "mm", "angle": "deg"},
            "joints": [
                {
                    "name": "x",
                    "type": "prismatic",
                    "axis": [1, 0, 0],
                    "axis_tol": [0, 0.001, 0],
                    "value_tol": 0.002,
                },
                {"name": "y", "type": "prismatic", "axis": [0, 1, 0], "value_tol": 0.002},
            ],
            "tool": {"point": [0, 0, 5], "point_tol": 0.01},
            "configs": [[10, 20], [0, 0], [-5, 3]],
        }
    )


def test_all_prismatic_chain_samples_and_bounds() -> None:
    chain = xy_stage()
    mc = chain.monte_carlo(samples=500)
    n_free = int(np.sum(chain.hi > chain.lo))
    assert mc.positions.shape == (3, 500 + 2**n_free, 3)
    assert mc.transforms.shape == (3, 500 + 2**n_free, 4, 4)
    np.testing.assert_array_equal(mc.orientation_errors, 0.0)  # no joint rotates
    b = chain.bounds(method="auto")
    assert np.all(mc.outside(b.position, b.orientation_error, b.transform) == 0)


def test_corners_are_included() -> None:
    chain = xy_stage()
    P = sample_parameters(chain, 0)
    free = chain.hi > chain.lo
    assert len(P) == 2 ** int(free.sum())
    assert np.all((P[:, free] == chain.lo[free]) | (P[:, free] == chain.hi[free]))


def test_given_parameters() -> None:
    chain = xy_stage()
    P = np.repeat(chain.nominal_parameters[None], 4, axis=0)
    mc = chain.monte_carlo(configs=[[1, 2]], parameters=P)
    np.testing.assert_allclose(mc.positions[0], np.tile([1, 2, 5], (4, 1)))


def test_rotation_vectors_of_known_rotations() -> None:
    angle = 0.3
    c, s = np.cos(angle), np.sin(angle)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    np.testing.assert_allclose(rotation_vectors(rz), [0, 0, angle], atol=1e-15)
    np.testing.assert_allclose(rotation_vectors(np.eye(3)), 0.0)
