"""The parts of a micro-assembly task, validated (:mod:`premo.design.taskfile` reads them).

Every pose of a task is a function of one parameter vector: the chain's parameters followed
by six columns per frame (position, then the angles of ``Rz Ry Rx``) for the tool, each
part's pose and each part's grasp in the tool (:class:`Task` lays them out).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from premo.analysis.chain import AnalysedChain
from premo.kinematics.model import Configurations

__all__ = [
    "CAPTURES",
    "COMPONENTS",
    "OPERATIONS",
    "Capture",
    "Frame",
    "Step",
    "Task",
    "TaskCamera",
]

#: operations of a step; ``pick`` checks the part against the tool, ``place`` and
#: ``insert`` the held part against the part it goes into, ``move`` only reports
OPERATIONS = ("move", "pick", "place", "insert")
#: capture kinds and their fields (each a tolerance: the full width of the range)
CAPTURES: dict[str, tuple[str, ...]] = {
    "gripper": ("lateral", "axial", "angular"),
    "vacuum": ("radius", "angular"),
    "hole": ("clearance", "chamfer", "tilt", "twist"),
    "seat": ("lateral", "angular"),
}
#: the six error components: position in the reference frame, then the rotation vector
COMPONENTS = ("x", "y", "z", "rx", "ry", "rz")


@dataclass(frozen=True)
class Capture:
    """What an operation tolerates, as half-ranges of the six error components (the exact
    values written, rounded down: the error is checked against no more than was allowed).

    Attributes
    ----------
    kind : str
        A key of :data:`CAPTURES`.
    half : ndarray, shape (6,)
        ``x y z`` (model length unit) and ``rx ry rz`` (rad) half-ranges; ``inf`` where
        the capture does not limit a component.
    radius : float or None
        A vacuum tip's capture radius on ``(x, y)`` (model length unit).
    """

    kind: str
    half: npt.NDArray[np.float64]
    radius: float | None = None


@dataclass(frozen=True)
class Frame:
    """A frame of the task: the tool, a part's pose, or a part's grasp in the tool.

    Attributes
    ----------
    name : str
    on : str
        ``"base"``, ``"tool"`` (the model's tool frame) or a joint name.
    column : int
        First of its six columns in the task's parameter vector.
    lo, hi, nominal : ndarray, shape (6,)
        Position (model length unit) and ``Rz Ry Rx`` angles (rad).
    toleranced : ndarray of bool, shape (6,)
    capture : Capture or None
    """

    name: str
    on: str
    column: int
    lo: npt.NDArray[np.float64]
    hi: npt.NDArray[np.float64]
    nominal: npt.NDArray[np.float64]
    toleranced: npt.NDArray[np.bool_]
    capture: Capture | None = None


@dataclass(frozen=True)
class Step:
    """One step: an operation at a configuration (one row, the exact enclosure kept)."""

    name: str
    operation: str
    config: Configurations
    part: str
    into: str | None = None


@dataclass(frozen=True)
class TaskCamera:
    """A camera for closed loop: lateral error interval ``+/- resolution`` (model length
    unit), ``+/- angular`` about z (rad, ``nan`` if it does not measure the angle), the
    field of view (full width) and the chain columns of the joints that correct."""

    resolution: float
    field_of_view: float
    angular: float
    correction: tuple[int, ...]


@dataclass(frozen=True)
class Task:
    """A validated task (see the module docstring)."""

    name: str
    source: str
    chain: AnalysedChain
    tool: Frame
    parts: Mapping[str, Frame]
    grasps: Mapping[str, Frame]
    steps: tuple[Step, ...]
    camera: TaskCamera | None = None
    residual: tuple[float, float] | None = None
    samples: int = 2000
    seed: int = 0
    distribution: str = "normal"

    @property
    def frames(self) -> tuple[Frame, ...]:
        """Tool, parts, grasps: in column order."""
        return (self.tool, *self.parts.values(), *self.grasps.values())

    @property
    def units(self) -> dict[str, str]:
        """Units of every length and angle the task reports."""
        m = self.chain.model
        return {"length": m.length_unit, "angle": "mrad"}

    def box(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """The task's parameter box ``(lo, hi)``, shape (n,) each."""
        lo = [self.chain.lo] + [f.lo for f in self.frames]
        hi = [self.chain.hi] + [f.hi for f in self.frames]
        return np.concatenate(lo), np.concatenate(hi)

    def nominal(self) -> npt.NDArray[np.float64]:
        """The nominal parameter vector, shape (n,)."""
        return np.concatenate([self.chain.nominal_parameters] + [f.nominal for f in self.frames])

    def toleranced(self) -> npt.NDArray[np.bool_]:
        """Columns given a tolerance, shape (n,)."""
        return np.concatenate([self.chain.toleranced] + [f.toleranced for f in self.frames])

    def names(self) -> tuple[str, ...]:
        """Column names: the chain's, then ``frame.position.x`` ... ``frame.rotation.z``."""
        own = tuple(
            f"{f.name}.{field}.{axis}"
            for f in self.frames
            for field in ("position", "rotation")
            for axis in "xyz"
        )
        return self.chain.names + own
