"""Netlist documents shared by the actuator tests (in-memory mappings, no files)."""

from __future__ import annotations

from typing import Any

SILICON = {
    "E": "169 GPa",
    "nu": 0.22,
    "density": "2330 kg/m^3",
    "alpha": "2.6e-6 /K",
    "k": "130 W/m/K",
}
E, ALPHA, RHO, K_SI = 169e9, 2.6e-6, 2330.0, 130.0


def chevron_pair(
    length: float = 750.0,
    width: float = 6.0,
    thickness: float = 30.0,
    angle_deg: float = 2.0,
    rise: float | None = 100.0,
    elements: int = 8,
) -> dict[str, Any]:
    """One pair of chevron beams (um, deg, K): the closed-form case of issue 10."""
    beam: dict[str, Any] = {"width": width, "elements": elements}
    if rise is not None:
        beam["temperature_rise"] = f"{rise} K"
    return {
        "units": {"length": "um"},
        "material": dict(SILICON),
        "thickness": f"{thickness} um",
        "parameters": {"L": length, "angle": f"{angle_deg} deg"},
        "nodes": {
            "a": [0, 0],
            "apex": ["L*cos(angle)", "L*sin(angle)"],
            "b": ["2*L*cos(angle)", 0],
        },
        "anchors": ["a", "b"],
        "beams": [{"from": "a", "to": "apex", **beam}, {"from": "apex", "to": "b", **beam}],
    }


def cantilever(
    length: float = 200.0, width: float = 4.0, thickness: float = 2.0, elements: int = 20
) -> dict[str, Any]:
    """A straight cantilever along x (um), clamped at ``a``, free at ``tip``."""
    return {
        "units": {"length": "um"},
        "material": dict(SILICON),
        "thickness": f"{thickness} um",
        "nodes": {"a": [0, 0], "tip": [length, 0]},
        "anchors": ["a"],
        "beams": [{"from": "a", "to": "tip", "width": width, "elements": elements}],
    }
