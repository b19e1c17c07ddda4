"""Expression graphs: one walk through the contexts, the Jacobian of sparse duals against
closed forms, the traced chain against the chain, and the names that moved."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from two_link_arm import planar_two_link

import premo
import premo.design
from premo.design import Function, constant, cos, sin, sqr, variables
from premo.design.trace import NodeVector, graph_ctx
from premo.interval import Interval
from premo.interval.ctx import fp, iv

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _arm() -> Function:
    return planar_two_link(unknown_links=True).function


def test_the_jacobian_of_the_arm_is_its_closed_form() -> None:
    rng = np.random.default_rng(3)
    pts = np.column_stack(
        [rng.uniform(-3, 3, 50), rng.uniform(-3, 3, 50), rng.uniform(0.5, 2, (50, 2))]
    )
    values, jac = _arm().jacobian(Interval(pts, pts.copy()))
    t1, t2, l1, l2 = pts.T
    s1, c1, s12, c12 = np.sin(t1), np.cos(t1), np.sin(t1 + t2), np.cos(t1 + t2)
    want = np.stack(
        [
            np.stack([-l1 * s1 - l2 * s12, -l2 * s12, c1, c12], axis=-1),
            np.stack([l1 * c1 + l2 * c12, l2 * c12, s1, s12], axis=-1),
        ],
        axis=-2,
    )
    tol = 1e-13 * (1 + np.abs(want))
    assert np.all(jac.lo <= want + tol) and np.all(want - tol <= jac.hi)
    assert np.all(jac.hi - jac.lo <= 1e-13 * (1 + np.abs(want)))
    x = l1 * c1 + l2 * c12
    assert np.all((values.lo[:, 0] <= x + 1e-13) & (x - 1e-13 <= values.hi[:, 0]))


def test_one_walk_on_every_context() -> None:
    x, y = variables(2)
    f = Function([sqr(x) * sin(y) - 2.0 * x, cos(x + y) + constant(Interval(0.1, 0.2))], 2)
    pts = np.array([[0.3, -1.2], [2.0, 0.5], [-1.0, 4.0]])
    vals = f.walk(fp, [pts[:, 0], pts[:, 1]])
    got = np.stack([np.broadcast_to(vals[i], (3,)) for i in f.out], axis=-1)
    np.testing.assert_array_equal(got, f.evaluate_points(pts))
    box = Interval(pts - 0.01, pts + 0.01)
    nat = f.evaluate(box)
    ivals = f.walk(iv, [box[:, 0], box[:, 1]])
    for j, i in enumerate(f.out):
        np.testing.assert_array_equal(ivals[i].lo, nat.lo[:, j])
    # the sparse duals' values are the natural extension, bit for bit
    values, _ = f.jacobian(box)
    np.testing.assert_array_equal(values.lo, nat.lo)
    np.testing.assert_array_equal(values.hi, nat.hi)


def test_the_traced_chain_is_the_chain() -> None:
    chain = premo.load_model(EXAMPLES / "two_link_sivia.yaml")
    n = chain.n_parameters
    # the toleranced parameters are variables, the fixed numbers constants (exact axes)
    items = [
        v if chain.toleranced[i] else constant(Interval(chain.lo[i], chain.hi[i]))
        for i, v in enumerate(variables(n))
    ]
    Q = np.array([0.3, -0.4])
    p = chain.position(graph_ctx, NodeVector(items), Interval(Q, Q.copy()))
    f = Function([premo.design.graph.as_node(c) for c in p[:2]], n)
    rng = np.random.default_rng(0)
    P = chain.lo + (chain.hi - chain.lo) * rng.random((20, n))
    want = np.stack(chain.position(fp, P, Q)[:2], axis=-1)
    np.testing.assert_allclose(f.evaluate_points(P), want, rtol=1e-13, atol=1e-13)
    enclosure = f.evaluate(Interval(P, P.copy()))
    assert np.all((enclosure.lo <= want) & (want <= enclosure.hi))


def test_a_constant_node_holds_one_interval() -> None:
    with pytest.raises(ValueError, match="one interval, got shape"):
        constant(Interval(np.zeros(2), np.ones(2)))


def test_the_names_that_moved() -> None:
    with pytest.warns(DeprecationWarning, match=r"premo\.design\.Expr is deprecated"):
        assert premo.design.Expr is premo.design.Node
    with pytest.raises(AttributeError, match=r"examples/two_link_arm\.py"):
        premo.design.planar_two_link  # noqa: B018
