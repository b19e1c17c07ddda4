"""The arithmetic contexts: every one implements its protocol completely, and the parts that
code written once relies on (folding of exact constants, a second enclosure, the matrix
exponential of duals) mean the same thing in each."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.design.graph import constant as node_constant
from premo.design.trace import graph_ctx
from premo.interval import Interval, dual
from premo.interval.ctx import Context, Elementwise, fp, iv
from premo.interval.dual import Dual, dual_ctx, seed
from premo.interval.sparse_dual import SparseDual, sparse_dual_ctx


def _members(protocol: type) -> set[str]:
    return {n for n in dir(protocol) if not n.startswith("_")} | set(protocol.__annotations__)


@pytest.mark.parametrize("ctx", [fp, iv, dual_ctx, graph_ctx], ids=lambda c: c.name)
def test_every_context_implements_the_whole_protocol(ctx: Context) -> None:
    for name in _members(Context):
        assert hasattr(ctx, name), f"{ctx.name} lacks {name}"
        if name != "name":
            assert callable(getattr(ctx, name)), f"{ctx.name}.{name}"


def test_the_sparse_duals_implement_the_elementwise_part() -> None:
    for name in _members(Elementwise):
        assert hasattr(sparse_dual_ctx, name), name


def _point(x: float) -> Interval:
    return Interval(np.full(3, x), np.full(3, x))


@pytest.mark.parametrize("c", [0.0, 1.0, -1.0])
def test_exact_unit_constants_fold_to_floats_in_every_context(c: float) -> None:
    assert type(iv.fold(_point(c))) is float and iv.fold(_point(c)) == c
    assert dual_ctx.fold(Dual(_point(c), None)) == c
    zero_grad = Interval(np.zeros((2, 3)), np.zeros((2, 3)))
    assert dual_ctx.fold(Dual(_point(c), zero_grad)) == c
    assert type(graph_ctx.fold(node_constant(c))) is float and graph_ctx.fold(node_constant(c)) == c
    assert sparse_dual_ctx.fold(SparseDual(_point(c), {})) == c


def test_other_values_do_not_fold() -> None:
    half = _point(0.5)
    assert iv.fold(half) is half
    wide = Interval(np.full(3, 1.0), np.full(3, np.nextafter(1.0, 2.0)))
    assert iv.fold(wide) is wide
    moving = Dual(_point(1.0), Interval(np.ones((1, 3)), np.ones((1, 3))))
    assert dual_ctx.fold(moving) is moving
    floats = np.ones(3)
    assert fp.fold(floats) is floats  # float batches are not searched for constants
    x = SparseDual.variable(_point(1.0), 0)
    assert sparse_dual_ctx.fold(x) is x


def test_meet_intersects_enclosures_and_computes_the_other_only_then() -> None:
    a = Interval(np.array([0.0, 1.0]), np.array([2.0, 3.0]))
    b = Interval(np.array([1.0, 0.0]), np.array([5.0, 2.0]))
    got = iv.meet(a, lambda: b)
    np.testing.assert_array_equal(got.lo, [1.0, 1.0])
    np.testing.assert_array_equal(got.hi, [2.0, 2.0])

    def never() -> Any:
        raise AssertionError("computed although not used")

    for ctx, x in ((fp, np.ones(2)), (iv, 1.0), (dual_ctx, Dual(a, None)), (graph_ctx, 1.0)):
        assert ctx.meet(x, never) is x


def test_batch_broadcasts_floats_only() -> None:
    assert fp.batch(0.0, (4,)).shape == (4,)
    assert iv.batch(0.0, (4,)) == 0.0


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31), st.floats(0.0, 1e-3))
def test_the_dual_matrix_exponential_encloses_the_frechet_derivative(seed_: int, h: float) -> None:
    rng = np.random.default_rng(seed_)
    n = 3
    a0 = rng.normal(size=(n, n))
    e = rng.normal(size=(n, n))
    t = Interval(np.array([[-h]]), np.array([[h]]))  # one parameter t in [-h, h]
    d = seed(t, [0])[..., 0]
    cols = [
        dual_ctx.stack([d * float(e[i, j]) + float(a0[i, j]) for i in range(n)], axis=-1)
        for j in range(n)
    ]
    m = dual_ctx.stack(cols, axis=-1)  # (1, n, n): entries a0 + t e
    out = dual_ctx.expm(m)
    grad = dual.gradient(out)
    assert grad is not None
    for tau in (-h, 0.0, h, rng.uniform(-h, h)):
        a = a0 + tau * e
        value, frechet = scipy.linalg.expm_frechet(a, e)
        tol = 1e-12 * (1 + np.abs(value))
        assert np.all(out.x.lo[0] <= value + tol) and np.all(value - tol <= out.x.hi[0])
        tol = 1e-12 * (1 + np.abs(frechet))
        assert np.all(grad.lo[0, 0] <= frechet + tol) and np.all(frechet - tol <= grad.hi[0, 0])


def test_the_mean_value_form_encloses_a_quadratic_tightly() -> None:
    # f(x) = x (1 - x) on [0.2, 0.3]: range [0.16, 0.21]; the form is
    # f(0.25) + [0.4, 0.6] [-0.05, 0.05] = [0.1575, 0.2175]
    box = Interval(np.array([[0.2]]), np.array([[0.3]]))
    centre = Interval(np.array([[0.25]]), np.array([[0.25]]))

    def f(ctx: Elementwise, P: Any) -> list[Any]:
        x = P[..., 0]
        return [x * (1.0 - x)]

    (value,), (jac,) = dual.mean_value(f, box, centre, [0])
    assert jac is not None
    np.testing.assert_allclose([value.lo[0], value.hi[0]], [0.1575, 0.2175], rtol=1e-14)
    np.testing.assert_allclose([jac.lo[0, 0], jac.hi[0, 0]], [0.4, 0.6], rtol=1e-14)
