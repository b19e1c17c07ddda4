"""Periodic steady state of the quasi-static agent in closed form, vectorised over frequency.

In the periodic steady state a quasi-static walker (:func:`premo.microagent.walker.
walk_quasi_static`) is a play operator on its beam temperature: the contraction follows
``s_max = d(T_max) - F_kin,t / k(T_max)`` at the hottest instant and ``s_min = d(T_min) +
F_kin,c / k(T_min)`` at the coldest, provided both slips happen: the tension slip needs
``k(T_max) (d(T_max) - s_min) >= F_stat,t`` and the compression slip ``k(T_min) (d(T_min) -
s_max) <= -F_stat,c``. The walker then advances ``s_max - s_min`` per period when different
contacts slip in tension and in compression, and not at all otherwise (the same contact
slides back and forth). That needs only the extreme beam temperatures of the period, which
the modal solution of the network gives for many frequencies at once; the time series of the
walker is not needed. This holds when the beam temperature has one maximum and one minimum per
period (the laser heats it, then it cools), which :func:`side_velocities` checks.

It is what makes the robustness sampling (:mod:`premo.microagent.robustness`) fast; the
tests check it against the walker's own steady state (:meth:`premo.microagent.agent.Agent.
side_velocities`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo.microagent.thermal import ThermalNetwork
from premo.microagent.walker import Walker

FloatArray = NDArray[np.float64]

#: samples per laser phase that bracket the extreme beam temperatures (refined by Newton)
GRID = 32

__all__ = ["GRID", "NotUnimodalError", "beam_extremes", "side_velocities", "walker_steps"]


class NotUnimodalError(ValueError):
    """The beam temperature has more than one maximum per period: the closed form does not
    apply (use the walker's time series)."""


def _phase_node(
    net: ThermalNetwork, node: int, periods: FloatArray, duty: float
) -> tuple[list[tuple[FloatArray, FloatArray, FloatArray]], FloatArray]:
    """Per phase (on, off): base (F,), amplitudes (F, n), duration (F,) of the node's rise
    ``base + sum_k a_k exp(-lam_k t)``."""
    lam = net.rates
    row = net.modes[node] / np.sqrt(net.capacities[node])
    z0 = net.modal_from_rise(net.periodic_starts(periods, duty))
    zeq = net.modal_equilibrium(1.0)
    t_on, t_off = periods * duty, periods * (1.0 - duty)
    z1 = zeq + np.exp(-np.multiply.outer(t_on, lam)) * (z0 - zeq)
    on = (np.full(periods.shape, float(row @ zeq)), row * (z0 - zeq), t_on)
    off = (np.zeros(periods.shape), row * z1, t_off)
    return [on, off], lam


def beam_extremes(
    net: ThermalNetwork, node: int, frequencies: ArrayLike, duty: float
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest rise (K) of one node over a period in periodic steady state.

    Parameters
    ----------
    net : ThermalNetwork
    node : int
        The node (a beam section).
    frequencies : array_like, shape (F,)
        Pulse frequencies, Hz.
    duty : float
        Duty cycle in (0, 1).

    Returns
    -------
    t_min, t_max : ndarray, shape (F,), K

    Raises
    ------
    NotUnimodalError
        When the rise has more than one interior extremum in a phase.
    """
    periods = 1.0 / np.atleast_1d(np.asarray(frequencies, dtype=float))
    phases, lam = _phase_node(net, node, periods, duty)
    lows: list[FloatArray] = []
    highs: list[FloatArray] = []
    for base, amp, length in phases:
        ts = np.linspace(0.0, 1.0, GRID + 1)[None, :] * length[:, None]  # (F, G+1)
        decay = np.exp(-ts[..., None] * lam)  # (F, G+1, n)
        rise = base[:, None] + np.einsum("fgn,fn->fg", decay, amp)
        rate = np.einsum("fgn,fn->fg", decay, -lam * amp)
        turns = np.count_nonzero(np.diff(np.sign(rate), axis=1) != 0, axis=1)
        if np.any(turns > 1):
            raise NotUnimodalError("the beam temperature has several extrema in a laser phase")
        rows = np.arange(periods.size)
        for sign, out in ((-1.0, lows), (1.0, highs)):
            k = np.argmax(sign * rise, axis=1)
            best = rise[rows, k]
            inner = np.nonzero((k > 0) & (k < GRID))[0]  # an extremum at a phase end is exact
            if inner.size:
                t = _newton_extremum(ts[inner, k[inner]], amp[inner], lam, length[inner])
                refined = base[inner] + np.einsum("fn,fn->f", np.exp(-t[:, None] * lam), amp[inner])
                # Newton only ever improves on the best sample
                best[inner] = sign * np.maximum(sign * refined, sign * best[inner])
            out.append(best)
    return np.minimum(*lows), np.maximum(*highs)


def _newton_extremum(
    t: FloatArray, amp: FloatArray, lam: FloatArray, length: FloatArray
) -> FloatArray:
    """A few Newton steps on the rate from the grid's best sample, kept inside the phase."""
    for _ in range(4):
        e = np.exp(-t[:, None] * lam) * amp
        rate, curv = e @ -lam, e @ lam**2
        step = np.divide(rate, curv, out=np.zeros_like(rate), where=curv != 0)
        t = np.clip(t - step, 0.0, length)
    return t


def walker_steps(walker: Walker, t_min: FloatArray, t_max: FloatArray) -> FloatArray:
    """Advance (m) of one quasi-static walker per period, from its beam's extreme rises."""
    ch, lim = walker.chevron, walker.limits()
    (st_t, kin_t, body_t), (st_c, kin_c, body_c) = lim[1], lim[-1]
    d_hi, d_lo = ch.deflection(t_max), ch.deflection(t_min)
    k_hi, k_lo = ch.stiffness(t_max), ch.stiffness(t_min)
    s_hi = d_hi - kin_t / k_hi
    s_lo = d_lo + kin_c / k_lo
    with np.errstate(invalid="ignore"):
        slips = (k_hi * (d_hi - s_lo) >= st_t) & (k_lo * (d_lo - s_hi) <= -st_c)
    if body_t == body_c:
        return np.zeros_like(t_max)
    return np.where(slips, s_hi - s_lo, 0.0)


def side_velocities(
    net: ThermalNetwork,
    walkers: tuple[Walker, Walker],
    beams: tuple[int, int],
    frequencies: ArrayLike,
    duty: float,
) -> FloatArray:
    """Mean advance speed (m/s) of the left and right walkers, shape (F, 2).

    The closed form of the module docstring; equal to
    :meth:`~premo.microagent.agent.Agent.side_velocities` at each frequency.
    """
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    out = np.empty((f.size, 2))
    for k, (walker, node) in enumerate(zip(walkers, beams, strict=True)):
        lo, hi = beam_extremes(net, node, f, duty)
        out[:, k] = f * walker_steps(walker, lo, hi)
    return out
