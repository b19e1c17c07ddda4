"""Interval forward kinematics: evaluations per second, batched.

One call of the chain's interval pose (:meth:`premo.Chain.pose` with the interval context,
thesis eq. 4.34) evaluates K parameter sub-boxes at one configuration; one evaluation is one
sub-box. The table compares it with the point (float) pose of the same batch in the same
process, with the full bounds pipeline (:func:`premo.analysis.bounds.evaluate`, which adds
the point propagation and the orientation outputs), and with the thesis's INTLAB figure of
17.6 ms per interval evaluation (thesis section 5.3).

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
    Console(width=150).print(table)
    if args.readme:
        import sys

        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        readme_blocks.write({"forward": markdown(rows)})


if __name__ == "__main__":
    main()
