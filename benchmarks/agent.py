"""Benchmark of the micro-agent simulator against a naive end-to-end integration.

Prints a table: seconds of computation per simulated second of motion at 1 kHz drive, and the
time of a 100-point frequency sweep, for

* premo (quasi-static): exact thermal phases + the event-located quasi-static walker,
* premo (dynamic): exact thermal phases + the inertial walker with located stick-slip events,
* naive baseline: the same thermal network and inertial two-mass walkers integrated end to
  end by :func:`scipy.integrate.solve_ivp` (implicit BDF, the laser square wave inside the
  right-hand side), friction smoothed as ``-mu_d N tanh(v / v_eps)``.

"Equal accuracy": every method's mean forward velocity is compared with the event-located
dynamic model over the same window; the baseline's smoothing speed ``v_eps`` and tolerances
are the loosest that keep it within 2 % of that reference. The baseline sweep is too slow to
run in full: its time is its measured cost per simulated second at 1 kHz times the motion a
sweep needs (4 periods per point, the last 2 averaged: fewer than it would need from a cold
start, so the estimate favours the baseline); the table says so.
Run: ``python benchmarks/agent.py [--quick] [--readme]`` (about 3 minutes, 1 with
``--quick``; ``--readme`` rewrites the README's block ``agent-benchmark``).
"""

from __future__ import annotations

import argparse
import textwrap
import time
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp

from premo.microagent.agent import Agent, sweep
from premo.microagent.agentfile import load_agent


def naive_mean_velocity(
    agent: Agent, duration: float, window: float, v_eps: float, rtol: float = 1e-6
) -> float:
    """Mean forward velocity (m/s) over the last ``window`` s, naive smoothed integration.

    Starts from the periodic thermal state (as the premo runs it is compared with) and the
    walkers at rest.
    """
    net = agent.network
    drive = agent.model.drive
    n = net.size
    walkers = agent.walkers
    beams = agent.beam_indices
    theta0 = net.periodic_starts(drive.period, drive.duty)[0]
    g, c, p = net.conductances, net.capacities, net.powers

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        theta = y[:n]
        on = 1.0 if (t * drive.frequency) % 1.0 < drive.duty else 0.0
        out = np.empty_like(y)
        out[:n] = (p * on - g @ theta) / c
        for k, (walker, j) in enumerate(zip(walkers, beams, strict=True)):
            x1, v1, x2, v2 = y[n + 4 * k : n + 4 * k + 4]
            f = float(walker.chevron.force(theta[j], x2 - x1))
            n1, n2 = walker.normals(f)
            m1, m2 = walker.masses
            fr1 = -walker.dimple.dynamic_friction * n1 * np.tanh(v1 / v_eps)
            fr2 = -walker.foot.dynamic_friction * n2 * np.tanh(v2 / v_eps)
            out[n + 4 * k : n + 4 * k + 4] = (v1, (-f + fr1) / m1, v2, (f + fr2) / m2)
        return out

    y0 = np.concatenate([theta0, np.zeros(8)])
    scale = np.concatenate([np.full(n, 1e-6), np.tile([1e-13, 1e-9], 4)])
    sol = solve_ivp(
        rhs,
        (0.0, duration),
        y0,
        method="BDF",
        rtol=rtol,
        atol=scale,
        t_eval=[duration - window, duration],
        max_step=drive.period / 20,
    )
    if not sol.success:
        raise RuntimeError(sol.message)
    pos = sol.y[n:, :]
    centre = 0.25 * (pos[0] + pos[2] + pos[4] + pos[6])
    return float((centre[1] - centre[0]) / window)


def premo_mean_velocity(agent: Agent, duration: float, window: float, model: str) -> float:
    """Mean forward velocity (m/s) over the last ``window`` s of a premo time series."""
    sim = agent.simulate(duration, model=model, start="periodic", samples_per_phase=4)
    centre = 0.5 * (sim.dimple + sim.foot).mean(axis=1)
    i = int(np.searchsorted(sim.times, duration - window - 1e-12))
    return float((centre[-1] - centre[i]) / (sim.times[-1] - sim.times[i]))


