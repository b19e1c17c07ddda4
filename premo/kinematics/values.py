"""The number handling of the model-file reader: values, intervals, tolerances, boxes,
expressions over shared parameters, the ``parameters:`` section and joint configurations.

Every number is read exactly in internal units (:func:`premo.units.parse_exact`) and
rounded outward once (see ``docs/model-format.md``). :func:`read_configs` reads
configurations given as text, for a file and for the command line alike.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any, cast

import numpy as np

from premo.errors import ModelError
from premo.interval.exact import Exact
from premo.kinematics.expr import Expr, ExpressionError, parse
from premo.kinematics.specs import Box, JointSpec, NamedParameter, readonly
from premo.units import Kind, QuantityError, angle_factor, parse_exact, quantity_kind
from premo.yamlfile import check_keys

__all__ = [
    "ZERO",
    "ValueReader",
    "describe",
    "exact_box",
    "fixed_mask",
    "read_configs",
    "tol_box",
]


def _has_own_reason(exc: ExpressionError) -> bool:
    """Whether a refused expression says more than the quantity parser would.

    An incomplete text (``"l1 +"``) or well-formed Python that the grammar refuses (a call
    of ``__import__``, an attribute) does; other bad syntax (``"2 m"`` where a parameter is
    named ``m``) may still be a quantity, so the quantity parser has the last word there.
    """
    return not isinstance(exc.__context__, SyntaxError) or "is incomplete" in str(exc)


def describe(value: Any) -> str:
    """``repr(value)``, cut to 60 characters for messages."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def tol_box(value: Exact, tol: Exact) -> Exact:
    """``value +- tol`` (``tol >= 0``), exactly."""
    return value + Exact(-tol.hi, tol.hi)


ZERO = Exact(Fraction(0), Fraction(0))


