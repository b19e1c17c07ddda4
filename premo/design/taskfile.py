"""Task files: a micro-assembly task on a model (thesis 5.3, table 5.2; ``docs/task-format.md``).

A task names a model file, the tool (a gripper or a vacuum tip) and the parts with their
poses and tolerances, the capture tolerances of the tool and of the parts that receive other
parts (holes, seats), the steps (a configuration and an operation each) and, optionally, the
sensing (a camera, a calibration). Numbers are read as in model files: exactly, in the
task's units or as quantity strings, and rounded outward once (:mod:`premo.units`,
:class:`premo.kinematics.values.ValueReader`); lengths are converted exactly to the model's
length unit.

The validated parts are the dataclasses of :mod:`premo.design.taskspec`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from premo.analysis.chain import AnalysedChain, load_model
from premo.design.taskspec import CAPTURES, OPERATIONS, Capture, Frame, Step, Task, TaskCamera
from premo.errors import ModelError, PremoError
from premo.interval.exact import Exact
from premo.kinematics.model import Configurations
from premo.kinematics.reader import ModelReader
from premo.kinematics.values import describe
from premo.units import Kind, QuantityError, parse_exact
from premo.yamlfile import read_yaml

__all__ = ["load_task", "read_task"]


class TaskReader(ModelReader):
    """Reads one task file; numbers in the task's units, lengths converted exactly to the
    model's length unit; every error names the file and the field."""

    def __init__(self, source: str) -> None:
        super().__init__(source)
        self.scale = Exact.of(1)
        self.joint_names: tuple[str, ...] = ()

    def exact(self, obj: Any, path: str, kind: Kind) -> Exact:
        try:
            value = parse_exact(obj, kind, self.length_unit, self.angle_unit)
        except QuantityError as exc:
            raise self.fail(path, str(exc)) from None
        return value * self.scale if kind == "length" else value

    def convert_to(self, model_unit: str) -> None:
        """Set the exact factor from the task's length unit to the model's."""
        if (self.length_unit == "unit") != (model_unit == "unit"):
            raise self.fail(
                "units.length", f"a length unit convertible to the model's {model_unit!r}"
            )
        if model_unit != "unit":
            self.scale = parse_exact(f"1 {self.length_unit}", "length", model_unit, "rad")

    def half(self, spec: Mapping[str, Any], key: str, path: str, kind: Kind) -> float:
        """Half of the capture tolerance ``spec[key]`` (a full width); inf if absent.

        Rounded down: a capture is what the error must stay within, so the float checked
        against is never more than what was written."""
        if key not in spec:
            return float("inf")
        return float((self.tolerance(spec[key], f"{path}.{key}", kind) / Exact.of(2)).enclose()[0])

    def capture(self, obj: Any, path: str, kinds: tuple[str, ...]) -> Capture:
        if not isinstance(obj, Mapping) or obj.get("type") not in kinds:
            got = obj.get("type") if isinstance(obj, Mapping) else obj
            raise self.fail(f"{path}.type", f"one of {', '.join(kinds)} (got {describe(got)})")
        kind = str(obj["type"])
        spec = self.mapping(obj, path, ("type",), CAPTURES[kind])
        half = np.full(6, np.inf)
        radius = None
        if kind in ("gripper", "seat"):
            half[:2] = self.half(spec, "lateral", path, "length")
            half[2] = self.half(spec, "axial", path, "length")
        if kind in ("gripper", "seat", "vacuum"):
            half[3:] = self.half(spec, "angular", path, "angle")
        if kind == "vacuum":
            if "radius" in spec:
                where = f"{path}.radius"
                radius = float(self.tolerance(spec["radius"], where, "length").enclose()[0])
        if kind == "hole":
            chamfer = spec.get("chamfer", 0)
            c = self.tolerance(spec.get("clearance", 0), f"{path}.clearance", "length")
            allowance = c / Exact.of(2) + self.tolerance(chamfer, f"{path}.chamfer", "length")
            half[:2] = allowance.enclose()[0] if "clearance" in spec else np.inf
            half[3:5] = self.half(spec, "tilt", path, "angle")
            half[5] = self.half(spec, "twist", path, "angle")
        return Capture(kind, half, radius)

    def frame(self, obj: Any, path: str, name: str, column: int, role: str = "part") -> Frame:
        grasp = role == "grasp"
        optional = {
            "grasp": ("position_tol", "rotation_tol"),
            "tool": ("link", "position_tol", "rotation", "rotation_tol", "capture"),
            "part": ("link", "position_tol", "rotation", "rotation_tol", "capture", "grasp"),
        }[role]
        spec = self.mapping(obj, path, () if grasp else ("position",), optional)
        on = "tool" if grasp else self.link(spec.get("link", "base"), f"{path}.link")
        fields = {**spec, "position": spec.get("position", [0, 0, 0])}
        fields.setdefault("rotation", [0, 0, 0])
        pos = self.box(fields, "position", path, "length", vector=True)
        rot = self.box(fields, "rotation", path, "angle", vector=True)
        lo, hi = np.concatenate([pos.lo, rot.lo]), np.concatenate([pos.hi, rot.hi])
        nominal = np.concatenate([np.asarray(pos.mid), np.asarray(rot.mid)])
        fixed = np.concatenate([np.asarray(pos.fixed), np.asarray(rot.fixed)])
        kinds = ("gripper", "vacuum") if role == "tool" else ("hole", "seat")
        capture = (
            self.capture(spec["capture"], f"{path}.capture", kinds) if "capture" in spec else None
        )
        return Frame(name, on, column, lo, hi, nominal, (hi > lo) & ~fixed, capture)

    def link(self, obj: Any, path: str) -> str:
        joints = self.joint_names
        if not isinstance(obj, str) or obj not in ("base", "tool", *joints):
            raise self.fail(
                path,
                f"base, tool or a joint of the model ({', '.join(joints)}; got {describe(obj)})",
            )
        return obj


