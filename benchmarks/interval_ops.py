"""Throughput of premo's interval operations against plain numpy floats and Arb / mpmath.

Prints one table: for batch sizes 1, 1e3 and 1e6, the throughput (operations per second:
intervals, or matrix products, per second) of interval ``add sub mul sqr div sin cos exp``
and batched 3x3 / 4x4 ``matmul`` in both rounding modes, next to the plain float64 numpy
operation of the same shape (the ratio is the interval overhead) and the target of issue 13
for that ratio (at 1e6 entries) or latency (one 0-d operation), and next to per-element
reference libraries (python-flint ``arb``, mpmath ``iv``) as the scalar baseline. Every
kernel runs on one thread. A second table compares ``np.nextafter`` with the one-ulp steps
of :mod:`premo.interval.rounding`.

Every time is the best of several repeats, measured in this process, baseline and candidate
interleaved, as CPU time of the process with numba's threads set to one: single-thread
figures, which other processes on a shared machine inflate far less than wall time
(``--wall`` measures wall time and leaves numba's thread count alone). Usage::

    python benchmarks/interval_ops.py [--quick] [--readme]

``--readme`` rewrites the README's block ``interval-ops`` with both tables.
"""

from __future__ import annotations

import argparse
import functools
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import premo.interval as iv
from premo.interval import Interval
from premo.interval import rounding as rnd

try:
    import flint
except ImportError:  # pragma: no cover - optional baseline
    flint = None  # type: ignore[assignment]
try:
    from mpmath import iv as mpiv
except ImportError:  # pragma: no cover - optional baseline
    mpiv = None

try:
    from premo.interval.linalg import matmul as imatmul
except ImportError:  # written in parallel; the rows say n/a until it lands
    imatmul = None  # type: ignore[assignment]


#: the clock of :func:`best_time` (``--wall`` switches it to wall time)
CLOCK: dict[str, Callable[[], float]] = {"now": time.process_time}


def best_time(f: Callable[[], Any], budget: float = 0.25, repeats: int = 5) -> float:
    """Best time of one call of ``f`` (seconds), over ``repeats`` batches of calls."""
    now = CLOCK["now"]
    f()
    t0 = now()
    f()
    one = max(now() - t0, 1e-7)
    number = max(1, int(budget / repeats / one))
    best = float("inf")
    for _ in range(repeats):
        t0 = now()
        for _ in range(number):
            f()
        best = min(best, (now() - t0) / number)
    return best


def make_data(n: int, rng: np.random.Generator) -> dict[str, Any]:
    """Random intervals; ``n = 1`` gives a single scalar interval of two floats (as
    ``Interval(1.0, 2.0)`` makes it), and float operands of numpy's scalar type."""
    shape = () if n == 1 else (n,)
    lo = np.asarray(rng.uniform(-3, 3, shape))
    hi = lo + rng.uniform(0, 0.5, shape)
    lo2 = np.asarray(rng.uniform(0.5, 3, shape))
    hi2 = lo2 + rng.uniform(0, 0.5, shape)
    if n == 1:
        x, y = Interval(float(lo), float(hi)), Interval(float(lo2), float(hi2))
        return {"x": x, "y": y, "a": np.float64(lo), "b": np.float64(lo2)}
    return {"x": Interval(lo, hi), "y": Interval(lo2, hi2), "a": lo, "b": lo2}


#: the targets of issue 13: (ratio to numpy at 1e6 entries, fast, tight; latency of one op)
TARGETS: dict[str, tuple[str, str]] = {
    "add": ("<= 3", "<= 10"),
    "sub": ("<= 3", "<= 10"),
    "mul": ("<= 3", "<= 10"),
    "sqr": ("<= 3", "<= 10"),
    "sin": ("<= 2", "<= 2"),
    "cos": ("<= 2", "<= 2"),
    "exp": ("<= 2", "<= 2"),
    "matmul 3x3": ("<= 4", "<= 4"),
    "matmul 4x4": ("<= 4", "<= 4"),
}


def target(name: str, n: int) -> str:
    """The issue's target for the row: a ratio at 1e6 entries, a latency for one op."""
    if n == 1:
        return "<= 5 us" if name.startswith("matmul") else "<= 1 us"
    if n < 1_000_000 or name not in TARGETS:
        return ""
    fast, tight = TARGETS[name]
    return fast if fast == tight else f"{fast} / {tight}"


