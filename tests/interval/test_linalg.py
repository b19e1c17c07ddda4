"""Interval linear algebra against exact rational (fractions) and 200-bit mpmath references."""

from __future__ import annotations

import itertools
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import premo.interval as iv
from premo.interval.linalg import (
    cross,
    dot,
    eye,
    gamma,
    hat,
    matmul,
    matmul_midrad,
    norm2,
    norm_inf_upper,
    vee,
)

U = 2.0**-53
PRODUCTS = [matmul, matmul_midrad]


# ------------------------------------------------------------------ exact helpers
def _frac(x: float) -> Fraction:
    return Fraction(float(x))


def exact_range(alo, ahi, blo, bhi):
    """Exact range [L, U] of each entry of the interval product, in fractions (2-d)."""
    n, k = alo.shape
    m = blo.shape[1]
    lo = [[Fraction(0)] * m for _ in range(n)]
    hi = [[Fraction(0)] * m for _ in range(n)]
    for i, j in itertools.product(range(n), range(m)):
        for q in range(k):
            ps = [
                _frac(x) * _frac(y) for x in (alo[i, q], ahi[i, q]) for y in (blo[q, j], bhi[q, j])
            ]
            lo[i][j] += min(ps)
            hi[i][j] += max(ps)
    return lo, hi


def exact_matmul(x, y):
    """Exact product of matrices of fractions (lists of lists)."""
    k = len(y)
    return [
        [sum((row[q] * y[q][j] for q in range(k)), Fraction(0)) for j in range(len(y[0]))]
        for row in x
    ]


def contains_exact(c: iv.Interval, exact) -> bool:
    n, m = c.shape
    return all(
        _frac(c.lo[i, j]) <= exact[i][j] <= _frac(c.hi[i][j])
        for i, j in itertools.product(range(n), range(m))
    )


def point_inside(lo, hi, t):
    """Exact rational points lo + t (hi - lo), t in [0, 1]."""
    n, m = lo.shape
    return [
        [_frac(lo[i, j]) + _frac(t[i, j]) * (_frac(hi[i, j]) - _frac(lo[i, j])) for j in range(m)]
        for i in range(n)
    ]


finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
widths = st.one_of(st.just(0.0), st.floats(0.0, 1e3, allow_nan=False, allow_infinity=False))
unit = st.floats(0.0, 1.0)


@st.composite
def interval_matrix(draw, n: int, m: int):
    lo = draw(arrays(np.float64, (n, m), elements=finite))
    w = draw(arrays(np.float64, (n, m), elements=widths))
    return iv.Interval(lo, lo + w)  # fl(lo + w) >= lo: a valid interval


@st.composite
def product_case(draw):
    n, k, m = (draw(st.integers(1, 4)) for _ in range(3))
    return draw(interval_matrix(n, k)), draw(interval_matrix(k, m))


# ------------------------------------------------------------------ matmul
@settings(max_examples=60, deadline=None)
@given(product_case(), st.data())
def test_matmul_contains_exact_products_of_points_inside(case, data):
    a, b = case
    ta = data.draw(arrays(np.float64, a.shape, elements=unit))
    tb = data.draw(arrays(np.float64, b.shape, elements=unit))
    exact = exact_matmul(point_inside(a.lo, a.hi, ta), point_inside(b.lo, b.hi, tb))
    for f in PRODUCTS:
        assert contains_exact(f(a, b), exact), f.__name__


@settings(max_examples=60, deadline=None)
@given(product_case())
def test_matmul_contains_exact_range_and_is_tight(case):
    a, b = case
    lo, hi = exact_range(a.lo, a.hi, b.lo, b.hi)
    c = matmul(a, b)
    k = a.shape[1]
    mag = np.maximum(np.abs(a.lo), np.abs(a.hi)) @ np.maximum(np.abs(b.lo), np.abs(b.hi))
    for i, j in itertools.product(*map(range, c.shape)):
        assert _frac(c.lo[i, j]) <= lo[i][j]
        assert hi[i][j] <= _frac(c.hi[i, j])
        # a priori bound gamma_k |A||B| plus the final outward steps (a few ulps)
        slack = _frac((4 * k + 8) * U * mag[i, j] + 1e-300)
        assert lo[i][j] - _frac(c.lo[i, j]) <= slack
        assert _frac(c.hi[i, j]) - hi[i][j] <= slack


@settings(max_examples=60, deadline=None)
@given(product_case())
def test_products_contain_exact_product_of_midpoints(case):
    a, b = case
    mid = lambda x: [  # noqa: E731
        [(_frac(lo) + _frac(hi)) / 2 for lo, hi in zip(rl, rh, strict=True)]
        for rl, rh in zip(x.lo, x.hi, strict=True)
    ]
    exact = exact_matmul(mid(a), mid(b))
    for f in PRODUCTS:
        assert contains_exact(f(a, b), exact), f.__name__


