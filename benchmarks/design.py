"""Benchmark: set inversion of the thesis's two-link arm (section 6.3.1, table 6.1).

Target (1.4 +/- 0.01, 1.2 +/- 0.01), links 1 +/- 0.001 (nuisance intervals), search box
theta1 in [0, pi/2], theta2 in [-pi/2, pi/2]. For eps = pi/1800, pi/3600, pi/36000 and the
modes plain | centered | contract, prints evaluated boxes, inner / boundary counts, inner
area, seconds, microseconds per box and boxes per second, with ratios against premo's plain
mode (same process) and against codac's ``sivia`` and ``SepInverse``, run live in a
subprocess (importing codac switches the whole process to upward rounding; it is the
optional ``bench`` extra, ``pip install -e ".[bench]"``), their nodes counted by a
traversal of the returned tree. Without codac, the record of its last live run
(``codac_design.json``, written by ``--readme``) is shown, else the figures measured for
issue 5, each marked as such. Also prints the peak memory of the pi/36000 pavings.

    .venv/bin/python benchmarks/design.py [--quick] [--markdown FILE] [--json] [--readme]

``--readme`` rewrites the README's blocks ``paving``, ``paving-notes`` (which quotes the
table's times) and ``design-models``, and the codac record; the counts and areas of the
first two are also checked by ``tests/test_readme_figures.py`` (against the record, as
codac is optional), their times not.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from premo.design import pave
from premo.interval import Interval

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from two_link_arm import planar_two_link  # an example, not part of premo

EPS = {"pi/1800": np.pi / 1800, "pi/3600": np.pi / 3600, "pi/36000": np.pi / 36000}
X0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
TARGET = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
LINK = Interval(0.999, 1.001)

# codac 4 measured for issue 5 (C++ sivia / pave with SepInverse): the last resort when
# neither a live run nor its record is at hand
CODAC_ISSUE5: dict[tuple[str, str], dict[str, float]] = {
    ("pi/1800", "sivia"): {"nodes": 2159, "inner_area": 5.816e-4, "seconds": 0.020},
    ("pi/1800", "SepInverse"): {"nodes": 1169, "inner_area": 7.751e-4, "seconds": 0.056},
    ("pi/36000", "sivia"): {"nodes": 480_000, "inner_area": float("nan"), "seconds": 5.45},
}
#: the last live codac run of ``--readme`` (the README's check reads it: codac is optional)
CODAC_RECORD = Path(__file__).resolve().parent / "codac_design.json"

CODAC_SCRIPT = r"""
import json, math, sys, time
import codac
from codac import *  # noqa: F403  (optional extra, in its own process)

def nodes(paving):
    # every node of the bisection tree: the root, and both children of each non-leaf
    count, stack = 0, [paving.tree()]
    while stack:
        n = stack.pop()
        count += 1
        if not n.is_leaf():
            stack += [n.left(), n.right()]
    return count

out = {"version": getattr(codac, "__version__", "?")}
l = Interval(0.999, 1.001)
x = VectorVar(2)
f = AnalyticFunction([x], vec(l * cos(x[0]) + l * cos(x[0] + x[1]),
                              l * sin(x[0]) + l * sin(x[0] + x[1])))
X0 = IntervalVector([[0, math.pi / 2], [-math.pi / 2, math.pi / 2]])
Y = IntervalVector([[1.39, 1.41], [1.19, 1.21]])
for name in sys.argv[1:]:
    eps = math.pi / float(name.split("/")[1])
    for algo in ("sivia", "SepInverse"):
        t, c = time.perf_counter(), time.process_time()
        p = sivia(X0, f, Y, eps) if algo == "sivia" else pave(X0, SepInverse(f, Y), eps)
        dt, cpu = time.perf_counter() - t, time.process_time() - c
        inner = p.boxes(PavingInOut.inner)
        out[name + " " + algo] = {
            "seconds": dt,
            "cpu": cpu,
            "nodes": nodes(p),
            "inner": len(inner),
            "inner_area": sum(b.volume() for b in inner),
        }
