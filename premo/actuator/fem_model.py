"""Discretisation shared by the plane-stress solvers: mesh, bases, clamps and node regions.

Quadratic triangles (P2) throughout: they carry linear strain, so a beam in pure bending is
exact with one element across, and slender beams do not lock as linear triangles would.
A netlist node is a region of the mesh: the end faces of the beams that stop there (an anchor
or a free end) or, at a joint, the elements whose centroid is within half the widest beam of
the node. Loads and springs act on the mean displacement over the region, fixed temperatures
and clamps on the degrees of freedom in it; an anchor with a pad clamps the whole pad.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree
from skfem import (
    Basis,
    BilinearForm,
    CellBasis,
    ElementTriP0,
    ElementTriP2,
    ElementVector,
    FacetBasis,
    LinearForm,
    MeshTri,
    asm,
)
from skfem.helpers import DiscreteField, FormExtraParams

from premo.actuator.fem_mesh import OutlineMesh, default_size, mesh_outline, outline
from premo.errors import ModelError, PremoError

if TYPE_CHECKING:
    from premo.actuator.netlist import Netlist

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass
class Discretisation:
    """Mesh, bases and the netlist's regions on them (built by :func:`discretise`)."""

    netlist: Netlist
    mesh: OutlineMesh
    vector: CellBasis
    scalar: CellBasis
    thickness: FloatArray  # per element, m
    node_elements: dict[str, IntArray]
    node_faces: dict[str, list[int]]  # beams whose end face is the node's region
    anchor_pad: float

    @property
    def areas(self) -> FloatArray:
        """Element areas, m^2."""
        return np.asarray(self.vector.dx.sum(axis=1))

    def qp(self, per_element: FloatArray) -> FloatArray:
        """An element-wise value repeated over the quadrature points."""
        return np.repeat(per_element[:, None], self.vector.X.shape[1], axis=1)

    def _on_faces(self, node: str, pts: FloatArray) -> NDArray[np.bool_]:
        """Whether points lie on the end faces of the beams that stop at ``node``."""
        tol = 1e-6 * self.mesh.spacing
        hit = np.zeros(pts.shape[1], dtype=bool)
        for beam in self.node_faces[node]:
            sh = self.mesh.shapes[beam]
            s, r = sh.local(pts)
            at = 0.0 if self.netlist.beams[beam].start == node else sh.length
            hit |= (np.abs(s - at) <= tol) & (np.abs(r) <= sh.width / 2 + tol)
        return hit

    def region_dofs(self, node: str, basis: CellBasis) -> IntArray:
        """Degrees of freedom of ``basis`` located in the region of ``node``."""
        loc = basis.doflocs
        if node in self.netlist.anchors and self.anchor_pad > 0:
            x, y = self.netlist.nodes[node]
            half = self.anchor_pad / 2 * (1 + 1e-9)
            hit = (np.abs(loc[0] - x) <= half) & (np.abs(loc[1] - y) <= half)
        elif self.node_faces[node]:
            hit = self._on_faces(node, loc)
        else:
            return np.unique(basis.element_dofs[:, self.node_elements[node]]).astype(np.int64)
        return np.flatnonzero(hit).astype(np.int64)

    @cached_property
    def _element_integrals(self) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """Per component, the integral of each vector basis function over each element."""
        p0 = self.vector.with_element(ElementTriP0())
        out = []
        for comp in range(2):

            @BilinearForm
            def pick(
                u: DiscreteField, v: DiscreteField, w: FormExtraParams, comp: int = comp
            ) -> DiscreteField:
                return u * v[comp]

            out.append(sp.csr_matrix(asm(pick, p0, self.vector)))
        return out[0], out[1]

    def region_mean(self, node: str) -> sp.csr_matrix:
        """Matrix (2, N) giving the mean displacement of ``node``'s region: over its end
        faces at a free end, over the elements near it at a joint."""
        if self.node_faces[node] and node not in self.netlist.anchors:
            return self._face_mean(node)
        els = self.node_elements[node]
        weights = np.zeros(self.mesh.triangles.shape[1])
        weights[els] = 1.0 / self.areas[els].sum()
        rows = [sp.csr_matrix(c @ weights) for c in self._element_integrals]
        return sp.vstack(rows).tocsr()

    def _face_mean(self, node: str) -> sp.csr_matrix:
        sk = self.vector.mesh
        mid = sk.p[:, sk.facets].mean(axis=1)
        facets = np.intersect1d(np.flatnonzero(self._on_faces(node, mid)), sk.boundary_facets())
        fb = FacetBasis(sk, self.vector.elem, facets=facets, intorder=4)
        length = float(fb.dx.sum())
        rows = []
        for comp in range(2):

            @LinearForm
            def pick(v: DiscreteField, w: FormExtraParams, comp: int = comp) -> DiscreteField:
                return v[comp]

            rows.append(sp.csr_matrix(asm(pick, fb) / length))
        return sp.vstack(rows).tocsr()

    def locate(self, points: FloatArray) -> FloatArray:
        """Points moved just inside the nearest element, so that probes always find one."""
        p, t = self.mesh.points, self.mesh.triangles
        cent = p[:, t].mean(axis=1)
        k = min(16, t.shape[1])
        _, cand = cKDTree(cent.T).query(points.T, k)
        cand = np.atleast_2d(cand.T).T if k > 1 else cand[:, None]
        out = np.empty_like(points)
        for i, ids in enumerate(cand):
            lam = _barycentric(p[:, t[:, ids]], points[:, i])
            j = int(np.argmax(lam.min(axis=0)))
            b = np.clip(lam[:, j], 0.0, None)
            b = b / b.sum()
            b = (1 - 1e-6) * b + 1e-6 / 3
            out[:, i] = p[:, t[:, ids[j]]] @ b
        return out


