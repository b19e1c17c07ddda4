"""A lumped locomotion model of a vibration-driven micro-agent (thesis 7.7.1).

The arena is shaken vertically with a square wave of base acceleration ``a0 sign(sin wt)``
(the PZT follows a square-wave drive). The agent is a rigid body of mass ``M`` standing on
legs; each leg's first modes are linear oscillators (frequency ``f_j``, damping ratio
``zeta_j``) excited by the base acceleration, whose foot moves in the plane along the mode's
direction ``e_j`` with static compliance ``s_j`` (horizontal foot deflection per unit base
acceleration at zero frequency, s^2). The square wave's odd harmonics ``4 a0 / (pi k)`` drive
each mode through its receptance, so the foot velocity resonates at ``f_j`` and, weaker, at
``f_j / 3``, ``f_j / 5``, ...

Contact: a leg presses on the floor with ``N_i(t) = (M g / n) max(0, 1 + a_b(t) / g)``: while
the base pulls away faster than gravity the agent is airborne. The foot slides with Coulomb
friction ``mu N_i``, regularised as ``-mu N w / sqrt(|w|^2 + eps^2)`` for the foot's velocity
``w`` over the floor. The body's velocity ``(vx, vy, omega)`` (body frame; moment of inertia
``M rho^2``, ``rho`` the radius of gyration) obeys ``dv/dt = F / M - omega x v`` and
``d omega / dt = T / (M rho^2)`` with the feet's friction force ``F`` and torque ``T``; the
mass cancels. The drift is the mean velocity over one period of the periodic steady state,
found by shooting: Newton's method on ``z -> Phi(z) - z`` for the period map ``Phi``
(``samples`` steps a period, each implicit in the feet's slip, so stable while a foot
sticks), with a finite-difference Jacobian and plain periods as the fall-back step. At the
default 256 samples the drift is within 4 % of its limit over many more samples wherever
the speed exceeds 2 % of the peak's. The body's velocity
ripple within a period, about ``mu (g + a0) / (2 f)`` whatever the mass, is as large as the
feet's speed between the legs' resonances, so the friction force averaged at a constant
velocity (:func:`averaged_drift`, the first guess) is right only at the peaks.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from premo.errors import PremoError
from premo.microagent.vibration_log import TrackingLog

FloatArray = NDArray[np.float64]
#: solves per step: the second takes each foot's friction coefficient ``mu N / |w|`` at the
#: slip the first one ends with (near backward Euler), a tenth of the first's error
PASSES = 2
#: plain periods taken where Newton's method stalls
SETTLE = 8
GRAVITY = 9.80665


@dataclass(frozen=True)
class LegMode:
    """One mode of one leg: frequency (Hz), damping ratio, in-plane foot direction (body
    frame, normalised), static compliance (m per m/s^2 of base acceleration)."""

    frequency: float
    damping: float
    direction: tuple[float, float]
    compliance: float


@dataclass(frozen=True)
class Leg:
    """A leg's foot position in the body frame (m) and its modes."""

    position: tuple[float, float]
    modes: tuple[LegMode, ...]


@dataclass(frozen=True)
class VibrationAgent:
    """The lumped agent: legs, mass (kg), friction coefficient, base acceleration (m/s^2),
    harmonics kept of the square wave, samples per period, friction regularisation (m/s),
    the body's radius of gyration (m; ``None``: the farthest foot's distance)."""

    legs: tuple[Leg, ...]
    mass: float = 1e-9
    friction: float = 0.3
    acceleration: float = 200.0
    harmonics: int = 15
    samples: int = 256
    slip_scale: float = 1e-6
    gyration: float | None = None

    def __post_init__(self) -> None:
        if not self.legs:
            raise PremoError("a vibration agent needs at least one leg")
        if self.gyration is not None and not self.gyration > 0:
            raise PremoError(f"gyration: expected a positive length, got {self.gyration}")
        if self.samples < 16:
            raise PremoError(f"samples: expected at least 16 a period, got {self.samples}")
        for name in ("mass", "friction", "acceleration", "slip_scale"):
            if not getattr(self, name) > 0:
                raise PremoError(f"{name}: expected a positive value, got {getattr(self, name)}")
        for leg in self.legs:
            for m in leg.modes:
                if not (m.frequency > 0 and 0 < m.damping < 1 and m.compliance >= 0):
                    raise PremoError(
                        "leg mode: expected frequency > 0, damping in (0, 1), compliance >= 0; "
                        f"got {m}"
                    )


