"""Model files of serial manipulators with toleranced parameters.

A model file is YAML (or an equivalent mapping) describing a serial chain in the product of
exponentials (POE) form: joint screws in the space frame at the zero configuration, the tool
pose at that configuration, and optional fixture interfaces whose clearances add error
transforms. Every uncertain parameter is a closed box of reals; :func:`load_model_spec`
validates a file and returns a :class:`Model` whose numbers are in premo's internal units.

File format
-----------
::

    name: XY-theta sample stage        # required, a string
    description: ...                   # optional, a string
    units: {length: mm, angle: deg}    # required; length: m|mm|um|nm|unit, angle: rad|deg|mrad|urad
    joints:                            # required, base to tool, at least one
      - name: x                        # unique among joints and fixtures
        type: prismatic                # revolute | prismatic | helical
        axis: [1, 0, 0]                # direction, 3 components (plain numbers)
        axis_tol: [0, 0.001, 0.001]    # optional +/- per component (or one number for all)
        value_tol: 0.001               # optional +/- on the joint value (default 0)
        value_offset: 0                # optional nominal offset of the joint value (default 0)
      - name: theta
        type: revolute
        axis: [[-0.001, 0.001], [-0.001, 0.001], 1]
        point: [0, 0, 0]               # revolute and helical only: a point on the axis (length)
        point_tol: [0.01, 0.01, 0]     # optional
        value_tol: "1 mrad"
      # helical joints also take pitch (length per radian, required) and pitch_tol (optional)
    tool:                              # required
      point: [3.82, 3.11, 0]           # tool point at the zero configuration (length)
      point_tol: [0, 0, 0]             # optional
      rotation: [[1,0,0],[0,1,0],[0,0,1]]   # optional nominal orientation (default identity)
    fixtures:                          # optional: fastened plate interfaces (thesis 5.5)
      - name: base plate / table
        at: base                       # base | after:<joint name> | tool
        hole_diameter: 6.80            # lengths, plain numbers or quantity strings
        screw_diameter: 6.33
        thread_tol: 0.15
        span: 152.40                   # distance l between the two fastening holes
        center: [1.731, 1.221, 0]      # q, centre of the rotational play
    configs:                           # optional: joint configurations to analyse, model units
      - [0, 0, 0]
      - [10, 10, "90 deg"]

Numbers
-------
Every numeric entry is a number, a ``[lo, hi]`` pair, or a quantity string (``"10 um"``,
``"0.5 deg"``, ``"0.1 mm/rad"``; a pair of them works too) converted with pint to the model's
units. A number without units is in the model's unit for that field: length unit for points,
diameters and prismatic joint values, angle unit for revolute and helical joint values, length
unit per radian for pitch, and plain numbers for axis components and rotation entries. Strings
without units are numbers too (``"1e-3"``, ``"pi/4"``). A ``*_tol`` field widens its entry by
a +/- half-width (>= 0); with a ``[lo, hi]`` pair it widens both ends. Fixture dimensions,
centres, joint tolerances and configurations are plain values, not intervals. YAML 1.1 reads
``1e-3`` as a string; premo parses it as the number it looks like.

Semantics
---------
- Joint axes are directions: premo's chain normalises them, so only their direction is
  uncertain. :class:`JointSpec` keeps the axis box as written; a box that contains the zero
  vector is rejected because it contains no direction at all.
- A revolute joint rotates by its joint value (the angle) about its axis through ``point``.
- A prismatic joint translates by its joint value along its axis.
- A helical joint rotates by its joint value about its axis through ``point`` and advances
  ``pitch * angle`` along it (pitch in length per radian).
- The joint value of the chain is ``value_offset + commanded value`` and carries an error in
  ``[-value_tol, value_tol]``.
- A fixture contributes the error transform ``Trans([d]) * Rot_z([theta] about center)``
  with ``[d] = ([-d_max, d_max], [-d_max, d_max], 0)``, ``[theta] = [-theta_max, theta_max]``,
  ``d_max = (hole_diameter - screw_diameter)/2 + thread_tol`` and
  ``theta_max = 2 asin(d_max / span)`` (thesis eqs. 5.1-5.4). The plates are taken to lie
  in the xy plane: ``d`` and ``center`` are in the space frame at the zero configuration and
  the play rotates about the z axis through ``center``. The transform sits at the base
  (before the first joint: it moves the whole machine), after the named joint (between that
  joint and the next: it moves every later joint and the tool), or at the tool (after the
  last joint, before the tool transform: it moves the tool only).

Internal units
--------------
Lengths stay in the model's length unit. Angles are radians: revolute and helical
``value_tol``/``value_offset`` and fixture ``theta_max``. Pitch is model length per radian.
Joint configurations are converted by :meth:`Model.config_to_internal`.

Rigour
------
Entries that are intervals (non-zero width) are widened outward by a few units in the last
place after tolerances are added and units converted, so each box contains the decimal
interval written in the file; ``value_tol``, ``d_max`` and ``theta_max`` are rounded up the
same way. Exact entries (zero width) are the nearest floats to what is written.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np
import numpy.typing as npt
import yaml

from premo.errors import ModelError, PremoError
from premo.kinematics.expr import Expr, ExpressionError, parse
from premo.kinematics.units import (
    ANGLE_SCALES,
    ANGLE_UNITS,
    LENGTH_UNITS,
    Kind,
    QuantityError,
    parse_quantity,
    unit_label,
)

__all__ = [
    "BUNDLED_MODELS",
    "Box",
    "FixtureSpec",
    "JointSpec",
    "Model",
    "ParameterRow",
    "ToolSpec",
    "bundled_model_path",
    "load_model_spec",
]

JointType = Literal["revolute", "prismatic", "helical"]
JOINT_TYPES: tuple[str, ...] = ("revolute", "prismatic", "helical")

#: names of the models shipped in premo/data/models (``xy_theta_stage`` is the default)
BUNDLED_MODELS: tuple[str, ...] = ("xy_theta_stage",)

#: outward widening of interval entries, in units in the last place of their magnitude
_ULPS = 4.0
#: how far from orthonormal a tool rotation may be before it is rejected
_ROTATION_TOL = 1e-6


def _readonly(values: npt.ArrayLike) -> np.ndarray:
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


class _ArrayFields:
    """Equality and hashing for frozen dataclasses that hold numpy arrays."""

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        for f in dataclasses.fields(cast(Any, self)):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if not np.array_equal(a, b):
                    return False
            elif a != b:
                return False
        return True

    def __hash__(self) -> int:
        parts: list[object] = []
        for f in dataclasses.fields(cast(Any, self)):
            value = getattr(self, f.name)
            parts.append(value.tobytes() if isinstance(value, np.ndarray) else value)
        return hash(tuple(parts))


@dataclass(frozen=True, eq=False)
class Box(_ArrayFields):
    """An uncertain quantity: a closed box of reals with float64 endpoints.

    Parameters
    ----------
    lo, hi : array_like
        Endpoints, shape ``()`` for a scalar or ``(3,)`` for a vector; finite, ``lo <= hi``.
        Stored as read-only float64 arrays.
    """

    lo: np.ndarray
    hi: np.ndarray
    #: per component, an expression over the model's named parameters (or None); where one
    #: is given the component is ``expression + [lo, hi]`` (``[lo, hi]`` is then its
    #: tolerance box around 0)
    exprs: tuple[Expr | None, ...] = ()

    def __post_init__(self) -> None:
        lo, hi = _readonly(self.lo), _readonly(self.hi)
        if lo.shape != hi.shape:
            raise ValueError(f"Box endpoints differ in shape: {lo.shape} and {hi.shape}")
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ValueError("Box endpoints must be finite")
        if np.any(lo > hi):
            raise ValueError(f"Box needs lo <= hi, got lo={lo}, hi={hi}")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @classmethod
    def point(cls, value: npt.ArrayLike) -> Box:
        """Return the degenerate box ``[value, value]``."""
        return cls(np.asarray(value, dtype=np.float64), np.asarray(value, dtype=np.float64))

    @property
    def nominal(self) -> np.ndarray:
        """Midpoint, same shape as the endpoints."""
        return cast(np.ndarray, 0.5 * self.lo + 0.5 * self.hi)

    @property
    def tol(self) -> np.ndarray:
        """Half-width (>= 0), same shape as the endpoints."""
        return cast(np.ndarray, 0.5 * (self.hi - self.lo))

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the endpoints."""
        return tuple(self.lo.shape)

    @property
    def is_point(self) -> bool:
        """Whether every component has zero width."""
        return bool(np.all(self.lo == self.hi))

    def contains(self, values: npt.ArrayLike) -> bool:
        """Whether `values` (same shape as the box) lie in the closed box."""
        x = np.asarray(values, dtype=np.float64)
        return bool(np.all((self.lo <= x) & (x <= self.hi)))


