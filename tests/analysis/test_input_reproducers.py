"""The five enclosure violations an adversarial check found in the model-file path (issue
18), each written as a test against the exact pose from mpmath at 40 digits.

One revolute joint about z through the origin with the tool at (1, 0, 0), unless said
otherwise; every bound method, both rounding modes.
"""

from __future__ import annotations

from typing import Any

import mpmath
import pytest

import premo
from premo.interval import rounding_mode
from premo.kinematics.model import load_model_spec

mpmath.mp.dps = 40
METHODS = ["natural", "mean-value", "expm", "auto"]
MODES = ["fast", "tight"]


def revolute(units: dict[str, str], **joint: Any) -> dict[str, Any]:
    return {
        "name": "reproducer",
        "units": units,
        "joints": [
            {"name": "j", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0], **joint}
        ],
        "tool": {"point": [1, 0, 0]},
    }


def bounds(spec: dict[str, Any], mode: str, method: str, configs: Any = None) -> Any:
    chain = premo.Chain(load_model_spec(spec))
    with rounding_mode(mode):  # type: ignore[arg-type]
        return chain.bounds(configs, method=method)


def assert_in(value: Any, lo: Any, hi: Any) -> None:
    assert mpmath.mpf(float(lo)) <= value <= mpmath.mpf(float(hi)), (value, lo, hi)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method", METHODS)
def test_1_tool_rotation_encloses_the_exact_rotation(mode: str, method: str) -> None:
    spec = {
        "name": "rotated tool",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [{"name": "x", "type": "prismatic", "axis": [1, 0, 0]}],
        "tool": {"point": [1, 0, 0], "rotation": [[0.6, -0.8, 0], [0.8, 0.6, 0], [0, 0, 1]]},
        "configs": [[0.5]],
    }
    b = bounds(spec, mode, method)
    for (i, k), exact in {(0, 0): "0.6", (0, 1): "-0.8", (1, 0): "0.8", (1, 1): "0.6"}.items():
        assert_in(mpmath.mpf(exact), b.transform.lo[0, i, k], b.transform.hi[0, i, k])
    assert_in(mpmath.mpf("1.5"), b.position.lo[0, 0], b.position.hi[0, 0])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method", METHODS)
def test_2_tolerance_below_half_an_ulp_widens(mode: str, method: str) -> None:
    spec = revolute({"length": "mm", "angle": "rad"})
    spec["tool"] = {"point": [1, 0, 1000], "point_tol": [0, 0, "1e-14"]}
    b = bounds(spec, mode, method, [[0]])
    for z in ("999.99999999999999", "1000.00000000000001"):
        assert_in(mpmath.mpf(z), b.position.lo[0, 2], b.position.hi[0, 2])
    # shared parameters go the same way
    spec = revolute({"length": "mm", "angle": "rad"})
    spec["parameters"] = {"h": {"nominal": 1000, "tol": "1e-14"}}
    spec["tool"] = {"point": [1, 0, "h"]}
    b = bounds(spec, mode, method, [[0]])
    assert_in(mpmath.mpf("1000.00000000000001"), b.position.lo[0, 2], b.position.hi[0, 2])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method", METHODS)
def test_3_offset_plus_minus_tolerance_in_interval_arithmetic(mode: str, method: str) -> None:
    b = bounds(
        revolute({"length": "mm", "angle": "rad"}, value_offset=1000, value_tol="1e-14"),
        mode,
        method,
        [[0]],
    )
    for a in ("999.99999999999999", "1000.00000000000001"):
        assert_in(mpmath.sin(mpmath.mpf(a)), b.position.lo[0, 1], b.position.hi[0, 1])
    b = bounds(revolute({"length": "mm", "angle": "deg"}, value_offset=58381), mode, method, [[0]])
    exact = mpmath.mpf(58381) * mpmath.pi / 180
    assert_in(mpmath.cos(exact), b.position.lo[0, 0], b.position.hi[0, 0])
    b = bounds(
        revolute({"length": "mm", "angle": "mrad"}, value_offset="182 revolution"),
        mode,
        method,
        [[0]],
    )
    assert_in(mpmath.mpf(0), b.position.lo[0, 1], b.position.hi[0, 1])  # sin(364 pi) = 0
    assert_in(mpmath.mpf(1), b.position.lo[0, 0], b.position.hi[0, 0])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method", METHODS)
def test_4_configuration_strings_are_enclosed(mode: str, method: str) -> None:
    spec = revolute({"length": "mm", "angle": "urad"})
    spec["configs"] = [["570.4372 revolution"]]
    b = bounds(spec, mode, method)
    exact = mpmath.mpf("570.4372") * 2 * mpmath.pi
    assert_in(mpmath.cos(exact), b.position.lo[0, 0], b.position.hi[0, 0])
    assert_in(mpmath.sin(exact), b.position.lo[0, 1], b.position.hi[0, 1])
    # the same typed on the command line
    chain = premo.Chain(load_model_spec(revolute({"length": "mm", "angle": "urad"})))
    from premo.cli.configs import parse_configs

    configs = parse_configs(chain, ["570.4372 revolution"])
    with rounding_mode(mode):  # type: ignore[arg-type]
        b = chain.bounds(configs, method=method)
    assert_in(mpmath.sin(exact), b.position.lo[0, 1], b.position.hi[0, 1])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("method", METHODS)
def test_5_length_strings_are_enclosed_not_rounded_by_pint(mode: str, method: str) -> None:
    spec = revolute({"length": "mm", "angle": "rad"})
    spec["tool"] = {"point": [1, 0, "864.19 nm"]}
    b = bounds(spec, mode, method, [[0]])
    assert_in(mpmath.mpf("864.19e-6"), b.position.lo[0, 2], b.position.hi[0, 2])
    spec = revolute({"length": "nm", "angle": "rad"})
    spec["tool"] = {"point": [1, 0, "86 cm"]}
    b = bounds(spec, mode, method, [[0]])
    assert b.position.lo[0, 2] <= 860000000.0 <= b.position.hi[0, 2]
