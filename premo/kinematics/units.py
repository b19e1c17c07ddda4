"""Units of model files: exact quantities from text, in the model's units.

A model file states one length unit and one angle unit. Numbers written without units are in
those units; strings such as ``"10 um"``, ``"0.5 deg"``, ``"0.2 mm/rad"`` or
``"1 mm + 20 um"`` are quantities. Every number is read as the decimal it is written as, and
every unit factor is exact (a rational, times a power of pi for angles), so that
:func:`parse_exact` returns a rational interval (:class:`premo.interval.exact.Exact`) that
contains the exact value of what was written; it is rounded to floats once, outward, by the
caller (see :mod:`premo.interval.exact`).

pint resolves unit names (prefixes, plurals, symbols such as ``µm``) and their dimension; the
factor of each base unit comes from :data:`EXACT_UNITS`, since pint's own factors are
floats (``degree`` is ``pi/180`` rounded). A unit that is not listed there is refused with
a message, not converted approximately.

Internal units: lengths in the model's length unit, angles in radians, pitch in model length
unit per radian.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import Any, Literal

from premo.interval.exact import PI, Exact, parse_decimal

__all__ = [
    "ANGLE_SCALES",
    "ANGLE_UNITS",
    "EXACT_UNITS",
    "LENGTH_UNITS",
    "Kind",
    "QuantityError",
    "angle_factor",
    "parse_exact",
    "parse_quantity",
    "quantity_kind",
    "unit_label",
]

#: model length units and their pint names; ``unit`` is a dimensionless length
LENGTH_UNITS: dict[str, str | None] = {
    "m": "meter",
    "mm": "millimeter",
    "um": "micrometer",
    "nm": "nanometer",
    "unit": None,
}

#: model angle units and their pint names
ANGLE_UNITS: dict[str, str] = {
    "rad": "radian",
    "deg": "degree",
    "mrad": "milliradian",
    "urad": "microradian",
}

#: float factor from each model angle unit to radians (for nominal floats only; the
#: exact factor is :func:`angle_factor`)
ANGLE_SCALES: dict[str, float] = {
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "mrad": 1e-3,
    "urad": 1e-6,
}

Kind = Literal["length", "angle", "pitch", "number"]

_ONE = Exact(Fraction(1), Fraction(1))


def _ratio(p: int, q: int = 1) -> Exact:
    r = Fraction(p, q)
    return Exact(r, r)


#: exact factors of pint's base units to the metre or the radian, and their dimension
#: exponents (length, angle)
EXACT_UNITS: dict[str, tuple[Exact, tuple[int, int]]] = {
    "meter": (_ONE, (1, 0)),
    "micron": (_ratio(1, 10**6), (1, 0)),
    "angstrom": (_ratio(1, 10**10), (1, 0)),
    "inch": (_ratio(254, 10**4), (1, 0)),
    "foot": (_ratio(3048, 10**4), (1, 0)),
    "thou": (_ratio(254, 10**7), (1, 0)),
    "radian": (_ONE, (0, 1)),
    "degree": (PI / _ratio(180), (0, 1)),
    "arcminute": (PI / _ratio(10800), (0, 1)),
    "arcsecond": (PI / _ratio(648000), (0, 1)),
    "turn": (PI * _ratio(2), (0, 1)),
    "grade": (PI / _ratio(200), (0, 1)),
}

_MODEL_LENGTH = {"m": _ONE, "mm": _ratio(1, 1000), "um": _ratio(1, 10**6), "nm": _ratio(1, 10**9)}
_MODEL_ANGLE = {
    "rad": _ONE,
    "deg": PI / _ratio(180),
    "mrad": _ratio(1, 1000),
    "urad": _ratio(1, 10**6),
}


class QuantityError(ValueError):
    """A quantity string that cannot be read as the wanted kind; the message says what was
    expected (the caller adds file and field)."""


@cache
def registry() -> Any:
    """Return premo's shared pint unit registry (built once, lazily)."""
    import pint

    return pint.UnitRegistry()


