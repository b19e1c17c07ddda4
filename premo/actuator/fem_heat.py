"""Steady heat conduction in the actuator plane with loss to the substrate.

The temperature rise ``T`` over ambient solves, per unit planform area,
``-div(k t grad T) + g T = q``: conduction through the film of thickness ``t``, loss
``g = S k_air / gap`` through the air gap to the substrate (``S`` a shape factor, Lin and
Chiao's ``S = t/w (2 gap/t + 1) + 1`` of the mobility model when asked for) and absorbed power
``q`` per area. Anchors sit on the substrate and are held at the ambient temperature unless a
fixed temperature says otherwise.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from skfem import BilinearForm, LinearForm, asm
from skfem.helpers import DiscreteField, FormExtraParams, dot, grad

from premo.actuator.fem_model import Discretisation
from premo.actuator.netlist import FixedTemperature, JouleCurrent, LaserSpot, Netlist
from premo.errors import ModelError, PremoError

FloatArray = NDArray[np.float64]

#: Thermal conductivity of air, W/m/K (room temperature).
AIR_CONDUCTIVITY = 0.026


@dataclass(frozen=True)
class HeatLoad:
    """What heats the actuator and where heat leaves it.

    Parameters
    ----------
    fixed : mapping of str to float
        Node to temperature rise, K, held on the node's region (an anchor's end faces or pad).
    powers : mapping of str to float
        Node to power, W, absorbed uniformly over the node's region.
    beam_powers : mapping of int to float
        Beam index to power, W, dissipated uniformly in the beam.
    spots : tuple of LaserSpot
        Gaussian laser spots; the outline absorbs the share ``(1 - R)(1 - exp(-a t))`` of the
        irradiance ``2 P / (pi w^2) exp(-2 d^2 / w^2)`` where it lies under the spot.
    currents : tuple of JouleCurrent
        Currents between two anchors: the potential solves ``div(t / rho grad V) = 0`` with
        the anchors' regions at fixed potentials, other anchors insulated, and each area
        dissipates ``t / rho |grad V|^2``.
    air_gap : float or None
        Gap to the substrate, m; None for no substrate loss.
    air_conductivity : float
        W/m/K.
    shape_factor : float or None
        ``S`` of the substrate conductance; None for Lin and Chiao's factor of each beam.
    anchors_fixed : bool
        Hold the anchors not named in ``fixed`` at zero rise (they sit on the substrate).
    """

    fixed: Mapping[str, float] = field(default_factory=dict)
    powers: Mapping[str, float] = field(default_factory=dict)
    beam_powers: Mapping[int, float] = field(default_factory=dict)
    spots: tuple[LaserSpot, ...] = ()
    currents: tuple[JouleCurrent, ...] = ()
    air_gap: float | None = None
    air_conductivity: float = AIR_CONDUCTIVITY
    shape_factor: float | None = None
    anchors_fixed: bool = True


def lin_chiao(thickness: FloatArray, width: FloatArray, gap: float) -> FloatArray:
    """Lin and Chiao's shape factor of conduction to the substrate (thesis eq. 7.7)."""
    return thickness / width * (2.0 * gap / thickness + 1.0) + 1.0


def substrate_conductance(disc: Discretisation, load: HeatLoad) -> FloatArray:
    """Per-element conductance to the substrate per unit area, W/m^2/K."""
    n = disc.mesh.triangles.shape[1]
    if load.air_gap is None:
        return np.zeros(n)
    gap = float(load.air_gap)
    if not np.isfinite(gap) or gap <= 0:
        raise PremoError(f"air_gap: expected a positive length, got {load.air_gap!r}")
    if load.shape_factor is not None:
        return np.full(n, float(load.shape_factor) * load.air_conductivity / gap)
    widths = np.array([b.width for b in disc.netlist.beams])
    w = widths[np.clip(disc.mesh.owner, 0, None)]
    return lin_chiao(disc.thickness, w, gap) * load.air_conductivity / gap


def _sources(disc: Discretisation, load: HeatLoad) -> FloatArray:
    """Absorbed power per unit area at the quadrature points, W/m^2."""
    areas = disc.areas
    q = np.zeros(areas.shape)
    for node, power in load.powers.items():
        _check_node(disc, node, "powers")
        els = disc.node_elements[node]
        q[els] += power / areas[els].sum()
    for beam, power in load.beam_powers.items():
        if not 0 <= beam < len(disc.netlist.beams):
            raise PremoError(f"beam_powers: expected a beam index, got {beam!r}")
        els = np.flatnonzero(disc.mesh.owner == beam)
        q[els] += power / areas[els].sum()
    out = disc.qp(q)
    x = np.asarray(disc.vector.global_coordinates())
    for spot in load.spots:
        share = (1.0 - spot.reflectivity) * (1.0 - np.exp(-spot.absorption * disc.thickness))
        d2 = (x[0] - spot.at[0]) ** 2 + (x[1] - spot.at[1]) ** 2
        peak = 2.0 * spot.power / (np.pi * spot.radius**2)
        out = out + disc.qp(share) * peak * np.exp(-2.0 * d2 / spot.radius**2)
    for current in load.currents:
        out = out + _joule(disc, current)
    return np.asarray(out)


