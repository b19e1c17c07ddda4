"""Triangle mesh of an actuator outline: the union of its beam rectangles and anchor pads.

Each beam is a rectangle of its width along the segment between its nodes; at a joint the two
beams either side of the outer, reflex angle run on to their mitre line so that the corner
closes (by half the other beam's width at a right angle); free and anchored ends stop at their
node. Each anchor may carry a square pad (axis-aligned, centred on the node). Points are laid
on a structured grid per shape, the corners where shape outlines cross are added, points too
close to a kept one are dropped (shapes overlap at joints), and the Delaunay triangles whose
centroid lies outside every shape are removed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import Delaunay, cKDTree

from premo.errors import ModelError, PremoError

if TYPE_CHECKING:
    from premo.actuator.netlist import Netlist

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Points closer than this share of the local grid spacing are merged.
_MERGE = 0.45
#: Triangles may cross the outline by this share of the element size (gaps between beams
#: narrower than twice this are closed).
_SLIVER = 0.02


@dataclass(frozen=True)
class Rect:
    """An oriented rectangle: centre line from ``origin`` along ``axis`` for ``length``.

    ``lo`` and ``hi`` are where the rectangle starts and ends along the axis (``lo < 0`` or
    ``hi > length`` where the end runs on past a joint); ``beam`` is the beam index or -1 for
    an anchor pad; a pad is a square with ``axis = (1, 0)``.
    """

    origin: tuple[float, float]
    axis: tuple[float, float]
    length: float
    width: float
    lo: float
    hi: float
    beam: int

    def local(self, pts: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Axial and normal coordinates of points ``pts`` (2, n)."""
        d = pts - np.asarray(self.origin)[:, None]
        ax, ay = self.axis
        return ax * d[0] + ay * d[1], -ay * d[0] + ax * d[1]

    def contains(self, pts: FloatArray, tol: float) -> NDArray[np.bool_]:
        """Whether points lie in the rectangle grown by ``tol`` on every side."""
        s, r = self.local(pts)
        return (s >= self.lo - tol) & (s <= self.hi + tol) & (np.abs(r) <= self.width / 2 + tol)

    def depth(self, pts: FloatArray) -> FloatArray:
        """Signed distance of points into the rectangle: positive inside, minus the
        distance to it outside."""
        s, r = self.local(pts)
        inward = np.minimum(np.minimum(s - self.lo, self.hi - s), self.width / 2 - np.abs(r))
        ds = np.maximum(np.maximum(self.lo - s, s - self.hi), 0.0)
        dr = np.maximum(np.abs(r) - self.width / 2, 0.0)
        return np.where(inward >= 0, inward, -np.hypot(ds, dr))

    def corners(self) -> FloatArray:
        """The four corners, counter-clockwise, shape (2, 4)."""
        s = np.array([self.lo, self.hi, self.hi, self.lo])
        r = np.array([-1.0, -1.0, 1.0, 1.0]) * self.width / 2
        return self.to_global(s, r)

    def to_global(self, s: FloatArray, r: FloatArray) -> FloatArray:
        """Points of axial and normal coordinates ``s``, ``r``."""
        ax, ay = self.axis
        return np.vstack((self.origin[0] + ax * s - ay * r, self.origin[1] + ay * s + ax * r))


@dataclass(frozen=True)
class OutlineMesh:
    """Vertices ``points`` (2, n), counter-clockwise ``triangles`` (3, m), the shapes, and
    ``owner`` (m,): the beam index of each triangle, -1 in an anchor pad only."""

    points: FloatArray
    triangles: IntArray
    shapes: tuple[Rect, ...]
    owner: IntArray
    spacing: float


def outline(netlist: Netlist, anchor_pad: float | None = None) -> tuple[Rect, ...]:
    """Rectangles of the beams then the anchor pads of ``netlist``.

    Parameters
    ----------
    netlist : Netlist
    anchor_pad : float or None
        Side of the square pad around each anchor, m; None or 0 for none (beams clamped at
        their end faces through the node).
    """
    runs = _run_ons(netlist)
    shapes = []
    for i, b in enumerate(netlist.beams):
        p, q = np.asarray(netlist.nodes[b.start]), np.asarray(netlist.nodes[b.end])
        length = float(np.hypot(*(q - p)))
        if length <= 0.0:
            raise ModelError(netlist.source, f"beams[{i}]", "two distinct end nodes")
        axis = (q - p) / length
        shapes.append(
            Rect(
                (float(p[0]), float(p[1])),
                (float(axis[0]), float(axis[1])),
                length,
                b.width,
                -runs.get((b.start, i), 0.0),
                length + runs.get((b.end, i), 0.0),
                i,
            )
        )
    if anchor_pad:
        for a in netlist.anchors:
            x, y = netlist.nodes[a]
            half = anchor_pad / 2
            side = anchor_pad
            shapes.append(Rect((x - half, y), (1.0, 0.0), side, side, 0.0, side, -1))
    return tuple(shapes)


