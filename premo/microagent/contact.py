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
from typing import Any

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


@dataclass(frozen=True)
class _Bodies:
    """The bodies of one integration: masses, surface speeds, frictions and loads, (n,)."""

    m: FloatArray
    u: FloatArray
    mus: FloatArray
    mud: FloatArray
    forces: ForceFunction
    normals: NormalFunction

    def loads(self, t: float, x: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Applied and normal forces."""
        f = self.forces(t, x, v)
        return f, self.normals(t, x, f)

    def settle(
        self,
        t: float,
        x: FloatArray,
        v: FloatArray,
        modes: NDArray[np.int_],
        transitions: list[tuple[float, int, int]],
    ) -> None:
        """Stuck bodies that feel more than the static limit start slipping (in place)."""
        f, nf = self.loads(t, x, v)
        for i in range(self.m.shape[0]):
            if modes[i] == 0:
                new = _new_mode(f[i], self.mus[i] * nf[i])
                if new != 0:
                    modes[i] = new
                    transitions.append((t, i, new))

    def rhs(self, cur: NDArray[np.int_]) -> Callable[[float, FloatArray], FloatArray]:
        """The equations of motion ``y = (x, v)`` while the modes stay ``cur``."""
        n = self.m.shape[0]
        slipping = cur != 0

        def rhs(tt: float, y: FloatArray) -> FloatArray:
            xx, vv = y[:n], y[n:]
            f, nf = self.loads(tt, xx, vv)
            acc = np.where(slipping, (f - self.mud * nf * cur) / self.m, 0.0)
            return np.concatenate([np.where(slipping, vv, self.u), acc])

        return rhs

    def events(self, cur: NDArray[np.int_]) -> list[Callable[[float, FloatArray], float]]:
        """One terminal event per body: a slipping one comes to rest on its surface, a
        stuck one reaches the static limit."""
        n = self.m.shape[0]
        events: list[Callable[[float, FloatArray], float]] = []
        for i in range(n):
            if cur[i] != 0:

                def ev_slip(tt: float, y: FloatArray, i: int = i) -> float:
                    return float(y[n + i] - self.u[i])

                ev_slip.terminal = True  # type: ignore[attr-defined]
                ev_slip.direction = -float(cur[i])  # type: ignore[attr-defined]
                events.append(ev_slip)
            else:

                def ev_stick(tt: float, y: FloatArray, i: int = i) -> float:
                    f, nf = self.loads(tt, y[:n], y[n:])
                    return float(abs(f[i]) - self.mus[i] * nf[i])

                ev_stick.terminal = True  # type: ignore[attr-defined]
                ev_stick.direction = 1.0  # type: ignore[attr-defined]
                events.append(ev_stick)
        return events

    def land(
        self,
        sol: Any,
        cur: NDArray[np.int_],
        modes: NDArray[np.int_],
        transitions: list[tuple[float, int, int]],
    ) -> tuple[float, FloatArray, FloatArray]:
        """The state at the first event of ``sol``, with the modes of the bodies it hit
        updated in place: ``(t, x, v)``."""
        n = self.m.shape[0]
        hit = [k for k, te in enumerate(sol.t_events) if te.size]
        t = float(sol.t_events[hit[0]][0])
        y = sol.y_events[hit[0]][0]
        x, v = y[:n].copy(), y[n:].copy()
        f, nf = self.loads(t, x, v)
        for k in hit:
            if cur[k] != 0:
                # relative velocity reached zero: stick, or reverse if the force is too large
                v[k] = self.u[k]
                new = _new_mode(f[k], self.mus[k] * nf[k])
            else:
                new = 1 if f[k] > 0 else -1
            if new != modes[k]:
                modes[k] = new
                transitions.append((t, k, new))
        return t, x, v


class _Samples:
    """The requested sample times and the states recorded at them so far."""

    def __init__(self, times: FloatArray, n: int) -> None:
        self.times = times
        self.x = np.empty((times.size, n))
        self.v = np.empty((times.size, n))
        self.modes = np.empty((times.size, n), dtype=int)
        self.filled = 0

    @property
    def pending(self) -> FloatArray:
        """Sample times not recorded yet."""
        return self.times[self.filled :]

    def hold(self, t: float, x: FloatArray, v: FloatArray, modes: NDArray[np.int_]) -> None:
        """Record the state at every pending sample time up to ``t``."""
        while self.filled < self.times.size and self.times[self.filled] <= t:
            self.x[self.filled], self.v[self.filled], self.modes[self.filled] = x, v, modes
            self.filled += 1

    def take(self, sol: Any, cur: NDArray[np.int_], asked: bool) -> None:
        """Record the samples a solver run reported (``asked``: it was given ``t_eval``)."""
        n = self.x.shape[1]
        reported = np.asarray(sol.t).size if asked else 0
        for k in range(reported):
            self.x[self.filled + k], self.v[self.filled + k] = sol.y[:n, k], sol.y[n:, k]
            self.modes[self.filled + k] = cur
        self.filled += reported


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

    def per_body(values: ArrayLike) -> FloatArray:
        return np.broadcast_to(np.asarray(values, dtype=float), (n,)).copy()

    bodies = _Bodies(
        m,
        per_body(surface_velocities),
        per_body(static_friction),
        per_body(dynamic_friction),
        forces,
        normals,
    )
    u = bodies.u
    x = np.asarray(x0, dtype=float).copy()
    modes = np.zeros(n, dtype=int) if modes0 is None else np.asarray(modes0, dtype=int).copy()
    v = u.copy() if v0 is None else np.asarray(v0, dtype=float).copy()
    v[modes == 0] = u[modes == 0]
    t0, t_end = float(t_span[0]), float(t_span[1])
    times = np.asarray([t0, t_end] if sample_times is None else sample_times, dtype=float)
    if np.any(np.diff(times) < 0) or times[0] < t0 or times[-1] > t_end:
        raise ValueError("sample_times must be sorted and inside t_span")
    samples = _Samples(times, n)
    transitions: list[tuple[float, int, int]] = []
    bodies.settle(t0, x, v, modes, transitions)
    solver = {"rtol": rtol, "atol": atol, "max_step": max_step}
    x, v = _integrate(bodies, samples, (t0, t_end), x, v, modes, transitions, solver, max_events)
    return StickSlipResult(
        times=times,
        positions=samples.x,
        velocities=samples.v,
        modes=samples.modes,
        transitions=transitions,
        final_positions=x,
        final_velocities=v,
        final_modes=modes.copy(),
    )


def _integrate(
    bodies: _Bodies,
    samples: _Samples,
    t_span: tuple[float, float],
    x: FloatArray,
    v: FloatArray,
    modes: NDArray[np.int_],
    transitions: list[tuple[float, int, int]],
    solver: dict[str, float],
    max_events: int,
) -> tuple[FloatArray, FloatArray]:
    """Run the solver from event to event over ``t_span``, recording samples and updating
    ``modes`` and ``transitions`` in place; the final positions and velocities."""
    n = bodies.m.shape[0]
    t, t_end = t_span
    while True:
        samples.hold(t, x, v, modes)
        if t >= t_end:
            return x, v
        cur = modes.copy()
        pending = samples.pending
        sol = solve_ivp(
            bodies.rhs(cur),
            (t, t_end),
            np.concatenate([x, v]),
            method="RK45",
            t_eval=pending if pending.size else None,
            events=bodies.events(cur),
            **solver,
        )
        if sol.status == -1:
            raise RuntimeError(f"stick-slip integration failed: {sol.message}")
        samples.take(sol, cur, bool(pending.size))
        if sol.status == 1:
            # samples at exactly the event time were recorded before the mode update
            t, x, v = bodies.land(sol, cur, modes, transitions)
            if len(transitions) > max_events:
                raise RuntimeError("too many stick-slip transitions (chattering?)")
        else:
            t = t_end
            x, v = sol.y[:n, -1].copy(), sol.y[n:, -1].copy()
