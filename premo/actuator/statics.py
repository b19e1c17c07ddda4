"""Statics of a netlist's frame: thermal and applied loads, reactions, buckling check.

:class:`FrameModel` assembles a netlist once (mesh, stiffness, factorized free block) so that
forces, compliances and sweeps reuse it. :func:`solve` is the one-call form.

The geometric-stiffness step: from the linear solution's axial forces ``N`` (hot chevron
beams are in compression), the smallest ``lambda`` with ``K + lambda K_G(N)`` singular is the
linear buckling factor of the load. Below 1 the structure buckles under its load: the result
is still returned, with a warning, since a linear answer past buckling is not physical.
With ``second_order=True`` the displacements solve ``(K + K_G(N)) u = f`` with ``N`` the
linear solution's axial forces (stress stiffening and softening, small rotations).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from premo.actuator import frame
from premo.actuator.heat import HeatResult, beam_rises
from premo.actuator.mesh import FloatArray, Mesh, build_mesh
from premo.actuator.netlist import Netlist
from premo.errors import ModelError

__all__ = ["DENSE_LIMIT", "FrameModel", "StaticResult", "solve"]

#: systems up to this many free DOFs use dense eigen-solvers (faster than ARPACK there)
DENSE_LIMIT = 600
#: buckling factors of frames up to this many free DOFs come from a dense eigensolver,
#: faster than ARPACK's set-up there
_DENSE_BUCKLING = 120


@dataclass(frozen=True)
class StaticResult:
    """Displacements and forces of a static solution (SI units).

    Attributes
    ----------
    model : FrameModel
    u : ndarray, shape (3n,)
        ``(u_x, u_y, theta_z)`` of every mesh point, m and rad.
    axial : ndarray, shape (m,)
        Axial force of every element, N, tension positive.
    reactions : dict of str to tuple
        ``(F_x, F_y, M_z)`` that each anchor exerts on the structure, N and N m.
    buckling_factor : float or None
        Load factor at linear buckling (None: no compression anywhere).
    warnings : tuple of str
    second_order : bool
        Whether ``u`` includes the geometric stiffness.
    """

    model: FrameModel
    u: FloatArray
    axial: FloatArray
    reactions: dict[str, tuple[float, float, float]]
    buckling_factor: float | None
    warnings: tuple[str, ...]
    second_order: bool

    def displacement(self, node: str) -> tuple[float, float]:
        """``(u_x, u_y)`` of a netlist node, m."""
        i = self.model.mesh.node_index[node]
        return float(self.u[3 * i]), float(self.u[3 * i + 1])

    def rotation(self, node: str) -> float:
        """Rotation of a netlist node, rad."""
        return float(self.u[3 * self.model.mesh.node_index[node] + 2])

    def along(self, node: str, direction: Sequence[float]) -> float:
        """Displacement of a node along a direction (normalized here), m."""
        d = np.asarray(direction, dtype=float)
        return float(np.dot(self.displacement(node), d / np.linalg.norm(d)))


class FrameModel:
    """A netlist assembled for the frame model, temperatures included.

    Parameters
    ----------
    netlist : Netlist
    heat : HeatResult, optional
        Temperatures to use (default: :func:`premo.actuator.heat.beam_rises`).

    Raises
    ------
    premo.errors.ModelError
        A structure not held against rigid motion (a part with no anchor and too few
        springs).
    """

    def __init__(self, netlist: Netlist, heat: HeatResult | None = None) -> None:
        self.netlist = netlist
        self.mesh: Mesh = build_mesh(netlist)
        self.heat = beam_rises(netlist, self.mesh) if heat is None else heat
        self._check_held()
        mat = netlist.material
        k = frame.stiffness_matrix(self.mesh, mat.E)
        n = 3 * len(self.mesh.points)
        springs = np.zeros(n)
        for node, (kx, ky) in netlist.springs:
            i = self.mesh.node_index[node]
            springs[3 * i] += kx
            springs[3 * i + 1] += ky
        self.stiffness = sp.csc_matrix(k + sp.diags(springs))
        fixed = np.zeros(n, dtype=bool)
        for a in netlist.anchors:
            i = self.mesh.node_index[a]
            fixed[3 * i : 3 * i + 3] = True
        self.fixed = np.flatnonzero(fixed)
        self.free = np.flatnonzero(~fixed)
        self.k_free = sp.csc_matrix(self.stiffness[self.free][:, self.free])
        self.applied = np.zeros(n)
        for node, (fx, fy) in netlist.loads:
            i = self.mesh.node_index[node]
            self.applied[3 * i] += fx
            self.applied[3 * i + 1] += fy

    def _check_held(self) -> None:
        mesh, net = self.mesh, self.netlist
        n = len(mesh.points)
        adj = sp.coo_matrix(
            (np.ones(len(mesh.elements)), (mesh.elements[:, 0], mesh.elements[:, 1])), (n, n)
        )
        count, label = connected_components(adj, directed=False)
        anchored = {label[mesh.node_index[a]] for a in net.anchors}
        names = list(net.nodes)
        for part in range(count):
            if part in anchored:
                continue
            rows = []
            for node, (kx, ky) in net.springs:
                i = mesh.node_index[node]
                x, y = mesh.points[i]
                if label[i] == part and kx > 0:
                    rows.append([1.0, 0.0, -y])
                if label[i] == part and ky > 0:
                    rows.append([0.0, 1.0, x])
            if len(rows) < 3 or np.linalg.matrix_rank(np.array(rows) * [1, 1, 1e6]) < 3:
                node = next(m for m in names if label[mesh.node_index[m]] == part)
                raise ModelError(
                    net.source,
                    "anchors",
                    f"a structure held against rigid motion (the beams at node {node!r} "
                    "reach no anchor and too few springs hold them: a mechanism)",
                )

    @cached_property
    def factor(self) -> spla.SuperLU:
        """Sparse LU factors of the free block of the stiffness."""
        return spla.splu(self.k_free)

    @cached_property
    def thermal(self) -> FloatArray:
        """Equivalent nodal forces of the thermal strain, N."""
        mat = self.netlist.material
        return frame.thermal_load(self.mesh, mat.E, mat.alpha, self.heat.element_rises)

    def solve_free(self, f: FloatArray) -> FloatArray:
        """Full displacement vector for the load vector ``f`` (anchors clamped)."""
        u = np.zeros(len(f))
        u[self.free] = self.factor.solve(f[self.free])
        return u

    def unit_load(self, node: str, direction: Sequence[float]) -> FloatArray:
        """A 1 N load at a node along a direction (normalized here)."""
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        f = np.zeros(3 * len(self.mesh.points))
        i = self.mesh.node_index[node]
        f[3 * i : 3 * i + 2] = d
        return f

    def axial(self, u: FloatArray, thermal: bool = True) -> FloatArray:
        mat = self.netlist.material
        rises = self.heat.element_rises if thermal else np.zeros(len(self.mesh.elements))
        return frame.axial_forces(self.mesh, mat.E, mat.alpha, u, rises)

    def buckling_factor(self, axial: FloatArray) -> float | None:
        """Smallest positive load factor at which ``K + lambda K_G(axial)`` is singular."""
        if not np.any(axial < 0):
            return None
        kg_f = sp.csc_matrix(frame.geometric_stiffness(self.mesh, axial)[self.free][:, self.free])
        mu = None
        if len(self.free) > _DENSE_BUCKLING:
            # the largest eigenvalue of K^-1 (-K_G), with K's factors already at hand;
            # real (the pencil is symmetric with K positive definite)
            op = spla.LinearOperator(
                kg_f.shape, matvec=lambda x: self.factor.solve(-(kg_f @ x)), dtype=float
            )
            try:
                found = spla.eigs(op, k=1, which="LR", return_eigenvectors=False, tol=1e-10)
                mu = float(found[0].real)
            except spla.ArpackError:
                mu = None
        if mu is None:
            mu = float(sla.eigh(-kg_f.toarray(), self.k_free.toarray(), eigvals_only=True)[-1])
        return float(1.0 / mu) if mu > 0 else None

    def tangent(self, axial: FloatArray) -> spla.SuperLU | None:
        """Factors of the free block of ``K + K_G(axial)``; None if it is singular."""
        kt = self.stiffness + frame.geometric_stiffness(self.mesh, axial)
        try:
            return spla.splu(sp.csc_matrix(kt[self.free][:, self.free]))
        except RuntimeError:
            return None

    def second_order(self, f: FloatArray, thermal: bool) -> tuple[FloatArray, FloatArray] | None:
        """The geometric-stiffness step: ``(K + K_G(N)) u = f`` with ``N`` the axial forces
        of the linear solution; None where that stiffness is singular.

        One step, not a fixed point: the axial forces are differences of nearly equal terms
        (the elastic and the free thermal strain), so iterating them amplifies their noise
        and, near buckling, jumps to a spurious branch.
        """
        lu = self.tangent(self.axial(self.solve_free(f), thermal))
        if lu is None:
            return None
        u = np.zeros(len(f))
        u[self.free] = lu.solve(f[self.free])
        if not np.all(np.isfinite(u)):
            return None
        return u, self.axial(u, thermal)

    def static(
        self,
        extra: FloatArray | None = None,
        thermal: bool = True,
        second_order: bool = False,
    ) -> StaticResult:
        """Solve under the netlist's loads, the thermal load (unless ``thermal=False``) and
        an ``extra`` load vector."""
        f = self.applied.copy()
        if thermal:
            f += self.thermal
        if extra is not None:
            f += extra
        u = self.solve_free(f)
        axial = self.axial(u, thermal)
        warns: list[str] = []
        lam = self.buckling_factor(axial)
        if lam is not None and lam <= 1.0:
            warns.append(
                f"the load is {1 / lam:.3g} times the linear buckling load: the structure "
                "buckles, and the linear result past buckling is not physical"
            )
        done = False
        if second_order and not warns:
            found = self.second_order(f, thermal)
            if found is None:
                warns.append("the second-order iteration did not converge: linear result")
            else:
                u, axial = found
                done = True
        elif second_order:
            warns.append("no second-order result past buckling: linear result")
        return StaticResult(self, u, axial, self._reactions(u, f), lam, tuple(warns), done)

    def _reactions(self, u: FloatArray, f: FloatArray) -> dict[str, tuple[float, float, float]]:
        r = self.stiffness @ u - f
        out = {}
        for a in self.netlist.anchors:
            i = self.mesh.node_index[a]
            out[a] = (float(r[3 * i]), float(r[3 * i + 1]), float(r[3 * i + 2]))
        return out


def solve(
    netlist: Netlist,
    *,
    second_order: bool = False,
    loads: Mapping[str, tuple[float, float]] | None = None,
) -> StaticResult:
    """Static solution of a netlist under its temperatures and loads.

    Parameters
    ----------
    netlist : Netlist
    second_order : bool
        Include the geometric stiffness of the axial forces (see the module text).
    loads : mapping, optional
        Extra nodal forces, node to ``(F_x, F_y)`` in N.

    Returns
    -------
    StaticResult
    """
    model = FrameModel(netlist)
    extra = None
    if loads:
        extra = np.zeros(3 * len(model.mesh.points))
        for node, (fx, fy) in loads.items():
            i = model.mesh.node_index[node]
            extra[3 * i] += fx
            extra[3 * i + 1] += fy
    return model.static(extra, second_order=second_order)
