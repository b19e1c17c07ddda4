"""The two-mass walker: quasi-static reduction against its closed form and the dynamic model."""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.microagent.agent import Agent
from premo.microagent.agentfile import load_agent
from premo.microagent.walker import WalkState, monotone_pieces, walk_quasi_static


def test_limits_solve_the_friction_balance(default_agent: Agent) -> None:
    walker = default_agent.walkers[0]
    limits = walker.limits()
    for sign, (static, kinetic, body) in limits.items():
        n = walker.normals(sign * static)[body]
        mu = (walker.foot if body == 1 else walker.dimple).static_friction
        assert static == pytest.approx(mu * n, rel=1e-12)
        n_k = walker.normals(sign * kinetic)[body]
        mu_k = (walker.foot if body == 1 else walker.dimple).dynamic_friction
        assert kinetic == pytest.approx(mu_k * n_k, rel=1e-12)
    # with balanced loads (eq. 7.16) the tilt makes the foot slip under tension and the
    # dimple under compression (eq. 7.14): the forward gait of fig. 7.29
    assert limits[1][2] == 1 and limits[-1][2] == 0


def _cosine_rise(amplitude: float, mean: float, period: float):
    w = 2 * np.pi / period

    def rise(t: np.ndarray) -> np.ndarray:
        return mean - amplitude * np.cos(w * np.asarray(t))

    def rate(t: np.ndarray) -> np.ndarray:
        return amplitude * w * np.sin(w * np.asarray(t))

    return rise, rate


def test_quasi_static_step_closed_form(default_agent: Agent) -> None:
    # one cycle of a temperature swing between u_min and u_max: the walker advances
    # d(u_max) - d(u_min) - F_kin,t / k(u_max) - F_kin,c / k(u_min)
    walker = default_agent.walkers[0]
    ch = walker.chevron
    lim = walker.limits()
    lo, hi = 1.0, 6.0
    rise, rate = _cosine_rise(0.5 * (hi - lo), 0.5 * (hi + lo), 1e-3)
    state = WalkState()
    marks = []
    for cycle in range(3):
        marks.append(0.5 * (state.dimple + state.foot))
        walk_quasi_static(
            walker,
            state,
            lambda t, c=cycle: rise(t + c * 1e-3),
            lambda t, c=cycle: rate(t + c * 1e-3),
            1e-3,
        )
    marks.append(0.5 * (state.dimple + state.foot))
    expected = (
        ch.deflection(hi)
        - ch.deflection(lo)
        - lim[1][1] / ch.stiffness(hi)
        - lim[-1][1] / ch.stiffness(lo)
    )
    assert marks[-1] - marks[-2] == pytest.approx(float(expected), rel=1e-9)
    assert marks[-2] - marks[-3] == pytest.approx(float(expected), rel=1e-9)


def test_small_swing_does_not_walk(default_agent: Agent) -> None:
    walker = default_agent.walkers[0]
    rise, rate = _cosine_rise(0.01, 3.0, 1e-3)
    state = WalkState()
    for _ in range(3):
        walk_quasi_static(walker, state, rise, rate, 1e-3)
    start = (state.dimple, state.foot)
    walk_quasi_static(walker, state, rise, rate, 1e-3)
    assert (state.dimple, state.foot) == start


def test_monotone_pieces_find_extrema() -> None:
    rise, rate = _cosine_rise(1.0, 0.0, 1.0)
    pieces = monotone_pieces(rise, rate, 2.0)
    cuts = [b for _, b in pieces[:-1]]
    np.testing.assert_allclose(cuts, [0.5, 1.0, 1.5], atol=1e-12)


def test_dynamic_agrees_with_quasi_static(default_agent: Agent) -> None:
    # the default agent is where the reduction is valid: slip oscillations of ~8 us against
    # 0.5 ms laser phases, and mu_s - mu_d = 0.01
    agent = default_agent.with_drive(frequency=1000.0)
    walker = agent.walkers[0]
    assert walker.mechanical_period() < 0.05 * agent.model.drive.period
    qs = agent.side_velocities("quasi-static", cycles=2)
    dyn = agent.side_velocities("dynamic", cycles=2)
    assert dyn[0] == pytest.approx(qs[0], rel=0.05)
    assert dyn[1] == pytest.approx(qs[1], rel=0.05)


def test_reduction_overestimates_with_a_large_static_excess() -> None:
    # with mu_s - mu_d = 0.05 each dynamic slip overshoots and re-sticks; the quasi-static
    # reduction, which slides at the kinetic level, is then too fast (documented limit)
    m = load_agent()
    m = replace(
        m,
        dimple=replace(m.dimple, static_friction=0.35),
        foot=replace(m.foot, static_friction=0.35),
    )
    agent = Agent(m).with_drive(frequency=1000.0)
    qs = agent.side_velocities("quasi-static", cycles=2)[0]
    dyn = agent.side_velocities("dynamic", cycles=2)[0]
    assert dyn < 0.9 * qs


def _half_cosine(a: float, b: float, duration: float):
    w = np.pi / duration

    def rise(t: np.ndarray) -> np.ndarray:
        return a + (b - a) * 0.5 * (1 - np.cos(w * np.asarray(t)))

    def rate(t: np.ndarray) -> np.ndarray:
        return (b - a) * 0.5 * w * np.sin(w * np.asarray(t))

    return rise, rate


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 20.0), min_size=2, max_size=12))
def test_play_operator_invariants(default_agent: Agent, levels: list[float]) -> None:
    # for any temperature history: the force never leaves the static band, and with the
    # balanced loads of eq. 7.16 and a positive tilt nothing ever moves backwards
    walker = default_agent.walkers[0]
    ch = walker.chevron
    lim = walker.limits()
    state = WalkState()
    for a, b in itertools.pairwise([0.0, *levels]):
        rise, rate = _half_cosine(a, b, 5e-4)
        ts = np.linspace(0.0, 5e-4, 11)
        before = (state.dimple, state.foot)
        trace = walk_quasi_static(walker, state, rise, rate, 5e-4, sample_times=ts)
        force = ch.force(rise(ts), trace.foot - trace.dimple)
        assert np.all(force <= lim[1][0] * (1 + 1e-9) + 1e-18)
        assert np.all(force >= -lim[-1][0] * (1 + 1e-9) - 1e-18)
        assert np.all(np.diff(np.concatenate([[before[0]], trace.dimple])) >= 0.0)
        assert np.all(np.diff(np.concatenate([[before[1]], trace.foot])) >= 0.0)
