"""Results of the agent computations, and their JSON form (``premo agent ... --json``).

The arrays are SI throughout. :meth:`to_dict` gives the report of the command that computes
each result: plain JSON types, units named beside the values, irradiance in W/mm^2 (the unit
the command line reads, :data:`IRRADIANCE_SCALE`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.microagent.agentmodel import AgentModel

FloatArray = NDArray[np.float64]

#: W/mm^2 per W/m^2: irradiance is reported in the unit the command-line options read
IRRADIANCE_SCALE = 1e-6
#: unit of each drive parameter in the arrays (SI)
PARAMS = {"frequency": "Hz", "duty": "", "irradiance": "W/m^2"}
#: unit of each drive parameter in the reports, and the factor from SI to it
REPORTED = {"frequency": ("Hz", 1.0), "duty": ("", 1.0), "irradiance": ("W/mm^2", IRRADIANCE_SCALE)}
#: the codes of :attr:`Simulation.contacts`
CONTACT_STATES = {"0": "both stuck", "1": "foot slips", "2": "dimple slips", "3": "both slip"}
_SERIES_UNITS = {
    **{"time": "s", "temperature": "K", "deflection": "m", "force": "N", "torque": "N m"},
    **{"x": "m", "y": "m", "heading": "rad"},
}

__all__ = ["IRRADIANCE_SCALE", "PARAMS", "REPORTED", "Simulation", "Sweep", "Trajectory"]


@dataclass
class Simulation:
    """Time series of a simulated drive (SI units throughout).

    Attributes
    ----------
    times : ndarray, shape (m,), s
    temperatures : ndarray, shape (m, n), K (absolute)
    section_names : tuple of str, length n
    deflections, forces : ndarray, shape (m, 2), m and N (left, right actuator)
    torque : ndarray, shape (m,), N m (eq. 7.21 drive torque)
    dimple, foot : ndarray, shape (m, 2), m (left, right walker positions)
    pose : ndarray, shape (m, 3): x (m), y (m), heading (rad)
    laser : ndarray, shape (m,), 1 while the laser is on
    contacts : ndarray of int, shape (m, 2)
        Contact state of the left and right walker: 0 both stuck, 1 foot slipping, 2 dimple
        slipping, 3 both (see :class:`premo.microagent.walker.WalkTrace`)
    events : list of (float, str, str): time, side, transition
    agent : AgentModel, optional
        The agent simulated (its name, drive and actuators go into :meth:`to_dict`).
    mechanics : str
        The mechanical model, ``"quasi-static"`` or ``"dynamic"``.
    steady_state : (float, float)
        :meth:`premo.microagent.agent.Agent.steady_velocity` of the same drive and model.
    """

    times: FloatArray
    temperatures: FloatArray
    section_names: tuple[str, ...]
    deflections: FloatArray
    forces: FloatArray
    torque: FloatArray
    dimple: FloatArray
    foot: FloatArray
    pose: FloatArray
    laser: FloatArray
    contacts: NDArray[np.int_] = field(default_factory=lambda: np.zeros((0, 2), dtype=int))
    events: list[tuple[float, str, str]] = field(default_factory=list)
    agent: AgentModel | None = field(default=None, repr=False)
    mechanics: str = "quasi-static"
    #: periodic-steady-state forward (m/s) and angular (rad/s) velocity of the same drive
    steady_state: tuple[float, float] = (float("nan"), float("nan"))

    @property
    def mean_forward_velocity(self) -> float:
        """Mean advance of the two sides over the simulated time, m/s: a time-series
        average that includes the start-up transient (the periodic steady state is
        :meth:`premo.microagent.agent.Agent.steady_velocity`)."""
        return float(0.5 * (self.dimple[-1] + self.foot[-1]).mean() / self.times[-1])

    @property
    def mean_angular_velocity(self) -> float:
        """Heading change over the simulated time, rad/s (start-up transient included)."""
        return float((self.pose[-1, 2] - self.pose[0, 2]) / self.times[-1])

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo agent simulate``: the drive, summary values and the
        time series with their units."""
        if self.agent is None:
            raise ValueError("Simulation.to_dict needs the agent it simulated (agent=...)")
        drive = self.agent.drive
        x, y, psi = self.pose[-1]
        return {
            "agent": self.agent.name,
            "model": self.mechanics,
            "frequency": drive.frequency,
            "duty": drive.duty,
            "irradiance": drive.irradiance * IRRADIANCE_SCALE,
            "irradiance_unit": "W/mm^2",
            "duration": float(self.times[-1]),
            "time_unit": "s",
            "mean_forward_velocity": self.mean_forward_velocity,
            "time_series_average": {
                "forward_velocity": self.mean_forward_velocity,
                "angular_velocity": self.mean_angular_velocity,
                "velocity_unit": "m/s",
                "angular_velocity_unit": "rad/s",
                "over": "the whole run, start-up transient included",
            },
            "periodic_steady_state": {
                "forward_velocity": self.steady_state[0],
                "angular_velocity": self.steady_state[1],
                "velocity_unit": "m/s",
                "angular_velocity_unit": "rad/s",
                "over": "a whole period after two, from the exact periodic thermal state",
            },
            "velocity_unit": "m/s",
            "final_pose": {
                "x": float(x),
                "y": float(y),
                "heading": float(psi),
                "length_unit": "m",
                "angle_unit": "rad",
            },
            "peak_temperature": float(self.temperatures.max()),
            "temperature_unit": "K",
            "events": [[t, side, what] for t, side, what in self.events],
            "series": self._series(self.agent),
        }

    def _series(self, agent: AgentModel) -> dict[str, Any]:
        beams = [self.section_names.index(n) for n in (agent.actuator_left, agent.actuator_right)]
        return {
            "time": self.times.tolist(),
            "laser": self.laser.tolist(),
            "beam_temperature_left": self.temperatures[:, beams[0]].tolist(),
            "beam_temperature_right": self.temperatures[:, beams[1]].tolist(),
            "deflection_left": self.deflections[:, 0].tolist(),
            "deflection_right": self.deflections[:, 1].tolist(),
            "force_left": self.forces[:, 0].tolist(),
            "force_right": self.forces[:, 1].tolist(),
            "torque": self.torque.tolist(),
            "contact_state_left": self.contacts[:, 0].tolist(),
            "contact_state_right": self.contacts[:, 1].tolist(),
            "contact_states": dict(CONTACT_STATES),
            "x": self.pose[:, 0].tolist(),
            "y": self.pose[:, 1].tolist(),
            "heading": self.pose[:, 2].tolist(),
            "units": dict(_SERIES_UNITS),
        }


