"""Agent files: the YAML format, its validation and the bundled default agent.

An agent file states every dimensional value with its unit (parsed by pint); a bare number
is accepted only where the value is dimensionless. The format (see
``premo/data/agents/default.yaml`` for a complete, commented example)::

    name: str
    thickness: length                 # structural layer thickness H
    ambient: temperature              # substrate temperature T_inf
    max_temperature: temperature      # warn when any section gets hotter
    material:                         # thesis table 7.5
      density, specific_heat, conductivity, youngs_modulus, thermal_expansion,
      reflectivity, absorption, gold_reflectivity, air_conductivity
    sections:                         # lumped control volumes (thesis fig. 7.28)
      - name: str
        group: body | beams | foot    # mass split of fig. 7.29 (beams go half to each mass)
        side: left | right | center
        length, width: length         # in-plane size of one member
        count: int                    # identical members in parallel (e.g. beams), default 1
        air_gap: length               # film thickness to the substrate
        h_scale: number               # multiplies the heat-transfer coefficient, default 1
        gold_fraction: number         # gold-coated share of the top face, default 0
    links: [[a, b], ...]              # conduction through silicon between neighbours
    air_links:                        # optional: conduction across in-plane air gaps
      - {between: [a, b], gap: length, facing_length: length}
    actuators: {left: section, right: section, initial_angle: angle}
    contacts:
      dimple: {static_friction, dynamic_friction, adhesion: force}   # the single dimple
      foot:   {static_friction, dynamic_friction, adhesion: force}   # each of the two feet
      tilt_rest, tilt_contracted: angle
    body: {track: length, leg_length: length, shuttle_width: length}
    laser: {irradiance: power/area, frequency: frequency | period: time, duty: number}
    model:                            # optional: readings of the thesis model (defaults first)
      conduction: half-sections | eq7.8
      heat_transfer: multiplier | gap
      rotation: kinematic | eq7.21
    material.absorptance: number      # optional, replaces (1 - R)(1 - exp(-alpha H)) of eq. 7.4

Every error names the file and the field, e.g. ``agent.yaml: sections[2].air_gap: ...``.
Files are read by :mod:`premo.yamlfile`, as model files are: a duplicate key or malformed YAML
is reported with its line and column, and a key the format does not know is an error that
suggests the closest known key (a misspelled optional key would otherwise leave its default
in place without a word).
"""

from __future__ import annotations

import copy
import importlib.resources
from pathlib import Path
from typing import Any

from premo.errors import ModelError
from premo.microagent.agentmodel import (
    GROUPS,
    READINGS,
    SIDES,
    AgentModel,
    AirLink,
    ContactSpec,
    Drive,
    Material,
    Readings,
    Section,
)
from premo.units import parse_quantity
from premo.yamlfile import check_keys, parse_yaml, read_text

__all__ = [
    "GROUPS",
    "KEYS",
    "SIDES",
    "AgentModel",
    "AirLink",
    "ContactSpec",
    "Drive",
    "Material",
    "Section",
    "agent_from_dict",
    "load_agent",
]

#: the keys of every mapping of the format, by field path (``sections[]``: each section)
KEYS: dict[str, tuple[str, ...]] = {
    "": (
        *("name", "thickness", "ambient", "max_temperature", "material", "sections"),
        *("links", "air_links", "actuators", "contacts", "body", "laser", "model"),
    ),
    "material": (
        *("density", "specific_heat", "conductivity", "youngs_modulus", "thermal_expansion"),
        *("reflectivity", "absorption", "gold_reflectivity", "air_conductivity"),
        "absorptance",
    ),
    "sections[]": (
        *("name", "group", "side", "length", "width", "count", "air_gap", "h_scale"),
        "gold_fraction",
    ),
    "air_links[]": ("between", "gap", "facing_length"),
    "actuators": ("left", "right", "initial_angle"),
    "contacts": ("dimple", "foot", "tilt_rest", "tilt_contracted"),
    "contact": ("static_friction", "dynamic_friction", "adhesion"),
    "body": ("track", "leg_length", "shuttle_width"),
    "laser": ("irradiance", "frequency", "period", "duty"),
    "model": tuple(READINGS),
}


