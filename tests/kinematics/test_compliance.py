"""Compliance under load in model files: joint stiffnesses and a payload give joint
deflections ``tau / k`` with ``tau = J^T W``. Pinned against the closed forms of a one-joint
arm and a planar two-link arm, and by a Monte Carlo of the deflected pose computed with an
independent numpy forward kinematics."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import premo
from premo.errors import ModelError, PremoError
from premo.interval import Interval
from premo.kinematics.compliance import deflection_bounds
from premo.kinematics.model import load_model_spec

G = 9.80665  # m/s^2, standard gravity (exact by definition)
L1, L2 = 0.3, 0.25  # m, the two-link arm's links


def _one_joint(**payload: Any) -> dict[str, Any]:
    """A 500 mm arm about z, gravity along -y (in the plane of motion)."""
    return {
        "name": "one",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [
            {"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0],
             "stiffness": ["90 N*m/rad", "110 N*m/rad"], "limits": [0, 1]}
        ],
        "tool": {"point": [500, 0, 0]},
        "payload": payload or {
            "mass": ["1.9 kg", "2.1 kg"],
            "gravity": ["0 m/s^2", "-9.80665 m/s^2", "0 m/s^2"],
        },
    }  # fmt: skip


def test_one_joint_closed_form() -> None:
    """tau = -m g L cos(theta), monotone on [0, 1]: the deflection's hull has its ends at
    (m, k, theta) = (2.1, 90, 0) and (1.9, 110, 1)."""
    chain = premo.load_model(_one_joint())
    i = chain.names.index("a.compliance")
    lo, hi = -2.1 * G * 0.5 / 90, -1.9 * G * 0.5 * np.cos(1.0) / 110
    assert chain.lo[i] <= lo and chain.hi[i] >= hi
    assert chain.lo[i] == pytest.approx(lo, rel=1e-9)
    assert chain.hi[i] == pytest.approx(hi, rel=2e-3)  # the grid of 4096 angle pieces


def test_moment_and_unit_conversion() -> None:
    """A pure moment about the axis, stated in N mm: tau = M_z, whatever the angle."""
    chain = premo.load_model(_one_joint(moment=["0 N*m", "0 N*m", "2000 N*mm"]))
    i = chain.names.index("a.compliance")
    assert chain.lo[i] == pytest.approx(2 / 110, rel=1e-12)
    assert chain.hi[i] == pytest.approx(2 / 90, rel=1e-12)


def _two_link(force: list[Any], **extra: Any) -> dict[str, Any]:
    model: dict[str, Any] = {
        "name": "planar",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [
            {"name": "q1", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0],
             "stiffness": "800 N*m/rad", "limits": [0, 1.2]},
            {"name": "q2", "type": "revolute", "axis": [0, 0, 1], "point": [300, 0, 0],
             "stiffness": "400 N*m/rad", "limits": [-0.5, 1.0]},
        ],
        "tool": {"point": [550, 0, 0]},
        "payload": {"force": force},
    }  # fmt: skip
    for key, value in extra.items():
        target = model["joints"][int(key[-1])] if key.startswith("j") else model["tool"]
        target.update(value)
    return model


def _jt_f(
    th: np.ndarray, f: np.ndarray, q2: np.ndarray, tool: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Planar arm, independent of premo: J^T F for joint angles th (..., 2), a force f
    (..., 2) (N), joint 2's point q2 and the tool point (..., 2) at zero (m)."""

    def rot(a: np.ndarray, v: np.ndarray) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], -1)

    elbow = rot(th[..., 0], q2)
    p = rot(th[..., 0], q2 + rot(th[..., 1], tool - q2))

    def cross(r: np.ndarray) -> np.ndarray:
        return r[..., 0] * f[..., 1] - r[..., 1] * f[..., 0]

    return cross(p), cross(p - elbow)


