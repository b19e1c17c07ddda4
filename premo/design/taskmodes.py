"""Capture checks and control modes of a task step (thesis 1.2: open loop, calibrated,
closed loop).

- *open loop*: the guaranteed error of the relative pose, every tolerance as written, lies in
  the capture region.
- *calibrated*: the repeatable errors (the chain's geometry: axes, axis points, pitches,
  tool point, fixtures; the tool's mounting) are measured and removed down to the
  calibration residual; the random ones (joint values, each part's pose and its grasp,
  which change from cycle to cycle) stay as written.
- *closed loop*: a camera looking along the reference frame's z axis sees the lateral
  error (and the angle about z if it has an angular resolution) once both features are in
  its field of view; the correcting joints then move by what it saw, so what is left is
  the camera's error interval plus their own joint-value errors. Tilts and the height are
  not seen and keep the calibrated (or open-loop) bound.
- *infeasible*: none of these is guaranteed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from premo.design.taskpose import ErrorBound, Path, error_bound
from premo.design.taskspec import COMPONENTS, Capture, Step, Task
from premo.interval import Interval
from premo.interval import arithmetic as ar
from premo.interval import rounding as r

__all__ = ["Mode", "calibrated_box", "decide", "fits", "magnitude", "margins", "worst"]


def magnitude(errors: Interval) -> npt.NDArray[np.float64]:
    """``max |e_i|`` per component, shape (6,)."""
    return np.asarray(np.maximum(np.abs(errors.lo), np.abs(errors.hi)), dtype=np.float64)


def margins(bound: ErrorBound, capture: Capture) -> dict[str, float]:
    """Capture half-range minus the largest error, per limited component (``radius`` for a
    vacuum tip); positive where there is room left."""
    mag = magnitude(bound.errors)
    out = {c: float(capture.half[i] - mag[i]) for i, c in enumerate(COMPONENTS)}
    out = {c: m for c, m in out.items() if np.isfinite(m)}
    if capture.radius is not None:
        out["radius"] = capture.radius - bound.radius
    return out


def fits(bound: ErrorBound, capture: Capture) -> bool:
    """Whether every error is guaranteed inside the capture region."""
    return all(m >= 0.0 for m in margins(bound, capture).values())


def worst(bound: ErrorBound, capture: Capture) -> str:
    """The component with the smallest margin relative to its capture."""
    m = margins(bound, capture)
    half = dict(zip(COMPONENTS, capture.half, strict=True))
    if capture.radius is not None:
        half["radius"] = capture.radius
    return min(m, key=lambda c: m[c] / half[c] if half[c] > 0 else -np.inf)


PER_MOVE = (".value", ".backlash", ".tracking", ".compliance")


def random_columns(task: Task) -> npt.NDArray[np.bool_]:
    """Columns whose errors change from cycle to cycle (see the module docstring)."""
    n = task.chain.n_parameters
    out = np.zeros(n + 6 * len(task.frames), dtype=bool)
    out[n + 6 :] = True  # parts and grasps; the tool's mounting is repeatable
    joints = task.chain.model.joint_names
    for i, p in enumerate(task.chain.parameters):
        # a joint's value, backlash, tracking and load deflection change with every move, and
        # the shared parameters (a temperature) drift: calibration removes none of them
        out[i] = p.element == "parameters" or (p.element in joints and p.name.endswith(PER_MOVE))
    return out


def calibrated_box(
    task: Task, lo: npt.NDArray[np.float64], hi: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The box once the repeatable errors are removed to the calibration residual."""
    assert task.residual is not None
    length, angle = task.residual
    n = task.chain.n_parameters
    kinds = [p.kind for p in task.chain.parameters]
    kinds += ["length"] * 3 + ["angle"] * 3  # the tool frame
    residual = np.array([length if k in ("length", "pitch") else angle for k in kinds])
    nom = task.nominal()
    cols = np.flatnonzero(~random_columns(task)[: n + 6] & task.toleranced()[: n + 6])
    lo2, hi2 = lo.copy(), hi.copy()
    lo2[cols] = np.maximum(lo[cols], r.sub_down(nom[cols], residual[cols]))
    hi2[cols] = np.minimum(hi[cols], r.add_up(nom[cols], residual[cols]))
    return lo2, hi2


