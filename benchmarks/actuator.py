"""Benchmark of the thermal actuator frame model (issue 10, section 6).

Prints one table; every row times premo and a baseline in the same run ("ratio" = premo time
/ baseline time):

* a 200-point chevron geometry sweep (initial angle; one and four beam pairs), target 5 s:
  premo's sweep (the parsed document re-evaluated per point, sparse LU, ARPACK buckling
  factor) against the same physics with dense linear algebra (``numpy.linalg.solve`` and a
  full ``scipy.linalg.eigh`` for the buckling factor) on the same assembled matrices (timed
  on 20 of the points, times 10: the dense eigenproblems take minutes on a loaded machine);
* the modal analysis of a 500-element serpentine leg (6 modes), target 1 s: shift-invert
  Lanczos against the full dense generalized eigenproblem;
* a static solve and the blocked/heating/cooling forces of the table 7.3 bimorph.

:func:`add_row` appends a row to the table; :func:`plane_stress_rows` adds the plane-stress
reference (``benchmarks/actuator_planestress.py``, helper "fem") when ``--plane-stress`` is
given. Runs with one BLAS thread. Run: ``python benchmarks/actuator.py [--plane-stress]``
(about 20 s without it).
"""

from __future__ import annotations

import os

# one BLAS thread for premo and the baselines alike: on a shared machine threaded BLAS
# slows small dense problems down by orders of magnitude (set before numpy loads)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla

from premo.actuator import frame, load_netlist
from premo.actuator.forces import forces
from premo.actuator.generators import ChevronSpec, bimorph, chevron, serpentine
from premo.actuator.modes import modes
from premo.actuator.statics import FrameModel
from premo.actuator.sweep import sweep


@dataclass(frozen=True)
class Row:
    """One line of the table: seconds of premo and of its baseline, and the target."""

    task: str
    premo_s: float
    baseline_s: float | None
    baseline: str
    target_s: float | None = None
    note: str = ""


ROWS: list[Row] = []


def add_row(row: Row) -> None:
    """Append a row to the table (other benchmark scripts may add theirs)."""
    ROWS.append(row)


def timed(fn: Callable[[], Any], repeat: int = 1) -> tuple[float, Any]:
    """Best wall time of ``repeat`` calls, and the last value."""
    best, value = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return float(best), value


def _dense_point(netlist: Any) -> float:
    """Apex deflection and buckling factor of one netlist, dense linear algebra."""
    model = FrameModel(netlist)
    k = model.k_free.toarray()
    f = (model.applied + model.thermal)[model.free]
    u = np.zeros(3 * len(model.mesh.points))
    u[model.free] = np.linalg.solve(k, f)
    axial = model.axial(u)
    kg = frame.geometric_stiffness(model.mesh, axial)[model.free][:, model.free].toarray()
    sla.eigh(-kg, k, eigvals_only=True)
    i = model.mesh.node_index["apex"]
    return float(u[3 * i + 1])


def chevron_sweeps() -> None:
    angles = np.linspace(0.2, 3.0, 200)
    for beams in (1, 4):
        net = load_netlist(chevron(ChevronSpec(beams=beams)))

        def fast(net: Any = net) -> Any:
            return sweep(net, "angle", angles, ["uy:apex"])

        def dense(net: Any = net) -> list[float]:
            # every tenth angle: the baseline's time is scaled by 10
            return [_dense_point(net.with_parameters({"angle": a})) for a in angles[::10]]

        t_premo, res = timed(fast)
        t_some, base = timed(dense)
        t_base = 10.0 * t_some
        assert np.allclose(res.table[0][::10], base, rtol=1e-9)
        best = angles[int(np.argmax(res.table[0]))]
        add_row(
            Row(
                f"chevron sweep, 200 angles, {beams} pair{'s' if beams > 1 else ''}",
                t_premo,
                t_base,
                "dense solve + eigh, 20 of the 200 points timed, x10",
                5.0,
                f"peak at {best:.2f} deg",
            )
        )


def serpentine_modes() -> None:
    net = load_netlist(serpentine())
    model = FrameModel(net)
    t_premo, found = timed(lambda: modes(FrameModel(net), 6), repeat=3)
    mass = frame.mass_matrix(model.mesh, net.material.density)[model.free][:, model.free]

    def dense() -> np.ndarray:
        scale = np.ones(3 * len(model.mesh.points))
        scale[2::3] = 1.0 / np.mean(model.mesh.lengths)
        d = np.diag(scale[model.free])
        lam = sla.eigh(d @ model.k_free.toarray() @ d, d @ mass.toarray() @ d, eigvals_only=True)
        return np.sqrt(lam[:6]) / (2 * np.pi)

    t_base, ref = timed(dense)
    err = float(np.max(np.abs(found.frequencies / ref - 1)))
    add_row(
        Row(
            f"serpentine leg modes, {len(model.mesh.elements)} elements, 6 modes",
            t_premo,
            t_base,
            "dense generalized eigh",
            1.0,
            f"f1 {found.frequencies[0]:.0f} Hz, f2 {found.frequencies[1]:.0f} Hz; "
            f"max rel. diff {err:.1e}",
        )
    )


def bimorph_rows() -> None:
    net = load_netlist(bimorph())
    t_solve, res = timed(lambda: FrameModel(net).static(), repeat=5)
    add_row(
        Row(
            "bimorph (table 7.3) static solve",
            t_solve,
            None,
            "",
            note=f"tip uy {res.displacement('tip')[1] * 1e6:.3f} um",
        )
    )
    t_force, f = timed(lambda: forces(net, "tip", second_order=True), repeat=5)
    add_row(
        Row(
            "bimorph forces (second order)",
            t_force,
            None,
            "",
            note=f"heating {f.heating_force * 1e6:.2f} uN, cooling {f.cooling_force * 1e6:.2f} uN",
        )
    )


def plane_stress_rows(elements: int = 20000) -> None:
    """The frame model against the plane-stress reference on the same designs (helper
    "fem"'s benchmark module), one row per design."""
    import actuator_planestress as ps

    for r in ps.rows(elements):
        add_row(
            Row(
                f"plane stress vs frame: {r.design}",
                r.frame_s,
                r.plane_s,
                f"plane stress, {r.triangles} triangles",
                note=f"deflection frame/plane {r.frame_deflection / r.plane_deflection:.3f}",
            )
        )


def print_table() -> None:
    head = f"| {'task':<52} | {'premo':>9} | {'baseline':>9} | {'ratio':>7} | {'target':>7} |"
    print(head)
    print("|" + "|".join("-" * (len(c) + 0) for c in head.split("|")[1:-1]) + "|")
    for r in ROWS:
        base = f"{r.baseline_s:.3f} s" if r.baseline_s is not None else ""
        ratio = f"{r.premo_s / r.baseline_s:.3f}" if r.baseline_s else ""
        target = f"{r.target_s:g} s" if r.target_s is not None else ""
        print(f"| {r.task:<52} | {r.premo_s:>7.3f} s | {base:>9} | {ratio:>7} | {target:>7} |")
    print()
    for r in ROWS:
        extra = f" (baseline: {r.baseline})" if r.baseline else ""
        if r.note or extra:
            print(f"- {r.task}: {r.note}{extra}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--plane-stress", action="store_true", help="add the plane-stress comparison rows"
    )
    args = parser.parse_args()
    load_netlist(chevron())  # pint's registry, once, outside the timings
    chevron_sweeps()
    serpentine_modes()
    bimorph_rows()
    if args.plane_stress:
        plane_stress_rows()
    print_table()


if __name__ == "__main__":
    main()
