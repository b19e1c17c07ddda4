"""Re-measure the libm of premo's compiled kernels against Arb on this machine: premo's
widening must cover it.

:mod:`premo.interval.rounding` widens every libm result by
:data:`~premo.interval.rounding.LIBM_ULPS` ulps (plus a tiny absolute term) and trusts
trigonometric libm values only for arguments up to
:data:`~premo.interval.rounding.TRIG_MAX_ARG`. These tests measure the error of
``sin cos tan exp log asin acos atan atan2`` as the kernels of
:mod:`premo.interval.scalar_elem` call them (its compiled :func:`~premo.interval.scalar_elem.libm`,
glibc's functions through numba, not numpy's SIMD versions) in ulps of the exact result (computed
with Arb at 200 bits) on random arguments and on the hard argument-reduction cases (the
floats nearest ``k pi/2`` for ``k`` up to about a million), assert it is below the margin,
and check directly that every widened value encloses the exact one. The measured maxima
are printed in the terminal summary.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import premo.interval as iv
from premo.interval import Interval
from premo.interval import rounding as rnd
from premo.interval import scalar_elem as se

flint = pytest.importorskip("flint")
arb = flint.arb

# the worst known case of binary64 trigonometric argument reduction (Muller's book):
# within 2**-61.9 of a multiple of pi/2
WORST_REDUCTION = 6381956970095103.0 * 2.0**797


def _half_pi_multiples(ks: np.ndarray) -> np.ndarray:
    """Floats nearest ``k pi/2`` and their neighbours."""
    with flint.ctx.workprec(200):
        half_pi = arb.pi() / 2
        c = np.array([float(half_pi * int(k)) for k in ks])
    return np.concatenate([np.nextafter(c, -np.inf), c, np.nextafter(c, np.inf)])


def _arguments() -> dict[str, tuple[np.ndarray, ...]]:
    rng = np.random.default_rng(20261213)
    ks = np.concatenate([np.arange(1, 400), rng.integers(400, 667_000, 600)])  # k pi/2 <= 2**20
    hard = _half_pi_multiples(np.concatenate([ks, -ks[:200]]))
    hard = hard[np.abs(hard) <= rnd.TRIG_MAX_ARG]
    trig = np.concatenate(
        [
            rng.uniform(-10, 10, 1500),
            rng.choice([-1, 1], 1000) * 2.0 ** rng.uniform(-30, 20, 1000),
            hard,
        ]
    )
    unit = np.concatenate(
        [
            rng.uniform(-1, 1, 1500),
            1 - 2.0 ** -rng.uniform(1, 52, 300),
            2.0 ** -rng.uniform(1, 60, 200),
        ]
    )
    unit = np.concatenate([unit, -unit[-500:]])
    return {
        "sin": (trig,),
        "cos": (trig,),
        "tan": (trig,),
        "exp": (np.concatenate([rng.uniform(-745, 709.7, 2000), rng.uniform(-1, 1, 500)]),),
        "log": (
            np.concatenate(
                [2.0 ** rng.uniform(-1074, 1024, 2000), 1 + rng.uniform(-1e-3, 1e-3, 500)]
            ),
        ),
        "asin": (unit,),
        "acos": (unit,),
        "atan": (np.concatenate([rng.uniform(-10, 10, 1000), 2.0 ** rng.uniform(-60, 60, 1000)]),),
        "atan2": (
            rng.choice([-1, 1], 2000) * 2.0 ** rng.uniform(-40, 40, 2000),
            rng.choice([-1, 1], 2000) * 2.0 ** rng.uniform(-40, 40, 2000),
        ),
    }


def _kernel_libm(op: int) -> Callable[..., np.ndarray]:
    """The values the compiled kernels widen, for function number ``op``."""

    def values(x: np.ndarray, y: np.ndarray | None = None) -> np.ndarray:
        ys = np.zeros_like(x) if y is None else y
        return np.array([se.libm(op, float(a), float(b)) for a, b in zip(x, ys, strict=True)])

    return values


FUNCS: dict[str, tuple[Callable[..., np.ndarray], Callable[..., Any]]] = {
    "sin": (_kernel_libm(se.SIN), lambda x: x.sin()),
    "cos": (_kernel_libm(se.COS), lambda x: x.cos()),
    "tan": (_kernel_libm(se.TAN), lambda x: x.tan()),
    "exp": (_kernel_libm(se.EXP), lambda x: x.exp()),
    "log": (_kernel_libm(se.LOG), lambda x: x.log()),
    "asin": (_kernel_libm(se.ASIN), lambda x: x.asin()),
    "acos": (_kernel_libm(se.ACOS), lambda x: x.acos()),
    "atan": (_kernel_libm(se.ATAN), lambda x: x.atan()),
    "atan2": (_kernel_libm(se.ATAN2), lambda y, x: arb.atan2(y, x)),
}


def measure(name: str, args: tuple[np.ndarray, ...]) -> tuple[float, int, list[str]]:
    """Max error in ulps of the exact result, count of samples, and enclosure failures."""
    f, ref = FUNCS[name]
    with np.errstate(all="ignore"):
        y = f(*args)
    lo, hi = rnd.libm_down(y), rnd.libm_up(y)
    worst = 0.0
    bad: list[str] = []
    with flint.ctx.workprec(200):
        for i in range(len(y)):
            exact = ref(*(arb(float(a[i])) for a in args))
            if not exact.is_finite() or not math.isfinite(y[i]):
                continue
            e = float(exact.mid())
            ulp = math.ulp(e) if math.isfinite(e) else math.inf
            if not math.isfinite(ulp) or ulp == 0:
                continue
            err = float(abs(arb(float(y[i])) - exact).upper()) / ulp
            worst = max(worst, err)
            if exact < arb(float(lo[i])) or exact > arb(float(hi[i])):
                bad.append(f"{name}{tuple(float(a[i]) for a in args)} = {exact}, libm {y[i]!r}")
    return worst, len(y), bad


ARGS = _arguments()


@pytest.mark.parametrize("name", sorted(FUNCS))
def test_libm_error_below_margin(name: str, itf_tally: dict[str, Any]) -> None:
    worst, n, bad = measure(name, ARGS[name])
    itf_tally["libm"][name] = f"max {worst:.3f} ulp over {n} args (margin {rnd.LIBM_ULPS:g})"
    print(f"libm {name}: max error {worst:.3f} ulp over {n} arguments")
    assert not bad, "widened libm value misses the exact one:\n" + "\n".join(bad[:10])
    assert worst < rnd.LIBM_ULPS, f"the kernels' {name} is {worst:.3f} ulp off (> {rnd.LIBM_ULPS})"


def test_worst_reduction_case_goes_to_the_safe_fallback(itf_tally: dict[str, Any]) -> None:
    """Above TRIG_MAX_ARG premo ignores libm: report libm's error there, check the fallback."""
    x = WORST_REDUCTION
    assert abs(x) > rnd.TRIG_MAX_ARG
    for name in ("sin", "cos", "tan"):
        worst, _, _ = measure(name, (np.array([x]),))
        itf_tally["libm"][f"{name}(6381956970095103*2**797)"] = (
            f"{worst:.3f} ulp (above TRIG_MAX_ARG: premo returns the safe enclosure)"
        )
        print(f"libm {name} at the worst reduction case: {worst:.3f} ulp")
    s, c, t = iv.sin(Interval(x, x)), iv.cos(Interval(x, x)), iv.tan(Interval(x, x))
    assert (float(s.lo), float(s.hi)) == (-1.0, 1.0)
    assert (float(c.lo), float(c.hi)) == (-1.0, 1.0)
    assert (float(t.lo), float(t.hi)) == (-math.inf, math.inf)
