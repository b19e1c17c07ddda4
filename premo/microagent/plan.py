"""Reference paths for an agent that cannot reverse: arc, straight, arc between poses.

A laser-driven agent turns left and right with very different smallest radii (the bundled
default agent turns right no tighter than about 20 mm but left within a fraction of a
millimetre), and it never drives backwards. Between two poses the planner takes the
quickest of the four arc-straight-arc words (left or right first, left or right last; Dubins'
CSC paths) with the radius of each turning direction, so that a right turn the agent
cannot make in the field becomes a left loop. Paths that leave the field are refused.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Pose = tuple[float, float, float]

__all__ = ["STEP", "Path", "Piece", "csc_words", "plan_legs"]

TWO_PI = 2.0 * math.pi
#: sampling step of planned paths, m (the agents move about a micrometre per camera frame)
STEP = 1e-6


@dataclass(frozen=True)
class Piece:
    """One piece of a path: ``turn`` +1 left, -1 right, 0 straight; ``radius`` (m, ``inf``
    for a straight), ``length`` (m) along it, from ``start`` (x, y, heading)."""

    start: Pose
    turn: int
    radius: float
    length: float

    def sample(self, step: float) -> FloatArray:
        """Poses along the piece every ``step`` m or closer, end excluded, shape (m, 4):
        x, y, heading and curvature (1/m)."""
        n = max(1, math.ceil(self.length / step))
        s = np.linspace(0.0, self.length, n, endpoint=False)
        x0, y0, psi0 = self.start
        if self.turn == 0:
            return np.stack(
                [x0 + s * math.cos(psi0), y0 + s * math.sin(psi0), np.full(n, psi0), np.zeros(n)],
                axis=1,
            )
        k = self.turn / self.radius
        psi = psi0 + k * s
        x = x0 + (np.sin(psi) - math.sin(psi0)) / k
        y = y0 - (np.cos(psi) - math.cos(psi0)) / k
        return np.stack([x, y, psi, np.full(n, k)], axis=1)

    def end(self) -> Pose:
        """The pose at the end of the piece."""
        x0, y0, psi0 = self.start
        if self.turn == 0:
            return (
                x0 + self.length * math.cos(psi0),
                y0 + self.length * math.sin(psi0),
                psi0,
            )
        k = self.turn / self.radius
        psi = psi0 + k * self.length
        return (
            x0 + (math.sin(psi) - math.sin(psi0)) / k,
            y0 - (math.cos(psi) - math.cos(psi0)) / k,
            psi,
        )


def csc_words(start: Pose, goal: Pose, radii: dict[int, float]) -> list[list[Piece]]:
    """Every arc-straight-arc path from ``start`` to ``goal``.

    Parameters
    ----------
    start, goal : (x, y, heading)
        m, m, rad.
    radii : dict
        Turning radius (m) for +1 (left) and -1 (right); a direction left out (or ``inf``)
        is not used.

    Returns
    -------
    list of list of Piece
        One three-piece path per feasible word.
    """
    out = []
    for s1 in (1, -1):
        for s2 in (1, -1):
            r1, r2 = radii.get(s1, math.inf), radii.get(s2, math.inf)
            if not (math.isfinite(r1) and math.isfinite(r2)):
                continue
            word = _csc(start, goal, s1, r1, s2, r2)
            if word is not None:
                out.append(word)
    return out


def _csc(start: Pose, goal: Pose, s1: int, r1: float, s2: int, r2: float) -> list[Piece] | None:
    x0, y0, psi0 = start
    x1, y1, psi1 = goal
    c1 = (x0 - s1 * r1 * math.sin(psi0), y0 + s1 * r1 * math.cos(psi0))
    c2 = (x1 - s2 * r2 * math.sin(psi1), y1 + s2 * r2 * math.cos(psi1))
    dx, dy = c2[0] - c1[0], c2[1] - c1[1]
    d = math.hypot(dx, dy)
    # the tangent of heading phi leaves circle 1 and meets circle 2 when
    # d sin(theta_D - phi) = s2 r2 - s1 r1, with a straight of length d cos(theta_D - phi) >= 0
    k = s2 * r2 - s1 * r1
    if d == 0.0 and k == 0.0:
        # one circle, turned the same way: the goal is on the start's circle, reached by
        # the first arc alone (a zero straight leaving in the goal's heading)
        phi, straight = psi1, 0.0
    elif d < abs(k) or d == 0.0:
        return None
    else:
        phi = math.atan2(dy, dx) - math.asin(k / d)
        straight = d * math.cos(math.asin(k / d))
    a1 = (s1 * (phi - psi0)) % TWO_PI
    a2 = (s2 * (psi1 - phi)) % TWO_PI
    first = Piece(start, s1, r1, r1 * a1)
    middle = Piece(first.end(), 0, math.inf, straight)
    last = Piece(middle.end(), s2, r2, r2 * a2)
    return [first, middle, last]


@dataclass(frozen=True)
class Path:
    """A planned path sampled every ``step`` m: ``poses`` shape (m, 4) (x, y, heading,
    curvature), ``arclength`` shape (m,), and the sample index where each leg ends."""

    poses: FloatArray
    arclength: FloatArray
    leg_ends: tuple[int, ...]
    pieces: tuple[Piece, ...]

    @property
    def length(self) -> float:
        """Total length, m."""
        return float(self.arclength[-1])


def plan_legs(
    poses: Sequence[Pose],
    radii_options: Sequence[dict[int, float]],
    inside: Callable[[FloatArray], bool],
    cost: Callable[[list[Piece]], float],
    step: float,
) -> Path | int:
    """The quickest path through ``poses`` in order that stays ``inside`` the field.

    Parameters
    ----------
    poses : sequence of (x, y, heading)
        The start pose, then one pose per way point.
    radii_options : sequence of dict
        Turning radii to try in order (see :func:`csc_words`), e.g. the preferred radius
        first and tighter ones after it.
    inside : callable
        ``inside(xy)``, ``xy`` shape (m, 2): whether every point lies in the field.
    cost : callable
        Time (or any cost) of a path.
    step : float
        Sampling step, m.

    Returns
    -------
    Path, or int
        The path, or the index (1-based, into ``poses``) of the first way point that no
        path reaches inside the field.
    """
    pieces: list[Piece] = []
    chunks: list[FloatArray] = []
    ends: list[int] = []
    count = 0
    for i in range(1, len(poses)):
        best: tuple[float, list[Piece], FloatArray] | None = None
        for radii in radii_options:
            for word in csc_words(poses[i - 1], poses[i], radii):
                samples = np.concatenate([p.sample(step) for p in word if p.length > 0])
                if inside(samples[:, :2]) and (best is None or cost(word) < best[0]):
                    best = (cost(word), word, samples)
            if best is not None:
                break
        if best is None:
            return i
        pieces.extend(best[1])
        chunks.append(best[2])
        count += best[2].shape[0]
        ends.append(count)
    last = np.array([[*poses[-1], 0.0]])
    table = np.concatenate([*chunks, last])
    steps = np.hypot(np.diff(table[:, 0]), np.diff(table[:, 1]))
    return Path(table, np.concatenate([[0.0], np.cumsum(steps)]), tuple(ends), tuple(pieces))
