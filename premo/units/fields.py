"""Units of model files: exact quantities in a model's length and angle units.

A model file states one length unit and one angle unit. Numbers written without units are in
those units; strings such as ``"10 um"``, ``"0.5 deg"``, ``"0.2 mm/rad"`` or
``"1 mm + 20 um"`` are quantities, read exactly by :func:`premo.units.text.read_exact`, so
that :func:`parse_exact` returns a rational interval (:class:`premo.interval.exact.Exact`)
that contains the exact value of what was written; it is rounded to floats once, outward, by
the caller (see :mod:`premo.interval.exact`).

Internal units: lengths in the model's length unit, angles in radians, pitch in model length
unit per radian.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from premo.interval.exact import PI, Exact
from premo.units.core import QuantityError
from premo.units.text import ONE, ExactQuantity, ratio, read_exact

__all__ = [
    "ANGLE_SCALES",
    "ANGLE_UNITS",
    "LENGTH_UNITS",
    "Kind",
    "angle_factor",
    "parse_exact",
    "parse_nearest",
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


_MODEL_LENGTH = {"m": ONE, "mm": ratio(1, 1000), "um": ratio(1, 10**6), "nm": ratio(1, 10**9)}
_MODEL_ANGLE = {
    "rad": ONE,
    "deg": PI / ratio(180),
    "mrad": ratio(1, 1000),
    "urad": ratio(1, 10**6),
}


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
        q = read_exact(obj)
    else:
        try:
            q = ExactQuantity(Exact.of(obj))
        except OverflowError:
            raise QuantityError(f"a number within the binary64 range (got {obj!r})") from None
    try:
        return _to_internal(q, kind, length_unit, angle_unit, str(obj))
    except OverflowError:
        raise QuantityError(f"a number within the binary64 range (got {obj!r})") from None


def _to_internal(
    q: ExactQuantity, kind: Kind, length_unit: str, angle_unit: str, text: str
) -> Exact:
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


def parse_nearest(obj: Any, kind: Kind, length_unit: str, angle_unit: str) -> float:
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
        dims = read_exact(text).dims
    except (QuantityError, OverflowError):
        return None
    kinds: dict[tuple[int, int], Kind] = {(1, 0): "length", (0, 1): "angle", (0, 0): "number"}
    return kinds.get(dims)
