"""First-order Taylor models: closed-form ranges, mpmath's interval functions, and sampled
points of random polynomials, normalisations and trigonometric compositions, in both rounding
modes."""

from __future__ import annotations

import functools
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import premo.interval as piv
from premo.interval import Interval
from premo.interval import taylor as tm
from premo.interval.ctx import fp

MODES = ("fast", "tight")
ctx = tm.taylor_ctx

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
radius = st.floats(0.0, 2.0, allow_nan=False, allow_infinity=False)


def _box(lo: list[float], hi: list[float]) -> Interval:
    return Interval(np.array(lo, dtype=float), np.array(hi, dtype=float))


def _variables(lo: list[float], hi: list[float]) -> list[tm.Taylor]:
    """The box's coordinates as Taylor models in all of them."""
    P = tm.seed(_box(lo, hi), list(range(len(lo))))
    return [P[..., i] for i in range(len(lo))]


def _mp(x: float) -> mpmath.mpf:
    return mpmath.mpf(x)


@pytest.mark.parametrize("mode", MODES)
@settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(a=finite, w=radius)
def test_square_minus_x_holds_the_exact_range_within_rad_squared(
    mode: str, a: float, w: float
) -> None:
    """``x^2 - x`` on ``[a, a + w]``: the exact range (mpmath, closed form: the ends and
    the vertex at 1/2) lies in the model's, which is wider by at most ``2 rad^2`` (the
    square's remainder ``[0, rad^2]`` at one end) and a few ulps."""
    b = a + w
    with piv.rounding_mode(mode):  # type: ignore[arg-type]
        (x,) = _variables([a], [b])
        y = (ctx.sqr(x) - x).range()
    with mpmath.workprec(300):  # exact for these doubles
        f = [_mp(v) ** 2 - _mp(v) for v in (a, b)]
        if a < 0.5 < b:
            f.append(mpmath.mpf(-0.25))
        lo, hi = min(f), max(f)
        assert _mp(float(y.lo)) <= lo and hi <= _mp(float(y.hi))
        rad = (_mp(b) - _mp(a)) / 2
        excess = (_mp(float(y.hi)) - _mp(float(y.lo))) - (hi - lo)
        assert excess <= 2 * rad**2 + 1e-12 * (1 + abs(hi) + abs(lo))


@pytest.mark.parametrize("mode", MODES)
@settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(a=st.floats(-10.0, 10.0), w=st.floats(0.0, 0.1))
def test_sin_and_cos_of_a_small_box_hold_mpmath_iv(mode: str, a: float, w: float) -> None:
    """sin and cos on ``[a, a + w]``: mpmath's interval result lies inside the model's
    range, which is at most second order wider (``rad^2 / 2 * 2`` and ulps)."""
    b = a + w
    with piv.rounding_mode(mode):  # type: ignore[arg-type]
        (x,) = _variables([a], [b])
        got = [ctx.sin(x).range(), ctx.cos(x).range(), ctx.vers(x).range()]
    prec = mpmath.iv.prec
    mpmath.iv.prec = 160  # mpmath's interval context has its own precision
    try:
        xi = mpmath.iv.mpf([a, b])
        # 1 - cos as 2 sin^2(x/2): without the cancellation, tight near 0
        want = [mpmath.iv.sin(xi), mpmath.iv.cos(xi), 2 * mpmath.iv.sin(xi / 2) ** 2]
        rad = (mpmath.iv.mpf(b) - mpmath.iv.mpf(a)).b / 2
        for g, e in zip(got, want, strict=True):
            assert mpmath.iv.mpf(float(g.lo)).a <= e.a and e.b <= mpmath.iv.mpf(float(g.hi)).b
            excess = (mpmath.iv.mpf(float(g.hi)) - mpmath.iv.mpf(float(g.lo))).b - (e.b - e.a)
            assert excess <= rad**2 + 1e-13  # and the libm widening of a few ulps
    finally:
        mpmath.iv.prec = prec


@pytest.mark.parametrize("mode", MODES)
@settings(deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
@given(
    centre=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3),
    rads=st.lists(st.floats(0.0, 0.3), min_size=3, max_size=3),
    seed=st.integers(0, 2**31),
)
def test_compositions_hold_sampled_points(
    mode: str, centre: list[float], rads: list[float], seed: int
) -> None:
    """A composition of every operation (products of shared variables, sqrt, division,
    normalisation, sin, cos, vers) holds its float value at sampled points and corners."""
    lo = [c - r for c, r in zip(centre, rads, strict=True)]
    hi = [c + r for c, r in zip(centre, rads, strict=True)]

    def f(c: Any, x: Any, y: Any, z: Any) -> list[Any]:
        u = c.normalize(c.stack([x, y, c.sqr(z) + 1.0], axis=-1))
        t = x * y - c.sin(x) * c.cos(z) + c.vers(y) * 3.0
        q = c.sqrt(c.sqr(x) + 1.0) / (c.sqr(y) + 2.0)
        return [u[..., 0], u[..., 1], u[..., 2], t, q, t * q - x]

    with piv.rounding_mode(mode):  # type: ignore[arg-type]
        models = f(ctx, *_variables(lo, hi))
        ranges = [tm.enclosure(m) for m in models]
        again = tm.enclose(
            lambda c, P: f(c, P[..., 0], P[..., 1], P[..., 2]), _box(lo, hi), [0, 1, 2]
        )
    for a, b in zip(ranges, again, strict=True):
        assert np.array_equal(a.lo, b.lo) and np.array_equal(a.hi, b.hi)
    rng = np.random.default_rng(seed)
    pts = np.array(lo) + (np.array(hi) - np.array(lo)) * rng.random((400, 3))
    corners = np.array([[(hi if (k >> i) & 1 else lo)[i] for i in range(3)] for k in range(8)])
    pts = np.concatenate([pts, corners])
    vals = f(fp, pts[:, 0], pts[:, 1], pts[:, 2])
    for rg, v in zip(ranges, vals, strict=True):
        v = np.asarray(v, dtype=float)
        slack = 1e-12 * (1 + np.abs(v))  # the float evaluation's own rounding
        assert np.all(v >= rg.lo - slack) and np.all(v <= rg.hi + slack)


