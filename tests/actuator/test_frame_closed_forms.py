"""The frame model against independent closed forms (issue 10, section 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from actuator_docs import ALPHA, RHO, E, cantilever, chevron_pair

from premo.actuator import load_netlist
from premo.actuator.forces import forces
from premo.actuator.modes import modes
from premo.actuator.statics import FrameModel, solve


def _chevron_linear(length: float, width: float, angle: float, rise: float) -> float:
    """Apex deflection of a clamped chevron pair, linear theory (m; inputs in SI)."""
    s, c = math.sin(angle), math.cos(angle)
    return ALPHA * rise * length * s / (s**2 + (width / length) ** 2 * c**2)


@pytest.mark.parametrize("elements", [1, 4, 16])
def test_chevron_issue_case_within_one_percent(elements: int) -> None:
    # issue 10: 750 x 6 um beams, 30 um thick, 2 deg, 100 K: 5.309 um and 552 uN
    net = load_netlist(chevron_pair(elements=elements))
    ux, uy = solve(net).displacement("apex")
    assert uy == pytest.approx(5.309e-6, rel=1e-2)
    assert uy == pytest.approx(_chevron_linear(750e-6, 6e-6, math.radians(2), 100), rel=1e-9)
    assert abs(ux) < 1e-12 * uy
    f = forces(net, "apex", (0.0, 1.0))
    blocked = 2 * E * 30e-6 * 6e-6 * ALPHA * 100 * math.sin(math.radians(2))
    assert f.blocked_force == pytest.approx(552e-6, rel=1e-2)
    assert f.blocked_force == pytest.approx(blocked, rel=1e-9)


@pytest.mark.parametrize(
    ("length", "width", "angle", "rise"),
    [
        (140.0, 2.0, 1.0, 600.0),
        (300.0, 3.0, 5.0, 50.0),
        (500.0, 10.0, 0.5, 200.0),
    ],
)
def test_chevron_linear_theory_other_geometries(
    length: float, width: float, angle: float, rise: float
) -> None:
    net = load_netlist(chevron_pair(length, width, 2.0, angle, rise, elements=6))
    uy = solve(net).displacement("apex")[1]
    ref = _chevron_linear(length * 1e-6, width * 1e-6, math.radians(angle), rise)
    assert uy == pytest.approx(ref, rel=1e-8)


def test_cantilever_tip_load_is_exact_on_one_element() -> None:
    # Hermite elements are nodally exact for end loads: P L^3 / (3 E I)
    doc = cantilever(elements=1)
    doc["loads"] = [{"node": "tip", "force": ["0 uN", "1 uN"]}]
    uy = solve(load_netlist(doc)).displacement("tip")[1]
    inertia = 2e-6 * (4e-6) ** 3 / 12
    assert uy == pytest.approx(1e-6 * (200e-6) ** 3 / (3 * E * inertia), rel=1e-10)


def test_cantilever_modes_within_half_a_percent() -> None:
    m = modes(load_netlist(cantilever(elements=20)), 6)
    inertia, area, length = 2e-6 * (4e-6) ** 3 / 12, 8e-12, 200e-6
    root = math.sqrt(E * inertia / (RHO * area * length**4))
    bending = [f for f in m.frequencies if f < 5e6][:3]
    for beta, f in zip((1.8751, 4.6941, 7.8548), bending, strict=True):
        assert f == pytest.approx(beta**2 * root / (2 * math.pi), rel=5e-3)


def test_axial_mode_of_a_bar() -> None:
    # the first axial mode of a clamped-free bar: sqrt(E / rho) / (4 L)
    m = modes(load_netlist(cantilever(elements=40)), 12)
    axial = np.sqrt(E / RHO) / (4 * 200e-6)
    assert np.min(np.abs(m.frequencies / axial - 1)) < 1e-3


def test_mesh_convergence_of_a_heated_chevron_is_second_order() -> None:
    # apex held at a fixed rise, anchors at 0: theta = theta_a sinh(m x) / sinh(m L) along
    # each beam; the frame then moves the apex by the linear-theory factor times the beam's
    # elongation alpha * integral(theta), so the error comes from the heat model's mesh
    length, width, t, gap, rise = 300e-6, 3e-6, 2e-6, 2e-6, 100.0
    k_air = 0.026
    shape = t / width * (2 * gap / t + 1) + 1
    m = math.sqrt(k_air * shape * width / gap / (130.0 * width * t))
    integral = rise * (math.cosh(m * length) - 1) / (m * math.sinh(m * length))
    s, c = math.sin(math.radians(2)), math.cos(math.radians(2))
    exact = ALPHA * integral * s / (s**2 + (width / length) ** 2 * c**2)
    errors = []
    for n in (2, 4, 8, 16, 32):
        doc = chevron_pair(300.0, 3.0, 2.0, 2.0, None, elements=n)
        doc["heat"] = {
            "gap": "2 um",
            "sources": [{"fixed": {"node": "apex", "temperature_rise": f"{rise} K"}}],
        }
        errors.append(abs(solve(load_netlist(doc)).displacement("apex")[1] - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 1e-3 * exact
    np.testing.assert_allclose(orders[1:], 2.0, atol=0.1)


def test_buckling_factor_of_a_clamped_beam() -> None:
    # a straight beam between two anchors under a uniform rise: Euler load 4 pi^2 E I / L^2,
    # i.e. the rise at buckling is pi^2 w^2 / (3 L^2 alpha)
    doc = cantilever(length=200.0, width=2.0, elements=32)
    doc["anchors"] = ["a", "tip"]
    doc["nodes"]["mid"] = [100, 0]
    doc["beams"] = [
        {"from": "a", "to": "mid", "width": 2, "elements": 16, "temperature_rise": "10 K"},
        {"from": "mid", "to": "tip", "width": 2, "elements": 16, "temperature_rise": "10 K"},
    ]
    res = solve(load_netlist(doc))
    critical = math.pi**2 * (2e-6) ** 2 / (3 * (200e-6) ** 2 * ALPHA)
    assert res.buckling_factor == pytest.approx(critical / 10.0, rel=1e-3)
    assert res.warnings == ()
    hot = solve(load_netlist(doc).with_rises(2 * critical))
    assert hot.buckling_factor == pytest.approx(0.5, rel=1e-3)
    assert "buckl" in hot.warnings[0]


def test_reactions_balance_the_loads() -> None:
    doc = chevron_pair(elements=4)
    doc["loads"] = [{"node": "apex", "force": ["3 uN", "-20 uN"]}]
    res = solve(load_netlist(doc))
    total = np.sum([r[:2] for r in res.reactions.values()], axis=0)
    np.testing.assert_allclose(total, [-3e-6, 20e-6], atol=1e-15)


def test_stiffness_is_the_inverse_compliance_of_a_unit_load() -> None:
    net = load_netlist(chevron_pair(elements=4))
    model = FrameModel(net)
    f = forces(model, "apex", (0, 1))
    s, c = math.sin(math.radians(2)), math.cos(math.radians(2))
    ea, ei, length = E * 180e-12, E * 30e-6 * (6e-6) ** 3 / 12, 750e-6
    ref = 2 * (ea / length * s**2 + 12 * ei / length**3 * c**2)
    assert f.stiffness == pytest.approx(ref, rel=1e-9)
