"""Expression DAGs for set inversion: natural, centered (mean-value) and forward-backward forms.

An :class:`Expr` is a node of a directed acyclic graph built with ``+ - *``, unary minus and
:func:`sin`, :func:`cos`, :func:`sqr` over numbered variables (:func:`variables`). A
:class:`Function` takes the output nodes and evaluates them on a batch of boxes in four ways:

``evaluate``
    the natural interval extension (every node once, shared subexpressions shared);
``centered``
    the mean-value form ``f(m) + J(X) (X - m)`` with the interval Jacobian from forward-mode
    differentiation of the same graph, intersected with the natural form;
``contract``
    the forward-backward (HC4-revise) contractor: a forward sweep, the outputs cut by their
    constraints, then a backward sweep through the IEEE 1788 reverse operations of
    :mod:`premo.interval.reverse`; points removed cannot satisfy the constraints;
``separate``
    (on :class:`InverseProblem`) the pair of contractions against the target and against
    its complement used by the paving engine: points removed by the first map outside the
    target for every nuisance value, points removed by the second inside it for every
    nuisance value.

Everything is vectorized over the batch axis: a batch of ``B`` boxes of ``k`` variables is
an :class:`~premo.interval.Interval` of shape ``(B, k)``. All results are sound enclosures
(outward rounding happens in :mod:`premo.interval` only).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo import interval as iv
from premo.interval import Interval
from premo.interval.reverse import cos_rev, mul_rev, sin_rev, sqr_rev

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

_UNARY = ("neg", "sin", "cos", "sqr")
_BINARY = ("add", "sub", "mul")


class Expr:
    """A node of an expression graph: a variable, a constant or an operation.

    Build nodes with :func:`variables`, :func:`constant`, the operators ``+ - *`` and
    unary ``-``, and :func:`sin`, :func:`cos`, :func:`sqr`; Python numbers mixed in become
    exact constants (pass an :class:`~premo.interval.Interval` for a decimal that must be
    enclosed).
    """

    __slots__ = ("args", "index", "op", "value")

    def __init__(
        self,
        op: str,
        args: tuple[Expr, ...] = (),
        index: int | None = None,
        value: Interval | None = None,
    ) -> None:
        self.op = op
        self.args = args
        self.index = index
        self.value = value

    def __add__(self, other: Expr | float) -> Expr:
        return _binary("add", self, _wrap(other))

    def __radd__(self, other: float) -> Expr:
        return _binary("add", _wrap(other), self)

    def __sub__(self, other: Expr | float) -> Expr:
        return _binary("sub", self, _wrap(other))

    def __rsub__(self, other: float) -> Expr:
        return _binary("sub", _wrap(other), self)

    def __mul__(self, other: Expr | float) -> Expr:
        return _binary("mul", self, _wrap(other))

    def __rmul__(self, other: float) -> Expr:
        return _binary("mul", _wrap(other), self)

    def __neg__(self) -> Expr:
        if self.op == "const" and self.value is not None:
            return Expr("const", value=iv.neg(self.value))
        return Expr("neg", (self,))

    def __repr__(self) -> str:
        if self.op == "var":
            return f"x{self.index}"
        if self.op == "const":
            return repr(self.value)
        return f"{self.op}({', '.join(map(repr, self.args))})"


def _point(e: Expr) -> float | None:
    """The value of a constant node that is a single number, else None."""
    if e.op == "const" and e.value is not None and e.value.size == 1:
        lo, hi = float(e.value.lo.flat[0]), float(e.value.hi.flat[0])
        if lo == hi:
            return lo
    return None


def _binary(op: str, a: Expr, b: Expr) -> Expr:
    """A binary node, folded where that is exact: constants combine in interval arithmetic
    (an enclosure, as the graph itself would compute), ``x + 0``, ``x - 0`` and ``x * 1``
    give ``x``, and ``x * 0`` gives 0 (variables are bounded, so never infinite)."""
    if a.op == "const" and b.op == "const" and a.value is not None and b.value is not None:
        return Expr("const", value=_forward_op(op, [a.value, b.value]))
    pa, pb = _point(a), _point(b)
    if op == "mul":
        if pa == 0.0 or pb == 0.0:
            return constant(0.0)
        if pa == 1.0:
            return b
        if pb == 1.0:
            return a
    elif op == "add":
        if pa == 0.0:
            return b
        if pb == 0.0:
            return a
    elif op == "sub" and pb == 0.0:
        return a
    return Expr(op, (a, b))


def as_expr(x: Expr | float | Interval) -> Expr:
    """``x`` as a graph node: nodes pass through, numbers and intervals become constants."""
    if isinstance(x, Expr):
        return x
    return constant(x)


_wrap = as_expr  # the name the operators use (and premo.design.inverse)


def constant(c: float | Interval) -> Expr:
    """A constant node (a float is the exact binary64 number; an Interval is enclosed)."""
    return Expr("const", value=iv.as_interval(c))


def variables(k: int) -> list[Expr]:
    """``k`` variable nodes ``x0 ... x{k-1}`` (columns of the boxes evaluated)."""
    return [Expr("var", index=i) for i in range(k)]


def sin(e: Expr) -> Expr:
    """``sin(e)``."""
    if e.op == "const" and e.value is not None:
        return Expr("const", value=iv.sin(e.value))
    return Expr("sin", (e,))


def cos(e: Expr) -> Expr:
    """``cos(e)``."""
    if e.op == "const" and e.value is not None:
        return Expr("const", value=iv.cos(e.value))
    return Expr("cos", (e,))


def sqr(e: Expr) -> Expr:
    """``e**2``."""
    if e.op == "const" and e.value is not None:
        return Expr("const", value=iv.sqr(e.value))
    return Expr("sqr", (e,))


def _topological(outputs: Sequence[Expr]) -> list[Expr]:
    order: list[Expr] = []
    seen: set[int] = set()
    stack: list[tuple[Expr, bool]] = [(o, False) for o in reversed(outputs)]
    while stack:
        node, done = stack.pop()
        if done:
            order.append(node)
            continue
        if id(node) in seen:
            continue
        seen.add(id(node))
        stack.append((node, True))
        for a in reversed(node.args):
            if id(a) not in seen:
                stack.append((a, False))
    return order


def _forward_op(op: str, a: list[Interval]) -> Interval:
    if op == "add":
        return a[0] + a[1]
    if op == "sub":
        return a[0] - a[1]
    if op == "mul":
        return a[0] * a[1]
    if op == "neg":
        return -a[0]
    if op == "sin":
        return iv.sin(a[0])
    if op == "cos":
        return iv.cos(a[0])
    if op == "sqr":
        return iv.sqr(a[0])
    raise ValueError(f"unknown expression operation {op!r}")


def _point_op(op: str, a: list[Float]) -> Float:
    if op == "add":
        return a[0] + a[1]
    if op == "sub":
        return a[0] - a[1]
    if op == "mul":
        return a[0] * a[1]
    if op == "neg":
        return -a[0]
    if op == "sin":
        return np.sin(a[0])
    if op == "cos":
        return np.cos(a[0])
    return a[0] * a[0]  # sqr


class Function:
    """Outputs ``f_0 ... f_{m-1}`` of an expression graph over ``k`` variables.

    Parameters
    ----------
    outputs : sequence of Expr
        The output nodes (shared subgraphs are evaluated once).
    k : int
        Number of variables: the boxes evaluated have shape ``(B, k)``.
    """

    def __init__(self, outputs: Sequence[Expr], k: int) -> None:
        self.outputs = list(outputs)
        self.k = k
        self.nodes = _topological(self.outputs)
        where = {id(n): i for i, n in enumerate(self.nodes)}
        for n in self.nodes:
            if n.op == "var" and not (n.index is not None and 0 <= n.index < k):
                raise ValueError(f"variable x{n.index} outside the {k} variables of the function")
            if n.op not in ("var", "const", *_UNARY, *_BINARY):
                raise ValueError(f"unknown expression operation {n.op!r}")
        self._out = [where[id(o)] for o in self.outputs]
        # argument positions by index, not by object identity, so a Function survives
        # pickling (Dask ships it to worker processes)
        self._args = [[where[id(a)] for a in n.args] for n in self.nodes]

    @property
    def m(self) -> int:
        """Number of outputs."""
        return len(self.outputs)

    # ------------------------------------------------------------------ forward
    def _sweep(self, boxes: Interval, values: list[Interval] | None = None) -> list[Interval]:
        """Node values for boxes (B, k); with ``values``, intersected with them."""
        out: list[Interval] = []
        shape = boxes.shape[:-1]
        for i, n in enumerate(self.nodes):
            if n.op == "var":
                v = boxes[..., n.index]
            elif n.op == "const":
                assert n.value is not None
                v = n.value.broadcast_to(shape)
            else:
                v = _forward_op(n.op, [out[q] for q in self._args[i]])
            if values is not None:
                v = iv.intersection(v, values[i])
            out.append(v)
        return out

    def evaluate(self, boxes: Interval) -> Interval:
        """Natural interval extension on boxes (B, k): outputs (B, m)."""
        vals = self._sweep(boxes)
        return iv.stack([vals[i] for i in self._out], axis=-1)

    def evaluate_columns(self, columns: Sequence[Interval]) -> list[Interval]:
        """Natural extension on variables given as ``k`` broadcastable interval arrays.

        The same as :meth:`evaluate` without assembling boxes: a variable fixed for the
        whole batch (a nuisance parameter) can be a 0-d interval. Returns the ``m`` outputs,
        broadcast to the common shape.
        """
        vals: list[Interval] = []
        for i, n in enumerate(self.nodes):
            if n.op == "var":
                assert n.index is not None
                vals.append(columns[n.index])
            elif n.op == "const":
                assert n.value is not None
                vals.append(n.value)
            else:
                vals.append(_forward_op(n.op, [vals[q] for q in self._args[i]]))
        outs = [vals[i] for i in self._out]
        shape = np.broadcast_shapes(*(c.shape for c in columns))
        return [o if o.shape == shape else o.broadcast_to(shape) for o in outs]

    def evaluate_points(self, points: ArrayLike) -> Float:
        """Float evaluation at points (..., k) (for sampling; not rounded outward)."""
        p = np.asarray(points, dtype=np.float64)
        vals: list[Float] = []
        for i, n in enumerate(self.nodes):
            if n.op == "var":
                vals.append(p[..., n.index])
                continue
            if n.op == "const":
                assert n.value is not None
                vals.append(np.broadcast_to(iv.mid(n.value), p.shape[:-1]))
                continue
            vals.append(_point_op(n.op, [vals[q] for q in self._args[i]]))
        return np.stack([vals[i] for i in self._out], axis=-1)

    # ------------------------------------------------------------------ centered form
    def jacobian(self, boxes: Interval) -> tuple[Interval, Interval]:
        """Natural values (B, m) and an interval Jacobian (B, m, k) over boxes (B, k).

        Forward-mode differentiation with interval arithmetic: every entry of the Jacobian
        encloses the partial derivative over the whole box.
        """
        shape = boxes.shape[:-1]
        vals = self._sweep(boxes)
        # sparse gradients: {variable: d node / d variable}; None stands for an exact 1,
        # so the chain rule multiplies only where a derivative is not 0 or 1
        grads: list[dict[int, Interval | None]] = []
        for i, n in enumerate(self.nodes):
            if n.op == "var":
                assert n.index is not None
                grads.append({n.index: None})
                continue
            if n.op == "const":
                grads.append({})
                continue
            ai = self._args[i]
            ga = grads[ai[0]]
            va = vals[ai[0]]
            if n.op in ("add", "sub"):
                gb = grads[ai[1]]
                g: dict[int, Interval | None] = {}
                for v in ga.keys() | gb.keys():
                    if v not in gb:
                        g[v] = ga[v]
                    elif v not in ga:
                        g[v] = gb[v] if n.op == "add" else -_dense(gb, v, shape)
                    elif n.op == "add":
                        g[v] = _dense(ga, v, shape) + _dense(gb, v, shape)
                    else:
                        g[v] = _dense(ga, v, shape) - _dense(gb, v, shape)
            elif n.op == "mul":
                vb = vals[ai[1]]
                gb = grads[ai[1]]
                g = {}
                for v in ga.keys() | gb.keys():
                    terms = []
                    if v in ga:
                        terms.append(_scale(ga[v], vb))
                    if v in gb:
                        terms.append(_scale(gb[v], va))
                    g[v] = terms[0] if len(terms) == 1 else terms[0] + terms[1]
            elif n.op == "neg":
                g = {v: -_dense(ga, v, shape) for v in ga}
            else:
                if n.op == "sin":
                    d = iv.cos(va)
                elif n.op == "cos":
                    d = -iv.sin(va)
                else:  # sqr
                    d = 2.0 * va
                g = {v: _scale(ga[v], d) for v in ga}
            grads.append(g)
        zero = Interval(np.zeros(shape), np.zeros(shape))
        rows = [
            iv.stack(
                [_dense(grads[o], v, shape) if v in grads[o] else zero for v in range(self.k)], -1
            )
            for o in self._out
        ]
        values = iv.stack([vals[o] for o in self._out], axis=-1)
        return values, iv.stack(rows, axis=-2)

    def centered(self, boxes: Interval) -> Interval:
        """Mean-value form on boxes (B, k), intersected with the natural form: (B, m).

        ``f(c) + J(X) (X - c)`` with ``c`` the box midpoints; ``f(c)`` is evaluated with
        interval arithmetic on the point boxes, so the enclosure is rigorous. Its
        overestimation shrinks quadratically with the box width (the natural form's
        linearly), which is what decides boxes near the boundary of the inner set.
        """
        natural, jac = self.jacobian(boxes)
        c = iv.mid(boxes)
        fc = self.evaluate(Interval(c, c.copy()))
        dx = boxes - Interval(c, c.copy())
        lin = iv.sum(jac * dx[..., None, :], axis=-1)
        return iv.intersection(fc + lin, natural)

    # ------------------------------------------------------------------ contractor
    def contract(
        self, boxes: Interval, constraints: Interval, passes: int = 3, centered: bool = True
    ) -> Interval:
        """Forward-backward contraction of boxes (B, k) under ``f(x) in constraints``.

        Parameters
        ----------
        boxes : Interval, shape (B, k)
        constraints : Interval, shape (m,) or (B, m)
            Output constraints (use ``[-inf, inf]`` for an unconstrained output).
        passes : int
            Forward-backward sweeps (each contracts further or changes nothing).
        centered : bool
            Follow the sweeps with :meth:`contract_centered` and one more sweep. The
            forward-backward sweeps treat each occurrence of a variable apart; the
            centered step sees the joint first-order dependence, which is what narrows
            small boxes.

        Returns
        -------
        Interval, shape (B, k)
            Sub-boxes that keep every point of ``boxes`` satisfying the constraints; rows
            proven infeasible are empty.
        """
        shape = boxes.shape[:-1]
        cons = iv.as_interval(constraints)
        if cons.shape != (*shape, self.m):
            cons = cons.broadcast_to((*shape, self.m))
        vals: list[Interval] | None = None
        for _ in range(passes):
            vals = self._sweep(boxes, vals)
            for j, pos in enumerate(self._out):
                vals[pos] = iv.intersection(vals[pos], cons[..., j])
            self._backward(vals)
            cols = [boxes[..., j] for j in range(self.k)]
            for pos, n in enumerate(self.nodes):
                if n.op == "var":
                    assert n.index is not None
                    cols[n.index] = iv.intersection(cols[n.index], vals[pos])
            dead = np.zeros(shape, dtype=bool)
            for v in vals:
                dead |= np.isnan(v.lo)
            boxes = _kill(iv.stack(cols, axis=-1), dead)
        if centered:
            boxes = self.contract_centered(boxes, cons)
            boxes = self.contract(boxes, cons, passes=1, centered=False)
        return boxes

    def contract_centered(self, boxes: Interval, constraints: Interval) -> Interval:
        """Contract boxes (B, k) with the mean-value form of ``f(x) in constraints``.

        For ``x`` in the box, ``f_i(x) = f_i(c) + sum_j J_ij (x_j - c_j)`` with ``J_ij`` in
        the interval Jacobian over the box (mean value theorem), so ``x_j - c_j`` lies in
        ``mulRev(J_ij, Y_i - f_i(c) - sum_{l != j} J_il (x_l - c_l))``: an interval
        Gauss-Seidel sweep over outputs and variables (each update used by the next).
        """
        shape = boxes.shape[:-1]
        cons = iv.as_interval(constraints)
        if cons.shape != (*shape, self.m):
            cons = cons.broadcast_to((*shape, self.m))
        dead = np.asarray(np.isnan(boxes.lo).any(axis=-1), dtype=bool)
        safe = Interval(
            np.where(dead[..., None], 0.0, boxes.lo), np.where(dead[..., None], 0.0, boxes.hi)
        )
        _, jac = self.jacobian(safe)
        c = iv.mid(safe)
        pc = Interval(c, c.copy())
        fc = self.evaluate(pc)
        dx = safe - pc
        d = [dx[..., j] for j in range(self.k)]
        for i in range(self.m):
            terms = [jac[..., i, j] * d[j] for j in range(self.k)]
            for j in range(self.k):
                rest = cons[..., i] - fc[..., i]
                for q in range(self.k):
                    if q != j:
                        rest = rest - terms[q]
                d[j] = mul_rev(jac[..., i, j], rest, d[j])
                terms[j] = jac[..., i, j] * d[j]
            total = fc[..., i]
            for q in range(self.k):
                total = total + terms[q]
            dead |= np.isnan(iv.intersection(total, cons[..., i]).lo)
        for j in range(self.k):
            dead |= np.isnan(d[j].lo)
        out = iv.intersection(safe, pc + iv.stack(d, axis=-1))
        return _kill(out, dead | np.isnan(out.lo).any(axis=-1))

    def _backward(self, vals: list[Interval]) -> None:
        for pos in range(len(self.nodes) - 1, -1, -1):
            n = self.nodes[pos]
            if n.op in ("var", "const"):
                continue
            z = vals[pos]
            ai = self._args[pos]
            if n.op == "add":
                a, b = vals[ai[0]], vals[ai[1]]
                vals[ai[0]] = iv.intersection(a, z - b)
                vals[ai[1]] = iv.intersection(b, z - vals[ai[0]])
            elif n.op == "sub":
                a, b = vals[ai[0]], vals[ai[1]]
                vals[ai[0]] = iv.intersection(a, z + b)
                vals[ai[1]] = iv.intersection(b, vals[ai[0]] - z)
            elif n.op == "mul":
                a, b = vals[ai[0]], vals[ai[1]]
                vals[ai[0]] = mul_rev(b, z, a)
                vals[ai[1]] = mul_rev(vals[ai[0]], z, b)
            elif n.op == "neg":
                vals[ai[0]] = iv.intersection(vals[ai[0]], -z)
            elif n.op == "sin":
                vals[ai[0]] = sin_rev(z, vals[ai[0]])
            elif n.op == "cos":
                vals[ai[0]] = cos_rev(z, vals[ai[0]])
            elif n.op == "sqr":
                vals[ai[0]] = sqr_rev(z, vals[ai[0]])


def _dense(g: dict[int, Interval | None], v: int, shape: tuple[int, ...]) -> Interval:
    """Entry ``v`` of a sparse gradient as an array (an exact 1 made explicit)."""
    e = g[v]
    if e is None:
        return Interval(np.ones(shape), np.ones(shape))
    return e


def _scale(e: Interval | None, factor: Interval) -> Interval:
    """``e * factor`` for a sparse gradient entry (``None`` is an exact 1)."""
    return factor if e is None else e * factor


def _kill(boxes: Interval, dead: Bool) -> Interval:
    """Rows marked ``dead`` made empty in every column."""
    if not dead.any():
        return boxes
    return Interval(
        np.where(dead[..., None], np.nan, boxes.lo), np.where(dead[..., None], np.nan, boxes.hi)
    )


# ---------------------------------------------------------------------- inverse problems
@dataclass
class InverseProblem:
    """``f(x, p)`` with unknowns ``x`` (n) and nuisance parameters ``p`` held as intervals.

    The variables of ``function`` are the ``n`` unknowns followed by the nuisance
    parameters, whose admissible values are the box ``nuisance``. The methods take batches
    of unknown boxes (B, n) and are what :func:`premo.design.paving.pave` calls:
    :meth:`inclusion` (natural form), :meth:`centered` (mean-value form) and
    :meth:`separate` (forward-backward contractions).
    """

    function: Function
    n: int
    nuisance: Interval = field(default_factory=lambda: Interval(np.zeros(0), np.zeros(0)))

    def __post_init__(self) -> None:
        if self.n + self.nuisance.shape[-1] != self.function.k:
            raise ValueError(
                f"the function has {self.function.k} variables, but {self.n} unknowns and "
                f"{self.nuisance.shape[-1]} nuisance parameters were given"
            )

    def _full(self, boxes: Interval) -> Interval:
        b = boxes.shape[0]
        p = self.nuisance.shape[-1]
        if p == 0:
            return boxes
        nuis = Interval(
            np.broadcast_to(self.nuisance.lo, (b, p)), np.broadcast_to(self.nuisance.hi, (b, p))
        )
        return iv.concatenate([boxes, nuis], axis=-1)

    def inclusion(self, boxes: Interval) -> Interval:
        """Natural enclosure of ``{f(x, p) : x in box, p in nuisance}``: (B, m)."""
        cols = [Interval(boxes.lo[:, j], boxes.hi[:, j]) for j in range(self.n)]
        cols += [self.nuisance[j] for j in range(self.nuisance.shape[-1])]
        outs = self.function.evaluate_columns(cols)
        return Interval(np.stack([o.lo for o in outs], -1), np.stack([o.hi for o in outs], -1))

    def centered(self, boxes: Interval) -> Interval:
        """Mean-value enclosure over unknowns and nuisance: (B, m)."""
        return self.function.centered(self._full(boxes))

    def separate(self, boxes: Interval, target: Interval) -> tuple[Interval, Interval]:
        """Outer and inner contractions of boxes (B, n) for the target box (m,).

        Returns
        -------
        outer : Interval, shape (B, n)
            Keeps every ``x`` of the box with ``f(x, p) in target`` for some ``p``: what it
            removes is outside the solution set.
        inner : Interval, shape (B, n)
            Keeps every ``x`` with ``f(x, p)`` outside the interior of the target for some
            ``p`` (hull over the 2 m closed half-spaces of the complement): what it removes
            maps into the target for every nuisance value, so is inside the solution set.
        """
        m = self.function.m
        full = self._full(boxes)
        n = self.n
        tgt = iv.as_interval(target)
        nat = self.function.evaluate(full)
        inside = np.ones(boxes.shape[0], dtype=bool)
        outside = np.zeros(boxes.shape[0], dtype=bool)
        for j in range(m):
            inside &= (nat.lo[:, j] >= tgt.lo[j]) & (nat.hi[:, j] <= tgt.hi[j])
            outside |= (nat.hi[:, j] < tgt.lo[j]) | (nat.lo[:, j] > tgt.hi[j])
            outside |= np.isnan(nat.lo[:, j])
        open_ = ~(inside | outside)
        # only the constraints a box's natural image can meet are contracted, in one batch:
        # the target for undecided boxes, a half-space of the complement where the image
        # reaches it (elsewhere that contraction is empty)
        groups: list[tuple[int, NDArray[np.intp], Float, Float]] = []
        rows = np.flatnonzero(open_)
        groups.append((-1, rows, tgt.lo, tgt.hi))
        for j in range(m):
            for side in (0, 1):
                reach = nat.lo[:, j] <= tgt.lo[j] if side == 0 else nat.hi[:, j] >= tgt.hi[j]
                rows = np.flatnonzero(open_ & reach)
                lo_c = np.full(m, -np.inf)
                hi_c = np.full(m, np.inf)
                if side == 0:
                    hi_c[j] = tgt.lo[j]
                else:
                    lo_c[j] = tgt.hi[j]
                groups.append((j, rows, lo_c, hi_c))
        idx = np.concatenate([g[1] for g in groups])
        cons = Interval(
            np.concatenate([np.broadcast_to(g[2], (len(g[1]), m)) for g in groups]),
            np.concatenate([np.broadcast_to(g[3], (len(g[1]), m)) for g in groups]),
        )
        out = self.function.contract(full[idx], cons)[:, :n]
        # outer: the box where inside, empty where outside, contracted where undecided
        o_lo = np.where(outside[:, None], np.nan, boxes.lo)
        o_hi = np.where(outside[:, None], np.nan, boxes.hi)
        # inner: empty where inside (all proven), the box where outside, else the hull
        i_lo = np.where(outside[:, None], boxes.lo, np.nan)
        i_hi = np.where(outside[:, None], boxes.hi, np.nan)
        start = 0
        for g in groups:
            rows = g[1]
            part = out[start : start + len(rows)]
            start += len(rows)
            if g[0] < 0:
                o_lo[rows], o_hi[rows] = part.lo, part.hi
            else:
                i_lo[rows] = np.fmin(i_lo[rows], part.lo)
                i_hi[rows] = np.fmax(i_hi[rows], part.hi)
        return Interval(o_lo, o_hi), Interval(i_lo, i_hi)

    def sample_outputs(self, unknowns: ArrayLike, params: ArrayLike) -> Float:
        """Float outputs (..., m) at unknown points (..., n) and nuisance points (..., p)."""
        u = np.asarray(unknowns, dtype=np.float64)
        p = np.asarray(params, dtype=np.float64)
        shape = np.broadcast_shapes(u.shape[:-1], p.shape[:-1])
        u = np.broadcast_to(u, (*shape, u.shape[-1]))
        p = np.broadcast_to(p, (*shape, p.shape[-1]))
        return self.function.evaluate_points(np.concatenate([u, p], axis=-1))


def planar_two_link(
    l1: float | Interval = 1.0, l2: float | Interval = 1.0, *, unknown_links: bool = False
) -> InverseProblem:
    """The planar two-link arm of thesis section 6.1 as an :class:`InverseProblem`.

    ``x = l1 cos t1 + l2 cos(t1 + t2)``, ``y = l1 sin t1 + l2 sin(t1 + t2)``; angles in rad,
    lengths in the model's length unit.

    Parameters
    ----------
    l1, l2 : float or Interval
        Link lengths (an Interval is an uncertain length: a nuisance parameter).
    unknown_links : bool
        If true, the link lengths are unknowns too (a 4-D paving over
        ``(t1, t2, l1, l2)``, as the thesis's box counts suggest it was run), and ``l1``,
        ``l2`` are ignored.
    """
    t1, t2, a1, a2 = variables(4)
    s = t1 + t2
    x = a1 * cos(t1) + a2 * cos(s)
    y = a1 * sin(t1) + a2 * sin(s)
    f = Function([x, y], 4)
    if unknown_links:
        return InverseProblem(f, 4)
    links = iv.stack([iv.as_interval(l1), iv.as_interval(l2)])
    return InverseProblem(f, 2, links)
