"""Record the numpy implementation's elementary functions, reverse operations and matmul.

``tests/data/elementary_reference.npz`` holds inputs and the results that premo's numpy
implementation (commit 6ff6e4d, before the compiled kernels replaced it) gave on them, in
both rounding modes, with the values numpy's libm gave at the endpoints involved. The
compiled kernels must reproduce the results wherever their libm (glibc's) gives the same
values (``tests/interval/test_scalar_elem.py``). Run from a checkout of that commit::

    PYTHONPATH=. python <this file> tests/data/elementary_reference.npz
"""

from __future__ import annotations

import math
import sys

import numpy as np

_SPECIAL = [
    0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, 3.0, -3.0, math.inf, -math.inf, 5e-324, -5e-324,
    1.5707963267948966, 1.5707963267948968, 3.141592653589793, 3.1415926535897936,
    -3.1415926535897936, 6.283185307179587, 1e-300, 710.0, -745.5, 2.0**20, -(2.0**20),
    1048576.0000000001, 1e300, -1e300, 0.99999999, -1.0000001,
]  # fmt: skip

FORWARD = {
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "exp": np.exp,
    "log": np.log,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan": np.arctan,
}


def intervals(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Endpoints mixing random magnitudes, narrow and wide entries, special values, empty."""
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-8, 4, n)
    a = rng.uniform(-1, 1, n) * scale
    b = a + np.where(rng.random(n) < 0.5, rng.uniform(0, 1, n) * scale, rng.uniform(0, 10, n))
    sp = np.array(_SPECIAL)
    pa, pb = np.meshgrid(sp, sp)
    p_lo, p_hi = np.minimum(pa, pb).ravel(), np.maximum(pa, pb).ravel()
    valid = np.isfinite(p_lo) | np.isfinite(p_hi)  # [inf, inf] is no interval
    lo = np.concatenate([a, p_lo[valid], [np.nan]])
    hi = np.concatenate([b, p_hi[valid], [np.nan]])
    perm = rng.permutation(len(lo))
    return lo[perm], hi[perm]


def _matrices(shape: tuple[int, ...], rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    lo = rng.normal(size=shape) * 10.0 ** rng.integers(-5, 5, size=shape)
    hi = lo + np.abs(rng.normal(size=shape)) * rng.choice([0, 1e-8, 1], size=shape)
    m = rng.random(shape)
    lo[m < 0.01] = -np.inf
    hi[(m > 0.01) & (m < 0.02)] = np.inf
    for sel, v in (((m > 0.02) & (m < 0.04), 0.0), ((m > 0.04) & (m < 0.05), np.nan)):
        lo[sel] = v
        hi[sel] = v
    return lo, hi


MATMUL_SHAPES = [((100, 3, 3), (100, 3, 3)), ((60, 4, 4), (1, 4, 4)), ((4, 4), (4, 4))]


def record(path: str) -> None:
    """Write the reference file (run against the numpy implementation)."""
    from premo.interval import elementary as el
    from premo.interval import linalg, reverse
    from premo.interval import rounding as r
    from premo.interval.array import Interval

    out: dict[str, np.ndarray] = {}
    lo, hi = intervals(250, 0)
    out["x"] = np.stack([lo, hi])
    with np.errstate(all="ignore"):
        for name, uf in FORWARD.items():
            v = getattr(el, name)(Interval(lo, hi))
            clip = (lambda e: np.clip(e, -1, 1)) if name in ("asin", "acos") else (lambda e: e)
            out[name] = np.stack([v.lo, v.hi, uf(clip(lo)), uf(clip(hi))])
        ylo, yhi = intervals(250, 1)
        xlo, xhi = intervals(250, 2)
        v = el.atan2(Interval(ylo, yhi), Interval(xlo, xhi))
        corners = [np.arctan2(yy, xx) for yy in (ylo, yhi) for xx in (xlo, xhi)]
        out["atan2"] = np.stack([ylo, yhi, xlo, xhi, v.lo, v.hi, *corners])
        c_lo, c_hi = (e * 0.3 for e in intervals(250, 3))
        out["c"] = np.stack([c_lo, c_hi])
        out["c_libm"] = np.stack([np.arcsin(np.clip(e, -1, 1)) for e in (c_lo, c_hi)])
        out["c_libm_acos"] = np.stack([np.arccos(np.clip(e, -1, 1)) for e in (c_lo, c_hi)])
        a_lo, a_hi = intervals(250, 5)
        out["a"] = np.stack([a_lo, a_hi])
        rng = np.random.default_rng(9)
        for mode in ("fast", "tight"):
            with r.rounding_mode(mode):
                c, x, a = Interval(c_lo, c_hi), Interval(lo, hi), Interval(a_lo, a_hi)
                for name in ("sin_rev", "cos_rev", "sqr_rev"):
                    v = getattr(reverse, name)(c, x)
                    out[f"{name}_{mode}"] = np.stack([v.lo, v.hi])
                v = reverse.mul_rev(a, Interval(lo, hi), Interval(c_lo, c_hi))
                p1, p2 = reverse.mul_rev_to_pair(a, Interval(lo, hi))
                out[f"mul_rev_{mode}"] = np.stack([v.lo, v.hi, p1.lo, p1.hi, p2.lo, p2.hi])
                for i, (sa, sb) in enumerate(MATMUL_SHAPES):
                    (al, ah), (bl, bh) = _matrices(sa, rng), _matrices(sb, rng)
                    v = linalg.matmul(Interval(al, ah), Interval(bl, bh))
                    out[f"matmul{i}_{mode}"] = np.stack([al.ravel(), ah.ravel()])
                    out[f"matmul{i}_{mode}_b"] = np.stack([bl.ravel(), bh.ravel()])
                    out[f"matmul{i}_{mode}_out"] = np.stack([v.lo.ravel(), v.hi.ravel()])
    np.savez_compressed(path, **out)  # type: ignore[arg-type]


if __name__ == "__main__":
    record(sys.argv[1])
