"""The compiled endpoint-pair kernels of :mod:`premo.interval.scalar_elem` and
:mod:`premo.interval.scalar_atan2` against the array implementations of
:mod:`premo.interval.elementary` and :mod:`premo.interval.reverse`, value for value.

The kernels call glibc's libm (through numba), numpy's ufuncs may call SIMD versions whose
last bit differs: equality is required where both libms give the same value at the
endpoints involved; elsewhere the kernels' enclosures must contain the exact image of
sampled points (mpmath at 80 digits).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.interval import elementary as el
from premo.interval import reverse as rv
from premo.interval import rounding as r
from premo.interval.array import Interval
from premo.interval.scalar_atan2 import atan2_ii
from premo.interval.scalar_elem import (
    acos_i,
    asin_i,
    atan_i,
    cos_i,
    cos_rev_i,
    exp_i,
    log_i,
    mul_rev_i,
    mul_rev_to_pair_i,
    sin_i,
    sin_rev_i,
    sqr_rev_i,
    tan_i,
)

Pair = Callable[[float, float], tuple[float, float]]
_SPECIAL = [
    0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, 3.0, -3.0, math.inf, -math.inf, 5e-324, -5e-324,
    r.HALF_PI_LO, r.HALF_PI_HI, r.PI_LO, r.PI_HI, -r.PI_HI, 2 * r.PI_HI, 1e-300, 710.0,
    -745.5, r.TRIG_MAX_ARG, -r.TRIG_MAX_ARG, math.nextafter(r.TRIG_MAX_ARG, math.inf),
    1e300, -1e300, 0.99999999, -1.0000001,
]  # fmt: skip


def _intervals(n: int = 4000, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Endpoint arrays mixing special values, random magnitudes, narrow and empty entries."""
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-8, 4, n)
    a = rng.uniform(-1, 1, n) * scale
    b = a + np.where(rng.random(n) < 0.5, rng.uniform(0, 1, n) * scale, rng.uniform(0, 10, n))
    sp = np.array(_SPECIAL)
    pa, pb = np.meshgrid(sp, sp)
    p_lo, p_hi = np.minimum(pa, pb).ravel(), np.maximum(pa, pb).ravel()
    valid = np.isfinite(p_lo) | np.isfinite(p_hi)  # [inf, inf] is no interval
    lo = np.concatenate([a, p_lo[valid], [np.nan]])
    hi = np.concatenate([b, p_hi[valid], [np.nan]])
    return lo, hi


def _apply(f: Callable[..., tuple[float, ...]], *cols: np.ndarray) -> tuple[np.ndarray, ...]:
    out = [f(*(float(c[i]) for c in cols)) for i in range(len(cols[0]))]
    return tuple(np.array(v) for v in zip(*out, strict=True))


def _same(got: tuple[np.ndarray, ...], want: Interval, mask: np.ndarray) -> None:
    for g, w in zip(got, (want.lo, want.hi), strict=True):
        bad = mask & ~((g == w) | (np.isnan(g) & np.isnan(w)))
        assert not bad.any(), list(zip(g[bad][:5], w[bad][:5], strict=True))


def _agree(f: Callable[[float], float], uf: np.ufunc, *xs: np.ndarray) -> np.ndarray:
    """Where glibc's ``f`` and numpy's ``uf`` give the same value at every ``xs``."""
    ok = np.ones(xs[0].shape, bool)
    for x in xs:
        with np.errstate(all="ignore"):
            want = uf(x)
        got = np.array([_call(f, v) for v in x])
        ok &= (got == want) | np.isnan(got) & np.isnan(want)
    return ok


def _call(f: Callable[[float], float], v: float) -> float:
    try:
        return f(float(v))
    except (ValueError, OverflowError):
        return math.nan  # outside the domain: the kernels never use that value


FORWARD = [
    (sin_i, el.sin, math.sin, np.sin),
    (cos_i, el.cos, math.cos, np.cos),
    (tan_i, el.tan, math.tan, np.tan),
    (exp_i, el.exp, math.exp, np.exp),
    (log_i, el.log, math.log, np.log),
    (asin_i, el.asin, math.asin, np.arcsin),
    (acos_i, el.acos, math.acos, np.arccos),
    (atan_i, el.atan, math.atan, np.arctan),
]


@pytest.mark.parametrize(("kern", "arr", "f", "uf"), FORWARD, ids=[v[2].__name__ for v in FORWARD])
def test_forward_equals_array(
    kern: Pair, arr: Callable[[Interval], Interval], f: Callable[[float], float], uf: np.ufunc
) -> None:
    lo, hi = _intervals()
    with np.errstate(all="ignore"):
        want = arr(Interval(lo, hi))
        clip = np.clip if uf in (np.arcsin, np.arccos) else (lambda v, a, b: v)
        ok = _agree(f, uf, clip(lo, -1, 1), clip(hi, -1, 1))
    assert ok.mean() > 0.5  # the comparison is not vacuous
    _same(_apply(kern, lo, hi), want, ok)


