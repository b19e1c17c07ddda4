"""The whole micro-agent: thermal network, two walkers, pose; simulate, sweep, crossover.

Composition (thesis fig. 7.24): the laser drive heats the lumped sections of the agent
(:mod:`premo.microagent.optics`, :mod:`premo.microagent.thermal`); the temperature of the
left and right beam sets drives the left and right chevron actuators
(:mod:`premo.microagent.chevron`); each actuator walks its own side of the agent by stick-slip
(:mod:`premo.microagent.walker`).

Planar motion. The two sides are two walkers that share the dimple load equally; the agent
moves like a differential-drive (nonholonomic) vehicle whose left and right "wheels" are the
mid-points ``c = (x_dimple + x_foot) / 2`` of the two walkers: forward advance
``(c_L + c_R) / 2`` and heading ``psi = (c_R - c_L) / track`` (counter-clockwise positive, so
a faster right side turns the agent left). The drive torque of eq. (7.21),
``(F_L - F_R) cos(beta) (L_leg + W_shuttle / 2)``, is reported with the forces.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq, minimize_scalar

from premo.errors import PremoError
from premo.microagent import rotation
from premo.microagent.agentmodel import AgentModel
from premo.microagent.assembly import SIDE_NAMES, build_network, build_walkers
from premo.microagent.results import PARAMS, Simulation, Sweep, Trajectory
from premo.microagent.rotation import pose_from_tracks
from premo.microagent.thermal import ThermalNetwork
from premo.microagent.walker import (
    Walker,
    WalkState,
    WalkTrace,
    walk_dynamic,
    walk_quasi_static,
)

FloatArray = NDArray[np.float64]
MODELS = ("quasi-static", "dynamic")

__all__ = [
    "MODELS",
    "Agent",
    "Simulation",
    "Sweep",
    "TemperatureLimitWarning",
    "Trajectory",
    "build_network",
    "build_walkers",
    "crossover_frequency",
    "differential_drive",
    "drive_with",
    "peak_frequency",
    "pose_from_tracks",
    "sweep",
    "trajectories",
]


class TemperatureLimitWarning(UserWarning):
    """A section exceeds the agent's maximum allowed temperature."""


@dataclass
class _Record:
    """What :meth:`Agent.simulate` collects phase by phase (left and right per side)."""

    times: list[FloatArray] = field(default_factory=list)
    temps: list[FloatArray] = field(default_factory=list)
    lasers: list[FloatArray] = field(default_factory=list)
    dimple: tuple[list[FloatArray], list[FloatArray]] = field(default_factory=lambda: ([], []))
    foot: tuple[list[FloatArray], list[FloatArray]] = field(default_factory=lambda: ([], []))
    contacts: tuple[list[NDArray[np.int_]], list[NDArray[np.int_]]] = field(
        default_factory=lambda: ([], [])
    )
    events: list[tuple[float, str, str]] = field(default_factory=list)

    def add(self, k: int, trace: WalkTrace) -> None:
        """The trace of side ``k`` through one phase."""
        self.dimple[k].append(trace.dimple)
        self.foot[k].append(trace.foot)
        self.contacts[k].append(trace.contacts)
        self.events.extend((t, SIDE_NAMES[k], what) for t, what in trace.events)

    def mirror_phase(self, t0: float) -> None:
        """The right side walks as the left did in the phase that began at ``t0``."""
        self.dimple[1].append(self.dimple[0][-1])
        self.foot[1].append(self.foot[0][-1])
        self.contacts[1].append(self.contacts[0][-1])
        self.events.extend(
            (t, "right", what) for t, side, what in list(self.events) if side == "left" and t >= t0
        )


