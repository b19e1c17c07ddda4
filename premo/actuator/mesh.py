"""The points and two-node elements of a netlist's beams (shared by the frame and heat models).

Every beam is cut into its ``elements`` equal elements; the netlist's nodes are points of the
mesh, shared by every beam that starts or ends there, and each beam adds its interior points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from premo.actuator.netlist import Netlist

__all__ = ["Mesh", "build_mesh"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Mesh:
    """Points and elements of a netlist.

    Attributes
    ----------
    points : ndarray, shape (n, 2)
        Coordinates, m; the netlist's nodes first, in their order.
    node_index : dict of str to int
        Point of each netlist node.
    elements : ndarray of int, shape (m, 2)
        Start and end point of each element.
    beam : ndarray of int, shape (m,)
        The netlist beam each element belongs to.
    width, thickness : ndarray, shape (m,)
        Section of each element, m.
    beam_points : tuple of ndarray of int
        The points along each beam, from its start to its end.
    """

    points: FloatArray
    node_index: dict[str, int]
    elements: IntArray
    beam: IntArray
    width: FloatArray
    thickness: FloatArray
    beam_points: tuple[IntArray, ...]

    @property
    def lengths(self) -> FloatArray:
        """Element lengths, m."""
        d = self.points[self.elements[:, 1]] - self.points[self.elements[:, 0]]
        return np.asarray(np.hypot(d[:, 0], d[:, 1]))

    @property
    def directions(self) -> tuple[FloatArray, FloatArray]:
        """Cosine and sine of each element's axis."""
        d = self.points[self.elements[:, 1]] - self.points[self.elements[:, 0]]
        length = np.hypot(d[:, 0], d[:, 1])
        return d[:, 0] / length, d[:, 1] / length

    @property
    def area(self) -> FloatArray:
        """Cross-section of each element, m^2."""
        return self.width * self.thickness


def build_mesh(netlist: Netlist) -> Mesh:
    """Cut every beam of ``netlist`` into its elements."""
    names = list(netlist.nodes)
    index = {n: i for i, n in enumerate(names)}
    pts: list[FloatArray] = [np.array([netlist.nodes[n] for n in names], dtype=float)]
    count = len(names)
    elems: list[IntArray] = []
    beam_ids: list[IntArray] = []
    widths: list[FloatArray] = []
    thick: list[FloatArray] = []
    along: list[IntArray] = []
    for b, beam in enumerate(netlist.beams):
        n = beam.elements
        p0 = np.asarray(netlist.nodes[beam.start], dtype=float)
        p1 = np.asarray(netlist.nodes[beam.end], dtype=float)
        t = np.arange(1, n, dtype=float)[:, None] / n
        pts.append(p0 + t * (p1 - p0))
        chain = np.concatenate(
            [[index[beam.start]], np.arange(count, count + n - 1), [index[beam.end]]]
        ).astype(np.intp)
        count += n - 1
        along.append(chain)
        elems.append(np.stack([chain[:-1], chain[1:]], axis=1))
        beam_ids.append(np.full(n, b, dtype=np.intp))
        widths.append(np.full(n, beam.width))
        thick.append(np.full(n, beam.thickness))
    return Mesh(
        points=np.concatenate(pts),
        node_index=index,
        elements=np.concatenate(elems),
        beam=np.concatenate(beam_ids),
        width=np.concatenate(widths),
        thickness=np.concatenate(thick),
        beam_points=tuple(along),
    )
