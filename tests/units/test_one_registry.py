"""premo reads units through one pint registry: model files, agent files, agent options and
fit-tau headers alike (issue 9, item 5). A second registry would let the same text mean two
things, and Quantities of two registries cannot even be compared."""

from __future__ import annotations

import ast
from pathlib import Path

import premo
from premo.units import quantity, registry

PACKAGE = Path(premo.__file__).resolve().parent
#: packages still reading units through a registry of their own (none: premo.actuator
#: reads netlists through premo.units too)
NOT_YET: tuple[str, ...] = ()


def _registry_calls(path: Path) -> list[int]:
    """Lines of ``pint.UnitRegistry(...)`` or ``UnitRegistry(...)`` calls in a module."""
    lines = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            if name == "UnitRegistry":
                lines.append(node.lineno)
    return lines


def test_only_premo_units_builds_a_pint_registry() -> None:
    found = {
        str(p.relative_to(PACKAGE)): lines
        for p in sorted(PACKAGE.rglob("*.py"))
        if p.relative_to(PACKAGE).parts[0] not in NOT_YET and (lines := _registry_calls(p))
    }
    assert found == {"units/core.py": found.get("units/core.py", [])}
    assert len(found["units/core.py"]) == 1


def test_physics_and_model_text_share_the_registry() -> None:
    # pint ties every Quantity to the registry that made it
    assert quantity("2 um")._REGISTRY is registry()
    assert registry() is registry()
