"""Thesis section 7.5.5 behaviour of the bundled default agent, computed by the model."""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest

from premo.errors import PremoError
from premo.microagent.agent import (
    Agent,
    TemperatureLimitWarning,
    crossover_frequency,
    peak_frequency,
    sweep,
)
from premo.microagent.optics import absorbed_flux


@pytest.fixture(scope="module")
def frequency_sweep(default_agent: Agent):
    return sweep(default_agent, "frequency", np.geomspace(100.0, 4000.0, 40))


def test_band_pass_peak_near_1100_hz(default_agent: Agent, frequency_sweep) -> None:
    fwd = frequency_sweep.forward_velocity
    i = int(np.argmax(fwd))
    assert 0 < i < fwd.size - 1
    assert fwd[0] < 0.3 * fwd[i] and fwd[-1] < 0.3 * fwd[i]
    assert 1000.0 <= peak_frequency(default_agent) <= 1250.0


def test_crossover_near_1200_hz(default_agent: Agent, frequency_sweep) -> None:
    fc = crossover_frequency(default_agent)
    assert 1100.0 <= fc <= 1300.0
    # it is a root, not a grid read-off
    below = default_agent.with_drive(frequency=fc * 0.999).steady_velocity()[1]
    above = default_agent.with_drive(frequency=fc * 1.001).steady_velocity()[1]
    assert below * above < 0
    assert abs(default_agent.with_drive(frequency=fc).steady_velocity()[1]) < 1e-3 * abs(
        below - above
    )
    # turns one way below, the other above, over the band where it moves
    moving = frequency_sweep.forward_velocity > 0
    ang = frequency_sweep.angular_velocity
    f = frequency_sweep.values
    assert np.all(np.sign(ang[moving & (f < 0.9 * fc)]) == np.sign(below))
    assert np.all(np.sign(ang[moving & (f > 1.1 * fc)]) == np.sign(above))


def test_never_moves_backward(frequency_sweep) -> None:
    assert np.all(frequency_sweep.side_velocities >= 0.0)
    assert np.all(frequency_sweep.forward_velocity >= 0.0)


def test_symmetric_design_never_turns(symmetric_agent: Agent) -> None:
    s = sweep(symmetric_agent, "frequency", np.geomspace(200.0, 3000.0, 12))
    assert np.all(s.angular_velocity == 0.0)
    assert np.all(s.side_velocities[:, 0] == s.side_velocities[:, 1])
    assert np.any(s.forward_velocity > 0)
    with pytest.raises(PremoError, match="does not change sign"):
        crossover_frequency(symmetric_agent, 200.0, 3000.0, num=8)


def test_duty_cycle_peak_near_half(default_agent: Agent) -> None:
    duties = np.linspace(0.1, 0.9, 17)
    fwd = sweep(default_agent, "duty", duties).forward_velocity
    best = duties[int(np.argmax(fwd))]
    assert 0.4 <= best <= 0.6
    assert fwd[0] < 0.6 * fwd.max() and fwd[-1] < 0.6 * fwd.max()


def test_velocity_rises_with_irradiance_until_the_limit(default_agent: Agent) -> None:
    g = np.linspace(0.2e6, 3e6, 8)
    fwd = sweep(default_agent, "irradiance", g).forward_velocity
    assert np.all(np.diff(fwd) > 0)
    # steady temperatures grow linearly with the input power (thesis 7.5.5)
    net = default_agent.network
    hot = default_agent.with_drive(irradiance=2 * default_agent.model.drive.irradiance).network
    np.testing.assert_allclose(hot.steady_state(), 2 * net.steady_state(), rtol=1e-12)
    # a lower material limit warns, once per sweep
    cool = Agent(replace(default_agent.model, max_temperature=305.0))
    with pytest.warns(
        TemperatureLimitWarning,
        match=r"exceeds max_temperature 305 K .*at \d+ "
        r"of 8 sweep points",
    ):
        sweep(cool, "irradiance", g)
    with warnings.catch_warnings():
        warnings.simplefilter("error", TemperatureLimitWarning)
        default_agent.steady_velocity()


def test_speed_scale_and_adiabatic_bound(default_agent: Agent, frequency_sweep) -> None:
    # no faster than if every pulse heated the beams adiabatically and they cooled fully:
    # step <= d(rate * t_on) with rate = absorbed flux / (rho c H)
    m = default_agent.model
    mat = m.material
    rate = absorbed_flux(m.drive.irradiance, mat.reflectivity, mat.absorption, m.thickness) / (
        mat.density * mat.specific_heat * m.thickness
    )
    ch = default_agent.walkers[0].chevron
    f = frequency_sweep.values
    bound = f * ch.deflection(rate * m.drive.duty / f)
    assert np.all(frequency_sweep.side_velocities.max(axis=1) <= bound)
    # the default agent walks some um/s to tens of um/s at the thesis irradiance (see README)
    assert 5e-6 < frequency_sweep.forward_velocity.max() < 5e-5