class _Reader:
    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field: str, expected: str) -> ModelError:
        return ModelError(self.source, field, expected)

    def mapping(self, data: Any, field: str, keys: str) -> dict[str, Any]:
        """``data`` as a mapping whose keys are all among ``KEYS[keys]``."""
        if not isinstance(data, dict):
            raise self.fail(field, f"expected a mapping, got {type(data).__name__}")
        check_keys(data, KEYS[keys], self.source, "" if field == "(top level)" else field)
        return data

    def get(self, data: dict[str, Any], key: str, field: str) -> Any:
        if key not in data:
            raise self.fail(f"{field}.{key}" if field else key, "missing required field")
        return data[key]

    def quantity(
        self,
        data: dict[str, Any],
        key: str,
        unit: str,
        field: str,
        default: float | None = None,
        positive: bool = True,
        bounds: tuple[float, float] | None = None,
    ) -> float:
        path = f"{field}.{key}" if field else key
        if key not in data:
            if default is None:
                raise self.fail(path, "missing required field")
            return default
        value = parse_quantity(data[key], unit, self.source, path)
        if positive and not value > 0:
            raise self.fail(path, f"expected a positive value, got {data[key]!r}")
        if bounds is not None and not bounds[0] <= value <= bounds[1]:
            raise self.fail(
                path, f"expected a value in [{bounds[0]}, {bounds[1]}], got {data[key]!r}"
            )
        return value

    def string(
        self, data: dict[str, Any], key: str, field: str, choices: tuple[str, ...] | None = None
    ) -> str:
        value = self.get(data, key, field)
        path = f"{field}.{key}" if field else key
        if not isinstance(value, str):
            raise self.fail(path, "expected a string")
        if choices is not None and value not in choices:
            raise self.fail(path, f"expected one of {', '.join(choices)}, got {value!r}")
        return value


def _material(r: _Reader, data: Any) -> Material:
    m = r.mapping(data, "material", "material")
    return Material(
        density=r.quantity(m, "density", "kg/m^3", "material"),
        specific_heat=r.quantity(m, "specific_heat", "J/(kg*K)", "material"),
        conductivity=r.quantity(m, "conductivity", "W/(m*K)", "material"),
        youngs_modulus=r.quantity(m, "youngs_modulus", "Pa", "material"),
        thermal_expansion=r.quantity(m, "thermal_expansion", "1/K", "material"),
        reflectivity=r.quantity(
            m, "reflectivity", "", "material", positive=False, bounds=(0.0, 1.0)
        ),
        absorption=r.quantity(m, "absorption", "1/m", "material"),
        gold_reflectivity=r.quantity(
            m, "gold_reflectivity", "", "material", positive=False, bounds=(0.0, 1.0)
        ),
        air_conductivity=r.quantity(m, "air_conductivity", "W/(m*K)", "material"),
        absorptance=(
            r.quantity(m, "absorptance", "", "material", bounds=(0.0, 1.0))
            if "absorptance" in m
            else None
        ),
    )


def _readings(r: _Reader, data: Any) -> Readings:
    """The ``model:`` section: one choice per reading, the first (today's) by default."""
    if data is None:
        return Readings()
    d = r.mapping(data, "model", "model")
    chosen = {k: r.string(d, k, "model", choices) for k, choices in READINGS.items() if k in d}
    return Readings(**chosen)


