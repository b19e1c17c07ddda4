"""Tolerance files for ``premo model from-urdf``: tolerances attached to a URDF chain's
joints by joint name, by joint type or by a glob over the names.

::

    joints:
      - {type: revolute, value_tol: "0.01 deg"}            # every revolute joint
      - {glob: "wrist_*", axis_tol: 0.0005, point_tol: "20 um"}
      - {name: elbow_joint, value_tol: "0.005 deg"}
    tool: {point_tol: "10 um"}

Rules apply in file order, a later rule overriding the fields it sets. Every length and
angle carries its unit (the URDF is in metres and radians, and a bare number would be a
guess); ``axis_tol`` is a plain number (direction components). Each value is checked here
with the units of :mod:`premo.units` and written into the model file as typed, so that the
model reader encloses exactly what the user wrote. A rule that matches no joint of the
chain is refused, as is an unknown key, a field the joint type does not have, or a
negative tolerance.
"""

from __future__ import annotations

import fnmatch
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from premo.errors import ModelError
from premo.units import QuantityError, parse_exact, quantity_kind
from premo.yamlfile import check_keys, read_yaml

__all__ = ["UrdfTolerances", "read_tolerances"]

_SELECTORS = ("name", "type", "glob")
_TYPES = ("revolute", "prismatic")
#: field -> (kind of a revolute joint's value, kind of a prismatic joint's value)
_FIELDS: dict[str, tuple[str, str]] = {
    "value_tol": ("angle", "length"),
    "axis_tol": ("number", "number"),
    "point_tol": ("length", ""),
}


@dataclass(frozen=True)
class _Rule:
    path: str
    selector: str
    pattern: str
    values: dict[str, Any]

    def matches(self, name: str, jtype: str) -> bool:
        if self.selector == "name":
            return name == self.pattern
        if self.selector == "type":
            return jtype == self.pattern
        return fnmatch.fnmatchcase(name, self.pattern)


@dataclass(frozen=True)
class UrdfTolerances:
    """The rules of a tolerance file; :meth:`for_joint` gives a joint's model-file fields."""

    source: str
    rules: tuple[_Rule, ...] = ()
    tool: dict[str, Any] = field(default_factory=dict)

    def for_joint(self, name: str, jtype: str) -> dict[str, Any]:
        """The tolerance fields of joint ``name`` of type ``jtype`` (later rules win)."""
        out: dict[str, Any] = {}
        for rule in self.rules:
            if rule.matches(name, jtype):
                for key, value in rule.values.items():
                    if not _FIELDS[key][_TYPES.index(jtype)]:
                        raise ModelError(
                            self.source,
                            f"{rule.path}.{key}",
                            f"a field of joint {name!r} (a {jtype} joint has no {key})",
                        )
                    kind = _FIELDS[key][_TYPES.index(jtype)]
                    _check_value(self.source, f"{rule.path}.{key}", value, kind)
                    out[key] = value
        return out

    def for_tool(self) -> dict[str, Any]:
        """The tool's tolerance fields."""
        return dict(self.tool)

    def check_used(self, joints: Sequence[tuple[str, str]]) -> None:
        """Refuse a rule that matches none of the chain's ``(name, type)`` joints."""
        for rule in self.rules:
            if not any(rule.matches(n, t) for n, t in joints):
                names = ", ".join(n for n, _ in joints) or "none"
                raise ModelError(
                    self.source,
                    f"{rule.path}.{rule.selector}",
                    f"a rule that matches a joint of the chain ({rule.pattern!r} matches none; "
                    f"joints: {names})",
                )


def _check_value(source: str, path: str, value: Any, kind: str) -> None:
    """A tolerance >= 0 of ``kind``; lengths and angles with their unit."""
    if isinstance(value, list | tuple):
        if len(value) != 3:
            raise ModelError(source, path, f"one tolerance or a list of 3 (got {len(value)})")
        for i, v in enumerate(value):
            _check_value(source, f"{path}[{i}]", v, kind)
        return
    if kind != "number" and not (isinstance(value, str) and quantity_kind(value) == kind):
        raise ModelError(
            source,
            path,
            f"{'a length' if kind == 'length' else 'an angle'} with its unit, e.g. "
            f"{'10 um' if kind == 'length' else '0.01 deg'!r} "
            f"(got {value!r})",
        )
    try:
        exact = parse_exact(value, kind, "m", "rad")  # type: ignore[arg-type]
    except QuantityError as exc:
        raise ModelError(source, path, str(exc)) from None
    if exact.lo < 0:
        raise ModelError(source, path, f"a tolerance >= 0 (got {value!r})")


def _rule(source: str, path: str, obj: Any) -> _Rule:
    if not isinstance(obj, Mapping):
        raise ModelError(source, path, f"a mapping with one of {', '.join(_SELECTORS)}")
    check_keys(obj, (*_SELECTORS, *_FIELDS), source, path)
    chosen = [k for k in _SELECTORS if k in obj]
    if len(chosen) != 1:
        raise ModelError(
            source, path, f"exactly one of {', '.join(_SELECTORS)} (got {len(chosen)})"
        )
    selector = chosen[0]
    pattern = obj[selector]
    if not isinstance(pattern, str) or not pattern:
        raise ModelError(source, f"{path}.{selector}", f"a non-empty string (got {pattern!r})")
    if selector == "type" and pattern not in _TYPES:
        raise ModelError(
            source,
            f"{path}.type",
            f"one of {', '.join(_TYPES)} (continuous joints are revolute; got {pattern!r})",
        )
    values = {k: obj[k] for k in _FIELDS if k in obj}
    if not values:
        raise ModelError(source, path, f"at least one of {', '.join(_FIELDS)}")
    for key, value in values.items():
        kinds = {k for k in _FIELDS[key] if k}
        if selector == "type":
            kinds = {_FIELDS[key][_TYPES.index(pattern)]} - {""}
        if len(kinds) == 1:
            _check_value(source, f"{path}.{key}", value, kinds.pop())
    return _Rule(path, selector, pattern, values)


def read_tolerances(path: str | os.PathLike[str]) -> UrdfTolerances:
    """Read and check a tolerance file (the format: the module docstring).

    Raises
    ------
    premo.errors.ModelError
        Naming the file, the field and what was expected.
    """
    source = os.fspath(path)
    doc = read_yaml(source, "tolerance file")
    if not isinstance(doc, Mapping):
        raise ModelError(source, "(top level)", "a mapping with keys joints and/or tool")
    check_keys(doc, ("joints", "tool"), source, "")
    items = doc.get("joints", [])
    if isinstance(items, str | bytes) or not isinstance(items, Sequence):
        raise ModelError(source, "joints", "a list of rules")
    rules = tuple(_rule(source, f"joints[{i}]", item) for i, item in enumerate(items))
    tool = doc.get("tool", {})
    if not isinstance(tool, Mapping):
        raise ModelError(source, "tool", "a mapping with point_tol")
    check_keys(tool, ("point_tol",), source, "tool")
    if "point_tol" in tool:
        _check_value(source, "tool.point_tol", tool["point_tol"], "length")
    return UrdfTolerances(source, rules, dict(tool))
