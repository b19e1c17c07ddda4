"""Plane-stress elasticity of a discretised outline: stiffness, thermal load, mass, clamps.

Plane stress of out-of-plane thickness ``t`` (per beam) with Lame's modulus
``lam = E nu / (1 - nu^2)`` of plane stress; the thermal strain ``alpha T`` is an initial
strain, whose load is ``int t E alpha T / (1 - nu) div v`` since
``(2 mu + 2 lam) = E / (1 - nu)``. The anchors' regions are clamped, springs act on the mean
displacement of their node's region.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from skfem import BilinearForm, LinearForm, asm
from skfem.helpers import DiscreteField, FormExtraParams, ddot, div, dot, sym_grad, trace

from premo.actuator.fem_heat import HeatLoad, HeatSolution, heat_load, solve_heat
from premo.actuator.fem_model import Discretisation, unheld_beams
from premo.errors import ModelError, PremoError

FloatArray = NDArray[np.float64]


@BilinearForm
def _stiffness(u: DiscreteField, v: DiscreteField, w: FormExtraParams) -> DiscreteField:
    eu, ev = sym_grad(u), sym_grad(v)
    return w.t * (2.0 * w.mu * ddot(eu, ev) + w.lam * trace(eu) * trace(ev))


@LinearForm
def _thermal(v: DiscreteField, w: FormExtraParams) -> DiscreteField:
    return w.t * w.c * w.theta * div(v)


@BilinearForm
def _mass(u: DiscreteField, v: DiscreteField, w: FormExtraParams) -> DiscreteField:
    return w.rt * dot(u, v)


class Elastic:
    """Assembled plane-stress stiffness of a discretisation with its clamps and springs."""

    def __init__(self, disc: Discretisation) -> None:
        mat = disc.netlist.material
        self.disc = disc
        basis = disc.vector
        lam = mat.E * mat.nu / (1.0 - mat.nu**2)
        mu = mat.E / (2.0 * (1.0 + mat.nu))
        stiffness = sp.csr_matrix(asm(_stiffness, basis, t=disc.qp(disc.thickness), lam=lam, mu=mu))
        for node, (kx, ky) in disc.netlist.springs:
            known(disc, node, "springs")
            mean = disc.region_mean(node)
            stiffness = stiffness + kx * (mean[0].T @ mean[0]) + ky * (mean[1].T @ mean[1])
        self.stiffness = sp.csr_matrix(stiffness)
        self.clamps = {a: disc.region_dofs(a, basis) for a in disc.netlist.anchors}
        fixed = np.unique(np.concatenate(list(self.clamps.values())))
        loose = unheld_beams(disc, fixed)
        if loose:
            raise ModelError(
                disc.netlist.source,
                "anchors",
                f"every beam held through the structure; beams {loose} are not connected to "
                "an anchor (a mechanism)",
            )
        self.free = np.setdiff1d(np.arange(basis.N), fixed)
        self._lu: spla.SuperLU | None = None

    @property
    def free_stiffness(self) -> sp.csc_matrix:
        """Stiffness restricted to the unclamped degrees of freedom."""
        return sp.csc_matrix(self.stiffness[self.free][:, self.free])

    def solve(self, rhs: FloatArray) -> FloatArray:
        """Displacements (N,) for the load vectors ``rhs`` (N,) with the anchors clamped."""
        if self._lu is None:
            try:
                self._lu = spla.splu(self.free_stiffness)
            except RuntimeError:
                raise ModelError(
                    self.disc.netlist.source,
                    "anchors",
                    "anchors that hold every beam; the stiffness is singular (a mechanism)",
                ) from None
        u = np.zeros_like(rhs)
        u[self.free] = self._lu.solve(rhs[self.free])
        return u

    def mass(self) -> sp.csr_matrix:
        """Consistent mass matrix, ``rho t`` per area."""
        rt = self.disc.qp(self.disc.netlist.material.density * self.disc.thickness)
        return sp.csr_matrix(asm(_mass, self.disc.vector, rt=rt))

    def thermal_load(self, theta_qp: FloatArray) -> FloatArray:
        """Load vector of the thermal strain for a rise ``theta_qp`` (elements, points)."""
        mat = self.disc.netlist.material
        c = mat.E * mat.alpha / (1.0 - mat.nu)
        return np.asarray(
            asm(
                _thermal, self.disc.vector, t=self.disc.qp(self.disc.thickness), c=c, theta=theta_qp
            )
        )


def known(disc: Discretisation, node: str, what: str) -> None:
    """Refuse a node that no beam touches."""
    if node not in disc.node_elements:
        raise ModelError(disc.netlist.source, what, f"a node on a beam, got {node!r}")


def temperatures(
    disc: Discretisation, temperature: float | HeatLoad | None
) -> tuple[FloatArray, HeatSolution | None]:
    """Rise at the quadrature points, and the heat solution where one was solved.

    With ``temperature`` None a beam's own ``temperature_rise`` holds in it and the others
    take the netlist's heat solution (or 0 without one); a :class:`HeatLoad` sets every beam.
    """
    beams = disc.netlist.beams
    owner = disc.mesh.owner
    if temperature is None:
        given = np.array([b.temperature_rise is not None for b in beams])
        rises = np.array([b.temperature_rise or 0.0 for b in beams])
    else:
        given = np.zeros(len(beams), dtype=bool)
        value = 0.0 if isinstance(temperature, HeatLoad) else float(temperature)
        if not np.isfinite(value):
            raise PremoError(f"temperature: expected a finite rise in K, got {temperature!r}")
        rises = np.full(len(beams), value)
    per_element = np.where(owner >= 0, rises[np.clip(owner, 0, None)], 0.0)
    uniform = disc.qp(per_element)
    load = temperature if isinstance(temperature, HeatLoad) else None
    if temperature is None and not given.all():
        load = heat_load(disc.netlist)
    if load is None:
        return uniform, None
    heat = solve_heat(disc, load)
    solved = np.asarray(disc.scalar.interpolate(heat.theta))
    keep = (owner >= 0) & given[np.clip(owner, 0, None)]
    return np.where(keep[:, None], uniform, solved), heat


def node_values(disc: Discretisation, field: FloatArray, basis_vector: bool) -> FloatArray:
    """Field interpolated at the netlist nodes: (2, k) for a vector field, (k,) scalar."""
    names = list(disc.node_elements)
    xy = np.array([disc.netlist.nodes[n] for n in names], dtype=float).T
    basis = disc.vector if basis_vector else disc.scalar
    out = basis.probes(disc.locate(xy)) @ field
    return np.asarray(out).reshape(2, -1) if basis_vector else np.asarray(out)


def region_means(disc: Discretisation, per_element: FloatArray) -> FloatArray:
    """Area-mean of an element-wise value over each node's region."""
    areas = disc.areas
    return np.array(
        [np.average(per_element[els], weights=areas[els]) for els in disc.node_elements.values()]
    )


def vertex_means(disc: Discretisation, per_element: FloatArray) -> FloatArray:
    """Area-mean of an element-wise value over the triangles around each vertex."""
    tri = disc.mesh.triangles
    weights = np.repeat(disc.areas[None, :], 3, axis=0)
    n = disc.mesh.points.shape[1]
    total = np.bincount(tri.ravel(), weights=(weights * per_element).ravel(), minlength=n)
    return np.asarray(total / np.bincount(tri.ravel(), weights=weights.ravel(), minlength=n))


def rotations(disc: Discretisation, u: FloatArray) -> dict[str, float]:
    g = disc.vector.interpolate(u).grad
    spin = 0.5 * (g[1, 0] - g[0, 1])
    per_element = (spin * disc.vector.dx).sum(axis=1) / disc.areas
    values = region_means(disc, per_element)
    return {n: float(v) for n, v in zip(disc.node_elements, values, strict=True)}
