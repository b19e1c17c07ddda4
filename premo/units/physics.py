"""Physics values in SI floats: agent files, agent options and measured-data headers.

The micro-agent models are physics, not guarantees, so these values are the floats pint
computes, with pint's whole syntax (``"0.4 W/mm^2"``, ``"2 m²"``, ``"90 °"``, ``"3 Ω"``),
through the one registry and the one text reader of :mod:`premo.units.core` (which refuses
the characters pint would silently skip). Offset temperature scales (``degC``) are refused
by pint as ambiguous; every result is finite.
"""

from __future__ import annotations

import math
from typing import Any

from premo.errors import ModelError, PremoError
from premo.units.core import quantity, registry

__all__ = ["parse_quantity", "parse_si"]


def parse_quantity(value: Any, unit: str, source: str, field: str) -> float:
    """Convert ``value`` (a string such as ``"2 ms"``) to a float in ``unit``.

    Dimensionless ``unit`` (``""``) also accepts plain numbers; dimensional quantities must
    state their unit. Raises :class:`premo.errors.ModelError` naming ``source`` and ``field``.
    """
    import pint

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


def parse_si(text: str, unit: str, option: str) -> float:
    """A command-line value in SI base units; a bare number is in ``unit``.

    Parameters
    ----------
    text : str
        ``"1.1 kHz"``, ``"20 ms"``, or a bare number such as ``"1100"``.
    unit : str
        The unit of a bare number and the dimension wanted (pint syntax); ``""`` for a
        dimensionless fraction.
    option : str
        How errors name the value (``"--frequency"``).

    Raises
    ------
    premo.errors.PremoError
        ``"<option>: expected ..."`` for text of another dimension, text pint cannot read
        and values that are not finite.
    """
    ureg = registry()
    expected = f"a number or a quantity in units of {unit}" if unit else "a fraction"
    try:
        number: float | None = float(text)
    except ValueError:
        number = None
    if number is not None:
        value = float(ureg.Quantity(number, unit).to_base_units().magnitude) if unit else number
    else:
        try:
            q: Any = quantity(text)
            target = ureg.Quantity(1.0, unit or "dimensionless")
            if q.dimensionality != target.dimensionality:
                raise ValueError
            value = float(q.to_base_units().magnitude)
        except Exception:
            raise PremoError(f"{option}: expected {expected}, got {text!r}") from None
    # 1e400 reads as inf: refused here, or a later check would blame another option
    if not math.isfinite(value):
        raise PremoError(f"{option}: expected a finite value, got {text!r}")
    return value
