"""The 2-D Euler-Bernoulli frame: element matrices and their sparse assembly.

Each mesh point carries three degrees of freedom ``(u_x, u_y, theta_z)``; each element is a
two-node beam with linear axial and cubic (Hermite) transverse interpolation. In the element
axes (``x'`` along the beam, depth = the in-plane width ``w``, ``A = w t``,
``I = t w^3 / 12``):

- stiffness ``EA/L`` axially and the classical ``EI/L^3 [12, 6L, 4L^2, ...]`` in bending;
- consistent mass ``rho A L / 6 [2 1; 1 2]`` axially and ``rho A L / 420 [156, 22L, ...]``
  transversely (rotary inertia neglected, as in Euler-Bernoulli theory);
- geometric stiffness of an axial force ``N`` (tension positive),
  ``N / (30 L) [36, 3L, 4L^2, ...]``: compression softens the bending stiffness;
- thermal strain ``alpha dT`` as the equivalent nodal forces ``EA alpha dT [-1, 0, 0, 1, 0,
  0]`` (a uniform rise through the section: no thermal bending).

Every function works on all elements at once (arrays of shape ``(m, 6, 6)``), and
:func:`assemble` sums them into a ``scipy.sparse`` matrix of shape ``(3n, 3n)``.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from premo.actuator.mesh import Mesh

__all__ = [
    "assemble",
    "element_dofs",
    "geometric_stiffness",
    "mass_matrix",
    "rotations",
    "stiffness_matrix",
    "thermal_load",
]

FloatArray = NDArray[np.float64]


def rotations(mesh: Mesh) -> FloatArray:
    """Global-to-local rotations of every element, shape (m, 6, 6)."""
    c, s = mesh.directions
    r = np.zeros((len(c), 6, 6))
    for k in (0, 3):
        r[:, k, k] = c
        r[:, k, k + 1] = s
        r[:, k + 1, k] = -s
        r[:, k + 1, k + 1] = c
        r[:, k + 2, k + 2] = 1.0
    return r


def element_dofs(mesh: Mesh) -> NDArray[np.intp]:
    """Global degrees of freedom of every element, shape (m, 6)."""
    pts = np.repeat(mesh.elements, 3, axis=1)
    return np.asarray(3 * pts + np.tile(np.arange(3), 2), dtype=np.intp)


def _local_stiffness(ea: FloatArray, ei: FloatArray, length: FloatArray) -> FloatArray:
    a = ea / length
    b = 12.0 * ei / length**3
    c = 6.0 * ei / length**2
    d = 4.0 * ei / length
    e = 2.0 * ei / length
    k = np.zeros((len(length), 6, 6))
    k[:, 0, 0] = k[:, 3, 3] = a
    k[:, 0, 3] = k[:, 3, 0] = -a
    k[:, 1, 1] = k[:, 4, 4] = b
    k[:, 1, 4] = k[:, 4, 1] = -b
    k[:, 1, 2] = k[:, 2, 1] = k[:, 1, 5] = k[:, 5, 1] = c
    k[:, 4, 2] = k[:, 2, 4] = k[:, 4, 5] = k[:, 5, 4] = -c
    k[:, 2, 2] = k[:, 5, 5] = d
    k[:, 2, 5] = k[:, 5, 2] = e
    return k


def _bending_block(length: FloatArray, entries: tuple[float, ...]) -> FloatArray:
    """A symmetric transverse block ``[v1, t1, v2, t2]`` from the six distinct entries
    ``(vv, vt, tt, vv', vt', tt')`` scaled by powers of L, placed at DOFs 1, 2, 4, 5."""
    vv, vt, tt, vv2, vt2, tt2 = entries
    ln = length
    blk = np.zeros((len(ln), 6, 6))
    idx = (1, 2, 4, 5)
    m = [
        [vv * ln**0, vt * ln, vv2 * ln**0, -vt2 * ln],
        [vt * ln, tt * ln**2, vt2 * ln, tt2 * ln**2],
        [vv2 * ln**0, vt2 * ln, vv * ln**0, -vt * ln],
        [-vt2 * ln, tt2 * ln**2, -vt * ln, tt * ln**2],
    ]
    for i, gi in enumerate(idx):
        for j, gj in enumerate(idx):
            blk[:, gi, gj] = m[i][j]
    return blk


def _globalize(local: FloatArray, rot: FloatArray) -> FloatArray:
    return np.asarray(rot.transpose(0, 2, 1) @ local @ rot)


def assemble(mesh: Mesh, blocks: FloatArray) -> sp.csc_matrix:
    """Sum element matrices (global axes, shape (m, 6, 6)) into a sparse (3n, 3n) matrix."""
    dofs = element_dofs(mesh)
    rows = np.repeat(dofs, 6, axis=1).ravel()
    cols = np.tile(dofs, (1, 6)).ravel()
    n = 3 * len(mesh.points)
    return sp.csc_matrix(sp.coo_matrix((blocks.ravel(), (rows, cols)), shape=(n, n)))


def element_stiffness(mesh: Mesh, modulus: float) -> FloatArray:
    """Element stiffness matrices in global axes, shape (m, 6, 6)."""
    ei = modulus * mesh.thickness * mesh.width**3 / 12.0
    return _globalize(_local_stiffness(modulus * mesh.area, ei, mesh.lengths), rotations(mesh))


def stiffness_matrix(mesh: Mesh, modulus: float) -> sp.csc_matrix:
    """The assembled elastic stiffness, N/m (and N, N m for rotations)."""
    return assemble(mesh, element_stiffness(mesh, modulus))


def mass_matrix(mesh: Mesh, density: float) -> sp.csc_matrix:
    """The assembled consistent mass matrix, kg."""
    length = mesh.lengths
    m = density * mesh.area * length
    blk = _bending_block(length, (156.0, 22.0, 4.0, 54.0, 13.0, -3.0)) / 420.0
    blk[:, 0, 0] = blk[:, 3, 3] = 2.0 / 6.0
    blk[:, 0, 3] = blk[:, 3, 0] = 1.0 / 6.0
    return assemble(mesh, _globalize(blk * m[:, None, None], rotations(mesh)))


def geometric_stiffness(mesh: Mesh, axial: FloatArray) -> sp.csc_matrix:
    """The assembled geometric stiffness of the element axial forces ``axial`` (N, tension
    positive): adding it to the elastic stiffness gives the second-order stiffness."""
    length = mesh.lengths
    blk = _bending_block(length, (36.0, 3.0, 4.0, -36.0, -3.0, -1.0))
    blk *= (axial / (30.0 * length))[:, None, None]
    return assemble(mesh, _globalize(blk, rotations(mesh)))


def thermal_load(mesh: Mesh, modulus: float, alpha: float, rises: FloatArray) -> FloatArray:
    """Equivalent nodal forces of the thermal strain ``alpha * rises`` (per element, K),
    shape (3n,)."""
    c, s = mesh.directions
    p = modulus * mesh.area * alpha * np.asarray(rises, dtype=float)
    f = np.zeros(3 * len(mesh.points))
    e0, e1 = mesh.elements[:, 0], mesh.elements[:, 1]
    np.add.at(f, 3 * e0, -p * c)
    np.add.at(f, 3 * e0 + 1, -p * s)
    np.add.at(f, 3 * e1, p * c)
    np.add.at(f, 3 * e1 + 1, p * s)
    return f


def axial_forces(
    mesh: Mesh, modulus: float, alpha: float, u: FloatArray, rises: FloatArray
) -> FloatArray:
    """Axial force of every element, N (tension positive): ``EA (elongation / L - alpha
    dT)``."""
    c, s = mesh.directions
    e0, e1 = mesh.elements[:, 0], mesh.elements[:, 1]
    du = u[3 * e1] - u[3 * e0]
    dv = u[3 * e1 + 1] - u[3 * e0 + 1]
    strain = (c * du + s * dv) / mesh.lengths
    return np.asarray(modulus * mesh.area * (strain - alpha * np.asarray(rises, dtype=float)))