@dataclass(frozen=True)
class VibrationSweep:
    """Steady drift versus frequency: body-frame ``vx``, ``vy`` (m/s), ``omega`` (rad/s),
    and the foot speed amplitude of the fastest foot (m/s)."""

    frequencies: FloatArray
    vx: FloatArray
    vy: FloatArray
    omega: FloatArray
    foot_speed: FloatArray

    @property
    def speed(self) -> FloatArray:
        return np.hypot(self.vx, self.vy)

    def to_dict(self) -> dict[str, Any]:
        return {
            "frequencies": self.frequencies.tolist(),
            "vx": self.vx.tolist(),
            "vy": self.vy.tolist(),
            "speed": self.speed.tolist(),
            "omega": self.omega.tolist(),
            "foot_speed": self.foot_speed.tolist(),
            "units": {"frequency": "Hz", "velocity": "m/s", "angular_velocity": "rad/s"},
        }


def base_acceleration(agent: VibrationAgent, phase: FloatArray) -> FloatArray:
    """The truncated square wave ``a0 sign(sin)`` at ``phase`` (rad), the series the modes see."""
    k = np.arange(1, 2 * agent.harmonics, 2)[:, None]
    return 4 * agent.acceleration / math.pi * np.sum(np.sin(k * phase) / k, axis=0)


def foot_velocity(
    agent: VibrationAgent, leg: Leg, frequency: float, phase: FloatArray
) -> FloatArray:
    """In-plane foot velocity relative to the body, shape ``(2, samples)`` (m/s)."""
    w = 2 * math.pi * frequency
    out = np.zeros((2, phase.size))
    for m in leg.modes:
        wn = 2 * math.pi * m.frequency
        d = np.asarray(m.direction, dtype=float)
        d = d / np.linalg.norm(d)
        q = np.zeros(phase.size)
        for k in range(1, 2 * agent.harmonics, 2):
            ak = 4 * agent.acceleration / (math.pi * k)
            # receptance normalised to s at zero frequency; i k w h: the velocity's
            h = m.compliance * wn**2 / (wn**2 - (k * w) ** 2 + 2j * m.damping * wn * k * w)
            q += np.imag(1j * k * w * h * ak * np.exp(1j * k * phase))
        out += d[:, None] * q
    return out


def _dissipation(
    z: FloatArray, jac: FloatArray, feet: FloatArray, weight: FloatArray, eps: float
) -> tuple[float, FloatArray, FloatArray]:
    """Mean friction power (up to ``mu``) at body velocity ``z`` with its gradient (minus the
    mean friction force and torque) and Hessian; convex in ``z``, so its minimum is the
    averaged drift.

    ``jac`` (legs, 2, 3) maps ``z`` to each foot's velocity, ``feet`` (legs, 2, samples) adds
    the legs' own motion, ``weight`` (legs, samples) is the normal force per sample.
    """
    w = np.einsum("lij,j->li", jac, z)[:, :, None] + feet
    r = np.sqrt(np.sum(w**2, axis=1) + eps**2)
    value = float(np.sum(np.mean(weight * r, axis=1)))
    g_foot = np.mean(weight[:, None, :] * w / r[:, None, :], axis=2)
    grad = np.einsum("lij,li->j", jac, g_foot)
    c = weight / r
    outer = np.einsum("lis,lks->liks", w, w) * (c / r**2)[:, None, None, :]
    h_foot = np.mean(c, axis=1)[:, None, None] * np.eye(2) - np.mean(outer, axis=3)
    hess = np.einsum("lij,lik,lkm->jm", jac, h_foot, jac)
    return value, grad, hess


