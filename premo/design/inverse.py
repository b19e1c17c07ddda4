"""Set-valued inverse kinematics of a model (thesis 6.3.1): pave the unknowns' space.

Unknowns are joint values and/or chain parameters (shared named parameters such as link
lengths); every other parameter is a nuisance parameter held as its model interval, and a
joint's encoder tolerance stays on top of its unknown value. The chain's code, written once
against an arithmetic context, is traced here into the expression graph of
:mod:`premo.design.graph` (by the context of :mod:`premo.design.trace`, whose operations
build graph nodes), so that the paving engine gets the natural form, the mean-value form and
the forward-backward contractor of the very same kinematics. Tracing needs exact joint axes
(the graph has no square root for the normalisation); a model with uncertain axes is paved
with the chain's own interval and mean-value evaluations instead (plain and centered modes).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.design import graph
from premo.design.contractors import InverseProblem
from premo.design.paving import Paving, ProgressCallback, StopCallback, pave
from premo.design.trace import NodeVector, NotTraceable, graph_ctx, renumber, simplify
from premo.errors import PremoError
from premo.interval import Interval, dual, sets
from premo.interval import arithmetic as ar
from premo.interval.ctx import Context, fp, iv
from premo.kinematics.chain import Chain
from premo.kinematics.compliance import joint_ranges
from premo.units import angle_factor

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class InverseSetup:
    """An inverse problem on a chain: unknown columns, search box, target, functions."""

    names: tuple[str, ...]
    units: tuple[str, ...]
    search_box: Interval
    target: Interval
    axes: tuple[int, ...]
    inclusion: Any
    centered: Any
    separate: Any | None
    sample: Any = None


def _unknown_columns(chain: Chain, names: Sequence[str]) -> list[tuple[str, int, float, str]]:
    """(kind, parameter column, scale model->internal, unit) per unknown."""
    model = chain.model
    out = []
    for name in names:
        if name in model.joint_names:
            j = model.joints[model.joint_names.index(name)]
            col = chain.names.index(f"{name}.value")
            scale = model.angle_scale() if j.is_angular else 1.0
            unit = model.angle_unit if j.is_angular else model.length_unit
            out.append(("joint", col, scale, unit))
        elif name in chain.names:
            col = chain.names.index(name)
            kind = chain.parameters[col].kind
            unit = {"length": model.length_unit, "angle": "rad"}.get(kind, "1")
            out.append(("parameter", col, 1.0, unit))
        else:
            raise PremoError(
                f"unknown {name!r}: not a joint ({', '.join(model.joint_names)}) nor a "
                f"parameter of the model"
            )
    return out


def _within_limits(
    chain: Chain,
    names: Sequence[str],
    cols: Sequence[tuple[str, int, float, str]],
    lo: npt.NDArray[np.float64],
    hi: npt.NDArray[np.float64],
) -> None:
    """Under a payload an unknown joint must stay within its limits: the deflections are
    enclosed over them only (:func:`premo.kinematics.compliance.joint_ranges`)."""
    lower, upper = joint_ranges(chain.model)
    values = [f"{n}.value" for n in chain.model.joint_names]
    for i, (kind, col, scale, unit) in enumerate(cols):
        if kind != "joint":
            continue
        k = values.index(chain.names[col])
        if lo[i] * scale < lower[k] or hi[i] * scale > upper[k]:
            limits = chain.model.joints[k].limits
            where = ""
            if limits is not None:
                where = f" [{limits[0] / scale:g}, {limits[1] / scale:g}] {unit}"
            raise PremoError(
                f"unknown {names[i]!r}: under the model's payload its range must lie within "
                f"the joint's limits{where} (the deflection is enclosed over them)"
            )


def setup_inverse(
    chain: Chain,
    unknowns: Mapping[str, tuple[float, float]],
    target: Mapping[str, tuple[float, float]],
    config: npt.ArrayLike | None = None,
) -> InverseSetup:
    """Build the inclusion functions of an inverse problem.

    Parameters
    ----------
    unknowns : mapping of joint or parameter name to (lo, hi)
        Search ranges, model units (the model's angle unit for angular joints).
    target : mapping of "x" / "y" / "z" to (lo, hi)
        Target position box, model length unit.
    config : array_like, shape (n_joints,), optional
        Values of the joints that are not unknowns (model units); zeros by default.
    """
    if not unknowns:
        raise PremoError("name at least one unknown")
    if not target:
        raise PremoError("give a target range for at least one of x, y, z")
    for a in target:
        if a not in AXES:
            raise PremoError(f"target axis {a!r}: expected x, y or z")
    names = tuple(unknowns)
    cols = _unknown_columns(chain, names)
    axes = tuple(AXES.index(a) for a in target)
    lo = np.array([unknowns[n][0] for n in names], dtype=float)
    hi = np.array([unknowns[n][1] for n in names], dtype=float)
    if np.any(lo > hi):
        bad = names[int(np.argmax(lo > hi))]
        raise PremoError(f"unknown {bad!r}: LO exceeds HI")
    if chain.model.payload is not None:
        _within_limits(chain, names, cols, lo, hi)
    t_lo = np.array([target[AXES[a]][0] for a in axes], dtype=float)
    t_hi = np.array([target[AXES[a]][1] for a in axes], dtype=float)
    if np.any(t_lo > t_hi):
        raise PremoError("target: LO exceeds HI")
    cs = chain.configurations(np.zeros((1, chain.n_joints)) if config is None else config)
    if len(cs) != 1:
        raise PremoError(f"give one configuration for the other joints, got {len(cs)}")
    Q0, q_lo, q_hi = (np.array(a[0], dtype=float) for a in (cs.internal, cs.lo, cs.hi))
    for kind, col, _, _ in cols:
        if kind == "joint":
            k = [f"{n}.value" for n in chain.model.joint_names].index(chain.names[col])
            Q0[k] = q_lo[k] = q_hi[k] = 0.0
    Q0e = Interval(q_lo, q_hi)
    fns = ChainInverse(chain, tuple(cols), axes, Q0, Q0e, lo, hi, t_lo, t_hi)
    traced, rewritten = _traced_problem(chain, cols, axes, Q0e)
    units = tuple(c[3] for c in cols)
    # a rewritten graph is the tighter form of the same map (the planar chain's
    # l1 cos t1 + l2 cos(t1 + t2)): every mode then paves with it, as written by hand;
    # otherwise the chain's own evaluations, which also handle uncertain axes
    graph_forms = traced is not None and rewritten
    return InverseSetup(
        names,
        units,
        Interval(lo, hi),
        Interval(t_lo, t_hi),
        axes,
        traced.inclusion if traced is not None and graph_forms else fns.inclusion,
        traced.centered if traced is not None and graph_forms else fns.centered,
        None if traced is None else traced.separate,
        fns.sample,
    )


def _scale_interval(chain: Chain, angular: bool) -> Interval:
    """The certified enclosure of the unit factor of a joint value (model unit to
    internal: ``pi/180`` for degrees, 1 for lengths and radians)."""
    lo, hi = angle_factor(chain.model.angle_unit).enclose() if angular else (1.0, 1.0)
    return Interval(np.array(lo), np.array(hi))


class ChainInverse:
    """Inclusion functions of an inverse problem on a chain (picklable, for Dask workers)."""

    def __init__(
        self,
        chain: Chain,
        cols: tuple[tuple[str, int, float, str], ...],
        axes: tuple[int, ...],
        Q0: npt.NDArray[np.float64],
        Q0e: Interval,
        lo: npt.NDArray[np.float64],
        hi: npt.NDArray[np.float64],
        t_lo: npt.NDArray[np.float64],
        t_hi: npt.NDArray[np.float64],
    ) -> None:
        self.chain, self.cols, self.axes, self.Q0 = chain, cols, axes, Q0
        # the interval evaluations take the exact joint values given, not their floats
        self.Q0e = Q0e
        self.lo, self.hi, self.t_lo, self.t_hi = lo, hi, t_lo, t_hi
        self.scales = [_scale_interval(chain, c[2] != 1.0) for c in cols]

    def full_box(self, boxes: Interval) -> Interval:
        """Parameter boxes (B, n) for unknown boxes (B, k), model units to internal."""
        chain = self.chain
        b = boxes.shape[0]
        plo = np.repeat(chain.lo[None, :], b, axis=0)
        phi = np.repeat(chain.hi[None, :], b, axis=0)
        for u, ((kind, col, _, _), sc) in enumerate(zip(self.cols, self.scales, strict=True)):
            if kind == "joint":
                # encoder tolerance box + unknown value * unit factor, rounded outward
                v = ar.add(Interval(plo[:, col], phi[:, col]), ar.mul(boxes[:, u], sc))
                plo[:, col], phi[:, col] = v.lo, v.hi
            else:
                plo[:, col] = boxes.lo[:, u]
                phi[:, col] = boxes.hi[:, u]
        return Interval(plo, phi)

    def inclusion(self, boxes: Interval) -> Interval:
        """Natural enclosure of the targeted position coordinates, (B, m)."""
        return iv.stack(self._targeted(iv, self.full_box(boxes)), axis=-1)

    def _targeted(self, ctx: Context, P: Any) -> list[Any]:
        p = self.chain.position(ctx, P, self.Q0e)
        return [p[a] for a in self.axes]

    def centered(self, boxes: Interval) -> Interval:
        """Mean-value enclosure intersected with the natural one, (B, m)."""
        chain = self.chain
        P = self.full_box(boxes)
        free = chain.free_columns(P)
        mv, _ = dual.mean_value(self._targeted, P, chain.centres(P, free), free)
        return sets.intersection(iv.stack(mv, axis=-1), self.inclusion(boxes))

    def sample(self, n: int, rng: np.random.Generator) -> npt.NDArray[np.float64]:
        """Unknown points (model units) that reach the target for a sampled nuisance."""
        chain = self.chain
        u = self.lo + (self.hi - self.lo) * rng.random((n, len(self.cols)))
        P = chain.lo + (chain.hi - chain.lo) * rng.random((n, chain.n_parameters))
        for k, (kind, col, scale, _) in enumerate(self.cols):
            P[:, col] = P[:, col] + u[:, k] * scale if kind == "joint" else u[:, k]
        p = chain.position(fp, P, self.Q0)
        ok = np.ones(n, dtype=bool)
        for a, tl, th in zip(self.axes, self.t_lo, self.t_hi, strict=True):
            v = np.broadcast_to(p[a], (n,))
            ok &= (v >= tl) & (v <= th)
        return u[ok]


def _traced_problem(
    chain: Chain,
    cols: Sequence[tuple[str, int, float, str]],
    axes: Sequence[int],
    Q0e: Interval,
) -> tuple[InverseProblem | None, bool]:
    """The traced chain as an inverse problem on its simplified graph (None if not
    traceable), and whether the simplification rewrote it
    (:func:`premo.design.trace.simplify`).

    Its variables are the unknowns, then the toleranced parameters the outputs still use
    (a rewritten chain drops those that cancel, such as ``l1`` in ``(l1 + l2) - l1``).
    """
    n_u = len(cols)
    var = graph.variables(n_u + chain.n_parameters)
    items: list[Any] = []
    for i in range(chain.n_parameters):
        lo, hi = chain.lo[i], chain.hi[i]
        if lo == hi:
            items.append(graph.constant(float(lo)))
        elif not chain.toleranced[i]:
            # a fixed number written in decimal: a constant node of its thin enclosure
            items.append(graph.constant(Interval(np.array(lo), np.array(hi))))
        else:
            items.append(var[n_u + i])
    for u, (kind, col, scale, _) in enumerate(cols):
        # the unit factor (e.g. pi/180) is enclosed, not rounded
        factor = graph.constant(_scale_interval(chain, True))
        unknown = var[u] if scale == 1.0 else factor * var[u]
        items[col] = unknown if kind == "parameter" else items[col] + unknown

    try:
        p = chain.position(graph_ctx, NodeVector(items), Q0e)
    except NotTraceable:
        return None, False
    outputs, changed = simplify([graph.as_node(p[a]) for a in axes])
    used = sorted(
        {n.index for n in graph.topological(outputs) if n.op == "var" and n.index is not None}
        - set(range(n_u))
    )
    where = {i: n_u + r for r, i in enumerate(used)}
    outputs = renumber(outputs, lambda i: i if i < n_u else where[i])
    fn = graph.Function(outputs, n_u + len(used))
    # unknown parameters are replaced by the unknown variables: their nuisance slot is unused
    box = chain.parameter_box()
    rows = [i - n_u for i in used]
    nuisance = Interval(box.lo[rows], box.hi[rows])
    return InverseProblem(fn, n_u, nuisance), changed


def solve_inverse(
    chain: Chain,
    unknowns: Mapping[str, tuple[float, float]],
    target: Mapping[str, tuple[float, float]],
    eps: float | npt.ArrayLike,
    mode: str = "plain",
    max_boxes: int | None = None,
    config: npt.ArrayLike | None = None,
    progress: ProgressCallback | None = None,
    stop: StopCallback | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> Paving:
    """Pave the unknowns' search box for the target (see :func:`setup_inverse`).

    ``eps`` is per unknown, model units. ``mode``: ``plain`` (natural interval extension of
    the chain), ``centered`` (mean-value form intersected with it) or ``contract``
    (forward-backward contractor of the traced chain; exact joint axes needed).
    ``workers`` (a local cluster of that many processes) or ``scheduler`` (the address of a
    running Dask scheduler) run each level's frontier on Dask
    (:func:`premo.design.distributed.pave_distributed`); the paving is the same.
    ``progress`` and ``stop`` are the callbacks of :func:`premo.design.paving.pave`.
    """
    s = setup_inverse(chain, unknowns, target, config)
    if mode == "contract" and s.separate is None:
        raise PremoError(
            "mode 'contract' needs exact joint axes (the traced graph has no "
            "square root); use --mode plain or centered for this model"
        )
    kwargs: dict[str, Any] = {
        "mode": mode,
        "contractor": s.separate,
        "centered": s.centered,
        "max_boxes": max_boxes,
        "progress": progress,
        "stop": stop,
    }
    if workers is not None or scheduler is not None:
        from premo.design.distributed import pave_distributed

        return pave_distributed(
            s.inclusion,
            s.search_box,
            s.target,
            eps,
            workers=workers,
            scheduler=scheduler,
            **kwargs,
        )
    return pave(s.inclusion, s.search_box, s.target, eps, **kwargs)
