"""Interval matrix exponential: enclosure of scipy/mpmath exponentials at points and corners."""

from __future__ import annotations

import itertools

import mpmath
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import premo.interval as iv
from premo.interval.expm import expm, remainder_bound
from premo.interval.linalg import hat

U = 2.0**-53


def mp_expm(a: np.ndarray) -> mpmath.matrix:
    """exp(a) to 200 bits relative to its smallest entries, not just to its norm.

    mpmath's error is absolute, about 2**-prec times the norm, so an entry of size
    ``c**2`` for a tiny entry ``c`` of ``a`` needs that many more bits.
    """
    tiny = np.abs(a[a != 0])
    extra = int(-3 * np.log2(tiny.min())) if tiny.size and tiny.min() < 1 else 0
    mpmath.mp.prec = 200 + extra
    return mpmath.expm(mpmath.matrix(a.tolist()))


def contains_mp(e: iv.Interval, m: mpmath.matrix) -> bool:
    n = e.shape[-1]
    return all(
        mpmath.mpf(float(e.lo[i, j])) <= m[i, j] <= mpmath.mpf(float(e.hi[i, j]))
        for i, j in itertools.product(range(n), range(n))
    )


def corners(e: iv.Interval) -> np.ndarray:
    """All corner matrices of an interval matrix (entries with lo < hi vary)."""
    free = np.argwhere(e.lo < e.hi)
    out = np.repeat(e.lo[None], 2 ** len(free), axis=0)
    for c, bits in enumerate(itertools.product((0, 1), repeat=len(free))):
        for (i, j), bit in zip(free, bits, strict=True):
            out[c, i, j] = e.hi[i, j] if bit else e.lo[i, j]
    return out


def assert_encloses(e: iv.Interval, points: np.ndarray) -> None:
    ref = scipy.linalg.expm(points)
    assert np.all(e.lo <= ref), np.max(ref - e.hi)
    assert np.all(ref <= e.hi), np.max(e.lo - ref)


# ------------------------------------------------------------------ point matrices
@settings(max_examples=12, deadline=None)
@given(
    arrays(np.float64, st.sampled_from([(2, 2), (3, 3), (4, 4)]), elements=st.floats(-3, 3)),
    st.sampled_from([None, 0, 3]),
)
def test_point_matrix_contains_200_bit_exponential_and_is_tight(a, squarings):
    norm = np.abs(a).sum(axis=1).max()
    if squarings == 0 and norm > 4:
        squarings = None
    e = expm(a, squarings=squarings)
    m = mp_expm(a)
    assert contains_mp(e, m)
    if squarings is not None:
        return  # a fixed scaling is sound but only as tight as its remainder bound
    ref = np.array(m.tolist(), dtype=float)
    size = max(1.0, np.abs(ref).max())
    # tight: measured 600 (median) to 3300 (worst of 300) ulps of the largest entry, the
    # growth of rounding errors through the interval squarings
    assert np.max(e.hi - e.lo) <= 2.0**-39 * size
    # scipy is an approximation (its error can reach ~1e-12 relative, e.g. [[2, 2], [2, 2]]):
    # it sits within our radius of our midpoint, up to its own error
    sp = scipy.linalg.expm(a)
    sp_err = np.max(np.abs(sp - ref))
    assert np.max(np.abs(sp - iv.mid(e))) <= np.max(iv.rad(e)) + 2 * sp_err + 1e-15 * size


def test_zero_and_diagonal_matrices():
    e = expm(np.zeros((3, 3)))
    assert iv.contains(e, np.eye(3)).all() and np.max(e.hi - e.lo) < 1e-15
    d = np.diag([1.0, -2.0, 0.5])
    e = expm(d)
    assert contains_mp(e, mp_expm(d))


# ------------------------------------------------------------------ interval matrices
def twist(w: np.ndarray, r: float) -> iv.Interval:
    return hat(iv.Interval(w - r, w + r))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize(("order", "squarings"), [(10, None), (5, 5), (8, 2)])
