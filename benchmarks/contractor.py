"""Benchmark: the compiled forward-backward contractor over whole frontiers.

Four tables, every ratio measured in this one process (codac in a subprocess):

1. per box, on boxes of the two-link arm's pi/36000 frontier: ``InverseProblem.separate``
   (the paving's contractor) and ``contract`` against the numpy natural interval extension
   and the float evaluation of the same graph, wall and CPU time (the CPU time of this
   process is what a loaded shared machine still measures fairly);
2. the two-link paving in contract mode (thesis 6.3.1) against codac's ``SepInverse`` run
   live in a subprocess (the ``bench`` extra; skipped without it), per node of the
   bisection tree;
3. the traced model-file paving (``two_link_sivia.yaml``, the graph premo traces from the
   chain) against the hand-written expression of the same problem;
4. memory: the endpoint arrays of a 2-D frontier of 1e6 and 1e7 boxes, the peak of
   classifying and bisecting 1e6 of them chunk by chunk, and the peak resident memory.

    .venv/bin/python benchmarks/contractor.py [--quick] [--no-codac]
"""

from __future__ import annotations

import argparse
import importlib.util
import resource
import subprocess
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from premo.design import pave
from premo.design.chunks import classifier
from premo.design.inverse import setup_inverse
from premo.interval import Interval
from premo.kinematics.chain import load_model

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "examples"))
from two_link_arm import planar_two_link  # noqa: E402  (an example, not part of premo)

X0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
TARGET = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
LINK = Interval(0.999, 1.001)
SIVIA = ROOT / "examples" / "two_link_sivia.yaml"


