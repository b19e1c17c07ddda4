"""Benchmark of the magnetic and vibration drives (thesis 7.7.1, 7.7.2; issue 15).

Prints one table; every row with a baseline times premo and the baseline in the same run
("ratio" = premo time / baseline time, "agreement" = how far the two results are apart):

* magnetic drive, vertical and horizontal poles: the quasi-static drive with stiction along
  the first tenth of the 10 mm figure-8 at 1 mm/s on premo's tabulated force map (41 x 41
  points, interpolated), against the same drive with magpylib's force evaluated at every
  step (both start from the map's minima); agreement: the largest tracking error of each
  (the agents' paths themselves part by up to about 60 um, on 41 to 161 map points alike:
  where a sticking agent stops within the friction dead zone is sensitive to the smallest
  change of force, so the paths do not converge with the map). The map's build is a row
  of its own (what it costs once per set-up), and so is the largest following speed (16
  drives of the whole path, premo only);
* vibration-driven agent, the default two-legged agent of ``premo agent vibration sweep``,
  at its speed peaks (the legs' modes, a third of the first) and at 4 frequencies between
  them: premo's drift (the mean of the periodic steady state, shot by Newton's method on
  the period map) against a sample-by-sample explicit integration of the body in its own
  frame (per unit mass, inertia ``M r^2``, Coriolis included, 256 samples a period, all
  frequencies at once in numpy) over 600 periods from rest, the mean of the last 200
  periods taken as the drift; agreement: the largest relative difference of the speed and
  of ``omega``. The whole default sweep (157 frequencies) is a row of its own (premo only).

Runs with one BLAS thread. Run: ``python benchmarks/agent_drives.py [--quick] [--readme]``
(about a minute; ``--quick`` halves the baselines; ``--readme`` rewrites the block
``drives-benchmark`` of ``docs/guide-drives.md``).
"""

from __future__ import annotations

import os

# one BLAS thread for premo and the baselines alike (set before numpy loads)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from premo.microagent.magnetic import ForceMap, MagneticSetup, force_torque
from premo.microagent.magnetic_drive import figure8, largest_speed, simulate, timed
from premo.microagent.vibration import (
    GRAVITY,
    VibrationAgent,
    base_acceleration,
    foot_velocity,
    sweep,
)


@dataclass(frozen=True)
class Row:
    """One line of the table."""

    task: str
    premo_s: float
    baseline: str = "-"
    baseline_s: float | None = None
    agreement: str = "-"


