"""Heat conduction of the plane-stress reference model against the 1-D closed forms of a
uniform beam with loss to the substrate, its order of convergence, and the netlist's heat."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import erf

from premo.actuator.fem_heat import HeatLoad, solve_heat
from premo.actuator.fem_model import discretise
from premo.actuator.netlist import (
    Beam,
    FixedTemperature,
    Heat,
    JouleCurrent,
    LaserSpot,
    Material,
    Netlist,
)
from premo.actuator.planestress import plane_stress
from premo.errors import ModelError

SILICON = Material(E=169e9, nu=0.22, density=2330.0, alpha=2.6e-6, k=130.0, resistivity=1e-4)
UM = 1e-6
L, W, T, GAP, K_AIR = 500 * UM, 10 * UM, 2 * UM, 2 * UM, 0.026
#: decay rate along the beam: m^2 = (k_air / gap) / (k t) for unit shape factor
M = np.sqrt(K_AIR / GAP / (SILICON.k * T))


def bridge(width: float = W, rise: float | None = None, heat: Heat | None = None) -> Netlist:
    """A straight beam clamped at both ends."""
    nodes = {"a": (0.0, 0.0), "b": (L, 0.0)}
    beam = Beam("a", "b", width, T, 10, rise)
    return Netlist("bridge", "bridge.yaml", SILICON, nodes, ("a", "b"), (beam,), heat=heat)


def ends_closed_form(x: np.ndarray, t1: float, t2: float) -> np.ndarray:
    return (t1 * np.sinh(M * (L - x)) + t2 * np.sinh(M * x)) / np.sinh(M * L)


def source_closed_form(x: np.ndarray, q: float) -> np.ndarray:
    """Uniform source q (W/m^3), both ends at zero rise: the cosh profile."""
    return q / (SILICON.k * M**2) * (1 - np.cosh(M * (x - L / 2)) / np.cosh(M * L / 2))


def test_fixed_end_temperatures() -> None:
    assert M * L == pytest.approx(3.536, abs=1e-3)  # the loss matters: a sag, not a line
    load = HeatLoad(fixed={"a": 100.0, "b": 40.0}, air_gap=GAP, shape_factor=1.0)
    result = plane_stress(bridge(), element_size=5 * UM, temperature=load)
    x = result.points[0]
    np.testing.assert_allclose(
        result.vertex_temperatures, ends_closed_form(x, 100.0, 40.0), atol=1e-3
    )
    assert result.temperatures["a"] == pytest.approx(100.0, abs=1e-3)


def test_joule_source_cosh_profile() -> None:
    power = 1e-3
    load = HeatLoad(beam_powers={0: power}, air_gap=GAP, shape_factor=1.0)
    result = plane_stress(bridge(), element_size=5 * UM, temperature=load)
    exact = source_closed_form(result.points[0], power / (L * W * T))
    peak = float(exact.max())
    assert peak == pytest.approx(10.28, abs=0.01)
    np.testing.assert_allclose(result.vertex_temperatures, exact, atol=1e-4 * peak)


def test_current_between_anchors_dissipates_i2r() -> None:
    current = 2e-3
    resistance = SILICON.resistivity * L / (W * T)  # type: ignore[operator]
    load = HeatLoad(currents=(JouleCurrent(current, ("a", "b")),), air_gap=GAP, shape_factor=1.0)
    result = plane_stress(bridge(), element_size=5 * UM, temperature=load)
    exact = source_closed_form(result.points[0], current**2 * resistance / (L * W * T))
    np.testing.assert_allclose(result.vertex_temperatures, exact, rtol=0, atol=1e-3 * exact.max())


def test_wide_laser_spot_is_a_uniform_source() -> None:
    radius, power = 1.0, 10.0  # a spot much wider than the beam: uniform irradiance
    spot = LaserSpot((L / 2, 0.0), power, radius, reflectivity=0.3, absorption=1e5)
    load = HeatLoad(spots=(spot,), air_gap=GAP, shape_factor=1.0)
    result = plane_stress(bridge(), element_size=5 * UM, temperature=load)
    absorbed = 0.7 * (1 - np.exp(-1e5 * T)) * 2 * power / (np.pi * radius**2)
    exact = source_closed_form(result.points[0], absorbed / T)
    np.testing.assert_allclose(result.vertex_temperatures, exact, atol=1e-4 * exact.max())


def test_laser_spot_on_a_beam_absorbs_the_intercepted_power() -> None:
    # a 3 um spot centred on a 10 um beam far from its ends intercepts erf(sqrt(2) w/2 / r)
    spot = LaserSpot((L / 2, 0.0), 10e-3, 3 * UM, reflectivity=0.3, absorption=1e5)
    load = HeatLoad(spots=(spot,), air_gap=GAP, shape_factor=1.0)
    result = plane_stress(bridge(), element_size=1 * UM, temperature=load)
    share = 0.7 * (1 - np.exp(-1e5 * T))
    expected = share * 10e-3 * erf(np.sqrt(2) * W / 2 / (3 * UM))
    assert result.heat_input == pytest.approx(expected, rel=1e-3)
    assert 0 < result.heat_to_substrate < result.heat_input


def test_heat_converges_at_third_order() -> None:
    # quadratic elements: the L2 error of a smooth field falls as h^3
    netlist = bridge(width=40 * UM)
    load = HeatLoad(fixed={"a": 100.0, "b": 40.0}, air_gap=GAP, shape_factor=1.0)
    errors = []
    for h in (20 * UM, 10 * UM, 5 * UM):
        disc = discretise(netlist, element_size=h)
        theta = solve_heat(disc, load).theta
        x = np.asarray(disc.scalar.global_coordinates())[0]
        diff = np.asarray(disc.scalar.interpolate(theta)) - ends_closed_form(x, 100.0, 40.0)
        errors.append(np.sqrt(float((diff**2 * disc.scalar.dx).sum())))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 3.0, atol=0.3)


def test_netlist_heat_drives_the_mechanics() -> None:
    # Lin-Chiao's shape factor as in the frame model; a beam's own rise overrides the heat
    heat = Heat(gap=GAP, sources=(FixedTemperature("a", 50.0),))
    solved = plane_stress(bridge(heat=heat), element_size=5 * UM)
    assert solved.temperatures["a"] == pytest.approx(50.0, abs=1e-3)
    assert solved.temperatures["b"] == pytest.approx(0.0, abs=1e-3)
    s = T / W * (2 * GAP / T + 1) + 1
    m = np.sqrt(s * K_AIR / GAP / (SILICON.k * T))
    x = solved.points[0]
    exact = 50.0 * np.sinh(m * (L - x)) / np.sinh(m * L)
    np.testing.assert_allclose(solved.vertex_temperatures, exact, atol=1e-3)
    given = plane_stress(bridge(rise=20.0, heat=heat), element_size=5 * UM)
    np.testing.assert_allclose(given.element_temperatures, 20.0)


def test_heat_errors_name_the_field() -> None:
    heat = Heat(gap=GAP, sources=(JouleCurrent(1e-3, ("a", "middle")),))
    with pytest.raises(ModelError, match=r"bridge\.yaml: heat\.sources: .*'middle'"):
        plane_stress(bridge(heat=heat))
