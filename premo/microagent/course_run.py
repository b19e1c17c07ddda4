"""The closed loop on a course: plan through the gates, then camera frame by camera frame.

:func:`run_course` plans the reference path (:func:`plan_course`), then simulates the
agent, the camera and the controller of :mod:`premo.microagent.control` until the last
gate is passed, the agent leaves the field or the time limit is reached. The agent moves
as the averaged model says: between two drive changes its speed and turn rate relax to
the new drive's values with the model's first-order lag, and each step is a circular arc
of the exact advance and heading change.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.errors import ModelError, PremoError
from premo.microagent.averaged import AveragedModel
from premo.microagent.closed_loop import Loop
from premo.microagent.control import Camera, DriveTable
from premo.microagent.course import Course
from premo.microagent.plan import STEP, Path, Piece, plan_legs
from premo.microagent.results import IRRADIANCE_SCALE

FloatArray = NDArray[np.float64]

__all__ = ["CourseRun", "check_gates", "plan_course", "run_course"]

#: the largest planned turning radius, as a share of the field's smaller side
_RADIUS_SHARE = 0.1
#: the most camera frames one run simulates (about a minute of computation)
MAX_FRAMES = 20_000_000
#: time limit, when the course gives none, as a multiple of the planned time
_TIME_FACTOR = 3.0


@dataclass
class CourseRun:
    """A run of the closed loop on a course (SI).

    Attributes
    ----------
    completed : bool
    reason : str or None
        Why the run did not complete.
    time : float
        When the last gate was passed (or the run stopped), s.
    gates : list of (str, float)
        Each gate passed and when, s.
    path_length : float
        Length of the path driven, m.
    max_cross_track_error : float
        Largest distance of the agent from the planned path, m.
    times : ndarray, shape (m,), s
    poses : ndarray, shape (m, 3): the agent's true x, y (m) and heading (rad) per frame
    commands : ndarray of int, shape (m,): the drive table entry commanded at each frame
    """

    course: Course
    camera: Camera
    table: DriveTable
    plan: Path | None
    completed: bool
    reason: str | None
    time: float
    gates: list[tuple[str, float]] = field(default_factory=list)
    path_length: float = 0.0
    max_cross_track_error: float = 0.0
    times: FloatArray = field(default_factory=lambda: np.zeros(0))
    poses: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    commands: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=int))

    @property
    def frequencies(self) -> FloatArray:
        """The commanded pulse frequency at each frame, Hz."""
        return self.table.frequency[self.commands]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo agent course``."""
        used = self.commands
        drive: dict[str, Any] = {"switching_delay": self.camera.switching_delay}
        for key, values, scale in (
            ("frequency", self.table.frequency, 1.0),
            ("duty", self.table.duty, 1.0),
            ("irradiance", self.table.irradiance, IRRADIANCE_SCALE),
        ):
            sel = values[used] * scale
            drive[key] = [float(sel.min()), float(sel.max())] if sel.size else []
        drive["changes"] = int(np.count_nonzero(np.diff(used))) if used.size else 0
        drive["units"] = {"frequency": "Hz", "irradiance": "W/mm^2", "switching_delay": "s"}
        return {
            "completed": self.completed,
            "reason": self.reason,
            "time": self.time,
            "gates": [{"name": n, "time": t} for n, t in self.gates],
            "path_length": self.path_length,
            "max_cross_track_error": self.max_cross_track_error,
            "drive": drive,
            "units": {"time": "s", "path_length": "m", "max_cross_track_error": "m"},
        }


def turning_limits(table: DriveTable, course: Course) -> str | None:
    """Why the table cannot steer on the course, or ``None`` when it can turn in the field."""
    if table.size == 0:
        return "the agent does not move at any drive of its averaged model"
    room = 0.5 * min(course.width, course.height)
    tightest = 1.0 / max(float(np.abs(table.curvature).max()), 1e-300)
    if not np.any(table.angular != 0.0):
        return "the agent cannot turn: its turn rate is zero at every drive of its averaged model"
    if tightest > room:
        return (
            f"the agent cannot turn within the field: its tightest turn has radius "
            f"{tightest * 1e3:.3g} mm, more than half the field ({room * 1e3:.3g} mm)"
        )
    return None


