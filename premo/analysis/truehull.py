"""A near-true hull of the reachable poses: points actually reached, searched for the extremes.

Uniform samples of a box of ``m`` parameters understate the hull of the reachable set: the
spread of a sum of ``m`` independent terms grows like ``sqrt(m)``, the hull like ``m``, so
``bound / sample hull`` flatters a loose bound. This module searches for the extreme points
of every output coordinate instead (the end-effector position x, y, z and the three
components of the orientation error, the rotation vector of ``R R_nominal^T``, rad, as
:class:`~premo.analysis.bounds.Bounds` reports them), for each configuration:

1. the corner that the sign of each parameter's secant over its range picks (the float
   Jacobian's sign at the centre, measured over the whole width: ``f(hi_j) - f(lo_j)`` with
   the other parameters at their midpoints);
2. from it, from the best of the sampled points and from random corners, a compass search
   over the box: every round tries, for every free parameter, its two ends and the current
   value plus and minus a step, keeps the combined move of all improving coordinates if it
   beats the best single move (the best single one otherwise), and halves the steps when
   nothing improves (so interior extremes, where a parameter enters quadratically, are found
   too);
3. the uniform samples and box corners of :func:`premo.analysis.montecarlo.sample_parameters`.

Every value reported is the float pose of a parameter vector inside the box, so the result
is an inner estimate: a sound bound must contain it (up to the float evaluation's own
rounding, a few ulps of the pose). ``bound width / near-hull width`` is then an upper
estimate of a bound's overestimation that does not shrink with the number of parameters the
way the sample hull's does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from premo.analysis.montecarlo import overestimation as _ratio
from premo.analysis.montecarlo import rotation_vectors, sample_parameters
from premo.analysis.pose import batched, nominal_rotations
from premo.interval import Interval
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain


class _Bounded(Protocol):
    """What :meth:`NearHull.overestimation` reads of a
    :class:`~premo.analysis.bounds.Bounds` (which imports this module through ``auto``)."""

    position: Interval
    orientation_error: Interval


Float = npt.NDArray[np.float64]

#: output coordinates searched: position x, y, z and the orientation error's three
#: components
N_OUT = 6
#: uniform samples by default
SAMPLES = 1000
#: search starts per extreme by default: the secant corner, the best sample, random corners
STARTS = 3
#: compass-search rounds at most
ROUNDS = 40
#: the search stops once every step is below this fraction of its parameter's width
MIN_STEP = 1.0 / 256


@dataclass(frozen=True)
class NearHull:
    """Near-true hull of the reachable poses (see the module docstring).

    Attributes
    ----------
    configs : ndarray, shape (N, n_joints)
        Model units.
    position : Interval, shape (N, 3)
        Inner estimate of the position hull: every endpoint is a reached point.
    orientation_error : Interval, shape (N, 3)
        Inner estimate of the orientation error's hull (rad).
    arg_lo, arg_hi : ndarray, shape (N, 6, n_parameters)
        The parameter vectors (internal units) reaching each coordinate's lower and upper
        end (position x, y, z, then the orientation error's components).
    evaluations : int
        Float pose evaluations spent.
    """

    configs: Float
    position: Interval
    orientation_error: Interval
    arg_lo: Float
    arg_hi: Float
    evaluations: int

    def overestimation(self, bounds: _Bounded) -> Float:
        """``bound width / near-hull width`` for ``bounds`` (a
        :class:`~premo.analysis.bounds.Bounds` of the same configurations), shape (N, 6):
        position x, y, z, then orientation; NaN where the hull is flat (see
        :func:`premo.analysis.montecarlo.overestimation`)."""
        pos = _ratio(bounds.position, self.position)
        ori = _ratio(bounds.orientation_error, self.orientation_error)
        return np.concatenate([pos, ori], axis=-1)


def outputs(chain: Chain, P: Float, Q: Float, rnom: Float, skew: bool = False) -> Float:
    """Position and orientation error of parameter vectors P (N, K, n) at configurations
    Q (N, n_joints), internal units, against nominal rotations ``rnom`` (N, 3, 3):
    shape (N, K, 6). ``skew``: the orientation as the skew part of ``D = R R_nominal^T``
    (``sin(angle) * axis``, what the bounds enclose before the rotation vector) instead of
    the rotation vector."""
    shape = P.shape[:2]
    rot, t = chain.pose(fp, P, Q[:, None, :])
    R = np.stack([batched(row, shape) for row in rot], axis=-2)
    D = R @ np.swapaxes(rnom, -1, -2)[:, None]
    if skew:
        err = 0.5 * np.stack(
            [D[..., 2, 1] - D[..., 1, 2], D[..., 0, 2] - D[..., 2, 0], D[..., 1, 0] - D[..., 0, 1]],
            axis=-1,
        )
    else:
        err = rotation_vectors(D)
    return np.concatenate([batched(t, shape), err], axis=-1)


def _gridded(cur: Float, lo: Float, hi: Float, step: Float) -> Float:
    """The compass candidates of rows ``cur`` (R, m) with steps ``step`` (R, m): for every
    parameter, its two ends and the current value plus and minus its step (clipped), the
    others unchanged: shape (R, 4 m, m), parameter-major."""
    r, m = cur.shape
    vals = np.stack(
        [
            np.broadcast_to(lo, (r, m)),
            np.broadcast_to(hi, (r, m)),
            np.minimum(cur + step, hi),
            np.maximum(cur - step, lo),
        ],
        axis=-1,
    )  # (R, m, 4)
    cand = np.repeat(cur[:, None, :], 4 * m, axis=1).reshape(r, m, 4, m)
    idx = np.arange(m)
    cand[:, idx, :, idx] = vals.transpose(1, 0, 2)
    return cand.reshape(r, 4 * m, m)


class _Search:
    """Searches for the extremes as flat rows: row ``r`` maximises
    ``sign[r] * f[coord[r]]`` at configuration ``Q[r]`` (internal units) over the free
    parameters ``free``, the others at their nominal values."""

    def __init__(
        self,
        chain: Chain,
        free: npt.NDArray[np.intp],
        skew: bool = False,
        min_step: float = MIN_STEP,
    ) -> None:
        self.chain, self.free, self.skew, self.min_step = chain, free, skew, min_step
        self.lo, self.hi = chain.lo[free], chain.hi[free]
        self.base = chain.nominal_parameters
        self.evaluations = 0

    def full(self, X: Float) -> Float:
        """Free-parameter vectors (..., m) completed with the fixed ones' nominal values."""
        P = np.broadcast_to(self.base, (*X.shape[:-1], self.base.size)).copy()
        P[..., self.free] = X
        return P

    def f(self, X: Float, Q: Float, rnom: Float) -> Float:
        """Outputs (R, K, 6) of free-parameter vectors X (R, K, m) at Q (R, n_joints)."""
        self.evaluations += X.shape[0] * X.shape[1]
        return outputs(self.chain, self.full(X), Q, rnom, self.skew)

    def secant_corners(self, Q: Float, rnom: Float) -> Float:
        """Per configuration (N) and objective, the corner each parameter's secant sign
        picks: shape (N, 12, m), objective ``2c`` minimising coordinate ``c``, ``2c + 1``
        maximising it. A parameter without effect stays at its midpoint."""
        m = self.free.size
        mid = 0.5 * (self.lo + self.hi)
        X = np.repeat(mid[None], 2 * m, axis=0)
        X[np.arange(m), np.arange(m)] = self.lo
        X[m + np.arange(m), np.arange(m)] = self.hi
        y = self.f(np.broadcast_to(X, (Q.shape[0], 2 * m, m)), Q, rnom)
        slope = np.swapaxes(y[:, m:] - y[:, :m], 1, 2)[:, :, None, :]  # (N, 6, 1, m)
        up = slope * np.array([-1.0, 1.0])[None, None, :, None]  # (N, 6, 2, m)
        corner = np.where(up > 0, self.hi, np.where(up < 0, self.lo, mid))
        return corner.reshape(Q.shape[0], 2 * N_OUT, m)

    def compass(
        self, X: Float, Q: Float, rnom: Float, coord: npt.NDArray[np.intp], sign: Float
    ) -> tuple[Float, Float]:
        """Compass search from rows X (R, m) (see the module docstring); returns the final
        rows and their objective values (R,)."""
        rows = np.arange(X.shape[0])
        width = self.hi - self.lo

        def score(Y: Float, sel: npt.NDArray[np.intp]) -> Float:
            return sign[sel, None] * Y[np.arange(sel.size), :, coord[sel]]

        cur = X.copy()
        val = score(self.f(cur[:, None], Q, rnom), rows)[:, 0]
        frac = np.full(X.shape[0], 0.25)
        for _ in range(ROUNDS):
            act = np.flatnonzero(frac >= self.min_step)
            if act.size == 0:
                break
            m = cur.shape[1]
            cand = _gridded(cur[act], self.lo, self.hi, frac[act, None] * width)
            s = score(self.f(cand, Q[act], rnom[act]), act)  # (A, 4m)
            best_k = np.argmax(s.reshape(act.size, m, 4), axis=-1)  # per parameter
            best_v = np.take_along_axis(s.reshape(act.size, m, 4), best_k[..., None], -1)[..., 0]
            noise = 1e-13 * np.maximum(np.abs(val[act]), 1.0)
            gain = best_v - val[act, None]
            single = np.argmax(s, axis=1)
            comb = cur[act].copy()
            better = gain > noise[:, None]
            picked = cand.reshape(act.size, m, 4, m)[
                np.arange(act.size)[:, None], np.arange(m)[None], best_k, np.arange(m)[None]
            ]
            comb = np.where(better, picked, comb)
            cval = score(self.f(comb[:, None], Q[act], rnom[act]), act)[:, 0]
            sval = s[np.arange(act.size), single]
            take_comb = (cval >= sval) & (cval > val[act] + noise)
            take_single = ~take_comb & (sval > val[act] + noise)
            new = np.where(
                take_comb[:, None],
                comb,
                np.where(take_single[:, None], cand[np.arange(act.size), single], cur[act]),
            )
            cur[act] = new
            val[act] = np.where(take_comb, cval, np.where(take_single, sval, val[act]))
            frac[act] = np.where(take_comb | take_single, frac[act], 0.5 * frac[act])
        return cur, val


def _objectives(n: int, starts: int) -> tuple[npt.NDArray[np.intp], Float]:
    """Coordinate and sign of each flat row of ``n`` configurations x 12 objectives x
    ``starts`` starts."""
    obj = np.tile(np.repeat(np.arange(2 * N_OUT), starts), n)
    return obj // 2, np.where(obj % 2 == 1, 1.0, -1.0)


def extremes(
    chain: Chain,
    Q: Float,
    *,
    samples: int = SAMPLES,
    starts: int = STARTS,
    seed: int = 0,
    skew: bool = False,
    min_step: float = MIN_STEP,
) -> tuple[Float, Float, int]:
    """The search of :func:`near_hull` at configurations Q (N, n_joints), internal units.

    Returns
    -------
    values : ndarray, shape (N, 12)
        Per coordinate ``c`` (position x, y, z, then orientation: the rotation vector, or
        the skew with ``skew``), ``-lo`` at ``2c`` and ``hi`` at ``2c + 1``.
    args : ndarray, shape (N, 12, n_parameters)
        The parameter vectors reaching them.
    evaluations : int
        Float pose evaluations spent.

    ``min_step``: the compass search stops once its steps are below this fraction of the
    parameters' widths.
    """
    n = len(Q)
    rnom = nominal_rotations(chain, Q)
    free = np.flatnonzero(chain.toleranced)
    search = _Search(chain, free, skew, min_step)
    P = sample_parameters(chain, samples, seed)  # (S, n_parameters)
    Y = outputs(chain, np.broadcast_to(P, (n, *P.shape)), Q, rnom, skew)  # (N, S, 6)
    search.evaluations += Y.shape[0] * Y.shape[1]
    sign = np.where(np.arange(2 * N_OUT) % 2 == 1, 1.0, -1.0)
    sy = np.repeat(Y, 2, axis=-1) * sign  # (N, S, 12): objective values of the samples
    s_arg = np.argmax(sy, axis=1)  # (N, 12)
    best_val = np.take_along_axis(sy, s_arg[:, None], 1)[:, 0]
    best_arg = P[s_arg]  # (N, 12, n_parameters)
    if free.size and starts >= 1:
        k = max(int(starts), 1)
        x0 = [search.secant_corners(Q, rnom)]
        if k >= 2:
            x0.append(best_arg[..., free])
        if k >= 3:
            bits = np.random.default_rng(seed).random((n, 2 * N_OUT, k - 2, free.size)) < 0.5
            x0.append(np.where(bits, search.hi, search.lo))
        X = np.concatenate([x[:, :, None] if x.ndim == 3 else x for x in x0], axis=2)
        coord, sgn = _objectives(n, k)
        rows = np.repeat(np.arange(n), 2 * N_OUT * k)
        cur, val = search.compass(X.reshape(-1, free.size), Q[rows], rnom[rows], coord, sgn)
        val = val.reshape(n, 2 * N_OUT, k)
        pick = np.argmax(val, axis=-1)
        v = np.take_along_axis(val, pick[..., None], -1)[..., 0]
        x = np.take_along_axis(cur.reshape(n, 2 * N_OUT, k, -1), pick[..., None, None], 2)[:, :, 0]
        better = v > best_val
        best_val = np.where(better, v, best_val)
        best_arg = np.where(better[..., None], search.full(x), best_arg)
    return best_val, best_arg, search.evaluations


def near_hull(
    chain: Chain,
    configs: npt.ArrayLike | None = None,
    *,
    samples: int = SAMPLES,
    starts: int = STARTS,
    seed: int = 0,
) -> NearHull:
    """Near-true hull of the position and orientation error at each configuration.

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's configurations by default.
    samples : int
        Uniform draws from the parameter box (box corners are added, see
        :func:`~premo.analysis.montecarlo.sample_parameters`).
    starts : int
        Search starts per extreme (>= 1): the secant corner, then the best sample, then
        random corners.
    seed : int
        Seed of the samples and the random corners.

    Returns
    -------
    NearHull
        Inner estimates: every endpoint is the float pose of a parameter vector in the box.
    """
    Qc = chain.configurations(configs)
    best_val, best_arg, evaluations = extremes(
        chain, Qc.internal, samples=samples, starts=starts, seed=seed
    )
    lo, hi = -best_val[:, 0::2], best_val[:, 1::2]
    return NearHull(
        configs=Qc.model,
        position=Interval(lo[:, :3], hi[:, :3]),
        orientation_error=Interval(lo[:, 3:], hi[:, 3:]),
        arg_lo=best_arg[:, 0::2],
        arg_hi=best_arg[:, 1::2],
        evaluations=evaluations,
    )


__all__ = ["N_OUT", "NearHull", "extremes", "near_hull", "outputs"]
