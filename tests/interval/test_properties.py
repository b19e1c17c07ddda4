"""Property tests of the interval core against a rigorous reference (Arb balls, 200 bits).

For random intervals ``X`` (and ``Y``) and random points ``x in X`` (``y in Y``), the value
``f(x)`` computed by python-flint's Arb at 200 bits must lie in premo's ``f(X)``: a result that
misses a reachable value is the worst defect an interval library can have. An Arb ball is a
certain enclosure of the exact value; the check fails when the ball lies certainly outside
premo's result, and the ball is asserted to be far narrower than a binary64 ulp, so a pass
means the exact value is inside. Inclusion isotonicity (``X subset Z => f(X) subset f(Z)``)
is checked on nested intervals. Both rounding modes are exercised.

The strategies favour the hard spots: huge and tiny magnitudes, subnormals, signed zeros,
infinite endpoints, intervals straddling zero, and the floats nearest ``k pi/2`` with their
neighbours (where sin, cos and tan have extrema, zeros and poles).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import premo.interval as iv
from premo.interval import Interval, elementary
from premo.interval import rounding as rnd

flint = pytest.importorskip("flint")
arb = flint.arb
flint.ctx.prec = 200

MAX = float(np.finfo(np.float64).max)
ETA = 5e-324
INF = math.inf
MODES = ("fast", "tight")
SETTINGS = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _near_half_pi_multiples() -> list[float]:
    """Floats nearest ``k pi/2`` (k small and large) and their two neighbours."""
    out: list[float] = []
    ks = [*range(-9, 10), 1000, -1001, 12345, 10**5 + 1, 10**6, -(10**6) - 3]
    for k in ks:
        c = float(arb.pi() * k / 2)  # nearest float (Arb's midpoint rounded)
        out += [math.nextafter(c, -INF), c, math.nextafter(c, INF)]
    return out


SPECIAL = [
    0.0,
    -0.0,
    ETA,
    -ETA,
    2.0**-1022,
    -(2.0**-1022),
    1e-300,
    -1e-300,
    0.5,
    1.0,
    -1.0,
    2.0,
    -2.0,
    math.nextafter(1.0, 2.0),
    math.nextafter(-1.0, -2.0),
    700.0,
    -745.0,
    1e300,
    -1e300,
    MAX,
    -MAX,
    rnd.TRIG_MAX_ARG,
    math.nextafter(rnd.TRIG_MAX_ARG, INF),
    *_near_half_pi_multiples(),
]

finite = st.one_of(
    st.sampled_from(SPECIAL),
    st.floats(-10.0, 10.0),
    st.floats(-1e-300, 1e-300),
    st.floats(allow_nan=False, allow_infinity=False),
)
endpoint = st.one_of(finite, finite, finite, st.sampled_from([INF, -INF]))


@st.composite
def intervals(draw: st.DrawFn) -> tuple[float, float]:
    """Endpoints of a nonempty interval (possibly unbounded)."""
    a, b = draw(endpoint), draw(endpoint)
    lo, hi = (a, b) if a <= b else (b, a)
    if lo == INF:
        lo = MAX
    if hi == -INF:
        hi = -MAX
    return lo, hi


def _point_in(draw: st.DrawFn, lo: float, hi: float) -> float:
    flo = max(lo, -MAX)
    fhi = min(hi, MAX)
    if flo == fhi:
        return draw(st.sampled_from([flo, fhi]))
    return draw(
        st.one_of(st.just(flo), st.just(fhi), st.floats(flo, fhi), st.sampled_from(SPECIAL)).filter(
            lambda p: flo <= p <= fhi
        )
    )


@st.composite
def interval_with_point(draw: st.DrawFn) -> tuple[float, float, float]:
    lo, hi = draw(intervals())
    return lo, hi, _point_in(draw, lo, hi)


@st.composite
def nested(draw: st.DrawFn) -> tuple[float, float, float, float]:
    """``(lo, hi, zlo, zhi)`` with ``[lo, hi]`` a subset of ``[zlo, zhi]``."""
    zlo, zhi = draw(intervals())
    p, q = _point_in(draw, zlo, zhi), _point_in(draw, zlo, zhi)
    lo, hi = min(p, q), max(p, q)
    # sometimes keep an infinite end of the outer interval
    if draw(st.booleans()):
        lo = zlo if zlo < INF else lo
    if draw(st.booleans()):
        hi = zhi if zhi > -INF else hi
    return lo, hi, zlo, zhi


# ------------------------------------------------------------------ reference values
def _in(y: Any, res: Interval) -> tuple[bool, str]:
    """Whether the Arb ball ``y`` is (not certainly outside) the 0-d interval ``res``."""
    lo, hi = float(res.lo), float(res.hi)
    if math.isnan(lo):
        return False, "premo gives the empty set"
    # the ball must be far narrower than an ulp, or "not certainly outside" is no test
    mid = abs(float(y.mid()))
    assert float(y.rad()) <= max(mid * 2.0**-150, 2.0**-1100), f"reference too wide: {y}"
    below = lo != -INF and y < arb(lo)
    above = hi != INF and y > arb(hi)
    return not (below or above), f"exact {y} not in [{lo!r}, {hi!r}]"


# name -> (premo function, arity, Arb function, domain of the points)
Ref = tuple[Callable[..., Interval], int, Callable[..., Any], Callable[..., bool]]
ANY: Callable[..., bool] = lambda *p: True  # noqa: E731
REFS: dict[str, Ref] = {
    "neg": (iv.neg, 1, lambda x: -x, ANY),
    "add": (iv.add, 2, lambda x, y: x + y, ANY),
    "sub": (iv.sub, 2, lambda x, y: x - y, ANY),
    "mul": (iv.mul, 2, lambda x, y: x * y, ANY),
    "div": (iv.div, 2, lambda x, y: x / y, lambda x, y: y != 0),
    "recip": (iv.recip, 1, lambda x: 1 / x, lambda x: x != 0),
    "sqr": (iv.sqr, 1, lambda x: x * x, ANY),
    "sqrt": (iv.sqrt, 1, lambda x: x.sqrt(), lambda x: x >= 0),
    "exp": (iv.exp, 1, lambda x: x.exp(), ANY),
    "log": (iv.log, 1, lambda x: x.log(), lambda x: x > 0),
    "sin": (iv.sin, 1, lambda x: x.sin(), ANY),
    "cos": (iv.cos, 1, lambda x: x.cos(), ANY),
    "tan": (iv.tan, 1, lambda x: x.tan(), ANY),
    "asin": (iv.asin, 1, lambda x: x.asin(), lambda x: -1 <= x <= 1),
    "acos": (iv.acos, 1, lambda x: x.acos(), lambda x: -1 <= x <= 1),
    "atan": (iv.atan, 1, lambda x: x.atan(), ANY),
    "atan2": (iv.atan2, 2, lambda y, x: arb.atan2(y, x), lambda y, x: y != 0 or x != 0),
    "abs": (iv.abs, 1, lambda x: abs(x), ANY),
    "min": (iv.min, 2, lambda x, y: x if x < y else y, ANY),
    "max": (iv.max, 2, lambda x, y: x if x > y else y, ANY),
}
UNARY = sorted(k for k, v in REFS.items() if v[1] == 1)
BINARY = sorted(k for k, v in REFS.items() if v[1] == 2)


def _check_point(name: str, boxes: list[tuple[float, float, float]]) -> None:
    fn, _, ref, domain = REFS[name]
    pts = [b[2] for b in boxes]
    if not domain(*pts):
        return
    exact = ref(*(arb(p) for p in pts))
    if not exact.is_finite():
        return  # e.g. exp(1e300): the exact value exceeds every float
    for args in (
        [Interval(lo, hi) for lo, hi, _ in boxes],  # the box
        [Interval(p, p) for p in pts],  # the point itself (tests each endpoint's rounding)
    ):
        ok, why = _in(exact, fn(*args))
        assert ok, f"{name}{tuple(args)} at {pts}: {why}"


@pytest.mark.parametrize("name", UNARY)
@SETTINGS
@given(box=interval_with_point())
def test_unary_contains_exact_value(name: str, box: tuple[float, float, float]) -> None:
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            _check_point(name, [box])


@pytest.mark.parametrize("name", BINARY)
@SETTINGS
@given(bx=interval_with_point(), by=interval_with_point())
def test_binary_contains_exact_value(
    name: str, bx: tuple[float, float, float], by: tuple[float, float, float]
) -> None:
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            _check_point(name, [bx, by])


@SETTINGS
@given(box=interval_with_point(), n=st.integers(-5, 8))
def test_pown_contains_exact_value(box: tuple[float, float, float], n: int) -> None:
    lo, hi, p = box
    if p == 0 and n < 0:
        return
    exact = arb(p) ** n
    if not exact.is_finite():
        return
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            for x in (Interval(lo, hi), Interval(p, p)):
                ok, why = _in(exact, iv.pown(x, n))
                assert ok, f"pown({x}, {n}) at {p}: {why}"


# ------------------------------------------------------------------ isotonicity
def _assert_subset(small: Interval, big: Interval, what: str) -> None:
    assert bool(iv.subset(small, big)), f"{what}: {small} not a subset of {big}"


@pytest.mark.parametrize("name", UNARY)
@SETTINGS
@given(n=nested())
def test_unary_isotone(name: str, n: tuple[float, float, float, float]) -> None:
    fn = REFS[name][0]
    x, z = Interval(n[0], n[1]), Interval(n[2], n[3])
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            _assert_subset(fn(x), fn(z), f"{name}({x}) vs {name}({z})")


@pytest.mark.parametrize("name", BINARY)
@SETTINGS
@given(a=nested(), b=nested())
def test_binary_isotone(
    name: str, a: tuple[float, float, float, float], b: tuple[float, float, float, float]
) -> None:
    fn = REFS[name][0]
    x, z = Interval(a[0], a[1]), Interval(a[2], a[3])
    y, w = Interval(b[0], b[1]), Interval(b[2], b[3])
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            _assert_subset(fn(x, y), fn(z, w), f"{name}({x}, {y}) vs {name}({z}, {w})")


@SETTINGS
@given(a=nested(), n=st.integers(-5, 8))
def test_pown_isotone(a: tuple[float, float, float, float], n: int) -> None:
    x, z = Interval(a[0], a[1]), Interval(a[2], a[3])
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            _assert_subset(iv.pown(x, n), iv.pown(z, n), f"pown {n}: {x} vs {z}")


# ------------------------------------------------------------------ batches and shapes
def _iv_array(pairs: list[tuple[float, float]], shape: tuple[int, ...]) -> Interval:
    lo = np.array([p[0] for p in pairs]).reshape(shape)
    hi = np.array([p[1] for p in pairs]).reshape(shape)
    return Interval(lo, hi)


def _same(a: Interval, b: Interval) -> bool:
    return np.array_equal(a.lo, b.lo, equal_nan=True) and np.array_equal(a.hi, b.hi, equal_nan=True)


@settings(max_examples=20, deadline=None)
@given(
    xs=st.lists(intervals(), min_size=3, max_size=3),
    ys=st.lists(intervals(), min_size=4, max_size=4),
)
def test_broadcast_matches_elementwise(
    xs: list[tuple[float, float]], ys: list[tuple[float, float]]
) -> None:
    """A (3, 1) op (4,) batch gives, entry by entry, the 0-d results (in both modes)."""
    x, y = _iv_array(xs, (3, 1)), _iv_array(ys, (4,))
    for mode in MODES:
        with iv.rounding_mode(mode):  # type: ignore[arg-type]
            for name in [*BINARY, *UNARY]:
                fn, arity = REFS[name][0], REFS[name][1]
                res = fn(x, y) if arity == 2 else fn(x * y)
                assert res.shape == (3, 4), name
                for i in range(3):
                    for j in range(4):
                        xi, yj = x[i, 0], y[j]
                        one = fn(xi, yj) if arity == 2 else fn(xi * yj)
                        assert _same(res[i, j], one), f"{name} at {(i, j)}: {res[i, j]} {one}"
            for n in (-3, 2, 5):
                assert _same(iv.pown(x, n)[2, 0], iv.pown(x[2, 0], n))


def test_indexing_reshape_stack_concatenate() -> None:
    lo = np.arange(24.0).reshape(2, 3, 4)
    x = Interval(lo, lo + 0.5)
    assert x.shape == (2, 3, 4) and x.ndim == 3 and x.size == 24 and len(x) == 2
    assert float(x[1, 2, 3].lo) == 23.0 and float(x[1, 2, 3].hi) == 23.5
    assert x[:, 1].shape == (2, 4) and np.array_equal(x[:, 1].lo, lo[:, 1])
    assert x[..., ::2].shape == (2, 3, 2)
    mask = lo > 10
    assert np.array_equal(x[mask].hi, lo[mask] + 0.5)
    r = x.reshape(6, 4)
    assert r.shape == (6, 4) and np.array_equal(r.lo, lo.reshape(6, 4))
    assert x.T.shape == (4, 3, 2) and np.array_equal(x.T.hi, (lo + 0.5).T)
    s = iv.stack([x, x], axis=1)
    assert s.shape == (2, 2, 3, 4) and _same(s[:, 0], x) and _same(s[:, 1], x)
    c = iv.concatenate([x, x[:1]], axis=0)
    assert c.shape == (3, 3, 4) and _same(c[2], x[0])
    y = x.copy()
    y[0, 0, 0] = Interval(-1.0, 1.0)
    assert float(y.lo[0, 0, 0]) == -1.0 and float(x.lo[0, 0, 0]) == 0.0  # a real copy
    scalar = Interval(1.0, 2.0)
    assert scalar.shape == () and (scalar + x).shape == (2, 3, 4)
    # an ndarray on the left defers to Interval (no object array of intervals)
    assert isinstance(np.ones(4) + x, Interval) and (np.ones(4) + x).shape == (2, 3, 4)


boxes = st.lists(intervals(), min_size=3, max_size=3)


@SETTINGS
@given(bs=st.lists(boxes, min_size=1, max_size=4), k=st.integers(1, 5), data=st.data())
def test_subdivide_and_bisect_tile_the_box(
    bs: list[list[tuple[float, float]]], k: int, data: st.DataObject
) -> None:
    """Parts lie in the box, cover it (consecutive parts share their cut) and keep the rest."""
    m = len(bs)
    x = _iv_array([p for b in bs for p in b], (m, 3))
    comp = data.draw(st.one_of(st.none(), st.integers(0, 2)))
    parts = iv.subdivide(x, k, comp)
    assert parts.shape == (m, k, 3)
    want = iv.widest_component(x) if comp is None else np.full(m, comp)
    for b in range(m):
        c = int(want[b])
        p = parts[b]
        assert bool(np.all(iv.subset(p, x[b][None, :])))
        assert not bool(np.any(iv.is_empty(p)))
        assert p.lo[0, c] == x.lo[b, c] and p.hi[-1, c] == x.hi[b, c]
        assert np.array_equal(p.hi[:-1, c], p.lo[1:, c])  # cut points shared: no gap
        others = [j for j in range(3) if j != c]
        assert np.array_equal(p.lo[:, others], np.broadcast_to(x.lo[b, others], (k, 2)))
        assert np.array_equal(p.hi[:, others], np.broadcast_to(x.hi[b, others], (k, 2)))
    left, right = iv.bisect(x, comp)
    assert left.shape == right.shape == (m, 3)
    assert _same(iv.convex_hull(left, right), x)


def test_interval_error_messages() -> None:
    with pytest.raises(
        ValueError, match=r"lower endpoint exceeds upper endpoint \(at index \(1,\)"
    ):
        iv.interval([0.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError, match=r"lo=2\.0 > hi=1\.0"):
        iv.interval([0.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError, match=r"must not be NaN \(at index \(0, 1\)\)"):
        iv.interval([[0.0, math.nan]], [[1.0, 1.0]])
    with pytest.raises(ValueError, match=r"\+inf or upper endpoint -inf"):
        iv.interval(INF, INF)
    with pytest.raises(ValueError, match=r"at index \(0,\), \(1,\), \(2,\), \(3,\), \(4,\) and 2"):
        iv.interval(np.ones(7), np.zeros(7))
    with pytest.raises(ValueError, match="point interval of NaN"):
        iv.add(Interval(0.0, 1.0), math.nan)
    x = iv.interval([1.0, -INF], [1.0, 3.0])
    assert np.array_equal(x.lo, [1.0, -INF]) and np.array_equal(x.hi, [1.0, 3.0])


def _mixed_batch(rng: np.random.Generator, shape: tuple[int, ...]) -> Interval:
    """Random intervals with special entries: zeros, infinite ends, empties, wide, tiny."""
    n = int(np.prod(shape))
    pool = np.array([*SPECIAL, INF, -INF])
    a = np.where(rng.random(n) < 0.3, rng.choice(pool, n), rng.standard_normal(n) * 10)
    b = np.where(rng.random(n) < 0.3, rng.choice(pool, n), rng.standard_normal(n) * 10)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    lo = np.where(lo == INF, MAX, lo)
    hi = np.where(hi == -INF, -MAX, hi)
    empty = rng.random(n) < 0.02
    lo[empty] = hi[empty] = np.nan
    return Interval(lo.reshape(shape), hi.reshape(shape))


@pytest.mark.parametrize("mode", MODES)
def test_blockwise_equals_whole_array(mode: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Large arrays run on all cores (the compiled loops split them over threads); the
    pieces must assemble to the one-thread result."""
    rng = np.random.default_rng(7)
    shape = (150, 300)  # 45000 entries: above the parallel threshold
    x, y = _mixed_batch(rng, shape), _mixed_batch(rng, shape)
    cases: list[tuple[str, Callable[[], Interval]]] = [
        ("add", lambda: x + y),
        ("sub", lambda: x - y),
        ("mul", lambda: x * y),
        ("div", lambda: x / y),
        ("sqr", lambda: iv.sqr(x)),
        ("sin", lambda: iv.sin(x)),
        ("cos", lambda: iv.cos(x)),
    ]
    with iv.rounding_mode(mode):  # type: ignore[arg-type]
        blocked = {name: f() for name, f in cases}
        monkeypatch.setattr(elementary, "PARALLEL_MIN", 10**9)  # everything on one thread
        for name, f in cases:
            whole = f()
            assert blocked[name].shape == shape
            assert _same(blocked[name], whole), name
    # and a sample of entries against the 0-d evaluation of the same operation
    rows, cols = rng.integers(0, 150, 40), rng.integers(0, 300, 40)
    idx = [(int(i), int(j)) for i, j in zip(rows, cols, strict=True)]
    with iv.rounding_mode(mode):  # type: ignore[arg-type]
        for i, j in idx:
            assert _same(blocked["mul"][i, j], x[i, j] * y[i, j])
            assert _same(blocked["sin"][i, j], iv.sin(x[i, j]))
            assert _same(blocked["add"][i, j], x[i, j] + y[i, j])
