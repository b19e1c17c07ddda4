"""Guaranteed bounds on the end-effector pose: natural extension, mean-value form, refinement.

Every method returns enclosures; where two are computed their intersection is returned
(the intersection of two enclosures of a set is an enclosure of it).

- ``natural``: the chain's code run on the parameter box (thesis eq. 4.34, "method 1": the
  Rodrigues closed forms).
- ``mean-value``: the first-order centred form ``f(c) + J(X) (X - c)`` with an interval
  Jacobian from forward-mode duals (:mod:`premo.analysis.dual`), intersected with the
  natural extension. Its overestimation shrinks quadratically with the tolerances, where the
  natural extension's shrinks only linearly.
- subdivision (thesis eqs. 3.13-3.14): chosen parameters split into ``k`` parts each, all
  sub-boxes evaluated in one batch, the hull taken.
- ``adaptive`` (:mod:`premo.analysis.refine`): mean-value form on sub-boxes, splitting the
  parameters that contribute most to the bound width, configuration by configuration,
  until the bound stops shrinking or a deterministic work budget is spent. ``auto`` is
  ``adaptive`` with the default budget.

Every method gives each configuration the same bits alone and in any batch of others (no
decision is taken over the batch), and the same on any machine load.

Outputs per configuration: the 4x4 interval transform, the position box (the tighter of the
tool-to-base point propagation and the transform's translation, intersected), and the
orientation error, the rotation vector (axis times angle, rad, space frame) of
``R_actual R_nominal^T``.
"""

from __future__ import annotations

import itertools
import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.dual import dual_ctx, seed
from premo.errors import PremoError
from premo.interval import Interval, sets
from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.ctx import fp, iv
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

#: configurations: with the enclosures of their exact values, or internal floats (exact)
Configs = Configurations | npt.NDArray[np.float64]

METHODS = ("auto", "natural", "rodrigues", "mean-value", "adaptive", "expm")
N_OUT = 19  # R (9), t (3), p (3), skew of R Rnom^T (3), trace of R Rnom^T (1)


@dataclass(frozen=True)
class Bounds:
    """Guaranteed bounds for a batch of configurations.

    Attributes
    ----------
    method : str
    configs : ndarray, shape (N, n_joints)
        Model units.
    transform : Interval, shape (N, 4, 4)
        Contains every reachable end-effector transform (model length unit).
    position : Interval, shape (N, 3)
        Contains every reachable end-effector point.
    orientation_error : Interval, shape (N, 3)
        Contains the rotation vector (rad) of ``R R_nominal^T`` for every reachable ``R``.
    nominal : ndarray, shape (N, 4, 4)
        Transforms at the nominal parameters.
    seconds : float
        Time spent.
    """

    method: str
    configs: npt.NDArray[np.float64]
    transform: Interval
    position: Interval
    orientation_error: Interval
    nominal: npt.NDArray[np.float64]
    seconds: float

    @property
    def volume(self) -> npt.NDArray[np.float64]:
        """Position-box volume (the thesis's volumetric error), model length unit cubed."""
        return sets.volume(self.position)


# ----------------------------------------------------------------------------- outputs
def _outputs(
    chain: Chain, ctx: Any, P: Any, Q: Any, rnom: npt.NDArray[np.float64], method: str = "rodrigues"
) -> list[Any]:
    """The 19 output entries of the chain for parameters P and configs Q."""
    rot, t = chain.pose(ctx, P, Q, method=method)
    p = chain.position(ctx, P, Q)
    # D = R Rnom^T; its skew part is sin(angle) * axis, its trace 1 + 2 cos(angle)
    d = [
        [
            rot[i][0] * rnom[..., j, 0] + rot[i][1] * rnom[..., j, 1] + rot[i][2] * rnom[..., j, 2]
            for j in range(3)
        ]
        for i in range(3)
    ]
    skew = [(d[2][1] - d[1][2]) * 0.5, (d[0][2] - d[2][0]) * 0.5, (d[1][0] - d[0][1]) * 0.5]
    trace = d[0][0] + d[1][1] + d[2][2]
    return [*(rot[i][j] for i in range(3) for j in range(3)), *t, *p, *skew, trace]


