"""The fused compiled chain kernel against the generic interval code, bit for bit.

The generic code of :mod:`premo.kinematics.joints` still runs on any context that is not
the plain interval context; a subclass of :class:`IntervalContext` (same arithmetic, other
type) therefore evaluates the chain the way it was evaluated before the kernel, and is the
reference here: the kernel must give the same endpoints (and the same exact floats) on the
bundled models, on random chains (fixtures, helical joints, eccentric axes, expressions
included) and in both rounding modes; one configuration alone must give the bits it gets in a batch;
and float poses of points of the box must lie inside the enclosures.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import premo
from premo.interval import Interval
from premo.interval import rounding as r
from premo.interval.ctx import IntervalContext, iv

ROOT = Path(__file__).resolve().parents[2]
MODELS = sorted((ROOT / "examples").glob("*.yaml")) + sorted(
    (ROOT / "premo" / "data" / "models").glob("*.yaml")
)


class Reference(IntervalContext):
    """The interval context by another type: the chain's generic code."""


ref = Reference()


def _same(a: Any, b: Any) -> bool:
    """Equal entries: the same exact float, or intervals with the same endpoints."""
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, float) and isinstance(b, float) and a == b
    shape = np.broadcast_shapes(a.shape, b.shape)
    a, b = a.broadcast_to(shape), b.broadcast_to(shape)
    return np.array_equal(a.lo, b.lo, equal_nan=True) and np.array_equal(a.hi, b.hi, equal_nan=True)


def _flat(rot: Any, t: Any) -> list[Any]:
    return [*rot[0], *rot[1], *rot[2], *t]


def sub_boxes(chain: premo.Chain, k: int, seed: int = 0) -> Interval:
    """``k`` random sub-boxes of the parameter box (and the box itself as the first)."""
    rng = np.random.default_rng(seed)
    width = chain.hi - chain.lo
    lo = chain.lo + 0.9 * width * rng.random((k, chain.n_parameters))
    hi = np.minimum(lo + 0.1 * width, chain.hi)
    lo[0], hi[0] = chain.lo, chain.hi
    return Interval(lo, hi)


def _check(chain: premo.Chain, boxes: Interval, Q: Interval) -> None:
    got = _flat(*chain.pose(iv, boxes, Q))
    want = _flat(*chain.pose(ref, boxes, Q))
    assert all(_same(a, b) for a, b in zip(got, want, strict=True))
    for start in (None, *range(-1, chain.n_joints)):
        got_p = chain.position(iv, boxes, Q, start=start)
        want_p = chain.position(ref, boxes, Q, start=start)
        assert all(_same(a, b) for a, b in zip(got_p, want_p, strict=True)), start
    rot, t, p = chain.pose_and_position(iv, boxes, Q)
    want_all = [*want, *chain.position(ref, boxes, Q)]
    assert all(_same(a, b) for a, b in zip([*_flat(rot, t), *p], want_all, strict=True))
    links: list[int | str | None] = [None, *range(chain.n_joints), "tool"]
    for i, a in enumerate(links):
        for b in links[i:]:
            got_l = _flat(*chain.link_transform(iv, boxes, Q, a, b))
            want_l = _flat(*chain.link_transform(ref, boxes, Q, a, b))
            assert all(_same(x, y) for x, y in zip(got_l, want_l, strict=True)), (a, b)


@pytest.mark.parametrize("mode", ["fast", "tight"])
@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_bundled_models_bit_for_bit(path: Path, mode: r.Mode) -> None:
    chain = premo.load_model(path)
    q = chain.configs_internal(None)
    with r.rounding_mode(mode):
        _check(chain, sub_boxes(chain, 7), Interval(q[:, None, :], q[:, None, :]))
        # one box against many configurations, and the float configurations as given
        _check(chain, chain.parameter_box(), Interval(q, q))
        got = _flat(*chain.pose(iv, sub_boxes(chain, 3), q[:1]))
        want = _flat(*chain.pose(ref, sub_boxes(chain, 3), q[:1]))
        assert all(_same(a, b) for a, b in zip(got, want, strict=True))


finite = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
tol = st.floats(0.0, 0.05, allow_nan=False)