Row = tuple[str, Callable[[], Any] | None, Callable[[], Any], int]


def ops(n: int, rng: np.random.Generator) -> list[Row]:
    """(name, interval call, float call, number of operations per call)."""
    d = make_data(n, rng)
    x, y, a, b = d["x"], d["y"], d["a"], d["b"]
    rows: list[Row] = [
        ("add", lambda: x + y, lambda: a + b, n),
        ("sub", lambda: x - y, lambda: a - b, n),
        ("mul", lambda: x * y, lambda: a * b, n),
        ("sqr", lambda: iv.sqr(x), lambda: a * a, n),
        ("div", lambda: x / y, lambda: a / b, n),
        ("sin", lambda: iv.sin(x), lambda: np.sin(a), n),
        ("cos", lambda: iv.cos(x), lambda: np.cos(a), n),
        ("exp", lambda: iv.exp(x), lambda: np.exp(a), n),
    ]
    for k in (3, 4):
        shape = (k, k) if n == 1 else (n, k, k)
        lo = rng.uniform(-1, 1, shape)
        m = Interval(lo, lo + rng.uniform(0, 0.1, shape))
        lo_b = rng.uniform(-1, 1, shape)
        mb = Interval(lo_b, lo_b + rng.uniform(0, 0.1, shape))
        f_int = functools.partial(imatmul, m, mb) if imatmul is not None else None
        rows.append((f"matmul {k}x{k}", f_int, functools.partial(np.matmul, lo, lo_b), n))
    return rows


def reference_rates(rng: np.random.Generator, n: int = 300) -> dict[str, dict[str, float]]:
    """Per-element throughput of flint.arb and mpmath.iv (ops/s), measured on n elements."""
    lo = rng.uniform(-3, 3, n)
    hi = lo + rng.uniform(0, 0.5, n)
    out: dict[str, dict[str, float]] = {}
    if flint is not None:
        flint.ctx.prec = 53
        xs = [flint.arb((lo[i] + hi[i]) / 2, (hi[i] - lo[i]) / 2) for i in range(n)]
        ys = xs[::-1]
        mats = {
            k: [flint.arb_mat(k, k, [xs[(i + j) % n] for j in range(k * k)]) for i in range(50)]
            for k in (3, 4)
        }
        fl = {
            "add": lambda: [p + q for p, q in zip(xs, ys, strict=True)],
            "mul": lambda: [p * q for p, q in zip(xs, ys, strict=True)],
            "sin": lambda: [p.sin() for p in xs],
            "cos": lambda: [p.cos() for p in xs],
            "sub": lambda: [p - q for p, q in zip(xs, ys, strict=True)],
            "sqr": lambda: [p * p for p in xs],
            "exp": lambda: [p.exp() for p in xs],
            "matmul 3x3": lambda: [m * m for m in mats[3]],
            "matmul 4x4": lambda: [m * m for m in mats[4]],
        }
        out["flint.arb"] = {
            k: (50 if k.startswith("matmul") else n) / best_time(f, 0.1, 3) for k, f in fl.items()
        }
    if mpiv is not None:
        mpiv.prec = 53
        xi = [mpiv.mpf([lo[i], hi[i]]) for i in range(n)]
        yi = xi[::-1]
        mm = {
            k: [
                mpiv.matrix([[xi[(i + j * k + c) % n] for c in range(k)] for j in range(k)])
                for i in range(10)
            ]
            for k in (3, 4)
        }
        fm = {
            "add": lambda: [p + q for p, q in zip(xi, yi, strict=True)],
            "mul": lambda: [p * q for p, q in zip(xi, yi, strict=True)],
            "sin": lambda: [mpiv.sin(p) for p in xi],
            "cos": lambda: [mpiv.cos(p) for p in xi],
            "sub": lambda: [p - q for p, q in zip(xi, yi, strict=True)],
            "sqr": lambda: [p**2 for p in xi],
            "exp": lambda: [mpiv.exp(p) for p in xi],
            "matmul 3x3": lambda: [m * m for m in mm[3]],
            "matmul 4x4": lambda: [m * m for m in mm[4]],
        }
        out["mpmath.iv"] = {
            k: (10 if k.startswith("matmul") else n) / best_time(f, 0.1, 3) for k, f in fm.items()
        }
    return out


