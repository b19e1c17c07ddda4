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
``w`` over the floor. The body is heavy against the legs' modal masses and its velocity
changes little within a period, so its steady drift ``(vx, vy, omega)`` (body frame) is
where the friction force and torque averaged over one period vanish (stick-slip averaging).
That force is minus the gradient of the mean friction power, a convex function of the body
velocity, so the drift is its unique minimum, found by a trust-region Newton iteration with
the exact Hessian.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from premo.errors import PremoError
from premo.microagent.vibration_log import TrackingLog

FloatArray = NDArray[np.float64]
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
    harmonics kept of the square wave, samples per period, friction regularisation (m/s)."""

    legs: tuple[Leg, ...]
    mass: float = 1e-9
    friction: float = 0.3
    acceleration: float = 200.0
    harmonics: int = 15
    samples: int = 256
    slip_scale: float = 1e-6

    def __post_init__(self) -> None:
        if not self.legs:
            raise PremoError("a vibration agent needs at least one leg")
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
    mean friction force and torque) and Hessian; convex in ``z``, so its minimum is the drift.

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


def drift(agent: VibrationAgent, frequency: float) -> tuple[float, float, float, float]:
    """Steady body-frame ``(vx, vy, omega)`` at ``frequency`` and the largest foot speed."""
    phase = 2 * math.pi * (np.arange(agent.samples) + 0.5) / agent.samples
    # normal force per unit of M g: the drift does not depend on the mass
    contact = np.maximum(0.0, 1 + base_acceleration(agent, phase) / GRAVITY)
    n = len(agent.legs)
    weight = np.tile(contact / n, (n, 1))
    feet = np.array([foot_velocity(agent, leg, frequency, phase) for leg in agent.legs])
    pos = np.array([leg.position for leg in agent.legs], dtype=float)
    arm = float(np.max(np.hypot(pos[:, 0], pos[:, 1])))
    # omega enters as arm * omega, a velocity, so that the three unknowns share one scale
    rot = pos / arm if arm > 0 else np.zeros_like(pos)
    jac = np.zeros((n, 2, 3))
    jac[:, 0, 0] = jac[:, 1, 1] = 1.0
    jac[:, 0, 2], jac[:, 1, 2] = -rot[:, 1], rot[:, 0]
    top = float(np.max(np.hypot(feet[:, 0], feet[:, 1])))
    scale = max(top, agent.slip_scale)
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
    return vx, vy, (va / arm if arm > 0 else 0.0), top


def sweep(agent: VibrationAgent, frequencies: FloatArray) -> VibrationSweep:
    """:func:`drift` at each of ``frequencies`` (Hz)."""
    f = np.asarray(frequencies, dtype=float)
    if f.ndim != 1 or not np.all(f > 0):
        raise PremoError("frequencies: expected a 1-D array of positive values")
    rows = np.array([drift(agent, float(x)) for x in f]).reshape(-1, 4)
    return VibrationSweep(f, rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3])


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
