"""Unit parsing for agent files and the command line (pint)."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import pint

from premo.errors import ModelError


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The pint registry used by :mod:`premo.microagent` (created once)."""
    return pint.UnitRegistry()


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
        if unit and float(value) != 0.0:
            raise ModelError(
                source,
                field,
                f"expected {what} stated explicitly, {example}; got the bare number {value}",
            )
        return float(value)
    if not isinstance(value, str):
        raise ModelError(source, field, f"expected {what}, {example}; got {type(value).__name__}")
    try:
        q: Any = ureg.Quantity(value)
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
    return float(mag)