@dataclass
class Agent:
    """A ready-to-simulate agent built from an :class:`AgentModel`."""

    model: AgentModel
    network: ThermalNetwork = field(init=False)
    walkers: tuple[Walker, Walker] = field(init=False)
    beam_indices: tuple[int, int] = field(init=False)
    mirror_symmetric: bool = field(init=False)

    def __post_init__(self) -> None:
        self.network = build_network(self.model)
        self.walkers = build_walkers(self.model)
        # a mirror-symmetric agent's right side is its left side: computing it once makes the
        # turning rate exactly zero instead of zero up to the rounding of the modal solution
        self.mirror_symmetric = (
            self.model.mirror_pairs() is not None and self.walkers[0] == self.walkers[1]
        )
        self.beam_indices = (
            self.model.index(self.model.actuator_left),
            self.model.index(self.model.actuator_right),
        )

    def with_drive(
        self,
        irradiance: float | None = None,
        frequency: float | None = None,
        duty: float | None = None,
    ) -> Agent:
        """A copy with other drive values (SI)."""
        return Agent(self.model.with_drive(irradiance, frequency, duty))

    # ------------------------------------------------------------------ time series
    def simulate(
        self,
        duration: float,
        model: str = "quasi-static",
        start: str = "ambient",
        samples_per_phase: int = 16,
        steady: bool = True,
    ) -> Simulation:
        """Simulate the drive of the model file for ``duration`` seconds.

        Parameters
        ----------
        duration : float
            s, > 0.
        model : {"quasi-static", "dynamic"}
            The mechanical model (see :mod:`premo.microagent.walker`).
        start : {"ambient", "periodic"}
            Start from the substrate temperature, or from the periodic thermal steady state.
        samples_per_phase : int
            Output samples per laser phase (events are located exactly regardless).
        steady : bool
            Also compute :meth:`steady_velocity` into :attr:`Simulation.steady_state`.

        Warns
        -----
        TemperatureLimitWarning
            When a section exceeds ``max_temperature``.
        """
        if model not in MODELS:
            raise PremoError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
        if not duration > 0:
            raise PremoError(f"duration must be positive, got {duration}")
        drive = self.model.drive
        t_on, t_off = drive.duty * drive.period, (1 - drive.duty) * drive.period
        net = self.network
        theta = (
            np.zeros(net.size)
            if start == "ambient"
            else net.periodic_starts(drive.period, drive.duty)[0]
        )
        states = (WalkState(), WalkState())
        rec = _Record()
        t0, phase = 0.0, 0
        while t0 < duration * (1 - 1e-12):
            u = 1.0 if phase % 2 == 0 else 0.0
            length = min(t_on if u else t_off, duration - t0)
            ts = np.linspace(0.0, length, samples_per_phase, endpoint=False)
            if t0 + length >= duration * (1 - 1e-12):
                ts = np.linspace(0.0, length, samples_per_phase + 1)
            rec.temps.append(self.model.ambient + net.propagate(theta, ts, u))
            rec.times.append(t0 + ts)
            rec.lasers.append(np.full(ts.size, u))
            self._walk_phase(rec, states, model, theta, u, length, t0, ts)
            theta = net.propagate(theta, length, u)
            t0 += length
            phase += 1
        temp_all = self._temperatures(rec)
        _check_temperature(self.model, float(temp_all.max()))
        sim = self._simulation(rec, temp_all, model)
        if steady:
            sim.steady_state = self.steady_velocity(model, check_temperature=False)
        return sim

    def _walk_phase(
        self,
        rec: _Record,
        states: tuple[WalkState, WalkState],
        model: str,
        theta: FloatArray,
        u: float,
        length: float,
        t0: float,
        ts: FloatArray,
    ) -> None:
        """Walk both sides through one laser phase from thermal state ``theta``."""
        for k, (walker, state, j) in enumerate(
            zip(self.walkers, states, self.beam_indices, strict=True)
        ):
            if k == 1 and self.mirror_symmetric:
                rec.mirror_phase(t0)
                continue
            rise, rate = _beam_functions(self.network, theta, u, j)
            if model == "quasi-static":
                trace = walk_quasi_static(walker, state, rise, rate, length, t0, ts)
            else:
                trace = walk_dynamic(walker, state, rise, length, t0, ts)
            rec.add(k, trace)

    def _temperatures(self, rec: _Record) -> FloatArray:
        """The recorded section temperatures (m, n); a mirror-symmetric agent's right
        sections are its left ones."""
        temp_all = np.concatenate(rec.temps)
        if self.mirror_symmetric:
            pairs = self.model.mirror_pairs() or {}
            for s in self.model.sections:
                if s.side == "right":
                    temp_all[:, self.model.index(s.name)] = temp_all[
                        :, self.model.index(pairs[s.name])
                    ]
        return temp_all

    def _simulation(self, rec: _Record, temp_all: FloatArray, mechanics: str) -> Simulation:
        """The time series of a finished record: actuator outputs, drive torque, pose."""
        d_all = np.stack([np.concatenate(d) for d in rec.dimple], axis=1)
        f_all = np.stack([np.concatenate(f) for f in rec.foot], axis=1)
        rises = temp_all[:, list(self.beam_indices)] - self.model.ambient
        defl = np.stack(
            [w.chevron.deflection(rises[:, k]) for k, w in enumerate(self.walkers)], axis=1
        )
        forces = np.stack(
            [
                w.chevron.force(rises[:, k], f_all[:, k] - d_all[:, k])
                for k, w in enumerate(self.walkers)
            ],
            axis=1,
        )
        beta = np.where(forces.mean(axis=1) > 0, self.model.tilt_contracted, self.model.tilt_rest)
        lever = self.model.leg_length + 0.5 * self.model.shuttle_width
        torque = (forces[:, 0] - forces[:, 1]) * np.cos(beta) * lever
        rec.events.sort(key=lambda e: e[0])
        times = np.concatenate(rec.times)
        pose = pose_from_tracks(0.5 * (d_all + f_all), self.model.track)
        if self.model.readings.rotation == "eq7.21":
            psi = rotation.heading(self.model, self.walkers, times, forces)
            pose = rotation.pose_with_heading(0.25 * (d_all + f_all).sum(axis=1), psi)
        return Simulation(
            times=times,
            temperatures=temp_all,
            section_names=tuple(s.name for s in self.model.sections),
            deflections=defl,
            forces=forces,
            torque=torque,
            dimple=d_all,
            foot=f_all,
            pose=pose,
            laser=np.concatenate(rec.lasers),
            contacts=np.stack([np.concatenate(c) for c in rec.contacts], axis=1),
            events=rec.events,
            agent=self.model,
            mechanics=mechanics,
        )

    # ------------------------------------------------------------------ steady state
    def steady_velocity(
        self, model: str = "quasi-static", cycles: int = 3, check_temperature: bool = True
    ) -> tuple[float, float]:
        """Mean forward velocity (m/s) and angular velocity (rad/s) in periodic steady state.

        Starts from the exact periodic thermal state; the mechanical state forgets its
        initial value after one slip each way, so the last of ``cycles`` periods is returned.
        """
        sides = self.side_velocities(model, cycles, check_temperature)
        v, w = differential_drive(sides[0], sides[1], self.model.track)
        if self.model.readings.rotation == "eq7.21":
            # the heading of eq. 7.21 over the last of the periods, from the periodic state
            sim = self.simulate(cycles * self.model.drive.period, model, "periodic", steady=False)
            last = sim.times >= (cycles - 1) * self.model.drive.period * (1 - 1e-12)
            psi = sim.pose[last, 2]
            w = float(psi[-1] - psi[0]) / float(sim.times[last][-1] - sim.times[last][0])
        return v, w

    def side_velocities(
        self, model: str = "quasi-static", cycles: int = 3, check_temperature: bool = True
    ) -> tuple[float, float]:
        """Mean advance speed (m/s) of the left and right walkers in periodic steady state."""
        drive = self.model.drive
        net = self.network
        theta0 = net.periodic_starts(drive.period, drive.duty)[0]
        t_on, t_off = drive.duty * drive.period, (1 - drive.duty) * drive.period
        if check_temperature:
            peak = _periodic_peak(net, theta0, t_on)
            _check_temperature(self.model, self.model.ambient + peak)
        out: list[float] = []
        for walker, j in zip(self.walkers, self.beam_indices, strict=True):
            if out and self.mirror_symmetric:
                out.append(out[0])
                break
            state = WalkState()
            theta = theta0
            marks = []
            for _ in range(cycles):
                marks.append(0.5 * (state.dimple + state.foot))
                for u, length in ((1.0, t_on), (0.0, t_off)):
                    rise, rate = _beam_functions(net, theta, u, j)
                    if model == "quasi-static":
                        walk_quasi_static(walker, state, rise, rate, length)
                    else:
                        walk_dynamic(walker, state, rise, length)
                    theta = net.propagate(theta, length, u)
            marks.append(0.5 * (state.dimple + state.foot))
            out.append((marks[-1] - marks[-2]) / drive.period)
        return out[0], out[1]


