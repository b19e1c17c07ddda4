"""First-order Gaussian propagation of the tolerances, for comparison with the guarantee.

The usual engineering reading of a tolerance is a normal distribution: the thesis's
eq. 3.8 writes ``[x] = mu + 3 sigma [-1, 1]``, so each toleranced parameter is taken as
independent normal with mean its interval's midpoint and standard deviation a sixth of its
width. Propagated to first order through the forward kinematics at a configuration, the
tool point is normal with mean ``p(mu)`` and covariance

    Sigma = J diag(sigma^2) J^T,    J = dp/dP at mu  (3 x m),

the same formula as the first-order propagation of pytransform3d's uncertainty module,
written here over premo's own parameters (joint axes and points, joint values, the tool
point, fixture plays) because those are not the per-joint pose perturbations that module
composes. ``J`` is exact (forward-mode dual numbers on the chain's own code,
:func:`premo.interval.dual.jacobian`), not a finite difference. The box of the 3-sigma
ellipsoid ``(x - mu)^T Sigma^-1 (x - mu) <= 9`` has half-widths ``3 sqrt(Sigma_ii)``.

That box is an estimate, not a bound: the stack-up of several tolerances at their ends (a
corner of the parameter box) adds the terms ``|J_ij| t_j`` linearly, where the 3-sigma box
adds them in quadrature, so real poses lie outside it whenever two or more parameters move
a coordinate.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.interval import Interval, dual
from premo.interval.ctx import Context
from premo.kinematics.chain import Chain

__all__ = ["SIGMAS", "GaussianBox", "gaussian_position"]

Float = npt.NDArray[np.float64]

#: half-width of a tolerance in standard deviations (thesis eq. 3.8)
SIGMAS = 3.0


@dataclass(frozen=True)
class GaussianBox:
    """The first-order Gaussian estimate of the tool point per configuration.

    Attributes
    ----------
    configs : ndarray, shape (N, n_joints)
        Model units.
    mean : ndarray, shape (N, 3)
        ``p(mu)``, model length unit.
    covariance : ndarray, shape (N, 3, 3)
        Model length unit squared.
    """

    configs: Float
    mean: Float
    covariance: Float

    @property
    def half_width(self) -> Float:
        """Half-widths of the 3-sigma ellipsoid's box, shape (N, 3)."""
        return SIGMAS * np.sqrt(np.diagonal(self.covariance, axis1=1, axis2=2))

    @property
    def lo(self) -> Float:
        """Lower corner of the 3-sigma box, shape (N, 3)."""
        return self.mean - self.half_width

    @property
    def hi(self) -> Float:
        """Upper corner of the 3-sigma box, shape (N, 3)."""
        return self.mean + self.half_width

    def outside(self, points: Float) -> npt.NDArray[np.intp]:
        """How many of ``points`` (N, S, 3) lie outside the 3-sigma box, shape (N,)."""
        out = (points < self.lo[:, None, :]) | (points > self.hi[:, None, :])
        return np.asarray(out.any(axis=-1).sum(axis=-1), dtype=np.intp)

    def to_dict(self) -> list[dict[str, Any]]:
        """Per configuration: ``mean``, ``covariance``, ``box`` (``lo``, ``hi``)."""
        return [
            {
                "mean": self.mean[i].tolist(),
                "covariance": self.covariance[i].tolist(),
                "box": {"lo": self.lo[i].tolist(), "hi": self.hi[i].tolist()},
            }
            for i in range(len(self.mean))
        ]


def gaussian_position(chain: Chain, configs: Any = None) -> GaussianBox:
    """The first-order Gaussian estimate of the tool point (see the module docstring).

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's own configurations by default.
    """
    Q = chain.configurations(configs)
    mu = 0.5 * chain.lo + 0.5 * chain.hi
    sigma = (chain.hi - chain.lo) / (2.0 * SIGMAS)
    free = [int(i) for i in np.flatnonzero(chain.toleranced)]
    mean = chain.forward(Q.model, mu)[:, :3, 3]
    n = len(Q.model)
    if not free:
        return GaussianBox(Q.model, mean, np.zeros((n, 3, 3)))
    q = Interval(Q.internal, Q.internal)[:, None, :]

    def position(ctx: Context, P: Interval) -> list[object]:
        return chain.position(ctx, P, q)

    point = Interval(mu, mu).reshape(1, -1)
    jac = np.zeros((n, 3, len(free)))
    for axis, dx in enumerate(dual.jacobian(position, point, free, (n, 1))):
        if dx is not None:
            # the Jacobian at a point: an enclosure a few ulps wide; its midpoint
            jac[:, axis, :] = np.moveaxis(0.5 * dx.lo[..., 0] + 0.5 * dx.hi[..., 0], 0, -1)
    weights = sigma[free] ** 2
    covariance = np.einsum("nij,j,nkj->nik", jac, weights, jac)
    return GaussianBox(Q.model, mean, covariance)