def test_two_link_jacobian_transpose_at_points() -> None:
    """On thin configuration boxes the enclosure is the closed form J^T F / k."""
    chain = premo.load_model(_two_link(["3 N", "-20 N", "0 N"]))
    th = np.array([[0.0, 0.0], [0.4, 0.9], [1.2, -0.5], [0.7, 0.2]])
    box = deflection_bounds(chain, [0, 1], Interval(th, th.copy()))
    t1, t2 = _jt_f(th, np.array([3.0, -20.0]), np.array([L1, 0]), np.array([L1 + L2, 0]))
    # the box is over all four configurations: compare with the closed forms' hull
    for (lo, hi), exact in zip(zip(box.lo, box.hi, strict=True), (t1 / 800, t2 / 400), strict=True):
        assert lo <= exact.min() and hi >= exact.max()
        assert lo == pytest.approx(exact.min(), rel=1e-9)
        assert hi == pytest.approx(exact.max(), rel=1e-9)


def test_two_link_hull_over_the_limits() -> None:
    """The parameter encloses the deflections over the whole joint ranges and the force box,
    not much wider than a dense sample of them (J^T F is linear in F: its corners suffice)."""
    chain = premo.load_model(_two_link([["-2 N", "2 N"], ["-21 N", "-19 N"], "0 N"]))
    a, b = np.meshgrid(np.linspace(0, 1.2, 121), np.linspace(-0.5, 1.0, 151), indexing="ij")
    th = np.stack([a.ravel(), b.ravel()], -1)[:, None, :]
    corners = np.array([[fx, fy] for fx in (-2, 2) for fy in (-21, -19)], float)
    t1, t2 = _jt_f(th, corners, np.array([L1, 0]), np.array([L1 + L2, 0]))
    for name, exact in (("q1.compliance", t1 / 800), ("q2.compliance", t2 / 400)):
        i = chain.names.index(name)
        lo, hi = chain.lo[i], chain.hi[i]
        assert lo <= exact.min() and hi >= exact.max()
        assert hi - lo <= 1.15 * (exact.max() - exact.min())


def test_monte_carlo_deflected_pose_inside_the_bounds() -> None:
    """Sample the geometry, the joint errors, the stiffnesses and the payload; deflect the
    joints by the sampled J^T F / k and place the tool with a numpy forward kinematics of
    its own: every pose lies inside premo's bound."""
    model = _two_link(
        [["-2 N", "2 N"], ["-21 N", "-19 N"], "0 N"],
        j0={"value_tol": "0.5 mrad", "stiffness": ["700 N*m/rad", "900 N*m/rad"]},
        j1={"point_tol": "0.05", "value_tol": "1 mrad"},
        tool={"point_tol": "0.1"},
    )
    chain = premo.load_model(model)
    configs = np.array([[0.1, 0.8], [1.0, -0.4], [0.6, 0.3]])
    bounds = chain.bounds(configs=configs, method="auto").position
    rng = np.random.default_rng(7)
    n = 4000
    q2 = np.stack([L1 + rng.uniform(-5e-5, 5e-5, n), rng.uniform(-5e-5, 5e-5, n)], -1)
    tool = np.stack([L1 + L2 + rng.uniform(-1e-4, 1e-4, n), rng.uniform(-1e-4, 1e-4, n)], -1)
    f = np.stack([rng.uniform(-2, 2, n), rng.uniform(-21, -19, n)], -1)
    k = np.stack([rng.uniform(700, 900, n), np.full(n, 400.0)], -1)
    err = np.stack([rng.uniform(-5e-4, 5e-4, n), rng.uniform(-1e-3, 1e-3, n)], -1)
    for c, config in enumerate(configs):
        th = config + err
        t1, t2 = _jt_f(th, f, q2, tool)
        th = th + np.stack([t1, t2], -1) / k
        c1, s1 = np.cos(th[:, 0]), np.sin(th[:, 0])
        c12, s12 = np.cos(th[:, 0] + th[:, 1]), np.sin(th[:, 0] + th[:, 1])
        # p = R(th1) q2 + R(th1 + th2) (tool - q2), in mm
        d = tool - q2
        x = 1e3 * (c1 * q2[:, 0] - s1 * q2[:, 1] + c12 * d[:, 0] - s12 * d[:, 1])
        y = 1e3 * (s1 * q2[:, 0] + c1 * q2[:, 1] + s12 * d[:, 0] + c12 * d[:, 1])
        assert np.all((bounds.lo[c, 0] <= x) & (x <= bounds.hi[c, 0]))
        assert np.all((bounds.lo[c, 1] <= y) & (y <= bounds.hi[c, 1]))
    # the load matters: without it the bound misses the deflected poses
    quiet = copy.deepcopy(model)
    del quiet["payload"]
    for j in quiet["joints"]:
        del j["stiffness"]
    plain = premo.load_model(quiet).bounds(configs=configs, method="auto").position
    assert np.all(plain.hi[:, 1] - plain.lo[:, 1] < bounds.hi[:, 1] - bounds.lo[:, 1])