def _model(reader: TaskReader, obj: Any, source: str) -> AnalysedChain:
    if not isinstance(obj, str) or not obj.strip():
        raise reader.fail("model", f"the path of a model file (got {describe(obj)})")
    path = Path(obj) if Path(obj).is_absolute() else Path(source).parent / obj
    if not path.is_file():
        raise reader.fail("model", f"an existing model file (not found: {obj!r})")
    return load_model(path)


def _parts(reader: TaskReader, obj: Any, first: int) -> tuple[dict[str, Frame], dict[str, Frame]]:
    if not isinstance(obj, Mapping) or not obj:
        raise reader.fail("parts", f"a mapping of part names to parts (got {describe(obj)})")
    parts: dict[str, Frame] = {}
    for i, (name, spec) in enumerate(obj.items()):
        if not isinstance(name, str) or name == "tool":
            raise reader.fail(f"parts.{name}", "a part name other than 'tool'")
        parts[name] = reader.frame(spec, f"parts.{name}", name, first + 6 * i)
    grasps: dict[str, Frame] = {}
    column = first + 6 * len(parts)
    for name, spec in obj.items():
        g = spec.get("grasp", {})
        grasps[name] = reader.frame(g, f"parts.{name}.grasp", f"{name}.grasp", column, "grasp")
        column += 6
    return parts, grasps


def _config(reader: TaskReader, chain: AnalysedChain, obj: Any, path: str) -> Configurations:
    joints = chain.model.joints
    try:
        # the floats it returns are in the task's units; the model's are shown instead
        _, box = reader.configs([obj], joints, where=path)
    except ModelError as exc:
        raise reader.fail(exc.field.replace(f"{path}[0]", path, 1), exc.expected) from None
    lo, hi = np.array(box.lo), np.array(box.hi)
    scale = np.array([chain.model.angle_scale() if j.is_angular else 1.0 for j in joints])
    for k, j in enumerate(joints):
        if j.limits is not None and (hi[0, k] < j.limits[0] or lo[0, k] > j.limits[1]):
            a, b = (v / scale[k] for v in j.limits)
            unit = chain.model.angle_unit if j.is_angular else chain.model.length_unit
            raise reader.fail(
                f"{path}[{k}]",
                f"a value within the limits of joint {j.name!r}, [{a:g}, {b:g}] {unit}",
            )
    internal = (lo + hi) / 2
    return Configurations(internal / scale, internal, lo, hi)


def _step(reader: TaskReader, chain: AnalysedChain, obj: Any, path: str, parts: Any) -> Step:
    spec = reader.mapping(obj, path, ("name", "operation", "config", "part"), ("into",))
    name = reader.string(spec["name"], f"{path}.name")
    op = spec["operation"]
    if op not in OPERATIONS:
        raise reader.fail(
            f"{path}.operation", f"one of {', '.join(OPERATIONS)} (got {describe(op)})"
        )
    for key in ("part", "into"):
        if key in spec and (not isinstance(spec[key], str) or spec[key] not in parts):
            raise reader.fail(
                f"{path}.{key}",
                f"a part of the task ({', '.join(parts)}; got {describe(spec[key])})",
            )
    into = spec.get("into")
    if into is not None and into == spec["part"]:
        raise reader.fail(f"{path}.into", f"a part other than the one placed (got {into!r})")
    if op in ("place", "insert") and into is None:
        raise reader.fail(f"{path}.into", f"the part that a {op} goes into (missing)")
    if op in ("move", "pick") and into is not None:
        raise reader.fail(f"{path}.into", f"no target: a {op} moves to the part itself")
    if into is not None and parts[into].capture is None:
        raise reader.fail(f"parts.{into}.capture", f"a capture (step {name!r} goes into it)")
    config = _config(reader, chain, spec["config"], f"{path}.config")
    return Step(name, str(op), config, str(spec["part"]), None if into is None else str(into))


