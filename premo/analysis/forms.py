"""The two enclosures of a chain's pose outputs: the natural extension and the mean-value form.

- :func:`natural`: the chain's code run on interval parameter boxes (thesis eq. 4.34,
  "method 1": the Rodrigues closed forms; or the interval matrix exponential, "method 2").
- :func:`mean_value`: the first-order centred form ``f(c) + J(X) (X - c)``
  (:func:`premo.interval.dual.mean_value`), with the interval Jacobian from forward-mode
  duals. Its overestimation shrinks quadratically with the tolerances, where the natural
  extension's shrinks only linearly.

Both take parameter boxes ``P``, configuration enclosures ``Q`` and nominal rotations that
broadcast against each other to the batch ``shape`` of the outputs, and return
:class:`~premo.analysis.pose.PoseOutputs` of intervals of that shape.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

# the bounding methods are named apart (premo.analysis.methods) for the command line
from premo.analysis.methods import DEPRECATED_METHODS, METHODS
from premo.analysis.pose import Configs, PoseOutputs, config_inputs, pose_outputs
from premo.errors import PremoError
from premo.interval import Interval, dual, sets
from premo.interval.ctx import Context, iv
from premo.kinematics.chain import Chain

#: the enclosures :func:`evaluate` computes
FORMS = ("natural", "expm", "mean-value", "taylor")


def method_name(method: str) -> str:
    """The method ``method`` names: itself, or the new name of a deprecated one (with a
    :class:`DeprecationWarning`).

    Raises
    ------
    premo.errors.PremoError
        If ``method`` is no method.
    """
    if method in METHODS:
        return method
    if method in DEPRECATED_METHODS:
        new = DEPRECATED_METHODS[method]
        warnings.warn(
            f"method {method!r} is deprecated: it is {new!r}", DeprecationWarning, stacklevel=3
        )
        return new
    raise PremoError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")


Outputs = PoseOutputs[Interval]
Jacobian = PoseOutputs[Interval | None]


def as_interval(x: Any, shape: tuple[int, ...]) -> Interval:
    """An output entry (an Interval, or an exact float) as an Interval of batch ``shape``."""
    v = x if isinstance(x, Interval) else Interval(np.asarray(x, float), np.asarray(x, float))
    return v if v.shape == shape else v.broadcast_to(shape)


def natural(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    method: str = "rodrigues",
) -> Outputs:
    """The natural extension of every output on parameter boxes ``P`` (batch ``shape``)."""
    return pose_outputs(chain, iv, P, Q, rnom, method).map(lambda o: as_interval(o, shape))


def natural_and_centre(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    free: Sequence[int] | None = None,
) -> tuple[Outputs, Outputs]:
    """The natural extension on boxes P (..., K, n) and on their expansion points (the
    midpoints in the ``free`` parameters, :meth:`Chain.centres`; ``free`` by default
    :meth:`Chain.free_columns` of ``P``), in one batched call (half the per-operation
    overhead of two calls on small batches).

    The boxes are joined along their box axis (``K``, the last of ``shape``); ``Q`` and
    ``rnom`` are doubled along it too where they do not broadcast over it.
    """
    c = chain.centres(P, chain.free_columns(P) if free is None else free)
    k = P.shape[-2]
    both = Interval(np.concatenate([P.lo, c.lo], axis=-2), np.concatenate([P.hi, c.hi], axis=-2))
    if Q.shape[-2] != 1:
        Q = Interval(np.concatenate([Q.lo, Q.lo], axis=-2), np.concatenate([Q.hi, Q.hi], axis=-2))
    if rnom.shape[-3] != 1:
        rnom = np.concatenate([rnom, rnom], axis=-3)
    outs = natural(chain, both, Q, rnom, (*shape[:-1], 2 * k))
    return outs.map(lambda o: o[..., :k]), outs.map(lambda o: o[..., k:])


def mean_value(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    fc: Outputs | None = None,
    free: Sequence[int] | None = None,
) -> tuple[Outputs, Jacobian]:
    """Mean-value form of every output on boxes ``P``, and the Jacobian enclosures
    (m, *shape) per output (None where an output does not depend on the free parameters).

    ``fc``: the natural extension at the expansion points, if already computed. ``free``:
    the parameters to differentiate along; by default :meth:`Chain.free_columns` of ``P``
    (a caller whose boxes belong to different configurations passes the root box's, so
    that the choice does not depend on the batch). The expansion point is the midpoint in
    the free parameters and the box in the others (:meth:`Chain.centres`): the mean value
    theorem in the free ones holds for every value of the others.
    """
    if free is None:
        free = chain.free_columns(P)

    def f(ctx: Context, X: Any) -> list[Any]:
        return pose_outputs(chain, ctx, X, Q, rnom).entries()

    value, jac = dual.mean_value(
        f, P, chain.centres(P, free), free, shape, None if fc is None else fc.entries()
    )
    return PoseOutputs.from_entries(value), PoseOutputs.from_entries(jac)


def intersect(a: Outputs, b: Outputs) -> Outputs:
    """Entrywise intersection of two enclosures of the same outputs."""
    return a.combine(b, sets.intersection)


def evaluate(chain: Chain, boxes: Interval, Q: Configs, method: str) -> Outputs:
    """Output enclosures for parameter boxes (K, n) at configurations Q (N, nj): (N, K).

    ``Q``: :class:`~premo.kinematics.model.Configurations` (from
    :meth:`Chain.configurations`), or internal floats taken as exact. ``method``: one of
    :data:`FORMS` (``mean-value`` is intersected with the natural extension).
    """
    method = method_name(method)
    qb, rn = config_inputs(chain, Q)
    Qb, rnom = qb[:, None, :], rn[:, None]  # (N, 1, nj), (N, 1, 3, 3)
    shape = (len(Q), boxes.shape[0])
    if method == "natural":
        return natural(chain, boxes, Qb, rnom, shape)
    if method == "expm":
        return natural(chain, boxes, Qb, rnom, shape, method="expm")
    if method == "mean-value":
        nat, fc = natural_and_centre(chain, boxes, Qb, rnom, shape)
        mv, _ = mean_value(chain, boxes, Qb, rnom, shape, fc)
        return intersect(nat, mv)
    if method == "taylor":
        # imported on use: only this method runs the chain on Taylor models
        from premo.analysis.taylor_form import taylor

        return intersect(
            natural(chain, boxes, Qb, rnom, shape), taylor(chain, boxes, Qb, rnom, shape)
        )
    raise PremoError(f"unknown enclosure {method!r}; choose one of {', '.join(FORMS)}")


def widths(outs: Outputs) -> npt.NDArray[np.float64]:
    """Per-configuration size of a result: position and orientation widths, (N, 6)."""
    w = np.stack([sets.wid(o) for o in outs.measured], axis=-1)
    return np.where(np.isfinite(w), w, 0.0)


__all__ = [
    "DEPRECATED_METHODS",
    "FORMS",
    "METHODS",
    "as_interval",
    "evaluate",
    "intersect",
    "mean_value",
    "method_name",
    "natural",
    "natural_and_centre",
    "widths",
]
