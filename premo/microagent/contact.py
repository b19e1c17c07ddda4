"""Coulomb stick-slip contacts and an event-driven integrator for them (eqs. 7.13-7.17).

Each body ``i`` of mass ``m_i`` rests on a surface that moves at a constant velocity ``u_i``
(0 for the substrate, the belt speed for the classical belt oscillator). A body is either
*stuck* (it moves with its surface; friction balances whatever force acts on it, as long as
that needs no more than ``mu_s N_i``) or *slipping* in a direction ``sigma_i = +-1`` relative
to the surface (kinetic friction ``-mu_d N_i sigma_i``). Transitions are located as events of
:func:`scipy.integrate.solve_ivp`, never smoothed:

* slipping -> the relative velocity crosses zero; the body then sticks if the force it feels
  is within the static limit, otherwise it slips the other way;
* stuck -> the force it feels reaches the static limit ``mu_s N_i``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

FloatArray = NDArray[np.float64]

#: applied (non-friction) forces on every body: ``(t, x, v) -> (n,)`` in N
ForceFunction = Callable[[float, FloatArray, FloatArray], FloatArray]
#: normal force on every body: ``(t, x, forces) -> (n,)`` in N, >= 0
NormalFunction = Callable[[float, FloatArray, FloatArray], FloatArray]


@dataclass(frozen=True)
class Contact:
    """A frictional contact with the substrate.

    Parameters
    ----------
    static_friction, dynamic_friction : float
        ``mu_s >= mu_d >= 0``.
    adhesion : float
        Downward adhesion force ``F_h``, N (adds to the weight in the normal force).
    """

    static_friction: float
    dynamic_friction: float
    adhesion: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.dynamic_friction <= self.static_friction:
            raise ValueError("friction coefficients need 0 <= mu_d <= mu_s")
        if self.adhesion < 0:
            raise ValueError("the adhesion force must be non-negative")


@dataclass
class StickSlipResult:
    """Output of :func:`integrate_stick_slip`.

    Attributes
    ----------
    times : ndarray, shape (m,)
        Sample times, s (the requested ones).
    positions, velocities : ndarray, shape (m, n)
        Body positions (m) and velocities (m/s) at the sample times.
    modes : ndarray of int, shape (m, n)
        0 stuck, +1/-1 slipping forwards/backwards relative to the surface.
    transitions : list of (float, int, int)
        Every mode change: (time, body, new mode), in time order.
    final_positions, final_velocities : ndarray, shape (n,)
    final_modes : ndarray of int, shape (n,)
    """

    times: FloatArray
    positions: FloatArray
    velocities: FloatArray
    modes: NDArray[np.int_]
    transitions: list[tuple[float, int, int]] = field(default_factory=list)
    final_positions: FloatArray = field(default_factory=lambda: np.zeros(0))
    final_velocities: FloatArray = field(default_factory=lambda: np.zeros(0))
    final_modes: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=int))


def _new_mode(force: float, limit: float) -> int:
    if abs(force) <= limit:
        return 0
    return 1 if force > 0 else -1


def integrate_stick_slip(
    masses: ArrayLike,
    surface_velocities: ArrayLike,
    static_friction: ArrayLike,
    dynamic_friction: ArrayLike,
    forces: ForceFunction,
    normals: NormalFunction,
    t_span: tuple[float, float],
    x0: ArrayLike,
    modes0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    sample_times: ArrayLike | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    max_step: float = np.inf,
    max_events: int = 1_000_000,
) -> StickSlipResult:
    """Integrate bodies with Coulomb stick-slip contacts, locating every transition.

    Parameters
    ----------
    masses : array_like, shape (n,)
        kg.
    surface_velocities : array_like, shape (n,)
        Velocity of the surface under each body, m/s (constant).
    static_friction, dynamic_friction : array_like, shape (n,)
        ``mu_s`` and ``mu_d`` per body.
    forces : callable
        Applied forces (all but friction), ``(t, x, v) -> (n,)``, N.
    normals : callable
        Normal forces ``(t, x, applied) -> (n,)``, N.
    t_span : (float, float)
        Start and end time, s.
    x0 : array_like, shape (n,)
        Initial positions, m.
    modes0 : array_like of int, shape (n,), optional
        Initial modes; default: all stuck (velocities equal to the surfaces').
    v0 : array_like, shape (n,), optional
        Initial velocities for slipping bodies (stuck ones get their surface's).
    sample_times : array_like, shape (m,), optional
        Times at which to report the state; default ``t_span``.
    rtol, atol, max_step : float
        Passed to :func:`scipy.integrate.solve_ivp` (RK45 with events).
    max_events : int
        Safety bound on the number of transitions.

    Returns
    -------
    StickSlipResult
    """
    m = np.asarray(masses, dtype=float)
    n = m.shape[0]
    u = np.broadcast_to(np.asarray(surface_velocities, dtype=float), (n,)).copy()
    mus = np.broadcast_to(np.asarray(static_friction, dtype=float), (n,)).copy()
    mud = np.broadcast_to(np.asarray(dynamic_friction, dtype=float), (n,)).copy()
    x = np.asarray(x0, dtype=float).copy()
    modes = np.zeros(n, dtype=int) if modes0 is None else np.asarray(modes0, dtype=int).copy()
    v = u.copy() if v0 is None else np.asarray(v0, dtype=float).copy()
    v[modes == 0] = u[modes == 0]
    t0, t_end = float(t_span[0]), float(t_span[1])
    samples = np.asarray([t0, t_end] if sample_times is None else sample_times, dtype=float)
    if np.any(np.diff(samples) < 0) or samples[0] < t0 or samples[-1] > t_end:
        raise ValueError("sample_times must be sorted and inside t_span")

    out_x = np.empty((samples.size, n))
    out_v = np.empty((samples.size, n))
    out_m = np.empty((samples.size, n), dtype=int)
    filled = 0
    transitions: list[tuple[float, int, int]] = []

    def settle(t: float, x: FloatArray, v: FloatArray, modes: NDArray[np.int_]) -> None:
        # stuck bodies that feel more than the static limit start slipping
        f = forces(t, x, v)
        nf = normals(t, x, f)
        for i in range(n):
            if modes[i] == 0:
                new = _new_mode(f[i], mus[i] * nf[i])
                if new != 0:
                    modes[i] = new
                    transitions.append((t, i, new))

    settle(t0, x, v, modes)
    t = t0
    while True:
        while filled < samples.size and samples[filled] <= t:
            out_x[filled], out_v[filled], out_m[filled] = x, v, modes
            filled += 1
        if t >= t_end:
            break
        cur = modes.copy()
        slipping = cur != 0

        def rhs(
            tt: float,
            y: FloatArray,
            cur: NDArray[np.int_] = cur,
            slipping: NDArray[np.bool_] = slipping,
        ) -> FloatArray:
            xx, vv = y[:n], y[n:]
            f = forces(tt, xx, vv)
            nf = normals(tt, xx, f)
            acc = np.where(slipping, (f - mud * nf * cur) / m, 0.0)
            return np.concatenate([np.where(slipping, vv, u), acc])

        events = []
        for i in range(n):
            if cur[i] != 0:

                def ev_slip(tt: float, y: FloatArray, i: int = i) -> float:
                    return float(y[n + i] - u[i])

                ev_slip.terminal = True  # type: ignore[attr-defined]
                ev_slip.direction = -float(cur[i])  # type: ignore[attr-defined]
                events.append(ev_slip)
            else:

                def ev_stick(tt: float, y: FloatArray, i: int = i) -> float:
                    xx, vv = y[:n], y[n:]
                    f = forces(tt, xx, vv)
                    nf = normals(tt, xx, f)
                    return float(abs(f[i]) - mus[i] * nf[i])

                ev_stick.terminal = True  # type: ignore[attr-defined]
                ev_stick.direction = 1.0  # type: ignore[attr-defined]
                events.append(ev_stick)
        pending = samples[filled:]
        sol = solve_ivp(
            rhs,
            (t, t_end),
            np.concatenate([x, v]),
            method="RK45",
            t_eval=pending if pending.size else None,
            events=events,
            rtol=rtol,
            atol=atol,
            max_step=max_step,
        )
        if sol.status == -1:
            raise RuntimeError(f"stick-slip integration failed: {sol.message}")
        reported = np.asarray(sol.t).size if pending.size else 0
        for k in range(reported):
            out_x[filled + k], out_v[filled + k] = sol.y[:n, k], sol.y[n:, k]
            out_m[filled + k] = cur
        filled += reported
        if sol.status == 1:
            hit = [k for k, te in enumerate(sol.t_events) if te.size]
            t = float(sol.t_events[hit[0]][0])
            y = sol.y_events[hit[0]][0]
            x, v = y[:n].copy(), y[n:].copy()
            f = forces(t, x, v)
            nf = normals(t, x, f)
            for k in hit:
                if cur[k] != 0:
                    # relative velocity reached zero: stick, or reverse if the force is too large
                    v[k] = u[k]
                    new = _new_mode(f[k], mus[k] * nf[k])
                else:
                    new = 1 if f[k] > 0 else -1
                if new != modes[k]:
                    modes[k] = new
                    transitions.append((t, k, new))
            if len(transitions) > max_events:
                raise RuntimeError("too many stick-slip transitions (chattering?)")
            # samples at exactly the event time were reported before the mode update
        else:
            t = t_end
            x, v = sol.y[:n, -1].copy(), sol.y[n:, -1].copy()
    return StickSlipResult(
        times=samples,
        positions=out_x,
        velocities=out_v,
        modes=out_m,
        transitions=transitions,
        final_positions=x,
        final_velocities=v,
        final_modes=modes.copy(),
    )
