"""Quantity text read exactly: a rational interval with its length and angle dimensions.

The grammar is ``+ - * / ** ^``, parentheses and implicit products (``10 um``,
``2 pi rad``) over decimal numbers, ``pi`` and unit names. Every number is the decimal it is
written as (:func:`premo.interval.exact.parse_decimal`) and every unit factor is exact, so
:func:`read_exact` returns an :class:`~premo.interval.exact.Exact` that contains the value
written. pint (:func:`premo.units.core.registry`) resolves unit names: prefixes, plurals,
symbols such as ``µm``, and the dimension of units of other kinds. The factor of each base
unit comes from :data:`EXACT_UNITS`, since pint's own factors are floats (``degree`` is
``pi/180`` rounded); a length or angle unit not listed there is refused, not converted
approximately.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

from premo.interval.exact import PI, Exact, parse_decimal
from premo.units.core import QuantityError, registry

__all__ = ["EXACT_UNITS", "ONE", "ExactQuantity", "ratio", "read_exact"]

#: the exact number 1
ONE = Exact(Fraction(1), Fraction(1))


def ratio(p: int, q: int = 1) -> Exact:
    """The exact rational ``p/q``."""
    r = Fraction(p, q)
    return Exact(r, r)


#: exact factors of pint's base units to the metre or the radian, and their dimension
#: exact factors of pint's base units to the metre or the radian, and their dimension
#: exponents (length, angle)
EXACT_UNITS: dict[str, tuple[Exact, tuple[int, int]]] = {
    "meter": (ONE, (1, 0)),
    "micron": (ratio(1, 10**6), (1, 0)),
    "angstrom": (ratio(1, 10**10), (1, 0)),
    "inch": (ratio(254, 10**4), (1, 0)),
    "foot": (ratio(3048, 10**4), (1, 0)),
    "thou": (ratio(254, 10**7), (1, 0)),
    "radian": (ONE, (0, 1)),
    "degree": (PI / ratio(180), (0, 1)),
    "arcminute": (PI / ratio(10800), (0, 1)),
    "arcsecond": (PI / ratio(648000), (0, 1)),
    "turn": (PI * ratio(2), (0, 1)),
    "grade": (PI / ratio(200), (0, 1)),
}


# ---------------------------------------------------------------------------- the parser
@dataclass(frozen=True)
class ExactQuantity:
    """An exact value in metres and radians with its (length, angle) exponents."""

    value: Exact
    dims: tuple[int, int] = (0, 0)
    #: a unit of another dimension (a time, a mass) took part: the value is no length,
    #: angle or number whatever the exponents say
    foreign: bool = False


_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d[\d_]*\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[^\W\d]\w*)|(?P<op>\*\*|[-+*/^()]))"
)


def _tokens(text: str) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            bad = text[pos:].lstrip()[:1]
            raise QuantityError(
                f"a number or a quantity such as '10 um' or '0.5 deg' (cannot read {text!r}: "
                f"{bad!r} is not part of a number, a unit or + - * / ** ( ))"
            )
        kind = m.lastgroup or "op"
        out.append((kind, m.group(kind)))
        pos = m.end()
    return out


class _Parser:
    """Recursive descent over ``+ - * / ** ^``, parentheses and implicit products
    (``10 um``, ``2 pi rad``)."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.toks = _tokens(text)
        self.i = 0

    def error(self, why: str) -> QuantityError:
        return QuantityError(
            f"a number or a quantity such as '10 um' or '0.5 deg' (cannot read {self.text!r}: "
            f"{why})"
        )

    def peek(self) -> tuple[str, str] | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self) -> tuple[str, str]:
        tok = self.peek()
        if tok is None:
            raise self.error("incomplete expression")
        self.i += 1
        return tok

    def parse(self) -> ExactQuantity:
        if not self.toks:
            raise QuantityError("a number or a quantity such as '10 um' (got an empty string)")
        q = self.sum()
        if self.peek() is not None:
            raise self.error(f"unexpected {self.peek()[1]!r}")  # type: ignore[index]
        return q

    def sum(self) -> ExactQuantity:
        q = self.product()
        while (tok := self.peek()) is not None and tok[1] in "+-" and tok[0] == "op":
            self.take()
            r = self.product()
            if r.dims != q.dims or r.foreign != q.foreign:
                raise self.error("a sum of quantities of different dimensions")
            value = q.value + r.value if tok[1] == "+" else q.value - r.value
            q = ExactQuantity(value, q.dims, q.foreign)
        return q

    def product(self) -> ExactQuantity:
        q = self.unary()
        while (tok := self.peek()) is not None:
            if tok[0] == "op" and tok[1] in "*/":
                self.take()
                r = self.unary()
                q = _mul(q, r) if tok[1] == "*" else _div(q, r, self)
            elif tok[0] != "op" or tok[1] == "(":
                q = _mul(q, self.power())  # implicit product: "10 um", "2 pi rad"
            else:
                break
        return q

    def unary(self) -> ExactQuantity:
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] in "+-":
            self.take()
            q = self.unary()
            return ExactQuantity(-q.value, q.dims, q.foreign) if tok[1] == "-" else q
        return self.power()

    def power(self) -> ExactQuantity:
        q = self.atom()
        tok = self.peek()
        if tok is not None and tok[1] in ("**", "^"):
            self.take()
            sign, tok = 1, self.take()
            if tok[1] in "+-" and tok[0] == "op":
                sign, tok = (-1 if tok[1] == "-" else 1), self.take()
            if tok[0] != "num" or not tok[1].isdigit():
                raise self.error("an integer exponent")
            n = sign * int(tok[1])
            try:
                return ExactQuantity(q.value**n, (q.dims[0] * n, q.dims[1] * n), q.foreign)
            except (OverflowError, ZeroDivisionError) as exc:
                raise self.error(str(exc)) from None
        return q

    def atom(self) -> ExactQuantity:
        kind, text = self.take()
        if kind == "num":
            try:
                return ExactQuantity(parse_decimal(text))
            except OverflowError:
                raise self.error("a number beyond the binary64 range") from None
        if kind == "name":
            return _unit(text, self)
        if text == "(":
            q = self.sum()
            if self.take()[1] != ")":
                raise self.error("a closing parenthesis")
            return q
        raise self.error(f"unexpected {text!r}")


