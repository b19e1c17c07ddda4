"""Mechanical tolerance allocation (thesis 6.3.2): the largest guaranteed tolerances.

The user names parameters (shared named parameters of the model, or field components such as
``theta.point.x``) and a target deviation; premo returns half-widths ``t_i`` such that, with
every named parameter anywhere in ``nominal_i +/- t_i`` (and every other parameter anywhere
in its model box), the end-effector position stays within ``+/- target`` of its nominal
position on every axis at every given configuration: a guarantee, verified in interval
arithmetic (:func:`premo.design.guarantee.within`).

The shape of the tolerance box comes from a cost model ``cost = sum_i c_i / t_i`` (tighter
tolerances cost more): minimised, with scipy, against the first-order worst-case error
``sum_i |J_ai| t_i <= target`` per axis ``a`` and configuration, ``J`` enclosed over a small
box around the nominal parameters; or from user weights ``t_i = w_i s``. Its size is then the
largest scale verified by bisection, so the allocated box is guaranteed whatever the
linearisation missed.

Two answers are not numbers. A parameter that has no first-order effect on the position at
the given configurations (a misalignment of an axis that does not move there) is
*unconstrained* when, over ``+/- UNCONSTRAINED_SPAN`` (times its size), it moves the tool by
at most ``UNCONSTRAINED`` times the target at first order and the verification holds with it
anywhere in that span: it needs no tolerance. The allocation is *infeasible* when the target
fails with every allocated parameter exact: the model's other tolerances use up the
budget.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.design.guarantee import position_error, within
from premo.errors import PremoError
from premo.interval import Interval, dual
from premo.interval import arithmetic as ar
from premo.interval.ctx import Context
from premo.kinematics.chain import Chain

#: half-width (times max(1, |nominal|)) at which a parameter without first-order effect is
#: verified before it is reported as unconstrained
UNCONSTRAINED_SPAN = 1e6
#: ... by at most this fraction of the target at first order
UNCONSTRAINED = 1e-6


@dataclass(frozen=True)
class Allocation:
    """Allocated tolerances.

    Attributes
    ----------
    names : tuple of str
        The parameters, as named by the chain.
    tolerances : ndarray, shape (P,)
        Guaranteed half-widths, internal units (model length unit, rad, plain numbers).
    units : tuple of str
    cost : float
        ``sum c_i / t_i`` for the cost weights used.
    verified : bool
        Whether the final box passed the interval verification (always True on return).
    sampled_violation_scale : float
        Smallest factor by which the allocated box must grow before sampling finds a
        violation (``inf`` if none up to 2**10): how close the guarantee is to the truth.
    feasible : bool
        False when the target fails with every allocated parameter exact (then the
        tolerances are NaN and ``verified`` is False).
    committed : float
        Guaranteed bound of the largest position error on any axis with the allocated
        parameters exact (unconstrained ones over their span), model length unit: the part
        of the target the rest of the model uses.
    unconstrained : tuple of str
        Parameters that need no tolerance (their tolerance is ``inf``).
    """

    names: tuple[str, ...]
    tolerances: npt.NDArray[np.float64]
    units: tuple[str, ...]
    cost: float
    verified: bool
    sampled_violation_scale: float
    feasible: bool = True
    committed: float = 0.0
    unconstrained: tuple[str, ...] = ()


def _unit(chain: Chain, kind: str) -> str:
    m = chain.model
    return {"length": m.length_unit, "angle": "rad", "pitch": f"{m.length_unit}/rad"}.get(kind, "1")


def _box(chain: Chain, idx: Sequence[int], tol: npt.NDArray[np.float64], n: int) -> Interval:
    lo = np.repeat(chain.lo[None, :], n, axis=0)
    hi = np.repeat(chain.hi[None, :], n, axis=0)
    nom = chain.nominal_parameters
    for k, t in zip(idx, tol, strict=True):
        if np.isinf(t):
            t = UNCONSTRAINED_SPAN * max(1.0, abs(float(nom[k])))
        # rounded outward, so the box verified holds the whole tolerance reported
        wide = ar.add(Interval(nom[k], nom[k]), Interval(-t, t))
        lo[:, k], hi[:, k] = wide.lo, wide.hi
    return Interval(lo, hi)


def _sensitivities(
    chain: Chain, idx: Sequence[int], Q: npt.NDArray[np.float64], target: float
) -> npt.NDArray[np.float64]:
    """``|J_ai|`` enclosed over a small box, shape (N*3, P): error per unit tolerance."""
    n = Q.shape[0]
    probe = np.full(len(idx), target * 1e-3)
    box = _box(chain, idx, probe, n)

    def position(ctx: Context, P: Any) -> list[Any]:
        return chain.position(ctx, P, Q)

    rows = [
        np.zeros((len(idx), n)) if dx is None else ar.mag(dx)
        for dx in dual.jacobian(position, box, list(idx), (n,))
    ]
    return np.concatenate([r.T for r in rows], axis=0)


def _shape_from_cost(
    g: npt.NDArray[np.float64], cost: npt.NDArray[np.float64], target: float
) -> npt.NDArray[np.float64]:
    """Minimise sum c_i / t_i subject to g @ t <= target (rows: axis x configuration)."""
    from scipy.optimize import minimize

    g = g[np.any(g > 0, axis=1)]
    if g.size == 0:
        raise PremoError("the chosen parameters do not move the end effector")
    # solved for u = t / target with costs relative to the largest: the optimum's shape is
    # the same, and no target or cost near the ends of the float range overflows
    c = cost / np.max(cost)
    # single-constraint optimum as the start: u_i ~ sqrt(c_i / g_i)
    gmax = np.maximum(g.max(axis=0), 1e-300)
    u0 = np.sqrt(c / gmax)
    u0 /= np.max(g @ u0)
    x0 = np.log(u0)

    def obj(x: npt.NDArray[np.float64]) -> float:
        return float(np.sum(c * np.exp(-x)))

    def jac(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return -c * np.exp(-x)

    cons = {
        "type": "ineq",
        "fun": lambda x: 1.0 - g @ np.exp(x),
        "jac": lambda x: -(g * np.exp(x)[None, :]),
    }
    res = minimize(
        obj,
        x0,
        jac=jac,
        constraints=[cons],
        bounds=[(v - 30.0, v + 30.0) for v in x0],
        method="SLSQP",
        options={"maxiter": 200, "ftol": 1e-12},
    )
    x = res.x if res.success else x0
    return target * np.exp(x)


def _per_name(
    chain: Chain, idx: Sequence[int], values: Mapping[str, float] | None, what: str
) -> npt.NDArray[np.float64]:
    """Per allocated parameter, the value of ``values`` for its name or a prefix of it (1
    where none is given)."""
    names = [chain.names[i] for i in idx]
    out = np.ones(len(idx))
    for key, v in (values or {}).items():
        hit = [k for k, nm in enumerate(names) if nm == key or nm.startswith(key + ".")]
        if not hit:
            raise PremoError(
                f"{what} for {key!r}, which is not among the allocated "
                f"parameters {', '.join(names)}"
            )
        if not v > 0:
            raise PremoError(f"{what} for {key!r} must be positive, got {v}")
        out[hit] = float(v)
    return out


def _unconstrained(
    chain: Chain,
    idx: Sequence[int],
    g: npt.NDArray[np.float64],
    target: float,
    ok_box: Callable[[npt.NDArray[np.float64]], bool],
) -> npt.NDArray[np.bool_]:
    """The allocated parameters that need no tolerance (see the module docstring)."""
    # at first order, over its whole span, the parameter moves the tool by a negligible
    # part of the target at every configuration (rounding-level sensitivities included)
    span = UNCONSTRAINED_SPAN * np.maximum(1.0, np.abs(chain.nominal_parameters[idx]))
    flat = np.max(g, axis=0) * span <= UNCONSTRAINED * target
    if flat.any() and not ok_box(np.where(flat, np.inf, 0.0)):
        flat[:] = False  # an effect of higher order: allocate them like the others
    return np.asarray(flat, dtype=bool)


def allocate_tolerances(
    chain: Chain,
    target: float,
    parameters: Sequence[str],
    configs: npt.ArrayLike | None = None,
    cost: Mapping[str, float] | None = None,
    weights: Mapping[str, float] | None = None,
    rel_tol: float = 1e-3,
    samples: int = 512,
    rng: int = 0,
) -> Allocation:
    """Largest guaranteed tolerances of ``parameters`` for a position ``target`` deviation.

    Parameters
    ----------
    chain : Chain
    target : float
        Allowed deviation per axis, model length unit.
    parameters : sequence of str
        Chain parameter names or prefixes (:meth:`Chain.select`).
    configs : array_like, shape (N, n_joints), optional
        Model units; the model's configurations by default.
    cost : mapping of name to c_i, optional
        Cost weights (default 1 each) of the cost model ``sum c_i / t_i``.
    weights : mapping of name to w_i, optional
        Fixed shape ``t_i = w_i s`` instead of the cost model (internal units).
    """
    if not target > 0:
        raise PremoError(f"target deviation must be positive, got {target}")
    if chain.model.payload is not None:
        # the deflection boxes were enclosed over the file's tolerance boxes, which an
        # allocation replaces: they would no longer enclose the deflection
        raise PremoError(
            f"model {chain.model.name!r} has a payload, whose deflections are enclosed over "
            "the file's tolerance boxes; allocate tolerances on the model without its payload "
            "section, then check the loaded model with premo analyze"
        )
    if not parameters:
        raise PremoError("name at least one parameter to allocate")
    idx = chain.select(parameters)
    names = tuple(chain.names[i] for i in idx)
    c = _per_name(chain, idx, cost, "cost")
    cs = chain.configurations(configs)  # the guarantee uses their exact enclosures
    Q = cs.internal
    n = Q.shape[0]
    units = tuple(_unit(chain, chain.parameters[i].kind) for i in idx)

    def ok_box(tol: npt.NDArray[np.float64]) -> bool:
        return bool(np.all(within(chain, _box(chain, idx, tol, n), cs, target)))

    g = _sensitivities(chain, idx, Q, target)
    flat = _unconstrained(chain, idx, g, target, ok_box)
    free = np.where(flat, np.inf, 0.0)
    err = position_error(chain, _box(chain, idx, free, n), cs)
    committed = float(np.max(np.maximum(np.abs(err.lo), np.abs(err.hi))))
    loose = tuple(nm for nm, f in zip(names, flat, strict=True) if f)
    if not committed <= target or flat.all():
        feasible = committed <= target
        tol = free if feasible else np.full(len(idx), np.nan)
        cost_sum = 0.0 if feasible else float("inf")
        return Allocation(
            names, tol, units, cost_sum, feasible, float("inf"), feasible, committed, loose
        )
    active = ~flat
    if weights:
        shape = _per_name(chain, idx, weights, "weight")
    else:
        shape = np.zeros(len(idx))
        shape[active] = _shape_from_cost(g[:, active], c[active], target)
    s = _largest_scale(lambda x: ok_box(np.where(flat, np.inf, shape * x)), rel_tol)
    if s == 0.0:  # the target holds with the parameters exact, but with no positive width
        nan = np.full(len(idx), np.nan)
        return Allocation(names, nan, units, float("inf"), False, np.nan, False, committed, loose)
    tol = np.where(flat, np.inf, shape * s)
    with np.errstate(over="ignore"):  # a subnormal tolerance costs more than a float holds
        cost_sum = float(np.sum(c[active] / tol[active]))
    return Allocation(
        names,
        tol,
        units,
        cost_sum,
        True,
        _sampled_scale(chain, idx, np.where(flat, 0.0, tol), Q, target, samples, rng),
        True,
        committed,
        loose,
    )


def _largest_scale(ok: Callable[[float], bool], rel_tol: float) -> float:
    """The largest verified scale ``s`` to ``rel_tol`` (0.0 if none above the subnormals):
    the linearised optimum is near 1, so grow or halve from there, then bisect."""
    lo_s, hi_s = 0.0, 1.0
    if ok(hi_s):
        lo_s, hi_s = 1.0, 2.0
        while ok(hi_s):
            lo_s, hi_s = hi_s, hi_s * 2.0
            if hi_s > 2.0**40:
                raise PremoError(
                    "the chosen parameters do not limit the precision (no bound found)"
                )
    else:
        k = _first_verified_octave(ok)
        if k is None:
            return 0.0
        lo_s, hi_s = math.ldexp(1.0, -k), math.ldexp(1.0, 1 - k)
    for _ in range(200):
        if hi_s - lo_s <= rel_tol * hi_s:
            break
        mid = 0.5 * (lo_s + hi_s)
        if ok(mid):
            lo_s = mid
        else:
            hi_s = mid
    return lo_s


def _first_verified_octave(ok: Callable[[float], bool]) -> int | None:
    """The fewest halvings ``k`` of 1 that pass ``ok`` (1 fails), found by doubling and
    then bisecting ``k``: tens of tests even for a subnormal answer; None if none does."""
    k_fail, step = 0, 1
    while True:
        k = k_fail + step
        probe = math.ldexp(1.0, -k)
        if ok(probe):
            break
        if probe == 0.0:
            return None
        k_fail, step = k, 2 * step
    while k - k_fail > 1:
        mid = (k_fail + k) // 2
        if ok(math.ldexp(1.0, -mid)):
            k = mid
        else:
            k_fail = mid
    return k if math.ldexp(1.0, -k) > 0.0 else None


def _sampled_scale(
    chain: Chain,
    idx: Sequence[int],
    tol: npt.NDArray[np.float64],
    Q: npt.NDArray[np.float64],
    target: float,
    samples: int,
    rng: int,
) -> float:
    """Smallest growth factor of the box at which corners/samples break the target."""
    from premo.interval.ctx import fp

    gen = np.random.default_rng(rng)
    m = len(idx)
    corners = (
        np.array(np.meshgrid(*[[-1.0, 1.0]] * m)).reshape(m, -1).T
        if m <= 12
        else gen.choice([-1.0, 1.0], (4096, m))
    )
    unit = np.concatenate([corners, gen.uniform(-1, 1, (samples, m))])
    p0 = np.stack(np.broadcast_arrays(*chain.position(fp, chain.nominal_parameters, Q)), -1)

    def bad(f: float) -> bool:
        P = np.repeat(chain.nominal_parameters[None, :], len(unit), axis=0)
        P[:, idx] += unit * tol * f
        # a sample beyond the float range (inf, or NaN from inf - inf) counts as a violation
        with np.errstate(over="ignore", invalid="ignore"):
            p = np.stack(np.broadcast_arrays(*chain.position(fp, P[None], Q[:, None])), -1)
            dev = np.abs(p - p0[:, None])
        return bool(np.any(~(dev <= target)))

    lo_f, hi_f = 1.0, 2.0
    while not bad(hi_f):
        lo_f, hi_f = hi_f, hi_f * 2
        if hi_f > 2.0**10:
            return float("inf")
    for _ in range(30):
        mid = 0.5 * (lo_f + hi_f)
        if bad(mid):
            hi_f = mid
        else:
            lo_f = mid
    return hi_f
