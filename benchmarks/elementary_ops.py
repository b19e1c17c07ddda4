"""Throughput of premo's compiled elementary functions and matrix product against numpy.

Prints one table: for batch sizes 1, 1e3 and 1e6, the time per entry (per matrix product
for ``matmul``) of interval ``sin cos exp log`` and batched 3x3 / 4x4 ``matmul``, next to the
float64 numpy operation of the same shape, their ratio and the target of issue 13 for that
ratio (at 1e6) or for the latency of one call (``n = 1``: one 0-d interval, one matrix
product). At 1e6 the loops run in parallel (``numba.prange``, above
:data:`premo.interval.elementary.PARALLEL_MIN` entries): the table gives the ratio on all
cores and on one thread (``numba.set_num_threads(1)``).

Bounds: the compiled kernels call glibc's scalar ``sin cos exp log`` (twice per interval:
one call per endpoint), which LLVM does not vectorise, while numpy's float ``exp`` and
``log`` are AVX-512 SIMD code (``sin`` and ``cos`` are glibc's in numpy too, for float64).

Every time is the best of several repeats, measured in this process, baseline and
candidate interleaved. Usage::

    python benchmarks/elementary_ops.py [--quick]
"""

from __future__ import annotations

import argparse
import functools
import platform
import time
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

import premo.interval as iv
from premo.interval import Interval
from premo.interval.linalg import matmul

TARGET_RATIO = {
    "sin": 2.0,
    "cos": 2.0,
    "exp": 2.0,
    "log": None,
    "matmul 3x3": 4.0,
    "matmul 4x4": 4.0,
}
TARGET_LATENCY_US = {"sin": 1.0, "cos": 1.0, "exp": 1.0, "log": 1.0, "matmul 4x4": 5.0}


def best_time(f: Callable[[], Any], budget: float = 0.3, repeats: int = 7) -> float:
    """Best time of one call of ``f`` (seconds), over ``repeats`` batches of calls."""
    f()
    t0 = time.perf_counter()
    f()
    one = max(time.perf_counter() - t0, 1e-7)
    number = max(1, int(budget / repeats / one))
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def _cases(
    n: int, rng: np.random.Generator
) -> dict[str, tuple[Callable[[], Any], Callable[[], Any]]]:
    """name -> (interval call, float call) on ``n`` entries (or ``n`` matrices)."""
    x = rng.uniform(-3.0, 3.0, max(n, 1))
    pos = rng.uniform(0.1, 10.0, max(n, 1))
    if n == 1:  # one 0-d interval: the latency of a call
        xi, pi_, xf, pf = (
            Interval(float(x[0]), float(x[0]) + 1e-3),
            Interval(1.0, 2.0),
            x[0],
            pos[0],
        )
    else:
        xi, pi_, xf, pf = Interval(x, x + 1e-3), Interval(pos, pos * 1.001), x, pos
    cases: dict[str, tuple[Callable[[], Any], Callable[[], Any]]] = {
        "sin": (lambda: iv.sin(xi), lambda: np.sin(xf)),
        "cos": (lambda: iv.cos(xi), lambda: np.cos(xf)),
        "exp": (lambda: iv.exp(xi), lambda: np.exp(xf)),
        "log": (lambda: iv.log(pi_), lambda: np.log(pf)),
    }
    for d in (3, 4):
        shape = (d, d) if n == 1 else (n, d, d)
        a, b = rng.normal(size=shape), rng.normal(size=shape)
        ai, bi = Interval(a, a + 1e-6), Interval(b, b + 1e-6)
        cases[f"matmul {d}x{d}"] = (
            functools.partial(matmul, ai, bi),
            functools.partial(np.matmul, a, b),
        )
    return cases


def _fmt_target(name: str, n: int) -> str:
    if n == 1:
        t = TARGET_LATENCY_US.get(name)
        return f"<= {t:g} us" if t else ""
    t = TARGET_RATIO.get(name) if n >= 10**6 else None
    return f"<= {t:g}x" if t else ""


def main() -> None:
    """Print the table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="1e5 instead of 1e6 entries")
    args = p.parse_args()
    big = 10**5 if args.quick else 10**6
    rng = np.random.default_rng(0)
    threads = numba.get_num_threads()
    print(f"premo elementary ops ({platform.processor() or platform.machine()}, {threads} threads)")
    head = f"{'op':<11} {'n':>8} {'premo/entry':>12} {'numpy/entry':>12} {'ratio':>7}"
    print(head + f" {'1 thread':>9} {'target':>10}")
    for n in (1, 1000, big):
        for name, (f_iv, f_np) in _cases(n, rng).items():
            t_iv, t_np = best_time(f_iv), best_time(f_np)
            one = ""
            if n >= 10**5:
                numba.set_num_threads(1)
                try:
                    one = f"{best_time(f_iv) / t_np:8.1f}x"
                finally:
                    numba.set_num_threads(threads)
            per = max(n, 1)
            print(
                f"{name:<11} {n:>8} {t_iv / per * 1e9:>10.1f}ns {t_np / per * 1e9:>10.1f}ns "
                f"{t_iv / t_np:>6.1f}x {one:>9} {_fmt_target(name, n):>10}"
            )
    print("n = 1: one call on a 0-d interval (one matrix product); ratios: premo / numpy float")


if __name__ == "__main__":
    main()
