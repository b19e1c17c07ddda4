"""No compiled kernel of premo contains a fused multiply-add, and every kernel is covered.

The error analysis of :mod:`premo.interval.rounding` assumes that every product and every
sum is rounded on its own; a fused multiply-add (one rounding for ``a * b + c``) breaks it.
numba never contracts without ``fastmath``, which :mod:`premo.interval.jit` never sets; this
test checks the generated machine code itself. ``fma_workload.py`` runs in a fresh process
with an empty numba cache (numba keeps no assembly for code loaded from its cache), compiles
every kernel of :data:`premo.interval.jit.KERNELS` by exercising the package, and returns the
assembly of every compiled signature. The test fails on a fused multiply-add mnemonic in
any of them and on a kernel the workload never compiled (name it in the workload), except
kernels inlined at numba's level (``kernel(inline=True)``), whose code is in their callers'.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import llvmlite.binding as llvm
import numba
import pytest

WORKLOAD = Path(__file__).with_name("fma_workload.py")

# x86 FMA3/FMA4 and AVX-512 (vfmadd132pd, vfnmsub231sd, vfmaddsubpd, vfmaddps...), AArch64
# (fmadd, fmsub, fnmadd, fnmsub, fmla, fmls), and any other mnemonic that names fma
_FMA = re.compile(r"^(v?fn?m(add|sub)\w*|\w*fma\w*|v?fn?ml[as]\w*)$")


def fma_instructions(asm: str) -> list[str]:
    """The instructions of an assembly listing whose mnemonic is a fused multiply-add.

    Directives (``.text``), labels (``foo:``) and comments are skipped; only the first word
    of an instruction line is matched, so symbol names such as ``fmax_s`` do not count.
    """
    found = []
    for line in asm.splitlines():
        text = line.split("#", 1)[0].strip()
        if not text or text.startswith((".", ";", "//")) or text.endswith(":"):
            continue
        if _FMA.match(text.split()[0].lower()):
            found.append(text)
    return found


def _host_has_fma() -> bool:
    features = llvm.get_host_cpu_features()
    return bool(features.get("fma", False))


@pytest.mark.skipif(not _host_has_fma(), reason="the CPU has no fused multiply-add to emit")
def test_the_detector_finds_the_fma_of_a_fastmath_kernel() -> None:
    """A throwaway kernel compiled with ``fastmath=True`` is contracted, and caught."""

    def axpy(a: float, b: float, c: float) -> float:
        return a * b + c

    fast = numba.njit(fastmath=True, cache=False)(axpy)
    strict = numba.njit(fastmath=False, cache=False)(axpy)
    assert fast(2.0, 3.0, 1.0) == strict(2.0, 3.0, 1.0) == 7.0
    (fast_asm,) = fast.inspect_asm().values()
    (strict_asm,) = strict.inspect_asm().values()
    assert fma_instructions(fast_asm), "fastmath's fused multiply-add not detected"
    assert not fma_instructions(strict_asm)


def test_detector_reads_mnemonics_only() -> None:
    asm = "\t.type\tfmax_s,@function\nfmax_s:\n\tvmaxsd\t%xmm1, %xmm0, %xmm0\n# vfmadd\n"
    assert not fma_instructions(asm)
    assert fma_instructions("\tvfmadd231sd\t%xmm2, %xmm1, %xmm0\n\tretq\n")
    assert fma_instructions("\tfmadd\td0, d1, d2, d3\n")


def test_no_kernel_contains_a_fused_multiply_add(tmp_path: Path) -> None:
    out = tmp_path / "asm.json"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    proc = subprocess.run(
        [sys.executable, str(WORKLOAD), str(out)],
        env=env,
        capture_output=True,
        text=True,
        timeout=3000,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    kernels: dict[str, dict] = json.loads(out.read_text())
    listings = {name: k["asm"] for name, k in kernels.items()}
    # a kernel inlined at numba's level is checked in its callers' assembly
    never = sorted(name for name, k in kernels.items() if not k["asm"] and not k["inline"])
    assert not never, "kernels the workload never compiles (extend fma_workload.run): " + ", ".join(
        never
    )
    fused = {
        name: found[:3]
        for name, asms in listings.items()
        for found in [[i for asm in asms for i in fma_instructions(asm)]]
        if found
    }
    assert not fused, f"fused multiply-add in {len(fused)} kernels: {fused}"
    assert len(listings) > 100  # the registry holds the whole package's kernels