def _closed_loop(task: Task, step: Step, paths: tuple[Path, Path], best: ErrorBound) -> ErrorBound:
    """The error left after the camera's correction (module docstring)."""
    cam = task.camera
    assert cam is not None
    lo, hi = task.box()
    keep = np.zeros(len(lo), dtype=bool)
    # the correcting joints keep every error of their own that a move brings (value,
    # backlash, tracking, deflection), not only the encoder's
    names = task.chain.names
    for c in cam.correction:
        joint = names[c].rsplit(".", 1)[0]
        keep[[i for i, n in enumerate(names) if n in {joint + e for e in PER_MOVE}]] = True
    keep |= ~task.toleranced()  # fixed numbers keep their enclosures
    nom = task.nominal()
    move = error_bound(task, step.config, paths, np.where(keep, lo, nom), np.where(keep, hi, nom))
    seen = [(0, cam.resolution), (1, cam.resolution)]
    if np.isfinite(cam.angular):
        seen.append((5, cam.angular))
    out_lo, out_hi = best.errors.lo.copy(), best.errors.hi.copy()
    for i, res in seen:
        e = ar.add(move.errors[i], Interval(-res, res))
        out_lo[i], out_hi[i] = e.lo, e.hi
    # the camera's disc of radius resolution * sqrt(2) around what the joints leave
    spread = ar.mul(ar.sqrt(Interval(2.0, 2.0)), Interval(cam.resolution, cam.resolution))
    radius = float(ar.add(Interval(move.radius, move.radius), spread).hi)
    return ErrorBound(Interval(out_lo, out_hi), np.zeros_like(best.first_order), radius)


@dataclass(frozen=True)
class Mode:
    """The control mode a step needs and why, with the bound it rests on."""

    mode: str
    reason: str
    bound: ErrorBound

    @property
    def errors(self) -> Interval:
        """The six error components the mode guarantees, shape (6,)."""
        return self.bound.errors


def _text(bound: ErrorBound, capture: Capture, task: Task) -> str:
    if not margins(bound, capture):
        return "the capture limits no component"
    c = worst(bound, capture)
    unit = task.units["length"]
    if c == "radius":
        assert capture.radius is not None
        sign = "<=" if bound.radius <= capture.radius else ">"
        return f"radius up to {bound.radius:.4g} {unit} {sign} capture {capture.radius:.4g} {unit}"
    i = COMPONENTS.index(c)
    scale, unit = (1.0, unit) if i < 3 else (1e3, "mrad")
    e, h = magnitude(bound.errors)[i] * scale, capture.half[i] * scale
    sign = "<=" if e <= h else ">"
    return f"{c} error up to +/-{e:.4g} {unit} {sign} capture +/-{h:.4g} {unit}"


def decide(
    task: Task, step: Step, paths: tuple[Path, Path], capture: Capture, open_loop: ErrorBound
) -> Mode:
    """The least sensing that guarantees the step (see the module docstring)."""
    if fits(open_loop, capture):
        return Mode("open-loop", f"guaranteed as is: {_text(open_loop, capture, task)}", open_loop)
    reasons = [f"open loop fails: {_text(open_loop, capture, task)}"]
    best = open_loop
    if task.residual is not None:
        clo, chi = calibrated_box(task, *task.box())
        best = error_bound(task, step.config, paths, clo, chi)
        if fits(best, capture):
            why = f"guaranteed once calibrated: {_text(best, capture, task)}"
            return Mode("calibrated", why, best)
        reasons.append(f"calibrated fails: {_text(best, capture, task)}")
    else:
        reasons.append("no calibration given")
    if task.camera is None:
        reasons.append("no camera given")
        return Mode("infeasible", "; ".join(reasons), best)
    view = magnitude(open_loop.errors)[:2].max()
    if view > task.camera.field_of_view / 2:
        unit = task.units["length"]
        reasons.append(
            f"closed loop fails: lateral error +/-{view:.4g} {unit} exceeds the camera's "
            f"field of view {task.camera.field_of_view:.4g} {unit}"
        )
        return Mode("infeasible", "; ".join(reasons), best)
    closed = _closed_loop(task, step, paths, best)
    if fits(closed, capture):
        after = " after calibration" if task.residual is not None else ""
        why = f"guaranteed with the camera{after}: {_text(closed, capture, task)}"
        return Mode("closed-loop", "; ".join([*reasons, why]), closed)
    reasons.append(f"closed loop fails: {_text(closed, capture, task)}")
    return Mode("infeasible", "; ".join(reasons), closed)
