"""What an agent file describes, as validated values: the :class:`AgentModel` and its parts.

All values are SI. :func:`premo.microagent.agentfile.load_agent` reads a file into these;
the rest of :mod:`premo.microagent` computes with them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

GROUPS = ("body", "beams", "foot")
SIDES = ("left", "right", "center")
#: the readings of the thesis's model that an agent file may choose (``model:``), default first
READINGS = {
    "conduction": ("half-sections", "eq7.8"),
    "heat_transfer": ("multiplier", "gap"),
    "rotation": ("kinematic", "eq7.21"),
}

__all__ = [
    "GROUPS",
    "READINGS",
    "SIDES",
    "AgentModel",
    "AirLink",
    "ContactSpec",
    "Drive",
    "Material",
    "Readings",
    "Section",
]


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
    #: opt-in absorbed share of the irradiance on bare silicon, replacing eq. 7.4's
    #: ``(1 - R)(1 - exp(-alpha H))`` (an opaque film, a reflective substrate); None: eq. 7.4
    absorptance: float | None = None


@dataclass(frozen=True)
class Readings:
    """Which reading of the thesis's model an agent uses (the ``model:`` section).

    Attributes
    ----------
    conduction : {"half-sections", "eq7.8"}
        Conduction between linked sections: two half-sections in series, or eq. 7.8 as
        written, ``k A_j / dx_j`` with the contact area ``A_j = H min(N_a W_a, N_b W_b)`` and
        the mean (centre-to-centre) distance ``dx_j = (L_a + L_b) / 2``.
    heat_transfer : {"multiplier", "gap"}
        What ``h_scale`` changes: it multiplies the substrate conductance, or it changes ``h =
        k_air / dz`` through the gap (``dz / h_scale``), with the shape factor of eq. 7.7
        recomputed for that gap.
    rotation : {"kinematic", "eq7.21"}
        The heading: ``(v_R - v_L) / track`` of the two walkers, or eq. 7.21 integrated, the
        drive torque against the friction moment of the three contacts.
    """

    conduction: str = "half-sections"
    heat_transfer: str = "multiplier"
    rotation: str = "kinematic"

    def __post_init__(self) -> None:
        for key, choices in READINGS.items():
            if getattr(self, key) not in choices:
                raise ValueError(f"{key} must be one of {', '.join(choices)}")

    def label(self) -> str:
        """A short text, e.g. ``conduction half-sections, heat transfer multiplier, ...``."""
        return ", ".join(f"{k.replace('_', ' ')} {getattr(self, k)}" for k in READINGS)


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
    readings: Readings = Readings()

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
        """The symmetric design: unit ``h_scale``, no gold, the right side the left's mirror.

        Each right-side section takes the air gap, length, width and count of the left-side
        section of its group (for an agent whose sides differ only in gaps, ``h_scale`` and
        gold, as the thesis's, only the gaps change).
        """
        left = {s.group: s for s in self.sections if s.side == "left"}
        out = []
        for s in self.sections:
            if s.side == "right" and s.group in left:
                t = left[s.group]
                s = replace(s, air_gap=t.air_gap, length=t.length, width=t.width, count=t.count)
            out.append(replace(s, h_scale=1.0, gold_fraction=0.0))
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
