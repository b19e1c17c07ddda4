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

Every error names the file and the field, e.g. ``agent.yaml: sections[2].air_gap: ...``.
Files are read by :mod:`premo.yamlfile`, as model files are: a duplicate key or malformed YAML
is reported with its line and column, and a key the format does not know is an error that
suggests the closest known key (a misspelled optional key would otherwise leave its default
in place without a word).
"""

from __future__ import annotations

import copy
import importlib.resources
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from premo.errors import ModelError
from premo.units import parse_quantity
from premo.yamlfile import check_keys, parse_yaml, read_text

GROUPS = ("body", "beams", "foot")
SIDES = ("left", "right", "center")

#: the keys of every mapping of the format, by field path (``sections[]``: each section)
KEYS: dict[str, tuple[str, ...]] = {
    "": (
        *("name", "thickness", "ambient", "max_temperature", "material", "sections"),
        *("links", "air_links", "actuators", "contacts", "body", "laser"),
    ),
    "material": (
        *("density", "specific_heat", "conductivity", "youngs_modulus", "thermal_expansion"),
        *("reflectivity", "absorption", "gold_reflectivity", "air_conductivity"),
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
}


@dataclass(frozen=True)
class Material:
    """Material constants, SI (thesis table 7.5)."""

    density: float
    specific_heat: float
    conductivity: float
    youngs_modulus: float
    thermal_expansion: float
    reflectivity: float
    absorption: float
    gold_reflectivity: float
    air_conductivity: float


@dataclass(frozen=True)
class Section:
    """One lumped control volume; lengths in m."""

    name: str
    group: str
    side: str
    length: float
    width: float
    count: int
    air_gap: float
    h_scale: float = 1.0
    gold_fraction: float = 0.0


@dataclass(frozen=True)
class AirLink:
    """Conduction across an in-plane air gap between two sections (m)."""

    a: str
    b: str
    gap: float
    facing_length: float


@dataclass(frozen=True)
class ContactSpec:
    """Friction coefficients and adhesion force (N) of a contact."""

    static_friction: float
    dynamic_friction: float
    adhesion: float


@dataclass(frozen=True)
class Drive:
    """Laser drive: irradiance (W/m^2), pulse frequency (Hz), duty cycle in (0, 1)."""

    irradiance: float
    frequency: float
    duty: float

    @property
    def period(self) -> float:
        """Pulse period, s."""
        return 1.0 / self.frequency


@dataclass(frozen=True)
class AgentModel:
    """A validated agent file, all values SI."""

    name: str
    source: str
    thickness: float
    ambient: float
    max_temperature: float
    material: Material
    sections: tuple[Section, ...]
    links: tuple[tuple[str, str], ...]
    air_links: tuple[AirLink, ...]
    actuator_left: str
    actuator_right: str
    initial_angle: float
    dimple: ContactSpec
    foot: ContactSpec
    tilt_rest: float
    tilt_contracted: float
    track: float
    leg_length: float
    shuttle_width: float
    drive: Drive

    def section(self, name: str) -> Section:
        """The section called ``name``."""
        for s in self.sections:
            if s.name == name:
                return s
        raise KeyError(name)

    def index(self, name: str) -> int:
        """Position of section ``name`` in :attr:`sections`."""
        return [s.name for s in self.sections].index(name)

    def mirror_pairs(self) -> dict[str, str] | None:
        """The left-right mirror map of section names, or ``None`` if the agent is not symmetric.

        Mirror-symmetric means: every left section has a right twin of the same group (paired
        by group, or by the ``_L``/``_R`` name when a group has several) with identical
        dimensions, air gap, ``h_scale`` and gold, the links map onto themselves, and the
        actuators swap.
        """
        lefts = [s for s in self.sections if s.side == "left"]
        rights = [s for s in self.sections if s.side == "right"]
        if len(lefts) != len(rights):
            return None
        pairs: dict[str, str] = {s.name: s.name for s in self.sections if s.side == "center"}
        for s in lefts:
            twins = [r for r in rights if r.group == s.group]
            if len(twins) > 1:
                twins = [r for r in twins if r.name == s.name[:-1] + "R" and s.name.endswith("L")]
            if len(twins) != 1:
                return None
            twin = twins[0]
            if replace(twin, name=s.name, side=s.side) != s:
                return None
            pairs[s.name], pairs[twin.name] = twin.name, s.name
        links = {frozenset(link) for link in self.links}
        if {frozenset(pairs[a] for a in link) for link in links} != links:
            return None
        air = {(frozenset((x.a, x.b)), x.gap, x.facing_length) for x in self.air_links}
        if {(frozenset(pairs[n] for n in k), g, f) for k, g, f in air} != air:
            return None
        if pairs.get(self.actuator_left) != self.actuator_right:
            return None
        return pairs

    def symmetric(self) -> AgentModel:
        """The symmetric design: unit ``h_scale``, no gold, right air gaps equal to the left.

        Each right-side section takes the air gap of the left-side section of its group.
        """
        left = {s.group: s for s in self.sections if s.side == "left"}
        out = []
        for s in self.sections:
            gap = left[s.group].air_gap if s.side == "right" and s.group in left else s.air_gap
            out.append(replace(s, h_scale=1.0, gold_fraction=0.0, air_gap=gap))
        return replace(self, sections=tuple(out), name=f"{self.name} (symmetric)")

    def with_drive(
        self,
        irradiance: float | None = None,
        frequency: float | None = None,
        duty: float | None = None,
    ) -> AgentModel:
        """A copy with some drive values replaced (SI)."""
        d = self.drive
        return replace(
            self,
            drive=Drive(
                irradiance=d.irradiance if irradiance is None else irradiance,
                frequency=d.frequency if frequency is None else frequency,
                duty=d.duty if duty is None else duty,
            ),
        )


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


def _contact(r: _Reader, data: Any, field: str) -> ContactSpec:
    d = r.mapping(data, field, "contact")
    mus = r.quantity(d, "static_friction", "", field, positive=False, bounds=(0.0, 2.0))
    mud = r.quantity(d, "dynamic_friction", "", field, positive=False, bounds=(0.0, mus))
    adh = r.quantity(d, "adhesion", "N", field, default=0.0, positive=False)
    if adh < 0:
        raise r.fail(f"{field}.adhesion", "expected a non-negative force")
    return ContactSpec(mus, mud, adh)


def agent_from_dict(data: Any, source: str = "<dict>") -> AgentModel:
    """Validate an agent description (the parsed YAML) and resolve its units.

    Raises
    ------
    premo.errors.ModelError
        Naming ``source``, the field and what was expected.
    """
    r = _Reader(source)
    top = r.mapping(data, "(top level)", "")
    name = str(top.get("name", Path(source).stem))
    thickness = r.quantity(top, "thickness", "m", "")
    ambient = r.quantity(top, "ambient", "K", "")
    max_t = r.quantity(top, "max_temperature", "K", "", default=1000.0)
    if max_t <= ambient:
        raise r.fail("max_temperature", "expected a temperature above the ambient")

    m = r.mapping(r.get(top, "material", ""), "material", "material")
    material = Material(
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
    )

    raw_sections = r.get(top, "sections", "")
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

    raw_links = top.get("links", [])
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

    raw_air = top.get("air_links", [])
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

    a = r.mapping(r.get(top, "actuators", ""), "actuators", "actuators")
    act = {}
    for key in ("left", "right"):
        sname = r.string(a, key, "actuators")
        if sname not in seen:
            raise r.fail(f"actuators.{key}", f"unknown section {sname!r}")
        if next(s for s in sections if s.name == sname).group != "beams":
            raise r.fail(f"actuators.{key}", f"section {sname!r} must be in group 'beams'")
        act[key] = sname
    angle = r.quantity(a, "initial_angle", "rad", "actuators", bounds=(0.0, 1.5))

    c = r.mapping(r.get(top, "contacts", ""), "contacts", "contacts")
    dimple = _contact(r, r.get(c, "dimple", "contacts"), "contacts.dimple")
    foot = _contact(r, r.get(c, "foot", "contacts"), "contacts.foot")
    tilt0 = r.quantity(c, "tilt_rest", "rad", "contacts", positive=False, bounds=(0.0, 0.5))
    tilt1 = r.quantity(
        c, "tilt_contracted", "rad", "contacts", default=tilt0, positive=False, bounds=(0.0, 0.5)
    )

    b = r.mapping(r.get(top, "body", ""), "body", "body")
    lz = r.mapping(r.get(top, "laser", ""), "laser", "laser")
    if ("frequency" in lz) == ("period" in lz):
        raise r.fail("laser", "expected exactly one of 'frequency' and 'period'")
    freq = (
        r.quantity(lz, "frequency", "Hz", "laser")
        if "frequency" in lz
        else 1.0 / r.quantity(lz, "period", "s", "laser")
    )
    drive = Drive(
        irradiance=r.quantity(lz, "irradiance", "W/m^2", "laser"),
        frequency=freq,
        duty=r.quantity(lz, "duty", "", "laser", bounds=(1e-6, 1 - 1e-6)),
    )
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
        actuator_left=act["left"],
        actuator_right=act["right"],
        initial_angle=angle,
        dimple=dimple,
        foot=foot,
        tilt_rest=tilt0,
        tilt_contracted=tilt1,
        track=r.quantity(b, "track", "m", "body"),
        leg_length=r.quantity(b, "leg_length", "m", "body"),
        shuttle_width=r.quantity(b, "shuttle_width", "m", "body"),
        drive=drive,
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
