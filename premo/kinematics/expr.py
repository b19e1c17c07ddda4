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

FUNCTIONS = ("sin", "cos", "sqrt")
CONSTANTS = {"pi": math.pi}


class ExpressionError(ValueError):
    """An expression that premo cannot accept; the message says why."""


@dataclass(frozen=True)
class Expr:
    """A parsed expression: its source text and its syntax tree."""

    text: str
    tree: ast.expr = dataclasses.field(compare=False, hash=False)

    @property
    def names(self) -> frozenset[str]:
        """Parameter names the expression uses."""
        return frozenset(
            n.id
            for n in ast.walk(self.tree)
            if isinstance(n, ast.Name) and n.id not in FUNCTIONS and n.id not in CONSTANTS
        )

    def evaluate(self, ctx: Any, env: dict[str, Any]) -> Any:
        """Evaluate with ``ctx`` (``fp``, ``iv`` or the dual context); ``env`` maps names
        to values of that context."""
        return _eval(self.tree, ctx, env)


def parse(text: str) -> Expr:
    """Parse ``text``; raise :class:`ExpressionError` for anything outside the grammar."""
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as exc:
        raise ExpressionError(f"cannot parse expression {text!r}: {exc.msg}") from None
    _check(tree, text)
    return Expr(text, tree)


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
            raise ExpressionError(f"unknown function in {text!r}; allowed: {', '.join(FUNCTIONS)}")
        if len(node.args) != 1 or node.keywords:
            raise ExpressionError(f"{node.func.id}() takes one argument in {text!r}")
        _check(node.args[0], text)
        return
    raise ExpressionError(
        f"{text!r} is not an arithmetic expression (allowed: numbers, parameter names, "
        f"+ - * / ** (integer), parentheses, {', '.join(FUNCTIONS)})"
    )


def _int_power(ctx: Any, x: Any, n: int) -> Any:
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


def _eval(node: ast.AST, ctx: Any, env: dict[str, Any]) -> Any:
    if isinstance(node, ast.Constant):
        return float(cast(float, node.value))
    if isinstance(node, ast.Name):
        if node.id in CONSTANTS:
            if ctx.name == "fp":
                return CONSTANTS[node.id]
            from premo.interval import Interval, rounding

            return Interval(rounding.PI_LO, rounding.PI_HI)
        return env[node.id]
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, ctx, env)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp):
        a = _eval(node.left, ctx, env)
        if isinstance(node.op, ast.Pow):
            r: Any = node.right  # checked by _check: an int constant, maybe negated
            n = -cast(Any, r.operand).value if isinstance(r, ast.UnaryOp) else r.value
            return _int_power(ctx, a, int(n))
        b = _eval(node.right, ctx, env)
        if isinstance(node.op, ast.Add):
            return a + b
        if isinstance(node.op, ast.Sub):
            return a - b
        if isinstance(node.op, ast.Mult):
            return a * b
        return a / b
    if isinstance(node, ast.Call):
        arg = _eval(node.args[0], ctx, env)
        return getattr(ctx, node.func.id)(arg)  # type: ignore[attr-defined]
    raise ExpressionError("unreachable: unchecked expression node")