def test_atan2_equals_array() -> None:
    ylo, yhi = _intervals(1500, 1)
    xlo, xhi = _intervals(1500, 2)
    n = min(len(ylo), len(xlo))
    ylo, yhi, xlo, xhi = ylo[:n], yhi[:n], np.roll(xlo[:n], 7), np.roll(xhi[:n], 7)
    with np.errstate(all="ignore"):
        want = el.atan2(Interval(ylo, yhi), Interval(xlo, xhi))
    ok = np.ones(n, bool)
    for yy in (ylo, yhi):
        for xx in (xlo, xhi):
            with np.errstate(all="ignore"):
                same = np.arctan2(yy, xx) == np.array(
                    [math.atan2(a, b) for a, b in zip(yy, xx, strict=True)]
                )
                ok &= same | np.isnan(yy) | np.isnan(xx)
    assert ok.mean() > 0.5
    _same(_apply(atan2_ii, ylo, yhi, xlo, xhi), want, ok)


@pytest.mark.parametrize("mode", ["fast", "tight"])
@pytest.mark.parametrize("name", ["sin", "cos", "sqr"])
def test_unary_reverse_equals_array(name: str, mode: str) -> None:
    clo, chi = _intervals(1500, 3)
    xlo, xhi = _intervals(1500, 4)
    n = min(len(clo), len(xlo))
    clo, chi = clo[:n] * 0.3, chi[:n] * 0.3  # many constraints inside [-1, 1]
    xlo, xhi = np.roll(xlo[:n], 11), np.roll(xhi[:n], 11)
    kern, arr, f, uf = {
        "sin": (sin_rev_i, rv.sin_rev, math.asin, np.arcsin),
        "cos": (cos_rev_i, rv.cos_rev, math.acos, np.arccos),
        "sqr": (sqr_rev_i, rv.sqr_rev, math.sqrt, np.sqrt),
    }[name]
    tight = mode == "tight"
    with r.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        want = arr(Interval(clo, chi), Interval(xlo, xhi))
        cc = [np.clip(v, -1, 1) for v in (clo, chi)] if name != "sqr" else [clo, chi]
        ok = _agree(f, uf, *cc) if name != "sqr" else np.ones(n, bool)
    got = _apply(lambda a, b, c, d: kern(a, b, c, d, tight), clo, chi, xlo, xhi)
    _same(got, want, ok)


@pytest.mark.parametrize("mode", ["fast", "tight"])
def test_mul_rev_equals_array(mode: str) -> None:
    alo, ahi = _intervals(1200, 5)
    clo, chi = _intervals(1200, 6)
    blo, bhi = _intervals(1200, 7)
    n = min(len(alo), len(clo), len(blo))
    args = [v[:n] for v in (clo, chi)] + [np.roll(v[:n], 3) for v in (alo, ahi)]
    args += [np.roll(v[:n], 5) for v in (blo, bhi)]
    tight = mode == "tight"
    with r.rounding_mode(mode), np.errstate(all="ignore"):  # type: ignore[arg-type]
        c, a, b = Interval(args[0], args[1]), Interval(args[2], args[3]), Interval(args[4], args[5])
        want = rv.mul_rev(a, c, b)
        p1, p2 = rv.mul_rev_to_pair(a, c)
    got = _apply(lambda *v: mul_rev_i(*v, tight), *args)
    _same(got, want, np.ones(n, bool))
    pair = _apply(lambda *v: mul_rev_to_pair_i(*v, tight), args[2], args[3], args[0], args[1])
    _same(pair[:2], p1, np.ones(n, bool))
    _same(pair[2:], p2, np.ones(n, bool))


# ------------------------------------------------------------------ containment
_MP = {
    "sin": (sin_i, mpmath.sin),
    "cos": (cos_i, mpmath.cos),
    "tan": (tan_i, mpmath.tan),
    "exp": (exp_i, mpmath.exp),
    "log": (log_i, mpmath.log),
    "asin": (asin_i, mpmath.asin),
    "acos": (acos_i, mpmath.acos),
    "atan": (atan_i, mpmath.atan),
}
_DOMAIN = {"log": (1e-300, 1e300), "asin": (-1.0, 1.0), "acos": (-1.0, 1.0), "exp": (-745.0, 709.0)}


@settings(deadline=None, max_examples=300)
@given(
    name=st.sampled_from(sorted(_MP)),
    a=st.floats(-1e6, 1e6),
    w=st.floats(0, 10),
    t=st.floats(0, 1),
)
def test_kernels_contain_the_exact_image(name: str, a: float, w: float, t: float) -> None:
    kern, f = _MP[name]
    d_lo, d_hi = _DOMAIN.get(name, (-r.TRIG_MAX_ARG, r.TRIG_MAX_ARG))
    lo = min(max(a, d_lo), d_hi)
    hi = min(lo + w, d_hi)
    x = lo + t * (hi - lo)
    x = min(max(x, lo), hi)
    y_lo, y_hi = kern(lo, hi)
    with mpmath.workdps(80):
        y = f(mpmath.mpf(x))
        if name == "tan" and not math.isfinite(y_lo):
            return
        assert mpmath.mpf(y_lo) <= y <= mpmath.mpf(y_hi), (name, lo, hi, x, y_lo, y_hi)
