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
    samples: int,
    rng: np.random.Generator,
) -> npt.NDArray[np.bool_]:
    """Whether sampled joint errors (corners and uniform draws, other parameters at their
    nominal values) break the accuracy at configuration k with tolerance ``weights * s[k]``."""
    import itertools

    m = len(joints)
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=m)))
    draws = rng.uniform(-1.0, 1.0, (samples, m))
    unit = np.concatenate([corners, draws])  # (S, m)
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
    """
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
    gen = np.random.default_rng(rng)
    # bracket the sampled violation: grow s until sampling breaks the accuracy
    s_hi = np.full(n, accuracy / max(1.0, float(np.max(np.abs(Qmid)) + 1.0)) * 1e-3)
    found = np.zeros(n, dtype=bool)
    for _ in range(80):
        bad = _violated_by_sampling(chain, Qmid, idx, w, s_hi, accuracy, samples, gen)
        found |= bad
        if found.all():
            break
        s_hi = np.where(found, s_hi, s_hi * 2.0)
    # sampled upper bound: bisect between the last clean and the first violating s
    up_lo, up_hi = np.where(found, s_hi / 2, s_hi), s_hi.copy()
    for _ in range(math.ceil(math.log2(1 / rel_tol)) + 1):
        mid = 0.5 * (up_lo + up_hi)
        bad = _violated_by_sampling(chain, Qmid, idx, w, mid, accuracy, samples, gen)
        up_hi = np.where(found & bad, mid, up_hi)
        up_lo = np.where(found & ~bad, mid, up_lo)
    sampled = np.where(found, up_hi, np.inf)
    # guaranteed s: bisection below the sampled bound
    g_lo = np.zeros(n)
    g_hi = np.where(found, up_hi, s_hi)
    ok0 = verify(chain, Q, idx, w, g_hi, accuracy)
    g_lo = np.where(ok0, g_hi, g_lo)
    for _ in range(60):
        if np.all((g_hi - g_lo) <= rel_tol * g_hi) or np.all(ok0):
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
