"""The simplified trace: exact identities on the reals (checked against mpmath at 60
digits), sound interval enclosures, and the traced two-link arm paved exactly like the
hand-written one in every mode."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from two_link_arm import planar_two_link

import premo
from premo.design import Function, Node, cos, pave, sin, sqr, variables
from premo.design.graph import constant, point, topological
from premo.design.inverse import setup_inverse, solve_inverse
from premo.design.trace import simplify
from premo.interval import Interval

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
UNKNOWNS = {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)}
TARGET = {"x": (1.39, 1.41), "y": (1.19, 1.21)}
mpmath.mp.dps = 60


class MpContext:
    """Real arithmetic at 60 digits: the reference the rewritten graphs must equal. An
    uncertain constant takes its lower end, its nominal or its upper end (``pick``)."""

    name = "mpmath"

    def __init__(self, pick: int = 1) -> None:
        self.pick = pick

    def constant(self, nominal: float, lo: float, hi: float) -> Any:
        return mpmath.mpf((lo, nominal, hi)[self.pick])

    @staticmethod
    def sin(x: Any) -> Any:
        return mpmath.sin(x)

    @staticmethod
    def cos(x: Any) -> Any:
        return mpmath.cos(x)

    @staticmethod
    def sqr(x: Any) -> Any:
        return x * x


def _mp(f: Function, point: np.ndarray, pick: int = 1) -> list[Any]:
    ctx = MpContext(pick)
    vals = f.walk(ctx, [mpmath.mpf(float(v)) for v in point])  # type: ignore[arg-type]
    return [mpmath.mpf(vals[i]) for i in f.out]


def _uncertain(f: Function) -> bool:
    return any(n.op == "const" and point(n) is None for n in f.nodes)


X = variables(3)
# an uncertain constant (one real in a thin interval), shared where it is drawn
C = constant(Interval(0.0999, 0.1001))
LEAVES = st.sampled_from([*X, C, constant(0.5), constant(2.0), constant(-1.0)])


def _extend(children: st.SearchStrategy[Node]) -> st.SearchStrategy[Node]:
    unary = st.tuples(st.sampled_from([sin, cos, sqr, lambda e: -e]), children)
    binary = st.tuples(
        st.sampled_from([lambda a, b: a + b, lambda a, b: a - b, lambda a, b: a * b]),
        children,
        children,
    )
    return st.one_of(unary.map(lambda t: t[0](t[1])), binary.map(lambda t: t[0](t[1], t[2])))


EXPRS = st.recursive(LEAVES, _extend, max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(
    EXPRS,
    EXPRS,
    st.lists(st.floats(-2, 2), min_size=3, max_size=3),
    st.floats(0, 0.5),
)
def test_the_rewrite_is_the_same_function_and_encloses_it(
    e0: Node, e1: Node, centre: list[float], width: float
) -> None:
    outs, _ = simplify([e0, e1])
    before, after = Function([e0, e1], 3), Function(outs, 3)
    c = np.array(centre)
    box = Interval((c - width)[None], (c + width)[None])
    enclosure = after.evaluate(box)
    # an uncertain constant is one real number in its interval, which the rewrite may fold
    # with exact numbers into a new enclosure (whose nominal differs): the identity is
    # compared where there is none, the enclosure for every choice of that number
    exact = not (_uncertain(before) or _uncertain(after))
    rng = np.random.default_rng(0)
    for p in [c, *(c + width * rng.uniform(-1, 1, (8, 3)))]:
        point_box = after.evaluate(Interval(p[None], p[None].copy()))
        got = _mp(after, p)
        for pick in (0, 1, 2):
            want = _mp(before, p, pick)
            for j in range(2):
                tol = mpmath.mpf(10) ** -40 * (1 + abs(want[j]))
                if exact:
                    assert abs(got[j] - want[j]) <= tol  # the same real function
                # sound: both enclosures contain the real value (to mpmath's accuracy)
                for enc in (enclosure, point_box):
                    assert enc.lo[0, j] - tol <= want[j] <= enc.hi[0, j] + tol


def test_identities_fold_away() -> None:
    t, u, a = X
    outs, changed = simplify(
        [sqr(sin(t)) + sqr(cos(t)), (a + u) - a, 1.0 - 2.0 * sqr(sin(0.5 * t))]
    )
    assert changed
    assert [repr(o) for o in outs] == ["Interval(1.0, 1.0)", "x1", "cos(x0)"]


def test_a_planar_chain_becomes_sums_of_angles() -> None:
    spec = {
        "name": "three-link planar arm",
        "units": {"length": "unit", "angle": "rad"},
        "parameters": {n: {"nominal": 1, "tol": 0.001} for n in ("l1", "l2", "l3")},
        "joints": [
            {"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]},
            {"name": "b", "type": "revolute", "axis": [0, 0, 1], "point": ["l1", 0, 0]},
            {"name": "c", "type": "revolute", "axis": [0, 0, 1], "point": ["l1 + l2", 0, 0]},
        ],
        "tool": {"point": ["l1 + l2 + l3", 0, 0]},
    }
    chain = premo.load_model(spec)
    s = setup_inverse(chain, {"a": (0, 1), "b": (0, 1), "c": (0, 1)}, {"x": (1, 2)})
    assert s.separate is not None
    fn = s.separate.__self__.function
    # x = l1 cos a + l2 cos(a + b) + l3 cos(a + b + c): 3 cosines, no sine
    ops = [n.op for n in topological(fn.outputs)]
    assert ops.count("cos") == 3 and ops.count("sin") == 0 and fn.k == 6
    rng = np.random.default_rng(5)
    pts = rng.uniform(0, 1, (30, 6))
    pts[:, 3:] = rng.uniform(0.999, 1.001, (30, 3))
    a, b, c, l1, l2, l3 = pts.T
    want = l1 * np.cos(a) + l2 * np.cos(a + b) + l3 * np.cos(a + b + c)
    np.testing.assert_allclose(fn.evaluate_points(pts)[:, 0], want, rtol=1e-14)


def test_a_spatial_chain_is_kept_where_the_rewrite_is_no_smaller() -> None:
    chain = premo.load_model(EXAMPLES / "puma560.yaml")
    names = chain.model.joint_names[:3]
    s = setup_inverse(chain, {n: (0, 0.5) for n in names}, {"x": (0, 1), "y": (0, 1)})
    assert s.separate is not None
    rng = np.random.default_rng(2)
    u = rng.uniform(0, 0.5, (20, 3))
    box = Interval(u, u.copy())
    # the traced problem's natural form encloses the chain's own
    fn = s.separate.__self__
    got = fn.inclusion(box)
    ref = s.inclusion(box)
    mid = 0.5 * (ref.lo + ref.hi)
    assert np.all((got.lo <= mid) & (mid <= got.hi))


@pytest.mark.parametrize("mode", ["plain", "centered", "contract"])
def test_the_traced_arm_paves_like_the_hand_written_one(mode: str) -> None:
    arm = premo.load_model(EXAMPLES / "two_link_sivia.yaml")
    # the model's link box (1 +/- 0.001 rounded outward) as the hand-written nuisance
    l1, l2 = (
        Interval(arm.lo[i], arm.hi[i]) for i in (arm.names.index("l1"), arm.names.index("l2"))
    )
    hand = planar_two_link(l1, l2)
    eps = np.pi / 1800
    traced = solve_inverse(arm, UNKNOWNS, TARGET, eps, mode=mode)
    x0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
    y = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
    ref = pave(
        hand.inclusion,
        x0,
        y,
        eps,
        mode=mode,  # type: ignore[arg-type]
        contractor=hand.separate,
        centered=hand.centered,
    )
    assert traced.evaluated == ref.evaluated
    for part in ("inner", "boundary"):
        for end in ("lo", "hi"):
            np.testing.assert_array_equal(
                getattr(getattr(traced, part), end), getattr(getattr(ref, part), end)
            )
    assert traced.inner_volume == ref.inner_volume
