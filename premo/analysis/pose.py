"""The pose outputs that the analysis encloses, named: rotation, translation, point, orientation.

For parameters ``P`` and configurations ``Q`` a chain gives the end-effector rotation ``R``
and translation ``t`` (:meth:`~premo.kinematics.chain.Chain.pose`) and the end-effector
point propagated tool to base (:meth:`~premo.kinematics.chain.Chain.position`: the same
point as ``t``, tighter on intervals). The orientation error is the rotation vector of
``D = R R_nominal^T``; its ingredients are the skew part of ``D`` (``sin(angle) * axis``)
and its trace (``1 + 2 cos(angle)``). :class:`PoseOutputs` holds these, on any arithmetic
context; :func:`pose_outputs` computes them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

import numpy as np
import numpy.typing as npt

from premo.interval import Interval
from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.ctx import Context, fp
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

T = TypeVar("T")
U = TypeVar("U")

#: entries of :class:`PoseOutputs`: rotation (9), translation (3), position (3), skew (3),
#: trace (1)
N_ENTRIES = 19

#: configurations: with the enclosures of their exact values, or internal floats (exact)
Configs = Configurations | npt.NDArray[np.float64]


@dataclass(frozen=True)
class PoseOutputs(Generic[T]):
    """The end-effector outputs of a chain, one value of type ``T`` per entry.

    Attributes
    ----------
    rotation : 3x3 nested list
        ``R``, row by row.
    translation : list of 3
        ``t``, the transform's translation.
    position : list of 3
        The end-effector point, propagated tool to base.
    skew : list of 3
        ``(D - D^T) / 2`` as a vector, ``D = R R_nominal^T``: ``sin(angle) * axis``.
    trace : T
        ``trace(D) = 1 + 2 cos(angle)``.
    """

    rotation: list[list[T]]
    translation: list[T]
    position: list[T]
    skew: list[T]
    trace: T

    def entries(self) -> list[T]:
        """All :data:`N_ENTRIES` entries in a fixed order: rotation (row by row),
        translation, position, skew, trace (the order of :meth:`from_entries`)."""
        return [
            *(x for row in self.rotation for x in row),
            *self.translation,
            *self.position,
            *self.skew,
            self.trace,
        ]

    def __iter__(self) -> Iterator[T]:
        return iter(self.entries())

    @classmethod
    def from_entries(cls, entries: Sequence[U]) -> PoseOutputs[U]:
        """The inverse of :meth:`entries`."""
        e = list(entries)
        if len(e) != N_ENTRIES:
            raise ValueError(f"pose outputs have {N_ENTRIES} entries, got {len(e)}")
        rot = [e[0:3], e[3:6], e[6:9]]
        return PoseOutputs(rot, e[9:12], e[12:15], e[15:18], e[18])

    def map(self, fn: Callable[[T], U]) -> PoseOutputs[U]:
        """``fn`` applied to every entry."""
        return PoseOutputs.from_entries([fn(x) for x in self.entries()])

    def combine(self, other: PoseOutputs[U], fn: Callable[[T, U], Any]) -> PoseOutputs[Any]:
        """``fn`` applied to the entries of ``self`` and ``other`` pairwise."""
        pairs = zip(self.entries(), other.entries(), strict=True)
        return PoseOutputs.from_entries([fn(a, b) for a, b in pairs])

    @property
    def measured(self) -> list[T]:
        """The entries that size a bound: the position (3) and the skew (3)."""
        return [*self.position, *self.skew]


def pose_outputs(
    chain: Chain,
    ctx: Context,
    P: Any,
    Q: Any,
    rnom: npt.NDArray[np.float64],
    method: str = "rodrigues",
) -> PoseOutputs[Any]:
    """The outputs of ``chain`` for parameters ``P`` and configurations ``Q`` on ``ctx``.

    Parameters
    ----------
    chain : Chain
    ctx : Context
    P, Q : parameters (..., n_parameters) and configurations (..., n_joints), internal
        units, broadcasting against each other.
    rnom : ndarray, shape (..., 3, 3)
        The nominal rotations (:func:`nominal_rotations`), broadcasting like ``Q``.
    method : {"rodrigues", "expm"}
        How revolute and helical joints are evaluated (:meth:`Chain.pose`).
    """
    # one pass of the fused kernel on interval boxes (pose, then position, elsewhere)
    rot, t, p = chain.pose_and_position(ctx, P, Q, method=method)
    d = [
        [
            rot[i][0] * rnom[..., j, 0] + rot[i][1] * rnom[..., j, 1] + rot[i][2] * rnom[..., j, 2]
            for j in range(3)
        ]
        for i in range(3)
    ]
    skew = [(d[2][1] - d[1][2]) * 0.5, (d[0][2] - d[2][0]) * 0.5, (d[1][0] - d[0][1]) * 0.5]
    trace = d[0][0] + d[1][1] + d[2][2]
    return PoseOutputs(rot, t, p, skew, trace)


def batched(entries: Sequence[Any], shape: tuple[int, ...]) -> npt.NDArray[np.float64]:
    """Float entries broadcast to ``shape`` and stacked along a new last axis (entries that
    are exact constants, as in an all-prismatic chain, are broadcast too)."""
    return np.stack([np.broadcast_to(e, shape) for e in entries], axis=-1)


def nominal_rotations(chain: Chain, Q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Rotations at the nominal parameters for configurations Q (N, n_joints), internal
    units: shape (N, 3, 3)."""
    rot, _ = chain.pose(fp, chain.nominal_parameters, Q)
    n = Q.shape[0]
    return np.stack([batched(row, (n,)) for row in rot], axis=-2)