def _as_iv(x: Any, shape: tuple[int, ...]) -> Interval:
    v = x if isinstance(x, Interval) else Interval(np.asarray(x, float), np.asarray(x, float))
    return v if v.shape == shape else v.broadcast_to(shape)


def _natural(
    chain: Chain, P: Interval, Q: Any, rnom: Any, shape: tuple[int, ...], method: str = "rodrigues"
) -> list[Interval]:
    return [_as_iv(o, shape) for o in _outputs(chain, iv, P, Q, rnom, method)]


def _natural_and_centre(
    chain: Chain, P: Interval, Q: Any, rnom: Any, shape: tuple[int, ...]
) -> tuple[list[Interval], list[Interval]]:
    """The natural extension on boxes P (K, n) and on their centres (the expansion points
    of :func:`_mean_value`, :meth:`~premo.kinematics.chain.Chain.centres`), in one batched
    call (half the per-operation overhead of two calls on small batches)."""
    c = chain.centres(P, chain.free_columns(P))
    both = Interval(np.concatenate([P.lo, c.lo], axis=-2), np.concatenate([P.hi, c.hi], axis=-2))
    k = P.shape[-2]
    outs = _natural(chain, both, Q, rnom, (*shape[:-1], 2 * k))
    return [o[..., :k] for o in outs], [o[..., k:] for o in outs]


def _mean_value(
    chain: Chain,
    P: Interval,
    Q: Any,
    rnom: Any,
    shape: tuple[int, ...],
    fc: list[Interval] | None = None,
    free: list[int] | None = None,
) -> tuple[list[Interval], list[Interval | None]]:
    """Mean-value form of every output; also the Jacobian enclosures (m, ...) per output.

    ``fc``: the natural extension at the expansion points, if already computed. ``free``:
    the parameters to differentiate along; by default :meth:`Chain.free_columns` of ``P``
    (a caller whose boxes belong to different configurations passes the root box's, so
    that the choice does not depend on the batch). The expansion point is the midpoint in
    the free parameters and the box in the others (:meth:`Chain.centres`): the mean value
    theorem in the free ones holds for every value of the others.
    """
    if free is None:
        free = chain.free_columns(P)
    centre = chain.centres(P, free)
    if fc is None:
        fc = [_as_iv(o, shape) for o in _outputs(chain, iv, centre, Q, rnom)]
    if not free:
        return fc, [None] * len(fc)
    # the gradient axis leads, so every dual must carry the full batch shape for numpy's
    # trailing-axis broadcasting to line the batch axes up
    full = P.broadcast_to((*shape, P.shape[-1]))
    duals = _outputs(chain, dual_ctx, seed(full, free), Q, rnom)
    delta = ar.sub(P[..., free], centre[..., free])  # (..., m)
    delta_m = delta.transpose(delta.ndim - 1, *range(delta.ndim - 1))  # (m, ...)
    out: list[Interval] = []
    jac: list[Interval | None] = []
    m = len(free)
    for f0, d in zip(fc, duals, strict=True):
        dx = getattr(d, "dx", None)
        if dx is None:
            out.append(f0)
            jac.append(None)
            continue
        dx = dx.broadcast_to((m, *shape)) if dx.shape != (m, *shape) else dx
        # delta's batch axes are the trailing ones of dx's (sub-boxes after configurations)
        dm = delta_m.reshape(
            delta_m.shape[:1] + (1,) * (dx.ndim - delta_m.ndim) + delta_m.shape[1:]
        )
        term = ar.sum(ar.mul(dx, dm), axis=0)
        out.append(ar.add(f0, term))
        jac.append(dx)
    return out, jac


def _intersect(a: list[Interval], b: list[Interval]) -> list[Interval]:
    return [sets.intersection(x, y) for x, y in zip(a, b, strict=True)]


