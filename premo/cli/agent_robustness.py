"""``premo agent robustness AGENT --tolerances TOL.yaml``: a steering design under tolerances.

Draws ``--samples`` agents from the tolerance box of TOL.yaml, evaluates each under every
combination of the readings the file lists, and prints per combination: the probability that a
crossover exists, the crossover and peak frequencies (median, 5-95 %), the turn-rate sign
margin at the operating frequencies, the sampled range of the beam temperature swings next to
their guaranteed interval bounds over the box, and the one-at-a-time sensitivity ranking of
the crossover. ``--workers N`` evaluates the chunks of samples on N Dask worker processes;
``--plot FILE`` draws the crossover distributions and the swing ranges against their bounds.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from typing import Any

from premo.cli.agent_options import agent_of, emit, run_with_warnings
from premo.cli.options import figure
from premo.errors import PremoError

#: samples from which --workers pays for starting processes
DASK_FROM = 400


def register_robustness(sub: Any) -> None:
    """Add ``premo agent robustness``."""
    p = sub.add_parser(
        "robustness",
        help="crossover and peak of a steering design under tolerances and model readings",
        description="Sample the tolerance box of a tolerance file and report the probability "
        "of a crossover, the crossover and peak distributions, the turn-rate sign margin, the "
        "beam swings (sampled and guaranteed) and a sensitivity ranking.",
    )
    p.add_argument("agent", nargs="?", metavar="AGENT", help="agent YAML file (default: bundled)")
    p.add_argument("--tolerances", metavar="TOL.yaml", required=True, help="tolerance file")
    p.add_argument("--samples", type=int, default=1000, metavar="N", help="draws (default 1000)")
    p.add_argument("--seed", type=int, default=0, metavar="N", help="random seed (default 0)")
    p.add_argument("--workers", type=int, metavar="N", help="evaluate on N Dask worker processes")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    p.set_defaults(func=run_robustness, symmetric=False)


def _dask_runner(workers: int) -> Callable[[Callable[[Any], Any], Sequence[Any]], list[Any]]:
    """Chunks on Dask's process scheduler, over one pool of ``workers`` processes for every
    call of the run (the readings and the sensitivity ranking)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    pool: list[ProcessPoolExecutor] = []

    def run(func: Callable[[Any], Any], chunks: Sequence[Any]) -> list[Any]:
        import dask

        if not pool:
            # spawned, not forked: numba's OpenMP thread pool is not fork-safe (a forked child
            # of a process that ran a parallel kernel can hang in its first one)
            spawn = multiprocessing.get_context("spawn")
            pool.append(ProcessPoolExecutor(workers, mp_context=spawn))
        tasks = [dask.delayed(func)(c) for c in chunks]
        return list(dask.compute(*tasks, scheduler="processes", pool=pool[0]))

    return run


def _q(d: dict[str, float] | None, scale: float = 1.0) -> str:
    if d is None:
        return "none"
    return f"{d['median'] * scale:.0f} ({d['p05'] * scale:.0f} .. {d['p95'] * scale:.0f})"


def payload(res: Any) -> dict[str, Any]:
    """The JSON form of a robustness run."""
    out: dict[str, Any] = {
        "agent": res.agent,
        "tolerances": res.tolerances.source,
        "distribution": res.tolerances.distribution,
        "samples": res.samples,
        "seed": res.seed,
        "factors": [
            {"name": f.name, "nominal": f.nominal, "low": f.low, "high": f.high}
            for f in res.tolerances.factors
        ],
        "operating_frequencies": list(res.operating),
        "frequency_unit": "Hz",
        "nominal_crossover": None if math.isnan(res.nominal_crossover) else res.nominal_crossover,
        "nominal_angular_velocity": res.nominal_omega.tolist(),
        "angular_velocity_unit": "rad/s",
        "temperature_unit": "K",
        "readings": [],
        "sensitivity": [
            {
                "factor": s.factor,
                "crossover_low": None if math.isnan(s.low) else s.low,
                "crossover_high": None if math.isnan(s.high) else s.high,
                "effect": None if math.isinf(s.effect) else s.effect,
            }
            for s in res.sensitivity
        ],
    }
    for k, s in enumerate(res.summaries):
        entry = {
            "readings": {
                n: getattr(s.readings, n) for n in ("conduction", "heat_transfer", "rotation")
            },
            "crossover_probability": s.crossover_probability,
            "crossover": s.crossover,
            "peak": s.peak,
            "sign_kept": s.sign_kept.tolist(),
            "sign_margin": s.sign_margin.tolist(),
            "swing_sampled": {
                "low": s.swing_range[..., 0].tolist(),
                "high": s.swing_range[..., 1].tolist(),
            },
        }
        if res.swing_bounds:
            entry["swing_guaranteed"] = res.swing_bounds[k].to_dict()
        out["readings"].append(entry)
    return out


