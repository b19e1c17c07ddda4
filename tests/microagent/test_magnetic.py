"""Magnetic driving (thesis 7.7.2): magpylib forces against the dipole limit and symmetry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from premo.errors import PremoError
from premo.microagent.magnetic import ForceMap, MagneticSetup, equilibria, force_torque

MU0 = 4e-7 * math.pi
#: relative error of the 4x4x4 cube mesh against a turned cube
MESH_ERROR = 3e-3


def _moments(s: MagneticSetup) -> tuple[float, float]:
    driver = s.driver_remanence * math.pi * (s.driver_diameter / 2) ** 2 * s.driver_height / MU0
    return driver, s.agent_remanence * s.agent_side**3 / MU0


@pytest.mark.parametrize("arrangement", ["vertical", "horizontal"])
def test_far_field_matches_dipoles(arrangement: str) -> None:
    """On the axis, 20 mm up: coaxial dipoles attract with 3 mu0 m1 m2 / (2 pi r^4), side by
    side antiparallel ones with half of it (the agent lines up with the field either way)."""
    s = MagneticSetup(arena_thickness=20e-3, arrangement=arrangement)
    r = s.agent_height + s.driver_height / 2
    m1, m2 = _moments(s)
    coaxial = 3 * MU0 * m1 * m2 / (2 * math.pi * r**4)
    expected = coaxial if arrangement == "vertical" else coaxial / 2
    force, torque, _ = force_torque(s, np.zeros((1, 2)))
    assert force[0, 2] == pytest.approx(-expected, rel=0.01)
    assert abs(force[0, :2]).max() < 1e-6 * expected
    assert abs(torque).max() < 1e-6 * expected * s.agent_side


def test_bad_arrangement() -> None:
    with pytest.raises(PremoError, match="arrangement"):
        MagneticSetup(arrangement="diagonal")


offsets = st.floats(-2e-3, 2e-3)
angles = st.floats(-math.pi, math.pi)


@settings(max_examples=15, deadline=None)
@given(offsets, offsets, angles)
def test_rotating_the_driver_rotates_the_force(x: float, y: float, theta: float) -> None:
    """Turning the driver and the agent's position together turns the force with them."""
    for arrangement in ("vertical", "horizontal"):
        s = MagneticSetup(arrangement=arrangement)
        c, si = math.cos(theta), math.sin(theta)
        rot = np.array([[c, -si], [si, c]])
        f0, _, _ = force_torque(s, np.array([[x, y]]))
        f1, _, _ = force_torque(s, (rot @ [x, y])[None], theta)
        scale = abs(f0).max() + 1e-9
        assert np.allclose(f1[0, :2], rot @ f0[0, :2], atol=1e-6 * scale)
        assert f1[0, 2] == pytest.approx(f0[0, 2], rel=1e-6, abs=1e-9 * scale)


@settings(max_examples=15, deadline=None)
@given(offsets, offsets, angles)
def test_vertical_is_axisymmetric(x: float, y: float, theta: float) -> None:
    """Vertical poles: theta changes nothing, and the lateral force points at the axis."""
    s = MagneticSetup()
    f0, _, _ = force_torque(s, np.array([[x, y]]))
    f1, _, _ = force_torque(s, np.array([[x, y]]), theta)
    # the meshed cube keeps its sides along the driver's axes, so a turned driver sees the
    # cells in another place: agreement to the mesh's error, a few parts in a thousand
    scale = abs(f0).max()
    assert np.allclose(f0, f1, rtol=0, atol=MESH_ERROR * scale)
    cross = f0[0, 0] * y - f0[0, 1] * x
    assert abs(cross) <= MESH_ERROR * scale * math.hypot(x, y) + 1e-15
    assert f0[0, 0] * x + f0[0, 1] * y <= 1e-12  # attracted towards the axis


@settings(max_examples=15, deadline=None)
@given(offsets, offsets)
def test_horizontal_mirror_symmetry(x: float, y: float) -> None:
    """Horizontal poles: mirroring the agent across the driver's magnetization axis (y -> -y)
    or across its mid-plane (x -> -x) mirrors the force."""
    s = MagneticSetup(arrangement="horizontal")
    f = force_torque(s, np.array([[x, y], [x, -y], [-x, y]]))[0]
    scale = abs(f).max() + 1e-12
    assert np.allclose(f[1], f[0] * [1, -1, 1], atol=1e-6 * scale)
    assert np.allclose(f[2], f[0] * [-1, 1, 1], atol=1e-6 * scale)


@pytest.fixture(scope="module")
def maps() -> dict[str, ForceMap]:
    return {a: ForceMap.build(MagneticSetup(arrangement=a)) for a in ("vertical", "horizontal")}


def test_vertical_settles_on_the_axis(maps: dict[str, ForceMap]) -> None:
    eq = equilibria(maps["vertical"])
    assert eq.shape == (1, 2)
    assert np.hypot(*eq[0]) < 0.05 * maps["vertical"].setup.agent_side


