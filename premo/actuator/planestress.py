"""Plane-stress thermo-elastic reference model of an actuator netlist (scikit-fem).

The actuator outline (beam rectangles and anchor pads, see :mod:`premo.actuator.fem_mesh`) is
meshed with quadratic triangles. Elasticity is plane stress of out-of-plane thickness ``t``
per beam, with the thermal strain ``alpha T`` as an initial strain, so the load is
``int t E alpha T / (1 - nu) div v``; anchors are clamped. Temperatures are either uniform per
beam (the netlist's ``temperature_rise``, or one value for every beam) or the solution of the
heat problem of :mod:`premo.actuator.fem_heat`. Modes solve ``K x = w^2 M x`` by
shift-invert Lanczos. This model checks the frame model and covers what a beam model gets
wrong: short thick beams and joints.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from premo.actuator.fem_elastic import (
    Elastic,
    known,
    node_values,
    region_means,
    rotations,
    temperatures,
    vertex_means,
)
from premo.actuator.fem_heat import HeatLoad
from premo.actuator.fem_model import discretise
from premo.errors import PremoError

if TYPE_CHECKING:
    from premo.actuator.netlist import Netlist

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

__all__ = [
    "HeatLoad",
    "PlaneStressForce",
    "PlaneStressModes",
    "PlaneStressResult",
    "plane_stress",
    "plane_stress_force",
    "plane_stress_modes",
]


@dataclass(frozen=True)
class PlaneStressResult:
    """Static plane-stress solution.

    Attributes
    ----------
    displacements : dict of str to (float, float)
        Displacement interpolated at each netlist node, m.
    rotations : dict of str to float
        Mean rotation ``(du_y/dx - du_x/dy) / 2`` over each node's region, rad.
    temperatures : dict of str to float
        Temperature rise at each node, K.
    reactions : dict of str to (float, float)
        Force of each anchor on the structure, N.
    points : ndarray, shape (2, n)
        Mesh vertices, m.
    triangles : ndarray, shape (3, m)
        Vertex indices of each triangle.
    vertex_displacements : ndarray, shape (2, n)
        m.
    vertex_temperatures : ndarray, shape (n,)
        Temperature rise at the vertices, K (the area-mean of the triangles around a vertex
        where temperatures are uniform per beam).
    element_temperatures : ndarray, shape (m,)
        Mean temperature rise of each triangle, K.
    heat_input, heat_to_substrate : float
        Power absorbed or dissipated in the outline and lost through the air gap, W (0 when
        no heat problem was solved); the difference leaves through the anchors and fixed
        temperatures.
    dofs : int
        Displacement degrees of freedom.
    element_size : float
        Target element size of the mesh, m.
    """

    displacements: dict[str, tuple[float, float]]
    rotations: dict[str, float]
    temperatures: dict[str, float]
    reactions: dict[str, tuple[float, float]]
    points: FloatArray
    triangles: IntArray
    vertex_displacements: FloatArray
    vertex_temperatures: FloatArray
    element_temperatures: FloatArray
    heat_input: float
    heat_to_substrate: float
    dofs: int
    element_size: float

    @property
    def elements(self) -> int:
        """Number of triangles."""
        return int(self.triangles.shape[1])


@dataclass(frozen=True)
class PlaneStressForce:
    """Force at a node along a direction: free deflection (m), stiffness (N/m) and the
    blocked force (N) that holds the node's mean displacement along it at zero."""

    free_deflection: float
    stiffness: float
    blocked_force: float


@dataclass(frozen=True)
class PlaneStressModes:
    """Natural frequencies (Hz, ascending) and shapes: ``shapes[node]`` has shape (count, 2),
    ``vertex_shapes`` (count, 2, n); each shape scaled to a largest vertex displacement of 1."""

    frequencies: FloatArray
    shapes: dict[str, FloatArray]
    points: FloatArray
    triangles: IntArray
    vertex_shapes: FloatArray


def plane_stress(
    netlist: Netlist,
    *,
    element_size: float | None = None,
    elements: int | None = None,
    anchor_pad: float | None = None,
    temperature: float | HeatLoad | None = None,
) -> PlaneStressResult:
    """Static plane-stress thermo-elastic solution of ``netlist``.

    Parameters
    ----------
    netlist : Netlist
    element_size : float, optional
        Target element size, m (default: half the narrowest beam width).
    elements : int, optional
        Target number of triangles instead of ``element_size``.
    anchor_pad : float, optional
        Side of the clamped square pad meshed around each anchor, m; default none (the beams
        are clamped on their end faces through the anchor node, as in the frame model).
    temperature : float or HeatLoad, optional
        None: each beam's ``temperature_rise`` (none counts as 0); a float: that rise in every
        beam, K; a :class:`HeatLoad`: the rise from the heat problem.

    Returns
    -------
    PlaneStressResult
    """
    disc = discretise(netlist, element_size, elements, anchor_pad)
    elastic = Elastic(disc)
    theta_qp, heat = temperatures(disc, temperature)
    rhs = elastic.thermal_load(theta_qp)
    for node, (fx, fy) in netlist.loads:
        known(disc, node, "loads")
        rhs = rhs + np.asarray(disc.region_mean(node).T @ np.array([fx, fy]))
    u = elastic.solve(rhs)
    residual = elastic.stiffness @ u - rhs
    reactions = {}
    x_dofs = np.zeros(disc.vector.N, dtype=bool)
    x_dofs[disc.vector.split_indices()[0]] = True
    for anchor, dofs in elastic.clamps.items():
        reactions[anchor] = (
            float(residual[dofs[x_dofs[dofs]]].sum()),
            float(residual[dofs[~x_dofs[dofs]]].sum()),
        )
    names = list(disc.node_elements)
    at_nodes = node_values(disc, u, True)
    per_element = np.asarray(theta_qp.mean(axis=1))
    if heat is None:
        node_t = region_means(disc, per_element)
        vertex_t = vertex_means(disc, per_element)
    else:
        node_t = node_values(disc, heat.theta, False)
        vertex_t = heat.theta[disc.scalar.nodal_dofs[0]]
    return PlaneStressResult(
        displacements={
            n: (float(at_nodes[0, i]), float(at_nodes[1, i])) for i, n in enumerate(names)
        },
        rotations=rotations(disc, u),
        temperatures={n: float(node_t[i]) for i, n in enumerate(names)},
        reactions=reactions,
        points=disc.mesh.points,
        triangles=disc.mesh.triangles,
        vertex_displacements=u[disc.vector.nodal_dofs],
        vertex_temperatures=vertex_t,
        element_temperatures=per_element,
        heat_input=0.0 if heat is None else heat.power,
        heat_to_substrate=0.0 if heat is None else heat.to_substrate,
        dofs=int(disc.vector.N),
        element_size=disc.mesh.spacing,
    )


