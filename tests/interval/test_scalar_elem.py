"""The compiled elementary functions, reverse operations and matmul against the numpy
implementation they replaced, and batch against scalar.

``tests/data/elementary_reference.npz`` holds the numpy implementation's results (recorded
by ``tests/interval/elementary_reference.py`` at commit 6ff6e4d) and the values numpy's libm
gave at the endpoints involved. The kernels call glibc's libm (through numba), numpy's ufuncs
may call SIMD versions whose last bit differs: equality is required wherever both libms give
the same value at those endpoints (most entries); everywhere, the kernels' enclosures must
contain the exact image of sampled points (mpmath at 80 digits). Every array function must
equal its endpoint-pair kernel entry by entry, serial and parallel loops alike.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mpmath
import numpy as np
import pytest
from elementary_reference import MATMUL_SHAPES
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.interval import elementary as el
from premo.interval import linalg
from premo.interval import reverse as rv
from premo.interval import rounding as r
from premo.interval import scalar_elem as se
from premo.interval.array import Interval
from premo.interval.scalar_atan2 import atan2_ii

REF = np.load(Path(__file__).parents[1] / "data" / "elementary_reference.npz")
KERNELS: dict[str, tuple[Any, int]] = {
    "sin": (se.sin_i, se.SIN),
    "cos": (se.cos_i, se.COS),
    "tan": (se.tan_i, se.TAN),
    "exp": (se.exp_i, se.EXP),
    "log": (se.log_i, se.LOG),
    "asin": (se.asin_i, se.ASIN),
    "acos": (se.acos_i, se.ACOS),
    "atan": (se.atan_i, se.ATAN),
}


def _apply(f: Callable[..., tuple[float, ...]], *cols: np.ndarray) -> tuple[np.ndarray, ...]:
    """``f`` entry by entry from Python (the scalar kernel, no loop)."""
    out = [f(*(float(c[i]) for c in cols)) for i in range(len(cols[0]))]
    return tuple(np.array(v) for v in zip(*out, strict=True))


def _same(got: tuple[np.ndarray, ...], want: tuple[np.ndarray, ...], mask: Any = True) -> None:
    for g, w in zip(got, want, strict=True):
        bad = mask & ~((g == w) | (np.isnan(g) & np.isnan(w)))
        assert not np.any(bad), list(zip(g[bad][:5], w[bad][:5], strict=True))


def _libm_agrees(op: int, recorded: np.ndarray, x: np.ndarray, y: np.ndarray | None = None) -> Any:
    """Where the kernels' libm gives numpy's recorded value (NaN: outside the domain)."""
    ys = np.zeros_like(x) if y is None else y
    mine = np.array([se.libm(op, float(a), float(b)) for a, b in zip(x, ys, strict=True)])
    return (mine == recorded) | np.isnan(mine) & np.isnan(recorded)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_forward_equals_numpy_implementation(name: str) -> None:
    kern, op = KERNELS[name]
    lo, hi = REF["x"]
    ref = REF[name]
    clip = (lambda e: np.clip(e, -1, 1)) if name in ("asin", "acos") else (lambda e: e)
    ok = _libm_agrees(op, ref[2], clip(lo)) & _libm_agrees(op, ref[3], clip(hi))
    assert ok.mean() > 0.5, ok.mean()  # the comparison is not vacuous
    got = getattr(el, name)(Interval(lo, hi))
    _same((got.lo, got.hi), (ref[0], ref[1]), ok)
    _same(_apply(kern, lo, hi), (got.lo, got.hi))


def test_atan2_equals_numpy_implementation() -> None:
    ylo, yhi, xlo, xhi, want_lo, want_hi, *corners = REF["atan2"]
    ok = np.ones(len(ylo), bool)
    for c, (yy, xx) in zip(corners, [(y, x) for y in (ylo, yhi) for x in (xlo, xhi)], strict=True):
        ok &= _libm_agrees(se.ATAN2, c, yy, xx) | np.isnan(yy) | np.isnan(xx)
    assert ok.mean() > 0.5
    got = el.atan2(Interval(ylo, yhi), Interval(xlo, xhi))
    _same((got.lo, got.hi), (want_lo, want_hi), ok)
    _same(_apply(atan2_ii, ylo, yhi, xlo, xhi), (got.lo, got.hi))


@pytest.mark.parametrize("mode", ["fast", "tight"])
@pytest.mark.parametrize("name", ["sin", "cos", "sqr"])
def test_unary_reverse_equals_numpy_implementation(name: str, mode: str) -> None:
    c_lo, c_hi = REF["c"]
    x_lo, x_hi = REF["x"]
    ok: Any = True
    if name != "sqr":
        op, key = (se.ASIN, "c_libm") if name == "sin" else (se.ACOS, "c_libm_acos")
        cc = [np.clip(e, -1, 1) for e in (c_lo, c_hi)]
        ok = _libm_agrees(op, REF[key][0], cc[0]) & _libm_agrees(op, REF[key][1], cc[1])
    kern = {"sin": se.sin_rev_i, "cos": se.cos_rev_i, "sqr": se.sqr_rev_i}[name]
    with r.rounding_mode(mode):  # type: ignore[arg-type]
        got = getattr(rv, f"{name}_rev")(Interval(c_lo, c_hi), Interval(x_lo, x_hi))
    _same((got.lo, got.hi), tuple(REF[f"{name}_rev_{mode}"]), ok)
    tight = mode == "tight"
    one = _apply(lambda a, b, c, d: kern(a, b, c, d, tight), c_lo, c_hi, x_lo, x_hi)
    _same(one, (got.lo, got.hi))


@pytest.mark.parametrize("mode", ["fast", "tight"])
def test_mul_rev_equals_numpy_implementation(mode: str) -> None:
    a, c, x = Interval(*REF["a"]), Interval(*REF["x"]), Interval(*REF["c"])
    want = REF[f"mul_rev_{mode}"]
    with r.rounding_mode(mode):  # type: ignore[arg-type]
        got = rv.mul_rev(a, c, x)
        p1, p2 = rv.mul_rev_to_pair(a, c)
    # -0.0 and 0.0 compare equal: the numpy version kept a -0.0 quotient where no
    # divisor of the array contained zero
    _same((got.lo, got.hi, p1.lo, p1.hi, p2.lo, p2.hi), tuple(want))
    tight = mode == "tight"
    one = _apply(lambda *v: se.mul_rev_i(*v, tight), c.lo, c.hi, a.lo, a.hi, x.lo, x.hi)
    _same(one, (got.lo, got.hi))


@pytest.mark.parametrize("mode", ["fast", "tight"])
@pytest.mark.parametrize("i", range(3))
def test_matmul_equals_numpy_implementation(i: int, mode: str) -> None:
    sa, sb = MATMUL_SHAPES[i]
    a = Interval(*(e.reshape(sa) for e in REF[f"matmul{i}_{mode}"]))
    b = Interval(*(e.reshape(sb) for e in REF[f"matmul{i}_{mode}_b"]))
    with r.rounding_mode(mode):  # type: ignore[arg-type]
        got = linalg.matmul(a, b)
        assert len(sa) == 2 or not np.isfinite(got.lo).all()  # the careful path ran
        one = [linalg.matmul(a[t], b[t if sb[0] > 1 else 0]) for t in range(sa[0])]
    _same((got.lo.ravel(), got.hi.ravel()), tuple(REF[f"matmul{i}_{mode}_out"]))
    if len(sa) == 3:  # batch == its members one by one
        _same((got.lo, got.hi), (np.stack([o.lo for o in one]), np.stack([o.hi for o in one])))


@pytest.mark.parametrize("mode", ["fast", "tight"])
def test_parallel_loops_equal_the_scalar_kernels(mode: str) -> None:
    """Arrays of PARALLEL_MIN entries or more run the parallel loops: same bits."""
    rng = np.random.default_rng(5)
    n = el.PARALLEL_MIN + 7
    lo = rng.uniform(-10, 10, n) * 10.0 ** rng.integers(-3, 3, n)
    hi = lo + rng.uniform(0, 3, n)
    x = Interval(lo, hi)
    for name in ("sin", "exp", "log"):
        got = getattr(el, name)(x)
        _same(_apply(KERNELS[name][0], lo, hi), (got.lo, got.hi))
    c = Interval(lo * 0.1, hi * 0.1)
    tight = mode == "tight"
    with r.rounding_mode(mode):  # type: ignore[arg-type]
        got = rv.cos_rev(c, x)
        m = rv.mul_rev(c, x, Interval(-hi, -lo))
    _same(_apply(lambda *v: se.cos_rev_i(*v, tight), lo * 0.1, hi * 0.1, lo, hi), (got.lo, got.hi))
    one = _apply(lambda *v: se.mul_rev_i(*v, tight), lo, hi, lo * 0.1, hi * 0.1, -hi, -lo)
    _same(one, (m.lo, m.hi))


# ------------------------------------------------------------------ containment
_MP = {
    "sin": mpmath.sin,
    "cos": mpmath.cos,
    "tan": mpmath.tan,
    "exp": mpmath.exp,
    "log": mpmath.log,
    "asin": mpmath.asin,
    "acos": mpmath.acos,
    "atan": mpmath.atan,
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
    kern, f = KERNELS[name][0], _MP[name]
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