def test_twist_encloses_all_corners_and_samples(seed, order, squarings):
    rng = np.random.default_rng(seed)
    w = rng.standard_normal(3) * (1 + seed)
    s = twist(w, 1e-3)
    e = expm(s, order=order, squarings=squarings)
    assert e.shape == (3, 3)
    assert_encloses(e, corners(s))  # 2**6 corners
    t = rng.random((50, 3, 3))
    assert_encloses(e, s.lo + t * (s.hi - s.lo))
    if squarings is None:
        # and not absurdly wide: the rotation moves by about |dw| = 1e-3 (a fixed poor
        # scaling, like alpha = 2 for |w| = 13, is sound but can be much wider)
        assert np.max(e.hi - e.lo) < 0.05


def screw(w: np.ndarray, v: np.ndarray, theta: float, r: float) -> iv.Interval:
    """Interval 4x4 screw-motion generator [[hat(w) t, v t], [0, 0]], t in theta +- r."""
    t = iv.Interval(theta - r, theta + r)
    top = iv.concatenate([hat(w) * t, (iv.Interval(v, v) * t)[:, None]], axis=1)
    return iv.concatenate([top, iv.Interval(np.zeros((1, 4)), np.zeros((1, 4)))], axis=0)


@pytest.mark.parametrize("seed", range(3))
def test_screw_motion_encloses_all_corners(seed):
    rng = np.random.default_rng(10 + seed)
    w = rng.standard_normal(3)
    w /= np.linalg.norm(w)
    v = rng.standard_normal(3) * 5.0
    s = screw(w, v, theta=0.3 + seed, r=1e-3)
    e = expm(s)
    c = corners(s)
    assert len(c) == 2**9
    assert_encloses(e, c)
    # the last row stays (0, 0, 0, 1) up to rounding
    assert iv.contains(e[3], np.array([0.0, 0.0, 0.0, 1.0])).all()
    # thesis setting k = alpha = 5
    assert_encloses(expm(s, order=5, squarings=5), c)


def test_batch_of_twists_encloses_each_member():
    rng = np.random.default_rng(5)
    w = rng.standard_normal((40, 3))
    s = twist(w, 1e-4)
    e = expm(s)
    assert e.shape == (40, 3, 3)
    ref = scipy.linalg.expm(hat(w).lo)
    assert np.all(e.lo <= ref) and np.all(ref <= e.hi)
    for i in (0, 17, 39):
        assert_encloses(e[i], corners(s[i]))


@settings(max_examples=15, deadline=None)
@given(
    arrays(np.float64, (3, 3), elements=st.floats(-2, 2)),
    arrays(np.float64, (3, 3), elements=st.floats(0, 1e-2)),
    arrays(np.float64, (3, 3), elements=st.floats(0, 1)),
)
def test_inclusion_isotonic_and_contains_sampled_points(m, r, t):
    small = iv.Interval(m - r / 2, m + r / 2)
    big = iv.Interval(m - r, m + r)
    eb = expm(big, order=8, squarings=4)
    es = expm(small, order=8, squarings=4)
    assert iv.subset(es, eb).all()
    p = small.lo + t * (small.hi - small.lo)
    assert contains_mp(es, mp_expm(p))


# ------------------------------------------------------------------ the remainder condition
def test_condition_k_plus_2_greater_than_norm_is_enforced():
    a = np.array([[0.0, 4.0], [-4.0, 0.0]])  # ||a||_inf = 4
    with pytest.raises(ValueError, match=r"condition \(k\+2\) > \|\|S\|\|_inf .* k=1"):
        expm(a, order=1, squarings=0)
    with pytest.raises(ValueError, match=r"after 1 squarings"):
        expm(a * 2, order=2, squarings=1)  # ||S|| = 4 = k + 2
    # one more squaring satisfies it, and the automatic choice always does
    assert contains_mp(expm(a * 2, order=2, squarings=2), mp_expm(a * 2))
    e = expm(a, order=1)
    assert contains_mp(e, mp_expm(a))


def test_remainder_bound_is_an_upper_bound_of_the_formula():
    mpmath.mp.prec = 200
    for s, k in [(0.5, 10), (1.0, 5), (3.9, 2), (0.0, 3), (1e-3, 1)]:
        exact = mpmath.mpf(s) ** (k + 1) / (mpmath.factorial(k + 1) * (1 - mpmath.mpf(s) / (k + 2)))
        rho = float(remainder_bound(s, k))
        assert mpmath.mpf(rho) >= exact
        assert rho <= float(exact) * (1 + 1e-14) + 1e-300
    assert remainder_bound(4.0, 2) == np.inf
    assert np.all(remainder_bound(np.array([1.0, 7.0]), 5) == [remainder_bound(1.0, 5), np.inf])