def _joule(disc: Discretisation, current: JouleCurrent) -> FloatArray:
    """Joule power per area (W/m^2) at the quadrature points of a current between anchors."""
    rho = disc.netlist.material.resistivity
    if rho is None or not rho > 0:
        raise ModelError(
            disc.netlist.source, "material.resistivity", "a positive resistivity for a current"
        )
    basis = disc.scalar
    sigma_t = disc.qp(disc.thickness / rho)
    a = sp.csr_matrix(asm(_conduction, basis, kt=sigma_t, g=disc.qp(np.zeros_like(disc.areas))))
    phi = np.full(basis.N, np.nan)
    for node, value in zip(current.between, (1.0, 0.0), strict=True):
        if node not in disc.netlist.anchors:
            raise ModelError(
                disc.netlist.source, "heat.sources", f"a current between anchors, got {node!r}"
            )
        phi[disc.region_dofs(node, basis)] = value
    held = np.flatnonzero(~np.isnan(phi))
    free = np.flatnonzero(np.isnan(phi))
    phi[free] = 0.0
    phi[free] = spla.spsolve(a[free][:, free].tocsc(), -(a[free][:, held] @ phi[held]))
    conductance = float(phi @ (a @ phi))  # power at 1 V is the conductance
    volts = current.current / conductance
    g = basis.interpolate(phi).grad
    return np.asarray(sigma_t * (g[0] ** 2 + g[1] ** 2) * volts**2)


def heat_load(netlist: Netlist) -> HeatLoad | None:
    """The :class:`HeatLoad` of a netlist's ``heat`` section (Lin and Chiao's shape factor,
    as in the frame model's 1-D conduction); None if it has none."""
    heat = netlist.heat
    if heat is None:
        return None
    fixed = {s.node: s.rise for s in heat.sources if isinstance(s, FixedTemperature)}
    return HeatLoad(
        fixed=fixed,
        spots=tuple(s for s in heat.sources if isinstance(s, LaserSpot)),
        currents=tuple(s for s in heat.sources if isinstance(s, JouleCurrent)),
        air_gap=heat.gap,
        air_conductivity=heat.air_conductivity,
    )


def _check_node(disc: Discretisation, node: str, what: str) -> None:
    if node not in disc.node_elements:
        raise PremoError(f"{what}: expected a node on a beam, got {node!r}")


@BilinearForm
def _conduction(u: DiscreteField, v: DiscreteField, w: FormExtraParams) -> DiscreteField:
    return w.kt * dot(grad(u), grad(v)) + w.g * u * v


@LinearForm
def _source(v: DiscreteField, w: FormExtraParams) -> DiscreteField:
    return w.q * v


@dataclass(frozen=True)
class HeatSolution:
    """Temperature rise (K) at the scalar P2 degrees of freedom, the power put in (W: laser,
    Joule, given powers) and the power lost to the substrate (W; the rest leaves through the
    fixed temperatures)."""

    theta: FloatArray
    power: float
    to_substrate: float


def solve_heat(disc: Discretisation, load: HeatLoad) -> HeatSolution:
    """Steady temperature rise of ``disc`` under ``load``."""
    mat = disc.netlist.material
    basis = disc.scalar
    g = substrate_conductance(disc, load)
    a = asm(_conduction, basis, kt=disc.qp(mat.k * disc.thickness), g=disc.qp(g))
    q = _sources(disc, load)
    b = asm(_source, basis, q=q)
    values = np.full(basis.N, np.nan)
    for node, rise in load.fixed.items():
        _check_node(disc, node, "fixed")
        values[disc.region_dofs(node, basis)] = rise
    if load.anchors_fixed:
        for node in disc.netlist.anchors:
            if node not in load.fixed:
                values[disc.region_dofs(node, basis)] = 0.0
    held = np.flatnonzero(~np.isnan(values))
    if held.size == 0 and not g.any():
        raise PremoError("heat: expected a fixed temperature or a substrate air gap")
    theta = np.where(np.isnan(values), 0.0, values)
    free = np.flatnonzero(np.isnan(values))
    a = sp.csr_matrix(a)
    rhs = b[free] - a[free][:, held] @ theta[held]
    theta[free] = spla.spsolve(a[free][:, free].tocsc(), rhs)
    field = np.asarray(basis.interpolate(theta))
    dx = basis.dx
    return HeatSolution(theta, float((q * dx).sum()), float((disc.qp(g) * field * dx).sum()))