@dataclass
class Sweep:
    """Steady-state velocities over one drive parameter (SI)."""

    param: str
    values: FloatArray
    forward_velocity: FloatArray
    angular_velocity: FloatArray
    side_velocities: FloatArray  # shape (m, 2)

    @property
    def unit(self) -> str:
        """Unit of :attr:`values`."""
        return PARAMS[self.param]

    @property
    def reported_unit(self) -> str:
        """Unit of :attr:`reported_values` (irradiance in W/mm^2)."""
        return REPORTED[self.param][0]

    @property
    def reported_values(self) -> FloatArray:
        """:attr:`values` in :attr:`reported_unit`."""
        return self.values * REPORTED[self.param][1]

    def to_dict(self) -> dict[str, Any]:
        """The JSON form of ``premo agent sweep``."""
        return {
            "param": self.param,
            "unit": self.reported_unit,
            "values": self.reported_values.tolist(),
            "forward_velocity": self.forward_velocity.tolist(),
            "angular_velocity": self.angular_velocity.tolist(),
            "velocity_unit": "m/s",
            "angular_velocity_unit": "rad/s",
        }


@dataclass
class Trajectory:
    """Steady-state planar path at one drive frequency: ``poses`` shape (m, 3) (m, m, rad)."""

    frequency: float
    forward_velocity: float
    angular_velocity: float
    times: FloatArray
    poses: FloatArray

    def to_dict(self) -> dict[str, Any]:
        """One path of ``premo agent trajectory`` (m, rad and SI velocities)."""
        return {
            "frequency": self.frequency,
            "frequency_unit": "Hz",
            "forward_velocity": self.forward_velocity,
            "angular_velocity": self.angular_velocity,
            "x": self.poses[:, 0].tolist(),
            "y": self.poses[:, 1].tolist(),
            "heading": self.poses[:, 2].tolist(),
        }