@dataclass(frozen=True, eq=False)
class JointSpec(_ArrayFields):
    """One joint of the chain, in the space frame at the zero configuration.

    Attributes
    ----------
    name : str
    type : {"revolute", "prismatic", "helical"}
    axis : Box
        ``(3,)`` direction box as written (not normalised); it excludes the zero vector.
    point : Box
        ``(3,)`` a point on the axis, model length unit (zeros for prismatic joints).
    pitch : Box
        ``()`` advance per radian, model length unit per rad (zero unless helical).
    value_tol : float
        +/- error on the joint value: rad for revolute and helical joints, model length unit
        for prismatic joints.
    value_offset : float
        Nominal offset added to the commanded joint value, same unit as `value_tol`.
    """

    name: str
    type: JointType
    axis: Box
    point: Box
    pitch: Box
    value_tol: float
    value_offset: float = 0.0

    @property
    def is_angular(self) -> bool:
        """Whether the joint value is an angle (revolute and helical joints)."""
        return self.type != "prismatic"


@dataclass(frozen=True, eq=False)
class FixtureSpec(_ArrayFields):
    """A fastened plate interface and its error transform (thesis eqs. 5.1-5.4).

    The error transform is ``Trans([d]) * Rot_z([theta] about center)`` with
    ``[d] = ([-d_max, d_max], [-d_max, d_max], 0)`` and ``[theta] = [-theta_max, theta_max]``.

    Attributes
    ----------
    name : str
    at : str
        ``"base"``, ``"after:<joint name>"`` or ``"tool"``.
    hole_diameter, screw_diameter, thread_tol, span : float
        Clearance hole and screw diameters, tolerance of the threaded hole and the distance
        between the two fastening holes; model length unit.
    center : numpy.ndarray
        ``(3,)`` centre q of the rotational play, model length unit.
    d_max : float
        ``(hole_diameter - screw_diameter)/2 + thread_tol``, model length unit (rounded up).
    theta_max : float
        ``2 asin(d_max / span)`` in rad (rounded up).
    """

    name: str
    at: str
    hole_diameter: float
    screw_diameter: float
    thread_tol: float
    span: float
    center: np.ndarray
    d_max: float
    theta_max: float

    @property
    def after_joint(self) -> str | None:
        """The joint this fixture follows, or None for ``base`` and ``tool``."""
        return self.at.removeprefix("after:") if self.at.startswith("after:") else None


