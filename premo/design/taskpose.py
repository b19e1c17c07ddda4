"""Relative poses of a task's frames, enclosed from one parameter vector.

A step compares a *moving* frame ``B`` (the part, or the part held in the tool) with a
*reference* frame ``A`` (the tool, or the part it goes into): ``T = T_A^-1 T_B``, written
in ``A``'s axes. Both poses are computed from the same parameter vector (the chain's
parameters and the frames' own, :class:`~premo.design.taskfile.Task`), so a joint both
frames ride on is the same joint in both. The relative pose is composed from the frames'
common link on, so the elements up to it cancel exactly (they are not even evaluated);
the sum of the two absolute bounds counts them twice.

The error is ``t - t_nominal`` (model length unit) and the rotation vector (rad) of
``R R_nominal^T``, in ``A``'s axes: six components. :func:`error_bound` encloses them
(the natural extension intersected with the mean-value form, and the interval Jacobian for
the sensitivity); :func:`sampled_errors` evaluates them on float samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.analysis.bounds import _rotation_vector
from premo.analysis.forms import as_interval
from premo.design.taskspec import Frame, Step, Task
from premo.interval import Interval, dual, sets
from premo.interval import arithmetic as ar
from premo.interval import elementary as el
from premo.interval.ctx import Context, fp, iv
from premo.kinematics import joints as J
from premo.kinematics.model import Configurations

__all__ = ["ErrorBound", "Path", "error_bound", "pair", "sampled_errors", "world"]

#: a frame as a chain link (``"base"``, ``"tool"`` or a joint name) and offsets along it
Path = tuple[str, tuple[Frame, ...]]


def world() -> Path:
    """The world frame (for absolute poses)."""
    return ("base", ())


def pair(task: Task, step: Step) -> tuple[Path, Path]:
    """The reference and the moving frame of a step (see the module docstring)."""
    part = task.parts[step.part]
    if step.into is None:  # move, pick: the part against the tool
        return (task.tool.on, (task.tool,)), (part.on, (part,))
    held = (task.tool.on, (task.tool, task.grasps[step.part]))
    target = task.parts[step.into]
    return (target.on, (target,)), held


def _offset(ctx: Context, X: Any, column: int) -> tuple[J.Mat, J.Vec]:
    """``Trans(p) Rz Ry Rx`` from the six columns of a frame."""
    rot = J.identity()
    for axis in (2, 1, 0):
        w = [1.0 if i == axis else 0.0 for i in range(3)]
        r, _ = J.rotation_from_axis_angle(ctx, w, X[..., column + 3 + axis])
        rot = J.matmul(rot, r)
    return rot, [X[..., column + i] for i in range(3)]


def _link(task: Task, link: str) -> tuple[int, int | str | None]:
    """A frame's link as the chain names it, with its rank along the chain."""
    names = task.chain.model.joint_names
    if link == "base":
        return -1, None
    if link == "tool":
        return len(names), "tool"
    return names.index(link), names.index(link)


def _relative(
    task: Task, ctx: Context, X: Any, Q: Any, paths: tuple[Path, Path]
) -> tuple[J.Mat, J.Vec]:
    """``T_A^-1 T_B`` as ``(R_A^T R_B, R_A^T (t_B - t_A))``, both poses taken from the
    frames' common link on (:meth:`~premo.kinematics.chain.Chain.link_transform`): the
    elements up to it are the same for both and cancel exactly."""
    links = [_link(task, link) for link, _ in paths]
    common = min(links, key=lambda rank_link: rank_link[0])[1]
    poses = []
    for (_, offsets), (_, link) in zip(paths, links, strict=True):
        g = task.chain.link_transform(ctx, X, Q, common, link)
        for frame in offsets:
            g = J.compose(g, _offset(ctx, X, frame.column))
        poses.append(g)
    (ra, ta), (rb, tb) = poses
    rt = [[ra[k][i] for k in range(3)] for i in range(3)]
    return J.matmul(rt, rb), J.matvec(rt, [J.sub(tb[i], ta[i]) for i in range(3)])


