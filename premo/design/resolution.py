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
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.design.guarantee import within
from premo.errors import PremoError
from premo.interval import Interval
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain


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

    def tolerance(self) -> npt.NDArray[np.float64]:
        """Guaranteed tolerance per configuration and joint, model units, (N, J)."""
        return self.scale[:, None] * self.weights[None, :] * self.scales_to_model[None, :]

    def sampled_tolerance(self) -> npt.NDArray[np.float64]:
        """Sampled upper bound of the tolerance, model units, (N, J)."""
        return self.sampled_upper[:, None] * self.weights[None, :] * self.scales_to_model[None, :]

    def counts_per_revolution(self) -> npt.NDArray[np.float64]:
        """Encoder counts per revolution for resolution ``2 * tolerance`` (angular joints;
        NaN for prismatic joints), (N, J)."""
        tol_rad = self.scale[:, None] * self.weights[None, :]
        with np.errstate(divide="ignore"):
            counts = np.ceil(2 * np.pi / (2 * tol_rad))
        return np.where(self.angular[None, :], counts, np.nan)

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


def _value_param(chain: Chain, joint: int) -> int:
    return chain.names.index(f"{chain.model.joint_names[joint]}.value")


def verify(
    chain: Chain,
    Q: npt.NDArray[np.float64] | Interval,
    joints: Sequence[int],
    weights: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    accuracy: float,
) -> npt.NDArray[np.bool_]:
    """Whether tolerance ``weights * s[k]`` is guaranteed at each configuration k."""
    n = Q.shape[0]
    lo = np.repeat(chain.lo[None, :], n, axis=0)
    hi = np.repeat(chain.hi[None, :], n, axis=0)
    for j, w in zip(joints, weights, strict=True):
        k = _value_param(chain, j)
        off = chain.nominal_parameters[k]
        lo[:, k] = off - w * s
        hi[:, k] = off + w * s
    return within(chain, Interval(lo, hi), Q, accuracy)


def _violated_by_sampling(
    chain: Chain,
    Q: npt.NDArray[np.float64],
    joints: Sequence[int],
    weights: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    accuracy: float,
    unit: npt.NDArray[np.float64],
) -> npt.NDArray[np.bool_]:
    """Whether the sampled unit joint errors ``unit`` (S, m), scaled to ``weights * s[k]``
    (other parameters at their nominal values), break the accuracy at configuration k."""
    P = np.repeat(chain.nominal_parameters[None, None, :], len(unit), axis=1)
    P = np.repeat(P, Q.shape[0], axis=0)  # (N, S, n)
    for col, (j, w) in enumerate(zip(joints, weights, strict=True)):
        k = _value_param(chain, j)
        P[:, :, k] += unit[None, :, col] * w * s[:, None]
    p = np.stack(np.broadcast_arrays(*chain.position(fp, P, Q[:, None, :])), axis=-1)
    p0 = np.stack(np.broadcast_arrays(*chain.position(fp, chain.nominal_parameters, Q)), axis=-1)
    err = np.abs(p - p0[:, None, :])
    return np.any(err > accuracy, axis=(1, 2))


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
    scale = chain.model.angle_scale()
    angular = np.array([chain.model.joints[i].is_angular for i in idx])
    if isinstance(configs, Interval):
        cols = np.array([scale if j.is_angular else 1.0 for j in chain.model.joints])
        Qiv = Interval(configs.lo * cols, configs.hi * cols)
        Q: npt.NDArray[np.float64] | Interval = Qiv
        Qmid = np.asarray(Qiv.mid)
        cfg_out: npt.NDArray[np.float64] | Interval = configs
    else:
        Qf = chain.configs_internal(configs)
        Q = Qf
        Qmid = Qf
        cfg_out = chain.model.config_from_internal(Qf)
    n = Q.shape[0]
    # one fixed set of unit joint errors (box corners and uniform draws) for every test,
    # and per-configuration iterations only, so that a configuration's answer does not
    # depend on the others (a chunked or distributed run gives the same numbers)
    import itertools

    gen = np.random.default_rng(rng)
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=len(idx))))
    unit_err = np.concatenate([corners, gen.uniform(-1.0, 1.0, (samples, len(idx)))])
    # bracket the sampled violation: grow s until sampling breaks the accuracy
    s_hi = accuracy * 1e-3 / (1.0 + np.max(np.abs(Qmid), axis=1))
    found = np.zeros(n, dtype=bool)
    for _ in range(80):
        bad = _violated_by_sampling(chain, Qmid, idx, w, s_hi, accuracy, unit_err)
        found |= bad
        if found.all():
            break
        s_hi = np.where(found, s_hi, s_hi * 2.0)
    n_iter = math.ceil(math.log2(1 / rel_tol)) + 1
    # sampled upper bound: bisect between the last clean and the first violating s
    up_lo, up_hi = np.where(found, s_hi / 2, s_hi), s_hi.copy()
    for _ in range(n_iter):
        mid = 0.5 * (up_lo + up_hi)
        bad = _violated_by_sampling(chain, Qmid, idx, w, mid, accuracy, unit_err)
        up_hi = np.where(found & bad, mid, up_hi)
        up_lo = np.where(found & ~bad, mid, up_lo)
    sampled = np.where(found, up_hi, np.inf)
    # guaranteed s: bisection below the sampled bound, to rel_tol of it
    g_hi = np.where(found, up_hi, s_hi)
    ok0 = verify(chain, Q, idx, w, g_hi, accuracy)
    g_lo = np.where(ok0, g_hi, 0.0)
    for _ in range(n_iter):
        if np.all(ok0):
            break
        mid = np.where(ok0, g_hi, 0.5 * (g_lo + g_hi))
        ok = verify(chain, Q, idx, w, mid, accuracy)
        g_lo = np.where(ok, mid, g_lo)
        g_hi = np.where(ok | ok0, g_hi, mid)
    unit = (
        chain.model.angle_unit
        if angular.all()
        else (chain.model.length_unit if not angular.any() else "model units")
    )
    to_model = np.array([1 / scale if a else 1.0 for a in angular])
    return Resolution(names, w, g_lo, sampled, cfg_out, accuracy, unit, to_model, angular)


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

    cfg = chain.model.config_from_internal(chain.configs_internal(configs))
    n_chunks = max(1, min(len(cfg), 4 * (workers or 2)))
    chunks = [c for c in np.array_split(cfg, n_chunks) if len(c)]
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
    )
