"""Building an agent's parts from its model file: the RC network and the two walkers.

The thermal network (thesis eqs. 7.2, 7.6-7.9) and the mass split of fig. 7.29 are read off
an :class:`~premo.microagent.agentfile.AgentModel`; :class:`premo.microagent.agent.Agent`
holds the result.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from premo.microagent.agentmodel import AgentModel
from premo.microagent.chevron import Chevron
from premo.microagent.contact import Contact
from premo.microagent.optics import absorbed_flux, check_biot
from premo.microagent.thermal import ThermalNetwork, lin_chiao_shape_factor
from premo.microagent.walker import Walker

FloatArray = NDArray[np.float64]
#: the two walkers of an agent, in the order of every per-side array
SIDE_NAMES = ("left", "right")

__all__ = ["SIDE_NAMES", "build_network", "build_walkers", "section_masses"]


def section_masses(model: AgentModel) -> FloatArray:
    """Mass of every section, kg, shape (n,)."""
    rho, h = model.material.density, model.thickness
    return np.array([rho * s.count * s.length * s.width * h for s in model.sections])


def build_network(model: AgentModel, irradiance: float | None = None) -> ThermalNetwork:
    """The RC network of the agent under ``irradiance`` (W/m^2; default the file's).

    Capacities ``rho c V``; substrate conductance ``h_scale k_air S A / dz`` with the
    Lin-Chiao shape factor ``S`` (eqs. 7.6-7.7, 7.9); a link between sections ``a`` and ``b``
    has the series resistance of half of each, ``(L/2) / (k N W H)`` (eq. 7.8), an air link the
    conductance ``k_air l H / gap`` of the facing length ``l`` across the gap; absorbed powers
    from eq. (7.2) over the full thickness, with the reflectivity of the gold-coated share of
    the top face. Warns when a section's Biot number exceeds 0.1.
    """
    mat, h = model.material, model.thickness
    g_irr = model.drive.irradiance if irradiance is None else irradiance
    n = len(model.sections)
    caps = np.empty(n)
    cond = np.zeros((n, n))
    powers = np.empty(n)
    for i, s in enumerate(model.sections):
        area = s.count * s.length * s.width
        caps[i] = mat.density * mat.specific_heat * area * h
        shape = lin_chiao_shape_factor(h, s.width, s.air_gap)
        cond[i, i] = s.h_scale * mat.air_conductivity * shape * area / s.air_gap
        check_biot(
            s.air_gap / s.h_scale,
            h,
            mat.air_conductivity,
            mat.conductivity,
            where=f"{model.source}: section {s.name}",
        )
        refl = s.gold_fraction * mat.gold_reflectivity + (1 - s.gold_fraction) * mat.reflectivity
        powers[i] = area * absorbed_flux(g_irr, refl, mat.absorption, h)
    pairs: list[tuple[str, str, float]] = []
    for a_name, b_name in model.links:
        sa, sb = model.section(a_name), model.section(b_name)
        res = sum(0.5 * s.length / (mat.conductivity * s.count * s.width * h) for s in (sa, sb))
        pairs.append((a_name, b_name, 1.0 / res))
    for link in model.air_links:
        pairs.append((link.a, link.b, mat.air_conductivity * link.facing_length * h / link.gap))
    for a_name, b_name, g in pairs:
        a, b = model.index(a_name), model.index(b_name)
        cond[a, b] -= g
        cond[b, a] -= g
        cond[a, a] += g
        cond[b, b] += g
    return ThermalNetwork(caps, cond, powers, tuple(s.name for s in model.sections))


def build_walkers(model: AgentModel) -> tuple[Walker, Walker]:
    """The left and right walkers (fig. 7.29 mass split, halves of the dimple load)."""
    masses = section_masses(model)
    out = []
    for side, beam_name in zip(
        SIDE_NAMES, (model.actuator_left, model.actuator_right), strict=True
    ):
        beam = model.section(beam_name)
        m1 = m2 = 0.0
        for s, mass in zip(model.sections, masses, strict=True):
            share = 1.0 if s.side == side else 0.5 if s.side == "center" else 0.0
            if s.group == "body":
                m1 += share * mass
            elif s.group == "foot":
                m2 += share * mass
            elif s.name == beam_name:
                m1 += 0.5 * mass
                m2 += 0.5 * mass
        chevron = Chevron(
            count=beam.count,
            length=beam.length,
            width=beam.width,
            thickness=model.thickness,
            initial_angle=model.initial_angle,
            youngs_modulus=model.material.youngs_modulus,
            expansion=model.material.thermal_expansion,
        )
        d, f = model.dimple, model.foot
        out.append(
            Walker(
                chevron=chevron,
                dimple=Contact(d.static_friction, d.dynamic_friction, 0.5 * d.adhesion),
                foot=Contact(f.static_friction, f.dynamic_friction, f.adhesion),
                masses=(m1, m2),
                tilt_rest=model.tilt_rest,
                tilt_contracted=model.tilt_contracted,
            )
        )
    return out[0], out[1]
