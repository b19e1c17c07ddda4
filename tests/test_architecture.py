"""The structure ARCHITECTURE.md describes, checked on the source: the import rules between
premo's packages, no import cycle between its modules, no module over 500 lines, and no
terminal (progress bars, signal handlers) below the command line.

The imports are read from the syntax tree of every module of ``premo/``: module-level,
inside functions and methods, and under ``if TYPE_CHECKING``, since each of them is a place
where one module knows another. ``from premo.a import b`` names the module ``premo.a.b`` when
there is one, else ``premo.a``.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[1] / "premo"
MAX_LINES = 500

# each unit of the layering (a package, or a module at the top of premo) and what it may
# import besides itself; the table ARCHITECTURE.md draws
_FOUNDATION = {"errors", "interval", "units", "yamlfile"}
_MATHS = _FOUNDATION | {"kinematics", "analysis", "design", "microagent", "actuator"}
ALLOWED: dict[str, set[str]] = {
    "errors": set(),
    "interval": set(),
    "units": {"errors", "interval"},
    "yamlfile": {"errors", "interval"},
    "kinematics": _FOUNDATION,
    "analysis": _FOUNDATION | {"kinematics"},
    "design": _FOUNDATION | {"kinematics", "analysis"},
    # interval: guaranteed bounds on the thermal network over a tolerance box (robustness_swing)
    "microagent": {"errors", "interval", "units", "yamlfile"},
    "actuator": _FOUNDATION | {"kinematics"},
    "viz": _MATHS,
    "cli": _MATHS | {"viz", "premo"},
    "premo": _MATHS,
    "__main__": {"cli"},
}


def module_name(path: Path, root: Path = SOURCE) -> str:
    """``premo.a.b`` for ``root/a/b.py`` and for ``root/a/b/__init__.py``."""
    parts = [root.name, *path.relative_to(root).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(tree: ast.AST, module: str, is_package: bool, known: set[str]) -> set[str]:
    """The premo modules ``module`` imports anywhere in ``tree`` (relative ones resolved)."""
    package = module if is_package else module.rpartition(".")[0]
    top = module.split(".")[0]
    out: set[str] = set()

    def nearest(name: str) -> str:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name

    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(nearest(a.name) for a in node.names if a.name.split(".")[0] == top)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            if base.split(".")[0] != top:
                continue
            for a in node.names:
                full = f"{base}.{a.name}"
                out.add(full if full in known else nearest(base))
    out.discard("")
    return out


def import_graph(root: Path = SOURCE) -> dict[str, set[str]]:
    """Module -> the premo modules it imports, for every module below ``root``."""
    paths = {module_name(p, root): p for p in sorted(root.rglob("*.py"))}
    known = set(paths)
    return {
        m: imports(ast.parse(p.read_text(encoding="utf-8")), m, p.name == "__init__.py", known)
        for m, p in paths.items()
    }


def unit_of(module: str) -> str:
    """The layering unit of a module: its package below premo, or the top-level module."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def cycles(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module, and modules importing
    themselves (Tarjan's algorithm, iterative), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, ()))))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1 or node in graph.get(node, ()):
                    found.append(sorted(component))
    return found


GRAPH = import_graph()
#: modules that belong to the terminal: only the command line imports them
TERMINAL = {"rich", "signal"}
#: library modules known to draw on the terminal still (work in progress elsewhere)
KNOWN_TERMINAL: set[str] = set()


def external_imports(path: Path) -> set[str]:
    """The top-level names of the modules outside premo that ``path`` imports anywhere."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and not node.level and node.module:
            out.add(node.module.split(".")[0])
    return out - {"premo"}


def test_every_unit_has_a_rule() -> None:
    assert {unit_of(m) for m in GRAPH} <= set(ALLOWED)


def against_the_layers(graph: Mapping[str, Iterable[str]]) -> list[str]:
    """Every import from one unit into another that :data:`ALLOWED` does not allow."""
    return sorted(
        f"{m} imports {t}"
        for m, targets in graph.items()
        for t in targets
        if unit_of(t) != unit_of(m) and unit_of(t) not in ALLOWED[unit_of(m)]
    )


def test_imports_follow_the_layers() -> None:
    wrong = against_the_layers(GRAPH)
    assert not wrong, "imports against ARCHITECTURE.md:\n" + "\n".join(wrong)


def test_no_import_cycle() -> None:
    found = cycles(GRAPH)
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


@pytest.mark.parametrize("path", sorted(SOURCE.rglob("*.py")), ids=lambda p: module_name(p))
def test_module_size(path: Path) -> None:
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{module_name(path)} has {lines} lines"


def _terminal_imports(modules: set[str] | None = None) -> list[str]:
    return sorted(
        f"{module_name(p)} imports {', '.join(sorted(external_imports(p) & TERMINAL))}"
        for p in SOURCE.rglob("*.py")
        if unit_of(module_name(p)) != "cli"
        and (module_name(p) in modules if modules is not None else True)
        and external_imports(p) & TERMINAL
    )


def test_the_library_leaves_the_terminal_to_the_command_line() -> None:
    # progress bars and signal handlers are the program's: the library takes callbacks
    wrong = [w for w in _terminal_imports() if w.split()[0] not in KNOWN_TERMINAL]
    assert not wrong, "\n".join(wrong)


def test_known_terminal_imports_are_gone() -> None:
    assert not _terminal_imports(KNOWN_TERMINAL)


# ---------------------------------------------------------------------- the checks can fail
def test_function_level_and_relative_imports_are_read(tmp_path: Path) -> None:
    pkg = tmp_path / "premo"
    (pkg / "a").mkdir(parents=True)
    for name in ("__init__.py", "a/__init__.py", "a/b.py", "a/c.py", "d.py"):
        (pkg / name).write_text("")
    (pkg / "a" / "b.py").write_text(
        "from . import c\n"
        "def f():\n    from premo.d import thing\n"
        "class K:\n    def g(self):\n        import premo.a.c\n"
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n    from premo.a import missing\n"
    )
    graph = import_graph(pkg)
    assert graph["premo.a.b"] == {"premo.a.c", "premo.d", "premo.a"}


def test_imports_up_the_layers_are_found() -> None:
    graph = {
        "premo.kinematics.chain": {"premo.analysis.bounds", "premo.interval.array"},
        "premo.microagent.agent": {"premo.kinematics"},
        "premo.cli.main": {"premo.viz.agent", "premo.design.paving"},
    }
    assert against_the_layers(graph) == [
        "premo.kinematics.chain imports premo.analysis.bounds",
        "premo.microagent.agent imports premo.kinematics",
    ]


def test_cycles_are_found() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set(), "e": {"e"}, "f": {"a"}}
    assert cycles(graph) == [["a", "b", "c"], ["e"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_a_function_level_import_of_the_library_is_in_the_graph() -> None:
    # the design command imports the synthesis inside its function (to start fast)
    assert "premo.design.resolution" in GRAPH["premo.cli.design"]
