"""Figures of the micro-agent simulations (thesis figs. 7.20, 7.30-7.36).

Imported lazily by :mod:`premo.cli.agent` only; never imported by the maths modules. Uses the
Agg backend; every function writes one figure to ``path`` (format from the suffix).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from premo.microagent.agent import Simulation, Sweep, Trajectory
from premo.microagent.agentfile import AgentModel
from premo.microagent.fit import TauFit, first_order_peaks

_AXIS = {
    "frequency": ("pulse frequency", "Hz", 1.0),
    "duty": ("duty cycle", "%", 100.0),
    "irradiance": ("irradiance", "W/mm$^2$", 1e-6),
}


def _save(fig: Any, path: str) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_simulation(sim: Simulation, model: AgentModel, path: str) -> None:
    """Beam temperatures, positions and heading versus time (figs. 7.30, 7.23)."""
    fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    t = sim.times * 1e3
    for name, style in ((model.actuator_left, "-"), (model.actuator_right, "--")):
        j = sim.section_names.index(name)
        axes[0].plot(t, sim.temperatures[:, j] - model.ambient, style, label=name)
    axes[0].fill_between(
        t,
        0,
        sim.laser * axes[0].get_ylim()[1],
        step="post",
        color="tab:red",
        alpha=0.08,
        label="laser on",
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
    _save(fig, path)


def plot_sweep(result: Sweep, path: str) -> None:
    """Forward and angular velocity versus the swept parameter (figs. 7.31-7.33, 7.35)."""
    label, unit, scale = _AXIS[result.param]
    x = result.values * scale
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax1.plot(x, result.forward_velocity * 1e6, "o-", ms=3)
    ax1.set_ylabel("forward velocity [um/s]")
    ax1.grid(alpha=0.3)
    ax2.plot(x, result.angular_velocity * 1e3, "o-", ms=3, color="tab:green")
    ax2.axhline(0.0, color="k", lw=0.6)
    ax2.set_ylabel("angular velocity [mrad/s]")
    ax2.set_xlabel(f"{label} [{unit}]")
    ax2.grid(alpha=0.3)
    _save(fig, path)


def plot_angular_velocity(result: Sweep, crossover: float, path: str) -> None:
    """Angular velocity versus pulse frequency with the crossover marked (fig. 7.35)."""
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(result.values, result.angular_velocity * 1e3, "-", color="tab:green")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(crossover, color="tab:red", ls="--", label=f"crossover {crossover:.0f} Hz")
    ax.set_xlabel("pulse frequency [Hz]")
    ax.set_ylabel("angular velocity [mrad/s]")
    ax.legend()
    ax.grid(alpha=0.3)
    _save(fig, path)


def plot_trajectories(paths: Sequence[Trajectory], path: str) -> None:
    """Steady-state paths on the X-Y plane for several pulse frequencies (fig. 7.36)."""
    fig, ax = plt.subplots(figsize=(6, 6))
    for p in paths:
        ax.plot(p.poses[:, 0] * 1e3, p.poses[:, 1] * 1e3, label=f"{p.frequency:.0f} Hz")
    ax.plot([0.0], [0.0], "ko", ms=4)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, path)


def plot_fit(
    on_times: np.ndarray, deflections: np.ndarray, fit: TauFit, period: float, path: str
) -> None:
    """Measured deflection versus on-time with the fitted first-order curve (fig. 7.20)."""
    fig, ax = plt.subplots(figsize=(7, 4))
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
    ax.set_ylabel("peak tip deflection [um]")
    ax.legend()
    ax.grid(alpha=0.3)
    _save(fig, path)
