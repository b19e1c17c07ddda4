"""Soundness over the random chains of ``examples/random_chains.py``: no Monte Carlo point, no
box corner and no near-true-hull point ever escapes the bound of any method.

The near-true hull's points are the hardest to contain: they are searched for the extremes
(:mod:`premo.analysis.truehull`), so a bound that cuts a corner of the reachable set is
caught where uniform samples would miss it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from random_chains import random_chain

import premo
from premo.analysis.montecarlo import rotation_vectors, sample_parameters
from premo.analysis.truehull import near_hull

# a float pose carries its own rounding error (a few ulps of its magnitude); the bounds
# enclose the exact pose
SLACK = 1e-12
METHODS = ("auto", "natural", "mean-value", "expm", "taylor")


def _inside(bound: Any, x: np.ndarray) -> bool:
    slack = SLACK * np.maximum(1.0, np.abs(x))
    return bool(np.all((x >= bound.lo - slack) & (x <= bound.hi + slack)))


def _points(chain: premo.Chain, configs: np.ndarray, seed: int) -> list[np.ndarray]:
    """Per configuration, parameter vectors (S, n): uniform samples, box corners and the
    near-true hull's extreme points."""
    P = sample_parameters(chain, 200, seed)  # uniform draws and corners
    h = near_hull(chain, configs, samples=100, seed=seed)
    return [np.concatenate([P, h.arg_lo[i], h.arg_hi[i]]) for i in range(len(configs))]


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**6), st.integers(2, 4), st.sampled_from(METHODS))
def test_no_point_escapes(seed: int, joints: int, method: str) -> None:
    chain, configs = random_chain(seed, joints)
    configs = configs[:2]
    b = chain.bounds(configs, method=method)
    for i, P in enumerate(_points(chain, configs, seed)):
        poses = chain.forward(configs[i : i + 1], parameters=P)[0]  # (S, 4, 4)
        assert _inside(b.transform[i], poses)
        assert _inside(b.position[i], poses[:, :3, 3])
        err = rotation_vectors(poses[:, :3, :3] @ b.nominal[i, :3, :3].T)
        assert _inside(b.orientation_error[i], err)


def test_auto_is_tighter_than_the_mean_value_form_and_near_the_hull() -> None:
    """On the issue's chain the refinement takes the bound to within a few per cent of the
    near-true hull (about 1.03 with the default budget), where the mean-value form is 30 to
    50 % above it."""
    from random_chains import issue_chain

    chain, configs = issue_chain()
    configs = configs[:1]
    h = near_hull(chain, configs)
    auto = h.overestimation(chain.bounds(configs, method="auto"))
    mv = h.overestimation(chain.bounds(configs, method="mean-value"))
    assert np.nanmax(mv[:, :3]) > 1.2
    assert np.nanmax(auto) < 1.05
    assert np.all(auto[np.isfinite(auto)] >= 1.0 - 1e-9)
