"""The searches behind :func:`premo.design.resolution.synthesize_resolution`.

Per configuration, the largest scale ``s`` of the chosen joints' tolerances ``w_j * s``
that is guaranteed (interval verification) and the smallest one that sampling breaks;
which revolute joints are free (their full-circle error does not move the tool). Every
loop is batched over the configurations but decides each one alone, so that a chunked or
distributed run gives the same numbers.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from premo.design.guarantee import Configs, position_error, within
from premo.interval import Interval
from premo.interval.ctx import fp
from premo.kinematics.chain import Chain

#: a revolute joint whose full-circle error moves the tool by at most this fraction of the
#: accuracy does not constrain its encoder
UNCONSTRAINED = 1e-6
#: doublings of the number of halvings tried below the bisection's bracket (2**64 halvings
#: reach 0 from any float: a nearly used-up budget still gets its tiny tolerance)
HALVING_DOUBLINGS = 64


def _value_param(chain: Chain, joint: int) -> int:
    return chain.names.index(f"{chain.model.joint_names[joint]}.value")


def verify(
    chain: Chain,
    Q: Configs,
    joints: Sequence[int],
    weights: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    accuracy: float,
    loose: npt.NDArray[np.bool_] | None = None,
) -> npt.NDArray[np.bool_]:
    """Whether tolerance ``weights * s[k]`` is guaranteed at each configuration k; joints
    marked in ``loose`` (N, J) get +/- pi instead."""
    return within(chain, joint_box(chain, Q.shape[0], joints, weights, s, loose), Q, accuracy)


def joint_box(
    chain: Chain,
    n: int,
    joints: Sequence[int],
    weights: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    loose: npt.NDArray[np.bool_] | None,
) -> Interval:
    """The parameter boxes (n, n_parameters): the chosen joints at ``+/- weights * s``
    (``+/- pi`` where loose), every other parameter over its model box."""
    lo = np.repeat(chain.lo[None, :], n, axis=0)
    hi = np.repeat(chain.hi[None, :], n, axis=0)
    s = np.broadcast_to(np.asarray(s, dtype=float), (n,))
    for col, (j, w) in enumerate(zip(joints, weights, strict=True)):
        k = _value_param(chain, j)
        off = chain.nominal_parameters[k]
        half = w * s if loose is None else np.where(loose[:, col], np.pi, w * s)
        lo[:, k] = off - half
        hi[:, k] = off + half
    return Interval(lo, hi)


def loose_joints(
    chain: Chain, Q: Configs, joints: Sequence[int], accuracy: float
) -> npt.NDArray[np.bool_]:
    """(N, J): the revolute joints whose full-circle error alone (every other parameter at
    its nominal value) is guaranteed to move the tool by at most ``UNCONSTRAINED *
    accuracy``."""
    n = Q.shape[0]
    out = np.zeros((n, len(joints)), dtype=bool)
    nominal = Interval(chain.nominal_parameters, chain.nominal_parameters.copy())
    for col, j in enumerate(joints):
        if not chain.model.joints[j].is_angular:
            continue
        k = _value_param(chain, j)
        lo = np.repeat(nominal.lo[None, :], n, axis=0)
        hi = lo.copy()
        lo[:, k] -= np.pi
        hi[:, k] += np.pi
        err = position_error(chain, Interval(lo, hi), Q)
        reach = np.maximum(np.abs(err.lo), np.abs(err.hi)).max(axis=-1)
        out[:, col] = reach <= UNCONSTRAINED * accuracy
    return out


def _violated_by_sampling(
    chain: Chain,
    Q: npt.NDArray[np.float64],
    joints: Sequence[int],
    weights: npt.NDArray[np.float64],
    s: npt.NDArray[np.float64],
    accuracy: float,
    unit: npt.NDArray[np.float64],
    loose: npt.NDArray[np.bool_],
) -> npt.NDArray[np.bool_]:
    """Whether the sampled unit joint errors ``unit`` (S, m), scaled to ``weights * s[k]``
    (``pi`` where ``loose``; other parameters at their nominal values), break the accuracy
    at configuration k."""
    P = np.repeat(chain.nominal_parameters[None, None, :], len(unit), axis=1)
    P = np.repeat(P, Q.shape[0], axis=0)  # (N, S, n)
    for col, (j, w) in enumerate(zip(joints, weights, strict=True)):
        k = _value_param(chain, j)
        half = np.where(loose[:, col], np.pi, w * s)
        P[:, :, k] += unit[None, :, col] * half[:, None]
    p = np.stack(np.broadcast_arrays(*chain.position(fp, P, Q[:, None, :])), axis=-1)
    p0 = np.stack(np.broadcast_arrays(*chain.position(fp, chain.nominal_parameters, Q)), axis=-1)
    err = np.abs(p - p0[:, None, :])
    return np.any(err > accuracy, axis=(1, 2))


def _sampled_bound(
    chain: Chain,
    Qmid: npt.NDArray[np.float64],
    idx: Sequence[int],
    w: npt.NDArray[np.float64],
    accuracy: float,
    unit_err: npt.NDArray[np.float64],
    loose: npt.NDArray[np.bool_],
    free: npt.NDArray[np.bool_],
    n_iter: int,
) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Per configuration: whether sampling breaks the accuracy at some scale, the last
    scale of the bracket, and the smallest breaking scale found by bisection."""
    n = Qmid.shape[0]
    # bracket the sampled violation: from a start that is clean (every joint error a
    # thousandth of the accuracy per unit of reach, shrunk while sampling still breaks it:
    # a long arm, an extreme weight), grow s until sampling breaks the accuracy
    s_hi = accuracy * 1e-3 / (1.0 + np.max(np.abs(Qmid), axis=1)) / np.max(w)
    for _ in range(80):
        bad = _violated_by_sampling(chain, Qmid, idx, w, s_hi, accuracy, unit_err, loose)
        if not bad.any():
            break
        s_hi = np.where(bad, s_hi / 2, s_hi)
    found = np.zeros(n, dtype=bool)
    for _ in range(80):
        bad = _violated_by_sampling(chain, Qmid, idx, w, s_hi, accuracy, unit_err, loose)
        found |= bad
        if (found | free).all():
            break
        s_hi = np.where(found, s_hi, s_hi * 2.0)
    # sampled upper bound: bisect between the last clean and the first violating s
    up_lo, up_hi = np.where(found, s_hi / 2, s_hi), s_hi.copy()
    for _ in range(n_iter):
        mid = 0.5 * (up_lo + up_hi)
        bad = _violated_by_sampling(chain, Qmid, idx, w, mid, accuracy, unit_err, loose)
        up_hi = np.where(found & bad, mid, up_hi)
        up_lo = np.where(found & ~bad, mid, up_lo)
    return found, s_hi, up_hi


