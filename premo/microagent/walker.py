"""One side of the agent as a two-mass stick-slip walker (eqs. 7.13-7.18).

Mass ``m1`` (frame and half the beams) stands on the dimple at the front, mass ``m2`` (shuttle
share, leg and the other half of the beams) on the foot behind it; the chevron between them
pulls with the tension ``F = k(theta) (d(dT) - s)`` (eq. 7.18), ``s = x2 - x1`` being the
contraction of the agent. The body is tilted by ``beta`` (``beta1`` contracted, when ``F > 0``;
``beta0`` at rest, when ``F < 0``), so the actuator force loads one contact and unloads the
other (eq. 7.13): ``N1 = W1 + F sin(beta)`` under the dimple and ``N2 = W2 - F sin(beta)``
under the foot, ``W = F_h + m g``.

Two models of the same walker:

* :func:`walk_dynamic`: the full model (eq. 7.17) with inertia, every stick and slip located as
  an event by :func:`premo.microagent.contact.integrate_stick_slip`;
* :func:`walk_quasi_static`: the inertia-free reduction. With no inertia both contacts carry
  the same force ``|F|``; the one with the lower static limit slips when ``|F|`` reaches it,
  and then slides with ``|F|`` held at its kinetic level, so ``s`` follows
  ``d(dT) -+ F_kin / k(dT)`` while the beam temperature keeps moving the same way and sticks
  at the next temperature extremum. It is a play (backlash) operator on the beam temperature:
  per cycle the walker advances ``d(dT_max) - d(dT_min) - F_kin,t / k_max - F_kin,c / k_min``
  (when both slips happen). It is valid when the mechanical period ``2 pi sqrt(m/k)`` is far
  shorter than the laser phases and ``mu_s - mu_d`` is small: the dynamic model overshoots
  each slip by up to ``2 (F_s - F_kin) / k`` and then re-sticks, which the reduction replaces
  by steady sliding.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from premo.microagent.chevron import Chevron
from premo.microagent.contact import Contact, integrate_stick_slip

FloatArray = NDArray[np.float64]
#: root-search iterations: enough for bisection across the whole float range (a pulse period
#: of 1e30 s puts a millisecond slip 150 halvings into its phase)
_ITER = 2200
#: beam temperature rise within one laser phase: ``(times since phase start) -> rises``
RiseFunction = Callable[[FloatArray], FloatArray]

GRAVITY = 9.80665


@dataclass(frozen=True)
class Walker:
    """One actuator with its two contacts.

    Parameters
    ----------
    chevron : Chevron
        The actuator.
    dimple, foot : Contact
        Friction coefficients; their ``adhesion`` is the share of adhesion this walker carries.
    masses : (float, float)
        ``(m1, m2)`` in kg.
    tilt_rest, tilt_contracted : float
        ``beta0`` and ``beta1`` in rad.
    """

    chevron: Chevron
    dimple: Contact
    foot: Contact
    masses: tuple[float, float]
    tilt_rest: float
    tilt_contracted: float

    @property
    def loads(self) -> tuple[float, float]:
        """Normal loads without actuator force, ``W_i = F_h,i + m_i g``, N."""
        return (
            self.dimple.adhesion + self.masses[0] * GRAVITY,
            self.foot.adhesion + self.masses[1] * GRAVITY,
        )

    def normals(self, tension: FloatArray | float) -> FloatArray:
        """Normal forces ``(N1, N2)`` under the actuator tension (eq. 7.13), shape (2, ...)."""
        f = np.asarray(tension, dtype=float)
        beta = np.where(f > 0, self.tilt_contracted, self.tilt_rest)
        w1, w2 = self.loads
        return np.maximum(np.stack([w1 + f * np.sin(beta), w2 - f * np.sin(beta)]), 0.0)

    def limits(self) -> dict[int, tuple[float, float, int]]:
        """Quasi-static slip thresholds per force sign.

        Returns
        -------
        dict
            ``{+1: (F_static, F_kinetic, body), -1: (...)}`` for tension (+1) and compression
            (-1): magnitudes in N of the force at which the weaker contact starts to slip and
            keeps sliding, and which body slips (0 dimple, 1 foot). Solved from
            ``|F| = mu N(F)`` with the normal forces of eq. 7.13.
        """
        w1, w2 = self.loads
        out: dict[int, tuple[float, float, int]] = {}
        for sign, beta in ((1, self.tilt_contracted), (-1, self.tilt_rest)):
            sb = np.sin(beta)

            # tension unloads the foot (+) and loads the dimple; compression the reverse
            def level(mu: float, load: float, unloads: bool, sb: float = sb) -> float:
                denom = 1.0 + mu * sb if unloads else 1.0 - mu * sb
                return mu * load / denom if denom > 0 else np.inf

            s_dimple = level(self.dimple.static_friction, w1, unloads=sign < 0)
            s_foot = level(self.foot.static_friction, w2, unloads=sign > 0)
            if s_foot <= s_dimple:
                out[sign] = (s_foot, level(self.foot.dynamic_friction, w2, sign > 0), 1)
            else:
                out[sign] = (s_dimple, level(self.dimple.dynamic_friction, w1, sign < 0), 0)
        return out

    def mechanical_period(self, rise: float = 0.0) -> float:
        """Period ``2 pi sqrt(m_min / k)`` of the fastest slip oscillation, s."""
        k = float(self.chevron.stiffness(rise))
        return float(2 * np.pi * np.sqrt(min(self.masses) / k))


@dataclass
class WalkState:
    """Mechanical state of a walker: positions (m) of dimple and foot, slip mode.

    ``mode``: 0 stuck, +1 sliding under tension, -1 sliding under compression
    (quasi-static); per body in the dynamic model.
    """

    dimple: float = 0.0
    foot: float = 0.0
    mode: int = 0
    velocities: FloatArray = field(default_factory=lambda: np.zeros(2))
    modes: NDArray[np.int_] = field(default_factory=lambda: np.zeros(2, dtype=int))

    @property
    def contraction(self) -> float:
        """``s = x2 - x1`` (m): positive when the agent is shorter than at rest."""
        return self.foot - self.dimple


@dataclass
class WalkTrace:
    """Positions sampled during a walk.

    Attributes
    ----------
    times : ndarray, shape (m,), s
    dimple, foot : ndarray, shape (m,), m
    events : list of (float, str)
        Stick-slip transitions, e.g. ``(t, "foot slips")``, ``(t, "stick")``.
    contacts : ndarray of int, shape (m,)
        Contact state at each sample: bit 0 set while the foot slips, bit 1 while the dimple
        slips (0 both stuck, 1 foot, 2 dimple, 3 both: the last only in the dynamic model).
    """

    times: FloatArray
    dimple: FloatArray
    foot: FloatArray
    events: list[tuple[float, str]]
    contacts: NDArray[np.int_] = field(default_factory=lambda: np.zeros(0, dtype=int))


def monotone_pieces(
    rise: RiseFunction, rate: RiseFunction, duration: float, grid: int = 24
) -> list[tuple[float, float]]:
    """Split ``[0, duration]`` at the interior extrema of a rise function.

    Extrema are bracketed by sign changes of ``rate`` on a ``grid``-point grid and refined with
    :func:`scipy.optimize.brentq`. Returns the ``(start, end)`` pieces in order.
    """
    ts = np.linspace(0.0, duration, grid + 1)
    rs = rate(ts)
    cuts = [0.0]
    for i in range(grid):
        a, b = rs[i], rs[i + 1]
        if a == 0.0 or a * b >= 0.0:
            continue
        root = brentq(
            lambda t: float(rate(np.array([t]))[0]), ts[i], ts[i + 1], xtol=1e-15, maxiter=_ITER
        )
        if cuts[-1] < root < duration:
            cuts.append(float(root))
    cuts.append(duration)
    return list(itertools.pairwise(cuts))


def walk_quasi_static(
    walker: Walker,
    state: WalkState,
    rise: RiseFunction,
    rate: RiseFunction,
    duration: float,
    t_offset: float = 0.0,
    sample_times: FloatArray | None = None,
) -> WalkTrace:
    """Advance the quasi-static walker through one laser phase (in place on ``state``).

    Parameters
    ----------
    walker : Walker
    state : WalkState
        Updated to the end of the phase.
    rise, rate : callable
        Beam temperature rise (K) and its rate (K/s) at times since the phase start
        (vectorised).
    duration : float
        Phase length, s.
    t_offset : float
        Absolute time of the phase start (for the reported times), s.
    sample_times : ndarray, optional
        Times since the phase start at which to sample the positions.

    Returns
    -------
    WalkTrace
    """
    ch = walker.chevron
    limits = walker.limits()
    samples = np.zeros(0) if sample_times is None else np.asarray(sample_times, dtype=float)
    out_d = np.empty(samples.size)
    out_f = np.empty(samples.size)
    out_c = np.zeros(samples.size, dtype=int)
    events: list[tuple[float, str]] = []
    body_name = ("dimple", "foot")
    for ta, tb in monotone_pieces(rise, rate, duration):
        ra, rb = rise(np.array([ta, tb]))
        sign = 1 if rb > ra else -1
        if state.mode == -sign:
            state.mode = 0
            events.append((t_offset + ta, "stick"))
        s_stuck = state.contraction
        if state.mode == 0:
            t_slip = _slip_start(ch, rise, sign * limits[sign][0], s_stuck, sign, ta, tb)
            if np.isfinite(t_slip):
                state.mode = sign
                events.append((t_offset + t_slip, f"{body_name[limits[sign][2]]} slips"))
        else:
            t_slip = ta
        piece = _Piece(
            ch,
            rise,
            limits[sign][1],
            state.dimple,
            state.foot,
            s_stuck,
            t_slip,
            sign,
            limits[sign][2],
        )
        if samples.size:
            sel = (samples >= ta) & (samples <= tb)
            if np.any(sel):
                out_d[sel], out_f[sel] = piece.positions(samples[sel])
                # a sample at a piece end belongs to the piece that starts there
                slides = sel & (samples >= t_slip) & (samples < tb)
                out_c[slides] = 1 if piece.body == 1 else 2
        end_d, end_f = piece.positions(np.array([tb]))
        state.dimple, state.foot = float(end_d[0]), float(end_f[0])
    return WalkTrace(
        times=t_offset + samples, dimple=out_d, foot=out_f, events=events, contacts=out_c
    )


def _slip_start(
    ch: Chevron,
    rise: RiseFunction,
    target: float,
    s_stuck: float,
    sign: int,
    ta: float,
    tb: float,
) -> float:
    """When, in the monotone piece ``[ta, tb]``, the force of the stuck walker (contraction
    ``s_stuck``) reaches the slip threshold ``target`` (signed, N); ``inf`` if it does not."""

    def excess(t: float) -> float:
        r = rise(np.array([t]))
        return sign * (float(ch.force(r, s_stuck)[0]) - target)

    if not (np.isfinite(target) and excess(tb) >= 0.0):
        return np.inf
    return ta if excess(ta) >= 0.0 else float(brentq(excess, ta, tb, xtol=1e-16, maxiter=_ITER))


@dataclass(frozen=True)
class _Piece:
    """One monotone piece of a quasi-static phase: stuck until ``t_slip``, then sliding at
    the kinetic threshold ``kinetic`` (N) with ``body`` (0 dimple, 1 foot) moving."""

    chevron: Chevron
    rise: RiseFunction
    kinetic: float
    base_d: float
    base_f: float
    s0: float
    t_slip: float
    sign: int
    body: int

    def positions(self, ts: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Dimple and foot positions at times ``ts`` of the piece."""
        ch, sign, r = self.chevron, self.sign, self.rise(ts)
        sliding = ch.deflection(r) - sign * self.kinetic / ch.stiffness(r)
        # sliding only moves s one way; the clamp keeps rounding from stepping backwards
        slid = sign * np.maximum(sign * sliding, sign * self.s0)
        s = np.where(ts >= self.t_slip, slid, self.s0)
        ds = s - self.s0
        # the slipping body moves; the stuck one stays
        if self.body == 1:
            return np.full_like(ts, self.base_d), self.base_f + ds
        return self.base_d - ds, np.full_like(ts, self.base_f)


