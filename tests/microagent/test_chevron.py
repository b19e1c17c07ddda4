"""Chevron angle, deflection, stiffness and force (eqs. 7.18-7.20)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.microagent.chevron import Chevron, bending_angle

THESIS = Chevron(
    count=8,
    length=200e-6,
    width=3e-6,
    thickness=1.5e-6,
    initial_angle=0.0175,
    youngs_modulus=169e9,
    expansion=2.6e-6,
)


def test_zero_rise_is_rest() -> None:
    assert float(THESIS.angle(0.0)) == pytest.approx(0.0175, rel=1e-12)
    assert float(THESIS.deflection(0.0)) == pytest.approx(0.0, abs=1e-20)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.0, 800.0), st.floats(0.005, 0.3))
def test_beam_length_is_conserved(rise: float, theta0: float) -> None:
    # the apex moved by d keeps the heated beam length between fixed anchors (Pythagoras)
    ch = Chevron(1, 200e-6, 2e-6, 1.5e-6, theta0, 169e9, 2.6e-6)
    d = float(ch.deflection(rise))
    lb = ch.projected_length
    hot = ch.length * (1 + ch.expansion * rise)
    assert np.hypot(lb, ch.length * np.sin(theta0) + d) == pytest.approx(hot, rel=1e-12)
    assert d >= 0.0


def test_small_rise_sensitivity() -> None:
    # linearisation of 7.19-7.20: d'(0) = L alpha / sin(theta0)
    eps = 1e-3
    slope = float(THESIS.deflection(eps)) / eps
    assert slope == pytest.approx(200e-6 * 2.6e-6 / np.sin(0.0175), rel=1e-3)


def test_angle_monotone() -> None:
    rises = np.linspace(0, 500, 51)
    assert np.all(np.diff(bending_angle(rises, 0.0175, 2.6e-6)) > 0)


def test_stiffness_and_force() -> None:
    theta = float(THESIS.angle(50.0))
    lb = 200e-6 * np.cos(0.0175)
    k = 2 * 8 * 3e-6 * 1.5e-6 * 169e9 * np.sin(theta) ** 2 / lb
    assert float(THESIS.stiffness(50.0)) == pytest.approx(k, rel=1e-12)
    d = float(THESIS.deflection(50.0))
    assert float(THESIS.force(50.0, 0.0)) == pytest.approx(k * d, rel=1e-12)
    assert float(THESIS.force(50.0, d)) == pytest.approx(0.0, abs=1e-18)
    # force is linear in the beam count (thesis: grows with the number of beams)
    double = Chevron(16, 200e-6, 3e-6, 1.5e-6, 0.0175, 169e9, 2.6e-6)
    assert float(double.force(50.0, 0.0)) == pytest.approx(2 * float(THESIS.force(50.0, 0.0)))


@settings(max_examples=40, deadline=None)
@given(st.floats(1e-2, 800.0), st.floats(0.005, 0.3))
def test_closed_form_matches_eqs_7_19_7_20(rise: float, theta0: float) -> None:
    # the literal thesis formulas (arccos, then L_B tan) agree where they are well conditioned
    ch = Chevron(1, 200e-6, 2e-6, 1.5e-6, theta0, 169e9, 2.6e-6)
    theta = np.arccos(np.cos(theta0) / (1 + 2.6e-6 * rise))
    literal = ch.projected_length * (np.tan(theta) - np.tan(theta0))
    assert float(ch.angle(rise)) == pytest.approx(theta, rel=1e-7)
    assert float(ch.deflection(rise)) == pytest.approx(literal, rel=1e-6, abs=1e-16)
