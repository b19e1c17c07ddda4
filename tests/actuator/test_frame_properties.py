"""Property tests of the frame model: linear theory of chevrons over random geometries,
superposition of thermal and applied loads, and rigid-body invariance."""

from __future__ import annotations

import math

import numpy as np
from actuator_docs import ALPHA, chevron_pair
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.actuator import load_netlist
from premo.actuator.statics import FrameModel

GEOMETRY = st.tuples(
    st.floats(50.0, 1000.0),  # half-length, um
    st.floats(0.5, 20.0),  # width, um
    st.floats(0.2, 20.0),  # angle, deg
    st.floats(-200.0, 800.0),  # rise, K
    st.integers(1, 6),  # elements per beam
)


@settings(max_examples=40, deadline=None)
@given(GEOMETRY)
def test_chevron_apex_follows_linear_theory(geometry: tuple[float, ...]) -> None:
    length, width, angle, rise, n = geometry
    net = load_netlist(chevron_pair(length, width, 2.0, angle, rise, elements=int(n)))
    uy = FrameModel(net).static().displacement("apex")[1]
    s, c = math.sin(math.radians(angle)), math.cos(math.radians(angle))
    ref = ALPHA * rise * length * 1e-6 * s / (s**2 + (width / length) ** 2 * c**2)
    assert math.isclose(uy, ref, rel_tol=1e-7, abs_tol=1e-18)


@settings(max_examples=25, deadline=None)
@given(GEOMETRY, st.floats(-50.0, 50.0), st.floats(-50.0, 50.0))
def test_thermal_and_applied_loads_superpose(
    geometry: tuple[float, ...], fx: float, fy: float
) -> None:
    length, width, angle, rise, n = geometry
    doc = chevron_pair(length, width, 2.0, angle, rise, elements=int(n))
    model = FrameModel(load_netlist(doc))
    load = (
        model.unit_load("apex", (1.0, 0.0)) * fx * 1e-6
        + model.unit_load("apex", (0.0, 1.0)) * fy * 1e-6
    )
    both = model.static(extra=load).u
    apart = model.static().u + model.static(extra=load, thermal=False).u
    # the floor (1e-30 m) only matters for loads near the subnormal range, whose results
    # carry fewer than 53 significant bits; it is far below any physical displacement
    np.testing.assert_allclose(both, apart, rtol=1e-9, atol=1e-9 * np.max(np.abs(both)) + 1e-30)


@settings(max_examples=25, deadline=None)
@given(GEOMETRY, st.floats(0.0, 2 * math.pi), st.floats(-500.0, 500.0))
def test_rotating_and_moving_the_structure_rotates_its_deflection(
    geometry: tuple[float, ...], turn: float, shift: float
) -> None:
    length, width, angle, rise, n = geometry
    doc = chevron_pair(length, width, 2.0, angle, rise, elements=int(n))
    base = FrameModel(load_netlist(doc)).static().displacement("apex")
    c, s = math.cos(turn), math.sin(turn)
    moved = dict(doc)
    moved["parameters"] = {**doc["parameters"], "c": c, "s": s, "d": shift}
    moved["nodes"] = {
        "a": ["d", "d"],
        "apex": ["d + L*cos(angle)*c - L*sin(angle)*s", "d + L*cos(angle)*s + L*sin(angle)*c"],
        "b": ["d + 2*L*cos(angle)*c", "d + 2*L*cos(angle)*s"],
    }
    ux, uy = FrameModel(load_netlist(moved)).static().displacement("apex")
    scale = max(abs(base[1]), 1e-300)
    assert math.isclose(ux, c * base[0] - s * base[1], abs_tol=1e-7 * scale)
    assert math.isclose(uy, s * base[0] + c * base[1], abs_tol=1e-7 * scale)
