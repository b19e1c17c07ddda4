"""Write the example measurement files (seeded):

- puma560_measurements.csv: 50 poses of a Puma 560 whose screws deviate from
  puma560_toleranced.yaml within its tolerances, encoders +/- 1 urad, a laser tracker
  +/- 10 um per axis (the true vector in puma560_true.txt);
- planar_measurements.csv: 12 poses of planar_arm.yaml, encoders +/- 5 urad, a camera
  +/- 5 um, and planar_outlier.csv, the same with one point 0.2 mm off (line 6).

    python examples/calibration/make_measurements.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from premo.design.calibration import CalibrationProblem
from premo.design.calibration_data import simulate, write_measurements
from premo.kinematics.chain import load_model

HERE = Path(__file__).parent


def _true(problem: CalibrationProblem, rng: np.random.Generator) -> np.ndarray:
    """A true parameter vector drawn in the priors (axes normalised)."""
    true = problem.chain.nominal_parameters
    free = list(problem.layout.free)
    true[free] = problem.prior.lo + (problem.prior.hi - problem.prior.lo) * rng.random(len(free))
    for axis in problem.layout.axes:
        true[list(axis)] /= np.linalg.norm(true[list(axis)])
    return true


def planar() -> None:
    chain = load_model(HERE / "planar_arm.yaml")
    problem = CalibrationProblem(chain)
    rng = np.random.default_rng(2)
    true = _true(problem, rng)
    data = simulate(chain, true, rng.uniform(-np.pi, np.pi, (12, 2)), 5e-6, 0.005, rng)
    tol = np.array([5e-6, 0.005])
    write_measurements(HERE / "planar_measurements.csv", chain.model, data, tol)
    data.y[4, 0] += 0.2
    write_measurements(HERE / "planar_outlier.csv", chain.model, data, tol)


def main() -> None:
    planar()
    chain = load_model(HERE / "puma560_toleranced.yaml")
    problem = CalibrationProblem(chain)
    rng = np.random.default_rng(560)
    true = chain.nominal_parameters
    free = list(problem.layout.free)
    true[free] = problem.prior.lo + (problem.prior.hi - problem.prior.lo) * rng.random(len(free))
    for axis in problem.layout.axes:
        true[list(axis)] /= np.linalg.norm(true[list(axis)])
    configs = rng.uniform(-np.pi, np.pi, (50, chain.n_joints))
    data = simulate(chain, true, configs, 1e-6, 0.01, rng)
    write_measurements(HERE / "puma560_measurements.csv", chain.model, data, np.array([1e-6, 0.01]))
    np.savetxt(HERE / "puma560_true.txt", true[free], header=" ".join(problem.names))


if __name__ == "__main__":
    main()
