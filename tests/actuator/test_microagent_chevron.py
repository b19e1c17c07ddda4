"""premo.microagent.chevron's closed form (eqs. 7.18-7.20) checked against the frame model.

The closed form treats the beams as pin-jointed struts: no bending stiffness, the geometry
updated exactly. The frame is linear and keeps the bending stiffness of clamped beams. The
two agree where both hold: slender beams (w/L << sin theta) and small strains
(alpha dT << sin^2 theta); then the frame's linear-theory factor
sin^2 / (sin^2 + (w/L)^2 cos^2) is the only difference, and it is applied here.
"""

from __future__ import annotations

import math

import pytest
from actuator_docs import ALPHA, E, chevron_pair

from premo.actuator import load_netlist
from premo.actuator.forces import forces
from premo.microagent.chevron import Chevron


@pytest.mark.parametrize(("angle", "width", "rise"), [(5.0, 1.0, 2.0), (10.0, 2.0, 5.0)])
def test_free_deflection_and_stiffness_agree(angle: float, width: float, rise: float) -> None:
    length, thickness = 300.0, 2.0
    closed = Chevron(
        1, length * 1e-6, width * 1e-6, thickness * 1e-6, math.radians(angle), E, ALPHA
    )
    net = load_netlist(chevron_pair(length, width, thickness, angle, rise, elements=8))
    f = forces(net, "apex", (0, 1))
    s, c = math.sin(math.radians(angle)), math.cos(math.radians(angle))
    bending = s**2 / (s**2 + (width / length) ** 2 * c**2)
    assert f.free_deflection == pytest.approx(float(closed.deflection(rise)) * bending, rel=2e-3)
    # the closed form's stiffness is the struts' axial part; the frame adds bending
    axial_part = f.stiffness * bending
    assert axial_part == pytest.approx(float(closed.stiffness(0.0)) * c, rel=2e-3)
    # the blocked force: the struts' thrust 2 E A alpha dT sin(theta) in both
    assert f.blocked_force == pytest.approx(
        float(closed.stiffness(0.0) * closed.deflection(rise)) * c, rel=2e-3
    )


def test_they_part_where_the_geometry_changes() -> None:
    # a hot, shallow chevron: the closed form's exact geometry (eq. 7.20) moves the apex
    # less than the linear frame (which keeps the initial angle)
    closed = Chevron(1, 140e-6, 0.5e-6, 2e-6, math.radians(1.0), E, ALPHA)
    net = load_netlist(chevron_pair(140.0, 0.5, 2.0, 1.0, 600.0, elements=8))
    frame = forces(net, "apex", (0, 1)).free_deflection
    assert float(closed.deflection(600.0)) < 0.5 * frame
