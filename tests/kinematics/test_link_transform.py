"""Chain.link_transform: the chain's elements between two links, composed."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import premo
from premo.interval import Interval
from premo.interval.ctx import fp, iv
from premo.kinematics import joints as J

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _flat(g: tuple[Any, Any], n: int) -> np.ndarray:
    rot, t = g
    return np.stack(
        [np.broadcast_to(x, (n,)) for x in [*(x for row in rot for x in row), *t]], axis=-1
    )


def _entries(g: tuple[Any, Any]) -> list[Any]:
    return [*(x for row in g[0] for x in row), *g[1]]


@pytest.mark.parametrize("name", ["puma560", "microassembly_5dof", "fixture_stackup", "ppr_stage"])
def test_split_anywhere_composes_to_the_pose(name: str) -> None:
    chain = premo.load_model(EXAMPLES / f"{name}.yaml")
    rng = np.random.default_rng(1)
    P = chain.lo + (chain.hi - chain.lo) * rng.uniform(size=(50, chain.n_parameters))
    Q = rng.uniform(-1.0, 1.0, (50, chain.n_joints))
    pose = _flat(chain.pose(fp, P, Q), 50)
    for link in [None, *range(chain.n_joints), "tool"]:
        head = chain.link_transform(fp, P, Q, None, link)
        tail = chain.link_transform(fp, P, Q, link, "tool")
        np.testing.assert_allclose(_flat(J.compose(head, tail), 50), pose, atol=1e-9)
    # the whole chain is the pose, bit for bit, on intervals too
    box = chain.parameter_box().reshape(1, -1)
    qi = Interval(Q[:1], Q[:1])
    a = chain.pose(iv, box, qi)
    b = chain.link_transform(iv, box, qi, None, "tool")
    for x, y in zip(_entries(a), _entries(b), strict=True):
        xi = x if isinstance(x, Interval) else Interval(x, x)
        yi = y if isinstance(y, Interval) else Interval(y, y)
        assert np.array_equal(xi.lo, yi.lo) and np.array_equal(xi.hi, yi.hi)