def _beam_functions(
    net: ThermalNetwork, theta0: FloatArray, u: float, j: int
) -> tuple[Callable[[FloatArray], FloatArray], Callable[[FloatArray], FloatArray]]:
    # exact rise and rate of one node within a phase, through the modal solution
    base, amp = net.node_phase(theta0, u, j)
    lam = net.rates

    def rise(ts: FloatArray) -> FloatArray:
        return base + np.exp(-np.multiply.outer(np.asarray(ts, dtype=float), lam)) @ amp

    def rate(ts: FloatArray) -> FloatArray:
        return np.exp(-np.multiply.outer(np.asarray(ts, dtype=float), lam)) @ (-lam * amp)

    return rise, rate


def _periodic_peak(net: ThermalNetwork, theta0: FloatArray, t_on: float) -> float:
    ts = np.linspace(0.0, t_on, 9)
    return float(net.propagate(theta0, ts, 1.0).max())


def _check_temperature(model: AgentModel, peak: float) -> None:
    if peak > model.max_temperature:
        warnings.warn(
            f"{model.source}: peak temperature {peak:.0f} K exceeds max_temperature "
            f"{model.max_temperature:.0f} K",
            TemperatureLimitWarning,
            stacklevel=3,
        )


def differential_drive(v_left: float, v_right: float, track: float) -> tuple[float, float]:
    """Forward (m/s) and angular (rad/s, CCW positive) velocity from the two sides' speeds."""
    return 0.5 * (v_left + v_right), (v_right - v_left) / track


