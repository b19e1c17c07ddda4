"""Encoder resolution synthesis (thesis 6.3.3): the coarsest joint sensors that guarantee an
end-effector accuracy.

For chosen joints with weights ``w_j`` the joint-value tolerance is ``w_j * s``; premo finds,
per configuration, the largest ``s`` for which the position error is *guaranteed* to stay
within ``+/- accuracy`` on every axis, for every admissible value of every other uncertain
parameter of the model (held as intervals: nuisance parameters).

The verification of one ``s`` is one batched interval evaluation of the error
(:func:`premo.design.guarantee.within`). Because the Jacobian is enclosed over the
configuration too, a configuration *box* ("anywhere in this workspace") is verified the same
way. ``s`` is then
found by bisection. A sampled upper bound, the smallest ``s`` at which corner and random
samples of the joint errors violate the accuracy, shows how close the guarantee is to the
truth.

Two answers are not numbers. A revolute joint whose full-circle error moves the tool by at
most :data:`UNCONSTRAINED` times the accuracy (a wrist joint about the wrist centre) is
*unconstrained* there: it is held at +/- pi (any angle) in every test and needs no encoder.
A configuration is *infeasible* when the accuracy fails with the chosen joints exact: the
other tolerances of the model use up the whole budget, and no encoder helps.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.design.guarantee import position_error
from premo.design.joint_search import UNCONSTRAINED, joint_box, loose_joints, search, verify
from premo.errors import PremoError
from premo.interval import Interval
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

__all__ = ["UNCONSTRAINED", "Resolution", "synthesize_resolution", "verify"]


@dataclass(frozen=True)
class Resolution:
    """Result of a resolution synthesis.

    Attributes
    ----------
    joints : tuple of str
    weights : ndarray, shape (J,)
    scale : ndarray, shape (N,)
        Guaranteed ``s`` per configuration: joint ``j`` may err by ``+/- weights[j] * s``.
    sampled_upper : ndarray, shape (N,)
        Smallest ``s`` at which sampling found a violation (``inf`` if none up to the
        search limit).
    configs : ndarray or Interval, (N, n_joints), model units
    accuracy : float
        Model length unit.
    unit : str
        Unit of the tolerances (the model's angle unit for revolute joints).
    scales_to_model : ndarray, shape (J,)
        Factor from internal units (rad / length) to model units per chosen joint.
    angular : ndarray of bool, shape (J,)
    unconstrained : ndarray of bool, shape (N, J)
        Joints free at a configuration: any error keeps the accuracy (they were held at
        +/- pi in the verification).
    feasible : ndarray of bool, shape (N,)
        False where the accuracy fails even with the chosen joints exact.
    committed : ndarray, shape (N,)
        Guaranteed bound of the largest position error on any axis with the chosen joints
        exact (the model's other tolerances), model length unit: the part of the accuracy
        budget already used.
    """

    joints: tuple[str, ...]
    weights: npt.NDArray[np.float64]
    scale: npt.NDArray[np.float64]
    sampled_upper: npt.NDArray[np.float64]
    configs: npt.NDArray[np.float64] | Interval
    accuracy: float
    unit: str
    scales_to_model: npt.NDArray[np.float64]
    angular: npt.NDArray[np.bool_]
    unconstrained: npt.NDArray[np.bool_]
    feasible: npt.NDArray[np.bool_]
    committed: npt.NDArray[np.float64]

    def _per_joint(self, scale: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        with np.errstate(invalid="ignore"):  # inf * 0 cannot occur: weights are positive
            tol = scale[:, None] * self.weights[None, :] * self.scales_to_model[None, :]
        tol = np.where(self.unconstrained, np.inf, tol)
        return np.where(self.feasible[:, None], tol, np.nan)

    def tolerance(self) -> npt.NDArray[np.float64]:
        """Guaranteed tolerance per configuration and joint, model units, (N, J): ``inf``
        where the joint is unconstrained, NaN where the configuration is infeasible."""
        return self._per_joint(self.scale)

    def sampled_tolerance(self) -> npt.NDArray[np.float64]:
        """Sampled upper bound of the tolerance, model units, (N, J); ``inf`` where no
        violation was found (unconstrained joints) or it admits any angle (half a turn or
        more), NaN where infeasible."""
        with np.errstate(over="ignore", invalid="ignore"):
            turn = self.angular[None, :] & (self.sampled_upper[:, None] * self.weights >= np.pi)
        turn &= self.feasible[:, None]
        return np.where(turn, np.inf, self._per_joint(self.sampled_upper))

    def counts_per_revolution(self) -> npt.NDArray[np.float64]:
        """Encoder counts per revolution for resolution ``2 * tolerance`` (angular joints;
        NaN for prismatic and unconstrained joints and infeasible configurations), (N, J)."""
        tol_rad = self.scale[:, None] * self.weights[None, :]
        # a zero or subnormal tolerance needs more counts than a float holds: inf
        with np.errstate(divide="ignore", over="ignore"):
            counts = np.ceil(2 * np.pi / (2 * tol_rad))
        usable = self.angular[None, :] & ~self.unconstrained & self.feasible[:, None]
        return np.where(usable, counts, np.nan)

    def bits(self) -> npt.NDArray[np.float64]:
        """Encoder bits ``ceil(log2(counts))``, (N, J)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.ceil(np.log2(self.counts_per_revolution()))


def _joint_indices(chain: Chain, joints: Sequence[str] | None) -> list[int]:
    names = chain.model.joint_names
    if not joints:
        return list(range(len(names)))
    out = []
    for j in joints:
        if j not in names:
            raise PremoError(f"unknown joint {j!r}; joints are: {', '.join(names)}")
        out.append(names.index(j))
    return out


def synthesize_resolution(
    chain: Chain,
    accuracy: float,
    configs: npt.ArrayLike | Interval | None = None,
    joints: Sequence[str] | None = None,
    weights: Mapping[str, float] | None = None,
    rel_tol: float = 1e-3,
    samples: int = 256,
    rng: int = 0,
    workers: int | None = None,
    scheduler: str | None = None,
) -> Resolution:
    """The largest guaranteed joint tolerances for an end-effector accuracy.

    Parameters
    ----------
    chain : Chain
    accuracy : float
        Allowed position error on each axis, model length unit.
    configs : array_like (N, n_joints) or Interval (N, n_joints), optional
        Model units; an Interval asks for the guarantee over a whole box of configurations.
    joints : sequence of str, optional
        Joints whose sensors are synthesized (all by default).
    weights : mapping of joint name to weight, optional
        Relative tolerances (default 1 each): joint j gets ``weights[j] * s``, in internal
        units (rad or length).
    rel_tol : float
        Relative precision of the bisection on ``s``.
    workers, scheduler : optional
        Spread the configurations over a local Dask cluster of ``workers`` processes or
        the cluster at ``scheduler`` (the result is the same).
    """
    if (workers is not None or scheduler is not None) and not isinstance(configs, Interval):
        return _distributed(
            chain, accuracy, configs, joints, weights, rel_tol, samples, rng, workers, scheduler
        )
    if not accuracy > 0:
        raise PremoError(f"accuracy must be positive, got {accuracy}")
    idx, names, w = _chosen(chain, joints, weights)
    angular = np.array([chain.model.joints[i].is_angular for i in idx])
    Q, Qmid, cfg_out = _configurations(chain, configs)
    loose = loose_joints(chain, Q, idx, accuracy)
    free = loose.all(axis=1)
    # the budget the rest of the model uses: the error with the chosen joints exact
    exact = np.zeros(Q.shape[0])
    err = position_error(chain, joint_box(chain, Q.shape[0], idx, w, exact, loose), Q)
    committed = np.maximum(np.abs(err.lo), np.abs(err.hi)).max(axis=-1)
    g_lo, sampled = search(
        chain, Q, Qmid, idx, w, accuracy, loose, committed <= accuracy, rel_tol, samples, rng
    )
    g_lo = np.where(free, np.inf, g_lo)
    sampled = np.where(free, np.inf, sampled)
    feasible = (committed <= accuracy) & (free | (g_lo > 0))
    # a verified tolerance of half a turn or more admits any angle
    with np.errstate(invalid="ignore"):
        loose = loose | (angular[None, :] & (g_lo[:, None] * w[None, :] >= np.pi))
    unit, to_model = _units(chain, angular)
    return Resolution(
        names,
        w,
        g_lo,
        sampled,
        cfg_out,
        accuracy,
        unit,
        to_model,
        angular,
        loose,
        feasible,
        committed,
    )


def _chosen(
    chain: Chain, joints: Sequence[str] | None, weights: Mapping[str, float] | None
) -> tuple[list[int], tuple[str, ...], npt.NDArray[np.float64]]:
    """The chosen joints (indices and names) and their weights, checked."""
    idx = _joint_indices(chain, joints)
    names = tuple(chain.model.joint_names[i] for i in idx)
    w = np.array([float((weights or {}).get(n, 1.0)) for n in names])
    if weights:
        for k in weights:
            if k not in names:
                raise PremoError(
                    f"weight for {k!r}, which is not among the joints {', '.join(names)}"
                )
    if np.any(w <= 0):
        raise PremoError("weights must be positive")
    return idx, names, w


def _configurations(
    chain: Chain, configs: npt.ArrayLike | Interval | None
) -> tuple[Configurations | Interval, npt.NDArray[np.float64], npt.NDArray[np.float64] | Interval]:
    """The configurations as verified (their enclosures), their internal midpoints, and as
    the result reports them (model units)."""
    if isinstance(configs, Interval):
        # the box's ends as exact numbers in model units, times the enclosed unit factor
        Qiv = Interval(
            chain.model.config_enclosure(configs.lo)[0],
            chain.model.config_enclosure(configs.hi)[1],
        )
        return Qiv, np.asarray(Qiv.mid), configs
    cs = chain.configurations(configs)
    return cs, cs.internal, cs.model


def _units(chain: Chain, angular: npt.NDArray[np.bool_]) -> tuple[str, npt.NDArray[np.float64]]:
    """The unit of the tolerances and the factors from internal units to it, per joint."""
    scale = chain.model.angle_scale()
    unit = (
        chain.model.angle_unit
        if angular.all()
        else (chain.model.length_unit if not angular.any() else "model units")
    )
    return unit, np.array([1 / scale if a else 1.0 for a in angular])


def _one_chunk(args: tuple[Any, ...]) -> Resolution:
    chain, accuracy, configs, joints, weights, rel_tol, samples, rng = args
    return synthesize_resolution(chain, accuracy, configs, joints, weights, rel_tol, samples, rng)


def _distributed(
    chain: Chain,
    accuracy: float,
    configs: Any,
    joints: Sequence[str] | None,
    weights: Mapping[str, float] | None,
    rel_tol: float,
    samples: int,
    rng: int,
    workers: int | None,
    scheduler: str | None,
) -> Resolution:
    """The configurations in chunks on Dask workers, the results joined in order."""
    from premo.design.distributed import map_distributed

    every = chain.configurations(configs)
    cfg = every.model
    n_chunks = max(1, min(len(cfg), 4 * (workers or 2)))
    # chunks of the configurations with their exact enclosures, not of their floats
    chunks = [every[i] for i in np.array_split(np.arange(len(cfg)), n_chunks) if len(i)]
    parts = map_distributed(
        _one_chunk,
        [(chain, accuracy, c, joints, weights, rel_tol, samples, rng) for c in chunks],
        workers=workers,
        scheduler=scheduler,
    )
    first = parts[0]
    return Resolution(
        first.joints,
        first.weights,
        np.concatenate([p.scale for p in parts]),
        np.concatenate([p.sampled_upper for p in parts]),
        cfg,
        first.accuracy,
        first.unit,
        first.scales_to_model,
        first.angular,
        np.concatenate([p.unconstrained for p in parts]),
        np.concatenate([p.feasible for p in parts]),
        np.concatenate([p.committed for p in parts]),
    )
