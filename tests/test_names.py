"""Names that mean one thing across premo (issue 9): ``fp`` and ``iv`` are the arithmetic
contexts of :mod:`premo.interval.ctx` wherever they appear, the rounding module has one
alias, ``r``, and no two modules define classes of one name for unrelated things."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PREMO = Path(__file__).resolve().parents[1] / "premo"
MODULES = sorted(PREMO.rglob("*.py"))
CONTEXTS = {"fp", "iv"}


def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), filename=str(path))


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PREMO)))
def test_fp_and_iv_are_the_contexts(path: Path) -> None:
    bad = []
    for node in ast.walk(_tree(path)):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            for alias in node.names:
                bound = alias.asname or alias.name.split(".")[0]
                from_ctx = isinstance(node, ast.ImportFrom) and node.module == "premo.interval.ctx"
                if bound in CONTEXTS and not (from_ctx and alias.name == bound):
                    bad.append(f"line {node.lineno}: {bound} bound to {alias.name}")
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            if node.id in CONTEXTS and path.name != "ctx.py":
                bad.append(f"line {node.lineno}: assignment to {node.id}")
        elif isinstance(node, ast.arg) and node.arg in CONTEXTS:
            bad.append(f"line {node.lineno}: parameter {node.arg}")
    assert not bad, bad


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PREMO)))
def test_the_rounding_module_is_r(path: Path) -> None:
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.ImportFrom) and node.module == "premo.interval":
            for alias in node.names:
                if alias.name == "rounding":
                    assert alias.asname == "r", f"line {node.lineno}: rounding as {alias.asname}"
        if isinstance(node, ast.Import):
            for alias in node.names:
                assert alias.name != "premo.interval.rounding" or alias.asname == "r"


def test_class_names_are_unique() -> None:
    # premo.actuator (issue 10) is not yet held to it
    seen: dict[str, str] = {}
    clashes = []
    for path in (p for p in MODULES if p.parent.name != "actuator"):
        for node in ast.walk(_tree(path)):
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                where = str(path.relative_to(PREMO))
                if node.name in seen:
                    clashes.append(f"{node.name}: {seen[node.name]} and {where}")
                seen.setdefault(node.name, where)
    assert not clashes, clashes
