"""Units of model files: the allowed model units and pint parsing of quantity strings.

A model file states one length unit and one angle unit. Numbers written without units are in
those units; strings such as ``"10 um"``, ``"0.5 deg"`` or ``"0.2 mm/rad"`` are parsed by pint
and converted to them. Angles are kept in radians inside premo; :data:`ANGLE_SCALES` gives the
factor from each model angle unit to radians.

The pint registry is built on first use only (it takes a noticeable fraction of a second).
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any, Literal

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

#: factor from each model angle unit to radians
ANGLE_SCALES: dict[str, float] = {
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "mrad": 1e-3,
    "urad": 1e-6,
}

#: what a numeric field measures: a length, an angle, a length per radian (screw pitch) or a
#: plain number (axis direction components, rotation matrix entries)
Kind = Literal["length", "angle", "pitch", "number"]


class QuantityError(ValueError):
    """A quantity string that cannot be read as the wanted kind; the message says what was
    expected (the caller adds file and field)."""


@cache
def registry() -> Any:
    """Return premo's shared pint unit registry (built once, lazily)."""
    import pint

    return pint.UnitRegistry()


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


def parse_quantity(text: str, kind: Kind, length_unit: str, angle_unit: str) -> float:
    """Convert a quantity string to a float in the model's unit for `kind`.

    Parameters
    ----------
    text : str
        A pint expression: ``"10 um"``, ``"0.5 deg"``, ``"1 mm/turn"``, or a unitless one
        (``"1e-3"``, ``"pi/4"``) which is then read in the model's unit for `kind`.
    kind : {"length", "angle", "pitch", "number"}
        What the field measures.
    length_unit, angle_unit : str
        The model's units (keys of :data:`LENGTH_UNITS` and :data:`ANGLE_UNITS`).

    Returns
    -------
    float
        The value in the model's length unit (``length``), the model's angle unit
        (``angle``), model length unit per radian (``pitch``) or a plain number.

    Raises
    ------
    QuantityError
        If pint cannot parse `text`, or its dimension does not fit `kind` (a length in an
        angle field, any length in a model whose length unit is ``unit``, ...).
    """
    ureg = registry()
    try:
        quantity = ureg.parse_expression(text)
    except Exception as exc:  # pint raises several unrelated types for bad input
        raise QuantityError(
            f"a number or a quantity such as '10 um' or '0.5 deg' (cannot read {text!r}: {exc})"
        ) from None
    if not isinstance(quantity, ureg.Quantity):
        quantity = ureg.Quantity(quantity)
    root = ureg.get_root_units(quantity.units)[1]
    if root == ureg.dimensionless:
        # "1e-3", "pi/4": a bare number, read in the model's unit for this field
        return _finite(quantity.m_as("dimensionless"), text)
    if kind == "number":
        raise QuantityError(f"a plain number without units (got {text!r})")
    if kind == "length":
        if LENGTH_UNITS[length_unit] is None:
            raise QuantityError(
                f"a plain number: the model's length unit is 'unit' (dimensionless), so "
                f"{text!r} cannot be converted"
            )
        if root != ureg.meter:
            raise QuantityError(f"a length such as '10 um' (got {text!r}, which is not a length)")
        return _finite(quantity.m_as(LENGTH_UNITS[length_unit]), text)
    if kind == "angle":
        if root != ureg.radian:
            raise QuantityError(f"an angle such as '0.5 deg' (got {text!r}, which is not an angle)")
        return _finite(quantity.m_as(ANGLE_UNITS[angle_unit]), text)
    # pitch: length per angle
    target = LENGTH_UNITS[length_unit]
    wanted = ureg.dimensionless / ureg.radian if target is None else ureg.meter / ureg.radian
    if target is None and root == ureg.meter / ureg.radian:
        raise QuantityError(
            f"a plain number per radian: the model's length unit is 'unit' (dimensionless), "
            f"so {text!r} cannot be converted"
        )
    if root != wanted:
        raise QuantityError(
            f"a length per angle such as '0.1 mm/rad' or '1 mm/turn' (got {text!r})"
        )
    per_rad = quantity * ureg.radian
    value = per_rad.m_as("dimensionless") if target is None else per_rad.m_as(target)
    return _finite(value, text)


def _finite(value: Any, text: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise QuantityError(f"a real number (got {text!r})") from None
    if not math.isfinite(number):
        raise QuantityError(f"a finite number (got {text!r})")
    return number
