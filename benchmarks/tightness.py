"""Tightness of the enclosure forms against the near-true hull: natural, mean-value, taylor, auto.

Two sets of chains (issue 14, item 3):

- the thesis cases: every bundled model (``examples/*.yaml``) at its own configurations;
- ``--count`` random chains (200 by default, 20 with ``--quick``) of the fixed generator
  ``examples/random_chains.py`` (2 to 7 joints of every type, three configurations each).

For each chain the near-true hull (:func:`premo.analysis.truehull.near_hull`: reached
points, searched for the extremes) is computed once; each method's bound
(:meth:`premo.Chain.bounds`, the chain's configurations in one call) is rated by
``bound width / near-hull width``, worst over the configurations and the position
coordinates (the orientation error in its own columns). The table gives, per method and
set, the median and the worst of those per-chain ratios and the time per configuration
(median over the chains of the best of ``--repeat`` calls, after one untimed call that
compiles the kernels). Ratios are measured in this process against the same hulls, so they
do not depend on the machine's load; the times do (compare them within a table).

Run: ``python benchmarks/tightness.py [--quick] [--count N] [--methods natural,taylor]
[--repeat 3]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

import premo
from premo.analysis.truehull import near_hull

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import random_chains  # noqa: E402

METHODS = ("natural", "mean-value", "taylor", "auto")
#: one chain's rating per method: (position ratio, orientation ratio, seconds per config)
Rating = tuple[float, float, float]


def thesis_cases() -> Iterator[tuple[str, premo.Chain, np.ndarray | None]]:
    """The bundled models that the analysis loads, at their own configurations."""
    for path in sorted((ROOT / "examples").glob("*.yaml")):
        try:
            chain = premo.load_model(path)
        except premo.errors.PremoError:
            continue  # not a chain model (an actuator, a task)
        yield path.stem, chain, None


def random_cases(count: int) -> Iterator[tuple[str, premo.Chain, np.ndarray | None]]:
    """``count`` chains of the fixed generator."""
    for i, (chain, configs) in enumerate(random_chains.chains(count)):
        yield f"random {i}", chain, configs


def _worst(r: np.ndarray) -> float:
    """The worst finite ratio (1 where every hull is flat: nothing to overestimate)."""
    finite = r[np.isfinite(r)]
    return float(finite.max()) if finite.size else 1.0


def rate(
    chain: premo.Chain, configs: np.ndarray | None, methods: Sequence[str], repeat: int
) -> list[Rating]:
    """Per method: worst position ratio, worst orientation ratio, seconds per configuration."""
    hull = near_hull(chain, configs)
    n = len(hull.configs)
    out = []
    for method in methods:
        chain.bounds(configs, method=method)  # compiles what it needs, untimed
        best = np.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            b = chain.bounds(configs, method=method)
            best = min(best, time.perf_counter() - t0)
        r = hull.overestimation(b)
        out.append((_worst(r[:, :3]), _worst(r[:, 3:]), best / n))
    return out


def table(title: str, methods: Sequence[str], ratings: list[list[Rating]]) -> None:
    """Print median and worst per method over the chains of one set."""
    a = np.array(ratings)  # (chains, methods, 3)
    print(f"\n{title} ({a.shape[0]} chains): bound width / near-true hull width")
    head = f"{'method':<12}{'pos median':>12}{'pos worst':>11}{'ori median':>12}{'ori worst':>11}"
    print(head + f"{'ms/config':>11}")
    for k, m in enumerate(methods):
        pos, ori, sec = a[:, k, 0], a[:, k, 1], a[:, k, 2]
        print(
            f"{m:<12}{np.median(pos):>12.4f}{pos.max():>11.4f}{np.median(ori):>12.4f}"
            f"{ori.max():>11.4f}{1e3 * np.median(sec):>11.2f}"
        )


def worst_cases(names: list[str], methods: Sequence[str], ratings: list[list[Rating]]) -> None:
    """The chain where each method is worst (position)."""
    a = np.array(ratings)
    for k, m in enumerate(methods):
        i = int(np.argmax(a[:, k, 0]))
        print(f"  {m}: worst on {names[i]} ({a[i, k, 0]:.4f}x)")


def main(argv: Sequence[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="20 random chains, one repeat")
    ap.add_argument("--count", type=int, default=None, help="random chains (default 200)")
    ap.add_argument("--methods", default=",".join(METHODS), help="comma-separated methods")
    ap.add_argument("--repeat", type=int, default=None, help="timed calls per method (best)")
    args = ap.parse_args(argv)
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    count = args.count if args.count is not None else (20 if args.quick else 200)
    repeat = args.repeat if args.repeat is not None else (1 if args.quick else 3)
    for title, cases in (
        ("thesis cases (bundled models)", thesis_cases()),
        (f"random chains (seed {random_chains.SEED})", random_cases(count)),
    ):
        names, ratings = [], []
        for name, chain, configs in cases:
            names.append(name)
            ratings.append(rate(chain, configs, methods, repeat))
        table(title, methods, ratings)
        worst_cases(names, methods, ratings)


if __name__ == "__main__":
    main()