def _lines(res: Any) -> list[str]:
    ops = ", ".join(f"{f:.0f}" for f in res.operating)
    fc = res.nominal_crossover
    lines = [
        f"{res.agent}: {res.samples} samples of {res.tolerances.source} "
        f"({res.tolerances.distribution}, seed {res.seed}), {len(res.tolerances.factors)} factors",
        f"nominal crossover {'none' if math.isnan(fc) else f'{fc:.1f} Hz'}; "
        f"operating frequencies {ops} Hz",
    ]
    for k, s in enumerate(res.summaries):
        lines.append(f"readings: {s.readings.label()}")
        lines.append(f"  crossover exists      {s.crossover_probability * 100:6.1f} % of samples")
        lines.append(f"  crossover [Hz]        {_q(s.crossover)}   median (5 .. 95 %)")
        lines.append(f"  peak [Hz]             {_q(s.peak)}")
        for i, f in enumerate(res.operating):
            lines.append(
                f"  at {f:7.0f} Hz: turns as nominal in {s.sign_kept[i] * 100:5.1f} %, "
                f"sign margin (5 %) {s.sign_margin[i] * 1e3:+.4f} mrad/s"
            )
            for j, side in enumerate(("left", "right")):
                lo, hi = s.swing_range[i, j]
                text = f"    {side} beam swing [K]: sampled {lo:.4f} .. {hi:.4f}"
                if res.swing_bounds:
                    b = res.swing_bounds[k]
                    text += f", guaranteed {b.low[i, j]:.4f} .. {b.high[i, j]:.4f}"
                lines.append(text)
    lines.append("crossover sensitivity (one factor at each end, the others nominal):")
    lines.append(f"  {'factor':<26} {'low end [Hz]':>13} {'high end [Hz]':>14} {'effect [Hz]':>12}")
    for s in res.sensitivity:
        low = "none" if math.isnan(s.low) else f"{s.low:.1f}"
        high = "none" if math.isnan(s.high) else f"{s.high:.1f}"
        eff = "vanishes" if math.isinf(s.effect) else f"{s.effect:+.1f}"
        lines.append(f"  {s.factor:<26} {low:>13} {high:>14} {eff:>12}")
    return lines


def run_robustness(args: argparse.Namespace) -> int:
    """``premo agent robustness``."""
    from dataclasses import replace

    from premo.microagent.robustness import robustness
    from premo.microagent.robustness_file import load_tolerances
    from premo.microagent.robustness_swing import swing_bounds

    def work() -> int:
        if args.samples < 1:
            raise PremoError(
                f"--samples: expected a positive number of samples, got {args.samples}"
            )
        if args.workers is not None and args.workers < 1:
            raise PremoError(f"--workers: expected a positive number, got {args.workers}")
        agent = agent_of(args)
        tol = load_tolerances(args.tolerances, agent.model)
        runner = None
        if args.workers and args.workers > 1 and args.samples >= DASK_FROM:
            runner = _dask_runner(args.workers)
        res = robustness(agent, tol, samples=args.samples, seed=args.seed, runner=runner)
        res.swing_bounds = [
            swing_bounds(replace(agent.model, readings=s.readings), tol.factors, res.operating)
            for s in res.summaries
        ]
        emit(args, payload(res), _lines(res))
        figure(args, "agent_robustness", "plot_robustness", res)
        return 0

    return run_with_warnings(work)