def _run_ons(netlist: Netlist) -> dict[tuple[str, int], float]:
    """How far each beam end runs on past its node, m, keyed by (node, beam).

    Around a joint only the two beams on either side of a reflex gap (over 180 degrees
    between angularly consecutive beams) leave a notch on the outer side; each runs on to
    the mitre line with the other: half the other's width at a right angle or sharper,
    nothing straight on. Anchored and free ends stop at their node.
    """
    incident: dict[str, list[int]] = {}
    for i, b in enumerate(netlist.beams):
        incident.setdefault(b.start, []).append(i)
        incident.setdefault(b.end, []).append(i)
    out: dict[tuple[str, int], float] = {}
    for node, beams in incident.items():
        if node in netlist.anchors or len(beams) < 2:
            continue
        here = np.asarray(netlist.nodes[node], dtype=float)
        angles = []
        for i in beams:
            beam = netlist.beams[i]
            far = beam.end if beam.start == node else beam.start
            there = np.asarray(netlist.nodes[far], dtype=float)
            angles.append(float(np.arctan2(*(there - here)[::-1])))
        order = np.argsort(angles)
        sorted_angles = np.asarray(angles)[order]
        gaps = np.diff(np.append(sorted_angles, sorted_angles[0] + 2 * np.pi))
        k = int(np.argmax(gaps))
        if gaps[k] <= np.pi:
            continue
        one, other = beams[int(order[k])], beams[int(order[(k + 1) % len(beams)])]
        between = 2 * np.pi - gaps[k]  # the angle between the two beams, below pi
        mitre = 1.0 if between <= np.pi / 2 else 1.0 / np.tan(between / 2)
        out[(node, one)] = netlist.beams[other].width / 2 * mitre
        out[(node, other)] = netlist.beams[one].width / 2 * mitre
    return out


def _grid(shape: Rect, h: float, split: int) -> tuple[FloatArray, FloatArray, float]:
    """Outline points (each side in ``split`` times finer steps), inner grid points, and the
    grid step of a shape."""
    n_s = max(1, int(np.ceil((shape.hi - shape.lo) / h - 1e-9)))
    n_r = max(1, int(np.ceil(shape.width / h - 1e-9)))
    s = np.linspace(shape.lo, shape.hi, n_s + 1)
    r = np.linspace(-shape.width / 2, shape.width / 2, n_r + 1)
    ss, rr = np.meshgrid(s[1:-1], r[1:-1], indexing="ij")
    inner = shape.to_global(ss.ravel(), rr.ravel())
    s_fine = np.linspace(shape.lo, shape.hi, n_s * split + 1)
    r_fine = np.linspace(-shape.width / 2, shape.width / 2, n_r * split + 1)[1:-1]
    half = shape.width / 2
    ends = np.ones_like(r_fine)
    outline_s = np.concatenate([s_fine, s_fine, shape.lo * ends, shape.hi * ends])
    outline_r = np.concatenate([np.full_like(s_fine, -half), np.full_like(s_fine, half)])
    outline_r = np.concatenate([outline_r, r_fine, r_fine])
    step = min((shape.hi - shape.lo) / n_s, shape.width / n_r)
    return shape.to_global(outline_s, outline_r), inner, step