@dataclass(frozen=True)
class DirectForces(ForceMap):
    """A force map that asks magpylib at every call instead of interpolating (baseline)."""

    def forces(self, p: np.ndarray, theta: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        f, _, _ = force_torque(self.setup, np.atleast_2d(p), theta)
        return f[:, :2], self.setup.weight - f[:, 2]


def timed_call(fn: Callable[..., Any], *args: Any) -> tuple[float, Any]:
    """(seconds, value) of one call ``fn(*args)``."""
    t0 = time.perf_counter()
    value = fn(*args)
    return time.perf_counter() - t0, value


def magnetic_rows(share: float) -> list[Row]:
    """The map's build, the drive on the map and with magpylib, the largest speed."""
    rows = []
    path = figure8()
    part = path[: max(2, int(len(path) * share))]
    times = timed(part, 1e-3)
    for arrangement in ("vertical", "horizontal"):
        setup = MagneticSetup(arrangement=arrangement)
        t_build, fmap = timed_call(ForceMap.build, setup)
        _ = fmap.minima  # found once per map, outside the drives' timing
        direct = DirectForces(**{f.name: getattr(fmap, f.name) for f in fields(ForceMap)})
        object.__setattr__(direct, "minima", fmap.minima)
        t_map, on_map = timed_call(simulate, fmap, times, part)
        t_direct, exact = timed_call(simulate, direct, times, part)
        worst = (on_map.error.max() * 1e6, exact.error.max() * 1e6)
        rows.append(Row(f"{arrangement}: force map, 41 x 41 magpylib forces (once)", t_build))
        rows.append(
            Row(
                f"{arrangement}: drive, {share:.0%} of the figure-8 ({len(times)} way points)",
                t_map,
                "magpylib at every step",
                t_direct,
                f"max tracking error {worst[0]:.4g} vs {worst[1]:.4g} um",
            )
        )
        t_speed, v = timed_call(largest_speed, fmap, path)
        rows.append(Row(f"{arrangement}: largest speed ({v * 1e3:.4g} mm/s), 16 drives", t_speed))
    return rows


def default_vibration_agent() -> VibrationAgent:
    """The agent ``premo agent vibration sweep`` simulates with its defaults."""
    from premo.cli.agent_vibration import leg_modes, vibration_agent
    from premo.cli.main import build_parser

    args = build_parser().parse_args(["agent", "vibration", "sweep"])
    freqs, feet = leg_modes(args)
    agent: VibrationAgent = vibration_agent(args, freqs, feet)
    return agent


def integrated_speed(
    agent: VibrationAgent, freqs: np.ndarray, periods: int
) -> tuple[np.ndarray, np.ndarray]:
    """Drift speed (m/s) and ``omega`` (rad/s) at ``freqs`` from an explicit time
    integration of the body.

    Per unit mass, inertia ``M arm^2``, in the body frame: each sample the friction of every
    foot, ``-mu N w / sqrt(|w|^2 + eps^2)``, changes the body velocity; the mean over the
    last third of the periods is the drift.
    """
    s = agent.samples
    phase = 2 * math.pi * (np.arange(s) + 0.5) / s
    legs = len(agent.legs)
    contact = np.maximum(0.0, GRAVITY + base_acceleration(agent, phase)) / legs
    feet = np.array([[foot_velocity(agent, leg, f, phase) for leg in agent.legs] for f in freqs])
    pos = np.array([leg.position for leg in agent.legs], dtype=float)
    arm = float(np.max(np.hypot(*pos.T)))
    perp = np.column_stack([-pos[:, 1], pos[:, 0]]) / arm  # foot velocity per arm * omega
    dt = 1.0 / (freqs * s)
    z = np.zeros((len(freqs), 3))  # vx, vy, arm * omega
    total = np.zeros_like(z)
    keep = periods // 3
    for period in range(periods):
        for i in range(s):
            w = z[:, None, :2] + z[:, None, 2:] * perp + feet[:, :, :, i]
            slip = np.sqrt((w * w).sum(axis=-1) + agent.slip_scale**2)[..., None]
            force = -agent.friction * contact[i] * w / slip
            # the body frame turns at omega: Coriolis, d(v)/dt = F - omega x v
            omega = z[:, 2] / arm
            turn = np.column_stack([omega * z[:, 1], -omega * z[:, 0]])
            z[:, :2] += (force.sum(axis=1) + turn) * dt[:, None]
            z[:, 2] += (force * perp).sum(axis=(1, 2)) * dt
            if period >= periods - keep:
                total += z
    mean = total / (keep * s)
    return np.asarray(np.hypot(mean[:, 0], mean[:, 1])), mean[:, 2] / arm


def vibration_rows(periods: int) -> list[Row]:
    """premo's averaged drift against the time integration, at the speed peaks (the legs'
    modes and a third of the first) and at 4 frequencies between them."""
    agent = default_vibration_agent()
    modes = sorted({m.frequency for leg in agent.legs[:1] for m in leg.modes})
    peaks = np.array([modes[0] / 3, *modes])
    between = np.array([10e3, 14e3, 30e3, 40e3])
    rows = []
    for name, freqs in (("at the speed peaks", peaks), ("between the peaks", between)):
        t_premo, res = timed_call(sweep, agent, freqs)
        t_base, (speed, omega) = timed_call(integrated_speed, agent, freqs, periods)
        apart = float(np.max(np.abs(res.speed - speed) / speed))
        turn = float(np.max(np.abs(res.omega - omega) / np.abs(omega)))
        top = float(np.max(speed))
        rows.append(
            Row(
                f"vibration: drift {name}, {len(freqs)} frequencies",
                t_premo,
                f"time integration, {periods} periods",
                t_base,
                f"speed within {apart:.2%}, omega {turn:.2%} (up to {top * 1e6:.4g} um/s)",
            )
        )
    t_sweep, _ = timed_call(sweep, agent, np.linspace(1e3, 40e3, 157))
    rows.append(Row("vibration: the default sweep, 157 frequencies, 1-40 kHz", t_sweep))
    return rows


def lines(rows: list[Row]) -> list[str]:
    """The table as text."""
    out = [
        f"{'task':58} {'premo [s]':>9}  {'baseline':34} {'[s]':>7} {'ratio':>8}  agreement",
    ]
    for r in rows:
        base = f"{r.baseline_s:7.2f}" if r.baseline_s is not None else f"{'-':>7}"
        ratio = f"{r.premo_s / r.baseline_s:8.3f}" if r.baseline_s else f"{'-':>8}"
        out.append(f"{r.task:58} {r.premo_s:9.3f}  {r.baseline:34} {base} {ratio}  {r.agreement}")
    return out


def markdown(rows: list[Row]) -> str:
    """The documentation's table (times marked as measured, so checks ignore them)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
    import readme_blocks as rb

    body = []
    for r in rows:
        base = rb.timing(f"{r.baseline_s:.2f}") if r.baseline_s is not None else "-"
        ratio = rb.timing(f"{r.premo_s / r.baseline_s:.3f}") if r.baseline_s else "-"
        body.append([r.task, rb.timing(f"{r.premo_s:.3f}"), r.baseline, base, ratio, r.agreement])
    return rb.table(
        ["task", "premo [s]", "baseline", "baseline [s]", "premo / baseline", "agreement"],
        ["l", "r", "l", "r", "r", "l"],
        body,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter baselines")
    parser.add_argument("--readme", action="store_true", help="rewrite the docs' table")
    args = parser.parse_args()
    rows = magnetic_rows(0.05 if args.quick else 0.1)
    rows += vibration_rows(300 if args.quick else 600)
    print("\n".join(lines(rows)))
    if args.readme:
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        readme_blocks.write({"drives-benchmark": markdown(rows)})


if __name__ == "__main__":
    main()
