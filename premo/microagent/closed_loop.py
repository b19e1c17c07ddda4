"""The closed loop frame by frame: camera, observer, pure pursuit, laser delay, agent.

At each camera frame the controller blends the noisy pose measurement into its estimate
(a fixed-gain observer on dead reckoning of its own commands), finds the nearest sample of
the planned path a few samples on from the last one, and asks for the curvature of the arc
through the point one look-ahead distance further along (pure pursuit); the drive table
turns that curvature into a laser drive. The command acts after the camera latency and the
laser's switching delay. Between two drive changes the agent's speed and turn rate relax to
the new drive's values with the averaged model's first-order lag, and each step is the
circular arc of the exact advance and heading change.

The loop is plain Python on floats: a course takes hundreds of thousands of frames, and
numpy's per-call overhead on three-element arrays would cost more than the arithmetic.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from premo.microagent.averaged import AveragedModel
from premo.microagent.control import Camera, DriveTable
from premo.microagent.course import Course
from premo.microagent.plan import STEP, Path

FloatArray = NDArray[np.float64]

__all__ = ["GAIN", "Loop", "LoopResult"]

#: observer gain: share of the measurement in each frame's pose estimate
GAIN = 0.05
#: noise drawn per batch of frames (the stream does not depend on the run's length)
_BATCH = 4096


@dataclass
class LoopResult:
    """What a run of :class:`Loop` gives (see :class:`premo.microagent.course_run.CourseRun`)."""

    completed: bool
    reason: str | None
    time: float
    gates: list[tuple[str, float]]
    path_length: float
    max_cross_track_error: float
    times: FloatArray
    poses: FloatArray
    commands: NDArray[np.int_]


class Loop:
    """The frame-by-frame simulation of one course with one agent and camera."""

    def __init__(
        self,
        model: AveragedModel,
        table: DriveTable,
        plan: Path,
        course: Course,
        camera: Camera,
        track: float,
        seed: int,
    ) -> None:
        self.model, self.table, self.plan, self.course = model, table, plan, course
        self.camera, self.track, self.seed = camera, track, seed
        self.px: list[float] = plan.poses[:, 0].tolist()
        self.py: list[float] = plan.poses[:, 1].tolist()
        turns = [p.radius for p in plan.pieces if p.turn != 0 and p.length > 0]
        # pure pursuit's arc through a point on a circle of radius R is that circle, and
        # half a radius ahead is close enough to correct drift within a fraction of a turn
        lookahead = 0.5 * min([*turns, 0.1 * min(course.width, course.height)])
        self.ahead = max(2, round(lookahead / STEP))
        fastest = float(table.forward.max())
        self.window = 2 * math.ceil(fastest * camera.period / STEP) + 24
        self.v: list[float] = table.forward.tolist()
        self.w: list[float] = table.angular.tolist()

    def _noise(self) -> Iterator[list[list[float]]]:
        """Measurement noise (x, y, heading) per frame, batch by batch."""
        rng = np.random.default_rng(self.seed)
        scale = np.array([1.0, 1.0, math.sqrt(2.0) / self.track]) * self.camera.pose_noise
        while True:
            yield (rng.standard_normal((_BATCH, 3)) * scale).tolist()

    def _pursue(self, ex: float, ey: float, epsi: float, near: int) -> tuple[float, int]:
        """Curvature command and nearest path sample from the estimated pose."""
        px, py, last = self.px, self.py, len(self.px) - 1
        # the nearest sample moves a few samples per frame: climb down the distance from
        # the last one, and look a little beyond a local minimum that noise could make
        best = near
        best_d = (px[best] - ex) ** 2 + (py[best] - ey) ** 2
        j, top = best + 1, min(last, near + self.window)
        while j <= top:
            d = (px[j] - ex) ** 2 + (py[j] - ey) ** 2
            if d < best_d:
                best, best_d = j, d
            elif j > best + 3:
                break
            j += 1
        j = min(best + self.ahead, last)
        dx, dy = px[j] - ex, py[j] - ey
        c, s = math.cos(epsi), math.sin(epsi)
        lx, ly = c * dx + s * dy, c * dy - s * dx
        dist2 = lx * lx + ly * ly
        return (2.0 * ly / dist2 if dist2 > 0.0 else 0.0), best

    def run(self, limit: float, progress: Callable[[float], None] | None = None) -> LoopResult:
        """Simulate until the last gate, the field's edge or ``limit`` s; ``progress`` (if
        given) is called with the agent time now and then."""
        cam, course = self.camera, self.course
        dt = cam.period
        frames = math.ceil(limit / dt)
        lag_frames = int(cam.delay // dt)
        # each frame's interval splits where the command of an earlier frame takes over
        steps = [(h, lag) for h, lag in ((cam.delay - lag_frames * dt, 1), (0.0, 0)) if h > 0]
        steps = [(h, lag) for h, lag in steps] + [(dt - sum(h for h, _ in steps), 0)]
        batches = self._noise()
        noise: list[list[float]] = []
        state = [*course.start, 0.0, 0.0]  # x, y, heading, v, omega
        est = list(course.start)
        near, commands, log_pose, passed = 0, [0] * 0, [], []
        gates, length, t = list(course.gates), 0.0, 0.0
        reason: str | None = None
        table_v, table_w, kappas = self.v, self.w, self.table._list()
        for k in range(frames):
            t = k * dt
            reckon = [0.0, 0.0]
            if k % _BATCH == 0:
                noise = next(batches)
                if progress is not None:
                    progress(t)
            self._observe(est, state, noise[k % _BATCH], k == 0)
            kappa, near = self._pursue(est[0], est[1], est[2], near)
            commands.append(_nearest(kappas, kappa))
            log_pose.append(tuple(state[:3]))
            for h, extra in steps:
                idx = k - lag_frames - extra
                vt, wt = (table_v[commands[idx]], table_w[commands[idx]]) if idx >= 0 else (0, 0)
                x0, y0 = state[0], state[1]
                length += _advance(state, vt, wt, h, self.model.time_constant)
                reckon[0] += vt * h
                reckon[1] += wt * h
                t += h
                if gates and gates[0].crossed(x0, y0, state[0], state[1]):
                    passed.append((gates.pop(0).name, t))
                    if not gates:
                        break
                if not course.inside(state[0], state[1]):
                    reason = (
                        f"left the field at t = {t:.4g} s, at "
                        f"({state[0] * 1e3:.3g}, {state[1] * 1e3:.3g}) mm"
                    )
                    break
            _dead_reckon(est, reckon[0], reckon[1])
            if reason is not None or not gates:
                break
        if gates and reason is None:
            reason = f"gate {gates[0].name!r} not passed within the time limit of {limit:.4g} s"
        log_pose.append(tuple(state[:3]))
        commands.append(commands[-1])
        return self._result(reason, gates, passed, t, length, log_pose, commands)

    def _observe(
        self, est: list[float], state: list[float], noise: list[float], first: bool
    ) -> None:
        """Blend the frame's noisy pose measurement into the estimate."""
        zx, zy, zpsi = state[0] + noise[0], state[1] + noise[1], state[2] + noise[2]
        if first:
            est[:] = [zx, zy, zpsi]
            return
        est[0] += GAIN * (zx - est[0])
        est[1] += GAIN * (zy - est[1])
        est[2] += GAIN * math.remainder(zpsi - est[2], 2.0 * math.pi)

    def _result(
        self,
        reason: str | None,
        gates: list[Any],
        passed: list[tuple[str, float]],
        t: float,
        length: float,
        log_pose: list[tuple[float, ...]],
        commands: list[int],
    ) -> LoopResult:
        poses = np.array(log_pose, dtype=float)
        times = np.arange(poses.shape[0], dtype=float) * self.camera.period
        times[-1] = t
        cross = cKDTree(self.plan.poses[:, :2]).query(poses[:, :2])[0]
        return LoopResult(
            completed=not gates and reason is None,
            reason=reason,
            time=t,
            gates=passed,
            path_length=length,
            max_cross_track_error=float(cross.max()),
            times=times,
            poses=poses,
            commands=np.array(commands, dtype=int),
        )


