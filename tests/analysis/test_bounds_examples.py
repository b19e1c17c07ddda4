"""Every example model is a test: containment, the thesis's reference bounds, tightness.

Reference values come from the thesis (``tests/data/thesis_cases.yaml``) or from
independent computations written here (a Modern-Robotics style product of exponentials
with scipy's matrix exponential).
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import refdata
from scipy.linalg import expm

import premo
from premo.interval import sets

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
FORWARD_EXAMPLES = sorted(p.stem for p in EXAMPLES.glob("*.yaml") if not p.stem.startswith("agent"))
MC_SAMPLES = 1500


@pytest.fixture(scope="module")
def chains() -> dict[str, premo.Chain]:
    return {name: premo.load_model(EXAMPLES / f"{name}.yaml") for name in FORWARD_EXAMPLES}


@pytest.fixture(scope="module")
def clouds(chains: dict[str, premo.Chain]) -> dict[str, Any]:
    return {name: c.monte_carlo(None, MC_SAMPLES, rng=1) for name, c in chains.items()}


def thesis() -> dict[str, Any]:
    return refdata.thesis_cases()


def test_every_forward_case_has_an_example() -> None:
    assert set(FORWARD_EXAMPLES) >= {
        "revolute_angle_error",
        "two_link_length_error",
        "uncertain_axis_tilt",
        "microassembly_5dof",
        "screw_joint",
        "fixture_stackup",
        "puma560",
    }


# ----------------------------------------------------------------------------- containment
@pytest.mark.parametrize("name", FORWARD_EXAMPLES)
@pytest.mark.parametrize("method", ["natural", "auto"])
def test_monte_carlo_samples_inside(
    chains: dict[str, premo.Chain], clouds: dict[str, Any], name: str, method: str
) -> None:
    b = chains[name].bounds(None, method=method)
    mc = clouds[name]
    assert mc.samples > MC_SAMPLES  # the box corners are in too
    assert np.all(mc.outside(b.position) == 0)
    assert np.all(mc.outside(b.position, b.orientation_error) == 0)
    assert np.all(mc.outside(b.position, b.orientation_error, b.transform) == 0)
    # the nominal pose is one of the reachable poses
    assert np.all(sets.contains(b.transform, b.nominal))


@pytest.mark.parametrize("name", ["screw_joint", "revolute_angle_error", "microassembly_5dof"])
def test_monte_carlo_inside_expm(
    chains: dict[str, premo.Chain], clouds: dict[str, Any], name: str
) -> None:
    b = chains[name].bounds(None, method="expm")
    assert np.all(clouds[name].outside(b.position, b.orientation_error, b.transform) == 0)


# ----------------------------------------------------------------------------- fixture stack-up
def test_fixture_stackup_contains_corners_and_is_within_thesis_bound(
    chains: dict[str, premo.Chain],
) -> None:
    ref = thesis()["forward"]["fixture_stackup"]
    c = chains["fixture_stackup"]
    b = c.bounds(None, method="auto")
    free = np.flatnonzero(c.toleranced)
    # the error box is the three fixtures' (d_x, d_y, theta): 9 parameters (the others are
    # fixed numbers, enclosed to an ulp)
    assert len(free) == 9
    corners = np.repeat(c.nominal_parameters[None], 2 ** len(free), axis=0)
    bits = np.array(list(itertools.product((0, 1), repeat=len(free))), dtype=bool)
    corners[:, free] = np.where(bits, c.hi[free], c.lo[free])
    poses = c.forward(None, parameters=corners)[0]  # (512, 4, 4)
    assert np.all(sets.contains(b.position[0], poses[:, :3, 3]))
    assert np.all(sets.contains(b.transform[0], poses))
    # no wider than the thesis's eq. 5.5 bound
    rx, ry = ref["reported_position_bound"]["x"], ref["reported_position_bound"]["y"]
    assert b.position.lo[0, 0] >= rx[0] and b.position.hi[0, 0] <= rx[1]
    assert b.position.lo[0, 1] >= ry[0] and b.position.hi[0, 1] <= ry[1]


# ----------------------------------------------------------------------------- screw joint
def test_screw_joint_method1_tighter_than_method2(chains: dict[str, premo.Chain]) -> None:
    c = chains["screw_joint"]
    assert thesis()["forward"]["screw_joint_methods"]["reported"]["method1_tighter"]
    m1 = c.bounds(None, method="natural")
    m2 = c.bounds(None, method="expm")
    assert m1.configs.shape[0] == 9
    w1 = sets.wid(m1.transform)[:, :3, :].reshape(9, -1).sum(axis=1)
    w2 = sets.wid(m2.transform)[:, :3, :].reshape(9, -1).sum(axis=1)
    assert np.all(w1 < w2)
    # and the translation part alone, the quantity the thesis plots
    t1 = sets.wid(m1.transform)[:, :3, 3].sum(axis=1)
    t2 = sets.wid(m2.transform)[:, :3, 3].sum(axis=1)
    assert np.all(t1 < t2)


# ----------------------------------------------------------------------------- Puma 560
def _hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def fk_in_space(m: np.ndarray, screws: np.ndarray, thetas: np.ndarray) -> np.ndarray:
    """Modern Robotics ``FKinSpace``: ``e^[S1]t1 ... e^[Sn]tn M`` (independent of premo)."""
    t = np.eye(4)
    for s, th in zip(screws, thetas, strict=True):
        twist = np.zeros((4, 4))
        twist[:3, :3] = _hat(s[:3])
        twist[:3, 3] = s[3:]
        t = t @ expm(twist * th)
    return t @ m


def test_puma560_nominal_matches_fkinspace(chains: dict[str, premo.Chain]) -> None:
    ref = thesis()["inverse"]["puma560_encoder_synthesis"]
    screws = []
    for j in ref["joints"]:
        w = np.array(j["omega"], float)
        q = np.array(j["q"], float)
        screws.append(np.concatenate([w, -np.cross(w, q)]))
    m = np.eye(4)
    m[:3, 3] = ref["tool_point_at_zero"]
    theta = np.array([0.0, -np.pi / 4, np.pi / 2, 0.0, 0.0, 0.0])
    expected = fk_in_space(m, np.array(screws), theta)
    got = chains["puma560"].forward(theta)[0]
    np.testing.assert_allclose(got, expected, atol=1e-9)
    # the wrist centre of the issue: y = 844.52/sqrt(2), z = 885.18/sqrt(2) mm
    assert got[1, 3] == pytest.approx(844.52 / np.sqrt(2), abs=1e-9)
    assert got[2, 3] == pytest.approx(885.18 / np.sqrt(2), abs=1e-9)
    # at every listed task configuration, too
    c = chains["puma560"]
    many = c.forward(None)
    for cfg, pose in zip(c.model.configs, many, strict=True):
        np.testing.assert_allclose(pose, fk_in_space(m, np.array(screws), cfg), atol=1e-9)


# ----------------------------------------------------------------------------- tightness
def _ratio(b: Any, mc: Any) -> np.ndarray:
    """bound width / sample-hull width, NaN on flat axes (hull at rounding-noise level)."""
    h = mc.hull()
    hw, bw = h.hi - h.lo, b.position.hi - b.position.lo
    scale = np.maximum(1.0, np.max(np.abs(h.hi), axis=-1, keepdims=True))
    ok = hw > 1e-9 * scale
    return np.where(ok, bw / np.where(ok, hw, 1.0), np.nan)


#: measured maxima of the auto bound's width over the Monte Carlo hull (1500 uniform
#: samples plus the box corners), with margin; the issue's target is 1.05
AUTO_TIGHTNESS = {
    "fixture_stackup": 1.02,
    "puma560": 1.002,
    "microassembly_5dof": 1.01,
    "screw_joint": 1.02,
    "revolute_angle_error": 1.0001,
    "two_link_length_error": 1.0001,
}


@pytest.mark.parametrize("name", sorted(AUTO_TIGHTNESS))
def test_auto_bound_within_target_of_monte_carlo_hull(
    chains: dict[str, premo.Chain], clouds: dict[str, Any], name: str
) -> None:
    ratio = _ratio(chains[name].bounds(None, method="auto"), clouds[name])
    assert np.nanmin(ratio) >= 1.0  # the bound contains the samples' hull
    assert np.nanmax(ratio) <= AUTO_TIGHTNESS[name]


def test_axis_tilt_needs_refinement(chains: dict[str, premo.Chain], clouds: dict[str, Any]) -> None:
    """With +/- 8 deg tilts the single-box forms overestimate y by ~1.5 (the dependency of
    w_z on w_x w_y); splitting the axis 16 x 16 with the mean-value form reaches 5 %."""
    c, mc = chains["uncertain_axis_tilt"], clouds["uncertain_axis_tilt"]
    plain = _ratio(c.bounds(None, method="natural"), mc)
    assert np.nanmax(plain[:, 0]) < 1.01  # x: the unit-axis identity keeps it tight
    assert np.nanmax(plain[:, 1]) > 1.3
    split = _ratio(c.bounds(None, method="mean-value", subdivide={"theta.axis": 16}), mc)
    assert np.nanmax(split) < 1.05