def _crossings(shapes: tuple[Rect, ...]) -> FloatArray:
    """Points where the outlines of two shapes cross, shape (2, k)."""
    segs: list[tuple[FloatArray, FloatArray]] = []
    for sh in shapes:
        c = sh.corners()
        segs.extend((c[:, i], c[:, (i + 1) % 4]) for i in range(4))
    a = np.array([s[0] for s in segs])
    d = np.array([s[1] - s[0] for s in segs])
    i, j = np.triu_indices(len(segs), 1)
    den = d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0]
    ok = np.abs(den) > 1e-12 * np.hypot(*d[i].T) * np.hypot(*d[j].T)
    i, j, den = i[ok], j[ok], den[ok]
    w = a[j] - a[i]
    t = (w[:, 0] * d[j, 1] - w[:, 1] * d[j, 0]) / den
    u = (w[:, 0] * d[i, 1] - w[:, 1] * d[i, 0]) / den
    hit = (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    return (a[i[hit]] + t[hit, None] * d[i[hit]]).T


def _merge(
    points: FloatArray, radius: FloatArray, shapes: tuple[Rect, ...], tol: float
) -> NDArray[np.bool_]:
    """Keep points in order, dropping each one within ``radius`` of an earlier kept point
    through the outline (never across a gap between two shapes)."""
    keep = np.ones(points.shape[1], dtype=bool)
    tree = cKDTree(points.T)
    pairs = tree.query_pairs(float(radius.max()), output_type="ndarray")
    if len(pairs):
        a, b = points[:, pairs[:, 0]], points[:, pairs[:, 1]]
        close = np.hypot(*(a - b)) < np.minimum(radius[pairs[:, 0]], radius[pairs[:, 1]])
        close &= inside(shapes, (a + b) / 2, tol)
        pairs = np.sort(pairs[close], axis=1)
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        for i, j in pairs:
            if keep[i]:
                keep[j] = False
    return keep


def inside(shapes: tuple[Rect, ...], pts: FloatArray, tol: float) -> NDArray[np.bool_]:
    """Whether points lie in the union of ``shapes`` grown by ``tol``."""
    hit = np.zeros(pts.shape[1], dtype=bool)
    for sh in shapes:
        hit |= sh.contains(pts, tol)
    return hit


def _owners(shapes: tuple[Rect, ...], pts: FloatArray, tol: float) -> IntArray:
    """The beam whose centre line is nearest among those containing each point; -1 if none."""
    best = np.full(pts.shape[1], np.inf)
    owner = np.full(pts.shape[1], -1, dtype=np.int64)
    for sh in shapes:
        if sh.beam < 0:
            continue
        s, r = sh.local(pts)
        gap = np.hypot(np.clip(s, 0.0, sh.length) - s, r)
        better = sh.contains(pts, tol) & (gap < best)
        best[better] = gap[better]
        owner[better] = sh.beam
    return owner


def mesh_outline(shapes: tuple[Rect, ...], element_size: float) -> OutlineMesh:
    """Triangulate the union of ``shapes`` with elements of about ``element_size`` (m).

    Where two shapes come closer than the element size, Delaunay triangles can span the gap;
    the outlines are then laid with finer steps until every triangle lies inside or outside
    the union to within 2 % of the element size (narrower gaps are closed).
    """
    h = float(element_size)
    if not np.isfinite(h) or h <= 0:
        raise PremoError(f"element_size: expected a positive length, got {element_size!r}")
    for split in (1, 2, 4, 8, 16):
        points, tri, clean = _triangulate(shapes, h, split)
        if clean:
            break
    else:
        raise PremoError(
            f"element_size: expected a size that resolves the gaps between beams, got {h!r}"
        )
    tol = 1e-9 * h
    used, tri = np.unique(tri, return_inverse=True)
    tri = tri.reshape(3, -1)
    points = points[:, used]
    owner = _owners(shapes, points[:, tri].mean(axis=1), tol)
    return OutlineMesh(np.ascontiguousarray(points), np.ascontiguousarray(tri), shapes, owner, h)


def _triangulate(
    shapes: tuple[Rect, ...], h: float, split: int
) -> tuple[FloatArray, IntArray, bool]:
    """Points, counter-clockwise triangles inside the union, and whether no triangle
    straddles the outline."""
    grids = [_grid(sh, h, split) for sh in shapes]
    smallest = min(g[2] for g in grids)
    tol = 1e-9 * smallest
    cross = _crossings(shapes)
    # a crossing strictly inside another shape is an interior point and adds nothing
    cross = cross[:, ~_strictly_inside(shapes, cross, tol)] if cross.size else cross.reshape(2, 0)
    parts = [cross]
    radii = [np.full(cross.shape[1], _MERGE * smallest / split)]
    parts += [g[0] for g in grids]
    radii += [np.full(g[0].shape[1], _MERGE * g[2] / split) for g in grids]
    parts += [g[1] for g in grids]
    radii += [np.full(g[1].shape[1], _MERGE * g[2]) for g in grids]
    points = np.hstack(parts)
    points = points[:, _merge(points, np.concatenate(radii), shapes, tol)]
    tri = Delaunay(points.T).simplices.T.astype(np.int64)
    p0, p1, p2 = (points[:, tri[k]] for k in range(3))
    area = 0.5 * ((p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]))
    solid = np.abs(area) > 1e-8 * smallest**2
    kept = inside(shapes, (p0 + p1 + p2) / 3, tol) & solid
    # a kept triangle may not reach out of the union, nor a dropped one into it, by more
    # than a sliver (the run-on of a beam end past another beam's edge leaves slivers)
    sliver = _SLIVER * h
    loose = np.zeros(kept.shape, dtype=bool)
    for m in ((p0 + p1) / 2, (p1 + p2) / 2, (p2 + p0) / 2):
        depth = np.max([sh.depth(m) for sh in shapes], axis=0)
        loose |= (kept & (depth < -sliver)) | (~kept & solid & (depth > sliver))
    tri = tri[:, kept]
    flip = area[kept] < 0
    tri[1:, flip] = tri[:0:-1, flip]
    return points, tri, not loose.any()


def _strictly_inside(shapes: tuple[Rect, ...], pts: FloatArray, tol: float) -> NDArray[np.bool_]:
    hit = np.zeros(pts.shape[1], dtype=bool)
    for sh in shapes:
        hit |= sh.contains(pts, -tol)
    return hit


def default_size(shapes: tuple[Rect, ...], elements: int | None) -> float:
    """Element size for about ``elements`` triangles, or half the narrowest beam if None."""
    narrowest = min(sh.width for sh in shapes if sh.beam >= 0)
    if elements is None:
        return narrowest / 2
    if elements < 1:
        raise PremoError(f"elements: expected a positive count, got {elements}")
    spans = np.array([[sh.hi - sh.lo, sh.width] for sh in shapes])

    def count(h: float) -> float:
        # two triangles per grid cell; overlaps at joints are small
        return float(2 * np.sum(np.ceil(spans[:, 0] / h) * np.ceil(spans[:, 1] / h)))

    lo, hi = 1e-6 * float(spans.min()), float(spans.max())
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if count(mid) > elements else (lo, mid)
    return float(hi)
