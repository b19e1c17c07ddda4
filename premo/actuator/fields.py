"""Field reading of netlist files: numbers, quantities and expressions in the file's units.

:class:`FieldReader` turns one field of the document into SI, or raises the one-line
:class:`premo.errors.ModelError` that names the file and the field; the sections of a netlist
are read by :mod:`premo.actuator.reader` on top of it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

from premo.actuator.parts import Parameter
from premo.actuator.units import QuantityError, quantity_si
from premo.errors import ModelError
from premo.interval.ctx import fp
from premo.kinematics.expr import Expr, ExpressionError, parse
from premo.yamlfile import check_keys

__all__ = ["MAX_ELEMENTS", "FieldReader", "show"]

#: most elements one beam may have (a typo of 1e6 would otherwise take minutes)
MAX_ELEMENTS = 10_000


@lru_cache(maxsize=1024)
def _expression(text: str) -> Expr:
    return parse(text)


class FieldReader:
    """Field-by-field reading of one document, with its units and parameters."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.scales = {"length": 1.0, "force": 1.0, "angle": 1.0}
        self.units = {"length": "m", "force": "N", "angle": "rad"}
        self.params: dict[str, Parameter] = {}

    def scale(self, kind: str) -> float | None:
        """The SI value of a bare number of this kind (None: the unit must be stated)."""
        if kind == "stiffness":
            return self.scales["force"] / self.scales["length"]
        if kind in ("temperature", "number"):
            return 1.0
        return self.scales.get(kind)

    def fail(self, path: str, expected: str) -> ModelError:
        return ModelError(self.source, path, f"expected {expected}")

    def mapping(
        self, obj: Any, path: str, keys: Sequence[str], required: Sequence[str] = ()
    ) -> Mapping[str, Any]:
        if not isinstance(obj, Mapping):
            raise self.fail(path, f"a mapping with keys {', '.join(keys)} (got {show(obj)})")
        check_keys(obj, keys, self.source, path)
        for key in required:
            if key not in obj:
                raise self.fail(f"{path}.{key}" if path else key, "this key (it is required)")
        return obj

    def sequence(self, obj: Any, path: str, what: str) -> Sequence[Any]:
        if not isinstance(obj, list | tuple):
            raise self.fail(path, f"a list of {what} (got {show(obj)})")
        return obj

    def text(self, obj: Any, path: str) -> str:
        if not isinstance(obj, str) or not obj.strip():
            raise self.fail(path, f"a non-empty string (got {show(obj)})")
        return obj

    # -- numbers ------------------------------------------------------------------------

    def value(self, obj: Any, path: str, kind: str) -> float:
        """A number, a quantity string or an expression over the parameters, in SI."""
        scale = self.scale(kind)
        expr = self.expression(obj, path)
        try:
            if expr is not None:
                env = {k: p.value for k, p in self.params.items()}
                try:
                    result = float(expr.evaluate(fp, env))
                except (ZeroDivisionError, OverflowError, ValueError) as exc:
                    raise QuantityError(f"an expression with a value ({obj!r}: {exc})") from None
                if not math.isfinite(result):
                    raise QuantityError(f"an expression with a finite value (got {obj!r})")
                return result * (1.0 if scale is None else scale)
            return quantity_si(obj, kind, scale)
        except QuantityError as exc:
            raise self.fail(path, str(exc)) from None

    def positive(self, obj: Any, path: str, kind: str, zero: bool = False) -> float:
        v = self.value(obj, path, kind)
        if v < 0 or (v == 0 and not zero):
            bound = ">= 0" if zero else "> 0"
            raise self.fail(path, f"a value {bound} (got {obj!r})")
        return v

    def expression(self, obj: Any, path: str) -> Expr | None:
        """An expression if ``obj`` is a text naming a parameter, else None."""
        if not isinstance(obj, str) or not self.params:
            return None
        names = set(re.findall(r"[^\W\d]\w*", obj))
        if not names & set(self.params):
            return None
        try:
            expr = _expression(obj)
        except (ExpressionError, ValueError) as exc:
            raise self.fail(path, f"an arithmetic expression ({exc})") from None
        unknown = sorted(expr.names - set(self.params))
        if unknown:
            known = ", ".join(self.params)
            raise self.fail(path, f"an expression over {known} (unknown name {unknown[0]!r})")
        return expr

    def vector(self, obj: Any, path: str, kind: str) -> tuple[float, float]:
        if not isinstance(obj, list | tuple) or len(obj) != 2:
            raise self.fail(path, f"a pair [x, y] (got {show(obj)})")
        return self.value(obj[0], f"{path}[0]", kind), self.value(obj[1], f"{path}[1]", kind)

    def count(self, obj: Any, path: str) -> int:
        v = self.value(obj, path, "number")
        if v != int(v) or not 1 <= v <= MAX_ELEMENTS:
            raise self.fail(path, f"a whole number of elements from 1 to {MAX_ELEMENTS}")
        return int(v)

    # -- sections -----------------------------------------------------------------------

    def node(self, obj: Any, path: str, nodes: Mapping[str, Any]) -> str:
        if not isinstance(obj, str) or obj not in nodes:
            known = ", ".join(list(nodes)[:12])
            raise self.fail(path, f"a node name ({known}; got {show(obj)})")
        return obj


def show(obj: Any) -> str:
    """A short ``repr`` for messages."""
    text = repr(obj)
    return text if len(text) <= 60 else text[:57] + "..."