def test_horizontal_has_two_minima_near_the_edges(maps: dict[str, ForceMap]) -> None:
    """Two minima, mirror images, near the N and S edges; the pull there is lower."""
    fmap = maps["horizontal"]
    eq = equilibria(fmap)
    assert eq.shape == (2, 2)
    xs = np.sort(eq[:, 0])
    radius = fmap.setup.driver_diameter / 2
    assert xs[0] == pytest.approx(-xs[1], abs=0.05 * fmap.setup.agent_side)
    assert 0.4 * radius < xs[1] < 1.2 * radius
    assert abs(eq[:, 1]).max() < 0.1 * fmap.setup.agent_side
    pull_v = maps["vertical"].normal(np.zeros((1, 2)))[0]
    assert fmap.normal(eq).max() < 0.7 * pull_v


@settings(max_examples=10, deadline=None)
@given(offsets, offsets, angles)
def test_the_free_agent_feels_no_turning_torque(x: float, y: float, theta: float) -> None:
    """Lined up with the field at its centre, the agent is not turned about z: |T_z| below 1 %
    of m |B|, the torque that a moment across the field would feel. Not exactly 0: a cube of
    finite size in a non-uniform field feels the moment of the force distribution about its
    centre (up to 1.4e-3 of m |B| over the arena, sampled on a grid)."""
    import magpylib as magpy

    for arrangement in ("vertical", "horizontal"):
        s = MagneticSetup(arrangement=arrangement)
        _, torque, _ = force_torque(s, np.array([[x, y]]), theta)
        c, si = math.cos(theta), math.sin(theta)
        local = [c * x + si * y, -si * x + c * y, s.agent_height]
        pol = (
            (0, 0, s.driver_remanence) if arrangement == "vertical" else (s.driver_remanence, 0, 0)
        )
        driver = magpy.magnet.Cylinder(
            dimension=(s.driver_diameter, s.driver_height),
            polarization=pol,
            position=(0, 0, -s.driver_height / 2),
        )
        field = float(np.linalg.norm(driver.getB(local)))
        assert abs(torque[0, 2]) <= 1e-2 * _moments(s)[1] * field


#: a wide thin driver close under the arena: its minima lie on a ring 4.9 mm out
RING = {"driver_diameter": 10e-3, "driver_height": 0.5e-3, "arena_thickness": 0.1e-3}


@pytest.mark.parametrize(
    ("arrangement", "approx", "extra"),
    [
        ("vertical", (2e-6, -1e-6), {}),
        ("horizontal", (-0.46e-3, 3e-6), {}),
        ("vertical", (3.3e-3, 3.3e-3), RING),
    ],
)
def test_equilibrium_box_holds_the_force_zero(
    arrangement: str, approx: tuple[float, ...], extra: dict[str, float]
) -> None:
    """An independent 2-D root search of magpylib's lateral force (in um, from 20 um away)
    lands inside the equilibrium box, which is at most 2 nm wide (on the axis or the x
    axis) or the square around a ring of minima whose radius it brackets within 2 nm."""
    from scipy.optimize import root

    from premo.microagent.magnetic import equilibrium_box

    s = MagneticSetup(arrangement=arrangement, **extra)
    box = equilibrium_box(s, np.array(approx), 1e-3 if extra else 50e-6)
    assert box is not None
    lo, hi = box
    assert (hi - lo).max() <= 2.000001e-9 or np.array_equal(lo, -hi)

    def lateral(u: np.ndarray) -> np.ndarray:
        return force_torque(s, (u * 1e-6)[None])[0][0, :2] * 1e3

    start = np.array(approx) * 1e6 + [20.0, -20.0]
    sol = root(lateral, start, method="hybr", options={"xtol": 1e-12, "eps": 1e-3})
    found = sol.x * 1e-6
    assert np.abs(lateral(sol.x)).max() < 1e-6  # below 1 nN: a zero of the force
    assert (found >= lo - 1e-12).all() and (found <= hi + 1e-12).all()
    if extra:  # the ring: its radius is the box's half side, within the 2 nm bracket
        assert np.hypot(*found) == pytest.approx(hi[0], abs=3e-9)


def test_no_equilibrium_without_a_field() -> None:
    """A driver 1e-30 m high has no field: nothing holds the agent; and a point that is not
    an equilibrium is not proven to be one."""
    from premo.microagent.magnetic import equilibrium_box

    weak = MagneticSetup(driver_height=1e-30)
    assert equilibria(ForceMap.build(weak, num=5)).shape == (0, 2)
    # 0.3 mm off the axis the default field pulls the agent inwards on both sides of the box
    assert equilibrium_box(MagneticSetup(), np.array([0.3e-3, 0.0]), 50e-6) is None
