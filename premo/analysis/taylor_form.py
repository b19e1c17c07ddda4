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
from premo.interval.ctx import Context, iv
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
    if free is None:
        free = chain.free_columns(P)

    def f(ctx: Context, X: Any) -> list[Any]:
        return pose_outputs(chain, ctx, X, Q, rnom).entries()

    if not free:
        return PoseOutputs.from_entries([tm.enclosure(o, shape) for o in f(iv, P)])
    return PoseOutputs.from_entries(tm.enclose(f, P, free, shape))


__all__ = ["taylor"]