def _outputs(
    task: Task, ctx: Context, X: Any, Q: Any, paths: tuple[Path, Path], nominal: Any
) -> list[Any]:
    """Position error (3), the skew part (3) and the trace of ``D = R R_nom^T``."""
    rot, t = _relative(task, ctx, X, Q, paths)
    r_nom, t_nom = nominal
    d = [
        [
            J.add(
                J.add(J.mul(rot[i][0], r_nom[j][0]), J.mul(rot[i][1], r_nom[j][1])),
                J.mul(rot[i][2], r_nom[j][2]),
            )
            for j in range(3)
        ]
        for i in range(3)
    ]
    skew = [(d[2][1] - d[1][2]) * 0.5, (d[0][2] - d[2][0]) * 0.5, (d[1][0] - d[0][1]) * 0.5]
    return [*(J.sub(t[i], t_nom[i]) for i in range(3)), *skew, d[0][0] + d[1][1] + d[2][2]]


def nominal_pose(
    task: Task, Q: Configurations, paths: tuple[Path, Path]
) -> tuple[list[list[float]], list[float]]:
    """The relative pose at the nominal parameters (floats)."""
    rot, t = _relative(task, fp, task.nominal()[None], Q.internal, paths)

    def scalar(v: Any) -> float:
        return float(np.asarray(v, dtype=np.float64).reshape(-1)[0])

    return [[scalar(v) for v in row] for row in rot], [scalar(v) for v in t]


#: directions of the support lines that bound the lateral radius
DIRECTIONS = 64


@dataclass(frozen=True)
class ErrorBound:
    """Guaranteed error of a relative pose over a parameter box.

    Attributes
    ----------
    errors : Interval, shape (6,)
        ``x y z`` (model length unit) and the rotation vector ``rx ry rz`` (rad).
    first_order : ndarray, shape (6, n)
        ``|J_ij| w_j``: component ``i``'s share from column ``j`` (0 for exact columns).
    radius : float
        Upper bound of ``sqrt(x^2 + y^2)``, at most the corner of the ``x, y`` box.
    """

    errors: Interval
    first_order: npt.NDArray[np.float64]
    radius: float = float("inf")

    def __post_init__(self) -> None:
        corner = ar.sqrt(ar.add(ar.sqr(self.errors[0]), ar.sqr(self.errors[1])))
        object.__setattr__(self, "radius", min(self.radius, float(corner.hi)))


def _support_radius(
    jac: list[Any], fc: list[Interval], box: Interval, centre: Interval, free: list[int]
) -> float:
    """Upper bound of the lateral radius from support lines ``u_k . (x, y) <= h_k``.

    Each ``h_k`` is the mean-value form of ``u_k . e`` (its Jacobian ``u_x J_x + u_y J_y``
    keeps what a parameter does to x and to y together), so the polygon they cut is much
    closer to the reachable set than the ``x, y`` box. A point at radius ``R`` lies within
    ``pi / K`` of some ``u_k``, so ``R |u_k| cos(pi / K) <= h_k``.
    """
    if jac[0] is None and jac[1] is None:
        return float("inf")
    theta = 2.0 * np.pi * np.arange(DIRECTIONS) / DIRECTIONS
    ux, uy = np.cos(theta), np.sin(theta)
    zero = Interval(np.zeros((len(free), 1)), np.zeros((len(free), 1)))
    jx, jy = (zero if j is None else j for j in jac[:2])
    ju = ar.add(ar.mul(jx, ux), ar.mul(jy, uy))  # (m, K)
    (term,) = dual.linear_terms([ju], box, centre, free)
    assert term is not None
    h = ar.add(ar.add(ar.mul(fc[0], ux), ar.mul(fc[1], uy)), term).hi
    norm = ar.sqrt(ar.add(ar.sqr(Interval(ux, ux)), ar.sqr(Interval(uy, uy)))).lo.min()
    # the float directions are within a few ulps of the exact ones: a margin of 1e-12 rad
    gap = el.cos(Interval(np.pi / DIRECTIONS + 1e-12, np.pi / DIRECTIONS + 1e-12)).lo
    return float(ar.div(Interval(h.max(), h.max()), ar.mul(norm, gap)).hi)


