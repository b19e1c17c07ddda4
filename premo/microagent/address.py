"""Several agents under one beam: addressing by pulse frequency (thesis 7.5.5).

One laser spot covering several agents drives them all with the same pulse train, but
each responds to the pulse frequency differently (its thermal time constants and slip
thresholds set where it walks fastest and where it stops). :func:`address` tabulates the
agents' steady forward velocities over frequency at the beam's duty and irradiance, finds
for each agent the frequency that moves it fastest while every other agent moves at most
``fraction`` of its speed (selectivity), and plans a time-multiplexed sequence of
frequencies that advances every agent by its goal distance: the dwell times ``t >= 0``
that solve ``A t = d``, ``A[i, j]`` being agent i's speed at the sequence's frequency j,
by non-negative least squares (:func:`scipy.optimize.nnls`). Besides each agent's best
frequency the sequence may use the frequency that serves all agents at once best (the one
of the largest slowest-agent-relative-to-goal speed).

The goal is a distance along each agent's own path: one beam cannot steer the agents'
headings apart, so the plan reports the pose each agent ends at (from its turn rates).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from premo.errors import PremoError
from premo.microagent.agent import Agent, sweep

FloatArray = NDArray[np.float64]

__all__ = ["Addressing", "address"]

#: a goal counts as reached within this share of its distance
TOLERANCE = 1e-6


@dataclass
class Addressing:
    """Frequency responses, selectivity and a time-multiplexed plan (SI).

    Attributes
    ----------
    names : tuple of str, length k
    frequencies : ndarray, shape (m,), Hz
    forward, angular : ndarray, shape (k, m): m/s, rad/s
    fraction : float
        The largest speed of the other agents, as a share of the addressed one's.
    best : ndarray of int, shape (k,)
        Index into ``frequencies`` of each agent's best frequency.
    selective : ndarray of bool, shape (k,)
        Whether at its best frequency every other agent stays within ``fraction``.
    goals : ndarray, shape (k,), m
    steps : list of (float, float)
        The plan: (frequency in Hz, dwell in s), in order.
    advance : ndarray, shape (k,), m
        How far each agent moves along the plan.
    final_poses : ndarray, shape (k, 3)
        Each agent's pose at the end of the plan from the origin heading along x.
    """

    names: tuple[str, ...]
    frequencies: FloatArray
    forward: FloatArray
    angular: FloatArray
    fraction: float
    best: NDArray[np.int_]
    selective: NDArray[np.bool_]
    goals: FloatArray
    steps: list[tuple[float, float]]
    advance: FloatArray
    final_poses: FloatArray

    @property
    def reached(self) -> NDArray[np.bool_]:
        """Whether each agent's advance equals its goal (within :data:`TOLERANCE`)."""
        return np.asarray(np.abs(self.advance - self.goals) <= TOLERANCE * self.goals)

    def others(self, i: int) -> FloatArray:
        """Every agent's speed at agent ``i``'s best frequency as a share of agent i's."""
        column = self.forward[:, self.best[i]]
        return column / column[i] if column[i] > 0 else np.full(column.shape, math.inf)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo agent address``."""
        table = []
        for i, name in enumerate(self.names):
            share = self.others(i)
            table.append(
                {
                    "agent": name,
                    "best_frequency": float(self.frequencies[self.best[i]]),
                    "speed": float(self.forward[i, self.best[i]]),
                    "others": {n: float(share[j]) for j, n in enumerate(self.names) if j != i},
                    "selective": bool(self.selective[i]),
                }
            )
        return {
            "agents": list(self.names),
            "fraction": self.fraction,
            "selectivity": table,
            "plan": {
                "steps": [{"frequency": f, "duration": t} for f, t in self.steps],
                "total_time": float(sum(t for _, t in self.steps)),
                "goal": {n: float(g) for n, g in zip(self.names, self.goals, strict=True)},
                "advance": {n: float(a) for n, a in zip(self.names, self.advance, strict=True)},
                "reached": {n: bool(r) for n, r in zip(self.names, self.reached, strict=True)},
                "final_pose": {
                    n: {"x": float(p[0]), "y": float(p[1]), "heading": float(p[2])}
                    for n, p in zip(self.names, self.final_poses, strict=True)
                },
            },
            "units": {
                "frequency": "Hz",
                "speed": "m/s",
                "others": "share of the addressed agent's speed",
                "duration": "s",
                "length": "m",
                "heading": "rad",
            },
        }


def _best(forward: FloatArray, fraction: float) -> tuple[NDArray[np.int_], NDArray[np.bool_]]:
    """Each agent's best column and whether it is selective there."""
    k = forward.shape[0]
    best = np.zeros(k, dtype=int)
    selective = np.zeros(k, dtype=bool)
    for i in range(k):
        others = np.delete(forward, i, axis=0).max(axis=0)
        own = forward[i]
        ok = (own > 0) & (others <= fraction * own)
        if np.any(ok):
            best[i] = int(np.argmax(np.where(ok, own, -np.inf)))
            selective[i] = True
        else:
            ratio = np.where(own > 0, own / np.maximum(others, 1e-300), 0.0)
            best[i] = int(np.argmax(ratio))
    return best, selective


