"""The 1-D heat model against closed forms: fixed ends, Joule heating, laser energy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from actuator_docs import K_SI, cantilever

from premo.actuator import load_netlist
from premo.actuator.heat import solve_heat, substrate_conductance
from premo.actuator.mesh import build_mesh

WIDTH, THICK, GAP, K_AIR, LENGTH = 4e-6, 2e-6, 2e-6, 0.026, 300e-6


def _fin_parameter() -> float:
    g = substrate_conductance(np.array([WIDTH]), np.array([THICK]), GAP, K_AIR)[0]
    return math.sqrt(g / (K_SI * WIDTH * THICK))


def _beam(elements: int, sources: list[dict], **extra: str) -> dict:
    doc = cantilever(length=300.0, width=4.0, thickness=2.0, elements=elements)
    doc["anchors"] = ["a", "tip"]
    doc["material"].update(extra)
    doc["heat"] = {"gap": "2 um", "sources": sources}
    return doc


def test_shape_factor_of_the_mobility_model() -> None:
    # Lin-Chiao: S = t/w (2 gap / t + 1) + 1 = 0.5 * 3 + 1
    g = substrate_conductance(np.array([WIDTH]), np.array([THICK]), GAP, K_AIR)[0]
    assert g == pytest.approx(K_AIR * 2.5 * WIDTH / GAP, rel=1e-12)


@pytest.mark.parametrize("elements", [16, 64])
def test_fixed_end_temperatures_match_the_cosh_closed_form(elements: int) -> None:
    fixed = [{"fixed": {"node": n, "temperature_rise": "100 K"}} for n in ("a", "tip")]
    net = load_netlist(_beam(elements, fixed))
    mesh = build_mesh(net)
    theta = solve_heat(net, mesh).point_rises
    m = _fin_parameter()
    x = mesh.points[:, 0]
    exact = 100 * np.cosh(m * (x - LENGTH / 2)) / np.cosh(m * LENGTH / 2)
    # linear elements: nodal error O(h^2); m L = 3.35 here
    tol = 0.5 * (16 / elements) ** 2
    assert np.max(np.abs(theta - exact)) < tol


def test_unequal_end_temperatures_match_the_sinh_closed_form() -> None:
    fixed = [
        {"fixed": {"node": "a", "temperature_rise": "20 K"}},
        {"fixed": {"node": "tip", "temperature_rise": "300 K"}},
    ]
    net = load_netlist(_beam(128, fixed))
    mesh = build_mesh(net)
    theta = solve_heat(net, mesh).point_rises
    m, x = _fin_parameter(), mesh.points[:, 0]
    exact = (20 * np.sinh(m * (LENGTH - x)) + 300 * np.sinh(m * x)) / np.sinh(m * LENGTH)
    assert np.max(np.abs(theta - exact)) < 0.05


def test_joule_heating_of_a_beam_between_two_anchors() -> None:
    # uniform heating q = I^2 rho / A per length, ends at 0:
    # theta = q/g (1 - cosh(m (x - L/2)) / cosh(m L / 2))
    current, rho = 2e-3, 2e-5
    src = [{"current": {"current": f"{current * 1e3} mA", "between": ["a", "tip"]}}]
    net = load_netlist(_beam(128, src, resistivity=f"{rho} ohm*m"))
    mesh = build_mesh(net)
    result = solve_heat(net, mesh)
    area = WIDTH * THICK
    assert result.joule == pytest.approx(current**2 * rho * LENGTH / area, rel=1e-9)
    g = substrate_conductance(np.array([WIDTH]), np.array([THICK]), GAP, K_AIR)[0]
    m, x = _fin_parameter(), mesh.points[:, 0]
    q = current**2 * rho / area
    exact = q / g * (1 - np.cosh(m * (x - LENGTH / 2)) / np.cosh(m * LENGTH / 2))
    assert np.max(np.abs(result.point_rises - exact)) < 2e-3 * np.max(exact)


def test_laser_spot_absorbs_the_share_of_the_mobility_model() -> None:
    # a spot much narrower than a wide plate-like beam: all of it falls on the beam
    doc = _beam(
        64,
        [
            {
                "laser": {
                    "at": [150, 0],
                    "power": "10 mW",
                    "radius": "3 um",
                    "reflectivity": 0.3,
                    "absorption": "1e5 /m",
                }
            }
        ],
    )
    doc["beams"][0]["width"] = 60
    net = load_netlist(doc)
    result = solve_heat(net, build_mesh(net))
    share = 0.7 * (1 - math.exp(-1e5 * THICK))
    assert result.absorbed == pytest.approx(10e-3 * share, rel=1e-9)


def test_laser_spot_across_a_narrow_beam_intercepts_the_erf_share() -> None:
    doc = _beam(64, [{"laser": {"at": [150, 1], "power": "1 mW", "radius": "5 um"}}])
    net = load_netlist(doc)
    result = solve_heat(net, build_mesh(net))
    k = math.sqrt(2) / 5e-6
    across = 0.5 * (math.erf(k * (2e-6 - 1e-6)) - math.erf(k * (-2e-6 - 1e-6)))
    share = 0.7 * (1 - math.exp(-1e5 * THICK))
    assert result.absorbed == pytest.approx(1e-3 * share * across, rel=1e-9)


def test_heat_balance_substrate_loss_plus_anchor_flow() -> None:
    doc = _beam(200, [{"laser": {"at": [100, 0], "power": "1 mW", "radius": "3 um"}}])
    net = load_netlist(doc)
    mesh = build_mesh(net)
    result = solve_heat(net, mesh)
    g = substrate_conductance(mesh.width, mesh.thickness, GAP, K_AIR)
    loss = float(np.sum(g * mesh.lengths * result.element_rises))
    cond = K_SI * WIDTH * THICK
    h = mesh.lengths[0]
    i_a, i_tip = mesh.node_index["a"], mesh.node_index["tip"]
    # the first interior points next to each anchor (points along the beam)
    chain = mesh.beam_points[0]
    into = cond * (result.point_rises[chain[1]] + result.point_rises[chain[-2]]) / h
    assert result.point_rises[i_a] == result.point_rises[i_tip] == 0.0
    assert loss + into == pytest.approx(result.absorbed, rel=2e-2)
