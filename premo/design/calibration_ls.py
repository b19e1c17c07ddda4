"""Least-squares calibration on the same data, for comparison with the guaranteed set.

:func:`least_squares_fit` runs :func:`scipy.optimize.least_squares` on the free parameters
(the nuisance parameters at their nominal values, the joints at their commanded values) and
gives the estimate with the usual ``3 sigma`` box from the Gauss-Newton covariance
``s^2 (J^T J)^-1``. Directions the data cannot see (a point moved along its own axis, the
length of an axis vector) make ``J^T J`` singular; a parameter with a component along them
gets an infinite sigma. :func:`check_estimate` says whether the estimate lies in the
guaranteed set: outside its box, proven inconsistent with some measurement, or not
excluded.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from premo.design.calibration import CalibrationProblem
from premo.design.calibration_data import Measurements
from premo.interval import Interval
from premo.interval.ctx import fp

Float = NDArray[np.float64]

__all__ = ["LeastSquares", "check_estimate", "compare", "least_squares_fit"]


@dataclass(frozen=True)
class LeastSquares:
    """Estimate (free parameters, axes normalised), its sigmas (inf where the data do not
    determine it), the RMS residual (model length unit) and where it lies."""

    estimate: Float
    sigma: Float
    rms: float
    verdict: str

    def box3(self) -> tuple[Float, Float]:
        """The ``estimate +- 3 sigma`` box."""
        return self.estimate - 3 * self.sigma, self.estimate + 3 * self.sigma

    def to_dict(self) -> dict[str, Any]:
        lo, hi = self.box3()

        def num(a: Float) -> list[float | None]:
            return [float(v) if np.isfinite(v) else None for v in a]

        return {
            "estimate": num(self.estimate),
            "sigma": num(self.sigma),
            "box_3sigma": {"lo": num(lo), "hi": num(hi)},
            "rms_residual": self.rms,
            "in_guaranteed_set": self.verdict,
        }


def _normalise_axes(problem: CalibrationProblem, x: Float) -> Float:
    out = x.copy()
    for axis in problem.layout.axes:
        if axis[0] in problem.layout.free:
            cols = [problem.layout.free.index(c) for c in axis]
            out[cols] = out[cols] / np.linalg.norm(out[cols])
    return out


def _orientations(data: Measurements) -> tuple[Float | None, float]:
    """The measured rotations (M, 9) and the weight that makes an entry's error bound
    count as much as a coordinate's (None without orientations)."""
    if data.rpy is None or data.r_lo is None or data.r_hi is None:
        return None, 1.0
    from scipy.spatial.transform import Rotation

    measured = Rotation.from_euler("xyz", data.rpy).as_matrix().reshape(-1, 9)
    e = float(np.mean(data.r_hi - data.r_lo)) / 2
    pos = float(np.mean(data.y_hi - data.y_lo)) / 2
    return measured, pos / e if e > 0 else 1.0


def least_squares_fit(problem: CalibrationProblem, data: Measurements) -> Float:
    """The least-squares estimate of the free parameters and its sigmas, as one array
    ``(2, nf)`` (estimate, sigma)."""
    chain = problem.chain
    free = list(problem.layout.free)
    base = chain.nominal_parameters

    x0 = base[free]
    scale = np.maximum(0.5 * (chain.hi[free] - chain.lo[free]), 1e-12)
    measured, weight = _orientations(data)

    def residuals(x: Float) -> Float:
        p = base.copy()
        p[free] = x
        pos = chain.position(fp, p[None, :], data.q)
        res = np.stack([np.broadcast_to(c, (len(data),)) for c in pos], -1) - data.y
        parts = [res.ravel()]
        if measured is not None:
            rot, _ = chain.pose(fp, p[None, :], data.q)
            r = np.stack([np.broadcast_to(c, (len(data),)) for row in rot for c in row], -1)
            parts.append(weight * (r - measured).ravel())
        # a faint pull to the nominal holds the directions the data do not see there
        return np.concatenate([*parts, 1e-4 * (x - x0) / scale])

    fit = optimize.least_squares(residuals, x0, x_scale=scale, method="trf", xtol=1e-14)
    n = len(free)
    jac = np.asarray(fit.jac)[:-n]
    n_res = jac.shape[0]
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    keep = s > s[0] * 1e-7 if s.size else np.zeros(0, dtype=bool)
    dof = max(n_res - int(keep.sum()), 1)
    s2 = float(fit.fun[:-n] @ fit.fun[:-n]) / dof
    v = vt[keep].T
    var = s2 * np.sum((v / s[keep]) ** 2, axis=1)
    null = vt[~keep]
    seen = np.linalg.norm(null, axis=0) < 1e-3 if null.size else np.ones(n, dtype=bool)
    sigma = np.where(seen, np.sqrt(var), np.inf)
    return np.stack([_normalise_axes(problem, fit.x), sigma])


def check_estimate(
    problem: CalibrationProblem, data: Measurements, box: Interval, estimate: Float
) -> str:
    """``"outside the guaranteed box"``, ``"proven inconsistent"`` (with some measurement,
    for every nuisance and joint value in their boxes) or ``"not excluded"``."""
    if np.isnan(box.lo).any() or not np.all((box.lo <= estimate) & (estimate <= box.hi)):
        return "outside the guaranteed box"
    point = Interval(estimate.copy(), estimate.copy())
    rows = problem.contract_rows(problem.rows(point, data), data)
    if np.isnan(rows.lo).any():
        return "proven inconsistent"
    return "not excluded"


def compare(problem: CalibrationProblem, data: Measurements, box: Interval) -> LeastSquares:
    """Least squares beside the guaranteed ``box``."""
    est, sigma = least_squares_fit(problem, data)
    chain = problem.chain
    p = chain.nominal_parameters
    p[list(problem.layout.free)] = est
    pos = chain.position(fp, p[None, :], data.q)
    res = np.stack([np.broadcast_to(c, (len(data),)) for c in pos], -1) - data.y
    rms = float(np.sqrt(np.mean(np.sum(res**2, axis=1))))
    return LeastSquares(est, sigma, rms, check_estimate(problem, data, box, est))