def plane_stress_force(
    netlist: Netlist,
    node: str,
    direction: tuple[float, float] = (0.0, 1.0),
    *,
    element_size: float | None = None,
    elements: int | None = None,
    anchor_pad: float | None = None,
    temperature: float | HeatLoad | None = None,
) -> PlaneStressForce:
    """Free deflection, stiffness and blocked force of ``node`` along ``direction``.

    The node's mean displacement over its region is the measured deflection, and a force on
    the node is spread evenly over the same region, so the two are work-conjugate: the
    stiffness is ``1 / (d . u)`` for a unit force along ``d`` and the blocked force is the
    stiffness times the free thermal deflection (linear superposition).

    Parameters
    ----------
    netlist : Netlist
    node : str
        A node on a beam.
    direction : pair of float
        Direction of the force and deflection (normalized here).
    element_size, elements, anchor_pad, temperature
        As in :func:`plane_stress`; the netlist's own loads act in the free deflection.

    Returns
    -------
    PlaneStressForce
    """
    d = np.asarray(direction, dtype=float)
    norm = float(np.hypot(*d))
    if not np.isfinite(norm) or norm == 0:
        raise PremoError(f"direction: expected a non-zero 2-vector, got {direction!r}")
    d = d / norm
    disc = discretise(netlist, element_size, elements, anchor_pad)
    known(disc, node, "node")
    elastic = Elastic(disc)
    theta_qp, _ = temperatures(disc, temperature)
    rhs = elastic.thermal_load(theta_qp)
    for name, (fx, fy) in netlist.loads:
        known(disc, name, "loads")
        rhs = rhs + np.asarray(disc.region_mean(name).T @ np.array([fx, fy]))
    probe = np.asarray(disc.region_mean(node).T @ d)
    free = float(probe @ elastic.solve(rhs))
    compliance = float(probe @ elastic.solve(probe))
    stiffness = 1.0 / compliance
    return PlaneStressForce(free, stiffness, stiffness * free)


def plane_stress_modes(
    netlist: Netlist,
    count: int = 6,
    *,
    element_size: float | None = None,
    elements: int | None = None,
    anchor_pad: float | None = None,
) -> PlaneStressModes:
    """The ``count`` lowest in-plane natural frequencies (Hz) and mode shapes of ``netlist``.

    Solves ``K x = w^2 M x`` (shift-invert Lanczos about 0) with the consistent mass
    ``rho t`` per area and the anchors clamped; springs stiffen, loads and temperatures do
    not enter (no thermal prestress).

    Parameters
    ----------
    netlist : Netlist
    count : int
        Number of modes.
    element_size, elements, anchor_pad
        As in :func:`plane_stress`.

    Returns
    -------
    PlaneStressModes
    """
    if count < 1:
        raise PremoError(f"count: expected a positive number of modes, got {count}")
    disc = discretise(netlist, element_size, elements, anchor_pad)
    elastic = Elastic(disc)
    mass = elastic.mass()
    free = elastic.free
    k = min(count, free.size - 1)
    vals, vecs = spla.eigsh(
        elastic.free_stiffness, k=k, M=sp.csc_matrix(mass[free][:, free]), sigma=0.0, which="LM"
    )
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]
    full = np.zeros((k, disc.vector.N))
    full[:, free] = vecs.T
    verts = full[:, disc.vector.nodal_dofs]
    scale = np.abs(verts).reshape(k, -1).max(axis=1)
    peak = np.array([v.ravel()[np.argmax(np.abs(v.ravel()))] for v in verts])
    sign = np.sign(peak) / scale
    full *= sign[:, None]
    verts = verts * sign[:, None, None]
    at_nodes = np.stack([node_values(disc, x, True) for x in full])
    shapes = {n: at_nodes[:, :, i] for i, n in enumerate(disc.node_elements)}
    return PlaneStressModes(
        frequencies=np.sqrt(np.clip(vals, 0.0, None)) / (2.0 * np.pi),
        shapes=shapes,
        points=disc.mesh.points,
        triangles=disc.mesh.triangles,
        vertex_shapes=verts,
    )