def timed(fn: Callable[[], float]) -> tuple[float, float]:
    """(seconds, value) of one call."""
    t0 = time.perf_counter()
    value = fn()
    return time.perf_counter() - t0, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs")
    parser.add_argument("--readme", action="store_true", help="rewrite the README's table")
    args = parser.parse_args()
    agent = Agent(load_agent()).with_drive(frequency=1000.0)
    duration = 0.004 if args.quick else 0.01
    window = 0.002

    t_ref, v_ref = timed(lambda: premo_mean_velocity(agent, duration, window, "dynamic"))
    t_qs, v_qs = timed(lambda: premo_mean_velocity(agent, duration, window, "quasi-static"))
    # loosest smoothing within 2 % of the event-located reference
    baseline = None
    tried: list[tuple[float, float, float]] = []
    for v_eps in (1e-6, 3e-7, 1e-7):
        t_nv, v_nv = timed(lambda e=v_eps: naive_mean_velocity(agent, duration, window, e))
        tried.append((v_eps, t_nv, v_nv))
        print(
            f"  baseline v_eps {v_eps:.0e} m/s: {t_nv:7.2f} s, "
            f"error {abs(v_nv / v_ref - 1) * 100:6.2f} %"
        )
        if abs(v_nv / v_ref - 1) <= 0.02:
            baseline = (v_eps, t_nv, v_nv)
            break
    if baseline is None:
        baseline = (v_eps, t_nv, v_nv)
    v_eps, t_nv, v_nv = baseline

    # 100-point sweeps: premo in full; the baseline from its measured cost rate
    freqs = np.geomspace(100.0, 4000.0, 100)
    t_sweep, _ = timed(lambda: float(sweep(agent, "frequency", freqs).forward_velocity[0]))
    t_naive_sweep = t_nv / duration * float(np.sum(4.0 / freqs))

    per_s = 1.0 / duration
    rows = [
        ("premo quasi-static", t_qs * per_s, v_qs, t_sweep, "measured"),
        ("premo dynamic (events)", t_ref * per_s, v_ref, float("nan"), "-"),
        (
            f"naive solve_ivp BDF, v_eps {v_eps:.0e}",
            t_nv * per_s,
            v_nv,
            t_naive_sweep,
            "estimated from its cost rate",
        ),
    ]
    print()
    print(
        f"1 kHz drive, {duration * 1e3:.0f} ms simulated (mean velocity over the last "
        f"{window * 1e3:.0f} ms); 100-point sweep 100-4000 Hz"
    )
    print(
        f"{'method':40} {'s per sim. s':>13} {'v [um/s]':>9} {'error':>7} "
        f"{'sweep [s]':>10} {'speed-up':>9}  sweep timing"
    )
    for name, cost, v, sw, note in rows:
        err = abs(v / v_ref - 1) * 100
        up = t_naive_sweep / sw if np.isfinite(sw) else float("nan")
        sw_text = f"{sw:10.2f}" if np.isfinite(sw) else f"{'-':>10}"
        up_text = f"{up:8.0f}x" if np.isfinite(up) else f"{'-':>9}"
        print(f"{name:40} {cost:13.2f} {v * 1e6:9.4f} {err:6.2f}% {sw_text} {up_text}  {note}")
    print(
        f"time-series speed-up (naive / premo quasi-static): {t_nv / t_qs:.0f}x; "
        f"(naive / premo dynamic): {t_nv / t_ref:.1f}x"
    )
    if args.readme:
        import sys
        from pathlib import Path

        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        text = markdown(rows, v_ref, t_naive_sweep, duration, tried, (t_qs, t_ref, t_nv))
        readme_blocks.write({"agent-benchmark": text})


def _exp(x: float) -> str:
    """``1e-7`` rather than ``1e-07``."""
    mantissa, exponent = f"{x:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def markdown(
    rows: list[tuple[str, float, float, float, str]],
    v_ref: float,
    t_naive_sweep: float,
    duration: float,
    tried: list[tuple[float, float, float]],
    times: tuple[float, float, float],
) -> str:
    """The README's table and the sentences that read it."""
    labels = (
        "premo quasi-static (exact thermal phases, play operator)",
        "premo dynamic (exact thermal phases, located stick-slip events)",
        f"naive `solve_ivp` BDF, smoothed friction, v_eps = {_exp(tried[-1][0])} m/s",
    )
    lines = [
        "| method | s per simulated s (1 kHz) | mean velocity [µm/s] | error vs reference "
        "| 100-point sweep [s] | sweep speed-up |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    (_, qs, vq, sw, _), (_, dyn, vd, _, _), (_, nv, vn, _, _) = rows
    speedup = f"{t_naive_sweep / sw:,.0f}".replace(",", " ")  # thin groups, as in the text
    lines += [
        f"| {labels[0]} | {qs:.2g} | {vq * 1e6:.3f} | {abs(vq / v_ref - 1) * 100:.2f} % "
        f"| **{sw:.2f}** (measured) | **≈ {speedup}×** |",
        f"| {labels[1]} | {dyn:.0f} | {vd * 1e6:.3f} | reference | n/a | n/a |",
        f"| {labels[2]} | {nv:.0f} | {vn * 1e6:.3f} | {abs(vn / v_ref - 1) * 100:.2f} % "
        f"| ≈ {t_naive_sweep:.0f} (estimated) | 1× |",
    ]
    t_qs, t_ref, t_nv = times
    text = (
        f"On a time series the quasi-static model runs about {t_nv / t_qs:,.0f}× faster "
        f"than the naive baseline, and the dynamic model about {t_nv / t_ref:.0f}× faster."
    )
    if len(tried) > 1:
        loose, t_loose, v_loose = tried[-2]
        text += (
            f" The baseline with the next looser smoothing (v_eps = {_exp(loose)} m/s) is off "
            f"by {abs(v_loose / v_ref - 1) * 100:.1f} %, and it costs about as much "
            f"({t_loose:.0f} s against {tried[-1][1]:.0f} s for {duration * 1e3:.0f} ms of "
            "motion)."
        )
    prose = textwrap.fill(text, 92, break_long_words=False, break_on_hyphens=False)
    return "\n".join(lines) + "\n\n" + prose + "\n"


if __name__ == "__main__":
    main()
