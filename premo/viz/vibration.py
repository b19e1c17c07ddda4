"""Figures of vibration-driven micro-agents (thesis figs. 7.44-7.45): velocity versus frequency.

Imported lazily by :mod:`premo.cli.agent_vibration` only; each function returns its
:class:`matplotlib.figure.Figure` and writes it to ``path`` when one is given.
"""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from premo.microagent.vibration import VibrationSweep
from premo.microagent.vibration_log import Estimate, Peak, TrackingResult
from premo.viz.figure import new_figure, save


def _bars(ax: Axes, f: np.ndarray, values: list[Estimate], scale: float, color: str) -> None:
    v = np.array([e.value for e in values]) * scale
    lo = v - np.array([e.low for e in values]) * scale
    hi = np.array([e.high for e in values]) * scale - v
    ax.errorbar(f, v, yerr=[lo, hi], fmt="o-", ms=3, capsize=2, color=color)


def _mark(ax: Axes, peaks: tuple[Peak, ...], scale: float) -> None:
    for p in peaks[:3]:
        ax.annotate(
            f"{p.frequency:.5g} Hz",
            (p.frequency, p.value.value * scale),
            textcoords="offset points",
            xytext=(0, 6),
            ha="center",
            fontsize=8,
        )


def plot_tracking(result: TrackingResult, title: str = "", path: str | None = None) -> Figure:
    """Speed (um/s) and |angular velocity| (deg/s) versus frequency, with their intervals and
    the three largest peaks of each labelled."""
    fig = new_figure(7.0, 5.6)
    top, bottom = fig.subplots(2, 1, sharex=True)
    f = np.array([s.frequency for s in result.segments])
    _bars(top, f, [s.speed for s in result.segments], 1e6, "C0")
    _mark(top, result.speed_peaks, 1e6)
    top.set_ylabel("speed [µm/s]")
    omega = [s.omega for s in result.segments]
    _bars(bottom, f, omega, float(np.degrees(1.0)), "C1")
    bottom.set_ylabel("angular velocity [deg/s]")
    bottom.set_xlabel("vibration frequency [Hz]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    top.set_title(title or f"{result.level * 100:g} % confidence intervals", fontsize=9)
    return save(fig, path)


def plot_vibration_sweep(
    sweep: VibrationSweep, modes: list[float], path: str | None = None
) -> Figure:
    """Simulated drift speed (um/s) and angular velocity (deg/s) versus frequency, with the
    legs' mode frequencies marked."""
    fig = new_figure(7.0, 5.6)
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(sweep.frequencies, sweep.speed * 1e6, "C0")
    bottom.plot(sweep.frequencies, np.degrees(sweep.omega), "C1")
    top.set_ylabel("speed [µm/s]")
    bottom.set_ylabel("angular velocity [deg/s]")
    bottom.set_xlabel("vibration frequency [Hz]")
    for ax in (top, bottom):
        for f in modes:
            ax.axvline(f, color="0.6", ls=":", lw=1)
        ax.grid(alpha=0.3)
    top.set_title("lumped model; dotted: leg modes", fontsize=9)
    return save(fig, path)