# ---------------------------------------------------------------------- sweeps
def drive_with(agent: Agent, param: str, value: float) -> Agent:
    """The agent with one drive parameter set (SI)."""
    if param not in PARAMS:
        raise PremoError(f"sweep parameter must be one of {', '.join(PARAMS)}, got {param!r}")
    return agent.with_drive(**{param: float(value)})


def sweep(
    agent: Agent,
    param: str,
    values: Sequence[float] | FloatArray,
    model: str = "quasi-static",
    progress: Callable[[int], None] | None = None,
) -> Sweep:
    """Periodic-steady-state velocities for each value of ``param``.

    ``progress`` (if given) is called with 1 after each point (for a progress bar). The
    temperature-limit warning is raised at most once per sweep.
    """
    vals = np.asarray(values, dtype=float)
    sides = np.empty((vals.size, 2))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", TemperatureLimitWarning)
        for i, val in enumerate(vals):
            sides[i] = drive_with(agent, param, val).side_velocities(model)
            if progress is not None:
                progress(1)
    hot = [w for w in caught if issubclass(w.category, TemperatureLimitWarning)]
    for w in caught:
        if not issubclass(w.category, TemperatureLimitWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if hot:
        warnings.warn(
            f"{hot[-1].message} (at {len(hot)} of {vals.size} sweep points)",
            TemperatureLimitWarning,
            stacklevel=2,
        )
    fwd = 0.5 * sides.sum(axis=1)
    ang = (sides[:, 1] - sides[:, 0]) / agent.model.track
    if agent.model.readings.rotation == "eq7.21":
        ang = np.array([drive_with(agent, param, v).steady_velocity(model)[1] for v in vals])
    return Sweep(param, vals, fwd, ang, sides)


def peak_frequency(agent: Agent, low: float = 100.0, high: float = 5000.0, num: int = 50) -> float:
    """Frequency (Hz) of the largest forward velocity: a grid bracket refined by Brent."""
    freqs = np.geomspace(low, high, num)
    fwd = sweep(agent, "frequency", freqs).forward_velocity
    i = int(np.argmax(fwd))
    if i in (0, num - 1):
        raise PremoError(f"the forward velocity has no interior peak in [{low}, {high}] Hz")
    res = minimize_scalar(
        lambda lf: -drive_with(agent, "frequency", math.exp(lf)).steady_velocity()[0],
        bounds=(math.log(freqs[i - 1]), math.log(freqs[i + 1])),
        method="bounded",
        options={"xatol": 1e-5},
    )
    return float(math.exp(res.x))


def crossover_frequency(
    agent: Agent, low: float = 200.0, high: float = 5000.0, num: int = 40
) -> float:
    """Frequency (Hz) where the angular velocity changes sign, found with Brent's method.

    A coarse grid brackets the first sign change; :func:`scipy.optimize.brentq` then finds the
    root of ``omega(f)`` to 1e-6 relative. Raises :class:`PremoError` when there is none.
    """
    # at least 25 grid points per decade, so that a wide range does not step over the sign
    # change (the default 200-5000 Hz keeps its 40)
    num = max(num, math.ceil(25 * math.log10(high / low)) + 1)
    freqs = np.geomspace(low, high, num)
    ang = sweep(agent, "frequency", freqs).angular_velocity
    for i in range(num - 1):
        if ang[i] == 0.0 and ang[i + 1] == 0.0:
            continue
        if ang[i] * ang[i + 1] < 0:
            return float(
                brentq(
                    lambda f: drive_with(agent, "frequency", f).steady_velocity()[1],
                    freqs[i],
                    freqs[i + 1],
                    rtol=1e-6,
                )
            )
    why = (
        "a mirror-symmetric design never turns"
        if agent.mirror_symmetric
        else "it keeps one sign over the whole range: try a wider one"
    )
    raise PremoError(f"the angular velocity does not change sign in [{low:g}, {high:g}] Hz ({why})")


def trajectories(
    agent: Agent, frequencies: Sequence[float], duration: float, num: int = 200
) -> list[Trajectory]:
    """Paths on the plane in periodic steady state for each drive frequency (fig. 7.36).

    With constant mean forward and angular velocities ``v, w`` the path is the circular arc
    ``x = v/w sin(w t), y = v/w (1 - cos(w t))`` (a straight line when ``w = 0``).
    """
    out = []
    ts = np.linspace(0.0, duration, num)
    for f in frequencies:
        v, w = drive_with(agent, "frequency", f).steady_velocity()
        psi = w * ts
        arc = v * ts * np.sinc(psi / (2 * np.pi))
        poses = np.stack([arc * np.cos(psi / 2), arc * np.sin(psi / 2), psi], axis=1)
        out.append(Trajectory(float(f), v, w, ts, poses))
    return out
