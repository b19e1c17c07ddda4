"""Benchmark of ``premo agent robustness``: 1000 samples of the MEMS tolerances.

Prints a table: the time of a robustness run (every reading combination of
``examples/agents/tolerances/mems.yaml``, sensitivity ranking included; swing bounds not)
through the closed-form periodic steady state (:mod:`premo.microagent.periodic`), in this
process and on Dask worker processes, against the baseline that evaluates each sample with
the walker's time-stepped steady state (:func:`premo.microagent.agent.crossover_frequency`
and :func:`~premo.microagent.agent.peak_frequency`), measured on a few samples in the same
process and scaled to the run. Target: 1000 samples in at most 60 s on 2 cores.
Run: ``python benchmarks/agent_robustness.py [--samples 1000] [--baseline 4] [--write]``
(``--write`` replaces the block ``robustness-benchmark`` of ``docs/guide-agent-readings.md``).
"""

from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import replace
from pathlib import Path

from premo.errors import PremoError
from premo.microagent.agent import Agent, crossover_frequency, peak_frequency
from premo.microagent.agentfile import load_agent
from premo.microagent.robustness import robustness
from premo.microagent.robustness_file import load_tolerances, model_with

ROOT = Path(__file__).resolve().parents[1]


def baseline(agent: Agent, tol: object, samples: int) -> float:
    """Seconds per sample and reading combination with the walker's steady state."""
    values = tol.draw(samples, 0)  # type: ignore[attr-defined]
    start = time.perf_counter()
    for v in values:
        a = Agent(model_with(agent.model, tol.factors, v))  # type: ignore[attr-defined]
        for fn in (crossover_frequency, peak_frequency):
            try:
                fn(a)
            except PremoError:
                pass
    return (time.perf_counter() - start) / samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--baseline", type=int, default=4, help="samples timed for the baseline")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--write", action="store_true", help="rewrite the guide's table")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    agent = Agent(load_agent(ROOT / "examples" / "agents" / "thesis_calibrated.yaml"))
    tol = load_tolerances(ROOT / "examples" / "agents" / "tolerances" / "mems.yaml", agent.model)
    combos = len(tol.readings)
    per = baseline(replace(agent), tol, args.baseline)
    t_base = per * args.samples * combos
    rows = []
    t0 = time.perf_counter()
    robustness(agent, tol, samples=args.samples, seed=0)
    t_one = time.perf_counter() - t0
    rows.append(("closed form, 1 process", t_one))
    from premo.cli.agent_robustness import _dask_runner

    t0 = time.perf_counter()
    robustness(agent, tol, samples=args.samples, seed=0, runner=_dask_runner(args.workers))
    rows.append((f"closed form, Dask {args.workers} processes", time.perf_counter() - t0))
    lines = [
        f"{args.samples} samples x {combos} reading combinations, {len(tol.factors)} factors "
        "(target: at most 60 s on 2 cores)",
        "",
        "| method | time [s] | ratio to baseline |",
        "| --- | ---: | ---: |",
        f"| baseline: walker steady state (estimated from {args.baseline} samples) "
        f"| {t_base:.0f} | 1 |",
        *(f"| {name} | {t:.1f} | {t_base / t:.0f}x faster |" for name, t in rows),
    ]
    text = "\n".join(lines)
    print(text)
    if args.write:
        import sys

        sys.path.insert(0, str(ROOT / "docs"))
        from figures_readings import write

        write("robustness-benchmark", text)


if __name__ == "__main__":
    main()