def fmt_rate(r: float | None) -> str:
    if r is None:
        return "n/a"
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if r >= scale:
            return f"{r / scale:.3g}{unit}"
    return f"{r:.3g}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter timing budget")
    parser.add_argument("--readme", action="store_true", help="rewrite the README's tables")
    parser.add_argument("--wall", action="store_true", help="wall time, numba's threads")
    args = parser.parse_args(argv)
    if args.wall:
        CLOCK["now"] = time.perf_counter
    else:
        import numba

        numba.set_num_threads(1)
    budget = 0.05 if args.quick else 0.25
    rng = np.random.default_rng(0)
    print(f"# premo.interval throughput, {platform.machine()} {platform.processor() or ''}")
    print(f"# numpy {np.__version__}, python {platform.python_version()}")
    print(f"# {'wall time' if args.wall else 'CPU time, one thread'}")
    lines: list[str] = []

    def emit(line: str = "") -> None:
        print(line)
        lines.append(line)

    refs = reference_rates(rng)
    ref_names = list(refs)
    head = (
        f"| {'op':<10} | {'n':>7} | {'numpy':>8} | {'fast':>8} | {'ratio':>6} | {'tight':>8} | "
        f"{'ratio':>6} | {'target':>11} | {'1 op fast':>9} | "
        + " | ".join(f"{r:>9}" for r in ref_names)
        + " |"
    )
    emit(head)
    emit("|" + "|".join("-" * (len(c) + 0) for c in head.split("|")[1:-1]) + "|")
    for n in (1, 1000, 1_000_000):
        for name, f_int, f_np, count in ops(n, rng):
            t_np = best_time(f_np, budget)
            cells: dict[str, float | None] = {}
            for mode in ("fast", "tight"):
                if f_int is None:
                    cells[mode] = None
                    continue
                with iv.rounding_mode(mode):
                    cells[mode] = best_time(f_int, budget)
            t_np = min(t_np, best_time(f_np, budget))  # interleaved second baseline run
            rate_np = count / t_np

            def rate(t: float | None, count: int = count) -> str:
                return fmt_rate(None if t is None else count / t)

            def ratio(t: float | None, t_np: float = t_np) -> str:
                return "n/a" if t is None else f"{t / t_np:.1f}"

            lat = "" if n != 1 or cells["fast"] is None else f"{cells['fast'] * 1e6:.2f} us"
            ref_cells = " | ".join(
                f"{fmt_rate(refs[r].get(name)) if n == 1 else '':>9}" for r in ref_names
            )
            fast, tight = cells["fast"], cells["tight"]
            emit(
                f"| {name:<10} | {n:>7} | {fmt_rate(rate_np):>8} | {rate(fast):>8} | "
                f"{ratio(fast):>6} | {rate(tight):>8} | {ratio(tight):>6} | "
                f"{target(name, n):>11} | {lat:>9} | {ref_cells} |"
            )
    # one-ulp steps on 1e6 floats
    c = rng.standard_normal(1_000_000)
    with np.errstate(all="ignore"):
        steps = {
            "np.nextafter(c, -inf)": lambda: np.nextafter(c, -np.inf),
            "Rump c - (phi|c| + eta)": lambda: c - (rnd._PHI * np.abs(c) + rnd.ETA),
            "premo step_down (compiled, +inf guarded)": lambda: rnd.step_down(c),
        }
        base = best_time(steps["np.nextafter(c, -inf)"], budget)
        emit()
        emit(f"| {'one-ulp step down, 1e6 floats':<46} | {'ms':>7} | {'vs nextafter':>12} |")
        emit(f"|{'-' * 48}|{'-' * 9}|{'-' * 14}|")
        for label, f in steps.items():
            t = best_time(f, budget)
            emit(f"| {label:<46} | {t * 1e3:>7.2f} | {t / base:>12.2f} |")
    if args.readme:
        import sys
        from pathlib import Path

        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs"))
        import readme_blocks

        readme_blocks.write({"interval-ops": "\n".join(lines) + "\n"})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
