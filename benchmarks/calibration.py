"""Benchmark: guaranteed calibration of the Puma 560's 6 x 6 screw parameters.

The model is ``examples/calibration/puma560_toleranced.yaml`` (axes +/- 0.002, points
+/- 0.5 mm: 36 free parameters); the data are simulated from a seeded true vector within
those priors, encoders +/- 1 urad, a tracker +/- 10 um, at M random configurations. For
each M, prints the seconds of the least-squares fit (the baseline, same process), of the
contraction sweeps alone and with the final linear-programming sweeps, their ratio to the
baseline, the mean contracted/prior width over the 30 parameters the positions determine
(a point may slide along its own axis: 6 stay at the prior) and whether the true vector is
inside (it must be).

    .venv/bin/python benchmarks/calibration.py [--quick] [--json]

The issue's target: 50 positions in at most 30 s on 2 cores.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from premo.design.calibration import CalibrationProblem
from premo.design.calibration_data import simulate
from premo.design.calibration_ls import least_squares_fit
from premo.design.calibration_run import calibrate
from premo.kinematics.chain import load_model

MODEL = Path(__file__).resolve().parents[1] / "examples" / "calibration" / "puma560_toleranced.yaml"


def _case(m: int) -> dict[str, Any]:
    chain = load_model(MODEL)
    problem = CalibrationProblem(chain)
    rng = np.random.default_rng(16)
    true = chain.nominal_parameters
    free = list(problem.layout.free)
    prior = problem.prior
    true[free] = prior.lo + (prior.hi - prior.lo) * rng.random(problem.nf)
    for axis in problem.layout.axes:
        true[list(axis)] /= np.linalg.norm(true[list(axis)])
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (m, 6)), 1e-6, 0.01, rng)
    t0 = time.perf_counter()
    least_squares_fit(problem, data)
    base = time.perf_counter() - t0
    row: dict[str, Any] = {"measurements": m, "least_squares_s": base}
    for label, polish in (("sweeps", 0), ("sweeps+lp", 2)):
        t0 = time.perf_counter()
        res = calibrate(problem, data, polish=polish)
        sec = time.perf_counter() - t0
        ratio = res.shrink()
        seen = ratio < 1.0
        inside = bool(np.all((res.box.lo <= true[free]) & (true[free] <= res.box.hi)))
        row[label] = {
            "seconds": sec,
            "ratio_to_ls": sec / base,
            "sweeps": res.sweeps,
            "determined": int(seen.sum()),
            "mean_width_ratio": float(ratio[seen].mean()),
            "true_inside": inside,
        }
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="50 measurements only")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    args = ap.parse_args()
    rows = [_case(m) for m in ((50,) if args.quick else (25, 50))]
    if args.json:
        print(json.dumps(rows))
        return
    print(
        "| M | least squares s | method | seconds | ratio to LS | sweeps | determined "
        "| mean width / prior | true inside |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        for label in ("sweeps", "sweeps+lp"):
            c = r[label]
            print(
                f"| {r['measurements']} | {r['least_squares_s']:.2f} | {label} | "
                f"{c['seconds']:.1f} | {c['ratio_to_ls']:.0f} | {c['sweeps']} | "
                f"{c['determined']}/36 | {c['mean_width_ratio']:.4f} | {c['true_inside']} |"
            )


if __name__ == "__main__":
    main()
