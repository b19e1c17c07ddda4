"""The lumped vibration-driven agent (thesis 7.7.1): averaged stick-slip drift against a time
integration, symmetry and closed forms, peaks at the legs' modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from premo.errors import PremoError
from premo.microagent.vibration import (
    GRAVITY,
    Leg,
    LegMode,
    VibrationAgent,
    base_acceleration,
    drift,
    foot_velocity,
    sweep,
)

F1, F2 = 18284.0, 20521.0


def mode(f: float, d: tuple[float, float], zeta: float = 0.02) -> LegMode:
    return LegMode(f, zeta, d, 1 / (2 * math.pi * f) ** 2)


def one_leg(*modes: LegMode, acceleration: float = 200.0) -> VibrationAgent:
    return VibrationAgent(legs=(Leg((0.0, 0.0), modes),), acceleration=acceleration)


def test_drift_matches_a_time_integration_of_the_body() -> None:
    # independent: integrate dv/dt = friction / M sample by sample over 1500 periods from rest
    # (explicit Euler); the mean velocity of the last 500 is the drift
    agent = one_leg(mode(F1, (1.0, 0.0)), acceleration=50.0)
    s = agent.samples
    phase = 2 * math.pi * (np.arange(s) + 0.5) / s
    normal = np.maximum(0.0, GRAVITY + base_acceleration(agent, phase))
    u = foot_velocity(agent, agent.legs[0], F1, phase)[0]
    dt, v, means = 1 / F1 / s, 0.0, []
    for _ in range(1500):
        for i in range(s):
            w = v + u[i]
            v -= agent.friction * normal[i] * w / math.sqrt(w * w + agent.slip_scale**2) * dt
        means.append(v)
    vx, vy, omega, _ = drift(agent, F1)
    assert vx == pytest.approx(float(np.mean(means[-500:])), rel=0.01)
    assert abs(vy) < 1e-12
    assert omega == 0.0


def test_base_series_is_a_square_wave() -> None:
    agent = one_leg(mode(F1, (1.0, 0.0)), acceleration=100.0)
    agent = VibrationAgent(legs=agent.legs, acceleration=100.0, harmonics=400)
    phase = np.array([math.pi / 2, 3 * math.pi / 2, math.pi / 4])
    np.testing.assert_allclose(base_acceleration(agent, phase), [100.0, -100.0, 100.0], rtol=0.01)


def test_drift_follows_the_mode_direction_and_reverses_with_it() -> None:
    d = (0.6, 0.8)
    vx, vy, _, _ = drift(one_leg(mode(F1, d)), F1)
    assert vy / vx == pytest.approx(d[1] / d[0], rel=1e-6)
    rx, ry, _, _ = drift(one_leg(mode(F1, (-d[0], -d[1]))), F1)
    assert (rx, ry) == pytest.approx((-vx, -vy), rel=1e-6)


def test_opposed_legs_turn_in_place_at_v_over_r() -> None:
    # feet at (0, +-r) pushing along +-x: no translation, and each foot's drift v0 (that of
    # the same leg alone) is the body's turning speed at radius r, omega = -v0 / r
    r = 50e-6
    v0 = drift(one_leg(mode(F1, (1.0, 0.0))), F1)[0]
    agent = VibrationAgent(
        legs=(Leg((0.0, r), (mode(F1, (1.0, 0.0)),)), Leg((0.0, -r), (mode(F1, (-1.0, 0.0)),)))
    )
    vx, vy, omega, _ = drift(agent, F1)
    assert abs(vx) < 1e-9 * abs(v0) and abs(vy) < 1e-9 * abs(v0)
    assert omega == pytest.approx(-v0 / r, rel=1e-6)


def test_velocity_peaks_at_the_modes_and_their_odd_subharmonics() -> None:
    agent = one_leg(mode(F1, (1.0, 0.3)), mode(F2, (0.2, 1.0)))
    f = np.arange(15000.0, 25000.0, 50.0)
    res = sweep(agent, f)
    speed = res.speed
    near1 = (f > 17000) & (f < 19500)
    near2 = (f > 19500) & (f < 22000)
    assert f[near1][np.argmax(speed[near1])] == pytest.approx(F1, rel=0.01)
    assert f[near2][np.argmax(speed[near2])] == pytest.approx(F2, rel=0.01)
    # a square wave's third harmonic drives the first mode from F1 / 3
    low = np.arange(5000.0, 6600.0, 25.0)
    sub = sweep(agent, low).speed
    assert low[np.argmax(sub)] == pytest.approx(F1 / 3, rel=0.01)
    assert res.to_dict()["units"]["velocity"] == "m/s"


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"legs": ()}, "at least one leg"),
        ({"legs": (Leg((0, 0), (LegMode(F1, 0.0, (1, 0), 1e-10),)),)}, "damping in (0, 1)"),
        ({"legs": (Leg((0, 0), (mode(F1, (1, 0)),)),), "friction": 0.0}, "friction"),
        ({"legs": (Leg((0, 0), (mode(F1, (1, 0)),)),), "gyration": 0.0}, "gyration"),
        ({"legs": (Leg((0, 0), (mode(F1, (1, 0)),)),), "samples": 8}, "at least 16"),
    ],
)
def test_bad_agents_are_refused(kwargs: dict, words: str) -> None:
    with pytest.raises(PremoError, match=words.replace("(", r"\(").replace(")", r"\)")):
        VibrationAgent(**kwargs)
    with pytest.raises(PremoError, match="positive"):
        sweep(one_leg(mode(F1, (1, 0))), np.array([100.0, -1.0]))


def test_pose_log_round_trips_through_the_tracking_analysis() -> None:
    from premo.microagent.vibration import pose_log
    from premo.microagent.vibration_log import analyse_log

    # a straight walker (one leg under the centre): the fitted velocities are the drift
    res = sweep(one_leg(mode(F1, (0.6, 0.8)), acceleration=5.0), np.array([6000.0, F1, 25000.0]))
    fit = analyse_log(pose_log(res, dwell=0.5))
    for seg, vx, vy in zip(fit.segments, res.vx, res.vy, strict=True):
        assert seg.vx.value == pytest.approx(vx, rel=1e-9)
        assert seg.vy.value == pytest.approx(vy, rel=1e-9)
    # turning at 2 rad/s: theta is linear in time, so omega is recovered, and a constant
    # body-frame velocity draws a circle about (-vy, vx) / omega of radius |v| / omega
    vx, vy = float(res.vx[1]), float(res.vy[1])
    turn = type(res)(res.frequencies[1:2], res.vx[1:2], res.vy[1:2], np.array([2.0]), res.speed[:1])
    log = pose_log(turn, dwell=1.0)
    assert analyse_log(log).segments[0].omega.value == pytest.approx(2.0, rel=1e-9)
    radius = np.hypot(log.x + vy / 2.0, log.y - vx / 2.0)
    np.testing.assert_allclose(radius, math.hypot(vx, vy) / 2.0, rtol=1e-9)
