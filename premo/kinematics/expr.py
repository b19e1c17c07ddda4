"""Arithmetic expressions over named model parameters, parsed safely (no ``eval``).

Grammar: numbers, parameter names, ``pi``, ``+ - * / **`` (``**`` with an integer exponent),
unary minus and plus, parentheses, and the functions ``sin cos sqrt``. Expressions are parsed
with :mod:`ast` and only these nodes are accepted; evaluation walks the tree with an
arithmetic context, so the same expression runs on floats (Monte Carlo keeps every
correlation exactly), on intervals (a sound natural extension) and on dual numbers.
"""

from __future__ import annotations

import ast
import dataclasses
import math
from dataclasses import dataclass
from typing import Any, cast

from premo.interval.ctx import Elementwise
from premo.interval.exact import PI, Exact, parse_decimal

FUNCTIONS = ("sin", "cos", "sqrt")
CONSTANTS = {"pi": math.pi}
_PI = (math.pi, *PI.enclose())


class ExpressionError(ValueError):
    """An expression that premo cannot accept; the message says why."""


Literal = tuple[float, float, float]  # nominal, lo, hi of a decimal constant


@dataclass(frozen=True)
class Expr:
    """A parsed expression: its source text, its syntax tree, and the enclosures of its
    decimal constants (keyed by their column span), read exactly from the text."""

    text: str
    tree: ast.expr = dataclasses.field(compare=False, hash=False)
    literals: dict[tuple[int, int], Literal] = dataclasses.field(
        default_factory=dict, compare=False, hash=False
    )

    @property
    def names(self) -> frozenset[str]:
        """Parameter names the expression uses."""
        return frozenset(
            n.id
            for n in ast.walk(self.tree)
            if isinstance(n, ast.Name) and n.id not in FUNCTIONS and n.id not in CONSTANTS
        )

    def evaluate(self, ctx: Elementwise, env: dict[str, Any]) -> Any:
        """Evaluate with ``ctx`` (``fp``, ``iv``, the dual or the graph context); ``env``
        maps names to values of that context. Constants enter through ``ctx.constant``: the nearest
        float on floats, the enclosure of the decimal written on intervals."""
        return _eval(self.tree, ctx, env, self.literals)


def parse(text: str) -> Expr:
    """Parse ``text``; raise :class:`ExpressionError` for anything outside the grammar."""
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as exc:
        body = text.strip()
        if not body:
            raise ExpressionError("an empty expression") from None
        if body.endswith(("+", "-", "*", "/", "(")) or body.count("(") > body.count(")"):
            raise ExpressionError(
                f"{text!r} is incomplete: an operand or a ')' is missing at its end"
            ) from None
        raise ExpressionError(f"cannot parse expression {text!r}: {exc.msg}") from None
    _check(tree, text)
    return Expr(text, tree, _literals(tree, text.strip()))


def _literals(tree: ast.AST, source: str) -> dict[tuple[int, int], Literal]:
    """The exact enclosure of every number written in ``source`` (not the float Python
    parsed it to: ``0.1`` is 1/10)."""
    out: dict[tuple[int, int], Literal] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant):
            segment = ast.get_source_segment(source, node) or repr(node.value)
            try:
                exact = parse_decimal(segment)
            except (ValueError, OverflowError):
                exact = Exact.of(cast(float, node.value))
            out[_span(node)] = (exact.nearest(), *exact.enclose())
    return out


def _span(node: ast.expr) -> tuple[int, int]:
    return node.col_offset, node.end_col_offset or node.col_offset


def _check(node: ast.AST, text: str) -> None:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"only numbers may appear as constants in {text!r}")
        return
    if isinstance(node, ast.Name):
        if node.id in FUNCTIONS:
            raise ExpressionError(f"function {node.id!r} must be called in {text!r}")
        return
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        _check(node.operand, text)
        return
    if isinstance(node, ast.BinOp) and isinstance(
        node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
    ):
        if isinstance(node.op, ast.Pow):
            exp = node.right
            neg = isinstance(exp, ast.UnaryOp) and isinstance(exp.op, ast.USub)
            inner = exp.operand if neg and isinstance(exp, ast.UnaryOp) else exp
            if not (
                isinstance(inner, ast.Constant)
                and isinstance(inner.value, int)
                and not isinstance(inner.value, bool)
            ):
                raise ExpressionError(f"'**' needs an integer exponent in {text!r}")
        _check(node.left, text)
        _check(node.right, text)
        return
    if isinstance(node, ast.Call):
        if not (isinstance(node.func, ast.Name) and node.func.id in FUNCTIONS):
            called = node.func.id if isinstance(node.func, ast.Name) else ast.unparse(node.func)
            raise ExpressionError(
                f"calling {called!r} is not allowed in {text!r}: the only functions are "
                f"{', '.join(FUNCTIONS)}"
            )
        if len(node.args) != 1 or node.keywords:
            raise ExpressionError(f"{node.func.id}() takes one argument in {text!r}")
        _check(node.args[0], text)
        return
    part = ast.unparse(node) if isinstance(node, ast.expr) else type(node).__name__
    raise ExpressionError(
        f"{text!r} is not an arithmetic expression: {part!r} is not allowed (allowed: numbers, "
        f"parameter names, + - * / ** (integer), parentheses, {', '.join(FUNCTIONS)})"
    )


def _int_power(ctx: Elementwise, x: Any, n: int) -> Any:
    if n == 0:
        return 1.0
    if n < 0:
        return 1.0 / _int_power(ctx, x, -n)
    if n == 2:
        return ctx.sqr(x)
    result = x
    for _ in range(n - 1):
        result = result * x
    return result


def _call(ctx: Elementwise, name: str, arg: Any) -> Any:
    """The function ``name`` of :data:`FUNCTIONS` on the context."""
    if name == "sin":
        return ctx.sin(arg)
    if name == "cos":
        return ctx.cos(arg)
    return ctx.sqrt(arg)


def _eval(node: ast.AST, ctx: Elementwise, env: dict[str, Any], lits: dict[Any, Literal]) -> Any:
    if isinstance(node, ast.Constant):
        span = _span(node)
        if span not in lits:  # a tree built by hand, not by parse()
            e = Exact.of(cast(float, node.value))
            lits[span] = (e.nearest(), *e.enclose())
        return ctx.constant(*lits[span])
    if isinstance(node, ast.Name):
        if node.id in CONSTANTS:
            return ctx.constant(*_PI)
        return env[node.id]
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, ctx, env, lits)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp):
        a = _eval(node.left, ctx, env, lits)
        if isinstance(node.op, ast.Pow):
            r: Any = node.right  # checked by _check: an int constant, maybe negated
            n = -cast(Any, r.operand).value if isinstance(r, ast.UnaryOp) else r.value
            return _int_power(ctx, a, int(n))
        b = _eval(node.right, ctx, env, lits)
        if isinstance(node.op, ast.Add):
            return a + b
        if isinstance(node.op, ast.Sub):
            return a - b
        if isinstance(node.op, ast.Mult):
            return a * b
        return a / b
    if isinstance(node, ast.Call):
        arg = _eval(node.args[0], ctx, env, lits)
        return _call(ctx, cast(ast.Name, node.func).id, arg)
    raise ExpressionError("unreachable: unchecked expression node")
