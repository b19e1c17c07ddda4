"""Course files: a rectangular field, the agent's start pose and gates to pass in order.

A course file (``examples/courses/nist_figure8.yaml``) states every length and angle with
its unit::

    name: slalom
    field: {width: 6 mm, height: 2 mm}        # the field spans [0, width] x [0, height]
    start: {x: 0.5 mm, y: 1 mm, heading: 0 deg}
    gates:                                    # passed in this order
      - {name: "1", left: [2 mm, 1.6 mm], right: [2 mm, 1.0 mm]}

Each gate is a segment between two posts, named as the agent sees them when it drives
through: ``left`` on its left, ``right`` on its right. A gate is passed when the agent's
reference point (the midpoint between its feet) crosses the segment in that direction.
Every error is one :class:`premo.errors.ModelError` line naming the file and the field.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from premo.errors import ModelError
from premo.units import parse_quantity
from premo.yamlfile import check_keys, parse_yaml, read_text

__all__ = ["Course", "Gate", "course_from_dict", "load_course"]

_TOP = ("name", "description", "field", "start", "gates", "time_limit")


@dataclass(frozen=True)
class Gate:
    """A gate: its name and the two posts (x, y) in m, as the passing agent sees them."""

    name: str
    left: tuple[float, float]
    right: tuple[float, float]

    @property
    def width(self) -> float:
        """Distance between the posts, m."""
        return math.dist(self.left, self.right)

    @property
    def centre(self) -> tuple[float, float]:
        """Midpoint of the posts, m."""
        return (0.5 * (self.left[0] + self.right[0]), 0.5 * (self.left[1] + self.right[1]))

    @property
    def heading(self) -> float:
        """Direction of passage, rad: the left-to-right vector turned 90 degrees left."""
        dx, dy = self.right[0] - self.left[0], self.right[1] - self.left[1]
        return math.atan2(dx, -dy)

    def crossed(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        """Whether the step from (x0, y0) to (x1, y1) passes the gate in its direction."""
        (ax, ay), (bx, by) = self.left, self.right
        ex, ey = bx - ax, by - ay
        # side of the gate line before and after the step (negative: behind the gate)
        s0 = ex * (y0 - ay) - ey * (x0 - ax)
        s1 = ex * (y1 - ay) - ey * (x1 - ax)
        if not (s0 < 0.0 <= s1):
            return False
        # where the step meets the line, as a fraction of the gate from left to right
        t = s0 / (s0 - s1)
        px, py = x0 + t * (x1 - x0), y0 + t * (y1 - y0)
        u = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
        return 0.0 <= u <= 1.0


@dataclass(frozen=True)
class Course:
    """A validated course, SI: field ``[0, width] x [0, height]`` (m), start (x, y, heading)
    in m and rad, gates in order, an optional time limit (s)."""

    name: str
    source: str
    width: float
    height: float
    start: tuple[float, float, float]
    gates: tuple[Gate, ...]
    time_limit: float | None = None

    def inside(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies in the field, at least ``margin`` m from its edges."""
        return margin <= x <= self.width - margin and margin <= y <= self.height - margin


def _positive(value: Any, unit: str, source: str, field: str) -> float:
    number = parse_quantity(value, unit, source, field)
    if not number > 0:
        raise ModelError(source, field, f"expected a positive value, got {value!r}")
    return number


def _point(value: Any, source: str, field: str, course: tuple[float, float]) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise ModelError(source, field, "expected a point [x, y], e.g. [1 mm, 2 mm]")
    x = parse_quantity(value[0], "m", source, f"{field}[0]")
    y = parse_quantity(value[1], "m", source, f"{field}[1]")
    width, height = course
    if not (0.0 <= x <= width and 0.0 <= y <= height):
        raise ModelError(
            source,
            field,
            f"expected a point inside the field (0..{width * 1e3:g} mm, 0..{height * 1e3:g} mm), "
            f"got [{value[0]}, {value[1]}]",
        )
    return x, y


def _mapping(value: Any, source: str, field: str, keys: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ModelError(source, field, f"expected a mapping with keys {', '.join(keys)}")
    check_keys(value, keys, source, field)
    for key in keys:
        if key not in value:
            raise ModelError(source, f"{field}.{key}", "missing (required)")
    return value


def _gates(raw: Any, source: str, field: tuple[float, float]) -> tuple[Gate, ...]:
    if not isinstance(raw, list) or not raw:
        raise ModelError(source, "gates", "expected a list of at least one gate")
    out = []
    for i, item in enumerate(raw):
        path = f"gates[{i}]"
        gate = _mapping(item, source, path, ("name", "left", "right"))
        name = gate["name"]
        if not isinstance(name, str | int) or isinstance(name, bool) or not str(name).strip():
            raise ModelError(source, f"{path}.name", "expected a non-empty name")
        left = _point(gate["left"], source, f"{path}.left", field)
        right = _point(gate["right"], source, f"{path}.right", field)
        if left == right:
            raise ModelError(source, path, "expected two distinct posts (left and right)")
        out.append(Gate(str(name), left, right))
    names = [g.name for g in out]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ModelError(
                source, f"gates[{i}].name", f"expected a unique name, {name!r} repeats"
            )
    return tuple(out)


def course_from_dict(data: Any, source: str = "<dict>") -> Course:
    """A :class:`Course` from a parsed course file."""
    if not isinstance(data, dict):
        raise ModelError(source, "(top level)", "expected a mapping")
    check_keys(data, _TOP, source, "")
    for key in ("field", "start", "gates"):
        if key not in data:
            raise ModelError(source, key, "missing (required)")
    field = _mapping(data["field"], source, "field", ("width", "height"))
    size = (
        _positive(field["width"], "m", source, "field.width"),
        _positive(field["height"], "m", source, "field.height"),
    )
    start = _mapping(data["start"], source, "start", ("x", "y", "heading"))
    xy = _point([start["x"], start["y"]], source, "start", size)
    heading = parse_quantity(start["heading"], "rad", source, "start.heading")
    limit = data.get("time_limit")
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        raise ModelError(source, "name", "expected a string")
    return Course(
        name=name,
        source=source,
        width=size[0],
        height=size[1],
        start=(xy[0], xy[1], heading),
        gates=_gates(data["gates"], source, size),
        time_limit=None if limit is None else _positive(limit, "s", source, "time_limit"),
    )


def load_course(path: str | Path) -> Course:
    """Read and validate a course file."""
    source = str(path)
    text = read_text(path, source, "course file")
    return course_from_dict(copy.deepcopy(parse_yaml(text, source)), source)
