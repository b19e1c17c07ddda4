"""The expression-graph context: code written once against a context, recorded as a graph.

Running the chain's kinematics (or any code written against
:class:`~premo.interval.ctx.Context`) on :data:`graph_ctx` builds the
:class:`~premo.design.graph.Node` graph of the very same computation: parameters are
variable nodes (held in a :class:`NodeVector`), fixed numbers constants, and every operation
a node. The natural and centered forms and the contractor of :mod:`premo.design.graph` and
:mod:`premo.design.contractors` then run on that graph. What the graph cannot record (a
square root, a matrix exponential) raises :class:`NotTraceable`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from premo.design.graph import Node, as_node, constant, cos, point, sin, sqr
from premo.interval import Interval
from premo.interval.ctx import Context, iv


class NotTraceable(Exception):
    """Code that the expression graph cannot record (a square root, an uncertain axis)."""


class NodeVector:
    """A list of graph nodes indexed like ``P[..., i]``."""

    def __init__(self, items: Sequence[Any]) -> None:
        self.items = list(items)

    def __getitem__(self, key: Any) -> Any:
        i = key[-1] if isinstance(key, tuple) else key
        return self.items[i]


class GraphContext:
    """The arithmetic context whose operations build graph nodes (a tracer)."""

    name = "graph"

    @staticmethod
    def asarray(x: Any) -> Node:
        return as_node(x)

    @staticmethod
    def constant(nominal: float, lo: float, hi: float) -> Any:
        """A fixed quantity in ``[lo, hi]``: a float, or a constant node of its interval."""
        if lo == hi:
            return float(lo)
        return constant(Interval(np.array(lo), np.array(hi)))

    @staticmethod
    def sin(x: Any) -> Node:
        return sin(as_node(x))

    @staticmethod
    def cos(x: Any) -> Node:
        return cos(as_node(x))

    @staticmethod
    def sqr(x: Any) -> Node:
        return sqr(as_node(x))

    @staticmethod
    def vers(x: Any) -> Node:
        # 1 - cos x = 2 sin^2(x/2): no cancellation near 0
        return 2.0 * sqr(sin(0.5 * as_node(x)))

    @staticmethod
    def sqrt(x: Any) -> Node:
        raise NotTraceable("sqrt")

    @staticmethod
    def zeros_like(x: Any) -> float:
        return 0.0

    @staticmethod
    def fold(x: Any) -> Any:
        if isinstance(x, Node) and x.op == "const" and x.value is not None:
            c = point(x)
            return c if c in (0.0, 1.0, -1.0) else x
        return x

    @staticmethod
    def stack(xs: Sequence[Any], axis: int = -1) -> NodeVector:
        return NodeVector(xs)

    @staticmethod
    def normalize(v: NodeVector) -> NodeVector:
        """Unit vector of a constant vector, enclosed; an uncertain one is not traceable
        (the graph has no square root)."""
        nodes = [as_node(c) for c in v.items]
        known = [n.value for n in nodes if n.op == "const" and n.value is not None]
        if len(known) != len(nodes):
            raise NotTraceable("uncertain joint axis")
        lo = np.array([float(x.lo) for x in known])
        hi = np.array([float(x.hi) for x in known])
        e = iv.normalize(Interval(lo, hi))
        return NodeVector([constant(e[i]) for i in range(3)])

    @staticmethod
    def meet(x: Any, other: Any) -> Any:
        return x

    @staticmethod
    def expm(m: Any, order: int = 5) -> Any:
        raise NotTraceable("matrix exponential")

    @staticmethod
    def batch(x: Any, shape: tuple[int, ...]) -> Any:
        return x


graph_ctx: Context = GraphContext()

__all__ = ["GraphContext", "NodeVector", "NotTraceable", "graph_ctx"]