@settings(max_examples=60, deadline=None)
@given(product_case())
def test_midrad_overestimation_within_factor_1_5(case):
    """Rump 1999: rad(midrad) <= 1.5 rad(exact range) (+ rounding terms)."""
    a, b = case
    lo, hi = exact_range(a.lo, a.hi, b.lo, b.hi)
    c = matmul_midrad(a, b)
    e = matmul(a, b)
    k = a.shape[1]
    ma, mb = iv.mid(a), iv.mid(b)
    ra, rb = iv.rad(a), iv.rad(b)
    scale = np.abs(ma) @ (np.abs(mb) + rb) + ra @ (np.abs(mb) + rb)
    for i, j in itertools.product(*map(range, c.shape)):
        rad_mr = (_frac(c.hi[i, j]) - _frac(c.lo[i, j])) / 2
        rad_exact = (hi[i][j] - lo[i][j]) / 2
        rad_mm = (_frac(e.hi[i, j]) - _frac(e.lo[i, j])) / 2
        slack = _frac((8 * k + 40) * U * scale[i, j] + 1e-300)  # one-ulp steps
        assert rad_mr <= Fraction(3, 2) * rad_exact + slack
        assert rad_mr <= Fraction(3, 2) * rad_mm + slack


def test_midrad_factor_1_5_is_attained_for_centered_intervals():
    # [1, 3] * [1, 3] = [1, 9] (radius 4); midrad gives <2, 1> * <2, 1> = <4, 5>
    a = iv.interval([[1.0]], [[3.0]])
    c = matmul_midrad(a, a)
    assert iv.rad(c)[0, 0] == pytest.approx(5.0)
    assert iv.rad(matmul(a, a))[0, 0] == pytest.approx(4.0)


