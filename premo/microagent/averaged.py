"""Averaged (v, omega) model of a laser-driven agent, fast enough for feedback control.

Over many laser periods the agent moves like a differential-drive vehicle whose forward
speed ``v`` and turn rate ``omega`` depend on the drive (pulse frequency, duty, irradiance)
only. :class:`AveragedModel` tabulates the periodic-steady-state velocities of
:meth:`premo.microagent.agent.Agent.side_velocities` on a grid of drives (one quasi-static
frequency sweep per duty and irradiance) and interpolates them with
:class:`scipy.interpolate.RegularGridInterpolator`, linearly in ``(log f, duty,
irradiance)``. After a change of drive the velocities relax to the new values as a first
order lag whose time constant is the slowest modal time constant of the agent's thermal
network: the mean stroke of a walker follows its beam temperature, and the slowest mode is
the last to settle.

:func:`accuracy` compares the model with the full quasi-static time series of
:meth:`~premo.microagent.agent.Agent.simulate` after a step from rest (laser off, ambient
temperature) to a drive: mean forward velocity and heading after ``periods`` laser periods.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import RegularGridInterpolator

from premo.errors import PremoError
from premo.microagent.agent import Agent, TemperatureLimitWarning, sweep
from premo.microagent.results import IRRADIANCE_SCALE

FloatArray = NDArray[np.float64]

__all__ = ["AccuracyPoint", "AveragedModel", "accuracy", "default_grid"]


def default_grid(agent: Agent) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The drives tabulated by default: frequency, duty and irradiance axes (SI).

    28 frequencies from 100 Hz to 10 kHz (geometric), duties 0.5 and 0.7 (a duty d and
    1 - d drive the agent nearly alike), and the irradiances 0.75, 1, 1.5 and 2 times the
    agent file's.
    """
    irradiance = agent.model.drive.irradiance
    return (
        np.geomspace(100.0, 10_000.0, 28),
        np.array([0.5, 0.7]),
        irradiance * np.array([0.75, 1.0, 1.5, 2.0]),
    )


