"""Netlists of the thesis's two actuators from their table parameters (thesis tables 7.1-7.3,
appendix A).

Both are written with named ``parameters:`` and node coordinates as expressions over them,
so that ``premo actuator sweep`` can vary any table parameter.

**Pseudo bimorph** (hot/cold arm, SUGAR netlist of table A.2). The thin (hot) arm runs from
its anchor at the origin to the tip; the cold arm is a narrow short flexure then the thick
arm, its lower edge ``w_gap`` above the hot arm; a bridge joins the two at the tip. The thick
arm is ``l_thick`` long and the short beam ``l_short``: table 7.3 gives ``l_leg = 260``,
``l_short = 100`` and ``l_thick = 140`` (um), which leaves 20 um (``w_anchor``), read here as
the cold anchor standing that far in from the hot one (SUGAR's netlist took the thick arm as
``l_leg - l_short``). Temperatures as in SUGAR: ``T_high`` on the thin arm and bridge,
``T_low = T_high / 4`` on the cold arm. The anchor stubs of SUGAR (``pre_arm``, beams inside
the anchor pads) are left out: the frame is clamped at the pad edges.

**Chevron** (bent beam, table A.4): ``beams`` pairs of beams of length ``l_beam``, width
``w_beam``, pre-bent by ``angle``, stacked ``w_beam + w_gap`` apart and joined at their
apexes by a shuttle ``w_center`` wide; every beam at ``T``. The output node ``apex`` is the
first pair's apex.

With a laser power the beams' temperatures come from the heat model instead: a spot at the
middle of the hot arm (bimorph) or on the shuttle (chevron), over an air gap.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import yaml

__all__ = ["MATERIAL", "BimorphSpec", "ChevronSpec", "bimorph", "chevron", "serpentine", "to_yaml"]

#: polycrystalline silicon as in the issue's example netlist (SI quantity strings)
MATERIAL: dict[str, str | float] = {
    "E": "169 GPa",
    "nu": 0.22,
    "density": "2330 kg/m^3",
    "alpha": "2.6e-6 /K",
    "k": "130 W/m/K",
}


@dataclass(frozen=True)
class Laser:
    """A laser spot for a generated netlist (quantity strings)."""

    power: str
    radius: str = "3 um"
    gap: str = "2 um"


@dataclass(frozen=True, kw_only=True)
class _Layer:
    """What every generated design shares: anchors, the structural layer, the mesh, the
    optional laser drive and the material."""

    w_anchor: str = "20"
    thickness: str = "2 um"
    elements: int = 8
    laser: Laser | None = None
    material: dict[str, str | float] = field(default_factory=lambda: dict(MATERIAL))


@dataclass(frozen=True, kw_only=True)
class BimorphSpec(_Layer):
    """Table 7.3 parameters of the bimorph (lengths in um unless a unit is given)."""

    l_short: str = "100"
    l_thick: str = "140"
    w_thick: str = "11"
    l_leg: str = "260"
    w_thin: str = "4"
    w_gap: str = "2"
    w_short: str = "4"
    T_high: str = "600 K"
    T_low: str = "T_high/4"


@dataclass(frozen=True, kw_only=True)
class ChevronSpec(_Layer):
    """Table 7.3 / A.4 parameters of the chevron (lengths in um unless a unit is given)."""

    beams: int = 1
    angle: str = "1 deg"
    l_beam: str = "140"
    w_beam: str = "2.5"
    w_gap: str = "2.5"
    w_center: str = "5"
    T: str = "600 K"


def _number(text: str) -> Any:
    """A bare number as a number (the YAML reads cleaner), anything else as written."""
    try:
        value = float(text)
    except ValueError:
        return text
    return (
        int(value) if value.is_integer() and "." not in text and "e" not in text.lower() else value
    )


def _heat(laser: Laser, at: list[Any]) -> dict[str, Any]:
    return {
        "gap": laser.gap,
        "sources": [{"laser": {"at": at, "power": laser.power, "radius": laser.radius}}],
    }


def bimorph(spec: BimorphSpec | None = None) -> dict[str, Any]:
    """The netlist document of a pseudo bimorph leg (see the module text)."""
    s = spec or BimorphSpec()
    hot = None if s.laser else "T_high"
    cold = None if s.laser else "T_low"
    params: dict[str, Any] = {
        k: _number(getattr(s, k))
        for k in (
            "w_anchor",
            "l_leg",
            "l_short",
            "l_thick",
            "w_thick",
            "w_thin",
            "w_gap",
            "w_short",
        )
    }
    if not s.laser:
        params.update(T_high=s.T_high, T_low=s.T_low)
    y_cold = "w_gap + w_thin/2 + w_short/2"
    y_thick = "w_thick/2 + w_gap + w_thin/2"
    x0 = "l_leg - l_short - l_thick"
    beams = [
        ("hot_anchor", "tip", "w_thin", hot, "thin"),
        ("tip", "bend", "w_thin", hot, "bridge"),
        ("bend", "elbow", "w_thick", cold, "thick"),
        ("elbow", "knee", "w_thick", cold, "thick"),
        ("knee", "cold_anchor", "w_short", cold, "short"),
    ]
    doc: dict[str, Any] = {
        "name": "pseudo bimorph leg, thesis table 7.3",
        "units": {"length": "um"},
        "material": dict(s.material),
        "thickness": s.thickness,
        "elements": s.elements,
        "parameters": params,
        "nodes": {
            "hot_anchor": [0, 0],
            "tip": ["l_leg", 0],
            "bend": ["l_leg", y_thick],
            "elbow": [f"{x0} + l_short", y_thick],
            "knee": [f"{x0} + l_short", y_cold],
            "cold_anchor": [x0, y_cold],
        },
        "anchors": ["hot_anchor", "cold_anchor"],
        "beams": [_beam(a, b, w, t, n) for a, b, w, t, n in beams],
    }
    if s.laser:
        doc["heat"] = _heat(s.laser, ["l_leg/2", 0])
    return doc


def chevron(spec: ChevronSpec | None = None) -> dict[str, Any]:
    """The netlist document of a chevron actuator (see the module text)."""
    s = spec or ChevronSpec()
    t = None if s.laser else "T"
    params: dict[str, Any] = {
        "L": _number(s.l_beam),
        "angle": s.angle,
        "w_beam": _number(s.w_beam),
        "w_gap": _number(s.w_gap),
        "w_center": _number(s.w_center),
        "w_anchor": _number(s.w_anchor),
    }
    if not s.laser:
        params["T"] = s.T
    nodes: dict[str, Any] = {}
    beams: list[dict[str, Any]] = []
    apexes = []
    for i in range(s.beams):
        y = "0" if i == 0 else f"{i}*(w_beam + w_gap)"
        left, right = (f"left{i + 1}", f"right{i + 1}")
        apex = "apex" if i == 0 else f"apex{i + 1}"
        nodes[left] = [0, _number(y)]
        nodes[apex] = ["L*cos(angle)", f"{y} + L*sin(angle)" if i else "L*sin(angle)"]
        nodes[right] = ["2*L*cos(angle)", _number(y)]
        beams.append(_beam(left, apex, "w_beam", t, "beam"))
        beams.append(_beam(apex, right, "w_beam", t, "beam"))
        apexes.append(apex)
    for a, b in itertools.pairwise(apexes):
        beams.append(_beam(a, b, "w_center", t, "shuttle", elements=2))
    doc: dict[str, Any] = {
        "name": f"chevron actuator, {s.beams} beam pair{'s' if s.beams > 1 else ''}, thesis "
        "table 7.3",
        "units": {"length": "um"},
        "material": dict(s.material),
        "thickness": s.thickness,
        "elements": s.elements,
        "parameters": params,
        "nodes": nodes,
        "anchors": [n for n in nodes if n.startswith(("left", "right"))],
        "beams": beams,
    }
    if s.laser:
        doc["heat"] = _heat(s.laser, ["L*cos(angle)", "L*sin(angle)"])
    return doc


def _beam(a: str, b: str, width: str, rise: str | None, name: str, elements: int | None = None):
    beam: dict[str, Any] = {"from": a, "to": b, "width": width}
    if elements is not None:
        beam["elements"] = elements
    if rise is not None:
        beam["temperature_rise"] = rise
    beam["name"] = name
    return beam


def to_yaml(doc: dict[str, Any], header: str = "") -> str:
    """A netlist document as YAML text, short lists and beams on one line each."""
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    for key, value in doc.items():
        flow = None if isinstance(value, dict | list) else False
        text = yaml.safe_dump({key: value}, sort_keys=False, default_flow_style=flow, width=96)
        lines.append(text.rstrip())
    return "\n".join(lines) + "\n"


def serpentine(
    turns: int = 10,
    length: float = 100.0,
    pitch: float = 10.0,
    width: float = 2.0,
    thickness: str = "2 um",
    elements: int = 41,
    link_elements: int = 10,
) -> dict[str, Any]:
    """A serpentine (meander) leg: ``turns`` parallel runs of ``length`` um joined by links
    ``pitch`` um long, clamped at its first end, free at its last (node ``foot``).

    The thesis's vibration-driven leg (7.7.1) is drawn only in a figure, without dimensions;
    this is a stand-in of the same kind for modal analysis. With the defaults it has
    ``turns * elements + (turns - 1) * link_elements`` elements (410 + 90 = 500).
    """
    nodes: dict[str, Any] = {}
    beams: list[dict[str, Any]] = []
    for i in range(turns):
        x0, x1 = (0, "length") if i % 2 == 0 else ("length", 0)
        start, end = f"s{i}", ("foot" if i == turns - 1 else f"e{i}")
        nodes[start] = [x0, f"{i}*pitch"]
        nodes[end] = [x1, f"{i}*pitch"]
        beams.append({"from": start, "to": end, "width": "width", "elements": elements})
        if i:
            link = {"from": f"e{i - 1}", "to": start, "width": "width"}
            beams.append({**link, "elements": link_elements})
    return {
        "name": f"serpentine leg, {turns} runs",
        "units": {"length": "um"},
        "material": dict(MATERIAL),
        "thickness": thickness,
        "parameters": {"length": length, "pitch": pitch, "width": width},
        "nodes": nodes,
        "anchors": ["s0"],
        "beams": beams,
    }