def exact_box(
    values: Sequence[Exact], nominals: Sequence[Exact]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Outward enclosures ``(lo, hi)`` of exact values and the nearest floats of their
    nominals, as flat float64 arrays."""
    bounds = [v.enclose() for v in values]
    lo = np.array([b[0] for b in bounds], dtype=np.float64)
    hi = np.array([b[1] for b in bounds], dtype=np.float64)
    mid = np.array([v.nearest() for v in nominals], dtype=np.float64)
    return lo, hi, mid


def fixed_mask(values: Sequence[Exact]) -> np.ndarray:
    """Whether each exact value is one number: a rational, or a multiple of pi known to
    80 digits (its width is then far below any tolerance)."""
    return np.array([v.hi - v.lo <= Fraction(1, 2**200) * abs(v.hi) for v in values])


class ValueReader:
    """Reads the values of one model file; every error names source and field path."""

    def __init__(self, source: str) -> None:
        self.source = source
        self.length_unit = "unit"
        self.angle_unit = "rad"
        self.params: dict[str, NamedParameter] = {}

    def fail(self, path: str, expected: str) -> ModelError:
        return ModelError(self.source, path, expected)

    # -- structure ----------------------------------------------------------------------

    def mapping(
        self, obj: Any, path: str, required: Sequence[str], optional: Sequence[str] = ()
    ) -> Mapping[str, Any]:
        what = path or "(top level)"
        if not isinstance(obj, Mapping):
            raise self.fail(
                what, f"a mapping with keys {', '.join(required)} (got {describe(obj)})"
            )
        check_keys(obj, (*required, *optional), self.source, path)
        prefix = f"{path}." if path else ""
        for key in required:
            if key not in obj:
                raise self.fail(f"{prefix}{key}", "a required entry (missing)")
        return obj

    def sequence(self, obj: Any, path: str, what: str) -> Sequence[Any]:
        if isinstance(obj, str | bytes) or not isinstance(obj, Sequence):
            raise self.fail(path, f"{what} (got {describe(obj)})")
        return obj

    def string(self, obj: Any, path: str) -> str:
        if not isinstance(obj, str) or not obj.strip():
            raise self.fail(path, f"a non-empty string (got {describe(obj)})")
        return obj

    # -- numbers ------------------------------------------------------------------------

    def exact(self, obj: Any, path: str, kind: Kind) -> Exact:
        """A single value, a number or a quantity string: its exact value in internal units
        (angles in rad)."""
        try:
            return parse_exact(obj, kind, self.length_unit, self.angle_unit)
        except QuantityError as exc:
            raise self.fail(path, str(exc)) from None

    def model_units(self, value: Exact, kind: Kind) -> float:
        """The float nearest an exact internal value, in the model's units (for display)."""
        return (value / angle_factor(self.angle_unit) if kind == "angle" else value).nearest()

    def expression(self, obj: Any, path: str) -> Expr | None:
        """An expression over the named parameters, or None if ``obj`` is not one."""
        if not isinstance(obj, str):
            return None
        # a text naming a parameter, or a dunder name (never a unit), is meant as an
        # expression; anything else is a number or a quantity, read by the caller
        names = set(re.findall(r"[^\W\d]\w*", obj))
        if not (names & set(self.params) or any(n.startswith("__") for n in names)):
            return None
        try:
            expr = parse(obj)
        except ExpressionError as exc:
            if not _has_own_reason(exc):
                return None  # plain bad syntax: "2 m" may still be a quantity
            raise self.fail(
                path, f"a number, a quantity or an arithmetic expression ({exc})"
            ) from None
        except ValueError as exc:  # a literal such as 1e999 that is no finite number
            raise self.fail(
                path, f"an arithmetic expression of finite numbers (cannot read {obj!r}: {exc})"
            ) from None
        if not expr.names:
            return None
        unknown = sorted(expr.names - set(self.params))
        if unknown:
            over = f"over the parameters {', '.join(self.params)} " if self.params else ""
            raise self.fail(path, f"an expression {over}(unknown name {unknown[0]!r} in {obj!r})")
        return expr

    def expr_interval(self, expr: Expr) -> tuple[float, float]:
        """Enclosure of an expression's values over the parameter boxes."""
        from premo.interval import Interval
        from premo.interval.ctx import iv

        env = {k: Interval(p.lo, p.hi) for k, p in self.params.items()}
        v = expr.evaluate(iv, env)
        v = v if isinstance(v, Interval) else Interval(v, v)
        return float(v.lo), float(v.hi)

    def interval(self, obj: Any, path: str, kind: Kind) -> Exact:
        """A number, a quantity string or a [lo, hi] pair of them, exactly, internal units."""
        if isinstance(obj, list | tuple):
            if len(obj) != 2:
                raise self.fail(
                    path, f"a number, a quantity string or a [lo, hi] pair (got {describe(obj)})"
                )
            lo = self.exact(obj[0], f"{path}[0]", kind)
            hi = self.exact(obj[1], f"{path}[1]", kind)
            if lo.lo > hi.hi:
                a, b = self.model_units(lo, kind), self.model_units(hi, kind)
                raise self.fail(path, f"an interval [lo, hi] with lo <= hi (got [{a}, {b}])")
            return Exact.hull(lo, hi)
        return self.exact(obj, path, kind)

    def tolerance(self, obj: Any, path: str, kind: Kind) -> Exact:
        if isinstance(obj, list | tuple):
            raise self.fail(path, f"a single half-width >= 0, not a list (got {describe(obj)})")
        value = self.exact(obj, path, kind)
        if value.lo < 0:
            raise self.fail(path, f"a tolerance >= 0 (got {self.model_units(value, kind)})")
        return value

    def vector_exprs(
        self, obj: Any, path: str, kind: Kind
    ) -> tuple[list[Exact], tuple[Expr | None, ...]]:
        """3 components; a component may be an expression (its box is then [0, 0])."""
        items = self.sequence(obj, path, "a list of 3 components")
        if len(items) != 3:
            raise self.fail(path, f"a list of 3 components (got {len(items)})")
        values, exprs = [], []
        for i, item in enumerate(items):
            expr = self.expression(item, f"{path}[{i}]")
            exprs.append(expr)
            values.append(ZERO if expr is not None else self.interval(item, f"{path}[{i}]", kind))
        return values, tuple(exprs)

    def vector_tolerance(self, obj: Any, path: str, kind: Kind) -> list[Exact]:
        if isinstance(obj, list | tuple):
            if len(obj) != 3:
                raise self.fail(path, f"one half-width or a list of 3 (got {len(obj)})")
            return [self.tolerance(v, f"{path}[{i}]", kind) for i, v in enumerate(obj)]
        return [self.tolerance(obj, path, kind)] * 3

    def box(self, spec: Mapping[str, Any], key: str, path: str, kind: Kind, vector: bool) -> Box:
        """Entry `key` of `spec` widened by ``<key>_tol``, enclosed in internal units."""
        where = f"{path}.{key}"
        tol_key = f"{key}_tol"
        if vector:
            values, exprs = self.vector_exprs(spec[key], where, kind)
            tols = (
                self.vector_tolerance(spec[tol_key], f"{where}_tol", kind)
                if tol_key in spec
                else [ZERO] * 3
            )
        else:
            expr = self.expression(spec[key], where)
            exprs = (expr,)
            values = [ZERO if expr is not None else self.interval(spec[key], where, kind)]
            tols = (
                [self.tolerance(spec[tol_key], f"{where}_tol", kind)] if tol_key in spec else [ZERO]
            )
        widened = [tol_box(v, t) for v, t in zip(values, tols, strict=True)]
        shape = (3,) if vector else ()
        lo, hi, mid = (a.reshape(shape) for a in exact_box(widened, values))
        exprs_or_none = () if all(e is None for e in exprs) else exprs
        return Box(lo, hi, exprs_or_none, mid=mid, fixed=fixed_mask(widened).reshape(shape))

    def enclosure(self, box: Box) -> tuple[np.ndarray, np.ndarray]:
        """Range of a box's components with their expressions evaluated over the params."""
        lo = np.array(box.lo, dtype=float).reshape(-1)
        hi = np.array(box.hi, dtype=float).reshape(-1)
        for i, e in enumerate(box.exprs):
            if e is not None:
                a, b = self.expr_interval(e)
                lo[i] += a
                hi[i] += b
        return lo, hi

    def parameters(self, obj: Any) -> None:
        """The ``parameters:`` section: named shared uncertain scalars."""
        if not isinstance(obj, Mapping):
            raise self.fail("parameters", f"a mapping of names to values (got {describe(obj)})")
        for name, value in obj.items():
            path = f"parameters.{name}"
            if (
                not isinstance(name, str)
                or not name.isidentifier()
                or name in ("sin", "cos", "sqrt", "pi")
            ):
                raise self.fail(
                    path, "a parameter name that is an identifier other than sin, cos, sqrt, pi"
                )
            kind = self._param_kind(value)
            if isinstance(value, Mapping):
                spec = self.mapping(value, path, ("nominal",), ("tol",))
                nom = self.exact(spec["nominal"], f"{path}.nominal", kind)
                tol = self.tolerance(spec["tol"], f"{path}.tol", kind) if "tol" in spec else ZERO
                exact = tol_box(nom, tol)
            else:
                nom = exact = self.interval(value, path, kind)
            lo, hi = exact.enclose()
            fixed = bool(fixed_mask([exact])[0])
            self.params[name] = NamedParameter(name, lo, hi, kind, nom.nearest(), fixed)

    def _param_kind(self, value: Any) -> Kind:
        """Length if written with a length unit, angle with an angle unit, else a number."""
        if isinstance(value, Mapping):
            texts = list(value.values())
        elif isinstance(value, list | tuple):
            texts = list(value)
        else:
            texts = [value]
        for t in texts:
            if isinstance(t, str) and quantity_kind(t) in ("length", "angle"):
                return cast(Kind, quantity_kind(t))
        return "number"

    def configs(
        self, obj: Any, joints: Sequence[JointSpec], where: str = "configs"
    ) -> tuple[np.ndarray, Box]:
        """Configurations: the nearest floats in model units, and the enclosures of the
        exact values in internal units."""
        n = len(joints)
        rows = self.sequence(obj, where, f"a list of configurations, each {n} joint values")
        out = np.zeros((len(rows), n))
        exact: list[Exact] = []
        for i, row in enumerate(rows):
            values = self.sequence(row, f"{where}[{i}]", f"a list of {n} joint values")
            if len(values) != n:
                raise self.fail(
                    f"{where}[{i}]",
                    f"{n} joint values ({', '.join(j.name for j in joints)}), got {len(values)}",
                )
            for k, (value, joint) in enumerate(zip(values, joints, strict=True)):
                kind: Kind = "angle" if joint.is_angular else "length"
                if isinstance(value, str) and not value.strip():
                    raise self.fail(f"{where}[{i}][{k}]", f"a value for joint {joint.name!r}")
                e = self.exact(value, f"{where}[{i}][{k}]", kind)
                exact.append(e)
                out[i, k] = self.model_units(e, kind)
        lo, hi, _ = exact_box(exact, exact)
        return readonly(out), Box(lo.reshape(out.shape), hi.reshape(out.shape))


def read_configs(
    rows: Sequence[Any], joints: Sequence[JointSpec], length_unit: str, angle_unit: str, where: str
) -> tuple[np.ndarray, Box]:
    """Configurations written as text or numbers, read as in a model file in the given
    units: the nearest floats in model units, and the enclosures of the exact values in
    internal units (errors name `where`)."""
    reader = ValueReader(where)
    reader.length_unit, reader.angle_unit = length_unit, angle_unit
    return reader.configs(rows, joints, where=where)
