"""Building an agent's parts from its model file: the RC network and the two walkers.

The thermal network (thesis eqs. 7.2, 7.6-7.9) and the mass split of fig. 7.29 are read off
an :class:`~premo.microagent.agentfile.AgentModel`; :class:`premo.microagent.agent.Agent`
holds the result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from premo.microagent.agentmodel import AgentModel
from premo.microagent.chevron import Chevron
from premo.microagent.contact import Contact
from premo.microagent.optics import absorbed_fraction, check_biot
from premo.microagent.thermal import ThermalNetwork, lin_chiao_shape_factor
from premo.microagent.walker import Walker

FloatArray = NDArray[np.float64]
#: the two walkers of an agent, in the order of every per-side array
SIDE_NAMES = ("left", "right")

__all__ = [
    "SIDE_NAMES",
    "NetworkInputs",
    "NetworkParts",
    "build_network",
    "build_walkers",
    "network_parts",
    "section_masses",
]


def section_masses(model: AgentModel) -> FloatArray:
    """Mass of every section, kg, shape (n,)."""
    rho, h = model.material.density, model.thickness
    return np.array([rho * s.count * s.length * s.width * h for s in model.sections])


@dataclass(frozen=True)
class NetworkInputs:
    """What the RC network depends on, per section (shape (n,)) and for the laser.

    The arrays are float arrays or :class:`premo.interval.Interval` arrays: the network is
    assembled by the same code in both cases (guaranteed bounds over a tolerance box in
    :mod:`premo.microagent.robustness_swing`).
    """

    length: Any
    width: Any
    air_gap: Any
    h_scale: Any
    gold_fraction: Any
    absorptance: Any  # absorbed share of the irradiance on bare silicon
    irradiance: Any  # W/m^2

    @classmethod
    def of(cls, model: AgentModel, irradiance: float | None = None) -> NetworkInputs:
        """The inputs of ``model`` as float arrays (``irradiance`` default: the file's)."""

        def col(name: str) -> FloatArray:
            return np.array([float(getattr(s, name)) for s in model.sections])

        mat = model.material
        share = mat.absorptance
        if share is None:
            share = (1.0 - mat.reflectivity) * float(
                absorbed_fraction(model.thickness, mat.absorption)
            )
        return cls(
            length=col("length"),
            width=col("width"),
            air_gap=col("air_gap"),
            h_scale=col("h_scale"),
            gold_fraction=col("gold_fraction"),
            absorptance=share,
            irradiance=model.drive.irradiance if irradiance is None else irradiance,
        )


@dataclass(frozen=True)
class NetworkParts:
    """The terms of the RC network, per section (float or interval arrays).

    Attributes
    ----------
    area : shape (n,)
        Top-face area ``N L W``, m^2.
    heat : float
        Heat capacity per area ``rho c H``, J/(K m^2).
    substrate : shape (n,)
        Conductance to the substrate per area, W/(K m^2).
    power : shape (n,)
        Absorbed laser power per area with the laser on, W/m^2.
    links : shape (m,)
        Conductance of each link, W/K.
    incidence : ndarray, shape (m, n)
        +1 and -1 at the two ends of each link.
    """

    area: Any
    heat: float
    substrate: Any
    power: Any
    links: Any
    incidence: FloatArray

    def matrices(self) -> tuple[Any, Any, Any]:
        """Capacities ``C`` (n,), conductances ``G`` (n, n) and powers ``p`` (n,)."""
        inc = self.incidence
        n = inc.shape[1]
        cond = (self.area * self.substrate)[:, None] * np.eye(n) + inc.T @ (
            self.links[:, None] * inc
        )
        return self.area * self.heat, cond, self.area * self.power

    def rates(self) -> tuple[Any, Any]:
        """``A = -C^-1 G`` (n, n) and ``b = C^-1 p`` (n,), the area cancelled where it can be
        (on intervals each cancelled area is one dependency fewer)."""
        inc = self.incidence
        n = inc.shape[1]
        across = inc.T @ (self.links[:, None] * inc)
        a = (
            -((self.substrate / self.heat)[:, None] * np.eye(n))
            - across / (self.area * self.heat)[:, None]
        )
        return a, self.power / self.heat


def network_parts(
    model: AgentModel, x: NetworkInputs, minimum: Callable[[Any, Any], Any] = np.minimum
) -> NetworkParts:
    """The terms of the agent's RC network (thesis eqs. 7.2-7.9).

    Capacities ``rho c V`` (eq. 7.9); substrate conductance ``k_air S A / dz`` with the
    Lin-Chiao shape factor ``S`` (eqs. 7.6-7.7), times ``h_scale`` (reading ``multiplier``) or
    with ``dz / h_scale`` in place of ``dz`` (reading ``gap``); links through silicon as two
    half-sections ``(L/2) / (k N W H)`` in series, or eq. 7.8 as written (see
    :class:`~premo.microagent.agentmodel.Readings`); air links ``k_air l H / gap``; laser
    power ``A G a`` with the absorbed share ``a`` of bare silicon, scaled on the gold share by
    ``(1 - R_gold) / (1 - R)``. ``minimum`` is the elementwise minimum of the arrays' kind.
    """
    mat, h, read = model.material, model.thickness, model.readings
    counts = np.array([float(s.count) for s in model.sections])
    gap = x.air_gap if read.heat_transfer == "multiplier" else x.air_gap / x.h_scale
    sub = lin_chiao_shape_factor(h, x.width, gap) * mat.air_conductivity / gap
    if read.heat_transfer == "multiplier":
        sub = sub * x.h_scale
    gold = (1.0 - mat.gold_reflectivity) / (1.0 - mat.reflectivity)
    power = x.absorptance * x.irradiance * (1.0 - x.gold_fraction * (1.0 - gold))
    a = np.array([model.index(p) for p, _ in model.links], dtype=int)
    b = np.array([model.index(q) for _, q in model.links], dtype=int)
    across = counts * x.width * (mat.conductivity * h)  # k N W H of each section
    if read.conduction == "half-sections":
        g_si = 1.0 / (0.5 * x.length[a] / across[a] + 0.5 * x.length[b] / across[b])
    else:
        g_si = minimum(across[a], across[b]) / (0.5 * (x.length[a] + x.length[b]))
    n, m = len(model.sections), len(model.links)
    inc = np.zeros((m + len(model.air_links), n))
    inc[np.arange(m), a] = 1.0
    inc[np.arange(m), b] = -1.0
    g_air = []
    for k, link in enumerate(model.air_links):
        inc[m + k, model.index(link.a)] = 1.0
        inc[m + k, model.index(link.b)] = -1.0
        g_air.append(mat.air_conductivity * link.facing_length * h / link.gap)
    g = g_si if not g_air else _concat(g_si, np.array(g_air))
    heat = mat.density * mat.specific_heat * h
    return NetworkParts(counts * x.length * x.width, heat, sub, power, g, inc)


def _concat(a: Any, b: FloatArray) -> Any:
    if isinstance(a, np.ndarray):
        return np.concatenate([a, b])
    from premo.interval import as_interval, concatenate

    return concatenate([a, as_interval(b)])


def build_network(model: AgentModel, irradiance: float | None = None) -> ThermalNetwork:
    """The RC network of the agent under ``irradiance`` (W/m^2; default the file's).

    See :func:`network_parts` for the terms (thesis eqs. 7.2-7.9 and the readings of the
    agent's ``model:`` section). Warns when a section's Biot number exceeds 0.1.
    """
    mat = model.material
    for s in model.sections:
        check_biot(
            s.air_gap / s.h_scale,
            model.thickness,
            mat.air_conductivity,
            mat.conductivity,
            where=f"{model.source}: section {s.name}",
        )
    caps, cond, powers = network_parts(model, NetworkInputs.of(model, irradiance)).matrices()
    # the incidence form leaves rounding-level asymmetry; the network wants G symmetric
    cond = 0.5 * (cond + cond.T)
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
