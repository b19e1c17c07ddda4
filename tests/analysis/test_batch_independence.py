"""A configuration's bound does not depend on the configurations evaluated with it.

For every method, each configuration's transform, position and orientation bounds are the
same bits alone and inside seeded random batches of other configurations, on models with
revolute, prismatic and helical joints, fixtures and uncertain axes. Before, the matrix
exponential chose one number of squarings per batch, the refinement summed its split
scores and its stopping test over the batch (and stopped on a wall-clock budget), and exact
constants were folded when they held over the whole batch.
"""

from __future__ import annotations

import itertools
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import premo
from premo.analysis import refine
from premo.errors import PremoError
from premo.interval import sets

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MODELS = [
    "puma560",
    "screw_joint",  # helical joint
    "uncertain_axis_tilt",
    "microassembly_5dof",
    "two_link_length_error",
    "fixture_stackup",
]
METHODS = ["natural", "mean-value", "expm", "auto"]


@pytest.fixture(scope="module")
def chains() -> dict[str, premo.Chain]:
    return {name: premo.load_model(EXAMPLES / f"{name}.yaml") for name in MODELS}


def random_configs(chain: premo.Chain, k: int, rng: np.random.Generator) -> np.ndarray:
    """``k`` configurations (model units) spread over and beyond the model's listed ones,
    with some joint values exactly 0 (exact constants are where batch-wide folds were)."""
    listed = np.asarray(chain.model.configs, dtype=float)
    if listed.size == 0:
        listed = np.zeros((1, chain.n_joints))
    lo, hi = listed.min(axis=0), listed.max(axis=0)
    span = np.maximum(hi - lo, 1.0)
    q = lo - 0.5 * span + 2.0 * span * rng.random((k, chain.n_joints))
    q[rng.random(q.shape) < 0.2] = 0.0
    return q


def same_bits(a: Any, b: Any) -> bool:
    return bool(
        np.array_equal(a.lo, b.lo, equal_nan=True) and np.array_equal(a.hi, b.hi, equal_nan=True)
    )


def assert_member_equals_alone(whole: Any, i: int, alone: Any) -> None:
    for field in ("transform", "position", "orientation_error"):
        assert same_bits(getattr(whole, field)[i], getattr(alone, field)[0]), field
    assert np.array_equal(whole.nominal[i], alone.nominal[0])


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", MODELS)
def test_each_configuration_is_the_same_alone_and_in_random_batches(
    chains: dict[str, premo.Chain], name: str, method: str
) -> None:
    chain = chains[name]
    rng = np.random.default_rng(sum(map(ord, name + method)))
    listed = np.asarray(chain.model.configs, dtype=float)
    targets = (
        np.concatenate([listed[:1], random_configs(chain, 1, rng)])
        if listed.size
        else (random_configs(chain, 2, rng))
    )
    for target in targets:
        alone = chain.bounds(target[None], method=method)
        for size in (3, 6):
            batch = random_configs(chain, size, rng)
            pos = int(rng.integers(0, size + 1))
            batch = np.insert(batch, pos, target, axis=0)
            whole = chain.bounds(batch, method=method)
            assert_member_equals_alone(whole, pos, alone)


def test_the_listed_configurations_are_the_same_one_by_one(chains: dict[str, premo.Chain]) -> None:
    """Every listed configuration of the helical-joint and axis-tilt models (the cases that
    differed most before) against its bound alone, for the refinement."""
    for name in ("screw_joint", "uncertain_axis_tilt"):
        chain = chains[name]
        listed = chain.configurations()  # the file's values, enclosed exactly
        whole = chain.bounds(listed, method="auto")
        for i in range(len(listed)):
            assert_member_equals_alone(whole, i, chain.bounds(listed[i], method="auto"))


def test_no_work_budget_is_the_mean_value_form_bit_for_bit(chains: dict[str, premo.Chain]) -> None:
    """With ``work=0`` the refinement stops after its first round, which is the mean-value
    form on the whole box: the flat (configuration, sub-box) batch gives the same bits as
    the configurations-by-boxes layout."""
    for name in ("puma560", "screw_joint", "microassembly_5dof"):
        chain = chains[name]
        a = chain.bounds(None, method="auto", work=0)
        b = chain.bounds(None, method="mean-value")
        for field in ("transform", "position", "orientation_error"):
            assert same_bits(getattr(a, field), getattr(b, field))


def test_more_work_never_loosens_and_the_default_refines(chains: dict[str, premo.Chain]) -> None:
    chain = chains["uncertain_axis_tilt"]
    steps = [chain.bounds(None, method="auto", work=w) for w in (0, 40, 400, refine.WORK)]
    for coarse, fine in itertools.pairwise(steps):
        assert np.all(sets.subset(fine.position, coarse.position))
    # the +/- 8 deg tilt needs both tilt components split (thesis 5.2): the default
    # budget takes the y width from about 1.5x to within 1 % of the Monte Carlo hull
    mc = chain.monte_carlo(None, samples=1500, rng=1)
    hull = mc.hull()
    ratio = (steps[-1].position.hi - steps[-1].position.lo)[:, 1] / (hull.hi - hull.lo)[:, 1]
    assert np.all(ratio >= 1.0) and np.max(ratio) <= 1.006
    natural = chain.bounds(None, method="natural").position
    assert np.max((natural.hi - natural.lo)[:, 1] / (hull.hi - hull.lo)[:, 1]) > 1.3


def test_time_budget_is_deprecated_and_read_as_work(chains: dict[str, premo.Chain]) -> None:
    chain = chains["screw_joint"]
    with pytest.warns(DeprecationWarning, match=r"budget.*deprecated.*work="):
        old = chain.bounds(None, method="auto", budget=0.0)
    assert same_bits(old.position, chain.bounds(None, method="auto", work=0).position)
    with pytest.warns(DeprecationWarning):
        default = chain.bounds(None, method="auto", budget=0.01)
    assert same_bits(default.position, chain.bounds(None, method="auto").position)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        chain.bounds(None, method="auto")  # no warning without it


@pytest.mark.parametrize("work", [-1, 1.5, True])
def test_bad_work_budget_is_an_error(chains: dict[str, premo.Chain], work: Any) -> None:
    with pytest.raises(PremoError, match=r"work must be an integer >= 0"):
        chains["screw_joint"].bounds(None, method="auto", work=work)