def error_bound(
    task: Task,
    Q: Configurations,
    paths: tuple[Path, Path],
    lo: npt.NDArray[np.float64],
    hi: npt.NDArray[np.float64],
) -> ErrorBound:
    """Enclose the six error components for parameters anywhere in ``[lo, hi]`` (n,)."""
    nominal = nominal_pose(task, Q, paths)
    box = Interval(lo[None, :], hi[None, :])
    qi = Interval(Q.lo, Q.hi)

    def f(ctx: Context, X: Any) -> list[Any]:
        return _outputs(task, ctx, X, qi, paths, nominal)

    n = task.chain.n_parameters
    chain_free = task.chain.free_columns(Interval(box.lo[:, :n], box.hi[:, :n]))
    own = [int(c) for c in np.flatnonzero(task.toleranced() & (hi > lo)) if c >= n]
    free = chain_free + own
    mask = np.zeros(len(lo), dtype=bool)
    mask[free] = True
    mid = sets.mid(box)
    centre = Interval(np.where(mask, mid, box.lo), np.where(mask, mid, box.hi))
    nat = [as_interval(o, (1,)) for o in f(iv, box)]
    fc = [as_interval(o, (1,)) for o in f(iv, centre)]
    mv, jac = dual.mean_value(f, box, centre, free, (1,), fc)
    out = [sets.intersection(a, b) for a, b in zip(nat, mv, strict=True)]
    rv = _rotation_vector(iv.stack(out[3:6], axis=-1), out[6])[0]
    errors = iv.stack([*(o[0] for o in out[:3]), *(rv[i] for i in range(3))], axis=-1)
    first = np.zeros((6, len(lo)))
    widths = hi - lo
    for i, dx in enumerate(jac[:6]):
        if dx is not None:
            first[i, free] = ar.mag(dx)[:, 0] * widths[free]
    radius = _support_radius(jac, fc, box, centre, free) if free else float("inf")
    return ErrorBound(errors, first, radius)


def sampled_errors(
    task: Task, Q: Configurations, paths: tuple[Path, Path], X: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """The six error components for float parameter samples ``X`` (S, n): shape (S, 6)."""
    nominal = nominal_pose(task, Q, paths)
    out = _outputs(task, fp, X, Q.internal, paths, nominal)
    e = np.stack(np.broadcast_arrays(*out[:3], np.zeros(len(X))), axis=-1)[:, :3]
    s = np.stack(np.broadcast_arrays(*out[3:6], np.zeros(len(X))), axis=-1)[:, :3]
    trace = np.broadcast_to(out[6], (len(X),))
    norm = np.linalg.norm(s, axis=-1)
    angle = np.arctan2(norm, (trace - 1.0) / 2.0)
    factor = np.where(norm > 0, angle / np.where(norm > 0, norm, 1.0), 1.0)
    return np.concatenate([e, s * factor[:, None]], axis=-1)


def draw(
    task: Task,
    lo: npt.NDArray[np.float64],
    hi: npt.NDArray[np.float64],
    samples: int,
    rng: np.random.Generator,
    distribution: str = "normal",
) -> npt.NDArray[np.float64]:
    """Parameter samples (S, n): each toleranced column a normal with its tolerance at
    +/- 3 sigma (thesis eq. 3.8), or uniform over it; the others at their nominal."""
    centre = np.clip(task.nominal(), lo, hi)
    half = (hi - lo) / 2
    if distribution == "uniform":
        u = rng.uniform(-1.0, 1.0, (samples, len(lo)))
        X = (lo + hi) / 2 + u * half
    else:
        X = centre + rng.standard_normal((samples, len(lo))) * half / 3.0
    active = task.toleranced() & (hi > lo)
    return np.where(active, X, centre)


def corners(
    lo: npt.NDArray[np.float64], hi: npt.NDArray[np.float64], columns: Sequence[int]
) -> npt.NDArray[np.float64]:
    """Every corner of the box in ``columns`` (at most 2**12; the midpoint elsewhere)."""
    cols = list(columns)[:12]
    grid = np.array(np.meshgrid(*[[0.0, 1.0]] * len(cols))).reshape(len(cols), -1).T
    X = np.repeat(((lo + hi) / 2)[None], len(grid), axis=0)
    X[:, cols] = lo[cols] + grid * (hi - lo)[cols]
    return X
