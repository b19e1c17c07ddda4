"""Steering a laser-driven agent from camera frames over its averaged (v, omega) map.

The agent's drive (pulse frequency, duty, irradiance) sets its forward speed and turn rate
together, and it cannot reverse. :class:`DriveTable` turns the averaged model
(:mod:`premo.microagent.averaged`) into the controller's choices: for each path curvature
``kappa = omega / v`` it can follow, the drive that does so fastest. The controller plans a
reference path through the course's gates (:mod:`premo.microagent.plan`, with the
turning radii the table offers each way) and follows it by pure pursuit: at every camera
frame it estimates the pose from the noisy measurement (a fixed-gain observer on dead
reckoning), and asks for the curvature of the arc through a point one look-ahead distance
along the path. The command acts after the camera latency and the laser's switching delay.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from premo.microagent.agent import Agent
from premo.microagent.averaged import AveragedModel

FloatArray = NDArray[np.float64]

__all__ = ["Camera", "DriveTable"]

#: candidate frequencies per tabulated frequency interval when the table is built
_REFINE = 6
#: the planned curvature at most this share of the largest, so the tracker can correct
_HEADROOM = 0.8
#: drives slower than this share of the fastest are not offered (they crawl)
_SLOWEST = 0.02


@dataclass(frozen=True)
class Camera:
    """The feedback loop's timing and noise (SI).

    Attributes
    ----------
    fps : float
        Camera frames per second, > 0.
    pose_noise : float
        Standard deviation of each measured coordinate, m (>= 0). The heading is measured
        from two marks one track apart, so its noise is ``sqrt(2) pose_noise / track``.
    latency : float
        From the exposure to the controller's decision, s (>= 0).
    switching_delay : float
        From the decision to the new laser drive, s (>= 0).
    """

    fps: float = 60.0
    pose_noise: float = 2e-6
    latency: float = 20e-3
    switching_delay: float = 1e-3

    @property
    def period(self) -> float:
        """Time between frames, s."""
        return 1.0 / self.fps

    @property
    def delay(self) -> float:
        """Exposure to new drive, s."""
        return self.latency + self.switching_delay


@dataclass(frozen=True)
class DriveTable:
    """The drives the controller chooses from, by the curvature they follow.

    Attributes
    ----------
    curvature : ndarray, shape (m,)
        ``omega / v`` of each entry, 1/m, ascending (positive turns left).
    forward, angular : ndarray, shape (m,)
        m/s and rad/s of each entry.
    frequency, duty, irradiance : ndarray, shape (m,)
        The drive of each entry (Hz, fraction, W/m^2).
    """

    curvature: FloatArray
    forward: FloatArray
    angular: FloatArray
    frequency: FloatArray
    duty: FloatArray
    irradiance: FloatArray

    @classmethod
    def build(cls, model: AveragedModel, agent: Agent | None = None, bins: int = 150) -> DriveTable:
        """For each of ``bins`` curvature classes the fastest drive of the averaged model.

        Candidates: the model's duties and irradiances, and its frequencies refined
        :data:`_REFINE` times (geometrically); drives slower than :data:`_SLOWEST` of the
        fastest are left out. The classes are even in ``asinh(kappa / 10 m^-1)``, so that
        gentle and tight curvatures are both resolved. With ``agent`` (the agent the model
        was built from) each chosen drive's velocities are recomputed in periodic steady
        state: the tightest turns lie where one side stops walking just before the other,
        a band of frequencies narrower than any grid, where interpolated turn rates are
        off by up to a factor of two.
        """
        f = np.geomspace(
            model.frequencies[0], model.frequencies[-1], _REFINE * (model.frequencies.size - 1) + 1
        )
        grid = np.meshgrid(f, model.duties, model.irradiances, indexing="ij")
        speeds = model.velocities(*grid)
        # between a node where the agent walks and one where it stands still the speed
        # falls to zero along a kink that linear interpolation cuts: no candidates there
        moving = model.forward > 0.0
        cell = np.searchsorted(model.frequencies, f, side="right") - 1
        cell = np.clip(cell, 0, model.frequencies.size - 2)
        ok = (moving[cell] & moving[cell + 1]).ravel()
        v, w, ff, dd, gg = (np.asarray(a, dtype=float).ravel() for a in (*speeds, *grid))
        keep = ok & (v > _SLOWEST * max(float(v.max()), 0.0))
        if not np.any(keep):
            return cls(*(np.zeros(0) for _ in range(6)))
        v, w, ff, dd, gg = (a[keep] for a in (v, w, ff, dd, gg))
        kappa = w / v
        code = np.arcsinh(kappa / 10.0)
        edges = np.linspace(code.min(), code.max() + 1e-12, bins + 1)
        cls_of = np.clip(np.searchsorted(edges, code, side="right") - 1, 0, bins - 1)
        # fastest candidate of each class: sort by (class, -v) and take each class's first
        order = np.lexsort((-v, cls_of))
        first = order[np.concatenate([[True], np.diff(cls_of[order]) != 0])]
        v, w, ff, dd, gg = (a[first] for a in (v, w, ff, dd, gg))
        if agent is not None:
            exact = [
                agent.with_drive(irradiance=g, frequency=f, duty=d).steady_velocity()
                for f, d, g in zip(ff, dd, gg, strict=True)
            ]
            v, w = (np.array(a, dtype=float) for a in zip(*exact, strict=True))
            moves = v > 0.0
            v, w, ff, dd, gg = (a[moves] for a in (v, w, ff, dd, gg))
        kappa = w / v
        order = np.argsort(kappa)
        return cls(kappa[order], v[order], w[order], ff[order], dd[order], gg[order])

    @property
    def size(self) -> int:
        """Number of entries."""
        return int(self.curvature.size)

    def nearest(self, kappa: float) -> int:
        """Index of the entry whose curvature is nearest ``kappa`` (saturating)."""
        values = self._list()
        i = bisect.bisect_left(values, kappa)
        if i == 0:
            return 0
        if i == len(values):
            return len(values) - 1
        return i if values[i] - kappa < kappa - values[i - 1] else i - 1

    def _list(self) -> list[float]:
        cached: list[float] | None = self.__dict__.get("_values")
        if cached is None:
            cached = self.curvature.tolist()
            object.__setattr__(self, "_values", cached)
        return cached

    def speed(self, kappa: float) -> float:
        """Forward speed (m/s) of the entry nearest ``kappa``."""
        return float(self.forward[self.nearest(kappa)])

    def turning_radius(self, turn: int, limit: float) -> float:
        """Planning radius (m) for turning left (+1) or right (-1).

        Among the entries that leave the tracker a quarter more curvature than planned
        (``kappa <= 0.8 kappa_max``), the one with the largest turn rate at most ``limit``
        in radius; when none is that tight, the tightest of them (``inf`` when the agent
        cannot turn that way at all).
        """
        kappa = turn * self.curvature
        if not np.any(kappa > 0):
            return math.inf
        sel = (kappa > 0) & (kappa <= _HEADROOM * kappa.max())
        kappa, rate = kappa[sel], np.abs(self.angular[sel])
        tight = kappa >= 1.0 / limit
        if np.any(tight):
            return float(1.0 / kappa[tight][np.argmax(rate[tight])])
        return float(1.0 / kappa.max())