# ----------------------------------------------------------------------------- assembly
def _rotation_vector(skew: Interval, trace: Interval) -> Interval:
    """Enclosure of the rotation vector from enclosures of ``sin(a) u`` and ``1 + 2 cos a``.

    Valid where ``trace > 1`` (angle below pi/2): then ``a = asin(|s|)`` and the rotation
    vector is ``s * asin(|s|)/|s|``, a factor in ``[1, asin(n)/n]`` for ``|s| <= n``.
    Elsewhere the safe enclosure ``[-pi, pi]`` is returned.
    """
    n2 = ar.sum(ar.sqr(skew), axis=-1)
    n_up = ar.sqrt(n2).hi
    ok = (trace.lo > 1.0) & (n_up < 1.0)
    safe_n = np.where(ok & (n_up > 0), n_up, 0.5)
    factor = ar.div(el.asin(Interval(safe_n, safe_n)), Interval(safe_n, safe_n)).hi
    factor = np.where(ok & (n_up > 0), factor, 1.0)
    rv = ar.mul(skew, Interval(np.ones_like(factor)[..., None], factor[..., None]))
    lo = np.where(ok[..., None], rv.lo, -np.pi * 1.0000001)
    hi = np.where(ok[..., None], rv.hi, np.pi * 1.0000001)
    return Interval(lo, hi)


def _assemble(outs: list[Interval]) -> tuple[Interval, Interval, Interval]:
    rot = [outs[3 * i : 3 * i + 3] for i in range(3)]
    t, p, skew, trace = outs[9:12], outs[12:15], outs[15:18], outs[18]
    shape = outs[0].shape
    zero = Interval(np.zeros(shape), np.zeros(shape))
    one = Interval(np.ones(shape), np.ones(shape))
    rows = [iv.stack([*rot[i], t[i]], axis=-1) for i in range(3)]
    rows.append(iv.stack([zero, zero, zero, one], axis=-1))
    transform = iv.stack(rows, axis=-2)
    position = sets.intersection(iv.stack(p, axis=-1), iv.stack(t, axis=-1))
    orient = _rotation_vector(iv.stack(skew, axis=-1), trace)
    return transform, position, orient


def _hull_axis(outs: list[Interval], axis: int) -> list[Interval]:
    return [sets.hull(o, axis=axis) for o in outs]


# ----------------------------------------------------------------------------- front end
def subdivided_box(chain: Chain, box: Interval, splits: Mapping[int, int]) -> Interval:
    """All sub-boxes of ``box`` (n,) with parameter ``i`` split in ``splits[i]`` parts.

    Returns an Interval of shape (K, n), K the product of the part counts.
    """
    parts_lo, parts_hi = [], []
    idx = sorted(splits)
    for i in idx:
        k = splits[i]
        pts = np.linspace(box.lo[i], box.hi[i], k + 1)
        pts[0], pts[-1] = box.lo[i], box.hi[i]
        parts_lo.append(pts[:-1])
        parts_hi.append(pts[1:])
    combos = list(itertools.product(*[range(splits[i]) for i in idx]))
    lo = np.repeat(box.lo[None, :], len(combos), axis=0)
    hi = np.repeat(box.hi[None, :], len(combos), axis=0)
    for row, combo in enumerate(combos):
        for col, (i, c) in enumerate(zip(idx, combo, strict=True)):
            lo[row, i] = parts_lo[col][c]
            hi[row, i] = parts_hi[col][c]
    return Interval(lo, hi)


def _resolve_splits(chain: Chain, subdivide: Mapping[str, int] | None) -> dict[int, int]:
    splits: dict[int, int] = {}
    for name, k in (subdivide or {}).items():
        if int(k) < 1:
            raise PremoError(f"subdivision of {name!r} needs k >= 1 parts, got {k}")
        for i in chain.select([name]):
            if chain.hi[i] > chain.lo[i]:
                splits[i] = int(k)
    return splits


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


