"""Quantities of netlist files and actuator options, in SI floats (pint).

The actuator models are physics, not guarantees: every value is read once into the nearest
SI float, through premo's one pint registry (:func:`premo.units.registry`). A netlist states
its length, force and angle units (``units: {length: um}``);
bare numbers in those fields are in those units, bare temperatures are kelvin, and every
material constant must state its unit, as in agent files.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import pint

from premo.units import registry, stray_character

__all__ = [
    "ANGLE_UNITS",
    "DIMENSIONS",
    "FORCE_UNITS",
    "LENGTH_UNITS",
    "QuantityError",
    "quantity_si",
    "registry",
    "si_dimension",
]

#: the length units a netlist may state, with their factor to metres
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9}
#: the force units a netlist may state, with their factor to newtons
FORCE_UNITS: dict[str, float] = {"N": 1.0, "mN": 1e-3, "uN": 1e-6, "nN": 1e-9}
#: the angle units a netlist may state, with their factor to radians
ANGLE_UNITS: dict[str, float] = {
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "mrad": 1e-3,
    "urad": 1e-6,
}

#: every kind of field, with its SI unit (pint syntax) and an example for messages
DIMENSIONS: dict[str, tuple[str, str]] = {
    "length": ("m", "2 um"),
    "angle": ("rad", "1 deg"),
    "force": ("N", "10 uN"),
    "temperature": ("K", "300 K"),
    "pressure": ("Pa", "169 GPa"),
    "density": ("kg/m^3", "2330 kg/m^3"),
    "expansion": ("1/K", "2.6e-6 /K"),
    "conductivity": ("W/m/K", "130 W/m/K"),
    "power": ("W", "10 mW"),
    "current": ("A", "5 mA"),
    "resistivity": ("ohm*m", "2e-5 ohm*m"),
    "stiffness": ("N/m", "1 N/m"),
    "absorption": ("1/m", "1e5 /m"),
    "number": ("", "0.5"),
}


class QuantityError(ValueError):
    """Text that is not a quantity of the expected kind; the message says what was expected."""


def si_dimension(text: str) -> tuple[str, float] | None:
    """The kind (a key of :data:`DIMENSIONS`) and SI magnitude of a quantity string, or None
    when it is a bare number or no known kind (the caller decides what that means)."""
    try:
        q = _parse(text)
    except QuantityError:
        return None
    if not isinstance(q, pint.Quantity) or (q.dimensionless and str(q.units) == "dimensionless"):
        return None
    for kind, (unit, _) in DIMENSIONS.items():
        if kind == "number":
            continue
        try:
            return kind, float(q.to(unit).magnitude)
        except pint.DimensionalityError:
            continue
    return None


@lru_cache(maxsize=4096)
def _parse(text: str) -> Any:
    stray = stray_character(text)
    if stray is not None:
        raise QuantityError(f"unexpected character {stray} in {text!r}")
    try:
        return registry().Quantity(text)
    except pint.OffsetUnitCalculusError:
        raise QuantityError(
            f"a temperature difference in K, not an offset scale ({text!r}; write K or delta_degC)"
        ) from None
    except Exception as exc:  # pint raises several unrelated exception types
        raise QuantityError(f"could not parse {text!r} ({exc})") from None


def quantity_si(value: Any, kind: str, scale: float | None = None) -> float:
    """The SI value of a number or quantity string of the given kind.

    Parameters
    ----------
    value : int, float or str
        A bare number or a quantity string such as ``"2 um"``.
    kind : str
        A key of :data:`DIMENSIONS`.
    scale : float, optional
        The factor of a bare number to SI (the file's unit for lengths, forces, angles);
        None refuses a bare non-zero number (material constants must state their unit).

    Returns
    -------
    float
        The finite SI value.

    Raises
    ------
    QuantityError
        For text that cannot be read, the wrong dimension, a bare number where a unit is
        required, or a value that is not finite.
    """
    unit, example = DIMENSIONS[kind]
    what = f"a quantity such as '{example}'" if unit else "a plain number"
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise QuantityError(f"{what} (got {value!r})")
    if isinstance(value, int | float):
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            raise QuantityError(f"a finite value (got {value!r})")
        if unit and scale is None and number != 0.0:
            raise QuantityError(f"{what} with its unit stated (got the bare number {number:g})")
        return number * (1.0 if scale is None else scale)
    return _text_si(value, kind, scale)


@lru_cache(maxsize=8192)
def _text_si(value: str, kind: str, scale: float | None) -> float:
    """:func:`quantity_si` of a string, cached: sweeps re-read the same texts."""
    unit, example = DIMENSIONS[kind]
    what = f"a quantity such as '{example}'" if unit else "a plain number"
    q = _parse(value)
    if not isinstance(q, pint.Quantity):
        return quantity_si(float(q), kind, scale)
    if q.dimensionless and str(q.units) == "dimensionless":
        return quantity_si(float(q.magnitude), kind, scale)
    if not unit:
        raise QuantityError(f"{what} without units (got {value!r})")
    try:
        mag = float(q.to(unit).magnitude)
    except pint.DimensionalityError:
        raise QuantityError(f"{what} (got {value!r}, of another dimension)") from None
    except pint.OffsetUnitCalculusError:
        raise QuantityError(f"a temperature difference in K (got {value!r})") from None
    if not math.isfinite(mag):
        raise QuantityError(f"a finite value (got {value!r})")
    return mag