print(json.dumps(out))
"""


def _recorded() -> dict[str, Any] | None:
    try:
        rec = json.loads(CODAC_RECORD.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return None
    return rec if isinstance(rec, dict) else None


def codac_figures() -> dict[tuple[str, str], dict[str, float]]:
    """codac's figures by (eps, algorithm): the recorded live run, else issue 5's."""
    rec = _recorded()
    if rec is None:
        return CODAC_ISSUE5
    return {(k.split()[0], k.split()[1]): v for k, v in rec.items() if " " in k and "nodes" in v}


# the name the README generator (docs/figures_design.py) reads
CODAC_PUBLISHED = codac_figures()


def _record_note(rec: dict[str, Any]) -> str:
    return (
        f"codac {rec.get('version', '?')} (`SepInverse`, `sivia`) run live in a subprocess "
        "by this benchmark (nodes counted by a traversal of the returned tree; the README's "
        "check reads that run's record, `benchmarks/codac_design.json`)"
    )


def run_premo(eps_name: str, mode: str, repeat: int = 3) -> dict[str, Any]:
    """Pavings of the two-link case: the best wall time of ``repeat`` runs of the paving."""
    prob = planar_two_link(LINK, LINK)
    seconds = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        p = pave(
            prob.inclusion,
            X0,
            TARGET,
            EPS[eps_name],
            mode=mode,  # type: ignore[arg-type]
            contractor=prob.separate,
            centered=prob.centered,
        )
        seconds = min(seconds, time.perf_counter() - t)
    big = p.largest_inner_box()
    return {
        "eps": eps_name,
        "mode": mode,
        "boxes": p.evaluated,
        "inner": p.n_inner,
        "boundary": p.n_boundary,
        "inner_area": p.inner_volume,
        "boundary_area": p.boundary_volume,
        "seconds": seconds,
        "us_per_box": 1e6 * seconds / p.evaluated,
        "largest_inner_box": None if big is None else (big.hi - big.lo).tolist(),
    }


def run_codac(eps_names: list[str], live: bool = False) -> tuple[dict[str, Any], str]:
    """codac's figures and where they come from.

    With ``live``, codac runs in a subprocess (importing it switches a process to upward
    rounding) if it is installed; otherwise, and when that fails, the record of the last
    live run (``--readme`` writes it), else the figures measured for issue 5.
    """
    if live and importlib.util.find_spec("codac") is not None:
        try:
            done = subprocess.run(
                [sys.executable, "-c", CODAC_SCRIPT, *eps_names],
                capture_output=True,
                text=True,
                timeout=1200,
                check=True,
            )
            rec = json.loads(done.stdout.strip().splitlines()[-1])
            return rec, _record_note(rec)
        except (subprocess.SubprocessError, json.JSONDecodeError, IndexError) as exc:
            print(f"codac failed ({exc}); its recorded figures are shown", file=sys.stderr)
    rec = _recorded()
    if rec is not None:
        return rec, _record_note(rec)
    pub = {f"{e} {a}": v for (e, a), v in CODAC_ISSUE5.items()}
    return pub, "codac not installed: figures measured for issue 5 (codac 4, C++)"


def _fmt(v: float, spec: str) -> str:
    return "-" if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, spec)


def _same(text: object) -> str:
    return str(text)


def table(
    rows: list[dict[str, Any]],
    codac: dict[str, Any],
    note: str,
    mark: Callable[[object], str] = _same,
) -> str:
    """The results as a markdown table (ratios: premo plain = 1 at the same eps).

    ``mark`` wraps each measured time (and ratio of times), so that a README check can
    tell them from the counts; a row ``{"eps", "mode", "skipped": True}`` has every cell
    marked (a check that did not run it compares only its name).
    """
    head = (
        "| eps | solver | boxes | inner | boundary | inner area | seconds | us/box "
        "| boxes/s | box-count ratio | time/box vs codac |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    )
    lines = []
    for eps_name in EPS:
        plain = next((r for r in rows if r["eps"] == eps_name and r["mode"] == "plain"), None)
        c_us = {}
        for algo in ("sivia", "SepInverse"):
            c = codac.get(f"{eps_name} {algo}", {})
            if c.get("nodes") and c.get("seconds"):
                c_us[algo] = 1e6 * c["seconds"] / c["nodes"]
        for r in (r for r in rows if r["eps"] == eps_name):
            if r.get("skipped"):
                lines.append(
                    f"| {eps_name} | premo {r['mode']} | " + " | ".join([mark("-")] * 9) + " |"
                )
                continue
            ratio = r["boxes"] / plain["boxes"] if plain else float("nan")
            # plain and centered against codac's sivia, contract against its SepInverse
            peer = "SepInverse" if r["mode"] == "contract" else "sivia"
            speed = (
                mark(f"{c_us[peer] / r['us_per_box']:.1f}x") + f" ({peer})" if peer in c_us else "-"
            )
            seconds = mark(f"{r['seconds']:.3f}")
            per_box = mark(f"{r['us_per_box']:.2f}")
            rate = mark(f"{r['boxes'] / r['seconds']:,.0f}")
            lines.append(
                f"| {eps_name} | premo {r['mode']} | {r['boxes']:,} | {r['inner']:,} "
                f"| {r['boundary']:,} | {r['inner_area']:.4e} | {seconds} | {per_box} "
                f"| {rate} | {ratio:.2f} | {speed} |"
            )
        for algo in ("sivia", "SepInverse"):
            c = codac.get(f"{eps_name} {algo}")
            if not c or "error" in c:
                continue
            nodes, sec = c.get("nodes", float("nan")), c.get("seconds", float("nan"))
            us = 1e6 * sec / nodes if nodes == nodes and nodes else float("nan")
            ratio = nodes / plain["boxes"] if plain and nodes == nodes else float("nan")
            c_rate = nodes / sec if sec else float("nan")
            n_inner = c.get("inner")
            lines.append(
                f"| {eps_name} | codac {algo} | {_fmt(nodes, ',.0f')} "
                f"| {'-' if n_inner is None else f'{n_inner:,}'} | - "
                f"| {_fmt(c.get('inner_area', float('nan')), '.4e')} "
                f"| {mark(_fmt(sec, '.3f'))} | {mark(_fmt(us, '.2f'))} "
                f"| {mark(_fmt(c_rate, ',.0f'))} | {_fmt(ratio, '.2f')} | 1.0x |"
            )
    return head + "\n".join(lines) + f"\n\n{note}.\n" + _verdict(rows, codac, mark)


def _verdict(
    rows: list[dict[str, Any]], codac: dict[str, Any], mark: Callable[[object], str] = _same
) -> str:
    """premo's contract mode against codac's SepInverse, per eps: nodes and inner area (a
    skipped row's figures marked, like its cells in the table)."""
    parts = []
    for eps_name in EPS:
        r = next((r for r in rows if r["eps"] == eps_name and r["mode"] == "contract"), None)
        c = codac.get(f"{eps_name} SepInverse")
        if r is None or not c or "nodes" not in c:
            continue
        if r.get("skipped"):
            nodes, area, gain = mark("-"), mark("-"), mark("-")
        else:
            nodes, area = f"{r['boxes']:,}", f"{r['inner_area']:.5e}"
            gain = f"{100 * (r['inner_area'] / c['inner_area'] - 1):+.3f}"
        parts.append(
            f"{eps_name}: {nodes} nodes against {c['nodes']:,}, inner area {area} against "
            f"{c['inner_area']:.5e} ({gain} %)"
        )
    if not parts:
        return ""
    return "\npremo contract against codac SepInverse: " + "; ".join(parts) + ".\n"


def peak_memory(eps_name: str = "pi/36000", mode: str = "contract") -> float:
    """Peak traced memory (MiB, :mod:`tracemalloc`: numpy's buffers included) of one
    paving, run apart from the timed ones (tracing slows it)."""
    import tracemalloc

    prob = planar_two_link(LINK, LINK)
    tracemalloc.start()
    try:
        pave(
            prob.inclusion,
            X0,
            TARGET,
            EPS[eps_name],
            mode=mode,  # type: ignore[arg-type]
            contractor=prob.separate,
            centered=prob.centered,
        )
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak / 2**20


def four_d_counts() -> tuple[int, int]:
    """Boxes of the paving of (theta1, theta2, l1, l2) together, the same eps on every
    unknown, at eps = pi/1800 and pi/3600 (what the thesis's box counts look like)."""
    p4 = planar_two_link(unknown_links=True)
    x4 = Interval(np.r_[X0.lo, LINK.lo, LINK.lo], np.r_[X0.hi, LINK.hi, LINK.hi])
    first, second = (
        pave(p4.inclusion, x4, TARGET, EPS[e]).evaluated for e in ("pi/1800", "pi/3600")
    )
    return first, second


def run_model_problems() -> str:
    """The design problems on model files: the Puma 560 resolution synthesis over its 27
    configurations (thesis table 6.3), the PPR tolerance allocation (6.3.2), and the
    two-link paving traced from its model file, each timed in this process."""
    import premo
    from premo.design.inverse import solve_inverse
    from premo.design.resolution import synthesize_resolution
    from premo.design.tolerances import allocate_tolerances

    examples = Path(__file__).resolve().parents[1] / "examples"
    rows = []
    puma = premo.load_model(examples / "puma560.yaml")
    t0 = time.perf_counter()
    res = synthesize_resolution(puma, 0.1, joints=["theta1", "theta2", "theta3"])
    dt = time.perf_counter() - t0
    ratio = float(np.max(res.scale / res.sampled_upper))
    worst = float(np.min(res.scale / res.sampled_upper))
    rows.append(
        f"| Puma 560 resolution, 27 configurations, 100 um | {dt:.2f} | "
        f"guaranteed / sampled bound {worst:.4f} to {ratio:.4f} |"
    )
    ppr = premo.load_model(examples / "ppr_stage.yaml")
    t0 = time.perf_counter()
    alloc = allocate_tolerances(ppr, 0.030, ["dvx", "dvy", "dq"])
    dt = time.perf_counter() - t0
    rows.append(
        f"| PPR tolerance allocation, 30 um | {dt:.2f} | sampling breaks the target "
        f"at {alloc.sampled_violation_scale:.4f} x the box |"
    )
    arm = premo.load_model(examples / "two_link_sivia.yaml")
    for mode in ("plain", "centered", "contract"):
        t0 = time.perf_counter()
        pv = solve_inverse(
            arm,
            {"theta1": (0.0, np.pi / 2), "theta2": (-np.pi / 2, np.pi / 2)},
            {"x": (1.39, 1.41), "y": (1.19, 1.21)},
            np.pi / 1800,
            mode=mode,
        )
        dt = time.perf_counter() - t0
        rows.append(
            f"| two-link paving from its model file (traced chain), {mode}, pi/1800 "
            f"| {dt:.2f} | {pv.evaluated:,} boxes, inner area {pv.inner_volume:.4e} |"
        )
    return "| model problem | seconds | result |\n|---|---:|---|\n" + "\n".join(rows) + "\n"


RSS_SCRIPT = r"""
import resource, sys
import numpy as np
sys.path.insert(0, sys.argv[3])
from two_link_arm import planar_two_link
from premo.design import pave
from premo.interval import Interval

def run(eps):
    prob = planar_two_link(Interval(0.999, 1.001), Interval(0.999, 1.001))
    x0 = Interval(np.array([0.0, -np.pi / 2]), np.array([np.pi / 2, np.pi / 2]))
    y = Interval(np.array([1.39, 1.19]), np.array([1.41, 1.21]))
    pave(prob.inclusion, x0, y, eps, mode=sys.argv[1], contractor=prob.separate,
         centered=prob.centered)

run(np.pi / 90)  # imports and compiled kernels loaded
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
run(np.pi / float(sys.argv[2]))
print(before, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak_rss(eps_name: str = "pi/36000", mode: str = "contract") -> tuple[float, float]:
    """Peak resident memory (MiB) of a fresh process after a small warm-up paving and after
    the paving at ``eps_name`` (``ru_maxrss``: what numba's own allocations use too)."""
    examples = str(Path(__file__).resolve().parents[1] / "examples")
    denominator = eps_name.split("/")[1]
    done = subprocess.run(
        [sys.executable, "-c", RSS_SCRIPT, mode, denominator, examples],
        capture_output=True,
        text=True,
        timeout=1200,
        check=True,
    )
    before, after = (float(v) / 1024 for v in done.stdout.split()[-2:])  # KiB on Linux
    return before, after


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the contractor modes at pi/36000")
    ap.add_argument("--markdown", metavar="FILE", help="also write the table to FILE")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    ap.add_argument(
        "--readme", action="store_true", help="rewrite the README's paving and model tables"
    )
    args = ap.parse_args(argv)
    rows = []
    for eps_name in EPS:
        for mode in ("plain", "centered", "contract"):
            if args.quick and eps_name == "pi/36000" and mode != "plain":
                continue
            slow = eps_name == "pi/36000" and mode != "plain"
            rows.append(run_premo(eps_name, mode, repeat=1 if slow else 3))
            print(
                f"{eps_name:>9} {mode:>9}: {rows[-1]['boxes']:>8,} boxes "
                f"{rows[-1]['seconds']:8.3f} s",
                file=sys.stderr,
            )
    codac, note = run_codac(list(EPS), live=True)
    paving, models = table(rows, codac, note), run_model_problems()
    memory = {m: peak_memory("pi/36000", m) for m in ("plain", "contract")}
    rss = {m: peak_rss("pi/36000", m) for m in ("plain", "contract")}
    mem_line = (
        "peak memory of the pi/36000 paving: tracemalloc (Python and numpy buffers) "
        + ", ".join(f"{m} {v:.1f} MiB" for m, v in memory.items())
        + "; peak RSS of a fresh process, after a warm-up paving -> after this one "
        + ", ".join(f"{m} {a:.0f} -> {b:.0f} MiB" for m, (a, b) in rss.items())
    )
    text = paving + "\n" + models + "\n" + mem_line + "\n"
    if args.json:
        out = {
            "premo": rows,
            "codac": codac,
            "codac_note": note,
            "peak_mib": memory,
            "peak_rss_mib": rss,
        }
        print(json.dumps(out, indent=2))
    else:
        print(text)
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as fh:
            fh.write(text)
    if args.readme:
        if "version" in codac:  # a live run: the record the README's check reads
            CODAC_RECORD.write_text(json.dumps(codac, indent=1) + "\n", encoding="utf-8")
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        readme_blocks.write({"paving": paving, "design-models": models})
        import readme_figures  # the notes quote the table just written

        readme_blocks.write({"paving-notes": readme_figures.paving_notes(True)})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