@pytest.mark.parametrize(
    ("sa", "sb"),
    [
        ((3,), (3,)),
        ((3,), (3, 4)),
        ((2, 3), (3,)),
        ((5, 2, 3), (3, 4)),
        ((2, 3), (6, 3, 4)),
        ((7, 1, 2, 3), (5, 3, 1)),
        ((4, 3, 0), (4, 0, 2)),
    ],
)
@pytest.mark.parametrize("f", PRODUCTS)
def test_shapes_follow_numpy_and_batches_equal_members(f, sa, sb):
    rng = np.random.default_rng(0)
    a = rng.standard_normal(sa)
    b = rng.standard_normal(sb)
    ia = iv.Interval(a - 0.1, a + 0.1)
    ib = iv.Interval(b, b + 0.2)
    c = f(ia, ib)
    ref = np.matmul(a, b + 0.1)  # a point product inside; the radii dwarf its rounding
    assert c.shape == ref.shape
    assert np.all(c.lo <= ref) and np.all(ref <= c.hi)
    if ia.ndim >= 2 and ib.ndim >= 2:
        batch = ref.shape[:-2]
        fa = ia.broadcast_to(batch + ia.shape[-2:])
        fb = ib.broadcast_to(batch + ib.shape[-2:])
        for idx in itertools.islice(np.ndindex(*batch), 6):
            one = f(fa[idx], fb[idx])
            if f is matmul:  # the same operations in the same order
                assert np.array_equal(c.lo[idx], one.lo) and np.array_equal(c.hi[idx], one.hi)
            else:  # a single 2-d product goes to BLAS: another summation order
                np.testing.assert_allclose(c.lo[idx], one.lo, rtol=1e-13, atol=1e-15)
                np.testing.assert_allclose(c.hi[idx], one.hi, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("f", PRODUCTS)
def test_large_batch_is_blocked_and_sound(f):
    """A batch spanning many cache blocks; exact check on sampled members."""
    rng = np.random.default_rng(1)
    n = 5000
    a = rng.standard_normal((n, 4, 4)) * 10.0 ** rng.integers(-3, 4, (n, 1, 1))
    b = rng.standard_normal((n, 4, 4))
    ra = np.abs(rng.standard_normal((n, 4, 4))) * 1e-3
    ia = iv.Interval(a - ra, a + ra)
    ib = iv.Interval(b, b)
    c = f(ia, ib)
    for idx in rng.integers(0, n, 12):
        lo, hi = exact_range(ia.lo[idx], ia.hi[idx], ib.lo[idx], ib.hi[idx])
        for i, j in itertools.product(range(4), range(4)):
            assert _frac(c.lo[idx, i, j]) <= lo[i][j] and hi[i][j] <= _frac(c.hi[idx, i, j])
    # a broadcast operand (one matrix times the whole batch) agrees with the explicit copy
    c1 = f(ib[0], ia)
    c2 = f(iv.Interval(np.broadcast_to(b[0], (n, 4, 4)), np.broadcast_to(b[0], (n, 4, 4))), ia)
    assert np.array_equal(c1.lo, c2.lo) and np.array_equal(c1.hi, c2.hi)


@pytest.mark.parametrize("f", PRODUCTS)
def test_large_matrices_use_blas_and_stay_sound(f):
    rng = np.random.default_rng(2)
    a = rng.standard_normal((24, 24))
    b = rng.standard_normal((24, 3))
    ia, ib = iv.Interval(a - 1e-9, a + 1e-9), iv.Interval(b, b)
    lo, hi = exact_range(ia.lo, ia.hi, ib.lo, ib.hi)
    c = f(ia, ib)
    for i, j in itertools.product(range(24), range(3)):
        assert _frac(c.lo[i, j]) <= lo[i][j] and hi[i][j] <= _frac(c.hi[i, j])


@pytest.mark.parametrize("f", PRODUCTS)
def test_infinities_zero_times_entire_and_empty(f):
    inf = np.inf
    a = iv.interval([[0.0, 1.0], [1.0, 2.0]], [[0.0, 2.0], [1.0, 2.0]])
    b = iv.interval([[-inf, 1.0], [1.0, 3.0]], [[inf, 1.0], [inf, 3.0]])
    c = f(a, b)
    # [0,0]*entire + [1,2]*[1,inf] = [1, inf]
    assert c.lo[0, 0] <= 1.0 and c.lo[0, 0] >= 0.99 and c.hi[0, 0] == inf
    # [0,0]*[1,1] + [1,2]*[3,3] = [3, 6]
    assert c.lo[0, 1] <= 3.0 and c.hi[0, 1] >= 6.0 and c.hi[0, 1] < 6.001
    assert c.hi[1, 0] == inf
    e = iv.Interval(np.array([[np.nan, 1.0]]), np.array([[np.nan, 1.0]]))
    ce = f(e, iv.interval(np.ones((2, 2))))
    assert np.isnan(ce.lo).all() and np.isnan(ce.hi).all()


def test_overflow_gives_sound_infinite_bounds():
    big = iv.interval([[1e300, 1e300]])
    c = matmul(big, iv.interval([[1e300], [-1e300]]))
    assert c.lo[0, 0] == -np.inf and c.hi[0, 0] == np.inf
    c = matmul_midrad(big, iv.interval([[1e300], [1e300]]))
    assert c.hi[0, 0] == np.inf and c.lo[0, 0] >= 1.7e308


def test_matmul_operator_and_numbers_promoted():
    a = np.array([[1.0, 2.0], [3.0, 4.0]])
    c = iv.interval(a) @ a
    assert np.all(c.lo <= a @ a) and np.all(a @ a <= c.hi)
    assert np.all((a @ iv.interval(a)).hi >= a @ a)


@pytest.mark.parametrize(
    ("a", "b", "match"),
    [
        (np.ones((2, 3)), np.ones((2, 3)), r"inner dimensions differ: 3 \(shape \(2, 3\)\)"),
        (np.ones(()), np.ones((2, 2)), r"at least 1-d"),
        (np.ones((2, 2, 3)), np.ones((3, 3, 2)), r"batch shapes \(2,\) and \(3,\) do not"),
    ],
)
@pytest.mark.parametrize("f", PRODUCTS)
def test_matmul_errors(f, a, b, match):
    with pytest.raises(ValueError, match=match):
        f(a, b)


def test_gamma_bound():
    assert gamma(1) >= U / (1 - U)
    assert gamma(4) >= 4 * U / (1 - 4 * U) and gamma(4) < 4.001 * U
    with pytest.raises(ValueError, match="too large for a rounding error bound"):
        gamma(2**52)


# ------------------------------------------------------------------ vectors
vec3 = arrays(np.float64, (3,), elements=st.floats(-1e3, 1e3))
rad3 = arrays(np.float64, (3,), elements=st.floats(0.0, 1.0))


@settings(max_examples=60, deadline=None)
@given(vec3, rad3, vec3, rad3, st.data())
def test_cross_and_hat_contain_exact_cross_products(u, ru, v, rv, data):
    a, b = iv.Interval(u, u + ru), iv.Interval(v, v + rv)
    ta = data.draw(arrays(np.float64, (1, 3), elements=unit))
    tb = data.draw(arrays(np.float64, (1, 3), elements=unit))
    x = point_inside(a.lo[None], a.hi[None], ta)[0]
    y = point_inside(b.lo[None], b.hi[None], tb)[0]
    exact = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
    for c in (cross(a, b), matmul(hat(a), b)):
        assert all(_frac(c.lo[i]) <= exact[i] <= _frac(c.hi[i]) for i in range(3))
    d = dot(a, b)
    assert _frac(d.lo) <= sum(p * q for p, q in zip(x, y, strict=True)) <= _frac(d.hi)


def test_hat_vee_identities():
    rng = np.random.default_rng(3)
    w = rng.standard_normal((5, 3))
    iw = iv.Interval(w - 1e-3, w + 1e-3)
    h = hat(iw)
    assert h.shape == (5, 3, 3)
    assert iv.equal(vee(h), iw).all()
    assert iv.equal(h.swapaxes(-1, -2), -h).all()  # skew-symmetric
    assert (iv.contains(matmul(h, iw[..., None])[..., 0], 0.0)).all()  # w x w = 0
    assert (iv.contains(cross(iw, iw), 0.0)).all()
    # the skew matrix itself, entry by entry, with hat(e_i) e_j = e_i x e_j
    x, y, z = w[0]
    np.testing.assert_array_equal(hat(w[0]).lo, [[0, -z, y], [z, 0, -x], [-y, x, 0]])
    e = np.eye(3)
    for i, j in itertools.product(range(3), range(3)):
        np.testing.assert_array_equal(hat(e[i]).lo @ e[j], np.cross(e[i], e[j]))


def test_hat_vee_cross_errors():
    with pytest.raises(ValueError, match=r"hat: expected 3-vectors, shape \(\.\.\., 3\), got"):
        hat(np.ones(4))
    with pytest.raises(ValueError, match=r"cross: expected 3-vectors"):
        cross(np.ones(3), np.ones((2, 2)))
    with pytest.raises(ValueError, match=r"vee: expected 3x3 matrices"):
        vee(np.ones((3, 2)))


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, st.integers(1, 6), elements=st.floats(-1e150, 1e150)))
def test_norm2_of_point_vector_contains_exact_norm(x):
    mpmath.mp.prec = 200
    exact = mpmath.sqrt(mpmath.fsum(mpmath.mpf(float(v)) ** 2 for v in x))
    n = norm2(x)
    assert mpmath.mpf(float(n.lo)) <= exact <= mpmath.mpf(float(n.hi))
    if exact > 1e-150:
        assert float(n.hi) - float(n.lo) <= 1e-14 * float(exact)