def _unique(names: list[str]) -> tuple[str, ...]:
    """The agents' names, a repeated one numbered (``name (2)``) so the report's keys differ."""
    out: list[str] = []
    for name in names:
        label, n = name, 1
        while label in out:
            n += 1
            label = f"{name} ({n})"
        out.append(label)
    return tuple(out)


def _pose(steps: list[tuple[int, float]], forward: FloatArray, angular: FloatArray) -> FloatArray:
    """Pose after dwelling ``t`` at each column: a circular arc per step."""
    x = y = psi = 0.0
    for j, t in steps:
        ds, dpsi = forward[j] * t, angular[j] * t
        chord = ds * (math.sin(dpsi / 2) / (dpsi / 2) if dpsi != 0.0 else 1.0)
        x += chord * math.cos(psi + dpsi / 2)
        y += chord * math.sin(psi + dpsi / 2)
        psi += dpsi
    return np.array([x, y, psi])


def address(
    agents: Sequence[Agent],
    frequencies: FloatArray,
    goals: Sequence[float],
    fraction: float = 0.2,
) -> Addressing:
    """Selectivity and a time-multiplexed plan for ``agents`` under one beam.

    Parameters
    ----------
    agents : sequence of Agent, length k >= 2
        With the beam's duty and irradiance (the frequency is swept).
    frequencies : ndarray, shape (m,)
        Pulse frequencies to consider, Hz.
    goals : sequence of float, length k
        Distance each agent is to advance, m, > 0.
    fraction : float
        In (0, 1): how fast the other agents may move, as a share of the addressed one.
    """
    if len(agents) < 2:
        raise PremoError("address: expected at least two agents")
    if not 0 < fraction < 1:
        raise PremoError(f"address: expected a speed fraction in (0, 1), got {fraction}")
    goal = np.asarray(goals, dtype=float)
    if goal.shape != (len(agents),) or not np.all(goal > 0):
        raise PremoError("address: expected one positive goal distance per agent")
    results = [sweep(a, "frequency", frequencies) for a in agents]
    forward = np.array([r.forward_velocity for r in results])
    angular = np.array([r.angular_velocity for r in results])
    best, selective = _best(forward, fraction)
    # the frequency that serves everyone at once: the best slowest goal-relative speed
    common = int(np.argmax((forward / goal[:, None]).min(axis=0)))
    columns = sorted({*best.tolist(), common})
    dwell, _ = nnls(forward[:, columns], goal)
    steps = [(j, float(t)) for j, t in zip(columns, dwell, strict=True) if t > 0]
    names = _unique([a.model.name for a in agents])
    return Addressing(
        names=names,
        frequencies=np.asarray(frequencies, dtype=float),
        forward=forward,
        angular=angular,
        fraction=fraction,
        best=best,
        selective=selective,
        goals=goal,
        steps=[(float(frequencies[j]), t) for j, t in steps],
        advance=forward[:, [j for j, _ in steps]] @ np.array([t for _, t in steps])
        if steps
        else np.zeros(len(agents)),
        final_poses=np.array([_pose(steps, forward[i], angular[i]) for i in range(len(agents))]),
    )
