"""Guaranteed bounds on the end-effector pose: natural extension, mean-value form, refinement.

Every method returns enclosures; where two are computed their intersection is returned
(the intersection of two enclosures of a set is an enclosure of it).

- ``natural``: the chain's code run on the parameter box (thesis eq. 4.34, "method 1": the
  Rodrigues closed forms).
- ``mean-value``: the first-order centred form ``f(c) + J(X) (X - c)`` with an interval
  Jacobian from forward-mode duals (:mod:`premo.interval.dual`), intersected with the
  natural extension (both in :mod:`premo.analysis.forms`). Its overestimation shrinks
  quadratically with the tolerances, where the natural extension's shrinks only linearly.
- subdivision (thesis eqs. 3.13-3.14): chosen parameters split into ``k`` parts each, all
  sub-boxes evaluated in one batch, the hull taken.
- ``auto`` (:mod:`premo.analysis.refine`): branch and bound on the bound's own ends. The
  sub-boxes that attain an end beyond the near-true hull (:mod:`premo.analysis.truehull`)
  are split along the parameter with the largest second-order share (the spread of the
  interval Jacobian times the width), each enclosed by the natural extension, the
  mean-value form and the Taylor model intersected, configuration by configuration, until
  every coordinate is within a tolerance of the near-true hull or a deterministic work
  budget is spent (``adaptive`` is its old name, and ``rodrigues`` that of ``natural``:
  both still accepted, with a deprecation warning).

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

import numpy as np
import numpy.typing as npt

from premo.analysis import refine
from premo.analysis.forms import DEPRECATED_METHODS, METHODS, Outputs, evaluate, method_name
from premo.analysis.pose import config_enclosure, rotation_vector
from premo.errors import PremoError
from premo.interval import Interval, sets
from premo.interval.ctx import iv
from premo.kinematics.chain import Chain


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

    def _repr_html_(self) -> str:
        """Notebook form: a table per configuration and an inline plot."""
        from premo.analysis.html import bounds_html

        return bounds_html(self)

    @property
    def volume(self) -> npt.NDArray[np.float64]:
        """Position-box volume (the thesis's volumetric error), model length unit cubed."""
        return sets.volume(self.position)


# ----------------------------------------------------------------------------- assembly
#: the former private name (premo.design.taskpose imports it)
_rotation_vector = rotation_vector


def _assemble(outs: Outputs) -> tuple[Interval, Interval, Interval]:
    rot, t, p, skew, trace = outs.rotation, outs.translation, outs.position, outs.skew, outs.trace
    shape = trace.shape
    zero = Interval(np.zeros(shape), np.zeros(shape))
    one = Interval(np.ones(shape), np.ones(shape))
    rows = [iv.stack([*rot[i], t[i]], axis=-1) for i in range(3)]
    rows.append(iv.stack([zero, zero, zero, one], axis=-1))
    transform = iv.stack(rows, axis=-2)
    position = sets.intersection(iv.stack(p, axis=-1), iv.stack(t, axis=-1))
    orient = rotation_vector(iv.stack(skew, axis=-1), trace)
    return transform, position, orient


def _hull_axis(outs: Outputs, axis: int) -> Outputs:
    return outs.map(lambda o: sets.hull(o, axis=axis))


# ----------------------------------------------------------------------------- front end
def subdivided_box(box: Interval, splits: Mapping[int, int]) -> Interval:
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
            if chain.toleranced[i]:
                splits[i] = int(k)
    return splits


def bounds(
    chain: Chain,
    configs: npt.ArrayLike | None = None,
    method: str = "auto",
    subdivide: Mapping[str, int] | None = None,
    budget: float | None = None,
    work: int | None = None,
    *,
    target: float | None = None,
    time_budget: float | None = None,
) -> Bounds:
    """Guaranteed pose bounds (see the module docstring).

    Parameters
    ----------
    chain : Chain
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's listed configurations by default.
    method : {"auto", "natural", "mean-value", "expm"}
        ``natural`` is thesis method 1; ``expm`` uses the interval matrix exponential for
        revolute and helical joints (thesis method 2). The old names ``rodrigues``
        (``natural``) and ``adaptive`` (``auto``) are accepted with a deprecation warning.
    subdivide : mapping of parameter name (or prefix) to part count, optional
        Uniform subdivision, applied before the method (thesis eq. 3.13).
    budget : float, optional
        Deprecated (a time budget made the bound depend on machine load): seconds per
        configuration, read as the work budget ``WORK * budget / 0.01``, the default work
        being about 10 ms per configuration on the thesis examples.
    work : int, optional
        Work budget per configuration of ``auto`` / ``adaptive``
        (:data:`premo.analysis.refine.WORK` by default): a configuration stops refining
        before a round whose box evaluations, each costing ``2 m + 3`` (``m`` uncertain
        parameters: the mean-value form and the Taylor model), would exceed it.
    target : float, optional
        Tolerance of ``auto`` (:data:`premo.analysis.refine.TARGET` by default, > 1): a
        configuration stops refining once each coordinate's bound is within this factor of
        the near-true hull's width (:mod:`premo.analysis.truehull`).
    time_budget : float, optional
        Seconds per configuration for ``auto``'s refinement, on top of the work budget.
        The bound then depends on machine load (the work budget alone is deterministic).
    """
    method = method_name(method)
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
    if target is not None and not (np.isfinite(target) and target > 1.0):
        raise PremoError(f"target must be a number > 1, got {target!r}")
    if time_budget is not None and not (np.isfinite(time_budget) and time_budget > 0):
        raise PremoError(f"time_budget must be a number of seconds > 0, got {time_budget!r}")
    t0 = time.perf_counter()
    Q = chain.configurations(configs)
    cfg_model = Q.model
    splits = _resolve_splits(chain, subdivide)
    box = chain.parameter_box()
    boxes = subdivided_box(box, splits) if splits else box.reshape(1, -1)
    if method == "auto" and boxes.shape[0] == 1:
        outs, pos, ori = refine.adaptive(
            chain,
            Q,
            box,
            refine.WORK if work is None else int(work),
            target=refine.TARGET if target is None else float(target),
            time_budget=time_budget,
        )
        transform, position, orient = _assemble(outs)
        # the hulls of the sub-boxes' own assemblies are as tight or tighter
        position, orient = sets.intersection(position, pos), sets.intersection(orient, ori)
    else:
        name = "mean-value" if method == "auto" else method  # auto on a subdivided box
        outs = _hull_axis(evaluate(chain, boxes, Q, name), axis=1)
        transform, position, orient = _assemble(outs)
    nominal = chain.forward(cfg_model)
    return Bounds(method, cfg_model, transform, position, orient, nominal, time.perf_counter() - t0)


__all__ = [
    "DEPRECATED_METHODS",
    "METHODS",
    "Bounds",
    "bounds",
    "config_enclosure",
    "evaluate",
    "method_name",
    "subdivided_box",
]
