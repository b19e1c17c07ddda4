"""Will a micro-assembly task succeed, and with what sensing? (thesis 5.3, 1.2, 3.2)

For every step of a :class:`~premo.design.taskfile.Task`, :func:`check_task` gives

- the guaranteed error of the step's relative pose (:mod:`premo.design.taskpose`) and its
  margins against the capture tolerance, and whether success is guaranteed open loop;
- the control mode it needs, with the reason (:mod:`premo.design.taskmodes`);
- the capture tolerance each component needs for a guarantee (full widths), found by the
  design package's verified bisection (:func:`premo.design.tolerances._largest_scale` on
  the guaranteed check), next to the largest error seen on corners and samples of the
  parameter box, which no smaller capture survives;
- a Monte Carlo yield, every tolerance read as +/- 3 sigma of a normal (thesis eq. 3.8);
- the dominant error source, ranked as the sensitivity ranking does
  (:func:`premo.analysis.sensitivity.source_groups`, first-order share ``|J| w``), and the
  factor by which its tolerance must shrink for the step to pass open loop (bisection on a
  scale of that source's widths, each scale verified by a new guaranteed bound).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.sensitivity import source_groups
from premo.design.taskmodes import Mode, decide, fits, magnitude, margins
from premo.design.taskpose import ErrorBound, Path, corners, draw, error_bound, pair
from premo.design.taskspec import COMPONENTS, Capture, Step, Task
from premo.design.tolerances import _largest_scale
from premo.interval import Interval
from premo.interval import rounding as r

__all__ = ["StepCheck", "TaskCheck", "check_task", "needed_tolerances", "sources"]

#: relative precision of the bisections
REL_TOL = 1e-6


@dataclass(frozen=True)
class Dominant:
    """The error source that dominates a step."""

    name: str
    component: str
    share: float
    tighter_by: float | None = None


@dataclass(frozen=True)
class StepCheck:
    """The answers for one step (see the module docstring); lengths in the model's length
    unit, angles in rad."""

    step: Step
    bound: ErrorBound
    capture: Capture | None
    mode: Mode | None
    needed: dict[str, float]
    sampled_needed: dict[str, float]
    yield_: float | None
    beyond: float
    dominant: Dominant | None
    samples: npt.NDArray[np.float64]

    @property
    def guaranteed(self) -> bool:
        """Success guaranteed open loop (a move has nothing to capture)."""
        return self.capture is None or fits(self.bound, self.capture)

    @property
    def errors(self) -> Interval:
        """The guaranteed open-loop error, shape (6,)."""
        return self.bound.errors

    def to_dict(self, units: dict[str, str]) -> dict[str, Any]:
        """The step's JSON form (angles in mrad)."""
        s = self.step
        scale = {c: 1.0 if i < 3 else 1e3 for i, c in enumerate(COMPONENTS)} | {"radius": 1.0}
        error = {
            c: [float(self.errors.lo[i]) * scale[c], float(self.errors.hi[i]) * scale[c]]
            for i, c in enumerate(COMPONENTS)
        }
        cap = None if self.capture is None else _capture_dict(self.capture, scale)
        dom = None
        if self.dominant is not None:
            dom = {k: getattr(self.dominant, k) for k in ("name", "component", "share")}
            t = self.dominant.tighter_by
            dom["tighter_by"] = None if t is None or not np.isfinite(t) else t
            # a source that cannot make the step pass even when exact
            dom["exact_suffices"] = t is None or bool(np.isfinite(t))
        return {
            "name": s.name,
            "operation": s.operation,
            "part": s.part,
            "into": s.into,
            "config": [float(v) for v in s.config.model[0]],
            "guaranteed": self.guaranteed,
            "error": error,
            "capture": cap,
            "margin": None
            if self.capture is None
            else {c: m * scale[c] for c, m in margins(self.bound, self.capture).items()},
            "mode": None if self.mode is None else self.mode.mode,
            "reason": "a move has no capture tolerance" if self.mode is None else self.mode.reason,
            "needed_tolerance": {c: _finite(v * scale[c]) for c, v in self.needed.items()},
            "sampled_tolerance": {c: v * scale[c] for c, v in self.sampled_needed.items()},
            "yield": self.yield_,
            "beyond_tolerance": self.beyond,
            "dominant_source": dom,
        }


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def _capture_dict(capture: Capture, scale: dict[str, float]) -> dict[str, Any]:
    out: dict[str, Any] = {"type": capture.kind}
    for i, c in enumerate(COMPONENTS):
        if np.isfinite(capture.half[i]):
            out[c] = float(capture.half[i]) * scale[c]
    if capture.radius is not None:
        out["radius"] = capture.radius
    return out