def test_analysis_and_design_use_it() -> None:
    """Monte Carlo of the chain's own box stays inside; encoder synthesis keeps the
    deflection (the budget left for the encoder shrinks by it)."""
    from premo.design.resolution import synthesize_resolution

    chain = premo.load_model(_one_joint())
    configs = [[0.2], [0.9]]
    b = chain.bounds(configs=configs)
    mc = chain.monte_carlo(samples=1000, configs=configs)
    assert (mc.outside(b.position, b.orientation_error, b.transform) == 0).all()
    loaded = synthesize_resolution(chain, 60.0, [[0.5]]).tolerance()[0, 0]
    quiet = _one_joint()
    del quiet["payload"], quiet["joints"][0]["stiffness"]
    free = synthesize_resolution(premo.load_model(quiet), 60.0, [[0.5]]).tolerance()[0, 0]
    assert 0 < loaded < free


def _bad(model: dict[str, Any], field: str, expected: str) -> None:
    with pytest.raises(ModelError) as info:
        load_model_spec(model)
    assert info.value.field == field, str(info.value)
    assert expected in info.value.expected, str(info.value)


@pytest.mark.parametrize(
    ("stiffness", "field", "expected"),
    [
        ("-5 N*m/rad", "joints[0].stiffness", "> 0"),
        ("0 N*m/rad", "joints[0].stiffness", "> 0"),
        (100, "joints[0].stiffness", "unit"),
        ("100 N", "joints[0].stiffness", "N*m/rad"),
        ("nan N*m/rad", "joints[0].stiffness", "N*m/rad"),
        (["110 N*m/rad", "90 N*m/rad"], "joints[0].stiffness", "lo <= hi"),
    ],
)
def test_bad_stiffness(stiffness: Any, field: str, expected: str) -> None:
    model = _one_joint()
    model["joints"][0]["stiffness"] = stiffness
    _bad(model, field, expected)


@pytest.mark.parametrize(
    ("payload", "field", "expected"),
    [
        ({"force": [0, 0, -10]}, "payload.force[0]", "unit"),
        ({"force": ["0 N", "0 N"]}, "payload.force", "3 components"),
        ({"force": ["0 N", "0 N", "-10 m"]}, "payload.force[2]", "N"),
        ({"force": ["0 N", "0 N", ["-9 N", "-11 N"]]}, "payload.force[2]", "lo <= hi"),
        ({"mass": "-1 kg"}, "payload.mass", ">= 0"),
        ({"mass": "nan kg"}, "payload.mass", "kg"),
        ({"gravity": ["0 m/s^2", "0 m/s^2", "-9.8 m/s^2"]}, "payload.gravity", "a mass"),
        ({"mass": "1 kg", "torque": "1 N*m"}, "payload.torque", "mass"),
        # arithmetic in the text would be evaluated by pint in floats: 1.1 N - 1 N came out
        # as an interval excluding 0.1 N
        ({"force": ["0 N", "0 N", "1.1 N - 1 N"]}, "payload.force[2]", "no arithmetic"),
        ({"mass": "2 kg*2"}, "payload.mass", "no arithmetic"),
    ],
)
def test_bad_payload(payload: dict[str, Any], field: str, expected: str) -> None:
    _bad(_one_joint(**payload), field, expected)


