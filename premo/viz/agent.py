"""Figures of the micro-agent simulations (thesis figs. 7.20, 7.30-7.36).

Imported lazily by :mod:`premo.cli.agent` only. Every function returns its
:class:`matplotlib.figure.Figure` and writes it to ``path`` when one is given (format from
the suffix). Each figure states the laser drive it was computed for (the swept quantity
excepted); irradiance is shown in W/mm^2, as the command line reads it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from premo.microagent.agent import Simulation, Sweep, Trajectory
from premo.microagent.agentfile import AgentModel, Drive
from premo.microagent.fit import TauFit, first_order_peaks
from premo.viz.figure import new_figure, save

#: irradiance as shown: W/mm^2 per W/m^2
IRRADIANCE_SCALE = 1e-6

_AXIS = {
    "frequency": ("pulse frequency", "Hz", 1.0),
    "duty": ("duty cycle", "%", 100.0),
    "irradiance": ("irradiance", "W/mm$^2$", IRRADIANCE_SCALE),
}


def drive_text(drive: Drive, name: str = "", skip: Sequence[str] = ()) -> str:
    """``"1000 Hz, duty 0.5, 0.4 W/mm^2"`` (without the quantities in ``skip``), with the
    agent's name when given."""
    parts = []
    if "frequency" not in skip:
        parts.append(f"{drive.frequency:.4g} Hz")
    if "duty" not in skip:
        parts.append(f"duty {drive.duty:.3g}")
    if "irradiance" not in skip:
        parts.append(f"{drive.irradiance * IRRADIANCE_SCALE:.4g} W/mm$^2$")
    text = "laser " + ", ".join(parts)
    return f"{name}: {text}" if name else text


def plot_simulation(sim: Simulation, model: AgentModel, path: str | None = None) -> Figure:
    """Beam temperatures, positions and heading versus time (figs. 7.30, 7.23)."""
    fig = new_figure(7.0, 7.8)
    axes = fig.subplots(3, 1, sharex=True)
    t = sim.times * 1e3
    for name, style in ((model.actuator_left, "-"), (model.actuator_right, "--")):
        j = sim.section_names.index(name)
        axes[0].plot(t, sim.temperatures[:, j] - model.ambient, style, label=name)
    top = axes[0].get_ylim()[1]
    axes[0].fill_between(
        t, 0, sim.laser * top, step="post", color="tab:red", alpha=0.08, label="laser on"
    )
    axes[0].set_ylabel("beam temperature rise [K]")
    axes[0].legend(loc="upper left", fontsize=8)
    for k, side in enumerate(("left", "right")):
        axes[1].plot(t, sim.dimple[:, k] * 1e9, label=f"dimple ({side})")
        axes[1].plot(t, sim.foot[:, k] * 1e9, ":", label=f"foot ({side})")
    axes[1].set_ylabel("position [nm]")
    axes[1].legend(loc="upper left", fontsize=8)
    axes[2].plot(t, sim.forces[:, 0] * 1e9, label="force left")
    axes[2].plot(t, sim.forces[:, 1] * 1e9, "--", label="force right")
    axes[2].set_ylabel("actuator tension [nN]")
    axes[2].set_xlabel("time [ms]")
    axes[2].legend(loc="upper left", fontsize=8)
    fig.suptitle(drive_text(model.drive, model.name), fontsize=10)
    return save(fig, path)


def plot_sweep(
    result: Sweep,
    path: str | None = None,
    drive: Drive | None = None,
    name: str = "",
    peak: tuple[float, float] | None = None,
) -> Figure:
    """Forward and angular velocity versus the swept parameter (figs. 7.31-7.33, 7.35).

    ``drive`` (the fixed part of the laser drive) goes in the title; ``peak`` =
    (value of the swept parameter in SI, forward velocity in m/s) is marked when given.
    """
    label, unit, scale = _AXIS[result.param]
    x = result.values * scale
    fig = new_figure(7.0, 6.2)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(x, result.forward_velocity * 1e6, "o-", ms=3)
    if peak is not None:
        at, speed = peak
        ax1.plot([at * scale], [speed * 1e6], "*", color="tab:red", ms=12, zorder=3)
        ax1.axvline(at * scale, color="tab:red", ls="--", lw=0.8)
        ax1.annotate(
            f"peak {at * scale:.4g} {unit}: {speed * 1e6:.4g} µm/s",
            (at * scale, speed * 1e6),
            xytext=(8, -14),
            textcoords="offset points",
            fontsize=8,
            color="tab:red",
        )
    ax1.set_ylabel("forward velocity [µm/s]")
    ax1.grid(alpha=0.3)
    ax2.plot(x, result.angular_velocity * 1e3, "o-", ms=3, color="tab:green")
    ax2.axhline(0.0, color="k", lw=0.6)
    ax2.set_ylabel("angular velocity [mrad/s]")
    ax2.set_xlabel(f"{label} [{unit}]")
    ax2.grid(alpha=0.3)
    if drive is not None:
        fig.suptitle(drive_text(drive, name, skip=(result.param,)), fontsize=10)
    return save(fig, path)


def plot_angular_velocity(
    result: Sweep,
    crossover: float,
    path: str | None = None,
    drive: Drive | None = None,
    name: str = "",
) -> Figure:
    """Angular velocity versus pulse frequency with the crossover marked (fig. 7.35)."""
    fig = new_figure(7.0, 4.2)
    ax = fig.subplots()
    ax.plot(result.values, result.angular_velocity * 1e3, "-", color="tab:green")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(crossover, color="tab:red", ls="--", label=f"crossover {crossover:.0f} Hz")
    ax.set_xlabel("pulse frequency [Hz]")
    ax.set_ylabel("angular velocity [mrad/s]")
    ax.legend()
    ax.grid(alpha=0.3)
    if drive is not None:
        ax.set_title(drive_text(drive, name, skip=("frequency",)), fontsize=10)
    return save(fig, path)


def plot_trajectories(
    paths: Sequence[Trajectory],
    path: str | None = None,
    drive: Drive | None = None,
    name: str = "",
) -> Figure:
    """Steady-state paths on the X-Y plane for several pulse frequencies (fig. 7.36)."""
    fig = new_figure(6.2, 6.4)
    ax = fig.subplots()
    for p in paths:
        ax.plot(p.poses[:, 0] * 1e3, p.poses[:, 1] * 1e3, label=f"{p.frequency:.0f} Hz")
    ax.plot([0.0], [0.0], "ko", ms=4)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    if drive is not None:
        ax.set_title(drive_text(drive, name, skip=("frequency",)), fontsize=10)
    return save(fig, path)


def plot_fit(
    on_times: np.ndarray,
    deflections: np.ndarray,
    fit: TauFit,
    period: float,
    path: str | None = None,
) -> Figure:
    """Measured deflection versus on-time with the fitted first-order curve (fig. 7.20)."""
    fig = new_figure(7.0, 4.2)
    ax = fig.subplots()
    ax.plot(on_times * 1e3, deflections * 1e6, "o", label="data")
    t = np.linspace(0.0, float(on_times.max()), 300)
    ax.plot(
        t * 1e3,
        first_order_peaks(t, fit.tau, fit.max_deflection, period) * 1e6,
        label=f"first order, tau = {fit.tau * 1e3:.3g} ms",
    )
    if not math.isinf(period):
        ax.set_title(f"pulse period {period * 1e3:.4g} ms", fontsize=9)
    ax.set_xlabel("laser on-time [ms]")
    ax.set_ylabel("peak tip deflection [µm]")
    ax.legend()
    ax.grid(alpha=0.3)
    return save(fig, path)
