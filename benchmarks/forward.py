"""Interval forward kinematics: evaluations per second, batched.

One call of the chain's interval pose (:meth:`premo.Chain.pose` with the interval context,
thesis eq. 4.34) evaluates K parameter sub-boxes at one configuration; one evaluation is one
sub-box. The table compares it with the point (float) pose of the same batch in the same
process, with the full bounds pipeline (:func:`premo.analysis.bounds.evaluate`, which adds
the point propagation and the orientation outputs), and with the thesis's INTLAB figure of
17.6 ms per interval evaluation (thesis section 5.3).

The interval pose on plain interval boxes is the fused compiled kernel
(:mod:`premo.kinematics.chain_kernel`); the point pose is the chain's generic numpy code.
A second table checks the targets of issue 13 against ratios measured in this run: the
3-joint chain's interval FK rate (>= 3M/s, and within 5x of the float FK on the same batch)
and the Puma ``auto`` bound per configuration (<= 1 ms).

Run: ``python benchmarks/forward.py [--sizes 1000,10000,100000] [--repeat 3] [--readme]``
(``--readme`` rewrites the README's block ``forward``).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

import premo
from premo.analysis.bounds import evaluate
from premo.interval import Interval
from premo.interval.ctx import fp, iv

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: thesis section 5.3: INTLAB, ms per interval forward-kinematics evaluation
INTLAB_MS = 17.6
CHAINS = {
    "XY-theta (3 joints, microassembly_5dof)": "microassembly_5dof.yaml",
    "Puma 560 (6 joints)": "puma560.yaml",
}


def best_of(fn: Callable[[], Any], repeat: int) -> float:
    """Fastest of ``repeat`` timed runs (after one warm-up), seconds."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def sub_boxes(chain: premo.Chain, k: int, seed: int = 0) -> tuple[Interval, np.ndarray]:
    """K random sub-boxes of the parameter box (a tenth of its width each) and their
    midpoints."""
    rng = np.random.default_rng(seed)
    width = chain.hi - chain.lo
    lo = chain.lo + 0.9 * width * rng.random((k, chain.n_parameters))
    hi = np.minimum(lo + 0.1 * width, chain.hi)
    return Interval(lo, hi), 0.5 * (lo + hi)


def _sig(x: float, digits: int = 3) -> str:
    """``x`` rounded to ``digits`` significant figures, with thousands separators."""
    return f"{float(f'{x:.{digits}g}'):,.0f}"


def markdown(rows: list[tuple[str, int, float, float, float]]) -> str:
    """The README table: (chain, K, interval, point and bounds-output rates) per row; a
    chain's name is written out on its first row only."""
    lines = [
        "| chain | K | interval FK/s | point FK/s | interval / point | bounds outputs/s "
        "| vs INTLAB |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    seen: set[str] = set()
    for label, k, rate, point, outputs in rows:
        name = label.replace("microassembly_5dof", "`microassembly_5dof`")
        name = name if label not in seen else label.split(" (")[0]
        seen.add(label)
        lines.append(
            f"| {name} | {k:,} | {_sig(rate)} | {point / 1e6:.2g} M | {point / rate:.0f}x slower "
            f"| {_sig(outputs)} | {_sig(INTLAB_MS * 1e-3 * rate, 2)}x faster |"
        )
    return "\n".join(lines) + "\n"


def auto_ms(repeat: int) -> float:
    """Milliseconds per configuration of the Puma's ``auto`` bound on its own configurations."""
    from premo.analysis.bounds import bounds

    chain = premo.load_model(EXAMPLES / "puma560.yaml")
    n = len(chain.configs_internal(None))
    return 1e3 * best_of(partial(bounds, chain, None, method="auto"), repeat) / n


def targets(rows: list[tuple[str, int, float, float, float]], ms: float) -> Any:
    """The issue's targets against this run's figures (largest batch of the 3-joint chain)."""
    from rich.table import Table

    label, k, rate, point, _ = max((r for r in rows if r[0].startswith("XY")), key=lambda r: r[1])
    table = Table(title=f"Targets (issue 13), {label.split(' (')[0]}, K = {k:,}")
    for col in ("figure", "measured", "target", "met"):
        table.add_column(col)
    checks = [
        ("interval FK / s", f"{rate:,.0f}", ">= 3,000,000", rate >= 3e6),
        ("interval / float FK time", f"{point / rate:.2f}x", "<= 5x", point / rate <= 5),
        ("Puma auto bound per configuration", f"{ms:.2f} ms", "<= 1 ms", ms <= 1.0),
    ]
    for name, got, want, ok in checks:
        table.add_row(name, got, want, "yes" if ok else "no")
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--readme", action="store_true", help="rewrite the README's table")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    rows: list[tuple[str, int, float, float, float]] = []

    from rich.console import Console
    from rich.table import Table

    table = Table(title="Interval forward kinematics, one configuration, K sub-boxes per call")
    for col in (
        "chain",
        "K",
        "interval FK/s",
        "point FK/s",
        "interval / point",
        "bounds outputs/s",
        "vs INTLAB 17.6 ms",
    ):
        table.add_column(col, justify="right" if col != "chain" else "left")
    for label, file in CHAINS.items():
        chain = premo.load_model(EXAMPLES / file)
        Q = chain.configs_internal(None)[:1]
        for k in sizes:
            boxes, mids = sub_boxes(chain, k)
            t_iv = best_of(partial(chain.pose, iv, boxes, Q), args.repeat)
            t_fp = best_of(partial(chain.pose, fp, mids, Q), args.repeat)
            t_ev = best_of(partial(evaluate, chain, boxes, Q, "natural"), args.repeat)
            rate = k / t_iv
            rows.append((label, k, rate, k / t_fp, k / t_ev))
            table.add_row(
                label,
                f"{k:,}",
                f"{rate:,.0f}",
                f"{k / t_fp:,.0f}",
                f"{t_iv / t_fp:.0f}x slower",
                f"{k / t_ev:,.0f}",
                f"{INTLAB_MS * 1e-3 * rate:,.0f}x faster",
            )
    console = Console(width=150)
    console.print(table)
    console.print(targets(rows, auto_ms(args.repeat)))
    if args.readme:
        import sys

        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        readme_blocks.write({"forward": markdown(rows)})


if __name__ == "__main__":
    main()
