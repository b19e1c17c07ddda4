"""The guarantee starts at the input: every number read from a model encloses what was written.

References are exact: Fraction arithmetic for the rational parts and mpmath's pi at 60
digits for the angle units, compared with the float endpoints as exact binary numbers.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import premo
from premo.interval import rounding_mode
from premo.kinematics.model import load_model_spec
from premo.units import parse_exact

mpmath.mp.dps = 60
PI = mpmath.pi

#: unit text -> (rational factor to m or rad, power of pi)
LENGTHS = {
    "m": (Fraction(1), 0),
    "mm": (Fraction(1, 10**3), 0),
    "um": (Fraction(1, 10**6), 0),
    "µm": (Fraction(1, 10**6), 0),
    "nm": (Fraction(1, 10**9), 0),
}
ANGLES = {
    "rad": (Fraction(1), 0),
    "deg": (Fraction(1, 180), 1),
    "mrad": (Fraction(1, 10**3), 0),
    "urad": (Fraction(1, 10**6), 0),
    "µrad": (Fraction(1, 10**6), 0),
    "arcmin": (Fraction(1, 10800), 1),
    "arcsec": (Fraction(1, 648000), 1),
    "revolution": (Fraction(2), 1),
}
MODEL_LENGTH = {
    "m": Fraction(1),
    "mm": Fraction(1, 10**3),
    "um": Fraction(1, 10**6),
    "nm": Fraction(1, 10**9),
}
MODEL_ANGLE = {
    "rad": (Fraction(1), 0),
    "deg": (Fraction(1, 180), 1),
    "mrad": (Fraction(1, 10**3), 0),
    "urad": (Fraction(1, 10**6), 0),
}


def mp(q: Fraction, pi_power: int = 0) -> Any:
    return mpmath.mpf(q.numerator) / q.denominator * PI**pi_power


def inside(value: Any, lo: float, hi: float) -> bool:
    return mpmath.mpf(lo) <= value <= mpmath.mpf(hi)


@st.composite
def decimals(draw: Any, lo_exp: int = -12, hi_exp: int = 6) -> tuple[str, Fraction]:
    mantissa = draw(st.integers(1, 10**17))
    scale = draw(st.integers(0, 17))
    exponent = draw(st.integers(lo_exp, hi_exp))
    negative = draw(st.booleans())
    text = str(mantissa).rjust(scale + 1, "0")
    if scale:
        text = f"{text[:-scale]}.{text[-scale:]}"
    sign = "-" if negative else ""
    value = Fraction(mantissa, 10**scale) * Fraction(10) ** exponent
    return f"{sign}{text}e{exponent}", -value if negative else value


@st.composite
def quantities(draw: Any, kind: str) -> tuple[str, Fraction, int]:
    """A quantity string (a value, a sum or a product) and its exact value: rational part
    and power of pi, in m or rad."""
    units = LENGTHS if kind == "length" else ANGLES
    shape = draw(st.sampled_from(["one", "sum", "product"]))
    a_text, a = draw(decimals())
    ua = draw(st.sampled_from(sorted(units)))
    fa, pa = units[ua]
    if shape == "one":
        return f"{a_text} {ua}", a * fa, pa
    if shape == "product":
        b_text, b = draw(decimals(-3, 3))
        return f"{b_text} * ({a_text} {ua})", a * b * fa, pa
    # a sum of two quantities in units with the same power of pi (else not one monomial)
    b_text, b = draw(decimals())
    same = sorted(u for u, (_, p) in units.items() if p == pa)
    ub = draw(st.sampled_from(same))
    fb, _ = units[ub]
    return f"{a_text} {ua} + {b_text} {ub}", a * fa + b * fb, pa


@settings(max_examples=300, deadline=None)
@given(data=st.data(), model_length=st.sampled_from(sorted(MODEL_LENGTH)))
def test_length_strings_are_enclosed(data: Any, model_length: str) -> None:
    text, value, _ = data.draw(quantities("length"))
    e = parse_exact(text, "length", model_length, "rad")
    lo, hi = e.enclose()
    assert inside(mp(value / MODEL_LENGTH[model_length]), lo, hi), text


@settings(max_examples=300, deadline=None)
@given(data=st.data(), model_angle=st.sampled_from(sorted(MODEL_ANGLE)))
def test_angle_strings_are_enclosed(data: Any, model_angle: str) -> None:
    text, value, pi_power = data.draw(quantities("angle"))
    lo, hi = parse_exact(text, "angle", "mm", model_angle).enclose()
    assert inside(mp(value, pi_power), lo, hi), text  # internal unit: rad
    # a bare number is in the model's angle unit
    bare, number = data.draw(decimals())
    factor, power = MODEL_ANGLE[model_angle]
    lo, hi = parse_exact(bare, "angle", "mm", model_angle).enclose()
    assert inside(mp(number * factor, power), lo, hi)


def _one_joint_model(joint: dict[str, Any], units: dict[str, str], configs: Any) -> Any:
    return {
        "name": "one joint",
        "units": units,
        "joints": [{"name": "j", **joint}],
        "tool": {"point": [1, 0, 0]},
        "configs": configs,
    }


tolerances = st.builds(
    lambda m, e: (f"{m}e{e}", Fraction(m) * Fraction(10) ** e),
    st.integers(1, 99),
    st.integers(-18, 0),
)


@pytest.mark.parametrize("mode", ["fast", "tight"])
@settings(max_examples=60, deadline=None)
@given(
    data=st.data(),
    model_angle=st.sampled_from(sorted(MODEL_ANGLE)),
    tol=tolerances,
)
def test_revolute_offset_tolerance_and_config_end_to_end(
    mode: str, data: Any, model_angle: str, tol: tuple[str, Fraction]
) -> None:
    # a revolute joint about z, tool at (1, 0, 0): the tool sweeps cos/sin of the exact
    # angle offset + config, +- the tolerance; every exact pose lies in the bound
    off_text, off, off_pi = data.draw(quantities("angle"))
    cfg_text, cfg, cfg_pi = data.draw(quantities("angle"))
    tol_text, tol_value = tol
    joint = {
        "type": "revolute",
        "axis": [0, 0, 1],
        "point": [0, 0, 0],
        "value_offset": off_text,
        "value_tol": f"{tol_text} rad",
    }
    model = load_model_spec(
        _one_joint_model(joint, {"length": "mm", "angle": model_angle}, [[cfg_text]])
    )
    chain = premo.Chain(model)
    angle = mp(off, off_pi) + mp(cfg, cfg_pi)
    if abs(angle) > 10**5:
        return  # the bound is then the safe [-1, 1]; nothing to check
    with rounding_mode(mode):  # type: ignore[arg-type]
        b = chain.bounds(None, method="natural")
    for t in (-1, 0, 1):
        a = angle + t * mp(tol_value)
        assert inside(mpmath.cos(a), b.position.lo[0, 0], b.position.hi[0, 0])
        assert inside(mpmath.sin(a), b.position.lo[0, 1], b.position.hi[0, 1])


@pytest.mark.parametrize("mode", ["fast", "tight"])
@settings(max_examples=60, deadline=None)
@given(data=st.data(), model_length=st.sampled_from(sorted(MODEL_LENGTH)), tol=tolerances)
def test_prismatic_point_and_tolerance_end_to_end(
    mode: str, data: Any, model_length: str, tol: tuple[str, Fraction]
) -> None:
    off_text, off, _ = data.draw(quantities("length"))
    pt_text, pt, _ = data.draw(quantities("length"))
    tol_text, tol_value = tol
    spec = {
        "name": "slide",
        "units": {"length": model_length, "angle": "rad"},
        "joints": [{"name": "x", "type": "prismatic", "axis": [1, 0, 0], "value_offset": off_text}],
        "tool": {"point": [pt_text, 0, 0], "point_tol": [f"{tol_text} m", 0, 0]},
    }
    chain = premo.Chain(load_model_spec(spec))
    unit = MODEL_LENGTH[model_length]
    with rounding_mode(mode):  # type: ignore[arg-type]
        b = chain.bounds([[0]], method="natural")
    for t in (-1, 1):
        exact = mp((off + pt + t * tol_value) / unit)
        assert inside(exact, b.position.lo[0, 0], b.position.hi[0, 0])
    assert float(b.position.hi[0, 0]) > float(b.position.lo[0, 0])  # a tolerance widens


def test_parameters_and_expression_constants_are_enclosed() -> None:
    spec = {
        "name": "two expressions over one parameter",
        "units": {"length": "mm", "angle": "rad"},
        "parameters": {"l1": {"nominal": "0.1 mm", "tol": "1e-17 mm"}},
        "joints": [{"name": "x", "type": "prismatic", "axis": [1, 0, 0]}],
        "tool": {"point": ["l1 + 0.1", 0, "3 * l1"]},
    }
    chain = premo.Chain(load_model_spec(spec))
    b = chain.bounds([[0]], method="natural")
    tol = Fraction(1, 10**17)
    # x = l1 + 0.1 and z = 3 l1 over l1 in [1/10 - tol, 1/10 + tol]: 0.1 is 1/10, not a float
    for axis, centre, half in ((0, Fraction(1, 5), tol), (2, Fraction(3, 10), 3 * tol)):
        assert Fraction(float(b.position.lo[0, axis])) <= centre - half
        assert Fraction(float(b.position.hi[0, axis])) >= centre + half


def test_nominals_stay_the_nearest_floats() -> None:
    spec = {
        "name": "nominal",
        "units": {"length": "mm", "angle": "deg"},
        "joints": [
            {
                "name": "a",
                "type": "revolute",
                "axis": [0, 0, 1],
                "point": [0.1, 0, 0],
                "value_offset": 30,
                "value_tol": 0.5,
            },
        ],
        "tool": {"point": ["864.19 nm", 0, 0]},
        "configs": [[7.3]],
    }
    model = load_model_spec(spec)
    chain = premo.Chain(model)
    assert model.joints[0].point.nominal[0] == 0.1
    assert model.tool.point.nominal[0] == float(Fraction("864.19e-6"))
    assert model.configs[0, 0] == 7.3  # echoed as written
    nominal = dict(zip(chain.names, chain.nominal_parameters, strict=True))
    assert nominal["a.value"] == float(mp(Fraction(30), 1) / 180)
    assert nominal["tool.point.x"] == float(Fraction("864.19e-6"))
    assert np.all(chain.lo <= chain.nominal_parameters)
    assert np.all(chain.nominal_parameters <= chain.hi)