def config_enclosure(Q: Configs) -> Interval:
    """The interval configurations of ``Q``: the enclosures of the exact values given
    (:class:`Configurations`), or internal floats (rad) as the exact numbers they are.

    Configurations in model units go through :meth:`Chain.configurations`, which encloses
    the exact value of what was written (``"90 deg"``, ``7.3``) without widening by ulps.
    """
    if isinstance(Q, Configurations):
        return Interval(Q.lo, Q.hi)
    q = np.asarray(Q, dtype=np.float64)
    return Interval(q, q.copy())


def config_inputs(chain: Chain, Q: Configs) -> tuple[Interval, npt.NDArray[np.float64]]:
    """What every evaluation needs of the configurations Q (N, n_joints): their enclosures
    (N, n_joints, :func:`config_enclosure`) and the nominal rotations (N, 3, 3)."""
    internal = Q.internal if isinstance(Q, Configurations) else Q
    return config_enclosure(Q), nominal_rotations(chain, internal)


def rotation_vector(skew: Interval, trace: Interval) -> Interval:
    """Enclosure of the rotation vector from enclosures of ``sin(a) u`` and ``1 + 2 cos a``.

    Valid where ``trace > 1`` (angle below pi/2): then ``a = asin(|s|)`` and the rotation
    vector is ``s * asin(|s|)/|s|``; the factor ``asin(n)/n`` increases with ``n``, so it
    lies in ``[asin(m)/m, asin(n)/n]`` for ``m <= |s| <= n`` (1 at ``m = 0``).
    Elsewhere the safe enclosure ``[-pi, pi]`` is returned.
    """
    norm = ar.sqrt(ar.sum(ar.sqr(skew), axis=-1))
    n_lo, n_up = norm.lo, norm.hi
    ok = (trace.lo > 1.0) & (n_up < 1.0)

    def factor(n: npt.NDArray[np.float64], up: bool) -> npt.NDArray[np.float64]:
        use = ok & (n > 0)
        safe = Interval(np.where(use, n, 0.5), np.where(use, n, 0.5))
        f = ar.div(el.asin(safe), safe)
        return np.where(use, f.hi if up else np.maximum(f.lo, 1.0), 1.0)

    f_lo, f_hi = factor(n_lo, False), factor(n_up, True)
    rv = ar.mul(skew, Interval(f_lo[..., None], f_hi[..., None]))
    lo = np.where(ok[..., None], rv.lo, -np.pi * 1.0000001)
    hi = np.where(ok[..., None], rv.hi, np.pi * 1.0000001)
    return Interval(lo, hi)


__all__ = [
    "N_ENTRIES",
    "Configs",
    "PoseOutputs",
    "batched",
    "config_enclosure",
    "config_inputs",
    "nominal_rotations",
    "pose_outputs",
]
