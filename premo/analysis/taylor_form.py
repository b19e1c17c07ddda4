"""The first-order Taylor-model form of a chain's pose outputs.

The chain's own code (:meth:`~premo.kinematics.chain.Chain.pose`,
:meth:`~premo.kinematics.chain.Chain.position`) runs on Taylor models
(:mod:`premo.interval.taylor`) of the free parameters: every entry is a linear function of
the normalised parameters plus an interval remainder. Where the mean-value form bounds the
linear term with the interval Jacobian over the whole box, and so pays for the spread of
every derivative, the Taylor model keeps the coefficients at the box centre and pays only
for the second-order terms and rounding; it keeps the correlation between the shared axes,
points and joint values that interval arithmetic loses at every product.

:func:`taylor` gives the enclosures; :func:`premo.analysis.forms.evaluate` with method
``"taylor"`` intersects them with the natural extension.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from premo.analysis.pose import PoseOutputs, pose_outputs
from premo.interval import Interval
from premo.interval import taylor as tm
from premo.interval.ctx import iv
from premo.kinematics.chain import Chain


def taylor(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    free: Sequence[int] | None = None,
) -> PoseOutputs[Interval]:
    """Taylor-model enclosures of every output on parameter boxes ``P`` (batch ``shape``).

    Parameters
    ----------
    chain : Chain
    P : Interval, shape (..., n_parameters)
        Parameter boxes, broadcasting against ``Q`` to the batch ``shape``.
    Q : Interval, shape (..., n_joints)
        Configuration enclosures (internal units).
    rnom : ndarray, shape (..., 3, 3)
        The nominal rotations (:func:`premo.analysis.pose.nominal_rotations`).
    shape : tuple of int
        The batch shape of the outputs.
    free : sequence of int, optional
        The parameters the models are linear in; :meth:`Chain.free_columns` of ``P`` by
        default (the others enter as their intervals).

    Returns
    -------
    PoseOutputs of Interval, each of shape ``shape``
    """
    return models(chain, P, Q, rnom, shape, free).map(lambda o: tm.enclosure(o, shape))


def models(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    free: Sequence[int] | None = None,
) -> PoseOutputs[Any]:
    """The Taylor models themselves (arguments as for :func:`taylor`): per output a
    :class:`~premo.interval.taylor.Taylor` of batch ``shape`` (or an interval or exact
    float where an output depends on no free parameter).

    A refinement reads from them what to split: ``g`` ((m,) + shape, in the order of
    ``free``) is each parameter's first-order effect over its half-width, and the
    remainder ``r`` what the form loses to the nonlinear terms and rounding.
    """
    if free is None:
        free = chain.free_columns(P)
    if not free:
        return pose_outputs(chain, iv, P, Q, rnom)
    full = P if P.shape[:-1] == shape else P.broadcast_to((*shape, P.shape[-1]))
    return pose_outputs(chain, tm.taylor_ctx, tm.seed(full, free), Q, rnom)


__all__ = ["models", "taylor"]
