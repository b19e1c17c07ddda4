"""The forward speed of any gold-free agent is bounded by the thin-film heating rate.

Why the thesis's "mm/s" is out of reach with eq. (7.4) and table 7.5 (see README):

- every section absorbs ``q = G (1 - R)(1 - exp(-alpha H)) / H`` per volume, so it heats at
  most at ``r = q / (rho c)`` (about 16 K/ms at 0.4 W/mm^2);
- ``theta_i(t) = int k_i(s) u(t - s) ds`` with ``k_i(s) = r (exp(-A s) 1)_i``, ``A = C^-1 G``.
  ``-A`` is a Metzler matrix with non-positive row sums (substrate conduction), so
  ``exp(-A s)`` is non-negative and ``k_i`` is non-increasing from ``r``: the beam swing in a
  pulse train is at most ``r t_on``;
- the chevron deflection is concave in the rise with slope at most ``L alpha_e / sin(theta0)``
  at zero rise, and a stick-slip step cannot exceed the deflection swing;

so ``v <= f r t_on L alpha_e / sin(theta0) = D r L alpha_e / sin(theta0)`` for every beam
count, width, air gap, mass, friction and adhesion, at every pulse frequency.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.microagent.agent import Agent, sweep
from premo.microagent.agentfile import AgentModel, load_agent

FREQUENCIES = np.geomspace(200.0, 5000.0, 9)


def _rate(model: AgentModel) -> float:
    """Adiabatic heating rate (K/s) of an uncoated section, written out from eq. (7.4)."""
    mat, h = model.material, model.thickness
    flux = model.drive.irradiance * (1.0 - mat.reflectivity) * (1.0 - math.exp(-mat.absorption * h))
    return flux / (h * mat.density * mat.specific_heat)


def _speed_bound(model: AgentModel, length: float) -> float:
    slope = length * model.material.thermal_expansion / math.sin(model.initial_angle)
    return model.drive.duty * _rate(model) * slope


@settings(max_examples=12, deadline=None)
@given(
    gap_scale=st.floats(0.3, 15.0),
    count=st.integers(1, 40),
    beam_width=st.floats(1.5e-6, 10e-6),
    frame_width=st.floats(20e-6, 300e-6),
    h_right=st.floats(0.5, 1.0),
    adhesion=st.floats(0.0, 5e-6),
    friction=st.floats(0.1, 0.6),
)
def test_no_geometry_beats_the_thin_film_bound(
    gap_scale: float,
    count: int,
    beam_width: float,
    frame_width: float,
    h_right: float,
    adhesion: float,
    friction: float,
) -> None:
    base = load_agent().symmetric()
    sections = []
    for s in base.sections:
        kw: dict[str, Any] = {"air_gap": s.air_gap * gap_scale}
        if s.group == "beams":
            kw.update(count=count, width=beam_width)
            if s.side == "right":
                kw["h_scale"] = h_right
        elif s.group == "body":
            kw["width"] = frame_width
        sections.append(replace(s, **kw))
    model = replace(
        base,
        sections=tuple(sections),
        dimple=replace(
            base.dimple,
            static_friction=friction + 0.01,
            dynamic_friction=friction,
            adhesion=2.0 * adhesion,
        ),
        foot=replace(
            base.foot, static_friction=friction + 0.01, dynamic_friction=friction, adhesion=adhesion
        ),
    )
    agent = Agent(model)
    rate = _rate(model)
    for f in FREQUENCIES:
        a = agent.with_drive(frequency=float(f))
        t_on = a.model.drive.duty / f
        start = a.network.periodic_starts(1.0 / f, a.model.drive.duty)[0]
        end = a.network.propagate(start, t_on, 1.0)
        swing = end[list(a.beam_indices)] - start[list(a.beam_indices)]
        assert np.all(swing <= rate * t_on * (1 + 1e-9))
    res = sweep(agent, "frequency", FREQUENCIES)
    beam_length = model.section(model.actuator_left).length
    assert np.all(res.side_velocities <= _speed_bound(model, beam_length) * (1 + 1e-9))


def test_thesis_constants_cap_the_speed_below_mm_per_s(
    default_agent: Agent, thesis_cases: dict[str, Any]
) -> None:
    # the bound from the table 7.5 constants of the thesis reference values, at the thesis drive
    # PyYAML reads "1.0e5" (no exponent sign) as a string: convert every value
    c = {k: float(v) for k, v in thesis_cases["constants"].items() if k != "note"}
    drive = {k: float(v) for k, v in thesis_cases["reported_behaviour"]["base_drive"].items()}
    h = c["thickness_m"]
    flux = (
        drive["irradiance_W_per_mm2"]
        * 1e6
        * (1.0 - c["si_reflectivity"])
        * -math.expm1(-c["si_absorption_per_m"] * h)
    )
    rate = flux / (h * c["si_density_kg_per_m3"] * c["si_specific_heat_J_per_kgK"])
    slope = (
        c["beam_length_m"]
        * c["si_thermal_expansion_per_K"]
        / math.sin(c["initial_bending_angle_rad"])
    )
    bound = drive["duty"] * rate * slope
    assert 2.0e-4 < bound < 3.0e-4  # 0.24 mm/s: "of the order of mm/s" is out of reach
    res = sweep(default_agent, "frequency", FREQUENCIES)
    assert np.all(res.side_velocities <= bound)


def test_opaque_film_meets_its_own_bound(default_agent: Agent) -> None:
    # material.absorptance (a departure from eq. 7.4, issue 11): an opaque film absorbs all
    # the non-reflected light, 1 - R = 0.7 of it, 7.1x eq. 7.4's share; the bound follows
    model = default_agent.model
    opaque = replace(model, material=replace(model.material, absorptance=0.7))
    mat, h = model.material, model.thickness
    rate = model.drive.irradiance * 0.7 / (h * mat.density * mat.specific_heat)
    slope = model.section(model.actuator_left).length * mat.thermal_expansion
    bound = model.drive.duty * rate * slope / math.sin(model.initial_angle)
    assert 1.6e-3 < bound < 1.8e-3  # about 1.7 mm/s
    assert bound / _speed_bound(model, slope / mat.thermal_expansion) == pytest.approx(
        0.7 / ((1 - mat.reflectivity) * -math.expm1(-mat.absorption * h)), rel=1e-12
    )
    res = sweep(Agent(opaque), "frequency", FREQUENCIES)
    assert np.all(res.side_velocities <= bound)
    assert (
        res.forward_velocity.max()
        > sweep(default_agent, "frequency", FREQUENCIES).forward_velocity.max()
    )
