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
    joints:                            # required, base to tool; [] for fixtures alone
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
Every number is the decimal it is written as, in its unit: premo reads it exactly (a
rational, with pi enclosed to 80 digits for angle units), computes ``value +- tol``,
``[lo, hi] +- tol``, fixture plays and configurations exactly, and rounds each result
outward once to floats (IEEE 1788 text-to-interval; :mod:`premo.interval.exact`). So every
box contains the exact set written, a tolerance however small widens it, and an entry
written as one decimal that is not a binary number (``0.1``) is the tightest interval
around it. Nominal values (Monte Carlo centres, plots, tables) are the nearest floats. A
tool rotation is enclosed entrywise and widened by a radius proven from its orthogonality
defect, so that the box holds the nearest rotation of every matrix in it
(:func:`premo.interval.polar.polar_enclosure`). Parameter expressions are evaluated in
interval arithmetic over these enclosures, their decimal constants enclosed the same way.
"""

from __future__ import annotations

import dataclasses
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np
import numpy.typing as npt

from premo.errors import ModelError, PremoError
from premo.interval.exact import Exact
from premo.kinematics.expr import Expr, ExpressionError, parse
from premo.units import (
    ANGLE_SCALES,
    ANGLE_UNITS,
    LENGTH_UNITS,
    Kind,
    QuantityError,
    angle_factor,
    parse_exact,
    quantity_kind,
    unit_label,
)
from premo.yamlfile import check_keys, read_yaml

__all__ = [
    "BUNDLED_MODELS",
    "Box",
    "Configurations",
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

#: how far from orthonormal a tool rotation may be before it is rejected
_ROTATION_TOL = 1e-6


def _readonly_bool(values: npt.ArrayLike) -> np.ndarray:
    array = np.array(values, dtype=bool)
    array.setflags(write=False)
    return array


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
    #: the nominal value (the float nearest what was written), same shape; the midpoint
    #: when not given
    mid: np.ndarray | None = None
    #: per component, whether the exact value written is one number (then the box is only
    #: its binary64 enclosure, at most an ulp or two wide); ``lo == hi`` when not given
    fixed: np.ndarray | None = None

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
        mid = 0.5 * lo + 0.5 * hi if self.mid is None else _readonly(self.mid)
        object.__setattr__(self, "mid", _readonly(np.clip(mid, lo, hi)))
        fixed = lo == hi if self.fixed is None else np.asarray(self.fixed, dtype=bool)
        object.__setattr__(self, "fixed", _readonly_bool(fixed.reshape(lo.shape)))

    @classmethod
    def point(cls, value: npt.ArrayLike) -> Box:
        """Return the degenerate box ``[value, value]``."""
        return cls(np.asarray(value, dtype=np.float64), np.asarray(value, dtype=np.float64))

    @property
    def nominal(self) -> np.ndarray:
        """The nominal value: the float nearest what was written (an interval written as
        ``[lo, hi]`` has its midpoint), same shape as the endpoints."""
        return cast(np.ndarray, self.mid)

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
        for prismatic joints (an upper bound of the exact tolerance written).
    value_offset : float
        Nominal offset added to the commanded joint value, same unit as `value_tol` (the
        float nearest the exact offset).
    value : Box
        ``()`` the enclosure of the exact ``value_offset +- value_tol``; by default the
        box of the two floats above.
    """

    name: str
    type: JointType
    axis: Box
    point: Box
    pitch: Box
    value_tol: float
    value_offset: float = 0.0
    value: Box | None = None

    def __post_init__(self) -> None:
        if self.value is None:
            box = Box(
                np.array(self.value_offset - self.value_tol),
                np.array(self.value_offset + self.value_tol),
                mid=np.array(self.value_offset),
            )
            object.__setattr__(self, "value", box)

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
        ``(3,)`` centre q of the rotational play, model length unit (nominal floats).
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
    #: ``(3,)`` enclosure of the exact centre written; the point box of `center` by default
    center_box: Box | None = None

    def __post_init__(self) -> None:
        if self.center_box is None:
            object.__setattr__(self, "center_box", Box.point(self.center))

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
    rotation_box : Box
        ``(3, 3)`` entrywise enclosure of the exact rotation meant (the nearest rotation of
        the matrix written); the point box of `rotation` by default.
    """

    point: Box
    rotation: np.ndarray
    rotation_box: Box | None = None

    def __post_init__(self) -> None:
        if self.rotation_box is None:
            object.__setattr__(self, "rotation_box", Box.point(self.rotation))


@dataclass(frozen=True)
class ParameterRow:
    """One line of a model's parameter table, in the model's units.

    ``key`` (``"<name>.<field>"``) names the parameter uniquely within the model. A field
    written as an expression over the shared parameters has its text in ``expression``;
    ``nominal`` is then its value at the parameters' nominal values, ``[lo, hi]`` an
    enclosure over the parameter box plus the field's own tolerance, and ``tol`` that
    tolerance alone.
    """

    name: str
    type: str
    field: str
    nominal: float
    lo: float
    hi: float
    tol: float
    unit: str
    expression: str = ""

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
    #: the float nearest the value written (the midpoint of an interval written as a pair)
    nominal: float | None = None
    #: whether the exact value written is one number (no tolerance)
    fixed: bool = False


@dataclass(frozen=True, eq=False)
class Configurations(_ArrayFields):
    """Joint configurations with the enclosures of their exact values.

    Attributes
    ----------
    model : numpy.ndarray
        ``(N, n_joints)`` model units (the model's angle unit for angular joints): the
        floats nearest the values given, for reports and plots.
    internal : numpy.ndarray
        ``(N, n_joints)`` internal units (rad): nominal floats, for float evaluation.
    lo, hi : numpy.ndarray
        ``(N, n_joints)`` internal units: an outward enclosure of the exact values given
        (a decimal string exactly, a float as the binary number it is, times the exact unit
        factor), for interval evaluation.
    """

    model: np.ndarray
    internal: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def __len__(self) -> int:
        return int(self.model.shape[0])

    @property
    def shape(self) -> tuple[int, ...]:
        """``(N, n_joints)``."""
        return tuple(self.model.shape)

    def __getitem__(self, index: Any) -> Configurations:
        """The configurations ``index`` (an int keeps the leading axis)."""
        key: Any = [index] if isinstance(index, int | np.integer) else index
        return Configurations(self.model[key], self.internal[key], self.lo[key], self.hi[key])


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
        ``(M, n_joints)`` configurations listed in the file, model units (``M`` may be 0):
        the floats nearest the values written.
    description : str
    config_box : Box
        ``(M, n_joints)`` enclosures of the exact configurations written, internal units
        (rad for angular joints); by default the enclosure of the floats `configs`.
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
    config_box: Box | None = None

    def __post_init__(self) -> None:
        if self.config_box is None:
            lo, hi = (
                self.config_enclosure(self.configs)
                if self.configs.size
                else (
                    self.configs,
                    self.configs,
                )
            )
            object.__setattr__(self, "config_box", Box(lo, hi))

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

    def configurations(self, configs: Any = None, option: str = "configs") -> Configurations:
        """Configurations with the enclosures of their exact values.

        Parameters
        ----------
        configs : None, Configurations, array_like or rows of strings
            ``None``: the model's own configurations (enclosing what the file says), or the
            zero configuration. Numbers: model units, each float the exact binary number it
            is. Rows containing strings (``"90 deg"``, ``"pi/4"``, ``"7.3"``): read exactly,
            as in a model file; errors name `option`.
        option : str
            How errors name the source (``"--config"``).
        """
        if isinstance(configs, Configurations):
            return configs
        if configs is None:
            if len(self.configs):
                box = self.config_box
                assert box is not None
                model = self.configs
                return Configurations(model, self.config_to_internal(model), box.lo, box.hi)
            configs = np.zeros((1, self.n_joints))
        if _has_text(configs):
            reader = _Reader(option)
            reader.length_unit, reader.angle_unit = self.length_unit, self.angle_unit
            rows = [configs] if configs and not isinstance(configs[0], list | tuple) else configs
            model, box = reader.configs(list(rows), self.joints, where=option)
            return Configurations(model, self.config_to_internal(model), box.lo, box.hi)
        array = self._check_configs(configs)
        lo, hi = self.config_enclosure(array)
        return Configurations(_readonly(array), self.config_to_internal(array), lo, hi)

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

    def config_enclosure(self, configs: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Enclosures, internal units, of the exact joint values of configurations given as
        floats in model units (each float is taken as the exact binary number it is).

        The unit factor (``pi/180`` for degrees) is applied as a certified enclosure and the
        product rounded outward, so the exact value ``q * pi/180`` lies inside.

        Returns
        -------
        lo, hi : numpy.ndarray
            ``(N, n_joints)`` float64, ``lo <= hi``.
        """
        from premo.interval import Interval
        from premo.interval import arithmetic as ar

        array = self._check_configs(configs)
        factor = angle_factor(self.angle_unit).enclose()
        angular = np.array([j.is_angular for j in self.joints])
        scale = Interval(np.where(angular, factor[0], 1.0), np.where(angular, factor[1], 1.0))
        box = ar.mul(Interval(array, array.copy()), scale)
        return np.asarray(box.lo), np.asarray(box.hi)

    def config_from_internal(self, configs: npt.ArrayLike) -> np.ndarray:
        """Inverse of :meth:`config_to_internal`: ``(N, n_joints)`` in model units."""
        return self._check_configs(configs) / self._column_scales()

    def _expression_range(self, expr: Expr) -> tuple[float, float, float]:
        """An expression's value at the shared parameters' nominal values and an
        enclosure of its values over their box, internal units."""
        from premo.interval import Interval
        from premo.interval.ctx import fp, iv

        at = expr.evaluate(fp, {p.name: 0.5 * (p.lo + p.hi) for p in self.parameters})
        box = expr.evaluate(iv, {p.name: Interval(p.lo, p.hi) for p in self.parameters})
        box = box if isinstance(box, Interval) else Interval(box, box)
        return float(at), float(box.lo), float(box.hi)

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
                tol = 0.5 * (hi - lo) / div
                mid, lo, hi = 0.5 * (lo + hi) / div, lo / div, hi / div
                text = ""
                if expr is not None:
                    # [lo, hi] is the tolerance box around the expression's value
                    at, e_lo, e_hi = self._expression_range(expr)
                    mid, lo, hi, text = mid + at / div, lo + e_lo / div, hi + e_hi / div, expr.text
                rows.append(ParameterRow(name, kind, label, mid, lo, hi, tol, unit, text))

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
            assert f.center_box is not None
            add_box(f.name, "fixture", "center", f.center_box, length)
        return tuple(rows)


# ---------------------------------------------------------------------------------------
# loading


def bundled_model_path(name: str = "xy_theta_stage") -> Path:
    """Path of a model file shipped with premo (see :data:`BUNDLED_MODELS`).

    The default is the thesis's XY-theta stage with its fixture stack-up (section 5.5).
    """
    if name not in BUNDLED_MODELS:
        raise PremoError(f"no bundled model {name!r}; bundled: {', '.join(BUNDLED_MODELS)}")
    return Path(str(resources.files("premo").joinpath("data", "models", f"{name}.yaml")))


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
        return _Reader(name).model(read_yaml(name, "model file"))
    raise ModelError(str(type(source).__name__), "(source)", "a file path or a mapping")


def _has_own_reason(exc: ExpressionError) -> bool:
    """Whether a refused expression says more than the quantity parser would.

    An incomplete text (``"l1 +"``) or well-formed Python that the grammar refuses (a call
    of ``__import__``, an attribute) does; other bad syntax (``"2 m"`` where a parameter is
    named ``m``) may still be a quantity, so the quantity parser has the last word there.
    """
    return not isinstance(exc.__context__, SyntaxError) or "is incomplete" in str(exc)


def _describe(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _has_text(configs: Any) -> bool:
    """Whether configurations given as nested sequences contain a string anywhere."""
    if isinstance(configs, str):
        return True
    if isinstance(configs, list | tuple):
        return any(_has_text(c) for c in configs)
    return False


def _tol_box(value: Exact, tol: Exact) -> Exact:
    """``value +- tol`` (``tol >= 0``), exactly."""
    return value + Exact(-tol.hi, tol.hi)


_ZERO = Exact(Fraction(0), Fraction(0))


def _exact_box(
    values: Sequence[Exact], nominals: Sequence[Exact]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Outward enclosures ``(lo, hi)`` of exact values and the nearest floats of their
    nominals, as flat float64 arrays."""
    bounds = [v.enclose() for v in values]
    lo = np.array([b[0] for b in bounds], dtype=np.float64)
    hi = np.array([b[1] for b in bounds], dtype=np.float64)
    mid = np.array([v.nearest() for v in nominals], dtype=np.float64)
    return lo, hi, mid


def _fixed(values: Sequence[Exact]) -> np.ndarray:
    """Whether each exact value is one number: a rational, or a multiple of pi known to
    80 digits (its width is then far below any tolerance)."""
    return np.array([v.hi - v.lo <= Fraction(1, 2**200) * abs(v.hi) for v in values])


def _asin_up(x: float) -> float:
    """An upper bound of ``asin(x)`` for ``0 <= x``, ``pi/2`` (rounded up) beyond 1."""
    from premo.interval import Interval
    from premo.interval import elementary as el

    if x >= 1.0:
        return float(el.asin(Interval(1.0, 1.0)).hi)
    return float(el.asin(Interval(x, x)).hi)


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
        check_keys(obj, (*required, *optional), self.source, path)
        prefix = f"{path}." if path else ""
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
                    path, f"a number, a quantity string or a [lo, hi] pair (got {_describe(obj)})"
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
            raise self.fail(path, f"a single half-width >= 0, not a list (got {_describe(obj)})")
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
            values.append(_ZERO if expr is not None else self.interval(item, f"{path}[{i}]", kind))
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
                else [_ZERO] * 3
            )
        else:
            expr = self.expression(spec[key], where)
            exprs = (expr,)
            values = [_ZERO if expr is not None else self.interval(spec[key], where, kind)]
            tols = (
                [self.tolerance(spec[tol_key], f"{where}_tol", kind)]
                if tol_key in spec
                else [_ZERO]
            )
        widened = [_tol_box(v, t) for v, t in zip(values, tols, strict=True)]
        shape = (3,) if vector else ()
        lo, hi, mid = (a.reshape(shape) for a in _exact_box(widened, values))
        exprs_or_none = () if all(e is None for e in exprs) else exprs
        return Box(lo, hi, exprs_or_none, mid=mid, fixed=_fixed(widened).reshape(shape))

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
                nom = self.exact(spec["nominal"], f"{path}.nominal", kind)
                tol = self.tolerance(spec["tol"], f"{path}.tol", kind) if "tol" in spec else _ZERO
                exact = _tol_box(nom, tol)
            else:
                nom = exact = self.interval(value, path, kind)
            lo, hi = exact.enclose()
            fixed = bool(_fixed([exact])[0])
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
        for key in ("point", "point_tol", "pitch", "pitch_tol"):
            if key in obj and key not in (*required, *optional):
                raise self.fail(
                    f"{path}.{key}", f"unknown key {key!r} for a {jtype} joint (it has no {key})"
                )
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
        tol = (
            self.tolerance(spec["value_tol"], f"{path}.value_tol", value_kind)
            if "value_tol" in spec
            else _ZERO
        )
        offset = (
            self.exact(spec["value_offset"], f"{path}.value_offset", value_kind)
            if "value_offset" in spec
            else _ZERO
        )
        widened = _tol_box(offset, tol)
        lo, hi, mid = _exact_box([widened], [offset])
        fixed = _fixed([widened]).reshape(())
        value = Box(lo.reshape(()), hi.reshape(()), mid=mid.reshape(()), fixed=fixed)
        value_tol = tol.enclose()[1]
        return JointSpec(name, jtype, axis, point, pitch, value_tol, float(mid[0]), value)

    def tool(self, obj: Any) -> ToolSpec:
        spec = self.mapping(obj, "tool", ("point",), ("point_tol", "rotation"))
        point = self.box(spec, "point", "tool", "length", vector=True)
        if "rotation" not in spec:
            return ToolSpec(point, _readonly(np.eye(3)))
        nominal, box = self.rotation(spec["rotation"])
        return ToolSpec(point, _readonly(nominal), box)

    def rotation(self, obj: Any) -> tuple[np.ndarray, Box]:
        """The nominal rotation and an enclosure of the nearest rotation of every matrix
        in the entrywise enclosure of what is written (a certified polar factor)."""
        path = "tool.rotation"
        rows = self.sequence(obj, path, "a 3x3 rotation matrix (a list of 3 rows)")
        if len(rows) != 3:
            raise self.fail(path, f"a 3x3 rotation matrix (got {len(rows)} rows)")
        entries: list[Exact] = []
        for i, row in enumerate(rows):
            items = self.sequence(row, f"{path}[{i}]", "a row of 3 numbers")
            if len(items) != 3:
                raise self.fail(f"{path}[{i}]", f"a row of 3 numbers (got {len(items)})")
            entries.extend(
                self.exact(item, f"{path}[{i}][{k}]", "number") for k, item in enumerate(items)
            )
        lo, hi, mid = (a.reshape(3, 3) for a in _exact_box(entries, entries))
        matrix = mid
        error = float(np.max(np.abs(matrix.T @ matrix - np.eye(3))))
        if error > _ROTATION_TOL or np.linalg.det(matrix) <= 0:
            raise self.fail(
                path,
                f"a rotation matrix: orthonormal to {_ROTATION_TOL:g} with determinant +1 "
                f"(got |R^T R - I| = {error:.3g}, det = {np.linalg.det(matrix):.6g})",
            )
        from premo.interval import Interval
        from premo.interval.polar import polar_enclosure

        enclosure = polar_enclosure(Interval(lo, hi))
        # the nominal: the nearest rotation, so that entries rounded to a few digits give one
        u, _, vt = np.linalg.svd(matrix)
        nominal = np.clip(u @ vt, enclosure.lo, enclosure.hi)
        return nominal, Box(enclosure.lo, enclosure.hi, mid=nominal)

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
        dims: dict[str, Exact] = {}
        for key in ("hole_diameter", "screw_diameter", "thread_tol", "span"):
            if isinstance(spec[key], list | tuple):
                raise self.fail(
                    f"{path}.{key}",
                    f"a single length, not an interval (got {_describe(spec[key])})",
                )
            dims[key] = self.exact(spec[key], f"{path}.{key}", "length")
        hole, screw = dims["hole_diameter"], dims["screw_diameter"]
        thread, span = dims["thread_tol"], dims["span"]
        shown = {k: v.nearest() for k, v in dims.items()}
        if screw.lo <= 0:
            raise self.fail(
                f"{path}.screw_diameter", f"a diameter > 0 (got {shown['screw_diameter']})"
            )
        if hole.lo <= screw.hi:
            raise self.fail(
                f"{path}.hole_diameter",
                f"a clearance hole wider than the screw (hole {shown['hole_diameter']} <= "
                f"screw {shown['screw_diameter']})",
            )
        if thread.lo < 0:
            raise self.fail(f"{path}.thread_tol", f"a tolerance >= 0 (got {shown['thread_tol']})")
        play = (hole - screw) / Exact.of(2) + thread
        if span.lo <= play.hi:
            raise self.fail(
                f"{path}.span",
                f"a span longer than the play d_max = (hole - screw)/2 + thread_tol = "
                f"{play.nearest():g} (got span {shown['span']})",
            )
        d_max = play.enclose()[1]
        theta_max = _asin_up((play / span).enclose()[1]) * 2.0  # doubling is exact
        items = self.sequence(spec["center"], f"{path}.center", "a list of 3 coordinates")
        if len(items) != 3:
            raise self.fail(f"{path}.center", f"a list of 3 coordinates (got {len(items)})")
        coords = [self.exact(v, f"{path}.center[{i}]", "length") for i, v in enumerate(items)]
        lo, hi, mid = _exact_box(coords, coords)
        return FixtureSpec(
            name,
            at,
            shown["hole_diameter"],
            shown["screw_diameter"],
            shown["thread_tol"],
            shown["span"],
            _readonly(mid),
            d_max,
            theta_max,
            Box(lo, hi, mid=mid),
        )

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
        lo, hi, _ = _exact_box(exact, exact)
        return _readonly(out), Box(lo.reshape(out.shape), hi.reshape(out.shape))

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
        # no joints is a valid model: a stack-up of fastened plates (thesis 5.5)
        items = self.sequence(spec["joints"], "joints", "a list of joints (may be empty)")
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
        configs, config_box = (
            self.configs(spec["configs"], joints)
            if "configs" in spec
            else (_readonly(np.zeros((0, len(joints)))), None)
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
            config_box=config_box,
        )

    def unique(self, name: str, path: str, names: dict[str, str]) -> None:
        if name == "tool":
            raise self.fail(f"{path}.name", "a name other than 'tool' (reserved for the tool)")
        if name in names:
            raise self.fail(
                f"{path}.name", f"a unique name ({name!r} is already used by {names[name]})"
            )
        names[name] = path
