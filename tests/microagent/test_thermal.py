"""Exact pulsed solution and periodic steady state of the RC network (eqs. 7.5-7.12)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp

from premo.microagent.thermal import ThermalNetwork, lin_chiao_shape_factor, single_node


def _periodic_extremes(net: ThermalNetwork, freq: float, duty: float) -> tuple[float, float]:
    period = 1 / freq
    low = net.periodic_start(period, duty)
    high = net.propagate(low, duty * period, 1.0)
    return float(low[0]), float(high[0])


def test_single_node_fast() -> None:
    # tau = 0.5 ms, 100 K steady rise, 1100 Hz square wave: 100/(1+a), a = exp(-T/2/tau)
    net = single_node(0.5e-3, 100.0)
    low, high = _periodic_extremes(net, 1100.0, 0.5)
    assert low == pytest.approx(28.72, abs=0.005)
    assert high == pytest.approx(71.28, abs=0.005)


def test_single_node_slow_ripple() -> None:
    net = single_node(20e-3, 100.0)
    low, high = _periodic_extremes(net, 1100.0, 0.5)
    assert high - low == pytest.approx(1.14, abs=0.005)
    assert 0.5 * (high + low) == pytest.approx(50.0, abs=1e-9)


def _random_network(seed: int, n: int) -> ThermalNetwork:
    rng = np.random.default_rng(seed)
    caps = rng.uniform(1e-10, 1e-8, n)
    g = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            if rng.random() < 0.6:
                c = rng.uniform(1e-7, 1e-5)
                g[i, j] = g[j, i] = -c
                g[i, i] += c
                g[j, j] += c
    g[np.diag_indices(n)] += rng.uniform(1e-7, 1e-5, n)
    return ThermalNetwork(caps, g, rng.uniform(0.0, 1e-4, n))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 7), st.floats(50.0, 5000.0), st.floats(0.05, 0.95))
def test_modal_fixed_point_matches_expm(seed: int, n: int, freq: float, duty: float) -> None:
    net = _random_network(seed, n)
    direct = net.periodic_start(1 / freq, duty)
    modal = net.periodic_starts([1 / freq], [duty])[0]
    np.testing.assert_allclose(modal, direct, rtol=1e-8, atol=1e-12 * np.abs(direct).max())
    # it is a fixed point of the one-period map
    phi, c = net.one_period_map(1 / freq, duty)
    np.testing.assert_allclose(
        phi @ direct + c, direct, rtol=1e-8, atol=1e-12 * np.abs(direct).max()
    )


def test_exact_phase_against_ode(default_agent) -> None:
    net = default_agent.network
    theta0 = np.linspace(0.0, 2.0, net.size)
    t = np.linspace(0.0, 4e-4, 9)
    exact = net.propagate(theta0, t, 1.0)

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        return (net.powers - net.conductances @ y) / net.capacities

    num = solve_ivp(rhs, (0.0, t[-1]), theta0, t_eval=t, method="Radau", rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(exact, num.y.T, rtol=1e-6, atol=1e-8)
    rate = net.propagate_rate(theta0, t, 1.0)
    np.testing.assert_allclose(rate, [rhs(0, y) for y in exact], rtol=1e-9, atol=1e-6)


def test_energy_balance(default_agent) -> None:
    # periodic steady state: absorbed laser energy per period = heat lost to the substrate
    net = default_agent.network
    period, duty = 1 / 900.0, 0.4
    theta0 = net.periodic_start(period, duty)
    t_on = duty * period
    sub = net.conductances.sum(axis=1)  # row sums: substrate conductance of each node
    lost = sub @ (
        net.phase_integral(theta0, t_on, 1.0)
        + net.phase_integral(net.propagate(theta0, t_on, 1.0), period - t_on, 0.0)
    )
    absorbed = net.powers.sum() * t_on
    assert lost == pytest.approx(absorbed, rel=1e-9)
    # the exact phase integral agrees with quadrature of the exact solution
    j = default_agent.beam_indices[0]
    num, _ = quad(
        lambda s: float(net.propagate(theta0, s, 1.0)[j]), 0.0, t_on, epsabs=0, epsrel=1e-11
    )
    assert net.phase_integral(theta0, t_on, 1.0)[j] == pytest.approx(num, rel=1e-9)


def test_steady_state_and_time_constant() -> None:
    net = single_node(2e-3, 40.0)
    assert net.time_constants[0] == pytest.approx(2e-3)
    assert net.steady_state()[0] == pytest.approx(40.0)
    assert net.propagate([0.0], 2e-3, 1.0)[0] == pytest.approx(40.0 * (1 - np.exp(-1)))


def test_lin_chiao_shape_factor() -> None:
    # S = H/W (2 dz/H + 1) + 1; a wide plate tends to 1
    assert lin_chiao_shape_factor(1.5e-6, 3e-6, 2.75e-6) == pytest.approx(
        0.5 * (2 * 2.75 / 1.5 + 1) + 1
    )
    assert lin_chiao_shape_factor(1e-6, 1.0, 2e-6) == pytest.approx(1.0, abs=1e-5)


def test_network_validation() -> None:
    with pytest.raises(ValueError, match="positive definite"):
        ThermalNetwork(np.ones(2), np.array([[1.0, -1.0], [-1.0, 1.0]]), np.ones(2))
    with pytest.raises(ValueError, match="symmetric"):
        ThermalNetwork(np.ones(2), np.array([[2.0, -1.0], [0.0, 2.0]]), np.ones(2))
    with pytest.raises(ValueError, match="duty cycle inside"):
        single_node(1.0, 1.0).periodic_start(1.0, 1.0)


def test_node_phase_is_the_node_of_propagate(default_agent) -> None:
    net = default_agent.network
    theta0 = np.linspace(3.0, 0.5, net.size)
    t = np.linspace(0.0, 1e-3, 7)
    for node in (0, net.size - 1):
        base, amp = net.node_phase(theta0, 0.0, node)
        series = base + np.exp(-np.multiply.outer(t, net.rates)) @ amp
        np.testing.assert_allclose(
            series, net.propagate(theta0, t, 0.0)[:, node], rtol=1e-12, atol=1e-14
        )


@settings(max_examples=25, deadline=None)
@given(
    st.integers(0, 10_000),
    st.integers(1, 7),
    st.floats(1e-300, 1e-12),
    st.floats(0.05, 0.95),
)
def test_periods_far_below_the_time_constants_heat_like_the_mean_power(
    seed: int, n: int, period: float, duty: float
) -> None:
    # with 1 - e_on and 1 - e_off e_on both near 0 (a GHz drive and beyond) the fixed point
    # is the steady rise of the mean power, duty * steady_state: not 0 / 0
    net = _random_network(seed, n)
    start = net.periodic_starts([period], [duty])[0]
    np.testing.assert_allclose(start, duty * net.steady_state(), rtol=1e-6)
