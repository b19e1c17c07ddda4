"""Shared named parameters and expressions in model files (issue: precision design, part 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import premo
from premo.errors import ModelError
from premo.interval import Interval
from premo.interval.ctx import fp, iv
from premo.kinematics.expr import ExpressionError, parse


def two_link(tol: float = 0.04) -> dict:
    return {
        "name": "two-link, shared lengths",
        "units": {"length": "unit", "angle": "deg"},
        "parameters": {"l1": {"nominal": 1.0, "tol": tol}, "l2": [1 - tol, 1 + tol]},
        "joints": [
            {"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]},
            {"name": "b", "type": "revolute", "axis": [0, 0, 1], "point": ["l1", 0, 0]},
        ],
        "tool": {"point": ["l1 + l2", 0, 0]},
        "configs": [[30, 40], [10, 90], [0, 180]],
    }


def test_parse_and_evaluate_on_floats_and_intervals() -> None:
    e = parse("2*l1 - sin(l2)**2 / sqrt(l1) + pi")
    assert e.names == {"l1", "l2"}
    val = e.evaluate(fp, {"l1": 1.5, "l2": 0.3})
    exact = 2 * 1.5 - math.sin(0.3) ** 2 / math.sqrt(1.5) + math.pi
    assert val == pytest.approx(exact, rel=1e-15)
    box = e.evaluate(iv, {"l1": Interval(1.4, 1.6), "l2": Interval(0.2, 0.4)})
    for l1 in np.linspace(1.4, 1.6, 7):
        for l2 in np.linspace(0.2, 0.4, 7):
            v = 2 * l1 - math.sin(l2) ** 2 / math.sqrt(l1) + math.pi
            assert box.lo <= v <= box.hi


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("__import__('os')", r"calling '__import__' is not allowed .* only functions are sin"),
        ("l1.real", r"not an arithmetic expression: 'l1\.real' is not allowed"),
        ("l1 ** l2", "integer exponent"),
        ("l1 +", r"'l1 \+' is incomplete"),
        ("sqrt((l1 + 1)", "is incomplete"),
        ("  ", "an empty expression"),
        ("l1 l2", "cannot parse"),
        ("sin", "must be called"),
        ("sin(l1, l2)", "takes one argument"),
        ("'a'", "only numbers"),
    ],
)
def test_expression_errors(text: str, message: str) -> None:
    with pytest.raises(ExpressionError, match=message):
        parse(text)


def test_model_errors_name_field_and_unknown_name() -> None:
    d = two_link()
    d["tool"]["point"] = ["l1 + l3", 0, 0]
    with pytest.raises(ModelError, match=r"tool\.point\[0\].*unknown name 'l3'"):
        premo.load_model(d)
    d = two_link()
    d["parameters"]["sin"] = 1.0
    with pytest.raises(ModelError, match=r"parameters\.sin"):
        premo.load_model(d)
    d = two_link()
    d["parameters"]["l1"] = {"nominal": 1.0, "tol": -0.1}
    with pytest.raises(ModelError, match=r"parameters\.l1\.tol.*>= 0"):
        premo.load_model(d)
    d = two_link()
    d["joints"][0]["axis"] = ["l1 - l1", 0, 0]
    with pytest.raises(ModelError, match=r"joints\[0\]\.axis.*zero vector"):
        premo.load_model(d)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("l1 +", r"'l1 \+' is incomplete"),
        ("l1 * (l2", "is incomplete"),
        ("l1 + __import__('os')", "calling '__import__' is not allowed"),
        ("__import__('os').system('x')", "is not allowed"),
        ("l1.real", "'l1.real' is not allowed"),
    ],
)
def test_model_errors_give_the_expression_reason(text: str, reason: str) -> None:
    d = two_link()
    d["tool"]["point"] = [text, 0, 0]
    with pytest.raises(ModelError, match=rf"<dict>: tool\.point\[0\]: .*expression .*{reason}"):
        premo.load_model(d)


def test_infinite_literal_in_an_expression_is_refused() -> None:
    d = two_link()
    d["tool"]["point"] = ["l1 + 1e999", 0, 0]
    with pytest.raises(ModelError, match=r"tool\.point\[0\]: an arithmetic expression of finite"):
        premo.load_model(d)


def test_a_parameter_named_like_a_unit_leaves_quantities_alone() -> None:
    d = two_link()
    d["units"] = {"length": "mm", "angle": "deg"}
    d["parameters"]["m"] = 1.0
    d["tool"]["point"] = ["l1 + l2", "2 m", 0]
    point = premo.load_model(d).model.tool.point
    assert point.lo[1] <= 2000.0 <= point.hi[1]


def test_dunder_calls_are_refused_without_parameters() -> None:
    d = two_link()
    del d["parameters"]
    d["joints"][1]["point"] = [1, 0, 0]
    d["tool"]["point"] = ["__import__('os')", 0, 0]
    with pytest.raises(ModelError, match=r"tool\.point\[0\]: .*'__import__' is not allowed"):
        premo.load_model(d)


def test_units_of_parameters() -> None:
    d = {
        "name": "mm model",
        "units": {"length": "mm", "angle": "deg"},
        "parameters": {"l": {"nominal": "0.2 m", "tol": "10 um"}, "t": "90 deg"},
        "joints": [{"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0]}],
        "tool": {"point": ["l * cos(t)", "l * sin(t)", 0]},
    }
    chain = premo.load_model(d)
    par = {p.name: p for p in chain.model.parameters}
    assert par["l"].lo == pytest.approx(199.99) and par["l"].hi == pytest.approx(200.01)
    assert par["t"].lo == pytest.approx(math.pi / 2)  # angles are held in rad
    pos = chain.forward([0])[0][:3, 3]
    np.testing.assert_allclose(pos, [0, 200, 0], atol=1e-9)


def test_shared_lengths_keep_the_correlation() -> None:
    chain = premo.load_model(two_link())
    b = chain.bounds(method="auto")
    mc = chain.monte_carlo(samples=3000)
    assert np.all(mc.outside(b.position, b.orientation_error, b.transform) == 0)
    # with l1 shared by joint b and the tool, the reachable set is much smaller than with
    # independent boxes; the mean-value form follows it to within a few percent
    over = mc.overestimation(b.position)
    assert np.nanmax(over) < 1.05


@settings(max_examples=25, deadline=None)
@given(
    st.floats(1e-4, 0.2),
    st.floats(-180, 180),
    st.floats(-180, 180),
    st.floats(0, 1),
    st.floats(0, 1),
)
def test_random_parameters_inside_bounds(
    tol: float, a: float, b: float, u1: float, u2: float
) -> None:
    d = two_link(tol)
    d["configs"] = [[a, b]]
    chain = premo.load_model(d)
    bnd = chain.bounds(method="mean-value")
    P = chain.nominal_parameters.copy()
    P[chain.names.index("l1")] = chain.lo[0] + u1 * (chain.hi[0] - chain.lo[0])
    P[chain.names.index("l2")] = chain.lo[1] + u2 * (chain.hi[1] - chain.lo[1])
    p = chain.forward([a, b], P)[0][:3, 3]
    assert np.all(bnd.position.lo[0] <= p) and np.all(p <= bnd.position.hi[0])