def angle_factor(angle_unit: str) -> Exact:
    """The exact factor from a model angle unit to radians (``pi/180`` for ``deg``)."""
    return _MODEL_ANGLE[angle_unit]


def unit_label(kind: Kind, length_unit: str, angle_unit: str) -> str:
    """Return the unit a field of `kind` is stored in, as printed in tables.

    Angles print in the model's angle unit, pitch in model length per radian, and plain
    numbers as ``"1"``.
    """
    if kind == "length":
        return length_unit
    if kind == "angle":
        return angle_unit
    if kind == "pitch":
        return f"{length_unit}/rad"
    return "1"


# ---------------------------------------------------------------------------- the parser
@dataclass(frozen=True)
class _Q:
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

    def parse(self) -> _Q:
        if not self.toks:
            raise QuantityError("a number or a quantity such as '10 um' (got an empty string)")
        q = self.sum()
        if self.peek() is not None:
            raise self.error(f"unexpected {self.peek()[1]!r}")  # type: ignore[index]
        return q

    def sum(self) -> _Q:
        q = self.product()
        while (tok := self.peek()) is not None and tok[1] in "+-" and tok[0] == "op":
            self.take()
            r = self.product()
            if r.dims != q.dims:
                raise self.error("a sum of quantities of different dimensions")
            q = _Q(q.value + r.value if tok[1] == "+" else q.value - r.value, q.dims)
        return q

    def product(self) -> _Q:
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

    def unary(self) -> _Q:
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] in "+-":
            self.take()
            q = self.unary()
            return _Q(-q.value, q.dims) if tok[1] == "-" else q
        return self.power()

    def power(self) -> _Q:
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
                return _Q(q.value**n, (q.dims[0] * n, q.dims[1] * n))
            except (OverflowError, ZeroDivisionError) as exc:
                raise self.error(str(exc)) from None
        return q

    def atom(self) -> _Q:
        kind, text = self.take()
        if kind == "num":
            try:
                return _Q(parse_decimal(text))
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


def _mul(a: _Q, b: _Q) -> _Q:
    dims = (a.dims[0] + b.dims[0], a.dims[1] + b.dims[1])
    return _Q(a.value * b.value, dims, a.foreign or b.foreign)


def _div(a: _Q, b: _Q, parser: _Parser) -> _Q:
    try:
        value = a.value / b.value
    except ZeroDivisionError:
        raise parser.error("a division by zero") from None
    return _Q(value, (a.dims[0] - b.dims[0], a.dims[1] - b.dims[1]), a.foreign or b.foreign)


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


def _unit(name: str, parser: _Parser) -> _Q:
    if name == "pi":
        return _Q(PI)
    found = _resolve(name)
    if found is None and _foreign(name):
        return _Q(_ONE, (0, 0), foreign=True)
    if found is None:
        raise parser.error(
            f"unknown unit {name!r}; units converted exactly are lengths (m, mm, um, nm, "
            f"inch, ...) and angles (rad, mrad, urad, deg, arcmin, arcsec, revolution, grad)"
        )
    return _Q(found[0], found[1])