@dataclass(frozen=True, eq=False)
class ToolSpec(_ArrayFields):
    """The tool frame at the zero configuration.

    Attributes
    ----------
    point : Box
        ``(3,)`` tool point, model length unit.
    rotation : numpy.ndarray
        ``(3, 3)`` nominal orientation, a rotation matrix (orthonormal, det +1).
    """

    point: Box
    rotation: np.ndarray


@dataclass(frozen=True)
class ParameterRow:
    """One line of a model's parameter table, in the model's units.

    ``key`` (``"<name>.<field>"``) names the parameter uniquely within the model.
    """

    name: str
    type: str
    field: str
    nominal: float
    lo: float
    hi: float
    tol: float
    unit: str

    @property
    def key(self) -> str:
        """``"<name>.<field>"``, unique within a model."""
        return f"{self.name}.{self.field}"


@dataclass(frozen=True, eq=False)
class NamedParameter(_ArrayFields):
    """A shared uncertain scalar of the ``parameters:`` section.

    Attributes
    ----------
    name : str
    lo, hi : float
        Internal units: model length unit for lengths, rad for angles, plain numbers
        otherwise.
    kind : str
        ``"length"``, ``"angle"`` or ``"number"`` (from the units it was written with).
    """

    name: str
    lo: float
    hi: float
    kind: str = "number"


