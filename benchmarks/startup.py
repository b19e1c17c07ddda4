"""Start-up cost (issue 13): ``import premo``, the help, and the README's main job
(``premo analyze --mc 2000``) with a warm kernel cache and on the first-ever run.

Every row is a fresh interpreter started by ``subprocess``: its wall time (best of the
repeats) and its CPU time (user + system, from the children's resource usage; on a shared
machine it moves less than the wall time), with the ratio to a bare ``python -c pass``
measured in the same run. The first-ever run is ``premo analyze`` with an empty numba cache
(``NUMBA_CACHE_DIR`` a new temporary folder), compilation of every kernel it uses included;
the warm runs then read the cache it wrote. The user's own cache is neither read nor written.

Run: ``python benchmarks/startup.py [--repeat 5] [--cold 2] [--readme]`` (about a minute
or two, mostly the cold runs; ``--readme`` rewrites the block ``startup`` in README.md and
docs/guide-install.md).
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
#: the README's main job
MAIN_JOB = ("analyze", "--mc", "2000")


@dataclass
class Row:
    """One measured step: best wall and CPU seconds over its runs, and its target."""

    name: str
    wall: float
    cpu: float
    target: float | None

    def met(self) -> str:
        # read on the CPU time: on a shared machine the wall time includes waiting for a
        # core, and a (mostly single-threaded) run alone on an idle core takes its CPU time
        return "" if self.target is None else ("yes" if self.cpu <= self.target else "no")


def run_once(argv: Sequence[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one child process running ``argv`` (it must succeed)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = perf_counter()
    done = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed:\n{done.stderr.decode()[-2000:]}")
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return wall, cpu


def best(argv: Sequence[str], env: dict[str, str], repeat: int) -> tuple[float, float]:
    """The fastest wall time and the least CPU time of ``repeat`` runs."""
    runs = [run_once(argv, env) for _ in range(repeat)]
    return min(w for w, _ in runs), min(c for _, c in runs)


def premo_argv(*words: str) -> list[str]:
    # ``python -m premo`` is the ``premo`` script's entry point (premo.cli.main:main)
    return [PY, "-m", "premo", *words]


def measure(repeat: int, cold: int) -> tuple[list[Row], float, dict[str, float]]:
    """Every row, the bare interpreter's start (the baseline) and the cache's figures."""
    from premo.cli.main import COMMANDS

    env = dict(os.environ)
    rows: list[Row] = []
    base, base_cpu = best([PY, "-c", "pass"], env, repeat)
    rows.append(Row("python -c pass (baseline)", base, base_cpu, None))
    imports: list[tuple[str, float | None]] = [
        ("premo", 0.5),
        ("numpy", None),  # context: what the commands need first
        ("premo.interval", None),  # context: numba and the interval core
    ]
    for module, target in imports:
        rows.append(
            Row(f"import {module}", *best([PY, "-c", f"import {module}"], env, repeat), target)
        )
    rows.append(Row("premo --help", *best(premo_argv("--help"), env, repeat), 0.5))
    helps = {c: best(premo_argv(c, "--help"), env, repeat) for c in COMMANDS}
    slowest = max(helps, key=lambda c: helps[c][0])
    rows.append(Row(f"premo COMMAND --help (slowest: {slowest})", *helps[slowest], 0.5))
    cache = Path(tempfile.mkdtemp(prefix="premo-startup-"))
    try:
        colds = []
        for i in range(cold):
            if i:  # each first-ever run starts from an empty cache
                shutil.rmtree(cache)
                cache.mkdir()
            colds.append(run_once(premo_argv(*MAIN_JOB), {**env, "NUMBA_CACHE_DIR": str(cache)}))
        job = "premo " + " ".join(MAIN_JOB)
        rows.append(
            Row(
                f"{job}, first run (empty cache)",
                min(w for w, _ in colds),
                min(c for _, c in colds),
                30.0,
            )
        )
        warm = best(premo_argv(*MAIN_JOB), {**env, "NUMBA_CACHE_DIR": str(cache)}, repeat)
        rows.append(Row(f"{job}, warm cache", *warm, 2.0))
        files = [p for p in cache.rglob("*") if p.is_file()]
        stats = {
            "signatures": float(sum(p.suffix == ".nbc" for p in files)),
            "functions": float(sum(p.suffix == ".nbi" for p in files)),
            "megabytes": sum(p.stat().st_size for p in files) / 1e6,
        }
    finally:
        shutil.rmtree(cache, ignore_errors=True)
    return rows, base, stats


def machine() -> str:
    """The machine, the versions and the load while measuring (a shared machine's timings
    move with it)."""
    import numba
    import numpy

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (
        f"{platform.machine()} with {os.cpu_count()} cores, load average {load:.1f} (Python "
        f"{platform.python_version()}, numpy {numpy.__version__}, numba {numba.__version__})"
    )


def markdown(rows: list[Row], base: float, stats: dict[str, float], where: str) -> str:
    """The README's table and the sentences that read it."""
    sys.path.insert(0, str(ROOT / "docs"))
    import readme_blocks as rb

    lines = [
        "| step | wall [s] | CPU [s] | wall / bare python | target [s] | met (CPU) |",
        "| --- | ---: | ---: | ---: | ---: | :---: |",
    ]
    for r in rows:
        target = "" if r.target is None else f"<= {r.target:g}"
        cells = [r.name, f"{r.wall:.2f}", f"{r.cpu:.2f}", f"{r.wall / base:.1f}", target, r.met()]
        lines.append("| " + " | ".join(cells) + " |")
    text = (
        f"Measured on {where}: best of the repeats, each a fresh interpreter. A target is "
        "read on the CPU time (user and system): on a shared machine the wall time also "
        "counts the waits for a core, and a run alone on an idle core takes about its CPU "
        f"time. The first run compiled {stats['signatures']:.0f} kernel signatures of "
        f"{stats['functions']:.0f} functions, a cache of {stats['megabytes']:.1f} MB."
    )
    return "\n".join(lines) + "\n\n" + rb.wrap(text)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs per row (best taken)")
    parser.add_argument("--cold", type=int, default=2, help="first-ever runs (best taken)")
    parser.add_argument("--readme", action="store_true", help="rewrite the block 'startup'")
    args = parser.parse_args(argv)
    rows, base, stats = measure(args.repeat, args.cold)
    where = machine()
    print(where)
    print(f"{'step':58} {'wall [s]':>9} {'CPU [s]':>8} {'x python':>9} {'target':>8} met (CPU)")
    for r in rows:
        target = "" if r.target is None else f"<= {r.target:g}"
        print(f"{r.name:58} {r.wall:9.2f} {r.cpu:8.2f} {r.wall / base:9.1f} {target:>8} {r.met()}")
    print(
        f"cache after the first run: {stats['signatures']:.0f} signatures, "
        f"{stats['functions']:.0f} functions, {stats['megabytes']:.1f} MB"
    )
    if args.readme:
        sys.path.insert(0, str(ROOT / "docs"))
        import readme_blocks

        readme_blocks.write({"startup": markdown(rows, base, stats, where)})
    return 0


if __name__ == "__main__":
    sys.exit(main())