def timed(fn: Callable[[], Any], repeat: int) -> tuple[float, float, Any]:
    """Best wall and CPU seconds of ``repeat`` runs after a warm-up, and the last result."""
    out = fn()
    wall = cpu = float("inf")
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        wall = min(wall, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    return wall, cpu, out


def frontier_boxes(n: int, eps: float, seed: int = 0) -> Interval:
    """``n`` boxes of side ``2 eps`` around joint angles that put the nominal arm's tool
    near the target (closed-form inverse kinematics of unit links): the boxes a deep level
    of the paving holds, undecided by the natural test."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(TARGET.lo[0] - 0.003, TARGET.hi[0] + 0.003, n)
    y = rng.uniform(TARGET.lo[1] - 0.003, TARGET.hi[1] + 0.003, n)
    t2 = np.arccos(np.clip((x * x + y * y - 2.0) / 2.0, -1.0, 1.0))
    t2 = np.where(rng.random(n) < 0.5, t2, -t2)
    t1 = np.arctan2(y, x) - np.arctan2(np.sin(t2), 1.0 + np.cos(t2))
    lo = np.stack([t1, t2], axis=1) - eps * rng.random((n, 2)) * 2
    return Interval(lo, lo + 2 * eps)


def per_box_table(n: int, repeat: int) -> list[str]:
    from premo.design.contractors import contract

    prob = planar_two_link(LINK, LINK)
    boxes = frontier_boxes(n, np.pi / 36000)
    full = prob._full(boxes)
    pts = full.mid
    cases: list[tuple[str, Callable[[], Any]]] = [
        ("float evaluation (numpy)", lambda: prob.function.evaluate_points(pts)),
        ("natural interval extension (numpy)", lambda: prob.function.evaluate(full)),
        (
            "contract (compiled: 3 passes, centered, 1 pass)",
            lambda: contract(prob.function, full, TARGET),
        ),
        (
            "separate (compiled: natural test, 1 to 5 contractions)",
            lambda: prob.separate(boxes, TARGET),
        ),
    ]
    times = [timed(fn, repeat)[:2] for _, fn in cases]
    base = times[1][1]
    rows = [f"{n} boxes of the pi/36000 frontier (2 unknowns, 2 link lengths as nuisance)", ""]
    rows += [
        "| operation | us/box wall | us/box CPU | CPU vs natural (numpy) |",
        "|---|---|---|---|",
    ]
    for (name, _), (wall, cpu) in zip(cases, times, strict=True):
        rows.append(f"| {name} | {1e6 * wall / n:.3f} | {1e6 * cpu / n:.3f} | {cpu / base:.1f}x |")
    return rows


def codac(eps_div: int) -> dict[str, float] | None:
    """codac's SepInverse paving run live (benchmarks/design.py's subprocess), or None
    without codac or where only recorded figures (no CPU time) came back."""
    if importlib.util.find_spec("codac") is None:
        return None
    from design import run_codac  # the sibling benchmark: one codac script

    rec, _ = run_codac([f"pi/{eps_div}"], live=True)
    entry = rec.get(f"pi/{eps_div} SepInverse")
    if not isinstance(entry, dict) or "cpu" not in entry:
        return None
    return {
        "nodes": entry["nodes"],
        "wall": entry["seconds"],
        "cpu": entry["cpu"],
        "inner_area": entry["inner_area"],
    }


def paving_table(eps_div: int, with_codac: bool) -> list[str]:
    prob = planar_two_link(LINK, LINK)
    eps = np.pi / eps_div

    def run() -> Any:
        return pave(prob.inclusion, X0, TARGET, eps, mode="contract", contractor=prob.separate)

    wall, cpu, p = timed(run, 1)
    rows = [f"two-link paving, contract mode, eps = pi/{eps_div}", ""]
    rows += [
        "| solver | nodes | inner area | us/node wall | us/node CPU | codac / premo (CPU) |",
        "|---|---|---|---|---|---|",
    ]
    mine = (p.evaluated, p.inner_volume, 1e6 * wall / p.evaluated, 1e6 * cpu / p.evaluated)
    other = codac(eps_div) if with_codac else None
    ratio = "" if other is None else f"{1e6 * other['cpu'] / other['nodes'] / mine[3]:.1f}x"
    rows.append(
        f"| premo separate | {mine[0]} | {mine[1]:.6e} | {mine[2]:.2f} | {mine[3]:.2f} | {ratio} |"
    )
    if other is not None:
        n = other["nodes"]
        rows.append(
            f"| codac SepInverse | {int(n)} | {other['inner_area']:.6e} | "
            f"{1e6 * other['wall'] / n:.2f} | {1e6 * other['cpu'] / n:.2f} | 1 |"
        )
    else:
        rows.append("| codac SepInverse | (not run: install the bench extra) | | | | |")
    return rows


def traced_table(eps_div: int, repeat: int) -> list[str]:
    chain = load_model(SIVIA)
    unknowns = {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)}
    s = setup_inverse(chain, unknowns, {"x": (1.39, 1.41), "y": (1.19, 1.21)})
    prob = planar_two_link(LINK, LINK)
    eps = np.pi / eps_div
    rows = [
        f"traced model file against the hand-written arm, contract mode, eps = pi/{eps_div}",
        "",
    ]
    rows += ["| graph | nodes | inner area | seconds wall | seconds CPU | vs hand-written |"]
    rows += ["|---|---|---|---|---|---|"]

    def hand() -> Any:
        return pave(prob.inclusion, X0, TARGET, eps, mode="contract", contractor=prob.separate)

    def traced() -> Any:
        box, tgt, sep = s.search_box, s.target, s.separate
        return pave(s.inclusion, box, tgt, eps, mode="contract", contractor=sep)

    base = None
    for name, fn in (("hand-written (examples/two_link_arm.py)", hand), ("traced", traced)):
        wall, cpu, p = timed(fn, repeat)
        base = wall if base is None else base
        rows.append(
            f"| {name} | {p.evaluated} | {p.inner_volume:.6e} | {wall:.4f} | {cpu:.4f} | "
            f"{wall / base:.2f}x |"
        )
    cmd = [sys.executable, "-m", "premo.cli.main", "design", "inverse", str(SIVIA), "--mode"]
    cmd += ["contract", "--unknowns", "theta1=0:1.5707963267948966,theta2=-1.5707963267948966:"]
    cmd[-1] += "1.5707963267948966"
    cmd += ["--target", "x=1.39:1.41,y=1.19:1.21", "--eps", repr(eps), "--json"]
    t = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    rows += ["", "`premo design inverse two_link_sivia.yaml --mode contract` (a fresh process,"]
    rows[-1] += f" start-up included): {time.perf_counter() - t:.2f} s, exit {done.returncode}"
    return rows


def memory_table() -> list[str]:
    rows = ["memory of a 2-D frontier (endpoints float64, lo and hi arrays (B, 2))", ""]
    rows += ["| frontier | endpoint arrays | peak of one level, chunk by chunk |", "|---|---|---|"]
    prob = planar_two_link(LINK, LINK)
    _, step = classifier(
        prob.inclusion, X0, TARGET, np.pi / 36000, "contract", prob.separate, None, None
    )
    for n in (1_000_000, 10_000_000):
        arrays = 2 * n * 2 * 8
        peak = "-"
        if n <= 1_000_000:
            boxes = frontier_boxes(n, np.pi / 36000)
            lo, hi = boxes.lo, boxes.hi
            tracemalloc.start()
            for s in range(0, n, 1 << 14):
                step(lo[s : s + (1 << 14)], hi[s : s + (1 << 14)])
            peak = f"{tracemalloc.get_traced_memory()[1] / 2**20:.1f} MiB above the frontier"
            tracemalloc.stop()
        rows.append(f"| {n:.0e} boxes | {arrays / 2**20:.0f} MiB | {peak} |")
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    rows += ["", f"peak resident memory of this process: {rss:.0f} MiB"]
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="pi/3600 paving, fewer boxes")
    ap.add_argument("--no-codac", action="store_true", help="skip the codac subprocess")
    args = ap.parse_args()
    n, eps_div = (20_000, 3600) if args.quick else (200_000, 36000)
    for table in (
        per_box_table(n, 3),
        paving_table(eps_div, not args.no_codac),
        traced_table(1800, 3),
        memory_table(),
    ):
        print("\n".join(table), end="\n\n", flush=True)


if __name__ == "__main__":
    main()
