"""Plane-stress reference model against closed forms: chevron linear theory (issue 10, sec. 5),
cantilever bending modes, a tip-loaded cantilever, mesh convergence, and bad input."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from premo.actuator import load_netlist
from premo.actuator.netlist import Beam, Material, Netlist
from premo.actuator.planestress import plane_stress, plane_stress_force, plane_stress_modes
from premo.errors import ModelError, PremoError

SILICON = Material(E=169e9, nu=0.22, density=2330.0, alpha=2.6e-6, k=130.0)
UM = 1e-6


def chevron_document(length_um: float = 750, angle_deg: float = 2.0) -> dict[str, Any]:
    """One pair of chevron beams as a netlist mapping (the reader's units and expressions)."""
    beam = {"width": 6, "elements": 8, "temperature_rise": "100 K"}
    return {
        "name": "chevron pair",
        "units": {"length": "um"},
        "material": {
            "E": "169 GPa",
            "nu": 0.22,
            "density": "2330 kg/m^3",
            "alpha": "2.6e-6 /K",
            "k": "130 W/m/K",
        },
        "thickness": "30 um",
        "parameters": {"L": length_um, "angle": f"{angle_deg} deg"},
        "nodes": {
            "a": [0, 0],
            "apex": ["L*cos(angle)", "L*sin(angle)"],
            "b": ["2*L*cos(angle)", 0],
        },
        "anchors": ["a", "b"],
        "beams": [{"from": "a", "to": "apex", **beam}, {"from": "apex", "to": "b", **beam}],
    }


def cantilever(length: float, width: float, thickness: float = 2 * UM, **kw: Any) -> Netlist:
    beam = Beam("root", "tip", width, thickness, 10, None)
    nodes = {"root": (0.0, 0.0), "tip": (length, 0.0)}
    return Netlist("cantilever", "<test>", SILICON, nodes, ("root",), (beam,), **kw)


def test_chevron_pair_matches_linear_theory() -> None:
    # issue 10 sec. 5: 750 x 6 um beams, 30 um thick, 2 deg, 100 K: 5.309 um and 552 uN
    netlist = load_netlist(chevron_document())
    L, w, t, theta, rise = 750 * UM, 6 * UM, 30 * UM, np.radians(2.0), 100.0
    alpha, E = SILICON.alpha, SILICON.E
    s, c = np.sin(theta), np.cos(theta)
    deflection = alpha * rise * L * s / (s**2 + (w / L) ** 2 * c**2)
    blocked = 2 * E * t * w * alpha * rise * s
    assert deflection == pytest.approx(5.309e-6, abs=1e-9)
    assert blocked == pytest.approx(552e-6, abs=1e-6)

    result = plane_stress(netlist, element_size=3 * UM)
    ux, uy = result.displacements["apex"]
    assert uy == pytest.approx(deflection, rel=0.05)
    assert abs(ux) < 1e-3 * uy  # symmetric
    force = plane_stress_force(netlist, "apex", (0.0, 1.0), element_size=3 * UM)
    assert force.blocked_force == pytest.approx(blocked, rel=0.05)
    assert force.free_deflection == pytest.approx(deflection, rel=0.05)
    # the anchors push the expanding beams apart equally and nothing else acts
    (rax, ray), (rbx, rby) = result.reactions["a"], result.reactions["b"]
    assert rax == pytest.approx(-rbx, rel=1e-6)
    assert abs(ray + rby) < 1e-6 * abs(rax)
    # the beams' axial compression: what the anchors hold back, E A alpha dT less the
    # elongation the apex rise allows (linear theory, along the beam)
    relief = deflection * s / (alpha * rise * L)
    axial = E * w * t * alpha * rise * (1 - relief)
    assert np.hypot(rax, ray) == pytest.approx(axial, rel=0.05)


def test_chevron_deflection_peaks_at_small_angle() -> None:
    # the linear theory's optimum: d/dtheta of sin/(sin^2 + (w/L)^2 cos^2) = 0 at tan = w/L
    values = []
    for angle in (0.2, np.degrees(np.arctan(6 / 750)), 2.0):
        netlist = load_netlist(chevron_document(angle_deg=float(angle)))
        values.append(plane_stress(netlist, element_size=6 * UM).displacements["apex"][1])
    assert values[1] > values[0] and values[1] > values[2]


def test_cantilever_bending_modes() -> None:
    L, w, t = 1000 * UM, 10 * UM, 2 * UM
    modes = plane_stress_modes(cantilever(L, w, t), count=3, element_size=5 * UM)
    inertia, area = t * w**3 / 12, t * w
    beta_l = np.array([1.8751, 4.6941, 7.8548])
    closed = beta_l**2 * np.sqrt(SILICON.E * inertia / (SILICON.density * area * L**4)) / 2 / np.pi
    np.testing.assert_allclose(modes.frequencies, closed, rtol=0.02)
    # in-plane bending: the tip moves across the beam, and each shape peaks at 1
    tip = modes.shapes["tip"]
    assert np.all(np.abs(tip[:, 1]) > 0.99)
    assert np.all(np.abs(tip[:, 0]) < 1e-3)
    assert np.allclose(np.abs(modes.vertex_shapes).max(axis=(1, 2)), 1.0)


def test_anchor_pad_clamps_its_whole_square() -> None:
    # a clamped pad of side s around the root leaves a free length L - s/2
    L, w, pad = 500 * UM, 10 * UM, 40 * UM
    with_pad = plane_stress_modes(cantilever(L, w), 1, element_size=5 * UM, anchor_pad=pad)
    short = plane_stress_modes(cantilever(L - pad / 2, w), 1, element_size=5 * UM)
    assert with_pad.frequencies[0] == pytest.approx(short.frequencies[0], rel=0.02)
    assert len(with_pad.triangles.T) > len(short.triangles.T)


def tip_deflections(sizes: list[float]) -> np.ndarray:
    L, w, t, force = 200 * UM, 10 * UM, 5 * UM, 1e-6
    netlist = cantilever(L, w, t, loads=(("tip", (0.0, force)),))
    return np.array([plane_stress(netlist, element_size=h).displacements["tip"][1] for h in sizes])


def test_tip_load_and_mesh_convergence() -> None:
    L, w, t, force = 200 * UM, 10 * UM, 5 * UM, 1e-6
    E, nu = SILICON.E, SILICON.nu
    shear = 2 * (1 + nu) / E / (5 / 6 * w * t)  # Timoshenko's shear compliance per length
    timoshenko = force * L**3 / (3 * E * t * w**3 / 12) + force * L * shear
    sizes = [10 * UM, 5 * UM, 2.5 * UM, 1.25 * UM]
    values = tip_deflections(sizes)
    assert values[-1] == pytest.approx(timoshenko, rel=0.005)
    # successive differences fall at least linearly: quadratic elements, limited by the
    # stress singularity at the clamped corners (r^0.54, so about h^1.1 for a displacement)
    steps = np.abs(np.diff(values))
    orders = np.log2(steps[:-1] / steps[1:])
    assert np.all(orders > 1.0), orders
    assert np.all(orders < 4.5), orders


def test_loads_balance_reactions() -> None:
    force = (2e-6, -3e-6)
    result = plane_stress(
        cantilever(100 * UM, 10 * UM, loads=(("tip", force),)), element_size=5 * UM
    )
    np.testing.assert_allclose(result.reactions["root"], (-force[0], -force[1]), rtol=1e-6)
    assert result.dofs > 0 and result.elements == result.triangles.shape[1]


def test_spring_to_ground_in_series_with_the_beam() -> None:
    netlist = cantilever(200 * UM, 10 * UM)
    free = plane_stress_force(netlist, "tip", element_size=5 * UM)
    spring = 3.0 * free.stiffness
    sprung = Netlist(**{**netlist.__dict__, "springs": (("tip", (0.0, spring)),)})
    both = plane_stress_force(sprung, "tip", element_size=5 * UM)
    assert both.stiffness == pytest.approx(free.stiffness + spring, rel=1e-9)


def test_element_count_target() -> None:
    netlist = load_netlist(chevron_document())
    result = plane_stress(netlist, elements=4000)
    assert 3000 <= result.elements <= 5000


def floating_pair() -> Netlist:
    beams = (Beam("a", "b", 10 * UM, 2 * UM, 4, 100.0), Beam("c", "d", 10 * UM, 2 * UM, 4, 100.0))
    nodes = {"a": (0.0, 0.0), "b": (1e-4, 0.0), "c": (0.0, 5e-5), "d": (1e-4, 5e-5)}
    return Netlist("two", "two.yaml", SILICON, nodes, ("a",), beams)


def test_bad_input_is_one_error() -> None:
    with pytest.raises(ModelError, match=r"two\.yaml: anchors: .*beams \[1\]"):
        plane_stress(floating_pair())
    with pytest.raises(ModelError, match=r"two\.yaml: anchors: .*beams \[1\]"):
        plane_stress_modes(floating_pair())
    pinned = Netlist(**{**cantilever(1e-4, 1e-5).__dict__, "anchors": ()})
    with pytest.raises(ModelError, match="anchors: at least one"):
        plane_stress(pinned)
    netlist = cantilever(1e-4, 1e-5)
    with pytest.raises(PremoError, match="element_size"):
        plane_stress(netlist, element_size=0.0)
    with pytest.raises(PremoError, match="element_size, elements"):
        plane_stress(netlist, element_size=1e-6, elements=100)
    with pytest.raises(PremoError, match="direction"):
        plane_stress_force(netlist, "tip", (0.0, 0.0))
    with pytest.raises(ModelError, match="node: a node on a beam"):
        plane_stress_force(netlist, "nowhere")
    with pytest.raises(PremoError, match="count"):
        plane_stress_modes(netlist, 0)
    with pytest.raises(PremoError, match="temperature: expected a finite rise"):
        plane_stress(netlist, temperature=float("nan"))


def test_beams_closer_than_the_elements_stay_apart() -> None:
    # a 0.3 um gap under 6 um elements: the outline is laid finer until no triangle spans it
    beams = (Beam("a", "b", 6 * UM, 2 * UM, 4, None), Beam("c", "d", 6 * UM, 2 * UM, 4, None))
    y = 6.3 * UM
    nodes = {"a": (0.0, 0.0), "b": (100 * UM, 0.0), "c": (1.3 * UM, y), "d": (98 * UM, y)}
    netlist = Netlist("gap", "<test>", SILICON, nodes, ("a", "c"), beams, loads=(("b", (0, 1e-6)),))
    result = plane_stress(netlist, element_size=6 * UM)
    p, t = result.points, result.triangles
    e1, e2 = p[:, t[1]] - p[:, t[0]], p[:, t[2]] - p[:, t[0]]
    area = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0])
    assert np.all(area > 0)
    assert area.sum() == pytest.approx(6 * UM * (100 + 96.7) * UM, rel=1e-9)
    assert abs(result.displacements["d"][1]) < 1e-9 * abs(result.displacements["b"][1])