@dataclass(frozen=True)
class AveragedModel:
    """Interpolated periodic-steady-state velocities over a grid of drives.

    Attributes
    ----------
    frequencies, duties, irradiances : ndarray, shapes (nf,), (nd,), (ng,)
        The grid axes: Hz (ascending, > 0), fractions in (0, 1), W/m^2.
    forward, angular : ndarray, shape (nf, nd, ng)
        Steady forward velocity (m/s) and turn rate (rad/s, counter-clockwise positive).
    time_constant : float
        Lag of the velocities after a change of drive, s.
    name : str
        The agent's name.
    """

    frequencies: FloatArray
    duties: FloatArray
    irradiances: FloatArray
    forward: FloatArray
    angular: FloatArray
    time_constant: float
    name: str = ""

    @classmethod
    def build(
        cls,
        agent: Agent,
        grid: tuple[ArrayLike, ArrayLike, ArrayLike] | None = None,
        progress: Callable[[int], None] | None = None,
        refine: int = 2,
    ) -> AveragedModel:
        """Tabulate ``agent`` on ``grid`` (default :func:`default_grid`).

        Where the agent stops walking between two frequency nodes (at any duty and
        irradiance) ``refine`` more frequencies are tabulated inside that interval: the
        tightest turns lie there, one side walking on after the other has stopped, and a
        straight line between the nodes would cut that corner. ``progress`` (if given) is
        called with the number of drives just computed. A temperature-limit warning is
        raised once, naming the hottest grid drive.
        """
        axes = default_grid(agent) if grid is None else grid
        freqs, duties, levels = (np.asarray(a, dtype=float) for a in axes)
        _check_axes(freqs, duties, levels)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", TemperatureLimitWarning)
            fwd, ang = _sweeps(agent, freqs, duties, levels, progress)
            extra = _cutoff_nodes(freqs, fwd, refine)
            if extra.size:
                more = _sweeps(agent, extra, duties, levels, progress)
                freqs = np.concatenate([freqs, extra])
                order = np.argsort(freqs)
                freqs = freqs[order]
                fwd = np.concatenate([fwd, more[0]])[order]
                ang = np.concatenate([ang, more[1]])[order]
        for w in caught[-1:]:
            warnings.warn(f"averaged model: {w.message}", w.category, stacklevel=2)
        tau = float(np.max(agent.network.time_constants))
        return cls(freqs, duties, levels, fwd, ang, tau, agent.model.name)

    def velocities(
        self, frequency: ArrayLike, duty: ArrayLike, irradiance: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Interpolated steady forward velocity (m/s) and turn rate (rad/s).

        Parameters
        ----------
        frequency, duty, irradiance : array_like, broadcastable to one shape S
            The drives (Hz, fraction, W/m^2), inside the grid.

        Returns
        -------
        (ndarray, ndarray), each of shape S
        """
        f, d, g = np.broadcast_arrays(
            np.asarray(frequency, dtype=float),
            np.asarray(duty, dtype=float),
            np.asarray(irradiance, dtype=float),
        )
        if np.any(f <= 0):
            raise PremoError("averaged model: frequencies must be positive")
        points = np.stack([np.log(f), d, g], axis=-1)
        lo, hi = self._bounds()
        if np.any(points < lo - 1e-12) or np.any(points > hi + 1e-12):
            raise PremoError(
                "averaged model: drive outside the tabulated grid "
                f"({self.frequencies[0]:g}-{self.frequencies[-1]:g} Hz, duty "
                f"{self.duties[0]:g}-{self.duties[-1]:g}, "
                f"{self.irradiances[0] * IRRADIANCE_SCALE:g}-"
                f"{self.irradiances[-1] * IRRADIANCE_SCALE:g} W/mm^2)"
            )
        points = np.clip(points, lo, hi)
        values = self._interpolator()(points.reshape(-1, 3))
        return values[:, 0].reshape(f.shape), values[:, 1].reshape(f.shape)

    def _bounds(self) -> tuple[FloatArray, FloatArray]:
        lo = np.array([math.log(self.frequencies[0]), self.duties[0], self.irradiances[0]])
        hi = np.array([math.log(self.frequencies[-1]), self.duties[-1], self.irradiances[-1]])
        return lo, hi

    def _interpolator(self) -> RegularGridInterpolator:
        cached: RegularGridInterpolator | None = self.__dict__.get("_rgi")
        if cached is None:
            axes = [np.log(self.frequencies), self.duties, self.irradiances]
            # an axis of one value (a fixed duty or irradiance) is held constant: the
            # interpolator needs two nodes, so the value is repeated a hair away
            axes = [a if a.size > 1 else np.array([a[0], a[0] + 1e-9]) for a in axes]
            values = np.stack([self.forward, self.angular], axis=-1)
            for axis in range(3):
                if values.shape[axis] == 1:
                    values = np.repeat(values, 2, axis=axis)
            cached = RegularGridInterpolator(tuple(axes), values, method="linear")
            object.__setattr__(self, "_rgi", cached)
        return cached

    def step_response(self, v: float, omega: float, duration: float) -> tuple[float, float]:
        """Mean forward velocity (m/s) and heading (rad) ``duration`` s after a step from rest
        to steady velocities ``(v, omega)`` through the first-order lag."""
        tau = self.time_constant
        settled = duration - tau * -math.expm1(-duration / tau)
        return v * settled / duration, omega * settled

    def to_dict(self) -> dict[str, Any]:
        """The grid and its time constant (frequencies in Hz, irradiance in W/mm^2)."""
        return {
            "frequencies": self.frequencies.tolist(),
            "duties": self.duties.tolist(),
            "irradiances": (self.irradiances * IRRADIANCE_SCALE).tolist(),
            "irradiance_unit": "W/mm^2",
            "time_constant": self.time_constant,
            "time_unit": "s",
        }


def _sweeps(
    agent: Agent,
    freqs: FloatArray,
    duties: FloatArray,
    levels: FloatArray,
    progress: Callable[[int], None] | None,
) -> tuple[FloatArray, FloatArray]:
    """Steady velocities (m/s, rad/s), each of shape (nf, nd, ng), by frequency sweeps."""
    fwd = np.empty((freqs.size, duties.size, levels.size))
    ang = np.empty_like(fwd)
    for j, duty in enumerate(duties):
        for k, level in enumerate(levels):
            result = sweep(agent.with_drive(irradiance=level, duty=duty), "frequency", freqs)
            fwd[:, j, k] = result.forward_velocity
            ang[:, j, k] = result.angular_velocity
            if progress is not None:
                progress(freqs.size)
    return fwd, ang


def _cutoff_nodes(freqs: FloatArray, fwd: FloatArray, refine: int) -> FloatArray:
    """``refine`` frequencies (geometric) inside each interval where some drive stops."""
    moving = fwd > 0.0
    stops = np.any(moving[:-1] != moving[1:], axis=(1, 2))
    cells = np.flatnonzero(stops)
    if refine < 1 or cells.size == 0:
        return np.zeros(0)
    inner = np.arange(1, refine + 1) / (refine + 1)
    lo, hi = np.log(freqs[cells]), np.log(freqs[cells + 1])
    return np.exp(lo[:, None] + (hi - lo)[:, None] * inner).ravel()


def _check_axes(freqs: FloatArray, duties: FloatArray, levels: FloatArray) -> None:
    for name, axis in (("frequency", freqs), ("duty", duties), ("irradiance", levels)):
        if axis.ndim != 1 or axis.size == 0 or not np.all(np.isfinite(axis)):
            raise PremoError(f"averaged model: the {name} axis must be finite values")
        if np.any(np.diff(axis) <= 0):
            raise PremoError(f"averaged model: the {name} axis must be strictly ascending")
    if freqs[0] <= 0 or levels[0] <= 0:
        raise PremoError("averaged model: frequencies and irradiances must be positive")
    if duties[0] <= 0 or duties[-1] >= 1:
        raise PremoError("averaged model: duty cycles must lie in (0, 1)")


@dataclass(frozen=True)
class AccuracyPoint:
    """The averaged model against the full quasi-static time series at one drive.

    Velocities in m/s, headings in rad, the drive in SI. Two windows of ``periods`` laser
    periods each: ``step`` from rest (laser off, ambient temperature) to the drive, and
    ``settled``, the next ``periods`` periods. Each pair is (full time series, averaged
    model): the mean forward velocity over the window and the heading change across it.
    """

    frequency: float
    duty: float
    irradiance: float
    periods: int
    step_velocity: tuple[float, float]
    step_heading: tuple[float, float]
    settled_velocity: tuple[float, float]
    settled_heading: tuple[float, float]

    def errors(self) -> dict[str, float]:
        """Relative error of the averaged model in each of the four values (0 when both
        are 0)."""
        return {
            name: _relative(pair[1], pair[0])
            for name, pair in (
                ("step_velocity", self.step_velocity),
                ("step_heading", self.step_heading),
                ("settled_velocity", self.settled_velocity),
                ("settled_heading", self.settled_heading),
            )
        }

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the drive (Hz, fraction, W/mm^2), the values (full, averaged) and the
        relative errors."""
        return {
            "frequency": self.frequency,
            "duty": self.duty,
            "irradiance": self.irradiance * IRRADIANCE_SCALE,
            "periods": self.periods,
            "step_velocity": list(self.step_velocity),
            "step_heading": list(self.step_heading),
            "settled_velocity": list(self.settled_velocity),
            "settled_heading": list(self.settled_heading),
            "errors": self.errors(),
        }


def _relative(approx: float, exact: float) -> float:
    if exact == 0.0:
        return 0.0 if approx == 0.0 else math.inf
    return abs(approx - exact) / abs(exact)


def accuracy(
    agent: Agent,
    model: AveragedModel,
    drives: Sequence[tuple[float, float, float]],
    periods: int = 20,
    exact: bool = False,
) -> list[AccuracyPoint]:
    """The averaged model against :meth:`Agent.simulate` (quasi-static, from ambient).

    Parameters
    ----------
    agent : Agent
        The agent ``model`` was built from.
    model : AveragedModel
    drives : sequence of (frequency, duty, irradiance)
        SI drives inside the grid (off its nodes, to include the interpolation error).
    periods : int
        Laser periods of each window, >= 1.
    exact : bool
        Take the steady velocities from the agent's periodic steady state, as the drive
        table of :mod:`premo.microagent.control` does, instead of the interpolation.
    """
    if periods < 1:
        raise PremoError(f"accuracy: expected at least one period, got {periods}")
    out = []
    for f, d, g in drives:
        driven = agent.with_drive(irradiance=g, frequency=f, duty=d)
        window = periods / f
        sim = driven.simulate(2 * window)
        if exact:
            v, w = driven.steady_velocity()
        else:
            vi, wi = model.velocities(f, d, g)
            v, w = float(vi), float(wi)
        # the sample at the end of the first window: phases start on the period grid
        k = int(np.argmin(np.abs(sim.times - window)))
        advance = 0.5 * (sim.dimple + sim.foot).mean(axis=1)
        heading = sim.pose[:, 2]
        v_step, psi_step = model.step_response(v, w, window)
        out.append(
            AccuracyPoint(
                f,
                d,
                g,
                periods,
                (float(advance[k] / sim.times[k]), v_step),
                (float(heading[k]), psi_step),
                (float((advance[-1] - advance[k]) / (sim.times[-1] - sim.times[k])), v),
                (float(heading[-1] - heading[k]), w * window),
            )
        )
    return out