def test_each_needs_the_other_and_stiffness_only_on_joints() -> None:
    model = _one_joint()
    del model["payload"]
    _bad(model, "joints[0].stiffness", "a payload section")
    model = _one_joint()
    del model["joints"][0]["stiffness"]
    _bad(model, "payload", "a joint with a stiffness")
    model = _one_joint()
    model["payload"] = {}
    _bad(model, "payload", "a force, a mass or a moment")
    model = _one_joint()
    model["tool"]["stiffness"] = "1 N*m/rad"
    with pytest.raises(ModelError, match="stiffness"):
        load_model_spec(model)
    model = _one_joint()
    model["units"]["length"] = "unit"
    _bad(model, "units.length", "a physical length unit")
    slide = {"name": "s", "type": "prismatic", "axis": [1, 0, 0], "stiffness": "1e5 N/m"}
    model = _one_joint()
    model["joints"].append(slide)
    _bad(model, "joints[1].limits", "limits on the prismatic joint")


def test_prismatic_deflection_and_configurations_within_limits() -> None:
    """A slide along x pushed by 50 N at 1e5 N/m gives way 0.5 mm; a configuration outside
    the limits (beyond the range the deflection was enclosed over) is refused."""
    model = {
        "name": "slide",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [{"name": "s", "type": "prismatic", "axis": [1, 0, 0],
                    "stiffness": "1e5 N/m", "limits": [0, 100]}],
        "tool": {"point": [0, 0, 0]},
        "payload": {"force": ["50 N", "0 N", "0 N"]},
    }  # fmt: skip
    chain = premo.load_model(model)
    i = chain.names.index("s.compliance")
    assert chain.lo[i] == pytest.approx(0.5, rel=1e-12)
    assert chain.hi[i] == pytest.approx(0.5, rel=1e-12)
    b = chain.bounds(configs=[[10.0]]).position
    assert b.lo[0, 0] <= 10.5 <= b.hi[0, 0]
    with pytest.raises(PremoError, match="limits"):
        chain.bounds(configs=[[120.0]])


