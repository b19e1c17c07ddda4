"""Monte Carlo verification of pose bounds.

Parameter vectors are drawn uniformly from the chain's parameter box, plus corners of the box
(all of them up to 2**12, a random selection beyond), and pushed through the float version of
the same chain code that the bounds evaluate on intervals. Any sample outside a bound would
be a defect; the sample hull lies inside the true reachable hull, so ``bound width / sample
hull width`` is an upper estimate of the bound's overestimation.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.pose import batched, nominal_rotations
from premo.interval import Interval
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain

#: up to this many toleranced parameters, every corner of the box is sampled
MAX_ALL_CORNERS = 12
#: a sample-hull width below this fraction of the position's magnitude is rounding noise
HULL_NOISE = 1e-9
#: parameter vectors per batch of :func:`check_bounds` (memory: configs x batch x 16 floats)
CHUNK = 20_000
#: positions per configuration :func:`check_bounds` keeps (for plots)
KEEP_POINTS = 4000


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
        """:func:`overestimation` of the position bound against the sample hull."""
        return overestimation(position, self.hull())


def overestimation(bound: Interval, hull: Interval) -> npt.NDArray[np.float64]:
    """``bound width / sample-hull width`` per configuration and axis, shape (N, 3): an
    upper estimate of the bound's overestimation (the hull lies inside the reachable set).

    NaN where the hull is flat: a width of zero or at rounding-noise level, below
    :data:`HULL_NOISE` times the largest magnitude of the configuration's hull (an axis
    the samples do not move along says nothing about tightness).
    """
    hw = hull.hi - hull.lo
    bw = bound.hi - bound.lo
    scale = np.max(np.maximum(np.abs(hull.lo), np.abs(hull.hi)), axis=-1, keepdims=True)
    real = hw > HULL_NOISE * np.maximum(scale, 1.0)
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


def sample_poses(
    chain: Chain,
    P: npt.NDArray[np.float64],
    Q: npt.NDArray[np.float64],
    rnom: npt.NDArray[np.float64],
) -> MonteCarlo:
    """The poses of parameter vectors P (S, n) at configurations Q (N, n_joints), internal
    units; ``rnom`` (N, 3, 3) the nominal rotations (:func:`~premo.analysis.pose.nominal_rotations`)
    the orientation errors are taken against."""
    shape = (Q.shape[0], P.shape[0])
    rot, t = chain.pose(fp, P[None, :, :], Q[:, None, :])
    R = np.stack([batched(row, shape) for row in rot], axis=-2)
    tv = batched(t, shape)
    err = rotation_vectors(R @ np.swapaxes(rnom, -1, -2)[:, None])
    T = np.zeros((*shape, 4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = tv
    T[..., 3, 3] = 1.0
    return MonteCarlo(positions=tv, orientation_errors=err, transforms=T)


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
    return sample_poses(chain, P, Q, nominal_rotations(chain, Q))


@dataclass
class BoundsCheck:
    """A Monte Carlo check of pose bounds (:func:`check_bounds`).

    Attributes
    ----------
    samples : int
        Parameter vectors per configuration (uniform draws plus box corners).
    outside : ndarray, shape (N,)
        Samples outside the position, orientation or transform bound.
    hull_lo, hull_hi : ndarray, shape (N, 3)
        The sample hull of the positions.
    points : ndarray, shape (N, S', 3)
        The first positions (at most ``keep`` per configuration), for plots.
    orientation_lo, orientation_hi : ndarray, shape (N, 3), optional
        The sample hull of the orientation errors (rad).
    orientation_points : ndarray, shape (N, S', 3), optional
        The orientation errors of :attr:`points` (rad).
    """

    samples: int
    outside: npt.NDArray[np.intp]
    hull_lo: npt.NDArray[np.float64]
    hull_hi: npt.NDArray[np.float64]
    points: npt.NDArray[np.float64]
    orientation_lo: npt.NDArray[np.float64] | None = None
    orientation_hi: npt.NDArray[np.float64] | None = None
    orientation_points: npt.NDArray[np.float64] | None = None

    def overestimation(self, position: Interval) -> npt.NDArray[np.float64]:
        """:func:`overestimation` of the position bound against the sample hull."""
        return overestimation(position, Interval(self.hull_lo, self.hull_hi))


def check_bounds(
    chain: Chain,
    bounds: Any,
    samples: int,
    rng: np.random.Generator | int | None = 0,
    progress: Callable[[int], object] | None = None,
    chunk: int = CHUNK,
    keep: int = KEEP_POINTS,
) -> BoundsCheck:
    """Count the samples outside ``bounds`` (a :class:`~premo.analysis.bounds.Bounds`).

    ``samples`` uniform parameter vectors (and the box corners, in the first batch) are
    pushed through the point kinematics at the bounds' configurations in batches of
    ``chunk``; ``progress``, if given, is called with each batch's size.
    """
    Q = chain.configs_internal(bounds.configs)
    gen = np.random.default_rng(rng)
    n = Q.shape[0]
    rnom = nominal_rotations(chain, Q)
    outside = np.zeros(n, dtype=np.intp)
    lo, olo = np.full((n, 3), np.inf), np.full((n, 3), np.inf)
    hi, ohi = np.full((n, 3), -np.inf), np.full((n, 3), -np.inf)
    kept: list[npt.NDArray[np.float64]] = []
    kept_err: list[npt.NDArray[np.float64]] = []
    total = done = 0
    while done < samples:
        batch = min(chunk, samples - done)
        P = sample_parameters(chain, batch, gen, corners=done == 0)
        mc = sample_poses(chain, P, Q, rnom)
        outside += mc.outside(bounds.position, bounds.orientation_error, bounds.transform)
        lo = np.minimum(lo, mc.positions.min(axis=1))
        hi = np.maximum(hi, mc.positions.max(axis=1))
        olo = np.minimum(olo, mc.orientation_errors.min(axis=1))
        ohi = np.maximum(ohi, mc.orientation_errors.max(axis=1))
        have = sum(k.shape[1] for k in kept)
        if have < keep:
            kept.append(mc.positions[:, : keep - have])
            kept_err.append(mc.orientation_errors[:, : keep - have])
        total += P.shape[0]
        done += batch
        if progress is not None:
            progress(batch)
    points, errors = np.concatenate(kept, axis=1), np.concatenate(kept_err, axis=1)
    return BoundsCheck(total, outside, lo, hi, points, olo, ohi, errors)
