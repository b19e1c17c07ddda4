"""Figure of ``premo agent robustness --plot``: crossover distributions and swing bounds.

Imported lazily by :mod:`premo.cli.agent_robustness` only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from premo.viz.figure import new_figure, save


def plot_robustness(res: Any, path: str | None = None) -> Figure:
    """Left: the sampled crossover frequencies per reading combination (histograms, with the
    share that has one); right: each beam's sampled swing range against its guaranteed
    bounds at the operating frequencies.

    ``res`` is a :class:`premo.microagent.robustness.Robustness` with its ``swing_bounds``.
    """
    fig = new_figure(11.0, 4.6)
    ax1, ax2 = fig.subplots(1, 2)
    found = [s.evaluation.crossover[np.isfinite(s.evaluation.crossover)] for s in res.summaries]
    every = np.concatenate(found) if found else np.zeros(0)
    edges = np.linspace(every.min(), every.max(), 31) if every.size > 1 else 30
    for s, fc in zip(res.summaries, found, strict=True):
        label = (
            f"{s.readings.conduction}, {s.readings.heat_transfer}: "
            f"{100 * s.crossover_probability:.1f} % have one"
        )
        ax1.hist(fc, bins=edges, histtype="step", lw=1.4, label=label)
    if np.isfinite(res.nominal_crossover):
        ax1.axvline(res.nominal_crossover, color="k", ls="--", lw=0.8, label="nominal")
    ax1.set_xlabel("crossover frequency [Hz]")
    ax1.set_ylabel("samples")
    ax1.legend(fontsize=7, title="conduction, heat transfer", title_fontsize=7)
    ax1.grid(alpha=0.3)
    ticks: list[int] = []
    names: list[str] = []
    for k, s in enumerate(res.summaries):
        bounds = res.swing_bounds[k] if res.swing_bounds else None
        for i, f in enumerate(res.operating):
            for j, side in enumerate(("L", "R")):
                x = len(ticks)
                lo, hi = s.swing_range[i, j]
                ax2.plot([x, x], [lo, hi], color="tab:blue", lw=6, solid_capstyle="butt")
                if bounds is not None:
                    ax2.errorbar(
                        x,
                        0.5 * (bounds.low[i, j] + bounds.high[i, j]),
                        yerr=0.5 * (bounds.high[i, j] - bounds.low[i, j]),
                        color="tab:red",
                        capsize=4,
                        lw=1,
                    )
                ticks.append(x)
                names.append(f"{side} {f:.0f} Hz\n{s.readings.conduction}")
    ax2.set_xticks(ticks, names, fontsize=6, rotation=90)
    ax2.set_ylabel("beam swing θ(t_on) − θ(0) [K]")
    ax2.plot([], [], color="tab:blue", lw=6, label="sampled range")
    ax2.errorbar([], [], yerr=[], color="tab:red", capsize=4, label="guaranteed (interval)")
    ax2.legend(fontsize=7)
    ax2.grid(alpha=0.3, axis="y")
    fig.suptitle(
        f"{res.agent}: {res.samples} samples of {res.tolerances.source} "
        f"({res.tolerances.distribution}, seed {res.seed})",
        fontsize=9,
    )
    return save(fig, path)