@dataclass(frozen=True)
class TaskCheck:
    """The checked task: one :class:`StepCheck` per step."""

    task: Task
    steps: tuple[StepCheck, ...]

    def to_dict(self) -> dict[str, Any]:
        """The JSON that ``premo task check --json`` prints."""
        model = self.task.chain.model
        units: dict[str, Any] = {**self.task.units, "tolerance": "full width of the range"}
        units["config"] = {"length": model.length_unit, "angle": model.angle_unit}
        return {
            "task": self.task.name,
            "model": self.task.chain.model.name,
            "steps": [s.to_dict(units) for s in self.steps],
            "units": units,
        }


def smallest_capture(ok: Callable[[float], bool], start: float) -> float:
    """The smallest capture ``c`` with ``ok(c)`` (``ok`` grows with ``c``), to
    :data:`REL_TOL`, by the design package's verified bisection on ``s = start / c``."""
    if not np.isfinite(start):  # an unbounded error (an angle past what is enclosed)
        return float("inf")
    if not start > 0:
        return 0.0 if ok(0.0) else float("inf")
    s = _largest_scale(lambda x: ok(start / x), REL_TOL)
    return start / s if s > 0 else float("inf")


def needed_tolerances(bound: ErrorBound, capture: Capture | None) -> dict[str, float]:
    """The smallest guaranteed capture tolerance (full width) of each component, and the
    radius for a vacuum tip."""
    mag = magnitude(bound.errors)
    out = {}
    for i, c in enumerate(COMPONENTS):
        # verified: the capture is accepted only where the enclosure lies inside it
        def ok(w: float, e: float = float(mag[i])) -> bool:
            return e <= w / 2

        out[c] = smallest_capture(ok, 2 * float(mag[i]))
    if capture is not None and capture.radius is not None:
        radius = bound.radius
        out["radius"] = smallest_capture(lambda w: radius <= w, radius)
    return out


def _sampled_needed(errors: npt.NDArray[np.float64], capture: Capture | None) -> dict[str, float]:
    mag = np.abs(errors).max(axis=0)
    out = {c: float(2 * mag[i]) for i, c in enumerate(COMPONENTS)}
    if capture is not None and capture.radius is not None:
        out["radius"] = float(np.hypot(errors[:, 0], errors[:, 1]).max())
    return out


def sources(task: Task) -> dict[str, list[int]]:
    """Error sources: the chain's groups (as the sensitivity ranking groups them) and each
    frame's position and rotation."""
    groups = source_groups(task.chain)
    tol = task.toleranced()
    for f in task.frames:
        for k, field in enumerate(("position", "rotation")):
            cols = [f.column + 3 * k + i for i in range(3) if tol[f.column + 3 * k + i]]
            if cols:
                groups[f"{f.name}.{field}"] = cols
    return groups


def _scaled(task: Task, cols: list[int], s: float) -> tuple[Any, Any]:
    lo, hi = task.box()
    nom = np.clip(task.nominal(), lo, hi)
    lo2, hi2 = lo.copy(), hi.copy()
    # outward, so that the verified box holds the exact s-scaled one
    scale = np.full(len(cols), s)
    lo2[cols] = r.sub_down(nom[cols], r.mul_up(scale, r.sub_up(nom[cols], lo[cols])))
    hi2[cols] = r.add_up(nom[cols], r.mul_up(scale, r.sub_up(hi[cols], nom[cols])))
    return np.minimum(lo2, nom), np.maximum(hi2, nom)


