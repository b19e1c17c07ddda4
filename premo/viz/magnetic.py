"""Figures of the magnetic agent's drive (thesis 7.7.2)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from premo.microagent.magnetic_drive import MagneticDrive
from premo.viz.figure import new_figure, save

__all__ = ["plot_drive"]


def plot_drive(drive: MagneticDrive, title: str = "", path: str | None = None) -> Figure:
    """The driver's and the agent's paths (mm), and the tracking error over time."""
    fig = new_figure(7.0, 7.0)
    top, bottom = fig.subplots(2, 1, height_ratios=(2, 1))
    top.plot(drive.driver[:, 0] * 1e3, drive.driver[:, 1] * 1e3, "--", label="driver axis")
    top.plot(drive.agent[:, 0] * 1e3, drive.agent[:, 1] * 1e3, label="agent")
    for n, jump in enumerate(drive.jumps):
        k = int(np.searchsorted(drive.times, jump["t_s"]))
        top.plot(
            *(drive.agent[k] * 1e3), "rx", label="snap to the other minimum" if n == 0 else None
        )
    top.set_xlabel("x (mm)")
    top.set_ylabel("y (mm)")
    top.set_aspect("equal", adjustable="datalim")
    top.legend(loc="best")
    top.set_title(title)
    bottom.plot(drive.times, drive.error * 1e6)
    if drive.lost_at is not None:
        bottom.axvline(drive.lost_at, color="tab:red", label=f"lost at {drive.lost_at:.3g} s")
        bottom.legend(loc="best")
    bottom.set_xlabel("time (s)")
    bottom.set_ylabel("tracking error (um)")
    return save(fig, path)