@dataclass(frozen=True, eq=False)
class Model(_ArrayFields):
    """A validated manipulator model (see the module docstring for the file format).

    Attributes
    ----------
    name : str
    source : str
        The file path as given, or ``"<dict>"``.
    length_unit : str
        ``"m"``, ``"mm"``, ``"um"``, ``"nm"`` or ``"unit"``.
    angle_unit : str
        ``"rad"``, ``"deg"``, ``"mrad"`` or ``"urad"``: the unit of revolute and helical joint
        values in configurations.
    joints : tuple of JointSpec
        Base to tool.
    tool : ToolSpec
    fixtures : tuple of FixtureSpec
    configs : numpy.ndarray
        ``(M, n_joints)`` configurations listed in the file, model units (``M`` may be 0).
    description : str
    """

    name: str
    source: str
    length_unit: str
    angle_unit: str
    joints: tuple[JointSpec, ...]
    tool: ToolSpec
    fixtures: tuple[FixtureSpec, ...] = ()
    configs: np.ndarray = dataclasses.field(default_factory=lambda: _readonly(np.zeros((0, 0))))
    description: str = ""
    parameters: tuple[NamedParameter, ...] = ()

    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names, base to tool."""
        return tuple(j.name for j in self.joints)

    @property
    def units(self) -> dict[str, str]:
        """``{"length": ..., "angle": ...}`` as stated in the file."""
        return {"length": self.length_unit, "angle": self.angle_unit}

    def angle_scale(self) -> float:
        """Factor from the model's angle unit to radians."""
        return ANGLE_SCALES[self.angle_unit]

    def _column_scales(self) -> np.ndarray:
        scale = self.angle_scale()
        return np.array([scale if j.is_angular else 1.0 for j in self.joints])

    def _check_configs(self, configs: npt.ArrayLike) -> np.ndarray:
        try:
            array = np.array(configs, dtype=np.float64)
        except (TypeError, ValueError):
            raise PremoError(
                f"configurations must be numbers, shape (N, {self.n_joints})"
            ) from None
        if array.ndim == 1:
            array = array[np.newaxis, :]
        if array.ndim != 2 or array.shape[1] != self.n_joints:
            raise PremoError(
                f"configurations of model {self.name!r} need {self.n_joints} joint values "
                f"each ({', '.join(self.joint_names)}), got shape {np.shape(configs)}"
            )
        if not np.all(np.isfinite(array)):
            raise PremoError("configurations must be finite numbers")
        return array

    def config_to_internal(self, configs: npt.ArrayLike) -> np.ndarray:
        """Convert joint configurations from model units to internal units.

        Parameters
        ----------
        configs : array_like
            ``(N, n_joints)`` or ``(n_joints,)`` joint values: revolute and helical joints in
            the model's angle unit, prismatic joints in its length unit.

        Returns
        -------
        numpy.ndarray
            ``(N, n_joints)`` float64: rad for revolute and helical joints, model length unit
            for prismatic joints. ``value_offset`` is not added (the chain adds it).

        Raises
        ------
        PremoError
            If the shape does not match the joints or a value is not finite.
        """
        return self._check_configs(configs) * self._column_scales()

    def config_from_internal(self, configs: npt.ArrayLike) -> np.ndarray:
        """Inverse of :meth:`config_to_internal`: ``(N, n_joints)`` in model units."""
        return self._check_configs(configs) / self._column_scales()

    def parameter_table(self) -> tuple[ParameterRow, ...]:
        """Every parameter with its interval, in the model's units.

        Vectors give one row per component (``axis.x``, ``axis.y``, ...). Joint values give a
        ``value`` row: ``value_offset +/- value_tol``. Fixtures give their translational play
        ``d`` (x and y), rotational play ``theta`` and centre.
        """
        length, angle = self.length_unit, self.angle_unit
        scale = self.angle_scale()
        rows: list[ParameterRow] = []

        def add_box(name: str, kind: str, field: str, box: Box, unit: str, div: float = 1.0):
            if box.shape == ():
                comps: list[tuple[str, float, float]] = [(field, float(box.lo), float(box.hi))]
            else:
                comps = [
                    (f"{field}.{axis}", float(box.lo[i]), float(box.hi[i]))
                    for i, axis in enumerate("xyz")
                ]
            exprs = box.exprs or (None,) * len(comps)
            for (label, lo, hi), expr in zip(comps, exprs, strict=True):
                if expr is not None:
                    label = f"{label} = {expr.text} +"
                lo, hi = lo / div, hi / div
                rows.append(
                    ParameterRow(name, kind, label, 0.5 * (lo + hi), lo, hi, 0.5 * (hi - lo), unit)
                )

        for p in self.parameters:
            div_p = scale if p.kind == "angle" else 1.0
            unit_p = {"length": length, "angle": angle}.get(p.kind, "1")
            lo_p, hi_p = p.lo / div_p, p.hi / div_p
            rows.append(
                ParameterRow(
                    p.name,
                    "parameter",
                    "value",
                    0.5 * (lo_p + hi_p),
                    lo_p,
                    hi_p,
                    0.5 * (hi_p - lo_p),
                    unit_p,
                )
            )
        for j in self.joints:
            add_box(j.name, j.type, "axis", j.axis, "1")
            if j.type != "prismatic":
                add_box(j.name, j.type, "point", j.point, length)
            if j.type == "helical":
                add_box(j.name, j.type, "pitch", j.pitch, unit_label("pitch", length, angle))
            div = scale if j.is_angular else 1.0
            offset, tol = j.value_offset / div, j.value_tol / div
            rows.append(
                ParameterRow(
                    j.name,
                    j.type,
                    "value",
                    offset,
                    offset - tol,
                    offset + tol,
                    tol,
                    angle if j.is_angular else length,
                )
            )
        add_box("tool", "tool", "point", self.tool.point, length)
        for f in self.fixtures:
            for axis in "xy":
                rows.append(
                    ParameterRow(
                        f.name, "fixture", f"d.{axis}", 0.0, -f.d_max, f.d_max, f.d_max, length
                    )
                )
            theta = f.theta_max / scale
            rows.append(ParameterRow(f.name, "fixture", "theta", 0.0, -theta, theta, theta, angle))
            add_box(f.name, "fixture", "center", Box.point(f.center), length)
        return tuple(rows)


# ---------------------------------------------------------------------------------------
# loading