def test_command_line(tmp_path: Any, capsys: pytest.CaptureFixture[str]) -> None:
    """analyze runs on a loaded model; bad input is one line naming the file and the field,
    exit status 2."""
    import json

    import yaml

    from premo.cli.main import main

    path = tmp_path / "arm.yaml"
    path.write_text(yaml.safe_dump(_two_link(["0 N", "-20 N", "0 N"])), encoding="utf-8")
    assert main(["analyze", str(path), "--config", "0.5,0.2", "--json"]) == 0
    box = json.loads(capsys.readouterr().out)["results"][0]["bounds"]["position"]
    # the deflected tool (an independent computation) is inside, 7 mm below the unloaded one
    th = np.array([0.5, 0.2])
    t1, t2 = _jt_f(th, np.array([0.0, -20.0]), np.array([L1, 0]), np.array([L1 + L2, 0]))
    bent = th + np.array([t1 / 800, t2 / 400])
    y = 1e3 * (L1 * np.sin(bent[0]) + L2 * np.sin(bent.sum()))
    assert box["lo"][1] <= y <= box["hi"][1]
    assert 1e3 * (L1 * np.sin(0.5) + L2 * np.sin(0.7)) - y > 7.0
    assert main(["analyze", str(path), "--config", "1.5,0.2"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "--config" in err[0] and "limits" in err[0]
    bad = _two_link(["0 N", "-20 N", "0 N"])
    bad["joints"][1]["stiffness"] = "-400 N*m/rad"
    path.write_text(yaml.safe_dump(bad), encoding="utf-8")
    assert main(["model", "check", str(path)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and str(path) in err[0] and "joints[1].stiffness" in err[0]


def test_configurations_on_the_limits_pass() -> None:
    """A configuration written as a limit (60 deg, -30 deg: not binary numbers in rad) is
    within the limits although its enclosure comes from another exact computation than the
    limits'; one a thousandth of a degree beyond is refused."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "loaded_arm.yaml"
    chain = premo.load_model(path)
    for config in ([60, 0], [0, -30], [0, 60], [60, 60]):
        b = chain.bounds(configs=[[str(v) for v in config]]).position
        assert np.all(b.lo <= b.hi)
    with pytest.raises(PremoError, match="must be within its limits"):
        chain.bounds(configs=[["60.001", "0"]])


def test_design_stays_where_the_deflection_is_enclosed(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The deflection box holds over the joints' limits and the file's tolerance boxes only:
    an inverse search beyond the limits and a tolerance allocation (which replaces those
    boxes) are refused in one line, exit 2; within the limits the paving runs."""
    from pathlib import Path

    from premo.cli.main import main

    path = str(Path(__file__).resolve().parents[2] / "examples" / "loaded_arm.yaml")
    inverse = ["design", "inverse", path, "--target", "x=400:500,y=0:300", "--eps", "5"]
    assert main([*inverse, "--unknowns", "shoulder=0:90,elbow=limits"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "'shoulder'" in err[0] and "limits [0, 60] deg" in err[0]
    assert main([*inverse, "--unknowns", "shoulder=limits,elbow=limits", "--max-boxes", "50"]) == 0
    capsys.readouterr()
    tolerances = ["design", "tolerances", path, "--target", "1 mm", "--parameters", "shoulder"]
    assert main(tolerances) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "payload" in err[0]


def test_example_loaded_arm() -> None:
    """examples/loaded_arm.yaml: the shoulder's deflection box holds the closed-form J^T F / k
    over its limits (0 to 60 deg, the elbow's -30 to 60 deg) and the force box."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "examples" / "loaded_arm.yaml"
    chain = premo.load_model(path)
    a, b = np.meshgrid(*(np.radians(np.linspace(*r, 61)) for r in ((0, 60), (-30, 60))))
    th = np.stack([a.ravel(), b.ravel()], -1)[:, None, :]
    corners = np.array([[fx, fy] for fx in (-2, 2) for fy in (-21, -19)], float)
    t1, _ = _jt_f(th, corners, np.array([L1, 0]), np.array([L1 + L2, 0]))
    i = chain.names.index("shoulder.compliance")
    defl = np.stack([t1 / 700, t1 / 900])
    assert chain.lo[i] <= defl.min() and defl.max() <= chain.hi[i]
    assert chain.hi[i] - chain.lo[i] <= 1.15 * (defl.max() - defl.min())
    assert "elbow.compliance" not in chain.names


def _spatial_arm() -> dict[str, Any]:
    """The Puma's first three joints (thesis table 6.2 geometry, mm) with the tool 100 mm out
    along y of the forearm, toleranced, stiff drives, a 4-6 kg part and a side force."""
    return {
        "name": "spatial",
        "units": {"length": "mm", "angle": "rad"},
        "joints": [
            {"name": "t1", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0],
             "value_tol": "0.1 mrad", "stiffness": "2e4 N*m/rad", "limits": ["-pi/2", 0]},
            {"name": "t2", "type": "revolute", "axis": [-1, 0, 0], "point": [-149.09, 0, 0],
             "value_tol": "0.1 mrad", "stiffness": ["1e4 N*m/rad", "1.2e4 N*m/rad"],
             "limits": ["-pi/4", "pi/4"]},
            {"name": "t3", "type": "revolute", "axis": [-1, 0, 0],
             "point": [-149.09, 431.85, 0], "point_tol": 0.1, "value_tol": "0.1 mrad",
             "stiffness": "5e3 N*m/rad", "limits": ["pi/2", "pi"]},
        ],
        "tool": {"point": [-149.09, 511.52, 433], "point_tol": 0.1},
        "payload": {"mass": ["4 kg", "6 kg"], "force": [["-5 N", "5 N"], "0 N", "0 N"]},
    }  # fmt: skip


def _poe(th: np.ndarray, axes: np.ndarray, points: np.ndarray, tool: np.ndarray) -> np.ndarray:
    """Tool point (m) of a revolute chain by the product of exponentials, with scipy's
    rotations: th (n, k), axes and points (k, 3) (points (n, k, 3) too), tool (n, 3)."""
    from scipy.spatial.transform import Rotation

    n, k = th.shape
    points = np.broadcast_to(points, (n, k, 3))
    p = tool.copy()
    for j in reversed(range(k)):  # p -> R (p - q) + q, last joint first
        rot = Rotation.from_rotvec(axes[j] * th[:, j : j + 1])
        p = rot.apply(p - points[:, j]) + points[:, j]
    return p


def test_monte_carlo_spatial_arm() -> None:
    """Sample geometry, joint errors, stiffnesses and payload; J^T F by central differences
    of an independent POE forward kinematics; every deflected tool point is inside."""
    chain = premo.load_model(_spatial_arm())
    configs = np.array([[-0.3, -0.5, 2.0], [-1.2, 0.6, 2.9], [0.0, 0.0, 1.6]])
    bounds = chain.bounds(configs=configs, method="auto").position
    rng = np.random.default_rng(3)
    n, h = 2000, 1e-6
    axes = np.array([[0, 0, 1], [-1, 0, 0], [-1, 0, 0]], float)
    points = np.zeros((n, 3, 3))
    points[:, 1] = [-0.14909, 0, 0]
    points[:, 2] = np.array([-0.14909, 0.43185, 0]) + rng.uniform(-1e-4, 1e-4, (n, 3))
    tool = np.array([-0.14909, 0.51152, 0.433]) + rng.uniform(-1e-4, 1e-4, (n, 3))
    f = np.stack([rng.uniform(-5, 5, n), np.zeros(n), -G * rng.uniform(4, 6, n)], -1)
    k = np.stack([np.full(n, 2e4), rng.uniform(1e4, 1.2e4, n), np.full(n, 5e3)], -1)
    for c, config in enumerate(configs):
        th = config + rng.uniform(-1e-4, 1e-4, (n, 3))
        tau = np.empty((n, 3))
        for j in range(3):
            step = np.zeros(3)
            step[j] = h
            dp = _poe(th + step, axes, points, tool) - _poe(th - step, axes, points, tool)
            tau[:, j] = np.sum(f * dp, axis=-1) / (2 * h)
        p = 1e3 * _poe(th + tau / k, axes, points, tool)  # mm
        assert np.all((bounds.lo[c] <= p) & (p <= bounds.hi[c]))
        # the load's share of the bound is real: the unloaded points fill less of it
        p0 = 1e3 * _poe(th, axes, points, tool)
        assert np.abs(p - p0).max() > 0.05


@settings(max_examples=15, deadline=None)
@given(
    l1=st.floats(50, 500),
    l2=st.floats(50, 500),
    k1=st.floats(10, 1e4),
    k2=st.floats(10, 1e4),
    fx=st.floats(-50, 50),
    fy=st.floats(-50, 50),
    lim=st.lists(st.floats(-3, 3), min_size=4, max_size=4),
)
def test_property_planar_deflections_enclosed(
    l1: float, l2: float, k1: float, k2: float, fx: float, fy: float, lim: list[float]
) -> None:
    """For random planar arms, stiffnesses, forces and limits, the closed-form J^T F / k at
    sampled configurations within the limits lies in the deflection boxes."""
    a1, b1, a2, b2 = sorted(lim[:2]) + sorted(lim[2:])
    model = _two_link([f"{fx!r} N", f"{fy!r} N", "0 N"])
    j1, j2 = model["joints"]
    j1.update(stiffness=f"{k1!r} N*m/rad", limits=[a1, b1])
    j2.update(stiffness=f"{k2!r} N*m/rad", limits=[a2, b2], point=[l1, 0, 0])
    model["tool"]["point"] = [l1 + l2, 0, 0]
    chain = premo.load_model(model)
    rng = np.random.default_rng(0)
    th = np.stack([rng.uniform(a1, b1, 200), rng.uniform(a2, b2, 200)], -1)
    th = np.concatenate([th, [[a1, a2], [a1, b2], [b1, a2], [b1, b2]]])
    t1, t2 = _jt_f(th, np.array([fx, fy]), np.array([l1, 0]) / 1e3, np.array([l1 + l2, 0]) / 1e3)
    for name, exact in (("q1.compliance", t1 / k1), ("q2.compliance", t2 / k2)):
        i = chain.names.index(name)
        assert chain.lo[i] <= exact.min() and exact.max() <= chain.hi[i]
