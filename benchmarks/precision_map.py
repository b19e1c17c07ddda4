"""Precision map of the Puma 560: guaranteed position-error bounds on a grid of configurations.

The issue's target is 10,000 configurations in at most 20 s on 2 cores. The table times
:func:`premo.analysis.grid.precision_map` on a theta2 x theta3 grid (the thesis's Puma,
examples/puma560.yaml) in one process and on a local Dask cluster, and, in the same
process, two baselines: the nominal float forward kinematics of the same configurations
(what an un-guaranteed map costs) and the bounds called once per configuration (a user's
loop; measured on a subset and scaled). "ratio" is each row's time over the batched
one-process map.

Run: ``python benchmarks/precision_map.py [--n 100] [--workers 2] [--loop 50]``
(``--workers 0`` skips the Dask row).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import premo
from premo.analysis.bounds import bounds
from premo.analysis.grid import GridAxis, grid_configs, precision_map

PUMA = Path(__file__).resolve().parents[1] / "examples" / "puma560.yaml"
TARGET_S = 20.0


def _timed(fn: object) -> float:
    t0 = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--n", type=int, default=100, help="grid points per joint (n x n)")
    parser.add_argument("--workers", type=int, default=2, help="Dask workers (0: skip)")
    parser.add_argument("--loop", type=int, default=50, help="configurations of the loop row")
    args = parser.parse_args()
    chain = premo.load_model(PUMA)
    axes = [
        GridAxis("theta2", -np.pi / 2, np.pi / 2, args.n),
        GridAxis("theta3", 0.0, np.pi, args.n),
    ]
    configs = grid_configs(chain, axes)
    total = len(configs)
    precision_map(chain, [GridAxis("theta2", 0.0, 1.0, 10)])  # warm-up (imports, caches)
    rows: list[tuple[str, float]] = []
    base = _timed(lambda: precision_map(chain, axes))
    rows.append(("precision map, batched, 1 process", base))
    if args.workers > 0:
        from premo.design.distributed import map_distributed

        def mapper(func: object, items: list[np.ndarray]) -> list[object]:
            return map_distributed(func, items, workers=args.workers)

        rows.append(
            (
                f"precision map, Dask, {args.workers} workers (incl. cluster start)",
                _timed(lambda: precision_map(chain, axes, mapper=mapper)),
            )
        )
    rows.append(("nominal float forward kinematics", _timed(lambda: chain.forward(configs))))
    sub = configs[:: max(1, total // args.loop)][: args.loop]
    loop = _timed(lambda: [bounds(chain, c[None]) for c in sub]) * total / len(sub)
    rows.append((f"bounds one call per configuration (scaled from {len(sub)})", loop))

    from rich.console import Console
    from rich.table import Table

    table = Table(
        title=f"Puma 560 precision map, {total:,} configurations (theta2 x theta3), method auto",
        caption=f"target: {total:,} configurations in <= {TARGET_S:g} s on 2 cores; "
        f"batched one-process map: {base:.2f} s "
        f"({'meets' if base <= TARGET_S else 'misses'} it)",
    )
    for col in ("run", "seconds", "configurations/s", "ratio"):
        table.add_column(col, justify="left" if col == "run" else "right")
    for label, seconds in rows:
        table.add_row(label, f"{seconds:.3f}", f"{total / seconds:,.0f}", f"{seconds / base:.3g}")
    Console(width=120).print(table)


if __name__ == "__main__":
    main()
