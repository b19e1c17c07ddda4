"""Unit parsing for agent files and the command line (pint)."""

from __future__ import annotations

import math
import unicodedata
from functools import lru_cache
from typing import Any

import pint

from premo.errors import ModelError

#: symbols that belong in a unit (pint reads them); pint's tokenizer silently drops any
#: other symbol, so '80 um☃' would read as 80 um
_UNIT_SYMBOLS = frozenset("°²³·")


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The pint registry used by :mod:`premo.microagent` (created once)."""
    return pint.UnitRegistry()


def stray_character(text: str) -> str | None:
    """The first character of ``text`` that cannot be part of a quantity (a control,
    format or symbol character such as an emoji), described, or None."""
    for ch in text:
        if ch.isascii():
            if ch.isprintable():
                continue
        elif unicodedata.category(ch)[0] in "LN" or ch in _UNIT_SYMBOLS:
            continue
        return f"U+{ord(ch):04X} ({unicodedata.name(ch, 'unnamed')})"
    return None


def quantity(text: str) -> Any:
    """``text`` read by pint, refusing characters pint would silently skip.

    Raises
    ------
    ValueError
        A stray character; pint's own exceptions for text it cannot read.
    """
    stray = stray_character(text)
    if stray is not None:
        raise ValueError(f"unexpected character {stray}")
    return registry().Quantity(text)


def parse_quantity(value: Any, unit: str, source: str, field: str) -> float:
    """Convert ``value`` (a string such as ``"2 ms"``) to a float in ``unit``.

    Dimensionless ``unit`` (``""``) also accepts plain numbers; dimensional quantities must
    state their unit. Raises :class:`premo.errors.ModelError` naming ``source`` and ``field``.
    """
    ureg = registry()
    target = ureg.Unit(unit) if unit else ureg.dimensionless
    what = (
        f"a quantity with units of {ureg.get_dimensionality(target)}"
        if unit
        else "a dimensionless number"
    )
    example = f"e.g. '1 {unit}'" if unit else "e.g. 0.5"
    if isinstance(value, bool):
        raise ModelError(source, field, f"expected {what}, {example}")
    if isinstance(value, int | float):
        try:
            number = float(value)
        except OverflowError:  # an integer of hundreds of digits
            number = math.inf
        if unit and number != 0.0:
            raise ModelError(
                source,
                field,
                f"expected {what} stated explicitly, {example}; got the bare number {number:g}",
            )
        if not math.isfinite(number):
            raise ModelError(source, field, f"expected a finite value, got {number}")
        return number
    if not isinstance(value, str):
        raise ModelError(source, field, f"expected {what}, {example}; got {type(value).__name__}")
    try:
        q: Any = quantity(value)
    except Exception as exc:  # pint raises several unrelated exception types
        raise ModelError(
            source, field, f"expected {what}, {example}; could not parse {value!r} ({exc})"
        ) from None
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(float(q), "dimensionless")
    try:
        mag = q.to(target).magnitude
    except pint.DimensionalityError:
        raise ModelError(source, field, f"expected {what}, {example}; got {value!r}") from None
    if not math.isfinite(mag):
        raise ModelError(source, field, f"expected a finite value, got {value!r}")
    return float(mag)