def _sections(r: _Reader, raw_sections: Any) -> list[Section]:
    if not isinstance(raw_sections, list) or not raw_sections:
        raise r.fail("sections", "expected a non-empty list of sections")
    sections: list[Section] = []
    seen: set[str] = set()
    for i, raw in enumerate(raw_sections):
        f = f"sections[{i}]"
        d = r.mapping(raw, f, "sections[]")
        sname = r.string(d, "name", f)
        if sname in seen:
            raise r.fail(f"{f}.name", f"section names must be unique; {sname!r} repeats")
        seen.add(sname)
        count = d.get("count", 1)
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise r.fail(f"{f}.count", f"expected a positive integer, got {count!r}")
        sections.append(
            Section(
                name=sname,
                group=r.string(d, "group", f, GROUPS),
                side=r.string(d, "side", f, SIDES),
                length=r.quantity(d, "length", "m", f),
                width=r.quantity(d, "width", "m", f),
                count=count,
                air_gap=r.quantity(d, "air_gap", "m", f),
                h_scale=r.quantity(d, "h_scale", "", f, default=1.0),
                gold_fraction=r.quantity(
                    d, "gold_fraction", "", f, default=0.0, positive=False, bounds=(0.0, 1.0)
                ),
            )
        )
    return sections


def _links(r: _Reader, raw_links: Any, seen: set[str]) -> list[tuple[str, str]]:
    if not isinstance(raw_links, list):
        raise r.fail("links", "expected a list of [section, section] pairs")
    links: list[tuple[str, str]] = []
    for i, pair in enumerate(raw_links):
        if (
            not isinstance(pair, list)
            or len(pair) != 2
            or not all(isinstance(p, str) for p in pair)
        ):
            raise r.fail(f"links[{i}]", "expected a pair [section, section]")
        for p in pair:
            if p not in seen:
                raise r.fail(f"links[{i}]", f"unknown section {p!r}")
        if pair[0] == pair[1]:
            raise r.fail(f"links[{i}]", "a section cannot link to itself")
        links.append((pair[0], pair[1]))
    return links


def _air_links(r: _Reader, raw_air: Any, seen: set[str]) -> list[AirLink]:
    if not isinstance(raw_air, list):
        raise r.fail("air_links", "expected a list of {between, gap, facing_length} entries")
    air_links: list[AirLink] = []
    for i, raw in enumerate(raw_air):
        f = f"air_links[{i}]"
        d = r.mapping(raw, f, "air_links[]")
        pair = r.get(d, "between", f)
        if (
            not isinstance(pair, list)
            or len(pair) != 2
            or not all(isinstance(p, str) and p in seen for p in pair)
            or pair[0] == pair[1]
        ):
            raise r.fail(f"{f}.between", f"expected two different known sections, got {pair!r}")
        air_links.append(
            AirLink(
                pair[0],
                pair[1],
                r.quantity(d, "gap", "m", f),
                r.quantity(d, "facing_length", "m", f),
            )
        )
    return air_links


def _actuators(r: _Reader, data: Any, sections: list[Section]) -> tuple[str, str, float]:
    """The left and right actuator sections and the initial chevron angle."""
    a = r.mapping(data, "actuators", "actuators")
    groups = {s.name: s.group for s in sections}
    act = {}
    for key in ("left", "right"):
        sname = r.string(a, key, "actuators")
        if sname not in groups:
            raise r.fail(f"actuators.{key}", f"unknown section {sname!r}")
        if groups[sname] != "beams":
            raise r.fail(f"actuators.{key}", f"section {sname!r} must be in group 'beams'")
        act[key] = sname
    angle = r.quantity(a, "initial_angle", "rad", "actuators", bounds=(0.0, 1.5))
    return act["left"], act["right"], angle


def _contact(r: _Reader, data: Any, field: str) -> ContactSpec:
    d = r.mapping(data, field, "contact")
    mus = r.quantity(d, "static_friction", "", field, positive=False, bounds=(0.0, 2.0))
    mud = r.quantity(d, "dynamic_friction", "", field, positive=False, bounds=(0.0, mus))
    adh = r.quantity(d, "adhesion", "N", field, default=0.0, positive=False)
    if adh < 0:
        raise r.fail(f"{field}.adhesion", "expected a non-negative force")
    return ContactSpec(mus, mud, adh)