def walk_dynamic(
    walker: Walker,
    state: WalkState,
    rise: RiseFunction,
    duration: float,
    t_offset: float = 0.0,
    sample_times: FloatArray | None = None,
    rtol: float = 1e-8,
) -> WalkTrace:
    """Advance the full (inertial) walker through one laser phase (in place on ``state``).

    Integrates eq. (7.17) for both masses with exact stick and slip events; the normal forces
    follow the actuator force through eq. (7.13). Arguments as :func:`walk_quasi_static`.
    """
    ch = walker.chevron
    m = np.array(walker.masses)
    mus = np.array([walker.dimple.static_friction, walker.foot.static_friction])
    mud = np.array([walker.dimple.dynamic_friction, walker.foot.dynamic_friction])

    def tension(t: float, x: FloatArray) -> float:
        return float(ch.force(rise(np.array([t])), x[1] - x[0])[0])

    def forces(t: float, x: FloatArray, v: FloatArray) -> FloatArray:
        f = tension(t, x)
        return np.array([-f, f])

    def normals(t: float, x: FloatArray, f: FloatArray) -> FloatArray:
        return walker.normals(f[1])

    samples = np.zeros(0) if sample_times is None else np.asarray(sample_times, dtype=float)
    extra = samples.size == 0 or samples[-1] < duration
    scale = max(float(ch.deflection(max(abs(float(rise(np.array([0.0]))[0])), 1.0))), 1e-9)
    res = integrate_stick_slip(
        m,
        np.zeros(2),
        mus,
        mud,
        forces,
        normals,
        (0.0, duration),
        np.array([state.dimple, state.foot]),
        modes0=state.modes,
        v0=state.velocities,
        sample_times=np.concatenate([samples, [duration]]) if extra else samples,
        rtol=rtol,
        atol=1e-7 * scale,
        max_step=duration / 16,
    )
    state.dimple, state.foot = (float(v) for v in res.final_positions)
    state.velocities = res.final_velocities
    state.modes = res.final_modes
    names = ("dimple", "foot")
    events = [
        (t_offset + t, f"{names[i]} {'sticks' if mode == 0 else 'slips'}")
        for t, i, mode in res.transitions
    ]
    keep = slice(0, samples.size)
    modes = res.modes[keep]
    contacts = (modes[:, 1] != 0).astype(int) + 2 * (modes[:, 0] != 0).astype(int)
    return WalkTrace(
        times=t_offset + samples,
        dimple=res.positions[keep, 0],
        foot=res.positions[keep, 1],
        events=events,
        contacts=contacts,
    )
