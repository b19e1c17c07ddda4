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

from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from premo.design.graph import Node, as_node, constant, cos, point, sin, sqr
from premo.design.graph import topological as graph_topological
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


# ---------------------------------------------------------------------- simplification
# A traced output is rewritten as a polynomial in atoms (variables, uncertain constants,
# sines and cosines of polynomials) with exact rational coefficients; products of sines and
# cosines are turned into sums (product-to-sum), so that a planar chain's
# ``cos t1 (l2 cos t2 + l1) - sin t1 sin t2 l2`` becomes ``l1 cos t1 + l2 cos(t1 + t2)``.
# Every step is an identity on the reals (exact arithmetic on the coefficients), so any
# interval evaluation of the result encloses the same function.

Atom = tuple[Any, ...]
Monomial = tuple[tuple[Atom, int], ...]
Poly = dict[Monomial, Fraction]

#: the largest polynomial a simplification may build before it gives up (no blowup)
MAX_TERMS = 64


class _TooBig(Exception):
    """The polynomial form would be larger than :data:`MAX_TERMS` (keep the original)."""


def _key(p: Poly) -> tuple[Any, ...]:
    return tuple(sorted(p.items()))


def _add(a: Poly, b: Poly, sign: int = 1) -> Poly:
    out = dict(a)
    for m, c in b.items():
        v = out.get(m, Fraction(0)) + sign * c
        if v:
            out[m] = v
        else:
            out.pop(m, None)
    if len(out) > MAX_TERMS:
        raise _TooBig
    return out


def _scale(a: Poly, c: Fraction) -> Poly:
    return {m: c * v for m, v in a.items()} if c else {}


def _trig(kind: str, angle: Poly) -> Poly:
    """``sin`` or ``cos`` of a polynomial as a polynomial: even and odd symmetry make the
    angle's leading coefficient positive; the angle 0 gives 0 or 1."""
    if not angle:
        return {(): Fraction(1)} if kind == "cos" else {}
    lead = min(angle)
    sign = Fraction(1)
    if angle[lead] < 0:
        angle = _scale(angle, Fraction(-1))
        sign = Fraction(-1 if kind == "sin" else 1)
    return {(((kind, _key(angle)), 1),): sign}


def _angle(atom: Atom) -> Poly:
    return dict(atom[1])


def _trig_pair(a: Atom, b: Atom) -> Poly:
    """The product of two trig atoms as a sum (product-to-sum identities)."""
    if a[0] == "cos" and b[0] == "sin":
        a, b = b, a
    x, y = _angle(a), _angle(b)
    plus, minus = _add(x, y), _add(x, y, -1)
    half = Fraction(1, 2)
    if a[0] == "cos":  # cos x cos y
        return _scale(_add(_trig("cos", minus), _trig("cos", plus)), half)
    if b[0] == "sin":  # sin x sin y
        return _scale(_add(_trig("cos", minus), _trig("cos", plus), -1), half)
    return _scale(_add(_trig("sin", plus), _trig("sin", minus)), half)  # sin x cos y


def _monomial(factors: dict[Atom, int]) -> Poly:
    """A product of atoms as a polynomial with at most one trig factor per term."""
    trig = [a for a, p in factors.items() for _ in range(p) if a[0] in ("sin", "cos")]
    rest = {a: p for a, p in factors.items() if a[0] not in ("sin", "cos")}
    poly: Poly = {(): Fraction(1)}
    if trig:
        poly = _trig(trig[0][0], _angle(trig[0]))
        for t in trig[1:]:
            acc: Poly = {}
            for m, c in poly.items():
                if m and m[-1][0][0] in ("sin", "cos"):
                    pre = m[:-1]
                    part = _trig_pair(m[-1][0], t)
                else:
                    pre, part = m, {((t, 1),): Fraction(1)}
                acc = _add(acc, _prefix(part, pre, c))
            poly = acc
    return _prefix(poly, tuple(sorted(rest.items())), Fraction(1))


def _prefix(p: Poly, pre: Monomial, c: Fraction) -> Poly:
    """``c * pre * p`` for a monomial ``pre`` free of trig atoms (trig atoms stay last)."""
    out: Poly = {}
    for m, v in p.items():
        merged: dict[Atom, int] = dict(pre)
        for a, e in m:
            merged[a] = merged.get(a, 0) + e
        key = tuple(sorted(merged.items(), key=lambda t: (t[0][0] in ("sin", "cos"), t)))
        out = _add(out, {key: c * v})
    return out


def _mul(a: Poly, b: Poly) -> Poly:
    out: Poly = {}
    for ma, ca in a.items():
        for mb, cb in b.items():
            factors: dict[Atom, int] = dict(ma)
            for at, e in mb:
                factors[at] = factors.get(at, 0) + e
            out = _add(out, _scale(_monomial(factors), ca * cb))
    return out


