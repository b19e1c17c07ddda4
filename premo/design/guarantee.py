"""The guarantee test shared by the design problems: is the position error within bounds?

For parameter boxes ``X`` and configurations ``q`` (points or boxes), the error is the
deviation of the end-effector point from the one at the box centre ``c`` in the parameters
that vary (:meth:`~premo.kinematics.chain.Chain.free_columns`), the others (fixed numbers,
held as their thin enclosures) at one common value ``p``: ``f(q, x, p) - f(q, c, p)``. It
is enclosed by the mean-value form ``sum_j J_j([q], X) (X_j - c_j)`` over the free
parameters (its constant term cancels exactly, for every ``p``) and, at point
configurations, also by the natural extension ``f([q], X) - f([q], C)`` (``C``: the
centre in the free parameters, the box in the others, :meth:`Chain.centres`); the
intersection of both is used. One batched interval evaluation per call.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.forms import as_interval
from premo.analysis.pose import config_enclosure
from premo.interval import Interval, dual, sets
from premo.interval import arithmetic as ar
from premo.interval.ctx import Context, iv
from premo.kinematics.chain import Chain
from premo.kinematics.model import Configurations

#: point configurations with their exact enclosures, internal floats (exact), or a box
Configs = Configurations | npt.NDArray[np.float64] | Interval


def position_error(chain: Chain, box: Interval, Q: Configs) -> Interval:
    """Enclosure of the position error for parameter boxes (N, n) at configs Q (N, nj).

    Parameters
    ----------
    chain : Chain
    box : Interval, shape (N, n_parameters)
        Internal units; the error is taken relative to the box centres in the parameters
        that vary (see the module docstring).
    Q : Configurations, ndarray or Interval, shape (N, n_joints)
        Point configurations (:meth:`Chain.configurations`: the enclosures of their exact
        values), internal floats taken as exact, or an interval box of them (internal).

    Returns
    -------
    Interval, shape (N, 3)
        Contains ``f(q, x, p) - f(q, c, p)`` for every ``q`` in ``Q``, ``x`` in ``box`` and
        fixed value ``p`` in its enclosure.
    """
    n = Q.shape[0]
    point_configs = not isinstance(Q, Interval)
    qe = Q if isinstance(Q, Interval) else config_enclosure(Q)
    full = box.broadcast_to((n, box.shape[-1])) if box.shape[0] != n else box
    free = chain.free_columns(full)
    if not free:
        z = np.zeros((n, 3))
        return Interval(z, z.copy())

    def position(ctx: Context, P: Any) -> list[Any]:
        return chain.position(ctx, P, qe)

    centre = chain.centres(full, free)
    # the mean-value form without its constant term, which cancels exactly
    terms = dual.linear_terms(dual.jacobian(position, full, free), full, centre, free)
    zero = Interval(np.zeros(n), np.zeros(n))
    err = iv.stack([zero if t is None else t for t in terms], axis=-1)
    if point_configs:
        nat, fc = ([as_interval(o, (n,)) for o in position(iv, P)] for P in (full, centre))
        err_nat = iv.stack([ar.sub(a, b) for a, b in zip(nat, fc, strict=True)], axis=-1)
        err = sets.intersection(err, err_nat)
    return err


def within(
    chain: Chain, box: Interval, Q: Configs, accuracy: float | npt.ArrayLike
) -> npt.NDArray[np.bool_]:
    """Whether the position error is guaranteed within ``+/- accuracy`` on every axis,
    per configuration, shape (N,). ``accuracy`` may be per axis, shape (3,)."""
    err = position_error(chain, box, Q)
    a = np.asarray(accuracy, dtype=float)
    return np.all((err.lo >= -a) & (err.hi <= a), axis=-1)
