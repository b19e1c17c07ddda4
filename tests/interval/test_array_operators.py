"""The interval type sits at the bottom of the package: its operators are installed, not
imported (no import cycle between ``array`` and the modules that implement arithmetic)."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import premo.interval as I
from premo.interval import array

ARRAY_SOURCE = Path(array.__file__).read_text()


def test_array_imports_nothing_of_premo() -> None:
    imported = []
    for node in ast.walk(ast.parse(ARRAY_SOURCE)):
        if isinstance(node, ast.ImportFrom) and node.module:
            imported.append(node.module)
        elif isinstance(node, ast.Import):
            imported.extend(a.name for a in node.names)
    assert not [m for m in imported if m == "premo" or m.startswith("premo.")]


def test_operators_are_the_module_functions() -> None:
    x = I.interval([-1.0, 0.25], [2.0, 0.5])
    y = I.interval([0.1, -3.0], [0.2, 7.0])
    for got, want in (
        (x + y, I.add(x, y)),
        (1.0 - x, I.sub(1.0, x)),
        (x * y, I.mul(x, y)),
        (x / y, I.div(x, y)),
        (x**3, I.pown(x, 3)),
        (abs(x), I.abs(x)),
    ):
        assert np.array_equal(got.lo, want.lo) and np.array_equal(got.hi, want.hi)
    assert np.array_equal(x.mid, I.mid(x)) and np.array_equal(x.wid, I.wid(x))
    m = I.interval(np.eye(3) * 0.5, np.eye(3))
    assert np.array_equal((m @ m).hi, I.matmul(m, m).hi)


def test_install_rejects_an_unknown_slot() -> None:
    with pytest.raises(ValueError, match="no operator slot 'pow'"):
        array.install_operators(pow=I.pown)
