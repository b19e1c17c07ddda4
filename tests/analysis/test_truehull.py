"""The near-true hull: its endpoints are reached points, inside every sound bound, and it is
at least as wide as the sample hull; the random-chain generator is reproducible."""

from __future__ import annotations

import numpy as np
import pytest
from random_chains import chains, issue_chain, random_chain, random_model

import premo
from premo.analysis.montecarlo import rotation_vectors
from premo.analysis.pose import nominal_rotations
from premo.analysis.truehull import near_hull, outputs

# a float pose carries a few ulps of rounding error; the bounds enclose the exact pose
SLACK = 1e-12


def test_generator_is_reproducible_and_covers_the_ranges() -> None:
    assert random_model(5) == random_model(5)
    kinds: set[str] = set()
    sizes: set[int] = set()
    for chain, configs in chains(40, seed=1):
        assert configs.shape == (3, chain.n_joints)
        sizes.add(chain.n_joints)
        kinds.update(j.type for j in chain.model.joints)
        assert np.all(chain.hi >= chain.lo)
    assert sizes <= set(range(2, 8)) and len(sizes) >= 4
    assert kinds == {"revolute", "prismatic", "helical"}
    m = random_model(3, kinds=["revolute", "helical", "prismatic"])
    assert [j["type"] for j in m["joints"]] == ["revolute", "helical", "prismatic"]
    for j in m["joints"]:
        assert all(1e-5 <= t <= 1e-2 for t in j["axis_tol"])
        assert all(t <= 0.06 for t in j.get("point_tol", [0.0]))


def test_issue_chain_is_rrprr() -> None:
    chain, configs = issue_chain()
    types = [j.type for j in chain.model.joints]
    assert types == ["revolute", "revolute", "prismatic", "revolute", "revolute"]
    assert configs.shape == (3, 5)


def _pose_at(chain: premo.Chain, configs: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Outputs (N, K, 6) of parameter vectors P (N, K, n) at configs, by the plain path
    (chain.forward and the Monte Carlo's rotation vectors), independent of truehull's."""
    T = np.stack([chain.forward(configs[i : i + 1], parameters=P[i])[0] for i in range(len(P))])
    Q = chain.configs_internal(configs)
    rnom = nominal_rotations(chain, Q)
    err = rotation_vectors(T[..., :3, :3] @ np.swapaxes(rnom, -1, -2)[:, None])
    return np.concatenate([T[..., :3, 3], err], axis=-1)


@pytest.mark.parametrize("seed", [0, 3, 11])
def test_endpoints_are_reached_points_inside_the_bounds(seed: int) -> None:
    chain, configs = random_chain(seed)
    h = near_hull(chain, configs, samples=200)
    for args, ends in ((h.arg_lo, "lo"), (h.arg_hi, "hi")):
        assert np.all((args >= chain.lo) & (args <= chain.hi))
        y = _pose_at(chain, configs, args)  # (N, 6, 6): row c reaches coordinate c's end
        diag = np.diagonal(y, axis1=1, axis2=2)
        want = np.concatenate([getattr(h.position, ends), getattr(h.orientation_error, ends)], 1)
        np.testing.assert_allclose(diag, want, rtol=0, atol=1e-9)
    for method in ("auto", "mean-value", "natural"):
        b = chain.bounds(configs, method=method)
        for bound, inner in ((b.position, h.position), (b.orientation_error, h.orientation_error)):
            slack = SLACK * np.maximum(1.0, np.abs(inner.hi))
            assert np.all(bound.lo <= inner.lo + slack)
            assert np.all(bound.hi >= inner.hi - slack)


def test_wider_than_the_sample_hull_and_the_corner_search_matters() -> None:
    chain, configs = random_chain(4)
    h = near_hull(chain, configs, samples=500)
    mc = chain.monte_carlo(configs, samples=500)
    hull = mc.hull()
    assert np.all(h.position.lo <= hull.lo) and np.all(h.position.hi >= hull.hi)
    # with tens of parameters the samples and random corners miss the extremes
    assert np.all((h.position.hi - h.position.lo) > (hull.hi - hull.lo))
    ratio = h.overestimation(chain.bounds(configs, method="natural"))
    assert ratio.shape == (3, 6) and np.all(ratio[np.isfinite(ratio)] >= 1.0 - 1e-9)


def test_against_a_closed_form() -> None:
    """A revolute joint about z with an uncertain angle: x = r cos(t), extremes at the ends
    (or at 0 inside the range), found exactly."""
    model = {
        "name": "one joint",
        "units": {"length": "mm", "angle": "deg"},
        "joints": [
            {"name": "t", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0], "value_tol": 5}
        ],
        "tool": {"point": [100, 0, 0]},
    }
    chain = premo.load_model(model)
    h = near_hull(chain, [[2.0]], samples=0, starts=1)
    a, b = np.radians(-3.0), np.radians(7.0)
    np.testing.assert_allclose(h.position.lo[0, :2], [100 * np.cos(b), 100 * np.sin(a)], rtol=1e-12)
    np.testing.assert_allclose(h.position.hi[0, :2], [100.0, 100 * np.sin(b)], rtol=1e-6)
    np.testing.assert_allclose(h.orientation_error.hi[0, 2], np.radians(5.0), rtol=1e-12)
    Q = chain.configs_internal([[2.0]])
    y = outputs(chain, h.arg_hi[:, :1], Q, nominal_rotations(chain, Q))
    assert y.shape == (1, 1, 6) and y[0, 0, 0] == h.position.hi[0, 0]