def _nominal_rotations(chain: Chain, Q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Nominal rotations, shape (N, 3, 3) (entries that are exact constants, as in an
    all-prismatic chain, are broadcast to the configurations)."""
    rot, _ = chain.pose(fp, chain.nominal_parameters, Q)
    n = Q.shape[0]
    return np.stack(
        [np.stack([np.broadcast_to(e, (n,)) for e in row], axis=-1) for row in rot], axis=-2
    )


def _config_inputs(chain: Chain, Q: Configs) -> tuple[Interval, npt.NDArray[np.float64]]:
    """What every evaluation needs of the configurations Q (N, nj): their enclosures
    (N, nj) and the nominal rotations (N, 3, 3). The one place the enclosures are built:
    those of the exact values given (:class:`Configurations`), or for bare internal floats
    internal floats as the exact numbers they are."""
    internal = Q.internal if isinstance(Q, Configurations) else Q
    return config_enclosure(Q), _nominal_rotations(chain, internal)


def evaluate(chain: Chain, boxes: Interval, Q: Configs, method: str) -> list[Interval]:
    """Output enclosures for parameter boxes (K, n) at configurations Q (N, nj): (N, K).

    ``Q``: :class:`~premo.kinematics.model.Configurations` (from
    :meth:`Chain.configurations`), or internal floats taken as exact."""
    qb, rn = _config_inputs(chain, Q)
    Qb, rnom = qb[:, None, :], rn[:, None]  # (N, 1, nj), (N, 1, 3, 3)
    shape = (len(Q), boxes.shape[0])
    if method in ("natural", "rodrigues"):
        return _natural(chain, boxes, Qb, rnom, shape)
    if method == "expm":
        return _natural(chain, boxes, Qb, rnom, shape, method="expm")
    if method == "mean-value":
        nat, fc = _natural_and_centre(chain, boxes, Qb, rnom, shape)
        mv, _ = _mean_value(chain, boxes, Qb, rnom, shape, fc)
        return _intersect(nat, mv)
    raise PremoError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")


def _widths(outs: list[Interval]) -> npt.NDArray[np.float64]:
    """Per-configuration size of a result: position and orientation widths, (N, 6)."""
    w = np.stack([sets.wid(o) for o in outs[12:18]], axis=-1)
    return np.where(np.isfinite(w), w, 0.0)


def bounds(
    chain: Chain,
    configs: npt.ArrayLike | None = None,
    method: str = "auto",
    subdivide: Mapping[str, int] | None = None,
    budget: float | None = None,
    work: int | None = None,
) -> Bounds:
    """Guaranteed pose bounds (see the module docstring).

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's listed configurations by default.
    method : {"auto", "natural", "rodrigues", "mean-value", "adaptive", "expm"}
        ``natural`` and ``rodrigues`` are the same (thesis method 1); ``expm`` uses the
        interval matrix exponential for revolute and helical joints (thesis method 2).
    subdivide : mapping of parameter name (or prefix) to part count, optional
        Uniform subdivision, applied before the method (thesis eq. 3.13).
    budget : float, optional
        Deprecated (a time budget made the bound depend on machine load): seconds per
        configuration, read as the work budget ``WORK * budget / 0.01``, the default work
        being about 10 ms per configuration on the thesis examples.
    work : int, optional
        Work budget per configuration of ``auto`` / ``adaptive``
        (:data:`premo.analysis.refine.WORK` by default): a configuration stops refining
        before a round whose sub-boxes times ``m + 2`` (``m`` uncertain parameters) exceed it.
    """
    from premo.analysis import refine  # refine builds on this module

    if method not in METHODS:
        raise PremoError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    if budget is not None:
        warnings.warn(
            "bounds(budget=...) is deprecated: the refinement stops on a deterministic work "
            "budget; pass work=... (sub-box evaluations per configuration) instead",
            DeprecationWarning,
            stacklevel=2,
        )
        if work is None:
            work = int(refine.WORK * max(float(budget), 0.0) / 0.01)
    if work is not None and (isinstance(work, bool) or int(work) != work or work < 0):
        raise PremoError(f"work must be an integer >= 0, got {work!r}")
    t0 = time.perf_counter()
    Q = chain.configurations(configs)
    cfg_model = Q.model
    splits = _resolve_splits(chain, subdivide)
    box = chain.parameter_box()
    boxes = subdivided_box(chain, box, splits) if splits else box.reshape(1, -1)
    if method in ("auto", "adaptive") and boxes.shape[0] == 1:
        outs = refine.adaptive(chain, Q, box, refine.WORK if work is None else int(work))
    elif method in ("auto", "adaptive"):
        outs = _hull_axis(evaluate(chain, boxes, Q, "mean-value"), axis=1)
    else:
        outs = _hull_axis(evaluate(chain, boxes, Q, method), axis=1)
    transform, position, orient = _assemble(outs)
    nominal = chain.forward(cfg_model)
    return Bounds(method, cfg_model, transform, position, orient, nominal, time.perf_counter() - t0)
