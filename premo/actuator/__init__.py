"""Thermal micro-actuators: beam networks with thermal strain, heat, forces and modes.

The fast design model of thesis section 7.3 (which used SUGAR): a 2-D Euler-Bernoulli frame
(:mod:`premo.actuator.frame`) whose beams expand with their temperature rise, the rise either
given per beam or computed by a 1-D conduction model with loss to the substrate
(:mod:`premo.actuator.heat`). Netlists are YAML files (:mod:`premo.actuator.netlist`).
"""

from __future__ import annotations

from premo.actuator.netlist import (
    Beam,
    FixedTemperature,
    Heat,
    JouleCurrent,
    LaserSpot,
    Material,
    Netlist,
    Parameter,
    load_netlist,
)

__all__ = [
    "Beam",
    "FixedTemperature",
    "Heat",
    "JouleCurrent",
    "LaserSpot",
    "Material",
    "Netlist",
    "Parameter",
    "load_netlist",
]
