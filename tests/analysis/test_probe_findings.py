"""Findings of an independent adversarial probe: the mean-value form on interval constants
and on expressions with constants first, and foreign units inside sums."""

from __future__ import annotations

import mpmath
import pytest

import premo
from premo.units import QuantityError, parse_exact

METHODS = ["natural", "mean-value", "expm", "auto"]


@pytest.mark.parametrize("method", METHODS)
def test_decimal_tool_rotation_with_an_uncertain_joint(method: str) -> None:
    # the thin interval entries of the rotation meet duals in the mean-value form
    spec = {
        "name": "rotated tool",
        "units": {"length": "m", "angle": "rad"},
        "joints": [
            {
                "name": "j",
                "type": "revolute",
                "axis": [0, 0, 1],
                "point": [0, 0, 0],
                "value_tol": 0.1,
            }
        ],
        "tool": {"point": [1, 0, 0], "rotation": [[0.6, -0.8, 0], [0.8, 0.6, 0], [0, 0, 1]]},
    }
    b = premo.load_model(spec).bounds([[0]], method=method)
    assert mpmath.mpf(float(b.transform.lo[0, 0, 0])) <= mpmath.mpf("0.6")
    assert float(b.position.hi[0, 1]) >= float(mpmath.sin(mpmath.mpf("0.1")))


@pytest.mark.parametrize("text", ["0.1*l", "pi*l", "-0.1*l", "sqrt(2)*l", "cos(0)*l", "sin(1)+l"])
def test_expressions_with_constants_first_in_every_method(text: str) -> None:
    spec = {
        "name": "expression",
        "units": {"length": "m", "angle": "rad"},
        "parameters": {"l": {"nominal": "0.5", "tol": "0.01"}},
        "joints": [{"name": "j", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}],
        "tool": {"point": [text, 0, 0]},
    }
    chain = premo.load_model(spec)
    natural = chain.bounds([[0]], method="natural").position[0, 0]
    for method in ("mean-value", "auto"):
        got = chain.bounds([[0]], method=method).position[0, 0]
        # a valid enclosure, no looser than the natural one here (linear in l)
        assert float(got.lo) >= float(natural.lo) and float(got.hi) <= float(natural.hi)


@pytest.mark.parametrize("text", ["1 + 2 kg", "0 + 1 s", "2*(0 + 3 g)", "1 kg + 2 kg", "-(1 kg)"])
def test_foreign_units_are_refused_inside_sums(text: str) -> None:
    with pytest.raises(QuantityError):
        parse_exact(text, "length", "mm", "deg")