def test_remainder_bound_covers_the_true_tail():
    """|exp(S) - H(S, k)| <= rho(||S||_inf, k) entrywise, checked at 200 bits."""
    rng = np.random.default_rng(7)
    mpmath.mp.prec = 200
    for _ in range(5):
        s = rng.standard_normal((3, 3))
        k = 4
        norm = np.abs(s).sum(axis=1).max()
        ms = mpmath.matrix(s.tolist())
        h = mpmath.eye(3)
        term = mpmath.eye(3)
        for i in range(1, k + 1):
            term = term * ms / i
            h = h + term
        tail = mpmath.expm(ms) - h
        rho = mpmath.mpf(float(remainder_bound(norm, k)))
        assert max(abs(tail[i, j]) for i in range(3) for j in range(3)) <= rho


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("a", "kw", "match"),
    [
        (np.ones((2, 3)), {}, r"expected square matrices, shape \(\.\.\., n, n\), got \(2, 3\)"),
        (np.ones(3), {}, r"expected square matrices"),
        (np.eye(2), {"order": 0}, r"order must be an integer >= 1, got 0"),
        (np.eye(2), {"squarings": -1}, r"squarings must be an integer >= 0 or None, got -1"),
        (iv.entire((2, 2)), {}, r"unbounded entries"),
    ],
)
def test_bad_input(a, kw, match):
    with pytest.raises(ValueError, match=match):
        expm(a, **kw)


def test_empty_member_gives_empty_matrix_and_leaves_others():
    lo = np.zeros((2, 2, 2))
    lo[1, 0, 0] = np.nan
    e = expm(iv.Interval(lo, lo))
    assert np.isnan(e.lo[1]).all() and np.isnan(e.hi[1]).all()
    assert iv.contains(e[0], np.eye(2)).all()


# ------------------------------------------------------------------ batch independence
def test_squarings_are_chosen_per_matrix_so_members_do_not_depend_on_their_batch():
    """Matrices of norms from 1e-8 to 1e3 in one batch: each member is the same bits as
    alone, and as in a batch of one other (so one large norm cannot widen a small one)."""
    rng = np.random.default_rng(11)
    n = 24
    a = rng.uniform(-1, 1, (n, 4, 4)) * (10.0 ** rng.uniform(-8, 3, n))[:, None, None]
    r = np.abs(a) * 10.0 ** rng.uniform(-12, -3, (n, 1, 1))
    x = iv.Interval(a - r, a + r)
    e = expm(x)
    for i in range(n):
        alone = expm(x[i])
        assert np.array_equal(alone.lo, e.lo[i]) and np.array_equal(alone.hi, e.hi[i])
        j = (i + 7) % n
        pair = expm(iv.stack([x[j], x[i]], axis=0))
        assert np.array_equal(pair.lo[1], e.lo[i]) and np.array_equal(pair.hi[1], e.hi[i])
    # each still encloses its exponential (the small ones need no squaring at all)
    for i in (0, 5, 23):
        assert contains_mp(e[i], mp_expm(a[i]))


@settings(max_examples=10, deadline=None)
@given(
    st.lists(st.floats(-9, 4), min_size=2, max_size=6),
    st.integers(0, 2**32 - 1),
    st.sampled_from([4, 10]),
)
def test_batch_members_equal_single_matrices(log_norms, seed, order):
    rng = np.random.default_rng(seed)
    k = len(log_norms)
    a = rng.standard_normal((k, 3, 3)) * (10.0 ** np.array(log_norms))[:, None, None]
    x = iv.Interval(a - 1e-9 * np.abs(a), a + 1e-9 * np.abs(a))
    e = expm(x, order=order)
    for i in range(k):
        one = expm(x[i], order=order)
        assert np.array_equal(one.lo, e.lo[i]) and np.array_equal(one.hi, e.hi[i])
