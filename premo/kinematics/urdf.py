"""URDF in: a serial chain of a URDF robot as product-of-exponentials screws.

:func:`read_urdf` reads the file with yourdfpy after a strict XML check of its own (lxml,
with line numbers), walks the kinematic tree from the base link to the tip link, and
returns the chain at the zero configuration in the base frame: per movable joint its axis
(unit vector), a point on it (revolute joints) and its limits, with fixed joints folded into
the next transform and the tool at the tip link's origin. :func:`model_mapping` turns that
into a model-file mapping (``docs/model-format.md``), optionally with the tolerances of a
tolerance file (:mod:`premo.kinematics.urdf_tolerances`).

URDF lengths are metres and angles radians; the model is written in ``m`` and ``rad``.
Continuous joints become revolute joints without limits; floating and planar joints, and
mimic joints on the chain, are refused (they are not one-parameter screws).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml

from premo.errors import ModelError
from premo.interval.exact import DecimalFloat

__all__ = ["UrdfChain", "UrdfJoint", "model_mapping", "model_yaml", "read_urdf"]

Float = npt.NDArray[np.float64]

#: entries of the base-frame axes and points below this (m, or direction components) are
#: written as 0: the rounding residue of composing rotations, far below any tolerance
_CLEAN = 1e-15

_MOVABLE = ("revolute", "continuous", "prismatic")
_REFUSED = ("floating", "planar")


@dataclass(frozen=True)
class UrdfJoint:
    """One movable joint of the chain at the zero configuration, base frame.

    Attributes
    ----------
    name : str
    type : {"revolute", "prismatic"}
    urdf_type : str
        As written (``continuous`` becomes ``revolute``).
    axis : ndarray, shape (3,)
        Unit direction in the base frame.
    point : ndarray, shape (3,)
        The joint frame's origin in the base frame, m (a point on a revolute axis).
    limits : tuple of float or None
        ``(lower, upper)`` in rad or m; ``None`` for a continuous joint.
    """

    name: str
    type: str
    urdf_type: str
    axis: Float
    point: Float
    limits: tuple[float, float] | None


@dataclass(frozen=True)
class UrdfChain:
    """The serial chain from ``base`` to ``tip``: movable joints and the tool pose (4x4,
    base frame, m) at the zero configuration."""

    robot: str
    source: str
    base: str
    tip: str
    joints: tuple[UrdfJoint, ...]
    tool: Float


def _fail(source: str, element: str, expected: str) -> ModelError:
    return ModelError(source, element, expected)


def _numbers(source: str, element: Any, attr: str, count: int, where: str) -> list[float]:
    text = element.get(attr)
    if text is None:
        return [0.0] * count
    parts = text.split()
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise _fail(
            source,
            f"{where} (line {element.sourceline}) {attr}",
            f"{count} finite numbers (got {text!r})",
        )
    return values


def _parse_xml(path: str) -> Any:
    """The document root, strictly: malformed XML or a file that is not text is refused
    with the line of the problem (yourdfpy would fall back to a recovering parser)."""
    from lxml import etree

    if not os.path.isfile(path):
        raise _fail(path, "(file)", "an existing URDF file (not found)")
    try:
        root = etree.parse(path, etree.XMLParser(resolve_entities=False)).getroot()
    except etree.XMLSyntaxError as exc:
        raise _fail(path, f"line {exc.lineno}", f"well-formed XML ({exc.msg})") from None
    except (OSError, ValueError) as exc:
        raise _fail(path, "(file)", f"a readable URDF text file ({exc})") from None
    if root.tag != "robot":
        raise _fail(path, f"<{root.tag}> (line {root.sourceline})", "a <robot> root element")
    if not root.get("name"):
        raise _fail(path, f"<robot> (line {root.sourceline})", "a name attribute")
    return root


def _check_joint(path: str, xml: Any) -> None:
    """The parts of a ``<joint>`` element this reader needs, each named when missing."""
    name = xml.get("name")
    where = f"joint {name!r}" if name else f"<joint> (line {xml.sourceline})"
    if not name:
        raise _fail(path, where, "a name attribute")
    jtype = xml.get("type")
    if jtype not in (*_MOVABLE, "fixed", *_REFUSED):
        raise _fail(
            path, f"{where} type", f"revolute, continuous, prismatic or fixed (got {jtype!r})"
        )
    for tag in ("parent", "child"):
        sub = xml.find(tag)
        if sub is None or not sub.get("link"):
            raise _fail(path, f"{where} <{tag}>", "a <" + tag + " link='...'/> element")
    origin = xml.find("origin")
    if origin is not None:
        _numbers(path, origin, "xyz", 3, f"{where} <origin>")
        _numbers(path, origin, "rpy", 3, f"{where} <origin>")
    if jtype in _MOVABLE:
        axis = xml.find("axis")
        if axis is None or axis.get("xyz") is None:
            raise _fail(
                path,
                f"{where} <axis>",
                "an <axis xyz='...'/> element (premo does not assume the default axis)",
            )
        if not any(_numbers(path, axis, "xyz", 3, f"{where} <axis>")):
            raise _fail(path, f"{where} <axis>", "a non-zero direction (got 0 0 0)")
    if jtype in ("revolute", "prismatic"):
        limit = xml.find("limit")
        if limit is None or limit.get("lower") is None or limit.get("upper") is None:
            raise _fail(path, f"{where} <limit>", "lower and upper limits (a <limit> element)")
        lo = _numbers(path, limit, "lower", 1, f"{where} <limit>")[0]
        hi = _numbers(path, limit, "upper", 1, f"{where} <limit>")[0]
        if lo > hi:
            raise _fail(path, f"{where} <limit>", f"lower <= upper (got {lo:g} > {hi:g})")


def _tree(path: str, root: Any) -> dict[str, Any]:
    """Child link -> the yourdfpy joint leading to it, after the checks of the elements."""
    links = [link.get("name") for link in root.findall("link")]
    if any(not n for n in links):
        raise _fail(path, "<link>", "a name attribute on every link")
    for xml in root.findall("joint"):
        _check_joint(path, xml)
    import yourdfpy

    try:
        robot = yourdfpy.URDF.load(path, build_scene_graph=False, load_meshes=False).robot
    except (ValueError, KeyError, AttributeError, TypeError, IndexError) as exc:
        # an element this reader does not check (geometry, inertia) that yourdfpy cannot read
        raise _fail(path, "(file)", f"a URDF that yourdfpy can read ({exc!r})") from None
    parent_of: dict[str, Any] = {}
    for joint in robot.joints:
        for link in (joint.parent, joint.child):
            if link not in links:
                raise _fail(path, f"joint {joint.name!r}", f"an existing link (no link {link!r})")
        if joint.child in parent_of:
            raise _fail(
                path,
                f"joint {joint.name!r}",
                f"a tree: link {joint.child!r} is already the child of joint "
                f"{parent_of[joint.child].name!r} (a kinematic loop)",
            )
        parent_of[joint.child] = joint
    return {"links": links, "parent_of": parent_of, "name": robot.name}


def _path(source: str, tree: dict[str, Any], tip: str, base: str | None) -> tuple[str, list[Any]]:
    """The base link and the joints from it to ``tip``, base first."""
    links, parent_of = tree["links"], tree["parent_of"]
    for option, link in (("--tip", tip), ("--base", base)):
        if link is not None and link not in links:
            raise _fail(source, f"{option} {link}", f"a link of the robot ({', '.join(links)})")
    joints: list[Any] = []
    link, seen = tip, {tip}
    while link != base and link in parent_of:
        joint = parent_of[link]
        joints.append(joint)
        link = joint.parent
        if link in seen:
            raise _fail(source, f"joint {joint.name!r}", "a tree (the links form a loop)")
        seen.add(link)
    if base is not None and link != base:
        raise _fail(source, f"--base {base}", f"an ancestor of the tip link {tip!r}")
    return link, joints[::-1]


def _clean(v: Float) -> Float:
    return np.where(np.abs(v) < _CLEAN, 0.0, v) + 0.0


def read_urdf(path: str | os.PathLike[str], tip: str, base: str | None = None) -> UrdfChain:
    """Read the serial chain from ``base`` (default: the tree's root) to the link ``tip``.

    Raises
    ------
    premo.errors.ModelError
        Naming the file and the element (a joint, a link, a line): malformed XML, a loop,
        an unknown tip or base link, a missing or zero axis, missing limits, a floating,
        planar or mimic joint on the chain.
    """
    source = os.fspath(path)
    tree = _tree(source, _parse_xml(source))
    base_link, path_joints = _path(source, tree, tip, base)
    frame = np.eye(4)
    joints: list[UrdfJoint] = []
    for joint in path_joints:
        if joint.type in _REFUSED:
            raise _fail(
                source, f"joint {joint.name!r}", f"a one-parameter joint (got {joint.type})"
            )
        if joint.mimic is not None and joint.type in _MOVABLE:
            raise _fail(source, f"joint {joint.name!r} <mimic>", "an independent joint")
        origin = np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=float)
        frame = frame @ origin
        if joint.type not in _MOVABLE:
            continue
        local = np.asarray(joint.axis, dtype=float)
        axis = frame[:3, :3] @ (local / np.linalg.norm(local))
        limits = None
        if joint.type != "continuous":
            limits = (float(joint.limit.lower), float(joint.limit.upper))
        jtype = "prismatic" if joint.type == "prismatic" else "revolute"
        point = frame[:3, 3].copy()
        joints.append(UrdfJoint(joint.name, jtype, joint.type, _clean(axis), _clean(point), limits))
    return UrdfChain(tree["name"], source, base_link, tip, tuple(joints), frame)


def _number(x: float) -> float | int:
    """A float as written to YAML: integers as integers (``0``, ``1``), else the shortest
    decimal that reads back as the same float."""
    return int(x) if float(x).is_integer() and abs(x) < 2**53 else float(x)


def _vector(v: Float) -> list[float | int]:
    return [_number(float(x)) for x in v]


def model_mapping(chain: UrdfChain, tolerances: Any = None) -> dict[str, Any]:
    """The model-file mapping of ``chain`` (units m and rad), with the tolerances of a
    :class:`premo.kinematics.urdf_tolerances.UrdfTolerances` when given."""
    joints: list[dict[str, Any]] = []
    for j in chain.joints:
        entry: dict[str, Any] = {"name": j.name, "type": j.type, "axis": _vector(j.axis)}
        if j.type == "revolute":
            entry["point"] = _vector(j.point)
        if j.limits is not None:
            entry["limits"] = [_number(j.limits[0]), _number(j.limits[1])]
        if tolerances is not None:
            entry.update(tolerances.for_joint(j.name, j.type))
        joints.append(entry)
    rotation = chain.tool[:3, :3]
    tool: dict[str, Any] = {"point": _vector(_clean(chain.tool[:3, 3]))}
    if not np.array_equal(rotation, np.eye(3)):
        tool["rotation"] = [_vector(_clean(row)) for row in rotation]
    if tolerances is not None:
        tool.update(tolerances.for_tool())
    return {
        "name": f"{chain.robot} ({chain.base} to {chain.tip})",
        "description": f"converted from {os.path.basename(chain.source)} by premo model from-urdf",
        "units": {"length": "m", "angle": "rad"},
        "joints": joints,
        "tool": tool,
    }


class _FlowDumper(yaml.SafeDumper):
    """Lists of numbers on one line (``[0, 0, 1]``), mappings in block style."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flat = all(not isinstance(x, dict | list) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flat)


def _represent_decimal(dumper: yaml.SafeDumper, data: DecimalFloat) -> yaml.Node:
    # a number from the tolerance file keeps the decimal it was written as
    return dumper.represent_scalar("tag:yaml.org,2002:float", data.text)


_FlowDumper.add_representer(list, _represent_list)
_FlowDumper.add_representer(DecimalFloat, _represent_decimal)


def model_yaml(mapping: dict[str, Any], header: str = "") -> str:
    """A model mapping as YAML text (floats as their shortest round-trip decimals), after
    ``header`` lines written as comments."""
    lines = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return lines + yaml.dump(mapping, Dumper=_FlowDumper, sort_keys=False, width=100)