def test_products_keep_the_correlation_that_intervals_lose() -> None:
    """``x y - y x`` is 0 up to the remainders: width ``4 rad_x rad_y``, where interval
    arithmetic gives twice the product's width."""
    x, y = _variables([1.0, 2.0], [1.2, 2.2])
    w = (x * y - y * x).range()
    assert float(w.hi - w.lo) <= 4 * 0.1 * 0.1 * (1 + 1e-12)
    xi, yi = _box([1.0], [1.2]), _box([2.0], [2.2])
    wi = xi * yi - yi * xi
    assert float(wi.hi[0] - wi.lo[0]) >= 2 * (1.2 * 2.2 - 1.0 * 2.0) * (1 - 1e-12)


def test_fold_meet_and_stack_of_constants() -> None:
    """A model without linear part or remainder folds to its constant; meet keeps the
    narrower of two enclosures; stacking a model with constants keeps each entry."""
    (x,) = _variables([0.0], [1.0])
    zero = x * 0.0
    assert ctx.fold(zero) == 0.0
    a, b = ctx.sqr(x), x * x
    widths = [float(t.range().hi - t.range().lo) for t in (a, b)]
    for u, v in ((a, b), (b, a)):
        narrow = ctx.meet(u, functools.partial(lambda t: t, v)).range()
        assert float(narrow.hi - narrow.lo) == min(widths)
    v = ctx.stack([x, 1.0, Interval(np.array(2.0), np.array(3.0))], axis=-1)
    assert v.shape == (3,)
    r1, r2 = tm.enclosure(v[..., 1]), tm.enclosure(v[..., 2])
    joined = v.model()  # one model of shape (3,): the constants exact in it too
    assert joined.shape == (3,)
    both = joined.range()
    assert float(both.lo[1]) == 1.0 and float(both.hi[1]) == 1.0
    assert float(both.lo[2]) == 2.0 and float(both.hi[2]) == 3.0
    assert float(r1.lo) == 1.0 and float(r1.hi) == 1.0
    assert float(r2.lo) == 2.0 and float(r2.hi) == 3.0


def test_division_by_a_range_holding_zero_is_the_whole_line() -> None:
    """``1 / x`` over a box through 0: no finite enclosure, so the whole line (never a
    wrong finite one)."""
    (x,) = _variables([-1.0], [1.0])
    y = (1.0 / x).range()
    assert y.lo == -np.inf and y.hi == np.inf


@pytest.mark.parametrize("mode", MODES)
@settings(deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(
    centre=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
    rads=st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3),
    seed=st.integers(0, 2**31),
)
def test_unit_vectors_hold_sampled_directions(
    mode: str, centre: list[float], rads: list[float], seed: int
) -> None:
    """``v / |v|`` over any box (near or around the zero vector too: then unbounded)
    holds the directions of sampled points and corners."""
    lo = [c - r for c, r in zip(centre, rads, strict=True)]
    hi = [c + r for c, r in zip(centre, rads, strict=True)]
    with piv.rounding_mode(mode):  # type: ignore[arg-type]
        u = ctx.normalize(ctx.stack(_variables(lo, hi), axis=-1))
        ranges = [tm.enclosure(u[..., i]) for i in range(3)]
    rng = np.random.default_rng(seed)
    pts = np.array(lo) + (np.array(hi) - np.array(lo)) * rng.random((300, 3))
    corners = np.array([[(hi if (k >> i) & 1 else lo)[i] for i in range(3)] for k in range(8)])
    pts = np.concatenate([pts, corners])
    norms = np.linalg.norm(pts, axis=1)
    pts, norms = pts[norms > 0], norms[norms > 0]
    for i, rg in enumerate(ranges):
        v = pts[:, i] / norms
        assert np.all(v >= rg.lo - 1e-12) and np.all(v <= rg.hi + 1e-12)


@pytest.mark.parametrize(
    "lo, hi", [(-np.inf, np.inf), (0.0, np.inf), (1.0, np.inf), (-np.inf, 0.0)]
)
def test_an_unbounded_box_gives_a_containing_range_not_an_empty_one(lo: float, hi: float) -> None:
    box = Interval(np.array([lo, 0.0]), np.array([hi, 1.0]))
    x = tm.seed(box, [0, 1])[..., 0]
    rng = (x - x).range()
    assert not bool(np.isnan(rng.lo).any()) and rng.lo <= 0.0 <= rng.hi
