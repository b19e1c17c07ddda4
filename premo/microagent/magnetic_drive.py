"""Driving the magnetic micro-agent along a path (thesis 7.7.2): stiction, lag, snaps.

The agent's inertia is negligible (about a milligram against millinewtons), so it is
simulated quasi-statically: it sticks while the in-plane magnetic force stays within
static friction of the contact force (weight plus the driver's pull), and once it slides it
moves along the force at the speed where the force beyond kinetic friction balances the
contact's viscous drag. An agent left beyond the tabulated force map cannot be pulled back;
that is an answer ("lost at t = ..."), not an error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from premo.errors import PremoError
from premo.microagent.magnetic import ForceMap

__all__ = ["SPEED_RANGE", "MagneticDrive", "figure8", "largest_speed", "simulate", "timed"]

#: the driver speeds (m/s) between which :func:`largest_speed` searches
SPEED_RANGE = (1e-4, 10.0)


@dataclass
class MagneticDrive:
    """A simulated drive: driver and agent over time, tracking error, snaps, loss.

    ``error`` is the distance from the agent to the nearest frictionless equilibrium of the
    driver's current pose; ``jumps`` lists the snaps between the minima (time, from, to, the
    agent's travel during the snap).
    """

    times: np.ndarray
    driver: np.ndarray
    theta: np.ndarray
    agent: np.ndarray
    error: np.ndarray
    lost_at: float | None
    jumps: list[dict[str, Any]] = field(default_factory=list)

    @property
    def followed(self) -> bool:
        """Whether the agent stayed with the driver to the end."""
        return self.lost_at is None

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: summary figures in SI units, no time series."""
        return {
            "followed": self.followed,
            "lost_at_s": self.lost_at,
            "duration_s": float(self.times[-1]),
            "max_error_m": float(self.error.max()),
            "rms_error_m": float(np.sqrt(np.mean(self.error**2))),
            "jumps": self.jumps,
        }


def figure8(size: float = 10e-3, num: int = 400) -> np.ndarray:
    """A figure-8 (lemniscate of Gerono) ``size`` wide, (num, 2) points from the origin."""
    s = np.linspace(0.0, 2 * math.pi, num)
    return np.column_stack([0.5 * size * np.sin(s), 0.5 * size * np.sin(s) * np.cos(s)])


def timed(points: np.ndarray, speed: float) -> np.ndarray:
    """Times (n,) at which a driver moving at ``speed`` (m/s) passes the ``points``."""
    if not speed > 0.0 or not math.isfinite(speed):
        raise PremoError(f"speed: expected a positive finite speed, got {speed}")
    steps = np.hypot(*np.diff(points, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(steps)]) / speed


def _relax(fmap: ForceMap, rel: np.ndarray, theta: float, sliding: bool, dt: float) -> Any:
    """One quasi-static step of the agent at ``rel`` from the driver: (move, sliding)."""
    s = fmap.setup
    lateral, pressed = fmap.forces(rel[None], theta)
    force = lateral[0]
    normal = max(float(pressed[0]), 0.0)
    size = math.hypot(*force)
    if not sliding and size <= s.friction_static * normal:
        return np.zeros(2), False
    excess = size - s.friction_kinetic * normal
    if excess <= 0.0:
        return np.zeros(2), False
    # capped at twice the driver's largest step: the agent can catch up with a slow driver,
    # and cannot leap over a minimum
    travel = min(excess / s.drag * dt, 0.1 * max(s.agent_side, fmap.cell))
    return travel * force / size, True


def _nearest(minima: np.ndarray, rel: np.ndarray, theta: float) -> tuple[int, float]:
    if not len(minima):  # nothing holds the agent: its distance from the driver's axis
        return 0, float(math.hypot(*rel))
    c, s = math.cos(theta), math.sin(theta)
    world = minima @ np.array([[c, s], [-s, c]])
    d = np.hypot(*(world - rel).T)
    return int(np.argmin(d)), float(d.min())


def simulate(
    fmap: ForceMap, times: np.ndarray, driver: np.ndarray, theta: np.ndarray | None = None
) -> MagneticDrive:
    """Drive the agent: the driver at ``driver`` (n, 2) with turn ``theta`` at ``times``.

    The agent starts at rest in the driver's first minimum (on the driver's axis where
    there is none: then nothing holds it, and it is lost once the driver leaves). Each
    interval between samples is cut into steps over which the driver moves at most a
    twentieth of the agent's side, or of the force map's cell where that is larger (the
    force changes on the cell's scale, so a smaller agent needs no finer steps).
    """
    theta = np.zeros(len(times)) if theta is None else np.asarray(theta, dtype=float)
    minima = fmap.minima
    side = max(fmap.setup.agent_side, fmap.cell)
    start = minima[0] if len(minima) else np.zeros(2)
    agent = driver[0] + _world(start, float(theta[0]))
    sliding = False
    which = 0
    out_agent, out_error, jumps = [agent.copy()], [0.0], []
    lost: float | None = None
    jump_from = agent.copy()
    for k in range(1, len(times)):
        move = math.hypot(*(driver[k] - driver[k - 1]))
        turn = abs(theta[k] - theta[k - 1]) * fmap.setup.driver_diameter / 2
        sub = max(1, math.ceil(max(move, turn) / (side / 20)))
        dt = (times[k] - times[k - 1]) / sub
        for j in range(1, sub + 1):
            w = j / sub
            d = driver[k - 1] + w * (driver[k] - driver[k - 1])
            th = float(theta[k - 1] + w * (theta[k] - theta[k - 1]))
            step, sliding = _relax(fmap, agent - d, th, sliding, dt)
            agent = agent + step
        rel = agent - driver[k]
        if lost is None and np.abs(rel).max() > 0.95 * fmap.half_width:
            lost = float(times[k])
        near, error = _nearest(minima, rel, float(theta[k]))
        if near != which and error < side / 4:
            jumps.append(
                {
                    "t_s": float(times[k]),
                    "from": which,
                    "to": near,
                    "travel_m": float(math.hypot(*(agent - jump_from))),
                }
            )
            which = near
        if error < side / 4:
            jump_from = agent.copy()
        out_agent.append(agent.copy())
        out_error.append(error)
    return MagneticDrive(
        times, driver, theta, np.array(out_agent), np.array(out_error), lost, jumps
    )


def _world(p: np.ndarray, theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])


def largest_speed(
    fmap: ForceMap,
    points: np.ndarray,
    theta: np.ndarray | None = None,
    low: float = SPEED_RANGE[0],
    high: float = SPEED_RANGE[1],
    rounds: int = 14,
) -> float | None:
    """The largest driver speed (m/s) at which the agent follows ``points`` to the end.

    Bisection on a log scale between ``low`` and ``high``; ``None`` when it is lost even at
    ``low``, ``high`` when it follows even there.
    """

    def follows(speed: float) -> bool:
        return simulate(fmap, timed(points, speed), points, theta).followed

    if not follows(low):
        return None
    if follows(high):
        return high
    for _ in range(rounds):
        mid = math.sqrt(low * high)
        low, high = (mid, high) if follows(mid) else (low, mid)
    return low
