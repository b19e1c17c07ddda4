"""Monte Carlo verification of pose bounds.

Parameter vectors are drawn uniformly from the chain's parameter box, plus corners of the box
(all of them up to 2**12, a random selection beyond), and pushed through the float version of
the same chain code that the bounds evaluate on intervals. Any sample outside a bound would
be a defect; the sample hull lies inside the true reachable hull, so ``bound width / sample
hull width`` is an upper estimate of the bound's overestimation.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from premo.interval import Interval
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain

MAX_ALL_CORNERS = 12


@dataclass(frozen=True)
class MonteCarlo:
    """Samples of the reachable poses for a batch of configurations.

    Attributes
    ----------
    positions : ndarray, shape (N, S, 3)
        End-effector points, model length unit.
    orientation_errors : ndarray, shape (N, S, 3)
        Rotation vectors of ``R R_nominal^T``, rad.
    transforms : ndarray, shape (N, S, 4, 4)
    """

    positions: npt.NDArray[np.float64]
    orientation_errors: npt.NDArray[np.float64]
    transforms: npt.NDArray[np.float64]

    @property
    def samples(self) -> int:
        """Samples per configuration."""
        return int(self.positions.shape[1])

    def hull(self) -> Interval:
        """Position hull of the samples, shape (N, 3)."""
        return Interval(self.positions.min(axis=1), self.positions.max(axis=1))

    def outside(
        self,
        position: Interval,
        orientation: Interval | None = None,
        transform: Interval | None = None,
    ) -> npt.NDArray[np.intp]:
        """Number of samples per configuration outside the given bounds, shape (N,)."""
        bad = np.any(
            (self.positions < position.lo[:, None]) | (self.positions > position.hi[:, None]),
            axis=-1,
        )
        if orientation is not None:
            bad |= np.any(
                (self.orientation_errors < orientation.lo[:, None])
                | (self.orientation_errors > orientation.hi[:, None]),
                axis=-1,
            )
        if transform is not None:
            bad |= np.any(
                (self.transforms < transform.lo[:, None])
                | (self.transforms > transform.hi[:, None]),
                axis=(-1, -2),
            )
        return np.sum(bad, axis=1)

    def overestimation(self, position: Interval) -> npt.NDArray[np.float64]:
        """``bound width / sample-hull width`` per axis, shape (N, 3); NaN where the hull
        has zero width (up to rounding)."""
        h = self.hull()
        hw = h.hi - h.lo
        bw = position.hi - position.lo
        # a hull width at rounding level (an axis the samples do not move along) says
        # nothing about tightness
        scale = np.max(np.maximum(np.abs(h.lo), np.abs(h.hi)), axis=-1, keepdims=True)
        real = hw > 1e-12 * np.maximum(scale, 1e-300)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(real, bw / np.where(real, hw, 1.0), np.nan)


def sample_parameters(
    chain: Chain, samples: int, rng: np.random.Generator | int | None = 0, corners: bool = True
) -> npt.NDArray[np.float64]:
    """Parameter vectors in the box: ``samples`` uniform draws plus corners, (S, n)."""
    gen = np.random.default_rng(rng)
    lo, hi = chain.lo, chain.hi
    draws = lo + (hi - lo) * gen.random((samples, chain.n_parameters))
    # a fixed number (no tolerance) is its nearest float, not a draw over its ulp-wide box
    fixed = ~chain.toleranced
    draws[:, fixed] = chain.nominal_parameters[fixed]
    if not corners:
        return draws
    free = np.flatnonzero(chain.toleranced)
    if len(free) <= MAX_ALL_CORNERS:
        bits = np.array(list(itertools.product((0, 1), repeat=len(free))), dtype=bool)
    else:
        bits = gen.random((2**MAX_ALL_CORNERS, len(free))) < 0.5
    corner = np.repeat(chain.nominal_parameters[None, :], len(bits), axis=0)
    corner[:, free] = np.where(bits, hi[free], lo[free])
    return np.concatenate([draws, corner], axis=0)


def rotation_vectors(r: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Rotation vectors (axis * angle, rad) of rotation matrices (..., 3, 3)."""
    skew = 0.5 * np.stack(
        [r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]],
        axis=-1,
    )
    s = np.linalg.norm(skew, axis=-1)
    c = 0.5 * (np.trace(r, axis1=-2, axis2=-1) - 1.0)
    ang = np.arctan2(s, c)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s > 1e-300, ang / np.where(s > 1e-300, s, 1.0), 1.0)
    return skew * f[..., None]


def monte_carlo(
    chain: Chain,
    configs: npt.ArrayLike | None = None,
    samples: int = 1000,
    rng: np.random.Generator | int | None = 0,
    parameters: npt.ArrayLike | None = None,
) -> MonteCarlo:
    """Sample reachable poses at each configuration.

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's configurations by default.
    samples : int
        Uniform draws from the parameter box (corners are added, see
        :func:`sample_parameters`).
    rng : Generator or seed
    parameters : array_like, shape (S, n_parameters), optional
        Use these parameter vectors instead of drawing (internal units).
    """
    Q = chain.configs_internal(configs)
    P = (
        sample_parameters(chain, samples, rng)
        if parameters is None
        else np.asarray(parameters, dtype=np.float64)
    )
    n, s = Q.shape[0], P.shape[0]
    rot, t = chain.pose(fp, P[None, :, :], Q[:, None, :])
    # entries that are exact constants (identity rotations of prismatic joints) broadcast
    R = np.stack(
        [np.stack([np.broadcast_to(e, (n, s)) for e in row], axis=-1) for row in rot], axis=-2
    )
    tv = np.stack([np.broadcast_to(e, (n, s)) for e in t], axis=-1)
    Rn = _nominal_rotations(chain, Q)
    err = rotation_vectors(R @ np.swapaxes(Rn, -1, -2)[:, None])
    T = np.zeros((n, s, 4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = tv
    T[..., 3, 3] = 1.0
    return MonteCarlo(positions=np.array(tv), orientation_errors=err, transforms=T)


def _nominal_rotations(chain: Chain, Q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    rot, _ = chain.pose(fp, chain.nominal_parameters, Q)
    n = Q.shape[0]
    return np.stack(
        [np.stack([np.broadcast_to(e, (n,)) for e in row], axis=-1) for row in rot], axis=-2
    )