@dataclass(frozen=True)
class _Cycle:
    """One period of the agent at each of several frequencies, sampled.

    ``contact`` (samples,): normal force per leg and unit mass (m/s^2); ``feet`` (frequencies,
    legs, 2, samples): the feet's velocity relative to the body (m/s); ``jac`` (legs, 2, dof):
    foot velocity per body velocity ``(vx, vy, rho omega)`` (``dof`` = 2 when every foot is
    under the centre, so nothing turns the body); ``dt`` (frequencies,): the step (s).
    """

    contact: FloatArray
    feet: FloatArray
    jac: FloatArray
    rho: float
    dt: FloatArray

    @staticmethod
    def build(agent: VibrationAgent, frequencies: FloatArray) -> _Cycle:
        s = agent.samples
        phase = 2 * math.pi * (np.arange(s) + 0.5) / s
        n = len(agent.legs)
        contact = np.maximum(0.0, GRAVITY + base_acceleration(agent, phase)) / n
        feet = np.array(
            [
                [foot_velocity(agent, leg, float(f), phase) for leg in agent.legs]
                for f in frequencies
            ]
        ).reshape(len(frequencies), n, 2, s)
        pos = np.array([leg.position for leg in agent.legs], dtype=float)
        arm = float(np.max(np.hypot(pos[:, 0], pos[:, 1])))
        rho = (agent.gyration or arm) if arm > 0 else 0.0
        jac = np.zeros((n, 2, 3 if arm > 0 else 2))
        jac[:, 0, 0] = jac[:, 1, 1] = 1.0
        if arm > 0:
            # the third unknown is rho * omega, a velocity, so that all three share one scale
            jac[:, 0, 2], jac[:, 1, 2] = -pos[:, 1] / rho, pos[:, 0] / rho
        return _Cycle(contact, feet, jac, rho, 1.0 / (frequencies * s))

    def period(
        self, z: FloatArray, rows: NDArray[np.intp], mu: float, eps: float
    ) -> tuple[FloatArray, FloatArray]:
        """The body's velocity ``z`` (batch, dof) after one period from ``z``, and its mean
        over the period, for the frequencies ``rows`` (batch,) of this cycle.

        A sticking foot's friction is stiff (``mu N / eps`` per second), which an explicit
        step follows only by chattering, and a Newton-linearised one by chaos (the period
        map then jumps by 1e-5 m/s for a 1e-15 m/s change). So each foot's friction is
        ``-c w`` with its coefficient ``c = mu N / sqrt(|w|^2 + eps^2)`` held over the step,
        and the step ``(I + dt sum J^T c J) z' = z - dt sum J^T c u`` is implicit in ``w``:
        a foot's slip shrinks towards 0 and never overshoots it, smoothly in ``z``. The
        turning frame's ``-omega x v`` is linearised.
        """
        dof = z.shape[1]
        eye = np.eye(dof)
        feet, dt, jac = self.feet[rows], self.dt[rows], self.jac
        total = np.zeros_like(z)
        for i in range(self.contact.size):
            w = np.einsum("lij,bj->bli", jac, z) + feet[..., i]
            slip = w
            for _ in range(PASSES):
                c = mu * self.contact[i] / np.sqrt(np.sum(slip * slip, axis=2) + eps**2)
                g = -np.einsum("lij,bli->bj", jac, c[..., None] * w)
                a = -np.einsum("lki,bl,lkj->bij", jac, c, jac)
                if dof == 3:
                    # the body frame turns at omega: dv/dt = F - omega x v
                    om = z[:, 2] / self.rho
                    g[:, 0] += om * z[:, 1]
                    g[:, 1] -= om * z[:, 0]
                    a[:, 0, 1] += om
                    a[:, 1, 0] -= om
                    a[:, 0, 2] += z[:, 1] / self.rho
                    a[:, 1, 2] -= z[:, 0] / self.rho
                k = eye - dt[:, None, None] * a
                new = z + np.linalg.solve(k, (dt[:, None] * g)[..., None])[..., 0]
                slip = np.einsum("lij,bj->bli", jac, new) + feet[..., i]
            z = new
            total += z
        return z, total / self.contact.size