def plan_course(table: DriveTable, course: Course, margin: float) -> Path:
    """The quickest planned path from the start through every gate's centre, along its
    direction, at least ``margin`` m inside the field.

    Raises
    ------
    premo.errors.ModelError
        Naming the first gate that no path reaches within the field.
    """
    limit = _RADIUS_SHARE * min(course.width, course.height)
    radii = {turn: table.turning_radius(turn, limit) for turn in (1, -1)}
    tightest = {
        t: 1.25 / float(max(t * table.curvature)) for t in (1, -1) if max(t * table.curvature) > 0
    }
    options = [radii, {t: min(radii[t], tightest.get(t, math.inf)) for t in (1, -1)}]
    poses = [course.start, *((*g.centre, g.heading) for g in course.gates)]
    lo = np.array([margin, margin])
    hi = np.array([course.width - margin, course.height - margin])

    def inside(xy: FloatArray) -> bool:
        return bool(np.all((xy >= lo) & (xy <= hi)))

    def cost(word: list[Piece]) -> float:
        return sum(p.length / table.speed(p.turn / p.radius) for p in word if p.length > 0)

    path = plan_legs(poses, options, inside, cost, STEP)
    if isinstance(path, int):
        gate = course.gates[path - 1]
        raise ModelError(
            course.source,
            f"gates[{path - 1}]",
            f"gate {gate.name!r} is unreachable: every path to it that this agent can "
            f"drive (turning radii {_radii_text(radii)}) leaves the field",
        )
    return path


def _radii_text(radii: dict[int, float]) -> str:
    def one(r: float) -> str:
        return "none" if not math.isfinite(r) else f"{r * 1e3:.3g} mm"

    return f"left {one(radii[1])}, right {one(radii[-1])}"


def check_gates(course: Course, track: float) -> None:
    """Refuse a gate the agent does not fit through (``track``: between its feet, m).

    Raises
    ------
    premo.errors.ModelError
        Naming the gate.
    """
    for i, gate in enumerate(course.gates):
        if gate.width <= track:
            raise ModelError(
                course.source,
                f"gates[{i}]",
                f"gate {gate.name!r} is unreachable: {gate.width * 1e6:.4g} um wide, "
                f"not wider than the agent ({track * 1e6:.4g} um between its feet)",
            )


def run_course(
    model: AveragedModel,
    course: Course,
    camera: Camera,
    track: float,
    seed: int = 0,
    time_limit: float | None = None,
    table: DriveTable | None = None,
    progress: Callable[[float, float], None] | None = None,
) -> CourseRun:
    """Plan and drive ``course`` in closed loop.

    Parameters
    ----------
    model : AveragedModel
        The agent's averaged model (its motion and its controller's map).
    course : Course
    camera : Camera
    track : float
        Distance between the agent's feet, m: gates must be wider, the planned path stays
        half of it inside the field, and it sets the heading noise.
    seed : int
        Seed of the pose noise.
    time_limit : float, optional
        s; default the course's, else three times the planned time and a minute.
    table : DriveTable, optional
        The controller's drives (default: built from ``model`` alone).
    progress : callable, optional
        Called now and then with the agent time simulated and the time limit, s.

    Raises
    ------
    premo.errors.ModelError
        A gate narrower than the agent or unreachable within the field.
    """
    check_gates(course, track)
    table = DriveTable.build(model) if table is None else table
    why = turning_limits(table, course)
    if why is not None:
        return CourseRun(course, camera, table, None, False, why, 0.0)
    plan = plan_course(table, course, 0.5 * track)
    planned = sum(p.length / table.speed(p.turn / p.radius) for p in plan.pieces if p.length > 0)
    limit = time_limit or course.time_limit or _TIME_FACTOR * planned + 60.0
    frames = limit * camera.fps
    if frames > MAX_FRAMES:
        raise PremoError(
            f"the run would take {frames:.3g} camera frames ({limit:.4g} s at "
            f"{camera.fps:.4g} fps), more than {MAX_FRAMES:,}: lower the frame rate or the "
            "time limit"
        )
    tick = None if progress is None else (lambda t: progress(t, limit))
    out = Loop(model, table, plan, course, camera, track, seed).run(limit, tick)
    return CourseRun(course, camera, table, plan, **vars(out))
