"""Precision maps and the Gaussian comparison: a planar two-link arm with joint errors, whose
worst-case and first-order Gaussian errors have closed forms, and Monte Carlo containment."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import premo
from premo.analysis.gaussian import gaussian_position
from premo.analysis.grid import GridAxis, norm_bound, precision_map
from premo.analysis.montecarlo import check_bounds
from premo.cli.main import main
from premo.interval import Interval

L1, L2 = 0.3, 0.25  # m
T1, T2 = 1e-3, 2e-3  # rad, the joint-value tolerances

ARM = {
    "name": "two-link arm",
    "units": {"length": "m", "angle": "rad"},
    "joints": [
        {"name": "a", "type": "revolute", "axis": [0, 0, 1], "point": [0, 0, 0], "value_tol": T1},
        {"name": "b", "type": "revolute", "axis": [0, 0, 1], "point": [L1, 0, 0], "value_tol": T2},
    ],
    "tool": {"point": [L1 + L2, 0, 0]},
}


def _partials(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """d(x, y)/d(theta_a) and d(x, y)/d(theta_b) of the planar two-link arm, (N, 2) each."""
    a, ab = q[:, 0], q[:, 0] + q[:, 1]
    da = np.stack([-L1 * np.sin(a) - L2 * np.sin(ab), L1 * np.cos(a) + L2 * np.cos(ab)], -1)
    db = np.stack([-L2 * np.sin(ab), L2 * np.cos(ab)], -1)
    return da, db


def test_gaussian_box_is_the_closed_form_root_sum_square() -> None:
    chain = premo.load_model(ARM)
    q = np.random.default_rng(5).uniform(-3, 3, (40, 2))
    g = gaussian_position(chain, q)
    da, db = _partials(q)
    # sigma = t / 3 (thesis eq. 3.8): 3 sigma_x = sqrt((dx/da t1)^2 + (dx/db t2)^2)
    expected = np.hypot(da * T1, db * T2)
    np.testing.assert_allclose(g.half_width[:, :2], expected, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(g.half_width[:, 2], 0.0, atol=1e-18)
    np.testing.assert_allclose(g.mean, chain.forward(q)[:, :3, 3], atol=1e-15)


def test_gaussian_box_misses_the_monte_carlo_corners_the_guarantee_holds() -> None:
    chain = premo.load_model(ARM)
    q = np.array([[0.4, 0.9], [1.2, -0.7], [-2.0, 1.5]])
    b = chain.bounds(q)
    mc = check_bounds(chain, b, 4000, 0, keep=10**9)
    g = gaussian_position(chain, q)
    assert np.all(mc.outside == 0)  # the guarantee holds every sample
    missed = g.outside(mc.points)
    assert np.all(missed > 0)  # the corners stack linearly, the Gaussian box in quadrature
    da, db = _partials(q)
    # the corner (both errors at an end) moves x by |dx/da| t1 + |dx/db| t2 to first order
    linear = np.abs(da) * T1 + np.abs(db) * T2
    hull = 0.5 * (mc.hull_hi - mc.hull_lo)[:, :2]
    np.testing.assert_allclose(hull, linear, rtol=5e-3)
    assert np.all(g.half_width[:, :2] < hull)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-1e3, 1e3), min_size=3, max_size=3),
    st.lists(st.floats(0, 10), min_size=3, max_size=3),
    st.lists(st.floats(0, 1), min_size=3, max_size=3),
)
def test_norm_bound_holds_every_point_of_the_box(
    centre: list[float], width: list[float], where: list[float]
) -> None:
    c = np.array(centre)
    lo = c - np.array(width) * np.array(where)
    hi = lo + np.array(width)
    bound = norm_bound(Interval(lo[None], hi[None]), c[None])[0]
    corners = np.array(np.meshgrid(*zip(lo, hi, strict=True))).reshape(3, -1).T
    assert np.all(np.linalg.norm(corners - c, axis=1) <= bound)


def test_map_bound_holds_monte_carlo_and_grid_order() -> None:
    chain = premo.load_model(ARM)
    axes = [GridAxis("a", -1.0, 1.0, 4), GridAxis("b", 0.0, 2.0, 5)]
    pmap = precision_map(chain, axes, accuracy=9.0e-4, chunk=7)
    assert pmap.configs.shape == (20, 2)
    np.testing.assert_array_equal(pmap.configs[:5, 0], -1.0)  # first axis slowest
    np.testing.assert_allclose(pmap.configs[:5, 1], np.linspace(0, 2, 5))
    b = chain.bounds(pmap.configs)
    mc = check_bounds(chain, b, 500, 1, keep=10**9)
    distance = np.linalg.norm(mc.points - pmap.nominal[:, None, :], axis=-1).max(axis=1)
    assert np.all(distance <= pmap.bound)
    # at least the linear first-order stack-up of the two joints, as a Euclidean distance
    da, db = _partials(pmap.configs)
    assert np.all(pmap.bound >= 0.99 * np.linalg.norm(da * T1 + db * T2, axis=1))
    np.testing.assert_array_equal(pmap.guaranteed, pmap.bound <= 9.0e-4)
    assert 0 < pmap.guaranteed.sum() < 20
    same = precision_map(chain, axes, chunk=3)
    np.testing.assert_array_equal(same.bound, pmap.bound)  # chunks do not change bits


def test_orientation_map_is_the_summed_joint_tolerance() -> None:
    chain = premo.load_model(ARM)
    pmap = precision_map(chain, [GridAxis("b", -1.0, 1.0, 3)], quantity="orientation")
    # two parallel axes: the rotation error is about z and reaches t1 + t2 (both at an
    # end); the enclosure holds it and overestimates it by less than 0.1 %
    assert np.all(pmap.bound >= T1 + T2)
    assert np.all(pmap.bound <= 1.001 * (T1 + T2))


def test_cli_grid_and_gaussian(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    model = tmp_path / "arm.yaml"
    model.write_text(json.dumps(ARM))
    plot = tmp_path / "map.png"
    argv = ["analyze", str(model), "--grid", "a=-1:1:3,b=0 deg:90 deg:4", "--accuracy", "300 um"]
    assert main([*argv, "--json", "--plot", str(plot)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["map"]["unit"] == "m" and out["map"]["summary"]["configurations"] == 12
    assert out["map"]["points"][3]["config"] == pytest.approx([-1.0, np.pi / 2])
    assert plot.stat().st_size > 0
    assert (
        main(["analyze", str(model), "--gaussian", "--config", "0.4,0.9", "--mc", "500", "--json"])
        == 0
    )
    res = json.loads(capsys.readouterr().out)["results"][0]
    assert res["monte_carlo"]["outside_guaranteed"] == 0
    assert res["monte_carlo"]["outside_gaussian"] > 0
    assert main(["analyze", str(model), "--gaussian", "--config", "0.4,0.9", "--mc", "200"]) == 0
    text = capsys.readouterr().out
    assert "tool point minus the Gaussian mean (um)" in " ".join(text.split())
    assert main([*argv[:4], "--accuracy", "0.3 mm"]) == 0
    assert "guaranteed at" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--grid", "c=0:1:3"], "--grid: unknown joint 'c'; joints are: a, b"),
        (["--grid", "a=0:1"], "--grid: expected NAME=LO:HI:N or NAME=limits:N items, got 'a=0:1'"),
        (["--grid", "a=1:0:3"], "--grid a: LO 1 exceeds HI 0"),
        (["--grid", "a=0:1:x"], "--grid a: N must be a whole number"),
        (["--grid", "a=0:1:3000,b=0:1:3000"], "--grid: at most 4,000,000 configurations"),
        (["--grid", "a=0:1:3", "--accuracy", "5 deg"], "--accuracy: expected"),
        (["--grid", "a=0 mm:1:3"], "--grid a LO: expected"),
        (["--grid", "a=0:1:3", "--axes", "xw"], "--axes: expected one of xy, xz, yz"),
        (["--accuracy", "1 um"], "--accuracy: only with --grid"),
        (["--grid", "a=0:1:3", "--gaussian"], "either --grid or --gaussian"),
        (["--grid", "a=0:1:3", "--mc", "10"], "--mc: not with --grid"),
        (["--gaussian", "--plot", "x.png"], "--plot: not with --gaussian"),
    ],
)
def test_cli_bad_grid_options(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    model = tmp_path / "arm.yaml"
    model.write_text(json.dumps(ARM))
    argv = ["analyze", str(model), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_joint_limits_as_ranges(capsys: pytest.CaptureFixture[str]) -> None:
    from premo.cli.options import joint_limits
    from premo.kinematics.model import load_model_spec

    scara = str(Path(__file__).resolve().parents[2] / "examples" / "urdf" / "micro_scara.yaml")
    argv = ["analyze", scara, "--grid", "shoulder=limits:3,quill_joint=limits:2", "--json"]
    assert main(argv) == 0
    grid = json.loads(capsys.readouterr().out)["map"]["grid"]
    assert [(g["lo"], g["hi"]) for g in grid] == [(-2.0, 2.0), (0.0, 0.02)]  # the URDF limits
    assert main(["analyze", scara, "--grid", "wrist_joint=limits:3"]) == 2
    assert "joint 'wrist_joint' has no limits" in capsys.readouterr().err
    deg = load_model_spec(
        {
            **ARM,
            "units": {"length": "m", "angle": "deg"},
            "joints": [{**ARM["joints"][0], "value_tol": "1 mrad", "limits": ["-90 deg", 45]}],
        }
    )
    lo, hi = joint_limits(deg, "a", "--x")
    assert lo <= -90.0 <= lo + 1e-12 and hi - 1e-12 <= 45.0 <= hi  # outward, in deg
    assert (
        main(
            [
                "design",
                "resolution",
                scara,
                "--accuracy",
                "10 um",
                "--config-box",
                "wrist_joint=limits",
            ]
        )
        == 2
    )
    assert "--config-box wrist_joint=limits: joint 'wrist_joint' has no limits" in (
        capsys.readouterr().err
    )


def test_inverse_unknowns_take_the_joint_limits(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    model = tmp_path / "arm.yaml"
    urdf = Path(__file__).resolve().parents[1] / "data" / "urdf" / "planar_arm.urdf"
    assert main(["model", "from-urdf", str(urdf), "--tip", "tool0", "-o", str(model)]) == 0
    capsys.readouterr()
    common = ["--target", "x=0.5:0.6,y=0.1:0.3", "--eps", "0.1", "--json"]
    runs = []
    for unknowns in ("shoulder=limits,elbow=-1:1", "shoulder=-1.5:1.5,elbow=-1:1"):
        assert main(["design", "inverse", str(model), "--unknowns", unknowns, *common]) == 0
        out = json.loads(capsys.readouterr().out)
        runs.append((out["inner_boxes"], out["boundary_boxes"]))
    assert runs[0] == runs[1]  # limits: [-1.5, 1.5] in planar_arm.urdf


@pytest.mark.parametrize("text", ["0.01 deg", "0.05 deg", "0.1 deg"])
def test_accuracy_is_rounded_down(text: str, capsys: pytest.CaptureFixture[str]) -> None:
    """--accuracy is read exactly and rounded down (0.01 deg in rad rounded to nearest lies
    above the decimal), so a bound marked guaranteed is within what was written."""
    import mpmath

    puma = str(Path(__file__).resolve().parents[2] / "examples" / "puma560.yaml")
    argv = ["analyze", puma, "--grid", "theta2=0:0:1", "--orientation", "--accuracy", text]
    assert main([*argv, "--json"]) == 0
    accuracy = json.loads(capsys.readouterr().out)["map"]["accuracy"]
    with mpmath.workdps(60):
        exact = mpmath.mpf(text.split()[0]) * mpmath.pi / 180
        assert mpmath.mpf(accuracy) <= exact < mpmath.mpf(float(np.nextafter(accuracy, 1.0)))