def _shoot(agent: VibrationAgent, cycle: _Cycle, z: FloatArray, scale: FloatArray) -> FloatArray:
    """The mean velocity (frequencies, dof) over the periodic steady state, from the first
    guess ``z``: damped Newton's method on ``Phi(z) - z``.

    The period map is smooth but bends sharply (its Jacobian changes by a percent over a
    thousandth of the velocity), so a full step may overshoot. A step of length ``lam`` is
    kept when the correction from where it lands, with the Jacobian of where it started, is
    shorter (the natural monotonicity test), and else cut to a quarter; where that fails
    too, ``SETTLE`` plain periods from the last kept point (the body settles towards the
    cycle) are taken instead. ``scale`` (frequencies,) sets the tolerances.
    """
    nf, dof = z.shape
    mean = np.zeros_like(z)
    todo = np.arange(nf)
    base = z.copy()  # the last accepted point
    image = z.copy()  # Phi of it
    step = np.zeros_like(z)  # the Newton step from it
    length = np.full(nf, np.inf)
    lam = np.ones(nf)
    old = np.tile(-np.eye(dof), (nf, 1, 1))  # Phi' - I at the last accepted point
    h = 1e-7 * scale
    for _ in range(200):
        if todo.size == 0:
            return mean
        probe = np.concatenate([z[todo]] + [z[todo] + h[todo, None] * e for e in np.eye(dof)])
        end, avg = cycle.period(probe, np.tile(todo, dof + 1), agent.friction, agent.slip_scale)
        end = end.reshape(dof + 1, todo.size, dof)
        slope = (end[1:] - end[:1]).transpose(1, 2, 0) / h[todo, None, None] - np.eye(dof)
        resid = (end[0] - z[todo])[..., None]
        new = -np.linalg.solve(slope, resid)[..., 0]
        size = np.max(np.abs(new), axis=1)
        # the monotonicity test takes the accepted point's Jacobian (Deuflhard's simplified
        # Newton correction): the new one may differ much where a foot's sticking changes
        test = np.max(np.abs(np.linalg.solve(old[todo], resid)[..., 0]), axis=1)
        take = test <= (1 - lam[todo] / 4) * length[todo]
        done = take & (size <= 1e-9 * scale[todo])
        mean[todo[done]] = avg[: todo.size][done]
        ok, no = todo[take], todo[~take]
        base[ok], image[ok], step[ok], length[ok] = z[ok], end[0][take], new[take], size[take]
        old[ok] = slope[take]
        lam[ok] = np.minimum(1.0, 2 * lam[ok])
        lam[no] /= 4
        lost = no[lam[no] < 0.2]
        if lost.size:
            # plain periods from the last accepted point, taken whatever they give: the body
            # settles towards the cycle, the more so the more of them
            settle = image[lost]
            for _ in range(SETTLE - 1):
                settle = cycle.period(settle, lost, agent.friction, agent.slip_scale)[0]
            base[lost], step[lost], length[lost], lam[lost] = settle, 0.0, np.inf, 1.0
        z[todo] = base[todo] + lam[todo, None] * step[todo]
        todo = todo[~done]
    raise PremoError(
        f"the periodic drift at {1 / (cycle.dt[todo[0]] * agent.samples):g} Hz was not found"
    )


def averaged_drift(agent: VibrationAgent, frequency: float) -> tuple[float, float, float]:
    """Body-frame ``(vx, vy, omega)`` where the friction force and torque averaged over a
    period at a constant body velocity vanish: the drift without the body's ripple, close
    to :func:`drift` only where the feet are much faster than the ripple (the peaks)."""
    phase = 2 * math.pi * (np.arange(agent.samples) + 0.5) / agent.samples
    # normal force per unit of M g: the drift does not depend on the mass
    contact = np.maximum(0.0, 1 + base_acceleration(agent, phase) / GRAVITY)
    n = len(agent.legs)
    weight = np.tile(contact / n, (n, 1))
    feet = np.array([foot_velocity(agent, leg, frequency, phase) for leg in agent.legs])
    pos = np.array([leg.position for leg in agent.legs], dtype=float)
    arm = float(np.max(np.hypot(pos[:, 0], pos[:, 1])))
    rot = pos / arm if arm > 0 else np.zeros_like(pos)
    jac = np.zeros((n, 2, 3))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0
    jac[:, 0, 2], jac[:, 1, 2] = -rot[:, 1], rot[:, 0]
    scale = max(float(np.max(np.hypot(feet[:, 0], feet[:, 1]))), agent.slip_scale)
    fixed = 0.0 if arm > 0 else 1.0  # with every foot under the centre, omega is pinned to 0

    def fun(z: FloatArray) -> tuple[float, FloatArray]:
        v, g, _ = _dissipation(z, jac, feet / scale, weight, agent.slip_scale / scale)
        return v + 0.5 * fixed * z[2] ** 2, g + fixed * np.r_[0.0, 0.0, z[2]]

    def hess(z: FloatArray) -> FloatArray:
        h = _dissipation(z, jac, feet / scale, weight, agent.slip_scale / scale)[2]
        return h + fixed * np.diag([0.0, 0.0, 1.0])

    sol = minimize(
        fun, np.zeros(3), jac=True, hess=hess, method="trust-exact", options={"gtol": 1e-10}
    )
    # trust-exact may stop short of gtol at rounding level; a force of 1e-6 M g is converged
    if not sol.success and float(np.max(np.abs(sol.jac))) > 1e-6:
        raise PremoError(f"the drift at {frequency:g} Hz was not found ({sol.message})")
    vx, vy, va = (float(v) * scale for v in sol.x)
    return vx, vy, (va / arm if arm > 0 else 0.0)