def _nearest(values: list[float], x: float) -> int:
    """Index of the entry of the ascending ``values`` nearest ``x`` (saturating)."""
    i = bisect.bisect_left(values, x)
    if i == 0:
        return 0
    if i == len(values):
        return i - 1
    return i if values[i] - x < x - values[i - 1] else i - 1


def _advance(state: list[float], vt: float, wt: float, h: float, tau: float) -> float:
    """Move the agent (in place) for ``h`` s towards the velocities ``(vt, wt)`` through
    the first-order lag ``tau``, along the circular arc of the exact advance and heading
    change; returns the advance, m."""
    x, y, psi, v, w = state
    decay = -tau * math.expm1(-h / tau)
    ds = vt * h + (v - vt) * decay
    dpsi = wt * h + (w - wt) * decay
    rest = 1.0 - decay / tau
    half = 0.5 * dpsi
    chord = ds * (math.sin(half) / half if half != 0.0 else 1.0)
    state[0] = x + chord * math.cos(psi + half)
    state[1] = y + chord * math.sin(psi + half)
    state[2] = psi + dpsi
    state[3] = vt + (v - vt) * rest
    state[4] = wt + (w - wt) * rest
    return abs(ds)


def _dead_reckon(est: list[float], ds: float, dpsi: float) -> None:
    """Advance the pose estimate by the commanded motion (the controller knows no lag)."""
    est[0] += ds * math.cos(est[2] + 0.5 * dpsi)
    est[1] += ds * math.sin(est[2] + 0.5 * dpsi)
    est[2] += dpsi
