"""Exact real numbers from text: decimal literals and pi, enclosed in one outward rounding.

A number a user writes in a file is a decimal, and the quantity it stands for may carry an
irrational unit factor (a degree is pi/180 rad). premo's guarantee starts there: the interval
analysed must contain the exact value written, not the float a parser happened to produce.
This is IEEE 1788's text-to-interval (section 12.11.3): ``0.1`` becomes the tightest binary64
interval that contains 1/10.

An :class:`Exact` is a closed interval with rational endpoints (:class:`fractions.Fraction`).
Sums, differences, products, quotients and integer powers of them are computed without any
rounding; pi is the rational interval of its first 80 decimals (width ``1e-80``). Only
:meth:`Exact.enclose` rounds, once, outward, through :mod:`premo.interval.rounding`. The
result is the tightest binary64 interval unless a bound lies within ``1e-80`` relative of a
float, where it may be one ulp wider.

The magnitudes are kept within the binary64 range (an intermediate value beyond ``2**1100``
raises :class:`OverflowError`), and denominators are trimmed outward to ``2**-2200``, far
below the smallest subnormal, so no text can make the arithmetic blow up.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

from premo.interval import rounding as r

__all__ = ["PI", "DecimalFloat", "Exact", "parse_decimal"]

# the first 80 decimals of pi (checked against mpmath in tests/interval/test_exact.py)
_PI_80 = Fraction(
    "3.14159265358979323846264338327950288419716939937510582097494459230781640628620899"
)
_HUGE = Fraction(2) ** 1100
_GRID = 2**2200
_MAX_EXPONENT = 1024

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def _trim_down(q: Fraction) -> Fraction:
    if q.denominator.bit_length() <= 2300:
        return q
    return Fraction((q.numerator * _GRID) // q.denominator, _GRID)


def _trim_up(q: Fraction) -> Fraction:
    if q.denominator.bit_length() <= 2300:
        return q
    return Fraction(-((-q.numerator * _GRID) // q.denominator), _GRID)


class DecimalFloat(float):
    """A float that remembers the decimal text it was read from (a file parser's float), so
    that :meth:`Exact.of` encloses what was written, not the float it rounded to."""

    text: str

    def __new__(cls, text: str) -> DecimalFloat:
        obj = super().__new__(cls, float(text.replace("_", "")))
        obj.text = text
        return obj

    def __getnewargs__(self) -> tuple[str]:  # type: ignore[override]
        return (self.text,)


@dataclass(frozen=True)
class Exact:
    """A closed interval ``[lo, hi]`` with rational endpoints (see the module docstring).

    Parameters
    ----------
    lo, hi : fractions.Fraction
        ``lo <= hi``; a single rational number has ``lo == hi``.
    """

    lo: Fraction
    hi: Fraction

    def __post_init__(self) -> None:
        if self.lo > self.hi:
            raise ValueError(f"Exact needs lo <= hi, got [{self.lo}, {self.hi}]")
        if abs(self.lo) > _HUGE or abs(self.hi) > _HUGE:
            raise OverflowError("a value beyond the binary64 range")

    # ------------------------------------------------------------------ construction
    @classmethod
    def of(cls, value: int | float | str | Fraction) -> Exact:
        """The exact value of an int, a Fraction, a decimal string, or a float.

        A float stands for the shortest decimal that rounds to it (``0.1`` is 1/10, as a
        user who typed it meant); the tightest enclosure of that decimal contains the float
        itself, so both readings are covered.
        """
        if isinstance(value, bool):
            raise TypeError("a number, not a bool")
        if isinstance(value, int | Fraction):
            q = Fraction(value)
            return cls(q, q)
        if isinstance(value, DecimalFloat):
            return parse_decimal(value.text)
        if isinstance(value, float):
            return parse_decimal(repr(value))
        return parse_decimal(value)

    @classmethod
    def hull(cls, a: Exact, b: Exact) -> Exact:
        """The smallest interval containing both."""
        return cls(min(a.lo, b.lo), max(a.hi, b.hi))

    # ------------------------------------------------------------------ arithmetic
    def __add__(self, other: Exact) -> Exact:
        return Exact(self.lo + other.lo, self.hi + other.hi)

    def __sub__(self, other: Exact) -> Exact:
        return Exact(self.lo - other.hi, self.hi - other.lo)

    def __neg__(self) -> Exact:
        return Exact(-self.hi, -self.lo)

    def __mul__(self, other: Exact) -> Exact:
        products = (
            self.lo * other.lo,
            self.lo * other.hi,
            self.hi * other.lo,
            self.hi * other.hi,
        )
        return Exact(_trim_down(min(products)), _trim_up(max(products)))

    def __truediv__(self, other: Exact) -> Exact:
        if other.lo <= 0 <= other.hi:
            raise ZeroDivisionError("division by an interval that contains zero")
        return self * Exact(1 / other.hi, 1 / other.lo)

    def __pow__(self, n: int) -> Exact:
        if abs(n) > _MAX_EXPONENT:
            raise OverflowError(f"an exponent of magnitude at most {_MAX_EXPONENT}")
        if n < 0:
            return Exact(Fraction(1), Fraction(1)) / (self**-n)
        result = Exact(Fraction(1), Fraction(1))
        base = self
        while n:
            if n & 1:
                result = result * base
            n >>= 1
            if n:
                base = base.sqr()
        return result

    def sqr(self) -> Exact:
        """``{x**2}`` (tighter than ``x * x`` when the interval contains 0)."""
        lo2, hi2 = self.lo * self.lo, self.hi * self.hi
        low = Fraction(0) if self.lo <= 0 <= self.hi else min(lo2, hi2)
        return Exact(_trim_down(low), _trim_up(max(lo2, hi2)))

    # ------------------------------------------------------------------ floats
    @property
    def is_point(self) -> bool:
        """Whether the interval is one rational number."""
        return self.lo == self.hi

    def enclose(self) -> tuple[float, float]:
        """The binary64 enclosure ``(lo, hi)``, rounded outward once."""
        return r.fraction_down(self.lo), r.fraction_up(self.hi)

    def nearest(self) -> float:
        """The float nearest the midpoint: the nominal value for floats (Monte Carlo,
        plots), the nearest float to the exact value where that is rational."""
        return r.fraction_nearest((self.lo + self.hi) / 2)


PI = Exact(_PI_80, _PI_80 + Fraction(1, 10**80))


def parse_decimal(text: str) -> Exact:
    """The exact value of a decimal literal such as ``"0.1"``, ``"-2.5e-3"`` or ``"7"``.

    Underscores between digits are ignored (YAML 1.1 allows them). Raises
    :class:`ValueError` for anything else (``"nan"``, ``"inf"``, ``"0x1p3"``, ``""``) and
    :class:`OverflowError` for a magnitude beyond the binary64 range. A magnitude below
    ``2**-2200`` is enclosed by ``[0, 2**-2200]`` (with its sign), which rounds to the same
    floats as the exact value.
    """
    compact = text.strip().replace("_", "")
    if not _DECIMAL.fullmatch(compact):
        raise ValueError(f"not a decimal number: {text!r}")
    mantissa, _, exponent = compact.lower().partition("e")
    sign = -1 if mantissa.startswith("-") else 1
    digits = mantissa.lstrip("+-")
    whole, _, frac = digits.partition(".")
    integer = int((whole + frac) or "0")
    power = (int(exponent) if exponent else 0) - len(frac)
    if integer == 0:
        return Exact(Fraction(0), Fraction(0))
    magnitude = len(str(integer)) + power  # the value lies in [10**(magnitude-1), 10**magnitude)
    if magnitude > 340:
        raise OverflowError(f"{text!r} is beyond the binary64 range")
    if magnitude < -700:
        tiny = Fraction(1, _GRID)
        return Exact(Fraction(0), tiny) if sign > 0 else Exact(-tiny, Fraction(0))
    q = sign * Fraction(integer) * Fraction(10) ** power
    return Exact(q, q)