def _mul(a: ExactQuantity, b: ExactQuantity) -> ExactQuantity:
    dims = (a.dims[0] + b.dims[0], a.dims[1] + b.dims[1])
    return ExactQuantity(a.value * b.value, dims, a.foreign or b.foreign)


def _div(a: ExactQuantity, b: ExactQuantity, parser: _Parser) -> ExactQuantity:
    try:
        value = a.value / b.value
    except ZeroDivisionError:
        raise parser.error("a division by zero") from None
    return ExactQuantity(
        value, (a.dims[0] - b.dims[0], a.dims[1] - b.dims[1]), a.foreign or b.foreign
    )


@cache
def _resolve(name: str) -> tuple[Exact, tuple[int, int]] | None:
    """The exact factor and dimensions of a unit name, or None if pint or premo lacks it."""
    ureg = registry()
    try:
        candidates = ureg.parse_unit_name(name)
    except Exception:  # pint raises several types for odd names
        return None
    for prefix, base, _ in candidates:
        if base not in EXACT_UNITS:
            continue
        factor, dims = EXACT_UNITS[base]
        if prefix:
            scale = Fraction(repr(float(ureg._prefixes[prefix].converter.scale)))
            factor = factor * Exact(scale, scale)
        return factor, dims
    return None


@cache
def _foreign(name: str) -> bool:
    """Whether pint knows ``name`` as a unit of neither length nor angle (``s``, ``kg``)."""
    ureg = registry()
    try:
        dims = ureg.get_dimensionality(name)
    except Exception:  # pint raises several types for odd names
        return False
    return bool(dims) and dict(dims) != {"[length]": 1}


def _unit(name: str, parser: _Parser) -> ExactQuantity:
    if name == "pi":
        return ExactQuantity(PI)
    if name.lower() in ("nan", "inf", "infinity"):
        raise parser.error(f"{name!r} is no finite number")
    found = _resolve(name)
    if found is None and _foreign(name):
        return ExactQuantity(ONE, (0, 0), foreign=True)
    if found is None:
        raise parser.error(
            f"unknown unit {name!r}; units converted exactly are lengths (m, mm, um, nm, "
            f"inch, ...) and angles (rad, mrad, urad, deg, arcmin, arcsec, revolution, grad)"
        )
    return ExactQuantity(found[0], found[1])


def read_exact(text: str) -> ExactQuantity:
    """The exact value of quantity text in metres and radians, with its dimensions.

    Raises
    ------
    QuantityError
        Text outside the grammar, an unknown unit, a sum of different dimensions.
    OverflowError
        A value beyond the binary64 range.
    """
    return _Parser(text).parse()