class _StrictLoader(yaml.SafeLoader):
    """The YAML safe loader, refusing duplicate keys (PyYAML keeps the last one silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                duplicate = key in seen
            except TypeError:
                duplicate = False
            if duplicate:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            if not isinstance(key, list | dict):
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


def bundled_model_path(name: str = "xy_theta_stage") -> Path:
    """Path of a model file shipped with premo (see :data:`BUNDLED_MODELS`).

    The default is the thesis's XY-theta stage with its fixture stack-up (section 5.5).
    """
    if name not in BUNDLED_MODELS:
        raise PremoError(f"no bundled model {name!r}; bundled: {', '.join(BUNDLED_MODELS)}")
    return Path(str(resources.files("premo").joinpath("data", "models", f"{name}.yaml")))


def _read_yaml(path: Path, source: str) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError(source, "(file)", "an existing model file (not found)") from None
    except IsADirectoryError:
        raise ModelError(source, "(file)", "a model file, not a directory") from None
    except UnicodeDecodeError:
        raise ModelError(source, "(file)", "UTF-8 text") from None
    except OSError as exc:
        raise ModelError(source, "(file)", f"a readable file ({exc.strerror})") from None
    try:
        return yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "(file)"
        problem = exc.problem or exc.context or "syntax error"
        raise ModelError(source, where, f"well-formed YAML ({problem})") from None
    except yaml.YAMLError as exc:
        raise ModelError(source, "(file)", f"well-formed YAML ({exc})") from None


def load_model_spec(source: str | os.PathLike[str] | Mapping[str, Any]) -> Model:
    """Read and validate a model file (or an equivalent mapping).

    Parameters
    ----------
    source : str, path-like or mapping
        A YAML file, or the mapping it would load to (reported as ``"<dict>"``).

    Returns
    -------
    Model
        Validated, with every quantity in internal units (see the module docstring).

    Raises
    ------
    premo.errors.ModelError
        Naming the file, the field path (``joints[1].axis``) and what was expected.
    """
    if isinstance(source, Mapping):
        return _Reader("<dict>").model(source)
    if isinstance(source, str | os.PathLike):
        name = os.fspath(source)
        return _Reader(name).model(_read_yaml(Path(name), name))
    raise ModelError(str(type(source).__name__), "(source)", "a file path or a mapping")


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _widen(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Widen the non-degenerate components of [lo, hi] outward by a few ulps of their size."""
    lo, hi = np.array(lo, dtype=np.float64), np.array(hi, dtype=np.float64)
    wide = lo < hi
    magnitude = np.maximum(np.abs(lo), np.abs(hi))
    eps = _ULPS * np.spacing(magnitude)
    return np.where(wide, lo - eps, lo), np.where(wide, hi + eps, hi)


def _round_up(value: float) -> float:
    return value + _ULPS * math.ulp(value) if value > 0 else value