def drift(agent: VibrationAgent, frequency: float) -> tuple[float, float, float, float]:
    """Steady body-frame ``(vx, vy, omega)`` at ``frequency`` and the largest foot speed."""
    res = sweep(agent, np.array([frequency]))
    return float(res.vx[0]), float(res.vy[0]), float(res.omega[0]), float(res.foot_speed[0])


def sweep(agent: VibrationAgent, frequencies: FloatArray) -> VibrationSweep:
    """The periodic steady state's mean body-frame velocity at each of ``frequencies`` (Hz),
    all frequencies shot at once."""
    f = np.asarray(frequencies, dtype=float)
    if f.ndim != 1 or not np.all(f > 0):
        raise PremoError("frequencies: expected a 1-D array of positive values")
    cycle = _Cycle.build(agent, f)
    top = np.max(np.hypot(cycle.feet[:, :, 0], cycle.feet[:, :, 1]), axis=(1, 2))
    dof = cycle.jac.shape[2]
    guess = np.zeros((f.size, 3))
    for i, x in enumerate(f):
        with contextlib.suppress(PremoError):  # a guess only: rest will do where it fails
            guess[i] = averaged_drift(agent, float(x))
    guess[:, 2] *= cycle.rho
    mean = _shoot(agent, cycle, guess[:, :dof].copy(), np.maximum(top, agent.slip_scale))
    omega = mean[:, 2] / cycle.rho if dof == 3 else np.zeros(f.size)
    return VibrationSweep(f, mean[:, 0], mean[:, 1], omega, top)


def pose_log(result: VibrationSweep, dwell: float = 1.0, fps: float = 60.0) -> TrackingLog:
    """The pose a camera at ``fps`` would see during a ``dwell`` s at each frequency of
    ``result``, starting at the origin with theta 0 and moving at the sweep's body-frame
    drift: a circular arc per dwell, integrated exactly frame by frame (no noise; theta
    wrapped to (-pi, pi] as a camera reports it)."""
    if not (dwell > 0 and fps > 0):
        raise PremoError(f"dwell and fps: expected positive values, got {dwell} and {fps}")
    per = max(round(dwell * fps), 3)
    n = per * result.frequencies.size
    dt = 1.0 / fps
    rep = [np.repeat(v, per) for v in (result.vx, result.vy, result.omega)]
    half = rep[2] * dt / 2
    theta = np.r_[0.0, np.cumsum(rep[2][:-1] * dt)]
    # over a frame, the integral of R(theta + omega s) ds is dt sinc(omega dt / 2) R(mid-frame)
    mid = theta + half
    k = dt * np.sinc(half / np.pi)
    dx = k * (rep[0] * np.cos(mid) - rep[1] * np.sin(mid))
    dy = k * (rep[0] * np.sin(mid) + rep[1] * np.cos(mid))
    x = np.r_[0.0, np.cumsum(dx[:-1])]
    y = np.r_[0.0, np.cumsum(dy[:-1])]
    wrapped = np.angle(np.exp(1j * theta))
    time = np.arange(n, dtype=float) * dt
    return TrackingLog(time, x, y, wrapped.astype(float), np.repeat(result.frequencies, per))
