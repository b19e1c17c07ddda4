"""Units and quantity text, for every file and option premo reads.

One pint registry (:func:`registry`) resolves every unit name, and quantity text is read in
one of two ways, by what the value is for:

* **Model files** (guarantees): :func:`parse_exact` reads numbers and quantity strings
  exactly, as rational intervals in the model's units (:mod:`premo.units.fields`, over the
  grammar of :mod:`premo.units.text`), with exact unit factors; only lengths and angles.
* **Physics** (agent files, agent options, fit-tau headers): :func:`parse_quantity` and
  :func:`parse_si` read any dimension into SI floats through pint (:mod:`premo.units.physics`),
  by way of :func:`quantity`, which refuses characters pint would silently skip.

This package sits beside :mod:`premo.errors` below every other package: it imports only
:mod:`premo.errors` and :mod:`premo.interval.exact`.
"""

from __future__ import annotations

from premo.units.core import QuantityError, quantity, registry, stray_character
from premo.units.fields import (
    ANGLE_SCALES,
    ANGLE_UNITS,
    LENGTH_UNITS,
    Kind,
    angle_factor,
    parse_exact,
    parse_nearest,
    quantity_kind,
    unit_label,
)
from premo.units.physics import parse_quantity, parse_si
from premo.units.text import EXACT_UNITS, read_exact

__all__ = [
    "ANGLE_SCALES",
    "ANGLE_UNITS",
    "EXACT_UNITS",
    "LENGTH_UNITS",
    "Kind",
    "QuantityError",
    "angle_factor",
    "parse_exact",
    "parse_nearest",
    "parse_quantity",
    "parse_si",
    "quantity",
    "quantity_kind",
    "read_exact",
    "registry",
    "stray_character",
    "unit_label",
]