def test_norm2_interval_vector():
    x = iv.interval([-1.0, 3.0, 4.0], [2.0, 3.0, 4.0])
    n = norm2(x)
    assert n.lo <= 5.0 <= n.hi and n.hi >= np.sqrt(29) and n.hi < np.sqrt(29) * (1 + 1e-15)
    # tight squares: the lower bound is the norm with the first component at 0
    assert n.lo > 4.99
    batch = norm2(iv.interval(np.ones((4, 2, 3))), axis=-1)
    assert batch.shape == (4, 2) and (iv.contains(batch, np.sqrt(3.0))).all()


def test_eye_and_norm_inf():
    e = eye(3, (2,))
    assert e.shape == (2, 3, 3) and np.array_equal(e.lo, np.broadcast_to(np.eye(3), (2, 3, 3)))
    a = iv.interval([[-3.0, 1.0], [0.5, 0.5]], [[2.0, 1.0], [0.5, 0.75]])
    assert 4.0 <= norm_inf_upper(a) < 4.0 + 1e-14


@pytest.mark.parametrize("f", PRODUCTS)
def test_an_infinite_or_empty_member_leaves_the_other_members_bits(f):
    """The careful (term by term) product is taken entry by entry where it is needed, so a
    member's result is the same bits alone and next to a member with infinities."""
    rng = np.random.default_rng(4)
    a = rng.standard_normal((6, 3, 3))
    b = rng.standard_normal((6, 3, 3))
    lo, hi = a - 0.01, a + 0.01
    lo[2, 0, 1] = -np.inf  # one infinite entry in member 2
    lo[4, 1, 1] = hi[4, 1, 1] = np.nan  # an empty entry in member 4
    ia, ib = iv.Interval(lo, hi), iv.Interval(b, b + 0.01)
    c = f(ia, ib)
    for i in range(6):
        one = f(ia[i : i + 1], ib[i : i + 1])
        assert np.array_equal(c.lo[i], one.lo[0], equal_nan=True)
        assert np.array_equal(c.hi[i], one.hi[0], equal_nan=True)
    # the rows of member 2 without the infinity keep finite bounds; row 0 is unbounded
    assert np.isfinite(c.lo[2, 1:]).all() and np.isfinite(c.hi[2, 1:]).all()
    assert not np.isfinite(c.lo[2, 0]).all() or not np.isfinite(c.hi[2, 0]).all()
    assert np.isnan(c.lo[4, 1]).all() and np.isfinite(c.lo[4, 0]).all()