def mesh_area(result_points: np.ndarray, triangles: np.ndarray) -> float:
    e1 = result_points[:, triangles[1]] - result_points[:, triangles[0]]
    e2 = result_points[:, triangles[2]] - result_points[:, triangles[0]]
    area = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0])
    assert np.all(area > 0)
    return float(area.sum())


@pytest.mark.parametrize("joint", ["L", "T"])
def test_joints_close_with_square_corners(joint: str) -> None:
    # the outline is the union of the beams: an L closes its outer corner, a T's branch
    # meets the straight beam without running on
    w1, w2, length, height = 4 * UM, 6 * UM, 60 * UM, 30 * UM
    nodes = {"a": (0.0, 0.0), "j": (length, 0.0), "up": (length, height), "c": (2 * length, 0.0)}
    beams = [Beam("a", "j", w1, 2 * UM, 4, 10.0), Beam("j", "up", w2, 2 * UM, 4, 10.0)]
    if joint == "T":
        beams.append(Beam("j", "c", w1, 2 * UM, 4, 10.0))
    netlist = Netlist(joint, "<test>", SILICON, nodes, ("a",), tuple(beams))
    result = plane_stress(netlist, element_size=1 * UM)
    if joint == "L":
        exact = length * w1 + height * w2
    else:
        exact = 2 * length * w1 + (height - w1 / 2) * w2
    assert mesh_area(result.points, result.triangles) == pytest.approx(exact, rel=1e-9)


def test_frame_model_agrees_on_a_slender_chevron() -> None:
    # thesis table 7.3 chevron (140 x 2.5 um, 1 deg, 600 K): two independent discretisations
    from premo.actuator.generators import chevron
    from premo.actuator.statics import solve

    netlist = load_netlist(chevron())
    frame = solve(netlist).displacement("apex")[1]
    plane = plane_stress(netlist, element_size=1.25 * UM).displacements["apex"][1]
    assert plane == pytest.approx(frame, rel=0.01)
