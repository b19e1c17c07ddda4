"""The search that gave the default agent (issue 19 item 4; docs/guide-agent-readings.md).

A seeded grid over the steering design: left beams 4 or 5 of 5 or 6 um, right beams 13-17 of
3 um on the 2 um gap, adhesion scaled by 1.2, 1.35 or 1.5 (dimple 2 uN, feet 1 uN each at 1),
and the gold on the right frame solved (linear interpolation on a 6-point grid) so that the
eq. 7.8 crossover lands at 1150 Hz. Each candidate prints its nominal crossover and peak and
the share of 200 samples of examples/agents/tolerances/mems.yaml (seed 11) that keep a
crossover, under the half-sections and the eq. 7.8 conduction readings. The default was then
checked on 1000 samples (seed 0) and its gold moved to 0.27, between the candidates with
gold 0.25 (99.1 % under eq. 7.8) and 0.30 (99.6 %). About 10 minutes on one core.
Run: ``python examples/agents/search_robust_design.py``.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from premo.errors import PremoError
from premo.microagent.agent import Agent, crossover_frequency, peak_frequency
from premo.microagent.agentfile import load_agent
from premo.microagent.agentmodel import AgentModel, Readings
from premo.microagent.robustness import evaluate
from premo.microagent.robustness_file import load_tolerances

HERE = Path(__file__).resolve().parent
BASE = load_agent(HERE / "thesis_calibrated.yaml")
EQ78 = Readings(conduction="eq7.8")


def design(n_left: int, w_left: float, n_right: int, adhesion: float, gold: float) -> AgentModel:
    """The thesis-calibrated agent with the steering design's beams, gold and adhesion."""
    changed: dict[str, dict[str, Any]] = {
        "beams_L": {"count": n_left, "width": w_left, "air_gap": 2.75e-6, "h_scale": 1.0},
        "beams_R": {"count": n_right, "width": 3e-6, "air_gap": 2e-6, "h_scale": 1.0},
        "frame_R": {"gold_fraction": gold},
    }
    sections = tuple(replace(s, **changed.get(s.name, {})) for s in BASE.sections)
    return replace(
        BASE,
        sections=sections,
        dimple=replace(BASE.dimple, adhesion=2e-6 * adhesion),
        foot=replace(BASE.foot, adhesion=1e-6 * adhesion),
    )


def crossover(model: AgentModel) -> float:
    try:
        return crossover_frequency(Agent(model))
    except PremoError:
        return math.nan


def main() -> None:
    warnings.simplefilter("ignore")
    tolerances = HERE / "tolerances" / "mems.yaml"
    grid = itertools.product((4, 5), (5e-6, 6e-6), range(13, 18), (1.2, 1.35, 1.5))
    golds = np.linspace(0.0, 1.0, 6)
    for n_left, w_left, n_right, adhesion in grid:
        found = [crossover(replace(design(n_left, w_left, n_right, adhesion, g), readings=EQ78))
                 for g in golds]  # fmt: skip
        gold = None
        for i in range(golds.size - 1):
            a, b = found[i], found[i + 1]
            if math.isfinite(a) and math.isfinite(b) and (a - 1150) * (b - 1150) <= 0:
                gold = golds[i] + (1150 - a) / (b - a) * (golds[i + 1] - golds[i])
                break
        if gold is None:
            continue
        model = design(n_left, w_left, n_right, adhesion, float(gold))
        tol = load_tolerances(tolerances, model)
        values = tol.draw(200, 11)
        shares = [
            float(
                np.mean(np.isfinite(evaluate(model, tol.factors, values, r, (1000.0,)).crossover))
            )
            for r in (Readings(), EQ78)
        ]
        print(
            f"left {n_left} x {w_left * 1e6:.0f} um, right {n_right} x 3 um, adhesion x{adhesion}, "
            f"gold {gold:.3f}: crossover {crossover(model):.0f} Hz, peak "
            f"{peak_frequency(Agent(model)):.0f} Hz, kept in {100 * shares[0]:.1f} % / "
            f"{100 * shares[1]:.1f} % (half-sections / eq. 7.8)",
            flush=True,
        )


if __name__ == "__main__":
    main()