# ---------------------------------------------------------------------------- front end
def parse_exact(obj: Any, kind: Kind, length_unit: str, angle_unit: str) -> Exact:
    """The exact value of a number or quantity string, in internal units.

    Parameters
    ----------
    obj : int, float or str
        A number (an int; a float stands for its shortest decimal) or a quantity string
        (``"10 um"``, ``"0.5 deg"``, ``"1 mm/turn"``, ``"pi/4"``, ``"1 mm + 20 um"``). A
        bare number is in the model's unit for `kind`.
    kind : {"length", "angle", "pitch", "number"}
        What the field measures.
    length_unit, angle_unit : str
        The model's units (keys of :data:`LENGTH_UNITS` and :data:`ANGLE_UNITS`).

    Returns
    -------
    Exact
        Contains the exact value: model length unit (``length``), rad (``angle``), model
        length unit per rad (``pitch``), or a plain number.

    Raises
    ------
    QuantityError
        If the text cannot be read, a unit is unknown, or the dimension does not fit `kind`.
    """
    if isinstance(obj, bool):
        raise QuantityError(f"a number (got {obj!r})")
    if not isinstance(obj, int | float | str):
        raise QuantityError(f"a number or a quantity string (got {obj!r})")
    if isinstance(obj, float) and not math.isfinite(obj):
        raise QuantityError(f"a finite number (got {obj!r})")
    if isinstance(obj, str):
        q = _Parser(obj).parse()
    else:
        try:
            q = _Q(Exact.of(obj))
        except OverflowError:
            raise QuantityError(f"a number within the binary64 range (got {obj!r})") from None
    try:
        return _to_internal(q, kind, length_unit, angle_unit, str(obj))
    except OverflowError:
        raise QuantityError(f"a number within the binary64 range (got {obj!r})") from None


def _to_internal(q: _Q, kind: Kind, length_unit: str, angle_unit: str, text: str) -> Exact:
    length_factor = _MODEL_LENGTH.get(length_unit)
    if q.foreign:
        what = {
            "length": "a length such as '10 um'",
            "angle": "an angle such as '0.5 deg'",
            "pitch": "a length per angle such as '0.1 mm/rad'",
            "number": "a plain number without units",
        }[kind]
        raise QuantityError(f"{what} (got {text!r}, of another dimension)")
    if q.dims == (0, 0):
        # a bare number is in the model's unit for the field
        if kind == "angle":
            return q.value * _MODEL_ANGLE[angle_unit]
        return q.value
    if kind == "number":
        raise QuantityError(f"a plain number without units (got {text!r})")
    wanted = {"length": (1, 0), "angle": (0, 1), "pitch": (1, -1)}[kind]
    if q.dims != wanted and not (kind == "pitch" and q.dims == (0, -1)):
        expected = {
            "length": "a length such as '10 um'",
            "angle": "an angle such as '0.5 deg'",
            "pitch": "a length per angle such as '0.1 mm/rad' or '1 mm/turn'",
        }[kind]
        what = {"length": "a length", "angle": "an angle", "pitch": "a length per angle"}[kind]
        raise QuantityError(f"{expected} (got {text!r}, which is not {what})")
    if kind != "angle" and (q.dims[0] != 0) != (length_factor is not None):
        per = " per radian" if kind == "pitch" else ""
        if length_factor is not None:
            raise QuantityError(f"a length per angle such as '0.1 mm/rad' (got {text!r})")
        raise QuantityError(
            f"a plain number{per}: the model's length unit is 'unit' (dimensionless), so "
            f"{text!r} cannot be converted"
        )
    if q.dims[0]:
        assert length_factor is not None
        return q.value / length_factor
    return q.value


def parse_quantity(obj: Any, kind: Kind, length_unit: str, angle_unit: str) -> float:
    """The nearest float to :func:`parse_exact`'s value, in the model's unit for `kind`
    (angles in the model's angle unit). For reporting; bounds use :func:`parse_exact`."""
    exact = parse_exact(obj, kind, length_unit, angle_unit)
    if kind == "angle":
        exact = exact / _MODEL_ANGLE[angle_unit]
    value = exact.nearest()
    if not math.isfinite(value):
        raise QuantityError(f"a finite number (got {obj!r})")
    return value


def quantity_kind(text: str) -> Kind | None:
    """``"length"`` or ``"angle"`` if `text` is a quantity of that dimension, ``"number"``
    if it is a bare number, None if it cannot be read (the caller reports that later)."""
    try:
        dims = _Parser(text).parse().dims
    except (QuantityError, OverflowError):
        return None
    kinds: dict[tuple[int, int], Kind] = {(1, 0): "length", (0, 1): "angle", (0, 0): "number"}
    return kinds.get(dims)
