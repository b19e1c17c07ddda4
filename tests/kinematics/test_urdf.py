"""URDF in and out: screws against closed forms and yourdfpy's own forward kinematics, the
round trip URDF -> model -> URDF -> model, tolerance files, perturbed instances."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

import premo
from premo.errors import ModelError, PremoError
from premo.kinematics.urdf import model_mapping, model_yaml, read_urdf
from premo.kinematics.urdf_tolerances import read_tolerances
from premo.kinematics.urdf_write import perturbed_parameters, urdf_text

DATA = Path(__file__).resolve().parents[1] / "data" / "urdf"
PLANAR = str(DATA / "planar_arm.urdf")
SPATIAL = str(DATA / "spatial_arm.urdf")
EXAMPLE = str(Path(__file__).resolve().parents[2] / "examples" / "urdf" / "micro_scara.urdf")


def _chain(path: str, tip: str, tolerances: object = None) -> premo.analysis.chain.AnalysedChain:
    return premo.load_model(model_mapping(read_urdf(path, tip), tolerances))


def test_planar_arm_matches_its_closed_form() -> None:
    # planar_arm.urdf: mount at (0.1, 0.05, 0.02), links 0.3 m and 0.25 m, tool yaw 0.5 rad
    chain = _chain(PLANAR, "tool0")
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.5, 1.5, (200, 2))
    g = chain.forward(q)
    a, b = q[:, 0], q[:, 0] + q[:, 1]
    x = 0.1 + 0.3 * np.cos(a) + 0.25 * np.cos(b)
    y = 0.05 + 0.3 * np.sin(a) + 0.25 * np.sin(b)
    np.testing.assert_allclose(g[:, 0, 3], x, atol=1e-15)
    np.testing.assert_allclose(g[:, 1, 3], y, atol=1e-15)
    np.testing.assert_allclose(g[:, 2, 3], 0.02, atol=1e-15)
    np.testing.assert_allclose(g[:, 0, 0], np.cos(b + 0.5), atol=1e-15)
    joints = chain.model.joints
    assert joints[0].limits == (-1.5, 1.5)
    assert joints[1].limits is None  # continuous: revolute without limits


@pytest.mark.parametrize(("path", "tip"), [(SPATIAL, "tcp"), (PLANAR, "tool0"), (EXAMPLE, "tool")])
def test_screws_agree_with_yourdfpy_forward_kinematics(path: str, tip: str) -> None:
    chain = _chain(path, tip)
    urdf = yourdfpy.URDF.load(path, load_meshes=False)
    rng = np.random.default_rng(7)
    for q in rng.uniform(-1.0, 1.0, (20, chain.n_joints)):
        urdf.update_cfg(q)
        expected = urdf.get_transform(tip, urdf.base_link)
        np.testing.assert_allclose(chain.forward(q[None])[0], expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize(("path", "tip"), [(SPATIAL, "tcp"), (PLANAR, "tool0"), (EXAMPLE, "tool")])
def test_round_trip_urdf_model_urdf_model(path: str, tip: str, tmp_path: Path) -> None:
    first = model_mapping(read_urdf(path, tip))
    chain = premo.load_model(first)
    out = tmp_path / "back.urdf"
    out.write_text(urdf_text(chain))
    second = model_mapping(read_urdf(str(out), "tool"))
    again = premo.load_model(second)
    assert [j.name for j in again.model.joints] == [j.name for j in chain.model.joints]
    for a, b in zip(chain.model.joints, again.model.joints, strict=True):
        assert a.type == b.type
        assert a.limits == b.limits
        np.testing.assert_allclose(a.axis.nominal, b.axis.nominal, atol=1e-15)
        np.testing.assert_allclose(a.point.nominal, b.point.nominal, atol=1e-15)
    q = np.random.default_rng(1).uniform(-1, 1, (50, chain.n_joints))
    np.testing.assert_allclose(chain.forward(q), again.forward(q), atol=1e-14)


def test_model_yaml_reads_back_to_the_same_floats(tmp_path: Path) -> None:
    mapping = model_mapping(read_urdf(SPATIAL, "tcp"))
    path = tmp_path / "m.yaml"
    path.write_text(model_yaml(mapping, "converted"))
    a, b = premo.load_model(mapping), premo.load_model(str(path))
    np.testing.assert_array_equal(a.nominal_parameters, b.nominal_parameters)


def test_perturbed_urdf_is_the_chain_at_that_parameter_vector(tmp_path: Path) -> None:
    tol = tmp_path / "tol.yaml"
    tol.write_text(
        "joints:\n"
        "  - {type: revolute, value_tol: '0.05 deg', point_tol: '20 um', axis_tol: 0.001}\n"
        "  - {type: prismatic, value_tol: '5 um', axis_tol: 0.002}\n"
        "tool: {point_tol: '10 um'}\n"
    )
    chain = _chain(SPATIAL, "tcp", read_tolerances(str(tol)))
    q = np.random.default_rng(2).uniform(-1, 1, (30, chain.n_joints))
    for how, seed in (("sample", 4), ("corner", 0)):
        P = perturbed_parameters(chain, how, seed)
        assert np.all((chain.lo <= P) & (P <= chain.hi))
        out = tmp_path / f"{how}.urdf"
        out.write_text(urdf_text(chain, P))
        instance = _chain(str(out), "tool")
        np.testing.assert_allclose(instance.forward(q), chain.forward(q, P), atol=1e-13)
    corner = perturbed_parameters(chain, "corner")
    free = chain.toleranced
    assert np.all((corner[free] == chain.lo[free]) | (corner[free] == chain.hi[free]))
    # a first-order search: within 1 % of the farthest of 200 random vertices (the
    # normalised axes make the real map slightly nonlinear), and far beyond a typical one
    q0 = np.zeros((1, chain.n_joints))
    nominal = chain.forward(q0)[0, :3, 3]
    rng = np.random.default_rng(9)
    vertices = np.tile(chain.nominal_parameters, (200, 1))
    pick = rng.random((200, int(free.sum()))) < 0.5
    vertices[:, free] = np.where(pick, chain.lo[free], chain.hi[free])
    moved = np.linalg.norm(chain.forward(q0, vertices)[0, :, :3, 3] - nominal, axis=-1)
    worst = np.linalg.norm(chain.forward(q0, corner)[0, :3, 3] - nominal)
    assert worst >= 0.99 * moved.max()
    assert worst >= 1.2 * np.median(moved)
    q1 = np.array([0.5, -0.3, 0.01, 0.2, 0.4])
    other = perturbed_parameters(chain, "corner", config=q1)
    assert not np.array_equal(other, corner)  # worst at another configuration


def test_tolerance_rules_by_type_glob_and_name_later_wins(tmp_path: Path) -> None:
    tol = tmp_path / "tol.yaml"
    tol.write_text(
        "joints:\n"
        "  - {type: revolute, value_tol: '0.01 deg'}\n"
        "  - {glob: 'j[45]', value_tol: '0.02 deg', point_tol: '30 um'}\n"
        "  - {name: j5, value_tol: '1 mrad'}\n"
    )
    chain = _chain(SPATIAL, "tcp", read_tolerances(str(tol)))
    by = {j.name: j for j in chain.model.joints}
    assert by["j1"].value_tol == pytest.approx(np.deg2rad(0.01), rel=1e-15)
    assert by["j4"].value_tol == pytest.approx(np.deg2rad(0.02), rel=1e-15)
    assert by["j5"].value_tol == pytest.approx(1e-3, rel=1e-15)
    assert by["slide"].value_tol == 0.0
    np.testing.assert_allclose(by["j4"].point.tol, 30e-6, rtol=0, atol=1e-16)  # outward ulps
    assert bool(np.all(by["j1"].point.fixed))  # no tolerance: only the enclosure of 0.12


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("joints:\n  - {type: revolute, value_tol: 0.01}\n", "an angle with its unit"),
        ("joints:\n  - {type: revolute, value_tol: '0.01 mm'}\n", "an angle with its unit"),
        ("joints:\n  - {type: revolute, value_tol: '-1 deg'}\n", "a tolerance >= 0"),
        ("joints:\n  - {type: revolute, valu_tol: '1 deg'}\n", "did you mean 'value_tol'"),
        ("joints:\n  - {type: prismatic, point_tol: '1 um'}\n", "no point_tol"),
        ("joints:\n  - {name: nope, value_tol: '1 deg'}\n", "'nope' matches none"),
        ("joints:\n  - {name: j1, type: revolute, value_tol: '1 deg'}\n", "exactly one of"),
        ("joints:\n  - {type: helical, value_tol: '1 deg'}\n", "one of revolute, prismatic"),
        ("tool: {point_tol: 'nan um'}\n", "tool.point_tol"),
        ("joint: []\n", "did you mean 'joints'"),
    ],
)
def test_bad_tolerance_files_are_refused(tmp_path: Path, text: str, message: str) -> None:
    tol = tmp_path / "tol.yaml"
    tol.write_text(text)
    with pytest.raises(ModelError, match=re.escape(message)):
        tolerances = read_tolerances(str(tol))
        chain = read_urdf(SPATIAL, "tcp")
        tolerances.check_used([(j.name, j.type) for j in chain.joints])
        model_mapping(chain, tolerances)


def test_to_urdf_refuses_helical_joints() -> None:
    screw = {
        "name": "screw",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [
            {"name": "s", "type": "helical", "axis": [0, 0, 1], "point": [0, 0, 0], "pitch": 1}
        ],
        "tool": {"point": [1, 0, 0]},
    }
    with pytest.raises(PremoError, match="joint 's': URDF has no helical joints"):
        urdf_text(premo.load_model(screw))
    with pytest.raises(PremoError, match="URDF is in metres"):
        urdf_text(premo.load_model(str(Path(EXAMPLE).parents[1] / "screw_joint.yaml")))


def test_limits_are_read_exactly_and_listed_in_model_units(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    import yaml

    from premo.cli.main import main

    model = {
        "name": "limited",
        "units": {"length": "mm", "angle": "deg"},
        "joints": [
            {
                "name": "r",
                "type": "revolute",
                "axis": [0, 0, 1],
                "point": [0, 0, 0],
                "limits": ["-0.5 rad", 90],
            },
            {"name": "p", "type": "prismatic", "axis": [1, 0, 0], "limits": ["-2 cm", 5]},
        ],
        "tool": {"point": [1, 0, 0]},
    }
    joints = premo.load_model(model).model.joints
    lo, hi = joints[0].limits
    assert lo <= -0.5 <= lo + 1e-16 and hi - 1e-15 <= np.pi / 2 <= hi  # rad, outward
    assert joints[1].limits == (-20.0, 5.0)
    path = tmp_path / "limited.yaml"
    path.write_text(yaml.safe_dump(model))
    assert main(["model", "check", str(path), "--json"]) == 0
    shown = [j["limits"] for j in json.loads(capsys.readouterr().out)["joints"]]
    assert shown[0] == pytest.approx([-0.5 * 180 / np.pi, 90.0], rel=1e-15)
    assert shown[1] == [-20.0, 5.0]
    bad = {**model, "joints": [{**model["joints"][0], "limits": [90, 0]}]}
    with pytest.raises(ModelError, match=re.escape("joints[0].limits: lower <= upper")):
        premo.load_model(bad)
    bad = {**model, "joints": [model["joints"][0], {**model["joints"][1], "limits": 3}]}
    with pytest.raises(ModelError, match=re.escape("joints[1].limits: a [lower, upper] pair")):
        premo.load_model(bad)


def test_perturbed_fixture_stack_up_in_millimetres_as_urdf(tmp_path: Path) -> None:
    import yaml

    source = Path(EXAMPLE).parents[1] / "fixture_stackup.yaml"
    data = yaml.safe_load(source.read_text())
    for joint in data["joints"]:
        if joint["type"] == "prismatic":
            joint["limits"] = [-10, 10]  # URDF needs them
    chain = premo.load_model(data)
    assert chain.model.fixtures and chain.model.length_unit == "mm"
    P = perturbed_parameters(chain, "sample", 5)
    out = tmp_path / "stack.urdf"
    out.write_text(urdf_text(chain, P))
    back = _chain(str(out), "tool")  # metres and radians
    q = chain.configs_internal(None)
    metric = q.copy()
    prismatic = [j.type == "prismatic" for j in chain.model.joints]
    metric[:, prismatic] *= 1e-3
    expected = chain.forward(chain.model.configs, P)
    expected[..., :3, 3] *= 1e-3
    np.testing.assert_allclose(back.forward(metric), expected, atol=1e-15)
