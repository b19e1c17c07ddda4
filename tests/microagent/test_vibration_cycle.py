"""The vibration drift is the mean of the body's periodic steady state: against an
independent time integration from rest, at the speed peaks and between them (issue 15)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from premo.microagent.vibration import (
    GRAVITY,
    Leg,
    LegMode,
    VibrationAgent,
    base_acceleration,
    foot_velocity,
    sweep,
)

# the thesis's SUGAR modes of its serpentine leg (7.7.1)
F1, F2 = 18284.0, 20521.0


def two_legs(radius: float = 100e-6, mismatch: float = 0.02) -> VibrationAgent:
    """Feet at y = +-radius, the second leg mirrored in x and its modes detuned."""

    def leg(y: float, sign: float, detune: float) -> Leg:
        return Leg(
            (0.0, y),
            tuple(
                LegMode(f * detune, 0.02, (sign * d[0], d[1]), 1 / (2 * math.pi * f * detune) ** 2)
                for f, d in ((F1, (1.0, 0.3)), (F2, (0.2, 1.0)))
            ),
        )

    return VibrationAgent(legs=(leg(radius, 1.0, 1.0), leg(-radius, -1.0, 1.0 + mismatch)))


def integrate(
    agent: VibrationAgent, freqs: np.ndarray, periods: int, keep: int, rho: float = 0.0
) -> np.ndarray:
    """Mean body-frame (vx, vy, omega) over the last ``keep`` of ``periods`` periods from rest.

    Forward Euler on an offset grid (samples at ``2 pi i / s``): per unit mass, each foot's
    friction ``-mu N w / sqrt(|w|^2 + eps^2)``, the torque over the inertia ``M rho^2`` (rho,
    or if 0 the farthest foot's distance), the turning frame's ``-omega x v``.
    """
    s = agent.samples
    phase = 2 * math.pi * np.arange(s) / s
    contact = np.maximum(0.0, GRAVITY + base_acceleration(agent, phase)) / len(agent.legs)
    feet = np.array([[foot_velocity(agent, leg, f, phase) for leg in agent.legs] for f in freqs])
    pos = np.array([leg.position for leg in agent.legs])
    rho = rho or float(np.max(np.hypot(pos[:, 0], pos[:, 1])))
    v = np.zeros((len(freqs), 2))
    omega = np.zeros(len(freqs))
    total = np.zeros((len(freqs), 3))
    dt = 1.0 / (freqs * s)
    for period in range(periods):
        for i in range(s):
            # foot velocity over the floor: body translation + omega x p + the leg's own
            w = v[:, None, :] + omega[:, None, None] * np.stack([-pos[:, 1], pos[:, 0]], 1)
            w = w + feet[:, :, :, i]
            f = (
                -agent.friction
                * contact[i]
                * w
                / np.sqrt((w**2).sum(-1) + agent.slip_scale**2)[..., None]
            )
            torque = (pos[None, :, 0] * f[:, :, 1] - pos[None, :, 1] * f[:, :, 0]).sum(1)
            turn = np.stack([omega * v[:, 1], -omega * v[:, 0]], 1)
            v = v + (f.sum(1) + turn) * dt[:, None]
            omega = omega + torque / rho**2 * dt
            if period >= periods - keep:
                total += np.column_stack([v, omega])
    return total / (keep * s)


def test_drift_matches_a_time_integration_at_and_between_the_peaks() -> None:
    agent = two_legs()
    # the speed peaks (the first mode and a third of it) and four frequencies between them,
    # where the body's ripple within a period, mu (g + a0) / (2 f), is as large as the feet:
    # there the constant-velocity average was 1.5x to 8x too slow (66.6 um/s at 11 kHz)
    freqs = np.array([F1, F1 / 3, 11000.0, 14000.0, 30000.0, 35000.0])
    res = sweep(agent, freqs)
    ref = integrate(agent, freqs, periods=200, keep=50)
    speed = np.hypot(ref[:, 0], ref[:, 1])
    # between the peaks the speeds are a few percent of the peaks', but far from 0
    assert np.all(speed[2:] > 0.02 * speed[0])
    np.testing.assert_allclose(res.speed, speed, rtol=0.05)
    top = float(np.max(np.abs(ref[:, 2])))
    np.testing.assert_allclose(res.omega, ref[:, 2], rtol=0.05, atol=0.01 * top)


def test_drift_does_not_depend_on_the_mass() -> None:
    # friction and weight both scale with M: per unit mass the body's motion is the same
    agent = two_legs()
    f = np.array([12000.0])
    base = sweep(agent, f)
    heavy = sweep(VibrationAgent(legs=agent.legs, mass=1e-6), f)
    assert heavy.vx[0] == pytest.approx(base.vx[0], rel=1e-9)
    assert heavy.omega[0] == pytest.approx(base.omega[0], rel=1e-9)


def test_a_larger_radius_of_gyration_turns_the_body_as_the_integration_does() -> None:
    # three times the feet's distance: nine times the inertia, so omega ripples less
    agent = VibrationAgent(legs=two_legs().legs, gyration=300e-6)
    f = np.array([11000.0])
    ref = integrate(agent, f, periods=200, keep=50, rho=300e-6)
    res = sweep(agent, f)
    assert res.omega[0] == pytest.approx(ref[0, 2], rel=0.05)
    assert res.speed[0] == pytest.approx(float(np.hypot(ref[0, 0], ref[0, 1])), rel=0.05)
    # and it is another answer than the default inertia's
    assert abs(sweep(two_legs(), f).omega[0] - res.omega[0]) > 0.1 * abs(res.omega[0])