def _dominant(
    task: Task, step: Step, paths: tuple[Path, Path], bound: ErrorBound, capture: Capture | None
) -> Dominant | None:
    if capture is None:
        comps = [0, 1, 2]
    else:
        ratio = magnitude(bound.errors) / capture.half
        comps = [int(np.argmax(np.where(np.isfinite(ratio), ratio, -1.0)))]
        if capture.radius is not None:
            comps = [0, 1]
    groups = sources(task)
    share = {g: float(bound.first_order[comps][:, cols].sum()) for g, cols in groups.items()}
    if not share:
        return None
    name = max(share, key=lambda g: share[g])
    total = sum(share.values())
    comp = "radius" if capture is not None and capture.radius is not None else COMPONENTS[comps[0]]
    frac = share[name] / total if total > 0 else 0.0
    if capture is None or fits(bound, capture):
        return Dominant(name, comp if capture else "position", frac)

    def ok(s: float) -> bool:
        lo, hi = _scaled(task, groups[name], s)
        return fits(error_bound(task, step.config, paths, lo, hi), capture)

    if not ok(0.0):  # even exact, the source leaves too much of the others
        return Dominant(name, comp, frac, float("inf"))
    s = _largest_scale(ok, 1e-3)
    tighter = float(r.div_up(np.ones(1), np.full(1, s))[0]) if s > 0 else float("inf")
    return Dominant(name, comp, frac, tighter)


def check_step(task: Task, step: Step, samples: int, rng: np.random.Generator) -> StepCheck:
    """Every answer for one step (see the module docstring)."""
    from premo.design.taskpose import sampled_errors

    paths = pair(task, step)
    lo, hi = task.box()
    bound = error_bound(task, step.config, paths, lo, hi)
    capture = task.tool.capture if step.into is None else task.parts[step.into].capture
    if step.operation == "move":
        capture = None
    mode = None if capture is None else decide(task, step, paths, capture, bound)
    X = draw(task, lo, hi, samples, rng, task.distribution)
    mc = sampled_errors(task, step.config, paths, X)
    inside_box = np.all((X >= lo) & (X <= hi), axis=1)
    # corners of the most effective columns and uniform samples: errors that do occur
    top = [int(c) for c in np.argsort(-bound.first_order.sum(axis=0))[:12]]
    probe = np.concatenate([corners(lo, hi, top), draw(task, lo, hi, 512, rng, "uniform")])
    seen = np.concatenate([sampled_errors(task, step.config, paths, probe), mc[inside_box]])
    ok = None
    if capture is not None:
        ok = _inside(mc, capture).mean()
    return StepCheck(
        step,
        bound,
        capture,
        mode,
        needed_tolerances(bound, capture),
        _sampled_needed(seen, capture),
        None if ok is None else float(ok),
        float(1.0 - inside_box.mean()),
        _dominant(task, step, paths, bound, capture),
        mc,
    )


def _inside(errors: npt.NDArray[np.float64], capture: Capture) -> npt.NDArray[np.bool_]:
    ok = np.all(np.abs(errors) <= capture.half, axis=1)
    if capture.radius is not None:
        ok &= np.hypot(errors[:, 0], errors[:, 1]) <= capture.radius
    return np.asarray(ok, dtype=bool)


def check_task(
    task: Task,
    samples: int | None = None,
    seed: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> TaskCheck:
    """Check every step of ``task`` (see the module docstring).

    Parameters
    ----------
    task : Task
    samples : int, optional
        Monte Carlo samples per step (the task's ``monte_carlo.samples`` by default).
    seed : int, optional
        Seed of the samples (the task's by default).
    progress : callable, optional
        Called with ``(steps done, steps)`` after each step.
    """
    n = task.samples if samples is None else int(samples)
    rng = np.random.default_rng(task.seed if seed is None else seed)
    out = []
    for k, step in enumerate(task.steps):
        out.append(check_step(task, step, n, rng))
        if progress is not None:
            progress(k + 1, len(task.steps))
    return TaskCheck(task, tuple(out))
