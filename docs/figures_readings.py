"""The tables of ``docs/guide-agent-readings.md``.

- ``readings``: for the thesis-calibrated agent and the robust design, under every
  combination of the ``model:`` readings (conduction, heat transfer, rotation), the
  forward-velocity peak, the crossover of the angular velocity, and the periodic-steady-state
  speeds at the thesis drive (500 Hz) and at the peak;
- ``robust-design``: both agents under the MEMS tolerances
  (``examples/agents/tolerances/mems.yaml``, 1000 samples, seed 0): crossover probability,
  crossover and peak distributions and sign margins per reading combination.

Run ``python docs/figures_readings.py [readings] [robust-design] [--write]`` (several
minutes; ``--write`` replaces the blocks between the ``figures:NAME`` markers of the guide).
"""

from __future__ import annotations

import argparse
import itertools
import re
import warnings
from dataclasses import replace
from pathlib import Path

from premo.errors import PremoError
from premo.microagent.agent import Agent, crossover_frequency, peak_frequency
from premo.microagent.agentfile import load_agent
from premo.microagent.agentmodel import READINGS, Readings

ROOT = Path(__file__).resolve().parents[1]
AGENTS = ("thesis_calibrated.yaml", "default.yaml")
GUIDE = ROOT / "docs" / "guide-agent-readings.md"


def row(agent: Agent) -> list[str]:
    """Peak [Hz], crossover [Hz], speeds at 500 Hz and at the peak (um/s, mrad/s)."""
    try:
        peak = peak_frequency(agent)
        peak_text = f"{peak:.0f}"
    except PremoError:
        peak, peak_text = 1000.0, "none"
    try:
        cross = f"{crossover_frequency(agent):.0f}"
    except PremoError:
        cross = "none"
    v5, w5 = agent.with_drive(frequency=500.0).steady_velocity()
    vp, wp = agent.with_drive(frequency=peak).steady_velocity()
    return [
        peak_text,
        cross,
        f"{v5 * 1e6:.2f} / {w5 * 1e3:+.3f}",
        f"{vp * 1e6:.2f} / {wp * 1e3:+.3f}",
    ]


def table() -> str:
    head = (
        "| agent | conduction | heat transfer | rotation | peak [Hz] | crossover [Hz] "
        "| 500 Hz: v [µm/s] / ω [mrad/s] | at the peak: v / ω |\n"
        "| --- | --- | --- | --- | ---: | ---: | ---: | ---: |"
    )
    lines = [head]
    for name in AGENTS:
        base = load_agent(ROOT / "examples" / "agents" / name)
        for combo in itertools.product(*READINGS.values()):
            readings = Readings(*combo)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                cells = row(Agent(replace(base, readings=readings)))
            lines.append(f"| {base.name} | {' | '.join(combo)} | {' | '.join(cells)} |")
    return "\n".join(lines)


def robust_design(samples: int = 1000) -> str:
    """Both agents under the MEMS tolerances, every sampled reading combination."""
    from premo.microagent.robustness import robustness
    from premo.microagent.robustness_file import load_tolerances

    lines = [
        "| agent | conduction | heat transfer | crossover exists | crossover [Hz] "
        "median (5-95 %) | peak [Hz] median (5-95 %) | turns as nominal at 0.8 / 1.25 f_c |",
        "| --- | --- | --- | ---: | ---: | ---: | ---: |",
    ]
    for name in AGENTS:
        agent = Agent(load_agent(ROOT / "examples" / "agents" / name))
        tol = load_tolerances(
            ROOT / "examples" / "agents" / "tolerances" / "mems.yaml", agent.model
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = robustness(agent, tol, samples=samples, seed=0)
        for s in res.summaries:

            def q(d: dict[str, float] | None) -> str:
                return "none" if d is None else f"{d['median']:.0f} ({d['p05']:.0f}-{d['p95']:.0f})"

            kept = " / ".join(f"{100 * k:.1f} %" for k in s.sign_kept)
            lines.append(
                f"| {agent.model.name} | {s.readings.conduction} | {s.readings.heat_transfer} "
                f"| {100 * s.crossover_probability:.1f} % | {q(s.crossover)} | {q(s.peak)} "
                f"| {kept} |"
            )
    return "\n".join(lines)


def write(name: str, text: str, path: Path = GUIDE) -> None:
    """Replace the block ``name`` of ``path`` with ``text``."""
    page = path.read_text(encoding="utf-8")
    block = f"<!-- figures:{name} -->\n{text}\n<!-- /figures:{name} -->"
    pattern = rf"<!-- figures:{re.escape(name)} -->.*?<!-- /figures:{re.escape(name)} -->"
    path.write_text(re.sub(pattern, lambda _: block, page, flags=re.S), encoding="utf-8")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("blocks", nargs="*", default=["readings", "robust-design"])
    parser.add_argument("--write", action="store_true", help="rewrite the guide's tables")
    args = parser.parse_args()
    makers = {"readings": table, "robust-design": robust_design}
    for name in args.blocks:
        text = makers[name]()
        print(text)
        if args.write:
            write(name, text)


if __name__ == "__main__":
    main()