def _camera(reader: TaskReader, chain: AnalysedChain, obj: Any) -> TaskCamera:
    path = "sensing.camera"
    spec = reader.mapping(
        obj, path, ("resolution", "field_of_view"), ("angular_resolution", "correction")
    )
    res = float(reader.tolerance(spec["resolution"], f"{path}.resolution", "length").enclose()[1])
    where = f"{path}.field_of_view"
    fov = float(reader.tolerance(spec["field_of_view"], where, "length").enclose()[0])
    ang = float("nan")
    if "angular_resolution" in spec:
        where = f"{path}.angular_resolution"
        ang = float(reader.tolerance(spec["angular_resolution"], where, "angle").enclose()[1])
    names = spec.get("correction", list(chain.model.joint_names))
    items = reader.sequence(names, f"{path}.correction", "a list of joint names")
    cols = []
    for i, j in enumerate(items):
        if j not in chain.model.joint_names:
            raise reader.fail(
                f"{path}.correction[{i}]",
                f"a joint of the model ({', '.join(chain.model.joint_names)}; got {describe(j)})",
            )
        cols.append(chain.names.index(f"{j}.value"))
    return TaskCamera(res, fov, ang, tuple(cols))


def _sensing(reader: TaskReader, chain: AnalysedChain, obj: Any) -> tuple[Any, Any]:
    spec = reader.mapping(obj, "sensing", (), ("camera", "calibration"))
    camera = _camera(reader, chain, spec["camera"]) if "camera" in spec else None
    residual = None
    if "calibration" in spec:
        path = "sensing.calibration"
        cal = reader.mapping(spec["calibration"], path, ("length", "angle"))
        length = reader.tolerance(cal["length"], f"{path}.length", "length").enclose()[1]
        angle = reader.tolerance(cal["angle"], f"{path}.angle", "angle").enclose()[1]
        residual = (float(length), float(angle))
    return camera, residual


def _monte_carlo(reader: TaskReader, obj: Any) -> tuple[int, int, str]:
    spec = reader.mapping(obj, "monte_carlo", (), ("samples", "seed", "distribution"))
    out = []
    for key, default in (("samples", 2000), ("seed", 0)):
        v = spec.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if key == "samples" else 0):
            least = 1 if key == "samples" else 0
            raise reader.fail(f"monte_carlo.{key}", f"an integer >= {least} (got {describe(v)})")
        out.append(v)
    dist = spec.get("distribution", "normal")
    if dist not in ("normal", "uniform"):
        raise reader.fail("monte_carlo.distribution", f"normal or uniform (got {describe(dist)})")
    return out[0], out[1], str(dist)


def read_task(obj: Any, source: str) -> Task:
    """Validate a task mapping read from ``source`` (paths are relative to its folder)."""
    reader = TaskReader(source)
    required = ("name", "model", "units", "tool", "parts", "steps")
    spec = reader.mapping(obj, "", required, ("description", "sensing", "monte_carlo"))
    name = reader.string(spec["name"], "name")
    chain = _model(reader, spec["model"], source)
    reader.units(spec["units"])
    reader.convert_to(chain.model.length_unit)
    reader.joint_names = chain.model.joint_names
    n = chain.n_parameters
    tool = reader.frame(spec["tool"], "tool", "tool", n, "tool")
    parts, grasps = _parts(reader, spec["parts"], n + 6)
    items = reader.sequence(spec["steps"], "steps", "a list of steps")
    if not items:
        raise reader.fail("steps", "at least one step (got an empty list)")
    steps = tuple(_step(reader, chain, s, f"steps[{i}]", parts) for i, s in enumerate(items))
    for i, s in enumerate(steps):
        if s.operation == "pick" and tool.capture is None:
            raise reader.fail("tool.capture", f"a capture (step {i} {s.name!r} is a pick)")
    camera, residual = (
        _sensing(reader, chain, spec["sensing"]) if "sensing" in spec else (None, None)
    )
    mc = _monte_carlo(reader, spec.get("monte_carlo", {}))
    return Task(name, source, chain, tool, parts, grasps, steps, camera, residual, *mc)


def load_task(path: str | os.PathLike[str]) -> Task:
    """Read and validate a task file (``docs/task-format.md``).

    Raises
    ------
    premo.errors.PremoError
        One line naming the file (the task's or its model's), the field and what was
        expected.
    """
    if not isinstance(path, str | os.PathLike):
        raise PremoError(f"a task file path, got {type(path).__name__}")
    name = os.fspath(path)
    return read_task(read_yaml(name, "task file"), name)
