"""Netlists of thermal micro-actuators: beams between named nodes, in SI units.

A netlist file (YAML) names its nodes, the clamped ones (anchors), the beams between them and
the loads and springs on them, with the material and, optionally, the heat input that sets
the beams' temperatures::

    name: chevron, thesis table 7.3
    units: {length: um}
    material: {E: "169 GPa", nu: 0.22, density: "2330 kg/m^3", alpha: "2.6e-6 /K",
               k: "130 W/m/K"}
    thickness: "2 um"
    parameters: {L: 140, angle: "1 deg"}
    nodes: {a: [0, 0], apex: ["L*cos(angle)", "L*sin(angle)"], b: ["2*L*cos(angle)", 0]}
    anchors: [a, b]
    beams:
      - {from: a, to: apex, width: 2, elements: 8, temperature_rise: "600 K"}
      - {from: apex, to: b, width: 2, elements: 8, temperature_rise: "600 K"}

:func:`load_netlist` reads it strictly (:mod:`premo.actuator.reader`); the dataclasses here
hold the result, every number in SI units (m, N, K, Pa, W, A).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from premo.actuator.parts import (
    Beam,
    FixedTemperature,
    Heat,
    JouleCurrent,
    LaserSpot,
    Material,
    Netlist,
    Parameter,
    Source,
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
    "Source",
    "load_netlist",
]


def load_netlist(
    source: str | os.PathLike[str] | Mapping[str, Any],
    parameters: Mapping[str, float | str] | None = None,
) -> Netlist:
    """Read a netlist file (or an in-memory mapping of the same form).

    Parameters
    ----------
    source : path or mapping
        A YAML netlist file, or its content as a mapping (errors then name ``<dict>``).
    parameters : mapping, optional
        Parameter values that replace those of the file (see
        :meth:`Netlist.with_parameters`).

    Returns
    -------
    Netlist

    Raises
    ------
    premo.errors.ModelError
        One line naming the file, the field and what was expected: unknown keys, a beam
        between unknown nodes, a zero width, no anchor, a quantity of the wrong dimension.
    """
    from premo.actuator.reader import build, read_document

    doc, name = read_document(source)
    return build(doc, name, parameters or {})