def _contacts(r: _Reader, data: Any) -> dict[str, Any]:
    """The dimple and foot contacts and the tilts, as keywords of :class:`AgentModel`."""
    c = r.mapping(data, "contacts", "contacts")
    dimple = _contact(r, r.get(c, "dimple", "contacts"), "contacts.dimple")
    foot = _contact(r, r.get(c, "foot", "contacts"), "contacts.foot")
    tilt0 = r.quantity(c, "tilt_rest", "rad", "contacts", positive=False, bounds=(0.0, 0.5))
    tilt1 = r.quantity(
        c, "tilt_contracted", "rad", "contacts", default=tilt0, positive=False, bounds=(0.0, 0.5)
    )
    return {"dimple": dimple, "foot": foot, "tilt_rest": tilt0, "tilt_contracted": tilt1}


def _drive(r: _Reader, data: Any) -> Drive:
    lz = r.mapping(data, "laser", "laser")
    if ("frequency" in lz) == ("period" in lz):
        raise r.fail("laser", "expected exactly one of 'frequency' and 'period'")
    freq = (
        r.quantity(lz, "frequency", "Hz", "laser")
        if "frequency" in lz
        else 1.0 / r.quantity(lz, "period", "s", "laser")
    )
    return Drive(
        irradiance=r.quantity(lz, "irradiance", "W/m^2", "laser"),
        frequency=freq,
        duty=r.quantity(lz, "duty", "", "laser", bounds=(1e-6, 1 - 1e-6)),
    )


def agent_from_dict(data: Any, source: str = "<dict>") -> AgentModel:
    """Validate an agent description (the parsed YAML) and resolve its units.

    Fields are checked in the order of the format, so that the first error reported is the
    first one in the file's layout.

    Raises
    ------
    premo.errors.ModelError
        Naming ``source``, the field and what was expected.
    """
    r = _Reader(source)
    top = r.mapping(data, "(top level)", "")
    name = r.string(top, "name", "") if "name" in top else Path(source).stem
    thickness = r.quantity(top, "thickness", "m", "")
    ambient = r.quantity(top, "ambient", "K", "")
    max_t = r.quantity(top, "max_temperature", "K", "", default=1000.0)
    if max_t <= ambient:
        raise r.fail("max_temperature", "expected a temperature above the ambient")
    material = _material(r, r.get(top, "material", ""))
    sections = _sections(r, r.get(top, "sections", ""))
    seen = {s.name for s in sections}
    links = _links(r, top.get("links", []), seen)
    air_links = _air_links(r, top.get("air_links", []), seen)
    left, right, angle = _actuators(r, r.get(top, "actuators", ""), sections)
    contacts = _contacts(r, r.get(top, "contacts", ""))
    b = r.mapping(r.get(top, "body", ""), "body", "body")
    drive = _drive(r, r.get(top, "laser", ""))
    return AgentModel(
        name=name,
        source=source,
        thickness=thickness,
        ambient=ambient,
        max_temperature=max_t,
        material=material,
        sections=tuple(sections),
        links=tuple(links),
        air_links=tuple(air_links),
        actuator_left=left,
        actuator_right=right,
        initial_angle=angle,
        **contacts,
        track=r.quantity(b, "track", "m", "body"),
        leg_length=r.quantity(b, "leg_length", "m", "body"),
        shuttle_width=r.quantity(b, "shuttle_width", "m", "body"),
        drive=drive,
        readings=_readings(r, top.get("model")),
    )


def load_agent(path: str | Path | None = None) -> AgentModel:
    """Read and validate an agent file; ``None`` loads the bundled default agent.

    Raises
    ------
    premo.errors.ModelError
        One line naming the file and the field (or the line and column of a YAML error).
    """
    if path is None:
        ref = importlib.resources.files("premo") / "data" / "agents" / "default.yaml"
        text, source = ref.read_text(encoding="utf-8"), "default.yaml (bundled)"
    else:
        source = str(path)
        text = read_text(path, source, "agent file")
    return agent_from_dict(copy.deepcopy(parse_yaml(text, source)), source)