class _Reader:
    """Validates the parts of one model file; every error names source and field path."""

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
                what, f"a mapping with keys {', '.join(required)} (got {_describe(obj)})"
            )
        allowed = (*required, *optional)
        prefix = f"{path}." if path else ""
        for key in obj:
            if not isinstance(key, str):
                raise self.fail(what, f"string keys (got key {key!r})")
            if key not in allowed:
                raise self.fail(f"{prefix}{key}", f"a known key: one of {', '.join(allowed)}")
        for key in required:
            if key not in obj:
                raise self.fail(f"{prefix}{key}", "a required entry (missing)")
        return obj

    def sequence(self, obj: Any, path: str, what: str) -> Sequence[Any]:
        if isinstance(obj, str | bytes) or not isinstance(obj, Sequence):
            raise self.fail(path, f"{what} (got {_describe(obj)})")
        return obj

    def string(self, obj: Any, path: str) -> str:
        if not isinstance(obj, str) or not obj.strip():
            raise self.fail(path, f"a non-empty string (got {_describe(obj)})")
        return obj

    # -- numbers ------------------------------------------------------------------------

    def number(self, obj: Any, path: str, kind: Kind) -> float:
        """A single value: a number or a quantity string, in model units."""
        if isinstance(obj, bool):
            raise self.fail(path, f"a number (got {obj!r})")
        if isinstance(obj, int | float):
            value = float(obj)
            if not math.isfinite(value):
                raise self.fail(path, f"a finite number (got {obj!r})")
            return value
        if isinstance(obj, str):
            try:
                return parse_quantity(obj, kind, self.length_unit, self.angle_unit)
            except QuantityError as exc:
                raise self.fail(path, str(exc)) from None
        raise self.fail(path, f"a number or a quantity string (got {_describe(obj)})")

    def expression(self, obj: Any, path: str) -> Expr | None:
        """An expression over the named parameters, or None if ``obj`` is not one."""
        if not isinstance(obj, str) or not self.params:
            return None
        try:
            expr = parse(obj)
        except ExpressionError:
            return None
        if not expr.names:
            return None
        unknown = sorted(expr.names - set(self.params))
        if unknown:
            if expr.names & set(self.params):
                raise self.fail(
                    path,
                    f"an expression over the parameters {', '.join(self.params)} "
                    f"(unknown name {unknown[0]!r} in {obj!r})",
                )
            return None
        return expr

    def expr_interval(self, expr: Expr) -> tuple[float, float]:
        """Enclosure of an expression's values over the parameter boxes."""
        from premo.interval import Interval
        from premo.interval.ctx import iv

        env = {k: Interval(p.lo, p.hi) for k, p in self.params.items()}
        v = expr.evaluate(iv, env)
        v = v if isinstance(v, Interval) else Interval(v, v)
        return float(v.lo), float(v.hi)

    def interval(self, obj: Any, path: str, kind: Kind) -> tuple[float, float]:
        """A number, a quantity string or a [lo, hi] pair of them, in model units."""
        if isinstance(obj, list | tuple):
            if len(obj) != 2:
                raise self.fail(
                    path, f"a number, a quantity string or a [lo, hi] pair (got {_describe(obj)})"
                )
            lo = self.number(obj[0], f"{path}[0]", kind)
            hi = self.number(obj[1], f"{path}[1]", kind)
            if lo > hi:
                raise self.fail(path, f"an interval [lo, hi] with lo <= hi (got [{lo}, {hi}])")
            return lo, hi
        value = self.number(obj, path, kind)
        return value, value

    def tolerance(self, obj: Any, path: str, kind: Kind) -> float:
        if isinstance(obj, list | tuple):
            raise self.fail(path, f"a single half-width >= 0, not a list (got {_describe(obj)})")
        value = self.number(obj, path, kind)
        if value < 0:
            raise self.fail(path, f"a tolerance >= 0 (got {value})")
        return value

    def vector(self, obj: Any, path: str, kind: Kind) -> tuple[np.ndarray, np.ndarray]:
        lo, hi, _ = self.vector_exprs(obj, path, kind)
        return lo, hi

    def vector_exprs(
        self, obj: Any, path: str, kind: Kind
    ) -> tuple[np.ndarray, np.ndarray, tuple[Expr | None, ...]]:
        """3 components; a component may be an expression (its box is then [0, 0])."""
        items = self.sequence(obj, path, "a list of 3 components")
        if len(items) != 3:
            raise self.fail(path, f"a list of 3 components (got {len(items)})")
        lo, hi, exprs = np.zeros(3), np.zeros(3), []
        for i, item in enumerate(items):
            expr = self.expression(item, f"{path}[{i}]")
            exprs.append(expr)
            if expr is None:
                lo[i], hi[i] = self.interval(item, f"{path}[{i}]", kind)
        return lo, hi, tuple(exprs)

    def vector_tolerance(self, obj: Any, path: str, kind: Kind) -> np.ndarray:
        if isinstance(obj, list | tuple):
            if len(obj) != 3:
                raise self.fail(path, f"one half-width or a list of 3 (got {len(obj)})")
            return np.array([self.tolerance(v, f"{path}[{i}]", kind) for i, v in enumerate(obj)])
        return np.full(3, self.tolerance(obj, path, kind))

    def box(self, spec: Mapping[str, Any], key: str, path: str, kind: Kind, vector: bool) -> Box:
        """Entry `key` of `spec` widened by ``<key>_tol``, converted to internal units."""
        where = f"{path}.{key}"
        exprs: tuple[Expr | None, ...] = ()
        if vector:
            lo, hi, exprs = self.vector_exprs(spec[key], where, kind)
            tol = (
                self.vector_tolerance(spec[f"{key}_tol"], f"{where}_tol", kind)
                if f"{key}_tol" in spec
                else np.zeros(3)
            )
        else:
            expr = self.expression(spec[key], where)
            exprs = (expr,)
            lo0, hi0 = (0.0, 0.0) if expr is not None else self.interval(spec[key], where, kind)
            lo, hi = np.array(lo0), np.array(hi0)
            tol = (
                np.array(self.tolerance(spec[f"{key}_tol"], f"{where}_tol", kind))
                if f"{key}_tol" in spec
                else np.zeros(())
            )
        lo, hi = _widen(lo - tol, hi + tol)
        if all(e is None for e in exprs):
            exprs = ()
        return Box(lo, hi, exprs)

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
            raise self.fail("parameters", f"a mapping of names to values (got {_describe(obj)})")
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
                nom = self.number(spec["nominal"], f"{path}.nominal", kind)
                tol = self.tolerance(spec["tol"], f"{path}.tol", kind) if "tol" in spec else 0.0
                lo, hi = nom - tol, nom + tol
            else:
                lo, hi = self.interval(value, path, kind)
            if kind == "angle":
                scale = ANGLE_SCALES[self.angle_unit]
                lo, hi = lo * scale, hi * scale
            wl, wh = _widen(np.array(lo), np.array(hi))
            self.params[name] = NamedParameter(name, float(wl), float(wh), kind)

    def _param_kind(self, value: Any) -> Kind:
        """Length if written with a length unit, angle with an angle unit, else a number."""
        texts: list[Any] = []
        if isinstance(value, Mapping):
            texts = list(value.values())
        elif isinstance(value, list | tuple):
            texts = list(value)
        else:
            texts = [value]
        for t in texts:
            if isinstance(t, str):
                for kind in ("length", "angle"):
                    try:
                        parse_quantity(t, cast(Kind, kind), self.length_unit, "rad")
                    except QuantityError:
                        continue
                    if any(ch.isalpha() for ch in t.replace("e", "").replace("pi", "")):
                        return cast(Kind, kind)
        return "number"

    # -- parts --------------------------------------------------------------------------

    def units(self, obj: Any) -> None:
        spec = self.mapping(obj, "units", ("length", "angle"))
        length, angle = spec["length"], spec["angle"]
        if not isinstance(length, str) or length not in LENGTH_UNITS:
            raise self.fail(
                "units.length", f"one of {', '.join(LENGTH_UNITS)} (got {_describe(length)})"
            )
        if not isinstance(angle, str) or angle not in ANGLE_UNITS:
            raise self.fail(
                "units.angle", f"one of {', '.join(ANGLE_UNITS)} (got {_describe(angle)})"
            )
        self.length_unit, self.angle_unit = length, angle

    def joint(self, obj: Any, path: str) -> JointSpec:
        if not isinstance(obj, Mapping):
            raise self.fail(path, f"a mapping describing a joint (got {_describe(obj)})")
        if "type" not in obj:
            raise self.fail(
                f"{path}.type", f"a required entry (missing): one of {', '.join(JOINT_TYPES)}"
            )
        if obj["type"] not in JOINT_TYPES:
            raise self.fail(
                f"{path}.type", f"one of {', '.join(JOINT_TYPES)} (got {_describe(obj['type'])})"
            )
        jtype = cast(JointType, obj["type"])
        common = ("name", "type", "axis")
        optional = ["axis_tol", "value_tol", "value_offset"]
        required: tuple[str, ...] = common
        if jtype in ("revolute", "helical"):
            required = (*required, "point")
            optional.append("point_tol")
        if jtype == "helical":
            required = (*required, "pitch")
            optional.append("pitch_tol")
        spec = self.mapping(obj, path, required, optional)
        name = self.string(spec["name"], f"{path}.name")
        axis = self.box(spec, "axis", path, "number", vector=True)
        axis_lo, axis_hi = self.enclosure(axis)
        if np.all((axis_lo <= 0.0) & (axis_hi >= 0.0)):
            raise self.fail(
                f"{path}.axis",
                "a direction box that excludes the zero vector (this one contains it, so it "
                "contains no direction)",
            )
        point = (
            self.box(spec, "point", path, "length", vector=True)
            if "point" in required
            else Box.point(np.zeros(3))
        )
        pitch = (
            self.box(spec, "pitch", path, "pitch", vector=False)
            if jtype == "helical"
            else Box.point(0.0)
        )
        value_kind: Kind = "length" if jtype == "prismatic" else "angle"
        scale = 1.0 if jtype == "prismatic" else ANGLE_SCALES[self.angle_unit]
        value_tol = (
            _round_up(self.tolerance(spec["value_tol"], f"{path}.value_tol", value_kind) * scale)
            if "value_tol" in spec
            else 0.0
        )
        value_offset = (
            self.number(spec["value_offset"], f"{path}.value_offset", value_kind) * scale
            if "value_offset" in spec
            else 0.0
        )
        return JointSpec(name, jtype, axis, point, pitch, value_tol, value_offset)

    def tool(self, obj: Any) -> ToolSpec:
        spec = self.mapping(obj, "tool", ("point",), ("point_tol", "rotation"))
        point = self.box(spec, "point", "tool", "length", vector=True)
        rotation = self.rotation(spec["rotation"]) if "rotation" in spec else np.eye(3)
        return ToolSpec(point, _readonly(rotation))

    def rotation(self, obj: Any) -> np.ndarray:
        path = "tool.rotation"
        rows = self.sequence(obj, path, "a 3x3 rotation matrix (a list of 3 rows)")
        if len(rows) != 3:
            raise self.fail(path, f"a 3x3 rotation matrix (got {len(rows)} rows)")
        matrix = np.zeros((3, 3))
        for i, row in enumerate(rows):
            items = self.sequence(row, f"{path}[{i}]", "a row of 3 numbers")
            if len(items) != 3:
                raise self.fail(f"{path}[{i}]", f"a row of 3 numbers (got {len(items)})")
            for k, item in enumerate(items):
                matrix[i, k] = self.number(item, f"{path}[{i}][{k}]", "number")
        error = float(np.max(np.abs(matrix.T @ matrix - np.eye(3))))
        if error > _ROTATION_TOL or np.linalg.det(matrix) <= 0:
            raise self.fail(
                path,
                f"a rotation matrix: orthonormal to {_ROTATION_TOL:g} with determinant +1 "
                f"(got |R^T R - I| = {error:.3g}, det = {np.linalg.det(matrix):.6g})",
            )
        # the nearest rotation, so that entries rounded to a few digits give an exact one
        u, _, vt = np.linalg.svd(matrix)
        return cast(np.ndarray, u @ vt)

    def fixture(self, obj: Any, path: str, joint_names: Sequence[str]) -> FixtureSpec:
        keys = ("name", "at", "hole_diameter", "screw_diameter", "thread_tol", "span", "center")
        spec = self.mapping(obj, path, keys)
        name = self.string(spec["name"], f"{path}.name")
        at = spec["at"]
        valid = isinstance(at, str) and (
            at in ("base", "tool")
            or (at.startswith("after:") and at.removeprefix("after:") in joint_names)
        )
        if not valid:
            raise self.fail(
                f"{path}.at",
                f"'base', 'tool' or 'after:<joint name>' with one of the joints "
                f"{', '.join(joint_names)} (got {_describe(at)})",
            )
        dims = {}
        for key in ("hole_diameter", "screw_diameter", "thread_tol", "span"):
            if isinstance(spec[key], list | tuple):
                raise self.fail(
                    f"{path}.{key}",
                    f"a single length, not an interval (got {_describe(spec[key])})",
                )
            dims[key] = self.number(spec[key], f"{path}.{key}", "length")
        hole, screw = dims["hole_diameter"], dims["screw_diameter"]
        thread, span = dims["thread_tol"], dims["span"]
        if screw <= 0:
            raise self.fail(f"{path}.screw_diameter", f"a diameter > 0 (got {screw})")
        if hole <= screw:
            raise self.fail(
                f"{path}.hole_diameter",
                f"a clearance hole wider than the screw (hole {hole} <= screw {screw})",
            )
        if thread < 0:
            raise self.fail(f"{path}.thread_tol", f"a tolerance >= 0 (got {thread})")
        d_max = 0.5 * (hole - screw) + thread
        if span <= d_max:
            raise self.fail(
                f"{path}.span",
                f"a span longer than the play d_max = (hole - screw)/2 + thread_tol = {d_max:g} "
                f"(got span {span})",
            )
        # the subtraction of the diameters is exact only to an ulp of the larger one
        d_max = d_max + _ULPS * math.ulp(max(hole, thread))
        theta_max = _round_up(2.0 * math.asin(min(d_max / span, 1.0)))
        items = self.sequence(spec["center"], f"{path}.center", "a list of 3 coordinates")
        if len(items) != 3:
            raise self.fail(f"{path}.center", f"a list of 3 coordinates (got {len(items)})")
        center = np.array(
            [self.number(v, f"{path}.center[{i}]", "length") for i, v in enumerate(items)]
        )
        return FixtureSpec(name, at, hole, screw, thread, span, _readonly(center), d_max, theta_max)

    def configs(self, obj: Any, joints: Sequence[JointSpec]) -> np.ndarray:
        n = len(joints)
        rows = self.sequence(obj, "configs", f"a list of configurations, each {n} joint values")
        out = np.zeros((len(rows), n))
        for i, row in enumerate(rows):
            values = self.sequence(row, f"configs[{i}]", f"a list of {n} joint values")
            if len(values) != n:
                raise self.fail(
                    f"configs[{i}]",
                    f"{n} joint values ({', '.join(j.name for j in joints)}), got {len(values)}",
                )
            for k, (value, joint) in enumerate(zip(values, joints, strict=True)):
                kind: Kind = "angle" if joint.is_angular else "length"
                out[i, k] = self.number(value, f"configs[{i}][{k}]", kind)
        return _readonly(out)

    def model(self, obj: Any) -> Model:
        spec = self.mapping(
            obj,
            "",
            ("name", "units", "joints", "tool"),
            ("description", "fixtures", "configs", "parameters"),
        )
        name = self.string(spec["name"], "name")
        description = (
            self.string(spec["description"], "description") if "description" in spec else ""
        )
        self.units(spec["units"])
        if "parameters" in spec:
            self.parameters(spec["parameters"])
        items = self.sequence(spec["joints"], "joints", "a list of joints")
        if not items:
            raise self.fail("joints", "at least one joint")
        joints: list[JointSpec] = []
        names: dict[str, str] = {}
        for i, item in enumerate(items):
            joint = self.joint(item, f"joints[{i}]")
            self.unique(joint.name, f"joints[{i}]", names)
            joints.append(joint)
        tool = self.tool(spec["tool"])
        fixtures: list[FixtureSpec] = []
        if "fixtures" in spec:
            entries = self.sequence(spec["fixtures"], "fixtures", "a list of fixtures")
            joint_names = [j.name for j in joints]
            for i, item in enumerate(entries):
                fixture = self.fixture(item, f"fixtures[{i}]", joint_names)
                self.unique(fixture.name, f"fixtures[{i}]", names)
                fixtures.append(fixture)
        configs = (
            self.configs(spec["configs"], joints)
            if "configs" in spec
            else _readonly(np.zeros((0, len(joints))))
        )
        return Model(
            name=name,
            source=self.source,
            length_unit=self.length_unit,
            angle_unit=self.angle_unit,
            joints=tuple(joints),
            tool=tool,
            fixtures=tuple(fixtures),
            configs=configs,
            description=description,
            parameters=tuple(self.params.values()),
        )

    def unique(self, name: str, path: str, names: dict[str, str]) -> None:
        if name == "tool":
            raise self.fail(f"{path}.name", "a name other than 'tool' (reserved for the tool)")
        if name in names:
            raise self.fail(
                f"{path}.name", f"a unique name ({name!r} is already used by {names[name]})"
            )
        names[name] = path
