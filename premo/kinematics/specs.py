"""The parts of a validated model: boxes of reals, joints, fixtures, the tool, shared
parameters, parameter-table rows and joint configurations (frozen dataclasses).

The file reader (:mod:`premo.kinematics.reader`) builds them; the model
(:class:`premo.kinematics.manipulator.Model`) holds them. Their numbers are in internal
units (see ``docs/model-format.md``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
import numpy.typing as npt

from premo.kinematics.expr import Expr

__all__ = [
    "JOINT_TYPES",
    "ArrayFields",
    "Box",
    "Configurations",
    "FixtureSpec",
    "JointSpec",
    "JointType",
    "NamedParameter",
    "ParameterRow",
    "ToolSpec",
    "readonly",
]

JointType = Literal["revolute", "prismatic", "helical"]
JOINT_TYPES: tuple[str, ...] = ("revolute", "prismatic", "helical")


def _readonly_bool(values: npt.ArrayLike) -> np.ndarray:
    array = np.array(values, dtype=bool)
    array.setflags(write=False)
    return array


def readonly(values: npt.ArrayLike) -> np.ndarray:
    """``values`` as a read-only float64 array (the parts are immutable)."""
    array = np.array(values, dtype=np.float64)
    array.setflags(write=False)
    return array


class ArrayFields:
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
class Box(ArrayFields):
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
        lo, hi = readonly(self.lo), readonly(self.hi)
        if lo.shape != hi.shape:
            raise ValueError(f"Box endpoints differ in shape: {lo.shape} and {hi.shape}")
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ValueError("Box endpoints must be finite")
        if np.any(lo > hi):
            raise ValueError(f"Box needs lo <= hi, got lo={lo}, hi={hi}")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)
        mid = 0.5 * lo + 0.5 * hi if self.mid is None else readonly(self.mid)
        object.__setattr__(self, "mid", readonly(np.clip(mid, lo, hi)))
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
class JointSpec(ArrayFields):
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
    limits : tuple of float or None
        ``(lower, upper)`` range of the commanded joint value, internal units (rad or
        model length unit; the outward enclosure of what is written), or None.
    backlash : Box or None
        ``()`` the backlash added to the joint value, internal units: ``+- band/2`` when the
        direction of approach is unknown, the signed shift when it is given
        (:mod:`premo.kinematics.backlash`); None without backlash.
    tracking : Box or None
        ``()`` the controller's tracking error band ``+- tracking_tol`` on the joint value,
        internal units; None without one.
    eccentricity : tuple of Box or None
        ``(radius, phase)`` of a revolute joint's runout (:mod:`premo.kinematics.eccentricity`),
        model length unit and rad; None without one.
    stiffness : Box or None
        ``()`` the joint's compliance ``1/k`` under a payload, rad/(N m) (m/N for prismatic
        joints; :mod:`premo.kinematics.compliance`); None without a stiffness.
    """

    name: str
    type: JointType
    axis: Box
    point: Box
    pitch: Box
    value_tol: float
    value_offset: float = 0.0
    value: Box | None = None
    limits: tuple[float, float] | None = None
    backlash: Box | None = None
    tracking: Box | None = None
    eccentricity: tuple[Box, Box] | None = None
    stiffness: Box | None = None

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
class FixtureSpec(ArrayFields):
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
class ToolSpec(ArrayFields):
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
class NamedParameter(ArrayFields):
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
class Configurations(ArrayFields):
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
