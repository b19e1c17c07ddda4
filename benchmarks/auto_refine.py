"""``auto`` against the near-true hull: the tightness targets of issue 14, as a table.

For every bundled model (``examples/*.yaml``, ``premo/data/models``) and for the random
chains of ``examples/random_chains.py`` (a fixed seed), the bound of each method is compared
with the near-true hull (:func:`premo.analysis.truehull.near_hull`): per chain, the worst
ratio ``bound width / near-hull width`` over its configurations and its position
coordinates (and, in a column of its own, the orientation error's), and the time per
configuration of the bound (the chain's configurations bounded in one call, best of
``--repeat``). The targets: ``auto`` <= 1.01x on every bundled model; <= 1.05x median and
<= 1.20x worst over the random chains; 50 ms per configuration.

Run: ``python benchmarks/auto_refine.py [--count 200] [--methods auto,mean-value]
[--repeat 1]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

import premo
from premo.analysis.truehull import near_hull

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import random_chains  # noqa: E402

#: models whose configurations have no tolerance to speak of are skipped (a flat hull)
MODELS = sorted((ROOT / "examples").glob("*.yaml")) + sorted(
    (ROOT / "premo" / "data" / "models").glob("*.yaml")
)


def bundled() -> Iterator[tuple[str, premo.Chain, np.ndarray | None]]:
    """The bundled models with their own configurations."""
    for path in MODELS:
        yield path.stem, premo.load_model(path), None


def rated(
    chain: premo.Chain, configs: np.ndarray | None, methods: list[str], repeat: int
) -> list[tuple[float, float, float]]:
    """Per method: (worst position ratio, worst orientation ratio, seconds per
    configuration)."""
    hull = near_hull(chain, configs)
    out = []
    for method in methods:
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            b = chain.bounds(configs, method=method)
            best = min(best, time.perf_counter() - t0)
        r = hull.overestimation(b)
        pos = float(np.nanmax(r[:, :3])) if np.isfinite(r[:, :3]).any() else 1.0
        ori = float(np.nanmax(r[:, 3:])) if np.isfinite(r[:, 3:]).any() else 1.0
        out.append((pos, ori, best / len(b.configs)))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--methods", default="auto,mean-value")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--seed", type=int, default=random_chains.SEED)
    args = parser.parse_args()
    methods = args.methods.split(",")
    for m in methods:  # compile and warm up outside the timings
        premo.load_model(MODELS[0]).bounds(method=m)

    print(
        f"{'model':28s}" + "".join(f"{m + ' pos':>14s}{'ori':>8s}{'ms/cfg':>8s}" for m in methods)
    )
    for name, chain, configs in bundled():
        row = rated(chain, configs, methods, args.repeat)
        cells = "".join(f"{p:14.4f}{o:8.4f}{1e3 * t:8.1f}" for p, o, t in row)
        print(f"{name:28s}{cells}", flush=True)

    table = np.zeros((args.count, len(methods), 3))
    joints = np.zeros(args.count, dtype=int)
    for i, (chain, configs) in enumerate(random_chains.chains(args.count, args.seed)):
        table[i] = rated(chain, configs, methods, args.repeat)
        joints[i] = chain.n_joints
        cells = "".join(f"{p:14.4f}{o:8.4f}{1e3 * t:8.1f}" for p, o, t in table[i])
        print(f"{f'#{i} ({chain.n_joints} joints)':28s}{cells}", flush=True)
    print(f"\n{args.count} random chains (seed {args.seed}), worst ratio per chain:")
    print(
        f"{'method':12s}{'median':>9s}{'p90':>9s}{'worst':>9s}{'ori med':>9s}"
        f"{'ori worst':>10s}{'ms/cfg med':>11s}{'ms/cfg max':>11s}{'max @7j':>9s}"
    )
    for k, m in enumerate(methods):
        pos, ori, sec = table[:, k, 0], table[:, k, 1], table[:, k, 2] * 1e3
        seven = sec[joints == 7].max() if np.any(joints == 7) else np.nan
        print(
            f"{m:12s}{np.median(pos):9.4f}{np.percentile(pos, 90):9.4f}{pos.max():9.4f}"
            f"{np.median(ori):9.4f}{ori.max():10.4f}{np.median(sec):11.1f}{sec.max():11.1f}"
            f"{seven:9.1f}"
        )
    worst = np.argsort(-table[:, 0, 0])[:5]
    print(
        "worst chains for",
        methods[0],
        ":",
        ", ".join(
            f"#{i} (seed {args.seed + i}, {joints[i]} joints) {table[i, 0, 0]:.3f}" for i in worst
        ),
    )


if __name__ == "__main__":
    main()
