"""The kinematic chain: forward kinematics on floats and guaranteed bounds on intervals.

A :class:`Chain` flattens every uncertain quantity of a :class:`~premo.kinematics.model.Model`
into one parameter vector ``P`` (joint axes, axis points, pitches, joint-value deviations,
tool point, fixture plays), internal units: model length unit, rad, and dimensionless
direction components. The product of exponentials (thesis eq. 4.33)

    g = F_base * T_1(P, q_1) * F_after1 * ... * T_n(P, q_n) * F_tool * g0(P)

is written once (:meth:`Chain.pose`, :meth:`Chain.position`) against an arithmetic context;
with floats it gives nominal poses and Monte Carlo samples, with intervals (thesis eq. 4.34)
an enclosure of every pose reachable for ``P`` in its box.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from premo.interval import Interval, sets
from premo.interval.ctx import Context, IntervalContext, fp
from premo.kinematics import joints as J
from premo.kinematics.layout import Field, Parameter, ParameterLayout
from premo.kinematics.model import Configurations, Model

Mat = J.Mat
Vec = J.Vec

__all__ = ["Chain", "Field", "Parameter", "homogeneous", "load_model"]


class Chain:
    """A serial chain of uncertain joints (see the module docstring).

    Parameters
    ----------
    model : Model
        A validated model (:func:`premo.load_model`).
    """

    def __init__(self, model: Model) -> None:
        self.model = model
        layout = ParameterLayout(model)
        self._named = layout.named
        self._joint_index = layout.joints
        self._tool = layout.tool
        self._fixtures = layout.fixtures
        self._set_parameters(layout.parameters)
        if layout.compliance:
            self._set_parameters(self._loaded(layout.compliance))

    def _set_parameters(self, params: Sequence[Parameter]) -> None:
        self.parameters: tuple[Parameter, ...] = tuple(params)
        self.lo = np.array([p.lo for p in params])
        self.hi = np.array([p.hi for p in params])
        self._nominal = np.array([p.nominal for p in params])
        #: parameters a user gave a tolerance or an interval (the others are fixed numbers,
        #: enclosed to an ulp or two)
        self.toleranced = np.array([not p.fixed and p.hi > p.lo for p in params], dtype=bool)
        self.names: tuple[str, ...] = tuple(p.name for p in params)

    def _loaded(self, compliance: Sequence[tuple[int, int]]) -> list[Parameter]:
        """The parameters with the joint deflections under the payload enclosed (their
        placeholders are [0, 0]: the Jacobian is the undeflected one); nominal: the middle."""
        from premo.kinematics.compliance import deflection_bounds

        box = deflection_bounds(self, [k for _, k in compliance])
        params = list(self.parameters)
        for (i, _), lo, hi in zip(compliance, box.lo, box.hi, strict=True):
            mid = min(max(0.5 * lo + 0.5 * hi, lo), hi)
            params[i] = dataclasses.replace(params[i], lo=float(lo), hi=float(hi), nominal=mid)
        return params

    # ------------------------------------------------------------------ basics
    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return self.model.n_joints

    @property
    def n_parameters(self) -> int:
        """Length of the parameter vector."""
        return len(self.parameters)

    @property
    def nominal_parameters(self) -> npt.NDArray[np.float64]:
        """The nominal parameter vector, shape (n_parameters,): the floats nearest the
        values written (midpoints of intervals written as pairs)."""
        return self._nominal.copy()

    def free_columns(self, boxes: Interval) -> list[int]:
        """Columns of parameter boxes ``(..., n_parameters)`` that vary: wider than a point
        in some box, and toleranced in the model or moved beyond its enclosure. The mean-value
        form differentiates along these only; the fixed ones keep their thin enclosures
        (:meth:`centres`)."""
        lo = boxes.lo.reshape(-1, self.n_parameters)
        hi = boxes.hi.reshape(-1, self.n_parameters)
        wide = np.any(hi > lo, axis=0)
        # a fixed number stays fixed while the boxes keep within its own thin enclosure (a
        # design unknown added to it makes it vary)
        within = np.all((lo >= self.lo) & (hi <= self.hi), axis=0)
        return [int(i) for i in np.flatnonzero(wide & (self.toleranced | ~within))]

    def centres(self, boxes: Interval, free: Sequence[int]) -> Interval:
        """Boxes with the ``free`` columns at their midpoints and the others as they are:
        the expansion point of the mean-value form (a box, so that the form encloses the
        fixed parameters' thin enclosures too)."""
        mask = np.zeros(self.n_parameters, dtype=bool)
        mask[list(free)] = True
        c = sets.mid(boxes)
        return Interval(np.where(mask, c, boxes.lo), np.where(mask, c, boxes.hi))

    def parameter_box(self) -> Interval:
        """The parameter box as an interval vector, shape (n_parameters,)."""
        return Interval(self.lo.copy(), self.hi.copy())

    def select(self, patterns: Sequence[str]) -> list[int]:
        """Indices of the parameters named by ``patterns``.

        A pattern matches a parameter name exactly or as a dotted prefix
        (``"theta"`` selects every parameter of joint ``theta``; ``"theta.axis"`` its axis).

        Raises
        ------
        premo.errors.PremoError
            If a pattern matches no parameter.
        """
        from premo.errors import PremoError

        out: list[int] = []
        for pat in patterns:
            hits = [i for i, n in enumerate(self.names) if n == pat or n.startswith(pat + ".")]
            if not hits:
                raise PremoError(
                    f"unknown parameter {pat!r}; parameters are: {', '.join(self.names)}"
                )
            out.extend(h for h in hits if h not in out)
        return out

    def configs_internal(self, configs: Any) -> npt.NDArray[np.float64]:
        """Configurations (model units, (N, n_joints)) to internal units; the model's own
        ``configs`` (or the zero configuration) when ``None``."""
        return self.configurations(configs).internal

    def configurations(self, configs: Any = None, option: str = "configs") -> Configurations:
        """Configurations with enclosures of their exact values: see
        :meth:`premo.kinematics.model.Model.configurations`."""
        return self.model.configurations(configs, option)

    # ------------------------------------------------------------------ the chain, once
    def _elements(self) -> list[tuple[str, Any]]:
        """The chain's elements in order, base to tool: ``("fixture", entry)`` and
        ``("joint", (k, entry))``."""
        fixtures_at: dict[str, list[dict[str, Any]]] = {}
        for f in self._fixtures:
            fixtures_at.setdefault(f["spec"].at, []).append(f)
        seq: list[tuple[str, Any]] = [("fixture", f) for f in fixtures_at.get("base", [])]
        for k, entry in enumerate(self._joint_index):
            seq.append(("joint", (k, entry)))
            name = entry["spec"].name
            seq.extend(("fixture", f) for f in fixtures_at.get(f"after:{name}", []))
        seq.extend(("fixture", f) for f in fixtures_at.get("tool", []))
        return seq

    def _vec(self, ctx: Context, P: Any, field: Field) -> Vec:
        """Components of a field: own parameter, plus its expression where it has one."""
        out = []
        env: dict[str, Any] | None = None
        for i, e in zip(field.index, field.exprs, strict=True):
            c = P[..., i]
            if e is not None:
                if env is None:
                    env = {name: P[..., k] for name, k in self._named.items()}
                # the expression value first, so that a Dual drives the sum
                c = e.evaluate(ctx, env) + c
            out.append(c)
        # folded here, where an entry depends on the parameters only: the same decision
        # for every configuration of a batch (joints.py folds no configuration-dependent
        # entry, so one configuration's bits never depend on the others)
        return J.fold_vec(ctx, out)

    def _joint_parts(
        self, ctx: Context, P: Any, Q: Any, k: int, entry: dict[str, Any]
    ) -> tuple[str, Vec, Vec | None, Any, Any]:
        spec = entry["spec"]
        comps = J.fold_vec(ctx, self._vec(ctx, P, entry["axis"]))
        if all(type(c) is float for c in comps) and sorted(abs(c) for c in comps) == [0, 0, 1]:
            # an exactly known coordinate axis is its own unit vector: no normalisation
            wv = comps
        else:
            w = ctx.normalize(ctx.stack(comps, axis=-1))
            wv = [w[..., 0], w[..., 1], w[..., 2]]
        # parameter first: a Dual parameter must drive the sum when Q is an Interval
        value = P[..., entry["value"]]
        for extra in entry.get("extras", ()):
            value = value + P[..., extra]  # backlash, tracking band
        theta = value + Q[..., k]
        q = self._vec(ctx, P, entry["point"]) if "point" in entry else None
        if q is not None and "eccentricity" in entry:
            from premo.kinematics.eccentricity import offset

            r, a, u, v = entry["eccentricity"]
            shift = offset(ctx, P[..., r], P[..., a], theta, u, v)
            q = [q[i] + shift[i] for i in range(3)]  # the axis point turns with the joint
        pitch = self._vec(ctx, P, entry["pitch"])[0] if "pitch" in entry else None
        return spec.type, wv, q, theta, pitch

    def joint_axis(self, ctx: Context, P: Any, Q: Any, k: int) -> tuple[str, Vec, Vec | None, Any]:
        """Joint ``k`` in the frame of the link before it (where the model writes it): its
        type, unit axis, axis point (None for a prismatic joint) and pitch (None unless
        helical). ``link_transform(ctx, P, Q, None, k - 1)`` takes it to the base frame."""
        jtype, w, q, _, pitch = self._joint_parts(ctx, P, Q, k, self._joint_index[k])
        return jtype, w, q, pitch

    def _element_transform(
        self, ctx: Context, P: Any, Q: Any, kind: str, item: Any, method: str = "rodrigues"
    ) -> tuple[Mat, Vec]:
        if kind == "fixture":
            c = _constants(ctx, item["spec"].center_box)
            return J.fixture(ctx, P[..., item["dx"]], P[..., item["dy"]], P[..., item["phi"]], c)
        k, entry = item
        jtype, w, q, theta, pitch = self._joint_parts(ctx, P, Q, k, entry)
        if jtype == "prismatic":
            return J.prismatic(ctx, w, theta)
        assert q is not None
        if method == "expm":
            return J.screw_expm(ctx, w, q, theta, pitch)
        return J.revolute(ctx, w, q, theta, pitch)

    def pose(self, ctx: Context, P: Any, Q: Any, method: str = "rodrigues") -> tuple[Mat, Vec]:
        """End-effector pose ``(R, t)`` as entries, for parameters ``P`` and configs ``Q``.

        Parameters
        ----------
        ctx : Context
            :data:`premo.interval.ctx.fp` (floats), :data:`~premo.interval.ctx.iv`
            (intervals), the dual or the expression-graph context.
        P : array or Interval, shape (..., n_parameters)
        Q : array or Interval, shape (..., n_joints)
            Internal units; ``P`` and ``Q`` broadcast against each other.
        method : {"rodrigues", "expm"}
            Revolute and helical joints by the closed form (thesis eq. 4.23, method 1) or by
            the matrix exponential of the twist (eq. 4.31, method 2).
        """
        if _fused(ctx, P, Q, method):
            n = len(self._elements()) + 1
            out = _run_fused(self, P, Q, (0, n, 0, -1))
            return [out[0:3], out[3:6], out[6:9]], out[9:12]
        g: tuple[Mat, Vec] | None = None
        for kind, item in self._elements():
            element = self._element_transform(ctx, P, Q, kind, item, method)
            g = element if g is None else J.compose(g, element)
        g0 = self._tool_transform(ctx, P)
        rot, trans = g0 if g is None else J.compose(g, g0)
        if not self._joint_index:
            rot = [[_batched(ctx, x, Q) for x in row] for row in rot]
            trans = [_batched(ctx, x, Q) for x in trans]
        return rot, trans

    def _tool_transform(self, ctx: Context, P: Any) -> tuple[Mat, Vec]:
        """``g0``: the tool's rotation and point at the zero configuration."""
        box = self.model.tool.rotation_box
        assert box is not None
        entries = _constants(ctx, box)
        return [entries[3 * i : 3 * i + 3] for i in range(3)], self._vec(ctx, P, self._tool)

    def link_transform(
        self, ctx: Context, P: Any, Q: Any, start: int | str | None, stop: int | str | None
    ) -> tuple[Mat, Vec]:
        """The elements after link ``start`` up to link ``stop``, composed: ``(R, t)``.

        A link is a joint index (the joint with the fixtures mounted after it), ``None`` (the
        world: before any base fixture) or ``"tool"`` (through the tool fixtures and the
        tool's own transform); ``start`` comes before ``stop`` along the chain (the identity
        if they are equal). ``link_transform(ctx, P, Q, None, "tool")`` is :meth:`pose`.

        Two frames on one chain share the elements up to their common link. Their relative
        pose needs only the elements beyond it: the shared ones cancel exactly, where two
        absolute poses would carry them twice (and, on intervals, not cancel).
        """
        seq = self._elements()
        if _fused(ctx, P, Q):
            a, b = self._link_end(seq, start), self._link_end(seq, stop)
            span = (a, len(seq) + 1) if stop == "tool" and start != "tool" else (a, b)
            out = _run_fused(self, P, Q, (*span, 0, -1))
            return [out[0:3], out[3:6], out[6:9]], out[9:12]
        g: tuple[Mat, Vec] = (J.identity(), [0.0, 0.0, 0.0])
        for kind, item in seq[self._link_end(seq, start) : self._link_end(seq, stop)]:
            g = J.compose(g, self._element_transform(ctx, P, Q, kind, item))
        if stop == "tool" and start != "tool":
            g = J.compose(g, self._tool_transform(ctx, P))
        return g

    @staticmethod
    def _link_end(seq: Sequence[tuple[str, Any]], link: int | str | None) -> int:
        """Where link ``link`` ends in the element sequence ``seq``."""
        if link is None:
            return 0
        if link == "tool":
            return len(seq)
        for i, (kind, item) in enumerate(seq):
            if (kind == "joint" and item[0] > link) or (
                kind == "fixture" and item["spec"].at == "tool"
            ):
                return i
        return len(seq)

    def position(self, ctx: Context, P: Any, Q: Any, start: int | None = None) -> Vec:
        """End-effector point, propagated tool to base (tighter on intervals than
        ``pose``'s translation; the same map). With ``start`` (a joint index, -1 for the
        base fixtures' end), in the frame of link ``start``: moved by the elements after it
        only."""
        seq = self._elements()
        if _fused(ctx, P, Q):
            return _run_fused(self, P, Q, (0, 0, self._link_end(seq, start), len(seq)))[12:]
        p = self._vec(ctx, P, self._tool)
        for kind, item in reversed(seq[self._link_end(seq, start) :]):
            if kind == "fixture":
                p = J.apply(self._element_transform(ctx, P, Q, kind, item), p)
                continue
            k, entry = item
            jtype, w, q, theta, pitch = self._joint_parts(ctx, P, Q, k, entry)
            if jtype == "prismatic":
                p = [p[i] + theta * w[i] for i in range(3)]
            else:
                assert q is not None
                p = J.revolute_apply(ctx, w, q, theta, p, pitch)
        if not self._joint_index:
            p = [_batched(ctx, x, Q) for x in p]
        return p

    def pose_and_position(
        self, ctx: Context, P: Any, Q: Any, method: str = "rodrigues"
    ) -> tuple[Mat, Vec, Vec]:
        """:meth:`pose` and :meth:`position` (from the base) together: ``(R, t, p)``; on
        interval boxes in one pass of the fused kernel (each joint's rotation computed
        once for both)."""
        if _fused(ctx, P, Q, method):
            n = len(self._elements())
            out = _run_fused(self, P, Q, (0, n + 1, 0, n))
            return [out[0:3], out[3:6], out[6:9]], out[9:12], out[12:]
        rot, t = self.pose(ctx, P, Q, method=method)
        return rot, t, self.position(ctx, P, Q)

    # ------------------------------------------------------------------ float front end
    def forward(
        self, configs: npt.ArrayLike | None = None, parameters: npt.ArrayLike | None = None
    ) -> npt.NDArray[np.float64]:
        """Nominal (or given-parameter) end-effector transforms.

        Parameters
        ----------
        configs : array_like, shape (N, n_joints) or (n_joints,)
            Model units (the model's angle unit for revolute/helical joints).
        parameters : array_like, shape (..., n_parameters), optional
            Parameter vectors (internal units); the box midpoints by default.

        Returns
        -------
        ndarray, shape (N, ..., 4, 4)
            Homogeneous transforms, model length unit.
        """
        Q = self.configs_internal(configs)
        P = self.nominal_parameters if parameters is None else np.asarray(parameters, float)
        Qb = Q.reshape(Q.shape[:1] + (1,) * (P.ndim - 1) + Q.shape[1:])
        rot, t = self.pose(fp, P, Qb)
        return homogeneous(fp, rot, t)


#: the entries of a fixed model box as constants of a context (:func:`joints.constants`)
_constants = J.constants


def _fused(ctx: Context, P: Any, Q: Any, method: str = "rodrigues") -> bool:
    """Whether the interval path of the fused kernel (:mod:`premo.kinematics.chain_kernel`)
    evaluates this call: plain interval boxes on the interval context, Rodrigues' formula,
    a nonempty batch (the other contexts and the matrix exponential run the generic code)."""
    if type(ctx) is not IntervalContext or type(P) is not Interval or method != "rodrigues":
        return False
    if P.ndim == 0 or P.size == 0:
        return False
    q_shape = Q.shape if isinstance(Q, Interval) else np.shape(Q)
    return len(q_shape) > 0 and math.prod(np.broadcast_shapes(P.shape[:-1], q_shape[:-1])) > 0


def _run_fused(chain: Chain, P: Interval, Q: Any, span: tuple[int, int, int, int]) -> list[Any]:
    from premo.kinematics.chain_program import fused

    if not isinstance(Q, Interval):
        q = np.asarray(Q, dtype=np.float64)
        Q = Interval(q, q)
    return fused(chain, P, Q, span)


def _batched(ctx: Context, x: Any, Q: Any) -> Any:
    """Entry ``x`` for the batch axes of the configurations ``Q``
    (:meth:`~premo.interval.ctx.Context.batch`).

    A chain without joints (fixtures alone) does not depend on ``Q``, but its callers index
    the result per configuration as for any other chain.
    """
    return ctx.batch(x, np.shape(Q)[:-1])


def homogeneous(ctx: Context, rot: Mat, t: Vec) -> Any:
    """Stack entries into (..., 4, 4) homogeneous transforms (floats or intervals)."""
    rows = []
    for i in range(3):
        rows.append(ctx.stack([rot[i][0], rot[i][1], rot[i][2], t[i]], axis=-1))
    ref = ctx.stack([rot[0][0]], axis=-1)
    zero = ref * 0.0
    one = zero + 1.0
    rows.append(ctx.stack([zero[..., 0], zero[..., 0], zero[..., 0], one[..., 0]], axis=-1))
    return ctx.stack(rows, axis=-2)


def load_model(source: Any) -> Chain:
    """Load and validate a model file (or mapping) and build its :class:`Chain`.

    Raises
    ------
    premo.errors.ModelError
        Naming the file, the field and what was expected.
    """
    from premo.kinematics.model import load_model_spec

    return Chain(load_model_spec(source))