def search(
    chain: Chain,
    Q: Configs,
    Qmid: npt.NDArray[np.float64],
    idx: Sequence[int],
    w: npt.NDArray[np.float64],
    accuracy: float,
    loose: npt.NDArray[np.bool_],
    possible: npt.NDArray[np.bool_],
    rel_tol: float,
    samples: int,
    rng: int,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Guaranteed and sampled scale per configuration (0 where ``possible`` is False or
    nothing could be verified)."""
    free = np.asarray(loose.all(axis=1), dtype=bool)
    # one fixed set of unit joint errors (box corners and uniform draws) for every test,
    # and per-configuration iterations only, so that a configuration's answer does not
    # depend on the others (a chunked or distributed run gives the same numbers)
    gen = np.random.default_rng(rng)
    corners = np.array(list(itertools.product((-1.0, 1.0), repeat=len(idx))))
    unit_err = np.concatenate([corners, gen.uniform(-1.0, 1.0, (samples, len(idx)))])
    n_iter = math.ceil(math.log2(1 / rel_tol)) + 1
    found, s_hi, up_hi = _sampled_bound(
        chain, Qmid, idx, w, accuracy, unit_err, loose, free, n_iter
    )
    sampled = np.where(found, up_hi, np.inf)
    # guaranteed s: bisection below the sampled bound, to rel_tol of it
    g_hi = np.where(found, up_hi, s_hi)
    ok0 = verify(chain, Q, idx, w, g_hi, accuracy, loose) | ~possible
    g_lo = np.where(ok0 & possible, g_hi, 0.0)
    for _ in range(n_iter):
        if np.all(ok0):
            break
        mid = np.where(ok0, g_hi, 0.5 * (g_lo + g_hi))
        ok = verify(chain, Q, idx, w, mid, accuracy, loose)
        g_lo = np.where(ok & possible, mid, g_lo)
        g_hi = np.where(ok | ok0, g_hi, mid)
    rows = np.flatnonzero(possible & ~free & (g_lo == 0))
    if rows.size:
        g_lo[rows] = _descend(chain, Q[rows], idx, w, accuracy, loose[rows], g_hi[rows], n_iter)
    return g_lo, sampled


def _descend(
    chain: Chain,
    Q: Configs,
    idx: Sequence[int],
    w: npt.NDArray[np.float64],
    accuracy: float,
    loose: npt.NDArray[np.bool_],
    s_bad: npt.NDArray[np.float64],
    n_iter: int,
) -> npt.NDArray[np.float64]:
    """The guaranteed scale below ``s_bad`` (which fails) where the accuracy holds with the
    joints exact: the first verified octave ``s_bad * 2**-k`` (k found by doubling, then
    bisecting, the number of halvings: tens of tests even at subnormal scales), then
    bisection within it (0 if it underflows)."""
    k_fail = np.zeros(len(s_bad), dtype=np.int64)
    k_pass = np.full(len(s_bad), -1, dtype=np.int64)
    step = np.ones(len(s_bad), dtype=np.int64)
    todo = np.ones(len(s_bad), dtype=bool)
    for _ in range(HALVING_DOUBLINGS):
        if not todo.any():
            break
        k = np.where(todo, k_fail + step, k_fail)
        probe = np.ldexp(s_bad, -k)
        ok = verify(chain, Q, idx, w, probe, accuracy, loose)
        k_pass = np.where(todo & ok, k, k_pass)
        k_fail = np.where(todo & ~ok, k, k_fail)
        step = np.where(todo & ~ok, 2 * step, step)
        todo &= ~ok & (probe > 0)
    for _ in range(HALVING_DOUBLINGS):
        gap = (k_pass >= 0) & (k_pass - k_fail > 1)
        if not gap.any():
            break
        k = np.where(gap, (k_fail + k_pass) // 2, k_pass)
        ok = verify(chain, Q, idx, w, np.ldexp(s_bad, -k), accuracy, loose)
        k_pass = np.where(gap & ok, k, k_pass)
        k_fail = np.where(gap & ~ok, k, k_fail)
    found = k_pass >= 0
    lo = np.where(found, np.ldexp(s_bad, -np.maximum(k_pass, 0)), 0.0)
    hi = np.where(found, np.ldexp(s_bad, -k_fail), s_bad)
    for _ in range(n_iter):
        mid = 0.5 * (lo + hi)
        ok = verify(chain, Q, idx, w, mid, accuracy, loose) & (lo > 0)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    return lo
