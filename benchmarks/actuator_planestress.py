"""Benchmark of the plane-stress reference model against the frame model (issue 10, sec. 6).

Prints two tables:

* the plane-stress reference on a 20k-element mesh (target: 30 s or less): the chevron pair of
  issue 10 sec. 5 (750 x 6 um beams, 30 um thick, 2 deg, 100 K), mesh, assembly and solve;
  with its closed-form deflection and blocked force;
* the frame model against the plane-stress one on the same designs, in time and in result:
  free deflection and blocked force along y and the first in-plane mode, for the chevron pair,
  the thesis table 7.3 chevron (one and three beam pairs), the table 7.3 bimorph (uniform
  rises, T_low = T_high/4) and the bimorph heated by a 10 mW laser spot (each model computing
  its own temperatures: 1-D conduction along the beams, 2-D conduction in the plane).

Times are one run each (the frame model: the best of five, as it takes milliseconds).
``rows()`` returns the comparison as data for other benchmark scripts.
Run: ``python benchmarks/actuator_planestress.py [--quick]`` (about a minute; ``--quick``
meshes 5000 elements instead of 20 000).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from premo.actuator import Netlist, load_netlist
from premo.actuator.forces import forces
from premo.actuator.generators import BimorphSpec, ChevronSpec, Laser, bimorph, chevron
from premo.actuator.modes import modes
from premo.actuator.planestress import plane_stress, plane_stress_force, plane_stress_modes
from premo.actuator.statics import solve

T = TypeVar("T")
UM = 1e-6


def timed(fn: Callable[[], T], repeat: int = 1) -> tuple[float, T]:
    """(best seconds, value) of ``repeat`` calls."""
    best, value = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return float(best), value  # type: ignore[return-value]


def chevron_pair() -> dict[str, Any]:
    """The chevron pair of issue 10 sec. 5."""
    beam = {"width": 6, "elements": 16, "temperature_rise": "100 K"}
    return {
        "name": "chevron pair, issue 10 sec. 5",
        "units": {"length": "um"},
        "material": {
            "E": "169 GPa",
            "nu": 0.22,
            "density": "2330 kg/m^3",
            "alpha": "2.6e-6 /K",
            "k": "130 W/m/K",
        },
        "thickness": "30 um",
        "parameters": {"L": 750, "angle": "2 deg"},
        "nodes": {
            "a": [0, 0],
            "apex": ["L*cos(angle)", "L*sin(angle)"],
            "b": ["2*L*cos(angle)", 0],
        },
        "anchors": ["a", "b"],
        "beams": [{"from": "a", "to": "apex", **beam}, {"from": "apex", "to": "b", **beam}],
    }


def designs() -> list[tuple[str, Netlist, str]]:
    """(label, netlist, output node) of the compared designs."""
    return [
        ("chevron pair (sec. 5)", load_netlist(chevron_pair()), "apex"),
        ("chevron, table 7.3", load_netlist(chevron()), "apex"),
        ("chevron x3, table 7.3", load_netlist(chevron(ChevronSpec(beams=3))), "apex"),
        ("bimorph, table 7.3", load_netlist(bimorph()), "tip"),
        (
            "bimorph, 10 mW laser",
            load_netlist(bimorph(BimorphSpec(laser=Laser(power="10 mW")))),
            "tip",
        ),
    ]


@dataclass(frozen=True)
class Row:
    """Frame and plane-stress results of one design (SI units, seconds)."""

    design: str
    triangles: int
    frame_s: float
    plane_s: float
    frame_deflection: float
    plane_deflection: float
    frame_blocked: float
    plane_blocked: float
    frame_f1: float
    plane_f1: float


def compare(label: str, netlist: Netlist, node: str, elements: int) -> Row:
    """Solve one design with both models (static, blocked force, first mode)."""
    y = (0.0, 1.0)

    def frame() -> tuple[float, float, float]:
        free = solve(netlist).along(node, y)
        blocked = forces(netlist, node, y).blocked_force
        return free, blocked, float(modes(netlist, 1).frequencies[0])

    def plane() -> tuple[float, float, float, int]:
        static = plane_stress(netlist, elements=elements)
        force = plane_stress_force(netlist, node, y, elements=elements)
        mode = plane_stress_modes(netlist, 1, elements=elements)
        f1 = float(mode.frequencies[0])
        return static.displacements[node][1], force.blocked_force, f1, static.elements

    t_frame, (fd, fb, ff) = timed(frame, repeat=5)
    t_plane, (pd, pb, pf, tri) = timed(plane)
    return Row(label, tri, t_frame, t_plane, fd, pd, fb, pb, ff, pf)


def rows(elements: int = 20000) -> list[Row]:
    """The frame / plane-stress comparison of every design."""
    return [compare(label, n, node, elements) for label, n, node in designs()]


def reference_speed(elements: int) -> tuple[float, int, int, float, float, float]:
    """Seconds of one static plane-stress solve of the chevron pair, triangles, DOFs, its
    apex deflection (m) and blocked force (N), and the seconds of the blocked-force solve."""
    netlist = load_netlist(chevron_pair())
    seconds, result = timed(lambda: plane_stress(netlist, elements=elements))
    t_force, force = timed(lambda: plane_stress_force(netlist, "apex", elements=elements))
    return (
        seconds,
        result.elements,
        result.dofs,
        result.displacements["apex"][1],
        force.blocked_force,
        t_force,
    )


def _pct(a: float, b: float) -> str:
    return f"{(b / a - 1) * 100:+7.2f}%"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5000 elements instead of 20 000")
    args = parser.parse_args()
    elements = 5000 if args.quick else 20000

    theta, rise, L, w, t = np.radians(2.0), 100.0, 750 * UM, 6 * UM, 30 * UM
    s, c = np.sin(theta), np.cos(theta)
    closed = 2.6e-6 * rise * L * s / (s**2 + (w / L) ** 2 * c**2)
    closed_force = 2 * 169e9 * t * w * 2.6e-6 * rise * s
    sec, tri, dofs, defl, blocked, t_force = reference_speed(elements)
    print(f"plane-stress reference, chevron pair of sec. 5, target {elements} elements")
    print(
        f"{'triangles':>10} {'DOFs':>8} {'solve [s]':>10} {'force [s]':>10} "
        f"{'deflection [um]':>16} {'vs closed':>9} {'blocked [uN]':>13} {'vs closed':>9}"
    )
    print(
        f"{tri:10d} {dofs:8d} {sec:10.2f} {t_force:10.2f} {defl / UM:16.4f} "
        f"{_pct(closed, defl):>9} {blocked * 1e6:13.1f} {_pct(closed_force, blocked):>9}"
    )
    print(f"closed form: {closed / UM:.4f} um, {closed_force * 1e6:.1f} uN; target: 30 s or less")
    print()
    print(
        f"frame model against plane stress ({elements} elements; static + blocked force + "
        "first mode each)"
    )
    print(
        f"{'design':24} {'tri':>6} {'frame [s]':>9} {'plane [s]':>9} {'ratio':>7} "
        f"{'defl frame/plane [um]':>22} {'diff':>8} {'blocked [uN]':>17} {'diff':>8} "
        f"{'f1 [kHz]':>15} {'diff':>8}"
    )
    for r in rows(elements):
        print(
            f"{r.design:24} {r.triangles:6d} {r.frame_s:9.4f} {r.plane_s:9.2f} "
            f"{r.plane_s / r.frame_s:6.0f}x "
            f"{r.frame_deflection / UM:10.4f} /{r.plane_deflection / UM:10.4f} "
            f"{_pct(r.frame_deflection, r.plane_deflection):>8} "
            f"{r.frame_blocked * 1e6:8.2f}/{r.plane_blocked * 1e6:8.2f} "
            f"{_pct(r.frame_blocked, r.plane_blocked):>8} "
            f"{r.frame_f1 / 1e3:7.2f}/{r.plane_f1 / 1e3:7.2f} "
            f"{_pct(r.frame_f1, r.plane_f1):>8}"
        )
    print("diff: plane stress relative to the frame model")


if __name__ == "__main__":
    main()
