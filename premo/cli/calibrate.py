"""``premo calibrate MODEL MEASUREMENTS.csv``: guaranteed calibration from measured poses.

The free parameters consistent with every measurement (or all but ``--outliers q``), their
contracted intervals against the model's priors, 2-D pavings of chosen pairs, least squares
side by side, and a calibrated model file (``-o``). See ``docs/guide-calibration.md``.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from premo.cli.options import figure, finite_float
from premo.errors import PremoError

__all__ = ["register"]


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "calibrate",
        help="guaranteed calibration: parameter intervals consistent with measured poses",
        description="Contract the free parameters of MODEL to the set consistent with every "
        "measured pose of MEASUREMENTS.csv (bounded errors), beside least squares.",
    )
    p.add_argument("model", metavar="MODEL", help="model YAML file (priors: its tolerances)")
    p.add_argument("data", metavar="MEASUREMENTS.csv", help="measured poses (units in the header)")
    p.add_argument(
        "--free",
        metavar="NAMES",
        help="comma-separated parameters or prefixes (theta2.axis, tool.point); default: every "
        "toleranced parameter",
    )
    p.add_argument(
        "--pave",
        action="append",
        default=[],
        metavar="A,B",
        help="pave the joint set of two free parameters (repeatable)",
    )
    p.add_argument(
        "--outliers",
        type=int,
        default=0,
        metavar="Q",
        help="the set consistent with all but at most Q measurements (default 0)",
    )
    p.add_argument(
        "--eps",
        default="0.03125",
        metavar="F",
        help="paving resolution as a fraction of each paved parameter's width (default 1/32)",
    )
    p.add_argument("--max-sweeps", type=int, default=50, metavar="N", help="fixed-point sweeps")
    p.add_argument(
        "--lp-sweeps",
        type=int,
        default=2,
        metavar="N",
        help="final sweeps bounded by linear programming (tighter, slower; default 2)",
    )
    p.add_argument("--workers", type=int, metavar="N", help="pave on a local Dask cluster")
    p.add_argument("-o", "--output", metavar="FILE", help="write the calibrated model file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    p.set_defaults(func=run)


def _check(args: argparse.Namespace) -> float:
    if args.outliers < 0:
        raise PremoError(f"--outliers: expected a number of measurements >= 0, got {args.outliers}")
    if args.max_sweeps < 1:
        raise PremoError(f"--max-sweeps: expected a positive count, got {args.max_sweeps}")
    if args.lp_sweeps < 0:
        raise PremoError(f"--lp-sweeps: expected a count >= 0, got {args.lp_sweeps}")
    if args.workers is not None and args.workers < 1:
        raise PremoError(f"--workers: expected a positive count, got {args.workers}")
    eps = finite_float(args.eps, "--eps")
    if not 0 < eps < 1:
        raise PremoError(f"--eps: expected a fraction in (0, 1), got {args.eps}")
    for text in args.pave:
        if len([t for t in text.split(",") if t.strip()]) != 2:
            raise PremoError(f"--pave: expected two free parameters A,B, got {text!r}")
    if args.output is not None:
        from pathlib import Path

        folder = Path(args.output).parent
        if not folder.is_dir():
            raise PremoError(f"-o: folder {str(folder)!r} of {args.output!r} does not exist")
    return eps


def run(args: argparse.Namespace) -> int:
    from premo.cli.live import PavingMonitor
    from premo.design.calibration import CalibrationProblem
    from premo.design.calibration_data import read_measurements
    from premo.design.calibration_ls import compare
    from premo.design.calibration_model import write_calibrated_model
    from premo.design.calibration_pave import pave_pair
    from premo.kinematics.chain import load_model

    eps = _check(args)
    chain = load_model(args.model)
    data = read_measurements(args.data, chain.model)
    free = [t.strip() for t in args.free.split(",") if t.strip()] if args.free else None
    problem = CalibrationProblem(chain, free)
    pairs = [tuple(t.strip() for t in text.split(",") if t.strip()) for text in args.pave]
    for pair in pairs:
        for name in pair:
            if name not in problem.names:
                raise PremoError(f"--pave: {name!r} is not a free parameter")
    from premo.design.calibration_run import calibrate

    with PavingMonitor(show=not args.json) as monitor:
        result = calibrate(
            problem,
            data,
            q=args.outliers,
            max_sweeps=args.max_sweeps,
            stop=monitor.stop,
            polish=args.lp_sweeps,
        )
        ls = compare(problem, data, result.box)
        pavings = []
        if result.consistent:
            for a, b in pairs:
                width = np.asarray(result.box.hi - result.box.lo)
                i, j = problem.names.index(a), problem.names.index(b)
                e = np.maximum(np.array([width[i], width[j]]) * eps, 1e-300)
                opts: dict[str, Any] = {"progress": monitor.progress, "stop": monitor.stop}
                if args.workers is not None:
                    opts = {"workers": args.workers}
                pavings.append(((a, b), pave_pair(problem, data, result.box, (a, b), e, **opts)))
    if args.output is not None:
        write_calibrated_model(problem, result.box, args.output, args.data)
    payload = result.to_dict()
    payload["least_squares"] = ls.to_dict()
    payload["pavings"] = [{"pair": list(names), **pv.to_dict()} for names, pv in pavings]
    if args.output is not None:
        payload["calibrated_model"] = args.output
    if args.json:
        print(json.dumps(payload))
    else:
        print("\n".join(_report(result, ls, pavings, args)))
    figure(args, "calibration", "plot_calibration", result, pavings, ls)
    return 0


def _num(v: float) -> str:
    return f"{v:.6g}" if math.isfinite(v) else "inf"


def _report(result: Any, ls: Any, pavings: list[Any], args: argparse.Namespace) -> list[str]:
    head = f"{len(result.rows)} measurements, {len(result.names)} free parameters"
    if result.q:
        head += f", all but at most {result.q} measurements"
    lines = [head, f"fixed point after {result.sweeps} sweeps"]
    if not result.consistent:
        rows = ", ".join(str(result.rows[i]) for i in result.conflict)
        lines.append("inconsistent: no parameter vector in the priors fits every measurement")
        if rows:
            lines.append(f"conflicting measurements (file lines): {rows}")
        lines.append("try --outliers Q for the set consistent with all but Q measurements")
    flagged = result.extra.get("outliers", [])
    if flagged:
        lines.append(
            f"measurements proven to be outliers (file lines): {', '.join(map(str, flagged))}"
        )
    lines.append(
        f"{'parameter':<16} {'unit':>6} {'prior lo':>12} {'prior hi':>12} "
        f"{'contracted lo':>14} {'contracted hi':>14} {'ratio':>7} {'LS estimate':>12} "
        f"{'LS 3 sigma':>11}"
    )
    ratio = result.shrink()
    for i, name in enumerate(result.names):
        lo = _num(float(result.box.lo[i])) if result.consistent else "-"
        hi = _num(float(result.box.hi[i])) if result.consistent else "-"
        r = f"{ratio[i]:.3g}" if result.consistent else "-"
        lines.append(
            f"{name:<16} {result.units[i]:>6} {_num(float(result.prior.lo[i])):>12} "
            f"{_num(float(result.prior.hi[i])):>12} {lo:>14} {hi:>14} {r:>7} "
            f"{_num(float(ls.estimate[i])):>12} {_num(3 * float(ls.sigma[i])):>11}"
        )
    lines.append(
        f"least squares: RMS residual {ls.rms:.4g} {args_unit(result)}; its estimate: {ls.verdict}"
    )
    for names, pv in pavings:
        lines.append(
            f"paving {names[0]} x {names[1]}: {pv.n_boundary} boxes not excluded, "
            f"{pv.outer} excluded, {pv.evaluated} evaluated"
        )
    if args.output is not None:
        lines.append(f"calibrated model written to {args.output}")
    return lines


def args_unit(result: Any) -> str:
    """The length unit of the model (the unit of the points)."""
    return str(result.extra.get("length_unit", ""))
