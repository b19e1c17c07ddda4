"""Steady 1-D heat conduction along the beams, with loss to the substrate.

Along each element (conductivity ``k``, section ``A = w t``) the rise ``theta`` above the
substrate obeys

    k A theta'' - g theta + q = 0,        g = k_air S w / gap,

where ``g`` (W/m/K) is the conductance to the substrate per unit length through the air gap,
with the Lin-Chiao shape factor ``S = t/w (2 gap/t + 1) + 1`` of the mobility model (thesis
eq. 7.7), and ``q`` (W/m) the heat input. Linear elements give the consistent matrices
``k A / L [1 -1; -1 1] + g L / 6 [2 1; 1 2]``, assembled with ``scipy.sparse``. Anchors sit at
the substrate temperature (rise 0) unless a fixed temperature says otherwise.

Heat inputs (:class:`premo.actuator.netlist.Heat`):

- a Gaussian laser spot: the light that falls on an element's rectangle (exact, with erf),
  absorbed in the share ``(1 - R)(1 - exp(-a t))``, split between its two points by the first
  moment of the intercepted power;
- a Joule current between two anchors: the electrical potential solves the same network
  with conductances ``A / (rho L)``; each element dissipates ``G dV^2``;
- a fixed temperature rise at a node.

A beam with its own ``temperature_rise`` keeps it for the mechanics; it still conducts heat.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components
from scipy.special import erf

from premo.actuator.mesh import FloatArray, Mesh
from premo.actuator.netlist import FixedTemperature, JouleCurrent, LaserSpot, Netlist
from premo.errors import ModelError

__all__ = [
    "HeatResult",
    "beam_rises",
    "shape_factor",
    "solve_heat",
    "substrate_conductance",
]


@dataclass(frozen=True)
class HeatResult:
    """Temperatures of a netlist's mesh.

    Attributes
    ----------
    point_rises : ndarray, shape (n,)
        Rise of every mesh point above the substrate, K.
    element_rises : ndarray, shape (m,)
        Mean rise of every element, K: what its thermal strain sees.
    absorbed : float
        Laser power absorbed by the beams, W.
    joule : float
        Joule power dissipated in the beams, W.
    """

    point_rises: FloatArray
    element_rises: FloatArray
    absorbed: float = 0.0
    joule: float = 0.0


def shape_factor(width: FloatArray, thickness: FloatArray, gap: float) -> FloatArray:
    """Lin-Chiao shape factor ``S = t/w (2 gap/t + 1) + 1`` (thesis eq. 7.7)."""
    return np.asarray(thickness / width * (2.0 * gap / thickness + 1.0) + 1.0)


def substrate_conductance(
    width: FloatArray, thickness: FloatArray, gap: float, air_conductivity: float
) -> FloatArray:
    """Conductance to the substrate per unit length of beam, W/m/K."""
    return np.asarray(air_conductivity * shape_factor(width, thickness, gap) * width / gap)


def _pair_matrix(mesh: Mesh, diag: FloatArray, off: FloatArray) -> sp.csc_matrix:
    """Assemble 2x2 element blocks ``[[d, o], [o, d]]`` on the mesh points."""
    e0, e1 = mesh.elements[:, 0], mesh.elements[:, 1]
    rows = np.concatenate([e0, e1, e0, e1])
    cols = np.concatenate([e0, e1, e1, e0])
    data = np.concatenate([diag, diag, off, off])
    n = len(mesh.points)
    return sp.csc_matrix(sp.coo_matrix((data, (rows, cols)), shape=(n, n)))


def _laser(mesh: Mesh, spot: LaserSpot) -> FloatArray:
    """Absorbed laser power at each point, W."""
    p0 = mesh.points[mesh.elements[:, 0]]
    c, s = mesh.directions
    length = mesh.lengths
    rel = np.asarray(spot.at) - p0
    s_c = rel[:, 0] * c + rel[:, 1] * s
    n_c = -rel[:, 0] * s + rel[:, 1] * c
    k = np.sqrt(2.0) / spot.radius
    along = erf(k * (length - s_c)) - erf(k * (0.0 - s_c))
    across = erf(k * (mesh.width / 2 - n_c)) - erf(k * (-mesh.width / 2 - n_c))
    share = (1.0 - spot.reflectivity) * (1.0 - np.exp(-spot.absorption * mesh.thickness))
    total = share * spot.power / 4.0 * along * across
    # first moment of the Gaussian along the element, for the split between its ends
    g0 = np.exp(-2.0 * s_c**2 / spot.radius**2)
    g1 = np.exp(-2.0 * (length - s_c) ** 2 / spot.radius**2)
    mean_s = s_c + np.where(
        along > 1e-300,
        spot.radius * (g0 - g1) / (np.sqrt(2.0 * np.pi) * np.maximum(along, 1e-300)),
        0.0,
    )
    end = total * np.clip(mean_s / length, 0.0, 1.0)
    q = np.zeros(len(mesh.points))
    np.add.at(q, mesh.elements[:, 0], total - end)
    np.add.at(q, mesh.elements[:, 1], end)
    return q


def _joule(netlist: Netlist, mesh: Mesh, src: JouleCurrent, where: str) -> FloatArray:
    """Joule power at each point, W."""
    rho = netlist.material.resistivity
    assert rho is not None  # the reader requires it with a current
    g = mesh.area / (rho * mesh.lengths)
    lap = _pair_matrix(mesh, g, -g).tocsr()
    a, b = (mesh.node_index[n] for n in src.between)
    _, label = connected_components(lap, directed=False)
    if label[a] != label[b]:
        raise ModelError(
            netlist.source,
            f"{where}.between",
            f"two anchors joined by beams (no path for the current from {src.between[0]!r} "
            f"to {src.between[1]!r})",
        )
    live = np.flatnonzero((label == label[a]) & (np.arange(len(label)) != b))
    rhs = np.zeros(len(mesh.points))
    rhs[a] = src.current
    volts = np.zeros(len(mesh.points))
    volts[live] = spla.spsolve(lap[live][:, live].tocsc(), rhs[live])
    dv = volts[mesh.elements[:, 1]] - volts[mesh.elements[:, 0]]
    power = g * dv**2
    q = np.zeros(len(mesh.points))
    np.add.at(q, mesh.elements[:, 0], power / 2)
    np.add.at(q, mesh.elements[:, 1], power / 2)
    return q


def solve_heat(netlist: Netlist, mesh: Mesh) -> HeatResult:
    """The steady temperature rises of the mesh under the netlist's heat sources.

    Raises
    ------
    premo.errors.ModelError
        A current between anchors that no beams join.
    """
    heat = netlist.heat
    if heat is None:
        zero = np.zeros(len(mesh.points))
        return HeatResult(zero, np.zeros(len(mesh.elements)))
    length = mesh.lengths
    cond = netlist.material.k * mesh.area / length
    loss = substrate_conductance(mesh.width, mesh.thickness, heat.gap, heat.air_conductivity)
    mat = _pair_matrix(mesh, cond + loss * length / 3.0, -cond + loss * length / 6.0)
    q = np.zeros(len(mesh.points))
    absorbed = joule = 0.0
    fixed = {mesh.node_index[a]: 0.0 for a in netlist.anchors}
    for i, src in enumerate(heat.sources):
        if isinstance(src, LaserSpot):
            part = _laser(mesh, src)
            absorbed += float(part.sum())
        elif isinstance(src, JouleCurrent):
            part = _joule(netlist, mesh, src, f"heat.sources[{i}].current")
            joule += float(part.sum())
        else:
            assert isinstance(src, FixedTemperature)
            fixed[mesh.node_index[src.node]] = src.rise
            continue
        q += part
    theta = np.zeros(len(mesh.points))
    idx = np.fromiter(fixed, dtype=np.intp)
    theta[idx] = np.fromiter(fixed.values(), dtype=float)
    free = np.setdiff1d(np.arange(len(theta)), idx)
    rhs = q[free] - mat[free][:, idx] @ theta[idx]
    theta[free] = spla.spsolve(mat[free][:, free].tocsc(), rhs)
    elem = 0.5 * (theta[mesh.elements[:, 0]] + theta[mesh.elements[:, 1]])
    return HeatResult(theta, elem, absorbed, joule)


def beam_rises(netlist: Netlist, mesh: Mesh) -> HeatResult:
    """Element and point rises for the mechanics: a beam's own ``temperature_rise`` where
    it has one, the heat model elsewhere (0 without a ``heat:`` section)."""
    result = solve_heat(netlist, mesh)
    given = np.array(
        [np.nan if b.temperature_rise is None else b.temperature_rise for b in netlist.beams]
    )
    per_elem = given[mesh.beam]
    if np.all(np.isnan(per_elem)) and netlist.heat is not None:
        return result
    elem = np.where(np.isnan(per_elem), result.element_rises, per_elem)
    points = result.point_rises.copy()
    if netlist.heat is None:
        # points take the mean of their elements (for pictures; the mechanics uses elements)
        total = np.zeros(len(mesh.points))
        count = np.zeros(len(mesh.points))
        for k in (0, 1):
            np.add.at(total, mesh.elements[:, k], elem)
            np.add.at(count, mesh.elements[:, k], 1.0)
        points = total / np.maximum(count, 1.0)
    return HeatResult(points, elem, result.absorbed, result.joule)
