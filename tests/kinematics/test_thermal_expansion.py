"""Thermal expansion in model files: a shared temperature scales the link vectors.

Pinned against an independent forward kinematics (scipy rotations of points scaled by hand)
and against the closed form of a chain of one material: every point scales by
``1 + alpha dT`` about the origin, so the tool point lies on the segment between the scaled
nominal points, and the guaranteed box is that segment's box.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

import premo
from premo.cli.main import main
from premo.errors import ModelError
from premo.interval.ctx import fp
from premo.kinematics.model import load_model_spec

ROOT = Path(__file__).resolve().parents[2]
ALPHA = 11.5e-6  # steel, per K (examples/puma560_thermal.yaml)


def _two_materials() -> dict[str, Any]:
    return {
        "name": "two materials",
        "units": {"length": "mm", "angle": "deg"},
        "thermal": {
            "reference": "20 degC",
            "temperature": {"nominal": "22 degC", "tol": "3 K"},
            "materials": {"steel": "11.5e-6 /K", "aluminium": "23 ppm/K"},
            "links": {
                "base": "steel",
                "a": "steel",
                "b": {"material": "aluminium", "temperature": ["25 degC", "35 degC"]},
            },
        },
        "joints": [
            {"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [10, 5, 0]},
            {
                "name": "b",
                "type": "revolute",
                "axis": [0, 0, 1],
                "point": [110, 5, 0],
                "point_tol": [0.01, 0, 0],
            },
        ],
        "tool": {"point": [[189.9, 190.1], 5, 2]},
    }


def _independent(points: list[np.ndarray], tool: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Tool point of revolute joints about z through ``points`` (scipy rotations)."""
    p = tool.copy()
    for k in range(len(points) - 1, -1, -1):
        rot = Rotation.from_rotvec([0.0, 0.0, q[k]])
        p = rot.apply(p - points[k]) + points[k]
    return p


def test_points_are_scaled_link_vectors() -> None:
    """Each point is the sum of the link vectors leading to it, each scaled by its
    material and temperature; against a hand computation at random temperatures."""
    chain = premo.load_model(_two_materials())
    names = chain.names
    rng = np.random.default_rng(0)
    for _ in range(5):
        t_machine, t_b = rng.uniform(-1, 5), rng.uniform(5, 15)
        p = chain.nominal_parameters
        p[names.index("dT")], p[names.index("dT_b")] = t_machine, t_b
        s, al = 1 + 11.5e-6 * t_machine, 1 + 23e-6 * t_b
        qa = s * np.array([10.0, 5, 0])
        qb = qa + s * np.array([100.0, 0, 0])
        tool = qb + al * np.array([80.0, 0, 2.0])
        q = rng.uniform(-np.pi, np.pi, 2)
        got = np.array([float(v) for v in chain.position(fp, p, q)])
        assert np.allclose(got, _independent([qa, qb], tool, q), atol=1e-10)


def test_parameters_and_tolerances() -> None:
    m = load_model_spec(_two_materials())
    params = {p.name: p for p in m.parameters}
    assert (params["dT"].lo, params["dT"].hi) == (-1.0, 5.0)
    assert (params["dT_b"].lo, params["dT_b"].hi) == (5.0, 15.0)
    # the pair [189.9, 190.1] became its midpoint, scaled, plus a 0.1 tolerance
    assert m.tool.point.lo[0] == pytest.approx(-0.1) and m.tool.point.hi[0] == pytest.approx(0.1)
    assert m.joints[1].point.hi[0] == pytest.approx(0.01)


def test_puma_temperature_alone_closed_form() -> None:
    """examples/puma560_thermal.yaml: exact joints, steel links, +/- 5 K. The guaranteed box
    of every task position is the box of the segment from (1 - 5 alpha) p0 to
    (1 + 5 alpha) p0, so its half-diagonal is 5 alpha |p0| (at most 50.5 um)."""
    chain = premo.load_model(ROOT / "examples" / "puma560_thermal.yaml")
    b = chain.bounds(method="auto").position
    p0 = chain.forward()[:, :3, 3]
    lo_exact = np.minimum((1 - 5 * ALPHA) * p0, (1 + 5 * ALPHA) * p0)
    hi_exact = np.maximum((1 - 5 * ALPHA) * p0, (1 + 5 * ALPHA) * p0)
    assert np.all(b.lo <= lo_exact + 1e-9) and np.all(b.hi >= hi_exact - 1e-9)
    assert np.allclose(b.lo, lo_exact, atol=1e-9) and np.allclose(b.hi, hi_exact, atol=1e-9)
    radius = np.linalg.norm((b.hi - b.lo) / 2, axis=1)
    assert radius.max() == pytest.approx(0.050476, abs=1e-6)  # mm, README figure
    assert radius.min() == pytest.approx(0.037005, abs=1e-6)


def test_monte_carlo_inside_and_design_reads_it() -> None:
    chain = premo.load_model(_two_materials())
    b = chain.bounds(method="auto", configs=[[10, 20], [-30, 45]])
    mc = chain.monte_carlo(samples=2000, configs=[[10, 20], [-30, 45]])
    assert (mc.outside(b.position, b.orientation_error, b.transform) == 0).all()


def _edit(path: list[Any], value: Any) -> dict[str, Any]:
    spec = copy.deepcopy(_two_materials())
    node: Any = spec
    for key in path[:-1]:
        node = node[key]
    if value is None:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return spec


@pytest.mark.parametrize(
    ("path", "value", "field", "expected"),
    [
        (["thermal", "reference"], None, "thermal.reference", "a required entry"),
        (["thermal", "reference"], 20, "thermal.reference", "a temperature such as"),
        (["thermal", "temperature"], ["25 degC", "15 degC"], "thermal.temperature", "low <= high"),
        (["thermal", "materials", "steel"], 11.5e-6, "thermal.materials.steel", "'11.5e-6 /K'"),
        (["thermal", "links", "a"], "brass", "thermal.links.a", "one of the materials"),
        (["thermal", "links", "c"], "steel", "thermal.links.c", "base or a joint name"),
        (["thermal", "colour"], "red", "thermal.colour", "one of reference"),
        (
            ["thermal", "temperature"],
            {"nominal": "20 degC", "tol": "-1 K"},
            "thermal.temperature.tol",
            "a tolerance >= 0 K",
        ),
    ],
)
def test_bad_thermal_sections(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    path: list[Any],
    value: Any,
    field: str,
    expected: str,
) -> None:
    spec = _edit(path, value)
    with pytest.raises(ModelError) as info:
        load_model_spec(spec)
    assert info.value.field == field and expected in info.value.expected
    f = tmp_path / "m.yaml"
    f.write_text(yaml.safe_dump(spec), encoding="utf-8")
    assert main(["model", "check", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0] and str(f) in err[0]