class _Polys:
    """Nodes to polynomials (memoized by node), and polynomials back to shared nodes."""

    def __init__(self, index: Callable[[int], int]) -> None:
        self.index = index
        self.consts: dict[int, Atom] = {}
        self.atoms: dict[Atom, Node] = {}
        self.memo: dict[int, Poly] = {}
        self.built: dict[tuple[Any, ...], Node] = {}
        self.copies: dict[int, Node] = {}

    def poly(self, node: Node) -> Poly:
        for n in graph_topological([node]):
            if id(n) not in self.memo:
                self.memo[id(n)] = self._convert(n)
        return self.memo[id(node)]

    def _convert(self, n: Node) -> Poly:
        if n.op == "var":
            assert n.index is not None
            atom: Atom = ("var", self.index(n.index))
            self.atoms.setdefault(atom, Node("var", index=atom[1]))
            return {((atom, 1),): Fraction(1)}
        if n.op == "const":
            c = point(n)
            if c is not None and np.isfinite(c):
                return {(): Fraction(c)} if c else {}
            # an uncertain constant is one real number: one atom per node
            atom = self.consts.setdefault(id(n), ("const", len(self.consts)))
            self.atoms[atom] = n
            return {((atom, 1),): Fraction(1)}
        a = [self.memo[id(x)] for x in n.args]
        if n.op == "add":
            return _add(a[0], a[1])
        if n.op == "sub":
            return _add(a[0], a[1], -1)
        if n.op == "neg":
            return _scale(a[0], Fraction(-1))
        if n.op == "mul":
            return _mul(a[0], a[1])
        if n.op == "sqr":
            return _mul(a[0], a[0])
        return _trig(n.op, a[0])

    def node(self, p: Poly) -> Node:
        """The polynomial as a sum of terms, ``+``/``-`` by the coefficients' signs."""
        key = _key(p)
        if key in self.built:
            return self.built[key]
        acc: Node | None = None
        for m, c in sorted(p.items()):
            term = self._term(m, abs(c))
            if acc is None:
                acc = term if c > 0 else -term
            else:
                acc = acc + term if c > 0 else acc - term
        out = constant(0.0) if acc is None else acc
        self.built[key] = out
        return out

    def _term(self, m: Monomial, c: Fraction) -> Node:
        if float(c) != c:
            raise _TooBig  # a coefficient that is no float: keep the original
        factors: list[Node] = [] if c == 1 else [constant(float(c))]
        for atom, e in m:
            if atom[0] in ("sin", "cos"):
                a = self.built.get(("atom", atom))
                if a is None:
                    a = (
                        sin(self.node(_angle(atom)))
                        if atom[0] == "sin"
                        else cos(self.node(_angle(atom)))
                    )
                    self.built[("atom", atom)] = a
            else:
                a = self.atoms[atom]
            factors += [sqr(a)] * (e // 2) + [a] * (e % 2)
        if not factors:
            return constant(float(c))
        out = factors[0]
        for f in factors[1:]:
            out = out * f
        return out


def simplify(
    outputs: Sequence[Node], index: Callable[[int], int] | None = None
) -> tuple[list[Node], bool]:
    """Outputs rewritten as exact identities on the reals, with variables renumbered.

    Each output becomes a sum of products of variables, uncertain constants and one sine or
    cosine (of a sum of variables) where that has no more nodes than the traced graph (a
    planar chain: ``l1 cos t1 + l2 cos(t1 + t2)``); otherwise it is kept as traced.

    Parameters
    ----------
    outputs : sequence of Node
    index : callable, optional
        New index of each variable (the identity by default).

    Returns
    -------
    outputs : list of Node
        A graph of its own (the variables are new nodes).
    changed : bool
        Whether some output was rewritten.
    """
    idx = index or (lambda i: i)
    polys = _Polys(idx)
    out: list[Node] = []
    changed = False
    for o in outputs:
        try:
            new = polys.node(polys.poly(o))
        except _TooBig:
            new = None
        if new is not None and len(graph_topological([new])) < len(graph_topological([o])):
            out.append(new)
            changed = True
        else:
            out.append(relabel(o, polys))
    return out, changed


def renumber(outputs: Sequence[Node], index: Callable[[int], int]) -> list[Node]:
    """A copy of the graph of ``outputs`` with variable ``i`` renumbered ``index(i)``."""
    polys = _Polys(index)
    return [relabel(o, polys) for o in outputs]


def relabel(node: Node, polys: _Polys) -> Node:
    """A copy of the graph of ``node`` with the variables of ``polys`` (renumbered)."""
    copies = polys.copies
    for n in graph_topological([node]):
        if id(n) in copies:
            continue
        if n.op == "var":
            assert n.index is not None
            atom: Atom = ("var", polys.index(n.index))
            copies[id(n)] = polys.atoms.setdefault(atom, Node("var", index=atom[1]))
        elif n.op == "const":
            copies[id(n)] = n
        else:
            copies[id(n)] = Node(n.op, tuple(copies[id(a)] for a in n.args))
    return copies[id(node)]


__all__ = [
    "GraphContext",
    "NodeVector",
    "NotTraceable",
    "graph_ctx",
    "relabel",
    "renumber",
    "simplify",
]
