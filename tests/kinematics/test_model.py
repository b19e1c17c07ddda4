"""Model files: loading, units, validation errors, the examples and ``premo model check``."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import refdata
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.cli.main import main
from premo.errors import ModelError, PremoError
from premo.kinematics.model import (
    Box,
    Model,
    bundled_model_path,
    load_model_spec,
)

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
FORWARD_CASES = (
    "revolute_angle_error",
    "two_link_length_error",
    "uncertain_axis_tilt",
    "microassembly_5dof",
    "screw_joint",
    "fixture_stackup",
    "plate_stackup",
    "puma560",
)


def thesis_cases(section: str = "forward") -> dict[str, Any]:
    return refdata.thesis_cases(section)


def base_spec() -> dict[str, Any]:
    """A small valid model touching every kind of field."""
    return {
        "name": "test stage",
        "units": {"length": "mm", "angle": "deg"},
        "joints": [
            {
                "name": "x",
                "type": "prismatic",
                "axis": [1, 0, 0],
                "axis_tol": [0, 0.001, 0.001],
                "value_tol": 0.001,
            },
            {
                "name": "theta",
                "type": "revolute",
                "axis": [[-0.001, 0.001], [-0.001, 0.001], 1],
                "point": [0, 0, 0],
                "point_tol": [0.01, 0.01, 0],
                "value_tol": 0.0573,
            },
            {
                "name": "screw",
                "type": "helical",
                "axis": [0, 0, 1],
                "point": [1, 2, 3],
                "pitch": 0.5,
                "pitch_tol": 0.01,
            },
        ],
        "tool": {"point": [3.82, 3.11, 0], "point_tol": [0, 0, 0]},
        "fixtures": [
            {
                "name": "plate",
                "at": "after:x",
                "hole_diameter": 6.80,
                "screw_diameter": 6.33,
                "thread_tol": 0.15,
                "span": 152.40,
                "center": [1.731, 1.221, 0],
            }
        ],
    }


def mutated(change: Callable[[dict[str, Any]], object]) -> dict[str, Any]:
    spec = base_spec()
    change(spec)
    return spec


# -- Box ---------------------------------------------------------------------------------


def test_box_nominal_tol_and_immutability() -> None:
    box = Box(np.array([-1.0, 2.0, 3.0]), np.array([1.0, 4.0, 3.0]))
    np.testing.assert_array_equal(box.nominal, [0.0, 3.0, 3.0])
    np.testing.assert_array_equal(box.tol, [1.0, 1.0, 0.0])
    assert box.shape == (3,)
    assert not box.is_point
    assert box.contains([0.5, 2.0, 3.0])
    assert not box.contains([0.5, 4.5, 3.0])
    with pytest.raises(ValueError, match="read-only"):
        box.lo[0] = 5.0
    assert box == Box(np.array([-1.0, 2.0, 3.0]), np.array([1.0, 4.0, 3.0]))
    assert hash(box) == hash(Box(box.lo.copy(), box.hi.copy()))
    assert Box.point(2.0).is_point and Box.point(2.0).shape == ()


def test_box_rejects_inverted_and_nonfinite() -> None:
    with pytest.raises(ValueError, match="lo <= hi"):
        Box(np.array(1.0), np.array(0.0))
    with pytest.raises(ValueError, match="finite"):
        Box(np.array(np.nan), np.array(0.0))
    with pytest.raises(ValueError, match="shape"):
        Box(np.zeros(3), np.zeros(2))


# -- loading and semantics --------------------------------------------------------------


def test_base_spec_loads_with_tolerances_added() -> None:
    model = load_model_spec(base_spec())
    assert model.source == "<dict>"
    assert model.joint_names == ("x", "theta", "screw")
    x, theta, screw = model.joints
    assert x.type == "prismatic"
    np.testing.assert_allclose(x.axis.lo, [1, -0.001, -0.001], rtol=1e-14)
    np.testing.assert_allclose(x.axis.hi, [1, 0.001, 0.001], rtol=1e-14)
    assert x.point.is_point and np.all(x.point.lo == 0) and x.pitch.is_point
    assert x.value_tol == pytest.approx(0.001, rel=1e-14)
    # revolute joint values are in the model's angle unit (deg) and stored in rad
    assert theta.value_tol == pytest.approx(math.radians(0.0573), rel=1e-14)
    np.testing.assert_allclose(theta.point.hi, [0.01, 0.01, 0], rtol=1e-14)
    assert theta.pitch.is_point and float(theta.pitch.lo) == 0.0
    assert float(screw.pitch.lo) == pytest.approx(0.49, rel=1e-14)
    assert float(screw.pitch.hi) == pytest.approx(0.51, rel=1e-14)
    np.testing.assert_array_equal(model.tool.rotation, np.eye(3))
    (plate,) = model.fixtures
    assert plate.after_joint == "x"
    assert model.configs.shape == (0, 3)


def test_pair_with_tolerance_widens_both_ends() -> None:
    spec = mutated(lambda s: s["tool"].update(point=[[1, 2], 0, 0], point_tol=[0.5, 0, 0]))
    box = load_model_spec(spec).tool.point
    assert float(box.lo[0]) == pytest.approx(0.5) and float(box.lo[0]) <= 0.5
    assert float(box.hi[0]) == pytest.approx(2.5) and float(box.hi[0]) >= 2.5
    assert box.lo[1] == box.hi[1] == 0.0  # exact entries stay exact


def test_scalar_tolerance_broadcasts_over_components() -> None:
    spec = mutated(lambda s: s["tool"].update(point_tol=0.25))
    box = load_model_spec(spec).tool.point
    np.testing.assert_allclose(box.tol, [0.25, 0.25, 0.25], atol=1e-13)


decimals = st.decimals(min_value=-1000, max_value=1000, places=6, allow_nan=False)
tolerances = st.decimals(min_value=0, max_value=100, places=6, allow_nan=False)


def _tightest(q: Fraction) -> tuple[float, float]:
    """The tightest binary64 interval around the rational ``q`` (an independent rounding:
    nearest float, then one step where it lies on the wrong side)."""
    f = float(q)
    lo = f if Fraction(f) <= q else math.nextafter(f, -math.inf)
    hi = f if Fraction(f) >= q else math.nextafter(f, math.inf)
    return lo, hi


@settings(max_examples=60, deadline=None)
@given(nominal=decimals, tol=tolerances, in_um=st.booleans())
def test_boxes_are_the_tightest_around_the_decimal_interval_written(
    nominal: Any, tol: Any, in_um: bool
) -> None:
    # IEEE 1788 text-to-interval: the box is the tightest binary64 interval containing the
    # exact decimal interval written, units converted or not; the nominal is the nearest
    text_nom = f"{nominal} um" if in_um else str(nominal)
    text_tol = f"{tol} um" if in_um else str(tol)
    spec = mutated(lambda s: s["tool"].update(point=[text_nom, 0, 0], point_tol=[text_tol, 0, 0]))
    box = load_model_spec(spec).tool.point
    factor = Fraction(1, 1000) if in_um else Fraction(1)
    lo_exact = (Fraction(nominal) - Fraction(tol)) * factor
    hi_exact = (Fraction(nominal) + Fraction(tol)) * factor
    assert float(box.lo[0]) == _tightest(lo_exact)[0]
    assert float(box.hi[0]) == _tightest(hi_exact)[1]
    assert float(box.nominal[0]) == float(Fraction(nominal) * factor)


# -- units ------------------------------------------------------------------------------


def test_um_string_into_mm_model() -> None:
    spec = mutated(lambda s: s["tool"].update(point=["10 um", "2 mm", "0.001 m"]))
    np.testing.assert_allclose(load_model_spec(spec).tool.point.lo, [0.01, 2.0, 1.0], rtol=1e-15)


def test_angle_strings_and_plain_numbers_in_angle_fields() -> None:
    def change(s: dict[str, Any]) -> None:
        s["joints"][1]["value_tol"] = "1 mrad"
        s["joints"][2]["value_tol"] = "0.5 deg"
        s["joints"][1]["value_offset"] = 90  # plain number: model angle unit (deg)

    theta, screw = load_model_spec(mutated(change)).joints[1:]
    assert theta.value_tol == pytest.approx(1e-3, rel=1e-14)
    assert screw.value_tol == pytest.approx(math.radians(0.5), rel=1e-14)
    assert theta.value_offset == pytest.approx(math.pi / 2, rel=1e-15)


def test_pair_of_quantity_strings_and_unitless_strings() -> None:
    def change(s: dict[str, Any]) -> None:
        s["tool"]["point"] = [["9.99 mm", "10.01 mm"], "1e-3", "pi/4"]

    box = load_model_spec(mutated(change)).tool.point
    np.testing.assert_allclose(box.lo, [9.99, 1e-3, math.pi / 4], rtol=1e-12)
    np.testing.assert_allclose(box.hi, [10.01, 1e-3, math.pi / 4], rtol=1e-12)


def test_pitch_units() -> None:
    spec = mutated(lambda s: s["joints"][2].update(pitch="1 mm/turn", pitch_tol="1 um/rad"))
    pitch = load_model_spec(spec).joints[2].pitch
    assert float(pitch.nominal) == pytest.approx(1 / (2 * math.pi), rel=1e-12)
    assert float(pitch.tol) == pytest.approx(1e-3, rel=1e-9)


def test_pitch_in_a_unit_length_model() -> None:
    spec = mutated(lambda s: s.update(units={"length": "unit", "angle": "deg"}))
    spec["fixtures"] = []
    spec["joints"][2].update(pitch="0.01 / rad", pitch_tol="0.002 / turn")
    pitch = load_model_spec(spec).joints[2].pitch
    assert float(pitch.nominal) == pytest.approx(0.01)
    assert float(pitch.tol) == pytest.approx(0.002 / (2 * math.pi))
    spec["joints"][2]["pitch"] = "0.01 mm/rad"
    with pytest.raises(
        ModelError,
        match=r"joints\[2\]\.pitch: a plain number per radian: the "
        r"model's length unit is 'unit'",
    ):
        load_model_spec(spec)


def test_micrometre_model_and_unit_model() -> None:
    spec = mutated(lambda s: s.update(units={"length": "um", "angle": "rad"}))
    spec["tool"]["point"] = ["0.5 mm", 0, 0]
    assert float(load_model_spec(spec).tool.point.lo[0]) == pytest.approx(500.0, rel=1e-15)
    unit = load_model_spec(EXAMPLES / "screw_joint.yaml")
    assert unit.length_unit == "unit" and unit.angle_unit == "deg"


def test_config_conversion() -> None:
    model = load_model_spec(base_spec())  # x (mm), theta (deg), screw (deg)
    internal = model.config_to_internal([[10.0, 90.0, 180.0], [1.0, -45.0, 0.0]])
    np.testing.assert_allclose(internal, [[10.0, math.pi / 2, math.pi], [1.0, -math.pi / 4, 0.0]])
    assert model.config_to_internal([1.0, 2.0, 3.0]).shape == (1, 3)
    np.testing.assert_allclose(model.config_from_internal(internal)[0], [10.0, 90.0, 180.0])
    assert model.angle_scale() == pytest.approx(math.pi / 180)
    with pytest.raises(PremoError, match=r"need 3 joint values each \(x, theta, screw\)"):
        model.config_to_internal([[1.0, 2.0]])
    with pytest.raises(PremoError, match="finite"):
        model.config_to_internal([1.0, np.nan, 0.0])


def test_configs_in_file_convert_units() -> None:
    spec = mutated(lambda s: s.update(configs=[[1, 2, 3], ["10 um", "pi/2 rad", "1 mrad"]]))
    configs = load_model_spec(spec).configs
    expected = np.array([[1.0, 2.0, 3.0], [0.01, 90.0, math.degrees(1e-3)]])
    np.testing.assert_allclose(configs, expected)


def test_near_rotation_is_accepted_and_made_exact() -> None:
    c = 0.7071068  # cos 45 deg to 7 digits
    spec = mutated(lambda s: s["tool"].update(rotation=[[c, -c, 0], [c, c, 0], [0, 0, 1]]))
    rotation = load_model_spec(spec).tool.rotation
    np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-15)
    assert np.linalg.det(rotation) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(rotation[0, 0], math.sqrt(0.5), rtol=1e-12)


# -- validation errors ------------------------------------------------------------------

ERRORS: list[tuple[str, Callable[[dict[str, Any]], object], str]] = [
    ("missing key", lambda s: s.pop("name"), r"^<dict>: name: a required entry \(missing\)$"),
    ("missing tool point", lambda s: s["tool"].pop("point"), r"tool\.point: a required entry"),
    (
        "unknown top key",
        lambda s: s.update(nmae="x"),
        r"^<dict>: nmae: unknown key 'nmae' \(did you mean 'name'\?\)$",
    ),
    (
        "unknown joint key",
        lambda s: s["joints"][0].update(axsi=[1, 0, 0]),
        r"joints\[0\]\.axsi: unknown key 'axsi' \(did you mean 'axis'\?\)$",
    ),
    (
        "unknown key without a close one",
        lambda s: s["tool"].update(colour="red"),
        r"tool\.colour: unknown key 'colour' \(known keys: point, point_tol, rotation, "
        r"camera_resolution\)$",
    ),
    (
        "misspelled optional key",
        lambda s: s["joints"][1].update(value_tl=0.1),
        r"joints\[1\]\.value_tl: unknown key 'value_tl' \(did you mean 'value_tol'\?\)$",
    ),
    (
        "point on a prismatic joint",
        lambda s: s["joints"][0].update(point=[0, 0, 0]),
        r"joints\[0\]\.point: unknown key 'point' for a prismatic joint",
    ),
    (
        "pitch on a revolute joint",
        lambda s: s["joints"][1].update(pitch=0.1),
        r"joints\[1\]\.pitch: unknown key 'pitch' for a revolute joint",
    ),
    (
        "helical without pitch",
        lambda s: s["joints"][2].pop("pitch"),
        r"joints\[2\]\.pitch: a required entry",
    ),
    ("missing type", lambda s: s["joints"][0].pop("type"), r"joints\[0\]\.type: a required"),
    (
        "unknown joint type",
        lambda s: s["joints"][0].update(type="spherical"),
        r"joints\[0\]\.type: one of revolute, prismatic, helical \(got 'spherical'\)",
    ),
    ("name not a string", lambda s: s.update(name=3), r"name: a non-empty string \(got 3\)"),
    ("joints not a list", lambda s: s.update(joints="x"), r"joints: a list of joints"),
    (
        "joint not a mapping",
        lambda s: s["joints"].append(5),
        r"joints\[3\]: a mapping describing a joint \(got 5\)",
    ),
    (
        "vector of wrong length",
        lambda s: s["joints"][0].update(axis=[1, 0]),
        r"joints\[0\]\.axis: a list of 3 components \(got 2\)",
    ),
    (
        "vector given a number",
        lambda s: s["tool"].update(point=3),
        r"tool\.point: a list of 3 components \(got 3\)",
    ),
    (
        "boolean",
        lambda s: s["joints"][0].update(axis=[True, 0, 0]),
        r"joints\[0\]\.axis\[0\]: a number \(got True\)",
    ),
    (
        "NaN",
        lambda s: s["tool"].update(point=[float("nan"), 0, 0]),
        r"tool\.point\[0\]: a finite number \(got nan\)",
    ),
    (
        "infinity",
        lambda s: s["joints"][1].update(point=[0, float("inf"), 0]),
        r"joints\[1\]\.point\[1\]: a finite number \(got inf\)",
    ),
    (
        "inverted interval",
        lambda s: s["joints"][1].update(axis=[[0.001, -0.001], 0, 1]),
        r"joints\[1\]\.axis\[0\]: an interval \[lo, hi\] with lo <= hi \(got \[0\.001, -0\.001\]\)",
    ),
    (
        "triple for a scalar",
        lambda s: s["joints"][2].update(pitch=[1, 2, 3]),
        r"joints\[2\]\.pitch: a number, a quantity string or a \[lo, hi\] pair",
    ),
    (
        "negative value tolerance",
        lambda s: s["joints"][0].update(value_tol=-0.001),
        r"joints\[0\]\.value_tol: a tolerance >= 0 \(got -0\.001\)",
    ),
    (
        "negative component tolerance",
        lambda s: s["joints"][0].update(axis_tol=[0, -0.1, 0]),
        r"joints\[0\]\.axis_tol\[1\]: a tolerance >= 0",
    ),
    (
        "interval tolerance",
        lambda s: s["joints"][0].update(value_tol=[0, 1]),
        r"joints\[0\]\.value_tol: a single half-width >= 0, not a list",
    ),
    (
        "zero axis",
        lambda s: s["joints"][0].update(axis=[0, 0, 0], axis_tol=0),
        r"joints\[0\]\.axis: a direction box that excludes the zero vector",
    ),
    (
        "axis box containing zero",
        lambda s: s["joints"][1].update(axis=[[-1, 1], 0, [-0.5, 0.5]]),
        r"joints\[1\]\.axis: a direction box that excludes the zero vector",
    ),
    (
        "unknown model length unit",
        lambda s: s["units"].update(length="inch"),
        r"units\.length: one of m, mm, um, nm, unit \(got 'inch'\)",
    ),
    (
        "unknown model angle unit",
        lambda s: s["units"].update(angle="grad"),
        r"units\.angle: one of rad, deg, mrad, urad \(got 'grad'\)",
    ),
    ("missing angle unit", lambda s: s["units"].pop("angle"), r"units\.angle: a required"),
    (
        "unknown unit in a quantity",
        lambda s: s["tool"].update(point=["10 furlongz", 0, 0]),
        r"tool\.point\[0\]: a number or a quantity such as '10 um' or '0\.5 deg' "
        r"\(cannot read '10 furlongz'",
    ),
    (
        "length given to an angle field",
        lambda s: s["joints"][1].update(value_tol="1 mm"),
        r"joints\[1\]\.value_tol: an angle such as '0\.5 deg' "
        r"\(got '1 mm', which is not an angle\)",
    ),
    (
        "angle given to a length field",
        lambda s: s["tool"].update(point=["1 deg", 0, 0]),
        r"tool\.point\[0\]: a length such as '10 um' \(got '1 deg', which is not a length\)",
    ),
    (
        "length given to a prismatic value as angle",
        lambda s: s["joints"][0].update(value_tol="1 mrad"),
        r"joints\[0\]\.value_tol: a length such as '10 um'",
    ),
    (
        "units in a direction",
        lambda s: s["joints"][0].update(axis=["1 mm", 0, 0]),
        r"joints\[0\]\.axis\[0\]: a plain number without units \(got '1 mm'\)",
    ),
    (
        "pitch without per-angle",
        lambda s: s["joints"][2].update(pitch="1 mm"),
        r"joints\[2\]\.pitch: a length per angle such as '0\.1 mm/rad'",
    ),
    (
        "dimensional string in a unit-length model",
        lambda s: (
            s.update(units={"length": "unit", "angle": "deg"}),
            s["tool"].update(point=["10 um", 0, 0]),
        ),
        r"tool\.point\[0\]: a plain number: the model's length unit is 'unit' \(dimensionless\)",
    ),
    (
        "reflection as rotation",
        lambda s: s["tool"].update(rotation=[[1, 0, 0], [0, 1, 0], [0, 0, -1]]),
        r"tool\.rotation: a rotation matrix: orthonormal to 1e-06 with determinant \+1",
    ),
    (
        "scaled rotation",
        lambda s: s["tool"].update(rotation=[[2, 0, 0], [0, 1, 0], [0, 0, 1]]),
        r"tool\.rotation: a rotation matrix",
    ),
    (
        "rotation with a short row",
        lambda s: s["tool"].update(rotation=[[1, 0, 0], [0, 1], [0, 0, 1]]),
        r"tool\.rotation\[1\]: a row of 3 numbers \(got 2\)",
    ),
    (
        "duplicate joint names",
        lambda s: s["joints"][1].update(name="x"),
        r"joints\[1\]\.name: a unique name \('x' is already used by joints\[0\]\)",
    ),
    (
        "fixture named like a joint",
        lambda s: s["fixtures"][0].update(name="theta"),
        r"fixtures\[0\]\.name: a unique name \('theta' is already used by joints\[1\]\)",
    ),
    (
        "reserved name",
        lambda s: s["joints"][0].update(name="tool"),
        r"joints\[0\]\.name: a name other than 'tool'",
    ),
    (
        "fixture after an unknown joint",
        lambda s: s["fixtures"][0].update(at="after:z"),
        r"fixtures\[0\]\.at: 'base', 'tool' or 'after:<joint name>' with one of the joints "
        r"x, theta, screw \(got 'after:z'\)",
    ),
    (
        "fixture placement misspelt",
        lambda s: s["fixtures"][0].update(at="bsae"),
        r"fixtures\[0\]\.at: 'base', 'tool' or 'after:<joint name>'",
    ),
    (
        "hole not wider than screw",
        lambda s: s["fixtures"][0].update(hole_diameter=6.33),
        r"fixtures\[0\]\.hole_diameter: a clearance hole wider than the screw "
        r"\(hole 6\.33 <= screw 6\.33\)",
    ),
    (
        "play larger than span",
        lambda s: s["fixtures"][0].update(span=0.3),
        r"fixtures\[0\]\.span: a span longer than the play d_max = \(hole - screw\)/2 \+ "
        r"thread_tol = 0\.385 \(got span 0\.3\)",
    ),
    (
        "negative thread tolerance",
        lambda s: s["fixtures"][0].update(thread_tol=-0.1),
        r"fixtures\[0\]\.thread_tol: a tolerance >= 0",
    ),
    (
        "interval fixture dimension",
        lambda s: s["fixtures"][0].update(span=[100, 200]),
        r"fixtures\[0\]\.span: a single length, not an interval",
    ),
    (
        "fixture missing centre",
        lambda s: s["fixtures"][0].pop("center"),
        r"fixtures\[0\]\.center: a required entry",
    ),
    (
        "config of wrong length",
        lambda s: s.update(configs=[[0, 0]]),
        r"configs\[0\]: 3 joint values \(x, theta, screw\), got 2",
    ),
    (
        "config with an interval",
        lambda s: s.update(configs=[[0, [1, 2], 0]]),
        r"configs\[0\]\[1\]: a number or a quantity string",
    ),
    (
        "angle in a prismatic config",
        lambda s: s.update(configs=[["1 deg", 0, 0]]),
        r"configs\[0\]\[0\]: a length such as",
    ),
    ("non-string key", lambda s: s["tool"].update({1: 2}), r"tool: string keys \(got key 1\)"),
    ("top level not a mapping", lambda s: s.clear(), r"name: a required entry"),
]


@pytest.mark.parametrize(
    ("change", "message"), [(c, m) for _, c, m in ERRORS], ids=[e[0] for e in ERRORS]
)
def test_validation_errors(change: Callable[[dict[str, Any]], object], message: str) -> None:
    with pytest.raises(ModelError, match=message) as info:
        load_model_spec(mutated(change))
    assert info.value.source == "<dict>"


def test_error_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "stage.yaml"
    spec = base_spec()
    spec["joints"][1]["axis"] = [0, 0, 0]
    path.write_text(yaml.safe_dump(spec), encoding="utf-8")
    message = r"stage\.yaml: joints\[1\]\.axis: a direction box"
    with pytest.raises(ModelError, match=message) as info:
        load_model_spec(path)
    assert info.value.source == str(path) and info.value.field == "joints[1].axis"


def test_malformed_yaml_reports_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("name: x\nunits: {length: mm, angle: deg}\njoints: [\n  - a: 1\n", "utf-8")
    with pytest.raises(
        ModelError, match=r"bad\.yaml: line [45], column \d+: expected well-formed YAML \("
    ):
        load_model_spec(path)
    path.write_text("name: x\nunits:\n  length: mm\n   angle: deg\n", "utf-8")
    with pytest.raises(ModelError, match=r"bad\.yaml: line 4, column 9: expected well-formed"):
        load_model_spec(path)


def test_duplicate_yaml_key_is_an_error(tmp_path: Path) -> None:
    path = tmp_path / "dup.yaml"
    text = yaml.safe_dump(base_spec(), sort_keys=False)
    text = text.replace("tool:\n", "tool:\n  point: [0, 0, 0]\n", 1)
    path.write_text(text, encoding="utf-8")
    lines = text.splitlines()
    tool = lines.index("tool:")
    line = lines.index("  point:", tool + 2) + 1  # the tool's second `point`
    message = (
        rf"dup\.yaml: line {line}, column 3: expected well-formed YAML "
        rf"\(duplicate key 'tool\.point', first given at line {tool + 2}\)"
    )
    with pytest.raises(ModelError, match=message):
        load_model_spec(path)


def test_missing_file_and_top_level_list(tmp_path: Path) -> None:
    with pytest.raises(
        ModelError, match=r"nope\.yaml: \(file\): expected an existing model file \(not found\)"
    ):
        load_model_spec(tmp_path / "nope.yaml")
    with pytest.raises(ModelError, match=r"dir: \(file\): expected a model file, not a directory"):
        (tmp_path / "dir").mkdir()
        load_model_spec(tmp_path / "dir")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n", "utf-8")
    with pytest.raises(ModelError, match=r"list\.yaml: \(top level\): a mapping with keys"):
        load_model_spec(tmp_path / "list.yaml")
    (tmp_path / "empty.yaml").write_text("", "utf-8")
    with pytest.raises(ModelError, match=r"empty\.yaml: \(top level\): a mapping .*got None"):
        load_model_spec(tmp_path / "empty.yaml")


# -- examples ---------------------------------------------------------------------------


@pytest.mark.parametrize("case", FORWARD_CASES)
def test_examples_load(case: str) -> None:
    model = load_model_spec(EXAMPLES / f"{case}.yaml")
    assert isinstance(model, Model)
    assert model.configs.shape[1] == model.n_joints and len(model.configs) >= 1
    assert model.config_to_internal(model.configs).shape == model.configs.shape


# examples of the design cases (thesis chapter 6), pinned by tests/design
DESIGN_CASES = ("ppr_stage", "two_link_sivia")
#: thesis models with what the thesis names as its next steps (9.1), pinned elsewhere:
#: puma560_thermal by tests/kinematics/test_thermal_expansion.py, loaded_arm (compliance under
#: load) by tests/kinematics/test_compliance.py
BEYOND_CASES = ("puma560_thermal", "loaded_arm")


def test_every_example_is_a_thesis_case() -> None:
    stems = sorted(p.stem for p in EXAMPLES.glob("*.yaml"))
    assert stems == sorted((*FORWARD_CASES, *DESIGN_CASES, *BEYOND_CASES))


def test_bundled_default_equals_fixture_stackup_example() -> None:
    bundled = load_model_spec(bundled_model_path())
    example = load_model_spec(EXAMPLES / "fixture_stackup.yaml")
    assert bundled != example  # the sources differ ...
    assert dataclasses.replace(bundled, source=example.source) == example  # ... nothing else


def test_fixture_stackup_matches_thesis_tables() -> None:
    cases = thesis_cases()["fixture_stackup"]
    model = load_model_spec(EXAMPLES / "fixture_stackup.yaml")
    assert model.units == cases["units"]
    assert [f.at for f in model.fixtures] == ["base", "after:x", "after:y"]
    np.testing.assert_array_equal(model.tool.point.lo, cases["end_effector_mean_point"])
    assert all(j.value_tol == 0 and j.axis.is_point for j in model.joints)
    for fixture, mate, reported in zip(
        model.fixtures, cases["mates"], cases["reported_error_intervals"], strict=True
    ):
        assert fixture.name == mate["name"]
        assert (fixture.hole_diameter, fixture.screw_diameter) == (
            mate["hole_diameter"],
            mate["screw_diameter"],
        )
        assert (fixture.thread_tol, fixture.span) == (mate["thread_tol"], mate["span_l"])
        np.testing.assert_array_equal(fixture.center, mate["q"])
        # eq. 5.1 with diameters, and never below the exact value
        exact_d = Fraction(str(mate["hole_diameter"])) - Fraction(str(mate["screw_diameter"]))
        exact_d = exact_d / 2 + Fraction(str(mate["thread_tol"]))
        assert Fraction(fixture.d_max) >= exact_d
        assert fixture.d_max == pytest.approx(float(exact_d), rel=1e-13)
        assert fixture.theta_max == pytest.approx(2 * math.asin(float(exact_d) / mate["span_l"]))
        # table 5.5 prints d to two decimals and theta to about 1 %
        assert round(fixture.d_max, 2) == reported["d"]
        assert math.degrees(fixture.theta_max) == pytest.approx(reported["theta_deg"], abs=4e-3)


def test_microassembly_matches_table_5_1() -> None:
    cases = thesis_cases()["microassembly_5dof"]
    model = load_model_spec(EXAMPLES / "microassembly_5dof.yaml")
    assert model.units == cases["units"]
    assert [j.type for j in model.joints] == ["prismatic", "prismatic", "revolute"]
    for joint, table in zip(model.joints, cases["joints"][:3], strict=True):
        assert joint.type == table["type"]
        assert joint.value_tol == pytest.approx(table["value_error"])
        for i, entry in enumerate(table["axis"]):
            lo, hi = entry if isinstance(entry, list) else (entry, entry)
            assert joint.axis.lo[i] <= lo and joint.axis.hi[i] >= hi
            assert joint.axis.lo[i] == pytest.approx(lo) and joint.axis.hi[i] == pytest.approx(hi)
    np.testing.assert_allclose(model.joints[2].point.hi, [0.01, 0.01, 0.0], rtol=1e-13)
    np.testing.assert_allclose(model.configs[1], [10, 10, math.pi / 2])


def test_screw_joint_matches_table_5_3() -> None:
    cases = thesis_cases()["screw_joint_methods"]
    model = load_model_spec(EXAMPLES / "screw_joint.yaml")
    (joint,) = model.joints
    assert joint.type == "helical"
    np.testing.assert_allclose(joint.axis.lo, [-0.01, -0.01, 1], rtol=1e-13)
    np.testing.assert_allclose(joint.point.hi, [q[1] for q in cases["q"]], rtol=1e-13)
    assert (float(joint.pitch.lo), float(joint.pitch.hi)) == pytest.approx(tuple(cases["pitch"]))
    np.testing.assert_array_equal(model.tool.point.lo, cases["p0"])
    np.testing.assert_array_equal(model.configs[:, 0], cases["nominal_angles"])


def test_single_joint_cases_match_thesis() -> None:
    cases = thesis_cases()
    revolute = load_model_spec(EXAMPLES / "revolute_angle_error.yaml")
    assert revolute.joints[0].value_tol == pytest.approx(
        math.radians(cases["revolute_angle_error"]["angle_error"])
    )
    np.testing.assert_array_equal(
        revolute.configs[:, 0], cases["revolute_angle_error"]["nominal_angles"]
    )
    tilt = load_model_spec(EXAMPLES / "uncertain_axis_tilt.yaml")
    half = tilt.joints[0].axis.hi[:2]
    limit = math.tan(math.radians(cases["uncertain_axis_tilt"]["axis_tilt_about_x_and_y"]))
    assert np.all(half >= limit) and np.all(half <= limit + 1e-6)
    two = load_model_spec(EXAMPLES / "two_link_length_error.yaml")
    error = cases["two_link_length_error"]["length_error_percent"] / 100
    assert float(two.joints[1].point.tol[0]) == pytest.approx(error)
    assert float(two.tool.point.tol[0]) == pytest.approx(2 * error)
    steps = np.diff(two.configs[:, 1])
    np.testing.assert_array_equal(steps, cases["two_link_length_error"]["joint2_steps_deg"])


def test_puma560_matches_table_6_2() -> None:
    cases = thesis_cases("inverse")["puma560_encoder_synthesis"]
    model = load_model_spec(EXAMPLES / "puma560.yaml")
    assert model.units == cases["units"]
    for joint, table in zip(model.joints, cases["joints"], strict=True):
        np.testing.assert_array_equal(joint.axis.nominal, table["omega"])
        np.testing.assert_array_equal(joint.point.nominal, table["q"])
        # no tolerances: fixed numbers, each box the tightest around the decimal written
        assert joint.axis.fixed.all() and joint.point.fixed.all()
        assert np.all(joint.point.hi - joint.point.lo <= np.spacing(np.abs(joint.point.hi)))
    np.testing.assert_array_equal(model.tool.point.nominal, cases["tool_point_at_zero"])
    assert model.configs.shape == (27, 6)
    np.testing.assert_allclose(model.configs[0], [0, -math.pi / 4, math.pi / 2, 0, 0, 0])
    first_three = {tuple(np.round(c[:3] / (math.pi / 4)).astype(int)) for c in model.configs}
    assert first_three == {(a, b, c) for a in (0, -1, -2) for b in (-1, 0, 1) for c in (2, 3, 4)}


# -- premo model check --------------------------------------------------------------------


def test_cli_check_prints_table_in_model_units(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["model", "check", str(EXAMPLES / "revolute_angle_error.yaml")]) == 0
    out = capsys.readouterr().out
    assert "valid model" in out
    assert "units: length unit, angle deg" in out
    value_row = next(line for line in out.splitlines() if "value" in line)
    assert "-2 " in value_row and " 2 " in value_row and "deg" in value_row


def test_cli_check_json_matches_parameter_table(capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / "microassembly_5dof.yaml"
    assert main(["model", "check", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    model = load_model_spec(path)
    assert report["model"] == model.name
    assert report["units"] == {"length": "mm", "angle": "rad", "pitch": "mm/rad"}
    rows = {(r["name"], r["field"]): r for r in report["parameters"]}
    assert len(rows) == len(model.parameter_table())
    assert rows[("stage3", "value")]["tol"] == pytest.approx(1e-3)
    assert rows[("stage3", "value")]["unit"] == "rad"
    assert rows[("stage1", "axis.y")]["lo"] == pytest.approx(-1e-3)
    assert report["configs"][1] == pytest.approx([10, 10, math.pi / 2])


def test_cli_check_json_fixture_in_degrees(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["model", "check", "--json"]) == 0  # the bundled default
    report = json.loads(capsys.readouterr().out)
    assert report["units"]["angle"] == "deg"
    (first, *_) = report["fixtures"]
    assert first["d_max"] == pytest.approx(0.385)
    assert first["theta_max"] == pytest.approx(math.degrees(2 * math.asin(0.385 / 152.4)))


def test_cli_check_bad_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = copy.deepcopy(base_spec())
    spec["units"]["angle"] = "gon"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(spec), encoding="utf-8")
    assert main(["model", "check", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    assert "bad.yaml: units.angle: one of rad, deg, mrad, urad (got 'gon')" in lines[0]


@pytest.mark.parametrize("case", FORWARD_CASES)
def test_cli_checks_every_example(case: str, capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / f"{case}.yaml"
    assert main(["model", "check", str(path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    model = load_model_spec(str(path))  # a str path works as well as a Path
    keys = [f"{r['name']}.{r['field']}" for r in report["parameters"]]
    assert len(keys) == len(set(keys)) == len(model.parameter_table())
    assert keys == [r.key for r in model.parameter_table()]
    assert report["units"]["length"] == model.length_unit
