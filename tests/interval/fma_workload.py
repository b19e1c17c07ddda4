"""Workload of ``tests/interval/test_no_fma.py``: runs every compiled kernel of premo once.

Run as a script (in a fresh process, with an empty numba cache so that every kernel is
compiled in it: numba keeps no assembly for code it loads from its cache), it imports the
modules that define kernels, exercises the package (the interval operations in both
rounding modes, small and large, elementary functions, reverse operations, matrix products,
a Taylor bound, the chain kernel through ``premo analyze``, the contractors through a
contract-mode paving), then writes one JSON object to the file named by its argument: for
every kernel of :data:`premo.interval.jit.KERNELS`, its assembly listings, one per compiled
signature.

A new kernel that this workload does not reach is reported as never compiled, and the test
names it: extend :func:`run` so that it runs.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import json
import pkgutil
import sys
from pathlib import Path
from typing import Any

import numpy as np

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PACKAGES = ("premo.interval", "premo.kinematics", "premo.design", "premo.analysis")


def import_all() -> None:
    """Import every module of the packages that define kernels."""
    for name in PACKAGES:
        package = importlib.import_module(name)
        for info in pkgutil.iter_modules(package.__path__):
            importlib.import_module(f"{name}.{info.name}")


def _interval_core(n: int) -> None:
    import premo.interval as iv
    from premo.interval import Interval
    from premo.interval import rounding as r
    from premo.interval import scalar as sc
    from premo.interval import scalar_elem as se
    from premo.kinematics import chain_program

    rng = np.random.default_rng(n)
    lo = rng.uniform(-2, 2, n)
    x = Interval(lo, lo + rng.uniform(0, 1, n))
    y = Interval(lo[::-1].copy(), lo[::-1] + 0.5)
    pos = iv.abs(x) + 0.5
    unit = Interval(lo / 4, lo / 4 + 0.1)
    for mode in ("fast", "tight"):
        with iv.rounding_mode(mode):
            for a, b in ((x, y), (x[0], y[0]), (x, 2.0)):
                _ = a + b, a - b, a * b, a / b, iv.min(a, b), iv.max(a, b), iv.fma(a, b, a)
            _ = iv.sqr(x), iv.sqrt(x), iv.recip(x), iv.pown(x, 3), iv.pown(x, -2), iv.abs(x)
            _ = iv.sqr(x[0]), iv.sqrt(x[0]), iv.recip(x[0]), iv.mag(x), iv.mig(x)
            _ = iv.sum(x.reshape(-1, 1) * np.ones(3), axis=-1), iv.sum(x)
            _ = iv.sin(x), iv.cos(x), iv.tan(x), iv.exp(x), iv.log(pos)
            _ = iv.asin(unit), iv.acos(unit), iv.atan(x), iv.atan2(y, x)
            _ = iv.sin(x[0]), iv.exp(x[0]), iv.atan2(y[0], x[0])
            _ = iv.intersection(x, y), iv.convex_hull(x, y), iv.mid(x), iv.rad(x), iv.wid(x)
            for f in (r.step_down, r.step_up, r.sum_step_down, r.sum_step_up):
                f(lo)
            r.step_down_nonneg(np.abs(lo)), r.step_up_nonneg(np.abs(lo)), r.libm_bounds(lo)
            r.libm_down(lo), r.libm_up(lo), r.sqrt_down(np.abs(lo)), r.sqrt_up(np.abs(lo))
            r.add_down(lo, lo), r.sub_up(lo, lo), r.mul_down(lo, lo), r.div_up(lo, lo + 9)
            tight = mode == "tight"
            # entry points used only inline, or by other modules' kernels
            sc.mul_fast_main(1.0, 2.0, 3.0, 4.0), sc.mul_tight_main(1.0, 2.0, 3.0, 4.0)
            sc.sqr_tight_main(1.0, 2.0), sc.hull_i(1.0, 2.0, 3.0, 4.0)
            sc.intersect_i(1.0, 2.0, 1.5, 4.0), sc.fmin_s(1.0, 2.0), sc.fmax_s(1.0, 2.0)
            sc.pown_i(1.0, 2.0, 3, tight)
            se.sin_i(0.5, 1.0), se.cos_rev_i(0.2, 0.3, 0.0, 3.0, tight)
            chain_program.compile_inline_helpers(tight)  # the chain kernel's inline helpers
            (
                se.sqr_rev_i(1.0, 4.0, -3.0, 3.0, tight),
                se.mul_rev_i(1.0, 2.0, 1.0, 2.0, 0.0, 3.0, tight),
            )


def _reverse_and_linalg() -> None:
    import premo.interval as iv
    from premo.interval import Interval, linalg, reverse

    rng = np.random.default_rng(1)
    x = Interval(np.linspace(-2, 2, 50), np.linspace(-2, 2, 50) + 0.3)
    c = Interval(np.full(50, 0.2), np.full(50, 0.6))
    for mode in ("fast", "tight"):
        with iv.rounding_mode(mode):
            for n in (50, 200_000):
                big = Interval(np.resize(x.lo, n), np.resize(x.hi, n))
                cc = Interval(np.resize(c.lo, n), np.resize(c.hi, n))
                reverse.sin_rev(cc, big), reverse.cos_rev(cc, big), reverse.sqr_rev(cc, big)
                reverse.abs_rev(cc, big), reverse.mul_rev(big, cc, big)
                reverse.mul_rev_to_pair(big, cc), iv.sin(big), iv.atan2(big, cc)
            for batch in ((), (3,), (20_000,)):
                lo = rng.uniform(-1, 1, (*batch, 4, 4))
                m = Interval(lo, lo + 0.1)
                linalg.matmul(m, m), linalg.matmul_midrad(m, m)
                linalg.matmul(m[..., :3, :3], m[..., :3, :3])


def _taylor_and_axes() -> None:
    from premo.interval import Interval, taylor
    from premo.kinematics import chain_program

    c = Interval(np.array([0.1, 0.2]), np.array([0.3, 0.5]))
    t = taylor.Taylor.build(c, Interval(np.ones((2, 2)), np.ones((2, 2))))
    taylor.enclosure(t.sqr() * t + t)
    w = np.array([[0.1, 0.2, 1.0], [-0.3, 0.0, 0.9]])
    chain_program.unit_axes(w, w + 0.01)


def _contractors() -> None:
    from premo.design import Function, InverseProblem, contract, cos, sin, sqr, variables
    from premo.interval import Interval

    t1, t2, q = variables(3)
    f = Function([q * cos(t1) + sqr(t2) - sin(t1 + t2), t1 * t2], 3)
    problem = InverseProblem(Function([cos(t1) + cos(t1 + t2), sin(t1) + sin(t1 + t2)], 2), 2)
    target = Interval(np.array([1.0, 0.5]), np.array([1.2, 0.7]))
    for n in (1, 3000):  # one box, and a frontier of the size the parallel kernels take
        lo = np.tile([0.1, 0.2, 0.5], (n, 1))
        contract(f, Interval(lo, lo + 0.3), Interval(np.array([0.0, 0.0]), np.array([2.0, 1.0])))
        boxes = Interval(lo[:, :2], lo[:, :2] + 0.2)
        problem.separate(boxes, target), problem.inclusion(boxes), problem.centered(boxes)


def _chain_batch() -> None:
    import premo
    from premo.interval import Interval
    from premo.interval.ctx import iv

    chain = premo.load_model(EXAMPLES / "puma560.yaml")
    q = chain.configs_internal(None)[:1]
    for k in (3, 20_000):  # small, and a batch the chain kernel's parallel loop takes
        lo = np.broadcast_to(chain.lo, (k, chain.n_parameters))
        chain.pose(iv, Interval(lo, lo + 0.01 * (chain.hi - chain.lo)), q)


def _cli(argv: list[str]) -> None:
    from premo.cli.main import main

    with contextlib.redirect_stdout(io.StringIO()):
        main(argv)


def run() -> None:
    """Exercise every kernel (see the module docstring)."""
    import_all()
    for n in (1, 7, 100_000):
        _interval_core(n)
    _reverse_and_linalg()
    _chain_batch()
    _taylor_and_axes()
    _contractors()
    for method in ("auto", "natural", "mean-value", "taylor"):
        _cli(["analyze", str(EXAMPLES / "puma560.yaml"), "--method", method, "--json"])
    _cli(["analyze", str(EXAMPLES / "ppr_stage.yaml"), "--json"])
    tilt = str(EXAMPLES / "uncertain_axis_tilt.yaml")
    for method in ("auto", "taylor"):
        _cli(["analyze", tilt, "--method", method, "--json"])
    sivia = str(EXAMPLES / "two_link_sivia.yaml")
    unknowns = "theta1=0 deg:90 deg,theta2=-90 deg:90 deg"
    target = "x=1.39:1.41,y=1.19:1.21"
    for mode in ("plain", "contract", "centered"):
        inverse = ["design", "inverse", sivia, "--unknowns", unknowns, "--target", target]
        _cli([*inverse, "--eps", "1 deg", "--mode", mode, "--json"])


def listings() -> dict[str, Any]:
    """Assembly of every registered kernel, one listing per compiled signature, and whether
    it is inlined at numba's level (``kernel(inline=True)``: its code is then in its
    callers' assembly, and it need not be compiled on its own)."""
    from premo.interval.jit import KERNELS

    out: dict[str, Any] = {}
    for name, dispatcher in KERNELS.items():
        d: Any = getattr(dispatcher, "_dispatcher", dispatcher)  # a DUFunc's dispatcher
        inline = getattr(d, "targetoptions", {}).get("inline") == "always"
        out[name] = {"inline": inline, "asm": [str(asm) for asm in d.inspect_asm().values()]}
    return out


if __name__ == "__main__":
    run()
    Path(sys.argv[1]).write_text(json.dumps(listings()))
