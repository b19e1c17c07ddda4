"""Exact reals from text (premo.interval.exact) and the rational roundings behind them."""

from __future__ import annotations

import math
import pickle
from fractions import Fraction

import mpmath
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from premo.interval import rounding
from premo.interval.exact import PI, DecimalFloat, Exact, parse_decimal


def _tightest(q: Fraction) -> tuple[float, float]:
    """An independent rounding: the floats adjacent to q by bisection over float bits."""
    f = float(q)
    lo = f if Fraction(f) <= q else math.nextafter(f, -math.inf)
    hi = f if Fraction(f) >= q else math.nextafter(f, math.inf)
    return lo, hi


rationals = st.fractions(max_denominator=10**30).filter(lambda q: abs(q) < 10**300)


@settings(max_examples=300, deadline=None)
@given(q=rationals)
def test_fraction_rounding_is_directed_and_tightest(q: Fraction) -> None:
    down, up = rounding.fraction_down(q), rounding.fraction_up(q)
    assert Fraction(down) <= q <= Fraction(up)
    # tightest: the next float inward is on the wrong side
    assert Fraction(math.nextafter(down, math.inf)) > q or down == up
    assert Fraction(math.nextafter(up, -math.inf)) < q or down == up
    assert (down, up) == _tightest(q)


def test_fraction_rounding_beyond_the_range() -> None:
    huge = Fraction(10) ** 400
    assert rounding.fraction_down(huge) == rounding.MAX
    assert rounding.fraction_up(huge) == math.inf
    assert rounding.fraction_down(-huge) == -math.inf
    tiny = Fraction(1, 10**400)
    assert rounding.fraction_down(tiny) == 0.0
    assert rounding.fraction_up(tiny) == 5e-324


def test_pi_enclosure_against_mpmath() -> None:
    mpmath.mp.dps = 100
    assert mpmath.mpf(PI.lo.numerator) / PI.lo.denominator < mpmath.pi
    assert mpmath.mpf(PI.hi.numerator) / PI.hi.denominator > mpmath.pi
    assert PI.hi - PI.lo == Fraction(1, 10**80)
    lo, hi = PI.enclose()
    assert (lo, hi) == (rounding.PI_LO, rounding.PI_HI)


digits = st.integers(min_value=0, max_value=10**25)


@settings(max_examples=300, deadline=None)
@given(
    mantissa=digits,
    scale=st.integers(0, 30),
    exponent=st.integers(-330, 300),
    negative=st.booleans(),
)
def test_decimal_text_is_read_exactly(
    mantissa: int, scale: int, exponent: int, negative: bool
) -> None:
    text = str(mantissa)
    if scale:
        text = text.rjust(scale + 1, "0")
        text = f"{text[:-scale]}.{text[-scale:]}"
    text = f"{'-' if negative else ''}{text}e{exponent}"
    exact = Fraction(mantissa, 10**scale) * Fraction(10) ** exponent * (-1 if negative else 1)
    assume(abs(exact) < Fraction(rounding.MAX))
    e = parse_decimal(text)
    assert e.lo == e.hi == exact
    assert e.enclose() == _tightest(exact)
    assert e.nearest() == float(exact)


@pytest.mark.parametrize("text", ["nan", "inf", "0x1p3", "", "1e", "1.2.3", "--1", "1 2"])
def test_not_decimals_are_refused(text: str) -> None:
    with pytest.raises(ValueError):
        parse_decimal(text)


def test_magnitudes_beyond_the_range() -> None:
    with pytest.raises(OverflowError):
        parse_decimal("1e400")
    with pytest.raises(OverflowError):
        parse_decimal("1e999999999999")  # refused at once, not computed
    lo, hi = parse_decimal("1e-999999999999").enclose()
    assert (lo, hi) == (0.0, 5e-324)
    lo, hi = parse_decimal("-3e-800").enclose()
    assert (lo, hi) == (-5e-324, 0.0)


@settings(max_examples=200, deadline=None)
@given(a=rationals, b=rationals, n=st.integers(-6, 6))
def test_arithmetic_is_exact(a: Fraction, b: Fraction, n: int) -> None:
    x, y = Exact.of(a), Exact.of(b)
    assert (x + y).lo == a + b and (x - y).hi == a - b and (x * y).lo == a * b
    if b != 0:
        assert (x / y).lo == a / b
    if a != 0 or n >= 0:
        assert (x**n).lo == a**n


def test_interval_products_and_squares() -> None:
    x = Exact(Fraction(-2), Fraction(3))
    assert (x * x).lo == -6 and (x * x).hi == 9
    assert x.sqr().lo == 0 and x.sqr().hi == 9
    with pytest.raises(ZeroDivisionError):
        Exact.of(1) / x
    with pytest.raises(OverflowError):
        Exact.of(2) ** 5000


def test_floats_stand_for_their_shortest_decimal() -> None:
    assert Exact.of(0.1).lo == Fraction(1, 10)
    lo, hi = Exact.of(0.1).enclose()
    assert lo <= 0.1 <= hi and lo < hi  # the float 0.1 itself is inside
    # a file's float keeps the digits written
    long = DecimalFloat("0.43180000000000000001")
    assert Exact.of(long).lo == Fraction("0.43180000000000000001")
    assert pickle.loads(pickle.dumps(long)).text == long.text