def unheld_beams(disc: Discretisation, fixed: IntArray) -> list[int]:
    """Beams in parts of the outline that no clamp touches (free rigid-body motion)."""
    tri = disc.mesh.triangles
    n = disc.mesh.points.shape[1]
    rows = np.concatenate([tri[0], tri[1], tri[2]])
    cols = np.concatenate([tri[1], tri[2], tri[0]])
    graph = sp.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
    _, part = connected_components(graph, directed=False)
    held_vertex = np.isin(disc.vector.nodal_dofs, fixed).any(axis=0)
    held = np.unique(part[held_vertex])
    loose = ~np.isin(part[tri[0]], held)
    return sorted({int(b) for b in disc.mesh.owner[loose] if b >= 0})


def _barycentric(tri: FloatArray, x: FloatArray) -> FloatArray:
    """Barycentric coordinates (3, k) of point ``x`` in triangles ``tri`` (2, 3, k)."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    l1 = ((x[0] - a[0]) * (c[1] - a[1]) - (x[1] - a[1]) * (c[0] - a[0])) / det
    l2 = ((b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0])) / det
    return np.vstack((1 - l1 - l2, l1, l2))


def discretise(
    netlist: Netlist,
    element_size: float | None = None,
    elements: int | None = None,
    anchor_pad: float | None = None,
) -> Discretisation:
    """Mesh ``netlist`` and build its bases.

    Parameters are those of :func:`premo.actuator.planestress.plane_stress`.
    """
    if not netlist.anchors:
        raise ModelError(netlist.source, "anchors", "at least one anchored node")
    if element_size is not None and elements is not None:
        raise PremoError("element_size, elements: expected one of the two, not both")
    pad = float(anchor_pad or 0.0)
    if not np.isfinite(pad) or pad < 0:
        raise PremoError(f"anchor_pad: expected a length >= 0, got {anchor_pad!r}")
    shapes = outline(netlist, pad)
    h = element_size if element_size is not None else default_size(shapes, elements)
    mesh = mesh_outline(shapes, h)
    sk = MeshTri(mesh.points, mesh.triangles)
    vector = Basis(sk, ElementVector(ElementTriP2()), intorder=4)
    scalar = vector.with_element(ElementTriP2())
    thickness = _thickness(netlist, mesh)
    node_elements, node_faces = _regions(netlist, mesh)
    return Discretisation(netlist, mesh, vector, scalar, thickness, node_elements, node_faces, pad)


def _thickness(netlist: Netlist, mesh: OutlineMesh) -> FloatArray:
    """Per-element thickness: the owning beam's, in a pad the thickest beam at the anchor."""
    tb = np.array([b.thickness for b in netlist.beams])
    t = tb[np.clip(mesh.owner, 0, None)]
    pad = mesh.owner < 0
    if pad.any():
        t[pad] = tb.max()
    return t


def _regions(
    netlist: Netlist, mesh: OutlineMesh
) -> tuple[dict[str, IntArray], dict[str, list[int]]]:
    """Elements near each node, and the beams whose end face is the region of a node."""
    cent = mesh.points[:, mesh.triangles].mean(axis=1)
    tree = cKDTree(cent.T)
    incident: dict[str, list[int]] = {n: [] for n in netlist.nodes}
    for i, b in enumerate(netlist.beams):
        incident[b.start].append(i)
        incident[b.end].append(i)
    elements: dict[str, IntArray] = {}
    faces: dict[str, list[int]] = {}
    for node, beams in incident.items():
        if not beams:
            continue
        radius = max(netlist.beams[i].width for i in beams) / 2
        els = np.asarray(tree.query_ball_point(netlist.nodes[node], radius), dtype=np.int64)
        if els.size == 0:
            els = np.asarray([tree.query(netlist.nodes[node])[1]], dtype=np.int64)
        elements[node] = np.sort(els)
        end = node in netlist.anchors or len(beams) == 1
        faces[node] = list(beams) if end else []
    return elements, faces