@st.composite
def joint(draw: Any, name: str) -> dict[str, Any]:
    kind = draw(st.sampled_from(["revolute", "prismatic", "helical"]))
    axis = draw(st.sampled_from([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], None]))
    if axis is None:
        axis = [draw(finite) for _ in range(3)]
        axis[draw(st.integers(0, 2))] = 1.0
    j: dict[str, Any] = {"name": name, "type": kind, "axis": axis}
    if draw(st.booleans()):
        j["axis_tol"] = [draw(tol) for _ in range(3)]
    j["value_tol"] = draw(tol)
    if kind != "prismatic":
        j["point"] = [draw(finite) for _ in range(3)]
        if draw(st.booleans()):
            j["point_tol"] = [draw(tol) for _ in range(3)]
        if kind == "revolute" and draw(st.integers(0, 4)) == 0:
            j["eccentricity"] = draw(st.floats(0.0, 0.01))
    if kind == "helical":
        j["pitch"] = draw(st.floats(-0.2, 0.2, allow_nan=False))
        j["pitch_tol"] = draw(tol)
    return j


@st.composite
def chains(draw: Any) -> tuple[premo.Chain, np.ndarray]:
    n = draw(st.integers(1, 4))
    model: dict[str, Any] = {
        "name": "random chain",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [draw(joint(f"j{i}")) for i in range(n)],
        "tool": {"point": [draw(finite) for _ in range(3)]},
    }
    if draw(st.booleans()):
        model["tool"]["point_tol"] = [draw(tol) for _ in range(3)]
    chain = premo.load_model(model)
    configs = np.array([[draw(st.floats(-4.0, 4.0)) for _ in range(n)] for _ in range(3)])
    return chain, configs


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains(), st.sampled_from(["fast", "tight"]))
def test_random_chains_bit_for_bit(case: tuple[premo.Chain, np.ndarray], mode: r.Mode) -> None:
    chain, q = case
    with r.rounding_mode(mode):
        _check(chain, sub_boxes(chain, 5), Interval(q[:, None, :], q[:, None, :]))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(chains(), st.integers(0, 2**32 - 1))
def test_batch_equals_scalar_and_contains_samples(
    case: tuple[premo.Chain, np.ndarray], seed: int
) -> None:
    chain, q = case
    boxes = sub_boxes(chain, 6, seed)
    Q = Interval(q[:, None, :], q[:, None, :])
    rot, t, p = chain.pose_and_position(iv, boxes, Q)
    batch = [x.broadcast_to((3, 6)) if isinstance(x, Interval) else x for x in [*_flat(rot, t), *p]]
    # a configuration alone gets the bits it gets among others (the folding of exact
    # entries is decided over the parameter boxes, which are the same here)
    for i in range(3):
        one_r, one_t, one_p = chain.pose_and_position(iv, boxes, Interval(q[i], q[i]))
        for a, b in zip(batch, [*_flat(one_r, one_t), *one_p], strict=True):
            assert _same(a if isinstance(a, float) else a[i], b)
    # float poses at points of the boxes lie inside (to the float pose's own rounding)
    rng = np.random.default_rng(seed)
    u = rng.random((20, 6, chain.n_parameters))
    pts = boxes.lo + (boxes.hi - boxes.lo) * u  # (20, 6, n)
    g = chain.forward(q, parameters=pts)  # (3, 20, 6, 4, 4)
    got = [*_flat(rot, t)]
    for idx, x in enumerate(got):
        x = x if isinstance(x, Interval) else Interval(np.array(x), np.array(x))
        x = x.broadcast_to((3, 6))
        row, col = (idx // 3, idx % 3) if idx < 9 else (idx - 9, 3)
        val = g[..., row, col]
        slack = 1e-12 * max(1.0, float(np.max(np.abs(val))))
        assert np.all(val >= x.lo[:, None, :] - slack) and np.all(val <= x.hi[:, None, :] + slack)
    for i, x in enumerate(p):
        x = x if isinstance(x, Interval) else Interval(np.array(x), np.array(x))
        x = x.broadcast_to((3, 6))
        val = g[..., i, 3]
        slack = 1e-12 * max(1.0, float(np.max(np.abs(val))))
        assert np.all(val >= x.lo[:, None, :] - slack) and np.all(val <= x.hi[:, None, :] + slack)
