"""Expression graphs: built by hand or traced from code, evaluated through the contexts.

A :class:`Node` is a node of a directed acyclic graph built with ``+ - *``, unary minus and
:func:`sin`, :func:`cos`, :func:`sqr` over numbered variables (:func:`variables`), or traced
from code written against an arithmetic context by running it on the graph context of
:mod:`premo.design.trace` (the chain's kinematics: :mod:`premo.design.inverse`). A
:class:`Function` takes the output nodes and evaluates them in one walk
(:meth:`Function.walk`) through any elementwise context (:class:`~premo.interval.ctx.Elementwise`):

- on intervals, the natural interval extension (:meth:`~Function.evaluate`; shared
  subexpressions once);
- on floats, the point values (:meth:`~Function.evaluate_points`, for sampling);
- on sparse dual numbers (:mod:`premo.interval.sparse_dual`), the interval Jacobian
  (:meth:`~Function.jacobian`) and with it the mean-value form (:meth:`~Function.centered`).

Everything is vectorized over the batch axis: a batch of ``B`` boxes of ``k`` variables is
an :class:`~premo.interval.Interval` of shape ``(B, k)``. The contraction of boxes by the
graph is :mod:`premo.design.contractors`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from premo import interval
from premo.interval import Interval
from premo.interval.ctx import Elementwise, fp, iv
from premo.interval.dual import linear_terms
from premo.interval.sparse_dual import SparseDual, sparse_dual_ctx

Float = NDArray[np.float64]

UNARY = ("neg", "sin", "cos", "sqr")
BINARY = ("add", "sub", "mul")


class Node:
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
        args: tuple[Node, ...] = (),
        index: int | None = None,
        value: Interval | None = None,
    ) -> None:
        self.op = op
        self.args = args
        self.index = index
        self.value = value

    def __add__(self, other: Node | float | Interval) -> Node:
        return _binary("add", self, as_node(other))

    def __radd__(self, other: float | Interval) -> Node:
        return _binary("add", as_node(other), self)

    def __sub__(self, other: Node | float | Interval) -> Node:
        return _binary("sub", self, as_node(other))

    def __rsub__(self, other: float | Interval) -> Node:
        return _binary("sub", as_node(other), self)

    def __mul__(self, other: Node | float | Interval) -> Node:
        return _binary("mul", self, as_node(other))

    def __rmul__(self, other: float | Interval) -> Node:
        return _binary("mul", as_node(other), self)

    def __neg__(self) -> Node:
        if self.op == "const" and self.value is not None:
            return Node("const", value=interval.neg(self.value))
        return Node("neg", (self,))

    def __repr__(self) -> str:
        if self.op == "var":
            return f"x{self.index}"
        if self.op == "const":
            return repr(self.value)
        return f"{self.op}({', '.join(map(repr, self.args))})"


def apply(ctx: Elementwise, op: str, args: Sequence[Any]) -> Any:
    """Operation ``op`` of a node on the values ``args`` of its arguments, on ``ctx``."""
    if op == "add":
        return args[0] + args[1]
    if op == "sub":
        return args[0] - args[1]
    if op == "mul":
        return args[0] * args[1]
    if op == "neg":
        return -args[0]
    if op == "sin":
        return ctx.sin(args[0])
    if op == "cos":
        return ctx.cos(args[0])
    if op == "sqr":
        return ctx.sqr(args[0])
    raise ValueError(f"unknown expression operation {op!r}")


def point(e: Node) -> float | None:
    """The value of a constant node that is a single number, else None."""
    if e.op == "const" and e.value is not None:
        lo, hi = float(e.value.lo), float(e.value.hi)
        if lo == hi:
            return lo
    return None


def _binary(op: str, a: Node, b: Node) -> Node:
    """A binary node, folded where that is exact: constants combine in interval arithmetic
    (an enclosure, as the graph itself would compute), ``x + 0``, ``x - 0`` and ``x * 1``
    give ``x``, and ``x * 0`` gives 0 (variables are bounded, so never infinite)."""
    if a.op == "const" and b.op == "const" and a.value is not None and b.value is not None:
        return Node("const", value=apply(iv, op, [a.value, b.value]))
    pa, pb = point(a), point(b)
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
    return Node(op, (a, b))


def as_node(x: Node | float | Interval) -> Node:
    """``x`` as a graph node: nodes pass through, numbers and intervals become constants."""
    if isinstance(x, Node):
        return x
    return constant(x)


def constant(c: float | Interval) -> Node:
    """A constant node (a float is the exact binary64 number; an Interval is enclosed).

    Raises
    ------
    ValueError
        If ``c`` is not one number or one interval.
    """
    value = interval.as_interval(c)
    if value.shape != ():
        raise ValueError(f"a constant node holds one interval, got shape {value.shape}")
    return Node("const", value=value)


def variables(k: int) -> list[Node]:
    """``k`` variable nodes ``x0 ... x{k-1}`` (columns of the boxes evaluated)."""
    return [Node("var", index=i) for i in range(k)]


def _unary(op: str, e: Node) -> Node:
    if e.op == "const" and e.value is not None:
        return Node("const", value=apply(iv, op, [e.value]))
    return Node(op, (e,))


def sin(e: Node) -> Node:
    """``sin(e)``."""
    return _unary("sin", e)


def cos(e: Node) -> Node:
    """``cos(e)``."""
    return _unary("cos", e)


def sqr(e: Node) -> Node:
    """``e**2``."""
    return _unary("sqr", e)


def topological(outputs: Sequence[Node]) -> list[Node]:
    """The nodes of the graph of ``outputs``, each after its arguments (each once)."""
    order: list[Node] = []
    seen: set[int] = set()
    stack: list[tuple[Node, bool]] = [(o, False) for o in reversed(outputs)]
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


def _broadcast(x: Any, shape: tuple[int, ...]) -> Interval:
    v = interval.as_interval(x)
    return v if v.shape == shape else v.broadcast_to(shape)


class Function:
    """Outputs ``f_0 ... f_{m-1}`` of an expression graph over ``k`` variables.

    Parameters
    ----------
    outputs : sequence of Node
        The output nodes (shared subgraphs are evaluated once).
    k : int
        Number of variables: the boxes evaluated have shape ``(B, k)``.
    """

    def __init__(self, outputs: Sequence[Node], k: int) -> None:
        self.outputs = list(outputs)
        self.k = k
        self.nodes = topological(self.outputs)
        where = {id(n): i for i, n in enumerate(self.nodes)}
        for n in self.nodes:
            if n.op == "var" and not (n.index is not None and 0 <= n.index < k):
                raise ValueError(f"variable x{n.index} outside the {k} variables of the function")
            if n.op not in ("var", "const", *UNARY, *BINARY):
                raise ValueError(f"unknown expression operation {n.op!r}")
        self.out = [where[id(o)] for o in self.outputs]
        # argument positions by index, not by object identity, so a Function survives
        # pickling (Dask ships it to worker processes)
        self.args = [[where[id(a)] for a in n.args] for n in self.nodes]
        # constants as (nominal, lo, hi), the form every context takes them in
        self._constants = {
            i: (float(interval.mid(n.value)), float(n.value.lo), float(n.value.hi))
            for i, n in enumerate(self.nodes)
            if n.op == "const" and n.value is not None
        }

    @property
    def m(self) -> int:
        """Number of outputs."""
        return len(self.outputs)

    def walk(
        self,
        ctx: Elementwise,
        leaves: Sequence[Any],
        narrow: Callable[[int, Any], Any] | None = None,
    ) -> list[Any]:
        """The value of every node (in :attr:`nodes` order) on the context ``ctx``.

        Parameters
        ----------
        ctx : Elementwise
            The context: intervals, floats, sparse duals, ...
        leaves : sequence
            The values of the ``k`` variables, values of ``ctx`` that broadcast together.
        narrow : callable, optional
            ``narrow(i, value)`` replaces the value of node ``i`` before its consumers see
            it (a contractor intersects it with what it already knows).
        """
        vals: list[Any] = []
        for i, n in enumerate(self.nodes):
            if n.op == "var":
                assert n.index is not None
                v = leaves[n.index]
            elif n.op == "const":
                v = ctx.constant(*self._constants[i])
            else:
                v = apply(ctx, n.op, [vals[q] for q in self.args[i]])
            vals.append(v if narrow is None else narrow(i, v))
        return vals

    def evaluate_columns(self, columns: Sequence[Interval]) -> list[Interval]:
        """Natural extension on variables given as ``k`` broadcastable interval arrays.

        A variable fixed for the whole batch (a nuisance parameter) can be a 0-d interval.
        Returns the ``m`` outputs, broadcast to the common shape.
        """
        vals = self.walk(iv, columns)
        shape = np.broadcast_shapes(*(c.shape for c in columns))
        return [_broadcast(vals[i], shape) for i in self.out]

    def evaluate(self, boxes: Interval) -> Interval:
        """Natural interval extension on boxes (B, k): outputs (B, m)."""
        outs = self.evaluate_columns([boxes[..., j] for j in range(self.k)])
        return iv.stack(outs, axis=-1)

    def evaluate_points(self, points: ArrayLike) -> Float:
        """Float evaluation at points (..., k) (for sampling; not rounded outward)."""
        p = np.asarray(points, dtype=np.float64)
        vals = self.walk(fp, [p[..., j] for j in range(self.k)])
        return np.stack([np.broadcast_to(vals[i], p.shape[:-1]) for i in self.out], axis=-1)

    def jacobian(self, boxes: Interval) -> tuple[Interval, Interval]:
        """Natural values (B, m) and an interval Jacobian (B, m, k) over boxes (B, k).

        Forward-mode differentiation with interval arithmetic (sparse duals): every entry
        of the Jacobian encloses the partial derivative over the whole box.
        """
        shape = boxes.shape[:-1]
        leaves = [SparseDual.variable(boxes[..., j], j) for j in range(self.k)]
        vals = self.walk(sparse_dual_ctx, leaves)
        outs = [SparseDual.coerce(vals[o]) for o in self.out]
        rows = [iv.stack([_broadcast(d.dense(v), shape) for v in range(self.k)], -1) for d in outs]
        values = iv.stack([_broadcast(d.x, shape) for d in outs], axis=-1)
        return values, iv.stack(rows, axis=-2)

    def centered(self, boxes: Interval) -> Interval:
        """Mean-value form on boxes (B, k), intersected with the natural form: (B, m).

        ``f(c) + J(X) (X - c)`` with ``c`` the box midpoints; ``f(c)`` is evaluated with
        interval arithmetic on the point boxes, so the enclosure is rigorous. Its
        overestimation shrinks quadratically with the box width (the natural form's
        linearly), which is what decides boxes near the boundary of the inner set.
        """
        natural, jac = self.jacobian(boxes)
        c = interval.mid(boxes)
        centre = Interval(c, c.copy())
        fc = self.evaluate(centre)
        # the Jacobian as one output of (k, B, m), against deltas (k, B, 1)
        (lin,) = linear_terms(
            [jac.transpose(jac.ndim - 1, *range(jac.ndim - 1))],
            boxes[..., None, :],
            centre[..., None, :],
            range(self.k),
        )
        assert lin is not None
        return interval.intersection(fc + lin, natural)


__all__ = [
    "Function",
    "Node",
    "apply",
    "as_node",
    "constant",
    "cos",
    "point",
    "sin",
    "sqr",
    "topological",
    "variables",
]
