"""In-plane vibration modes of a netlist's frame: ``K phi = omega^2 M phi``.

The generalized symmetric eigenproblem of the free block of the stiffness and the consistent
mass (:mod:`premo.actuator.frame`), solved densely (``scipy.linalg.eigh``) for small frames
and by shift-invert Lanczos about 0 (``scipy.sparse.linalg.eigsh``) for large ones. With
``prestress=True`` the stiffness includes the geometric stiffness of the thermal axial forces
(hot compressed beams vibrate lower).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from premo.actuator import frame
from premo.actuator.mesh import FloatArray
from premo.actuator.netlist import Netlist
from premo.actuator.statics import DENSE_LIMIT, FrameModel

__all__ = ["Modes", "modes"]


@dataclass(frozen=True)
class Modes:
    """Natural frequencies and mode shapes.

    Attributes
    ----------
    model : FrameModel
    frequencies : ndarray, shape (k,)
        Hz, ascending.
    shapes : ndarray, shape (k, 3n)
        Mass-normalized mode shapes ``(u_x, u_y, theta_z)`` per mesh point; the sign is
        chosen so that the largest translation is positive.
    """

    model: FrameModel
    frequencies: FloatArray
    shapes: FloatArray

    def node_shapes(self) -> dict[str, list[list[float]]]:
        """Each netlist node's ``[u_x, u_y]`` in every mode, scaled so that the largest
        translation of each mode is 1."""
        out: dict[str, list[list[float]]] = {}
        scale = np.max(np.abs(self.translations()), axis=(1, 2))
        for node, i in self.model.mesh.node_index.items():
            out[node] = [
                [float(s[3 * i] / c), float(s[3 * i + 1] / c)]
                for s, c in zip(self.shapes, scale, strict=True)
            ]
        return out

    def translations(self) -> FloatArray:
        """``(u_x, u_y)`` of every mesh point in every mode, shape (k, n, 2)."""
        n = len(self.model.mesh.points)
        return self.shapes.reshape(len(self.shapes), n, 3)[:, :, :2]


def modes(netlist: Netlist | FrameModel, count: int = 6, prestress: bool = False) -> Modes:
    """The lowest ``count`` modes of a netlist (or of an assembled model).

    Parameters
    ----------
    netlist : Netlist or FrameModel
    count : int
        Number of modes (at most the number of free DOFs).
    prestress : bool
        Include the geometric stiffness of the thermal axial forces.

    Returns
    -------
    Modes
    """
    model = netlist if isinstance(netlist, FrameModel) else FrameModel(netlist)
    free = model.free
    k = model.k_free
    if prestress:
        axial = model.static().axial
        kg = frame.geometric_stiffness(model.mesh, axial)
        k = sp.csc_matrix(k + kg[free][:, free])
    m_full = frame.mass_matrix(model.mesh, model.netlist.material.density)
    m = sp.csc_matrix(m_full[free][:, free])
    count = max(1, min(int(count), len(free)))
    # rotations in units of the element length: translations and rotations then have
    # stiffness and mass entries of one scale (unscaled, dense eigh loses ~1e-5 relative)
    scale = np.ones(3 * len(model.mesh.points))
    scale[2::3] = 1.0 / float(np.mean(model.mesh.lengths))
    d = sp.diags(scale[free])
    k = sp.csc_matrix(d @ k @ d)
    m = sp.csc_matrix(d @ m @ d)
    if len(free) <= DENSE_LIMIT or count >= len(free) - 1:
        # the whole spectrum: LAPACK's subset drivers lose ~1e-4 on the lowest modes here
        lam, vec = sla.eigh(k.toarray(), m.toarray())
        lam, vec = lam[:count], vec[:, :count]
    else:
        lam, vec = spla.eigsh(k, k=count, M=m, sigma=0.0, which="LM")
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
    shapes = np.zeros((count, 3 * len(model.mesh.points)))
    shapes[:, free] = vec.T * scale[free]
    # a deterministic sign: the largest translation of each mode points positive
    trans = shapes.reshape(count, -1, 3)[:, :, :2].reshape(count, -1)
    big = np.argmax(np.abs(trans), axis=1)
    signs = np.sign(trans[np.arange(count), big])
    shapes *= np.where(signs == 0, 1.0, signs)[:, None]
    freqs = np.sqrt(np.maximum(lam, 0.0)) / (2.0 * np.pi)
    return Modes(model, freqs, shapes)
