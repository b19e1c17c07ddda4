"""``premo design ...``: precision design (thesis chapter 6).

``premo design resolution MODEL --accuracy "100 um" [--config V1,V2,...]... [--joints a,b]
[--weights a=1,b=2] [--config-box "a=LO:HI,..."] [--json] [--plot FILE]``: the coarsest joint
sensors that guarantee the accuracy at each configuration (or over a box of them).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from premo.cli.configs import parse_configs
from premo.cli.inverse import register_inverse
from premo.cli.options import (
    cluster_options,
    exact_range,
    figure,
    finite_float,
    joint_limits,
    pairs,
)
from premo.errors import PremoError


def register(subparsers: Any) -> None:
    """Add the ``design`` command and its sub-commands."""
    parser = subparsers.add_parser(
        "design",
        help="precision design: encoder resolutions, tolerances, inverse pavings",
        description="Precision design by guaranteed (interval) verification.",
    )
    sub = parser.add_subparsers(dest="design_command", metavar="SUBCOMMAND", required=True)
    res = sub.add_parser(
        "resolution",
        help="coarsest joint sensors that guarantee an end-effector accuracy",
        description="Largest guaranteed joint-value tolerance (and encoder counts) for an "
        "end-effector position accuracy on every axis, per configuration or over a box.",
    )
    res.add_argument("model", metavar="MODEL", help="model file (YAML)")
    res.add_argument(
        "--accuracy",
        required=True,
        help='allowed position error per axis, e.g. "100 um" (model length unit '
        "if no unit is given)",
    )
    res.add_argument(
        "--config",
        action="append",
        default=[],
        metavar="V1,V2,...",
        help="a configuration in model units (repeatable); the model's own "
        "configurations by default",
    )
    res.add_argument(
        "--config-box",
        metavar="a=LO:HI,...",
        help="verify over a box of configurations (NAME=limits: the joint's limits in the "
        "model); joints not named stay at 0",
    )
    res.add_argument("--joints", metavar="a,b,c", help="joints to synthesize (default: all)")
    res.add_argument("--weights", metavar="a=1,b=2", help="relative tolerances per joint")
    cluster_options(res)
    res.add_argument("--json", action="store_true", help="print a JSON object")
    res.add_argument(
        "--plot",
        metavar="FILE",
        help="heat map of the tolerances, configuration x joint, with counts/rev (PNG, PDF...)",
    )
    res.set_defaults(func=run_resolution)

    tol = sub.add_parser(
        "tolerances",
        help="largest guaranteed mechanical tolerances for a target deviation",
        description="Allocate tolerances to model parameters (named parameters or field "
        "components such as theta.point.x) so that the end-effector position is guaranteed "
        "within +/- TARGET of nominal on every axis; the box shape minimises sum c_i/t_i "
        "(--cost) or follows --weights.",
    )
    tol.add_argument("model", metavar="MODEL", help="model file (YAML)")
    tol.add_argument("--target", required=True, help='allowed deviation per axis, e.g. "30 um"')
    tol.add_argument(
        "--parameters",
        required=True,
        metavar="p,q,r",
        help="parameters to allocate (names or prefixes, see premo model check)",
    )
    tol.add_argument(
        "--config",
        action="append",
        default=[],
        metavar="V1,V2,...",
        help="a configuration in model units (repeatable); the model's own by default",
    )
    tol.add_argument("--cost", metavar="p=1,q=2", help="cost weights c_i (default 1 each)")
    tol.add_argument(
        "--weights",
        metavar="p=1e-6,q=2e-3",
        help="fixed tolerance shape t_i = w_i * s instead of the cost model",
    )
    tol.add_argument("--json", action="store_true", help="print a JSON object")
    tol.add_argument("--plot", metavar="FILE", help="bar chart of the allocated tolerances")
    tol.set_defaults(func=run_tolerances)
    register_inverse(sub)


def run_resolution(args: argparse.Namespace) -> int:
    """Run ``premo design resolution``."""
    from premo.design.resolution import synthesize_resolution
    from premo.interval import Interval
    from premo.kinematics.chain import load_model

    chain = load_model(args.model)
    model = chain.model
    if not model.joints:
        raise PremoError(
            f"{args.model}: joints: a model with joints (this one has none, so there are no "
            "joint sensors to size)"
        )
    accuracy = _length(args.accuracy, model, "--accuracy")
    configs: Any = None
    if args.config and args.config_box:
        raise PremoError("give either --config or --config-box, not both")
    if args.config:
        configs = parse_configs(chain, args.config)
    if args.config_box:
        lo = np.zeros(model.n_joints)
        hi = np.zeros(model.n_joints)
        for name, rng in pairs(args.config_box, "--config-box").items():
            if name not in model.joint_names:
                raise PremoError(
                    f"--config-box: unknown joint {name!r}; joints are: "
                    f"{', '.join(model.joint_names)}"
                )
            parts = rng.split(":")
            if len(parts) != 2 and rng != "limits":
                raise PremoError(f"--config-box: expected {name}=LO:HI, got {name}={rng}")
            k = model.joint_names.index(name)
            kind = "angle" if model.joints[k].is_angular else "length"
            # outward: the guarantee then covers every configuration of the box written
            a, b = (
                joint_limits(model, name, "--config-box")
                if rng == "limits"
                else exact_range(parts[0], parts[1], kind, model, f"--config-box {name}", False)
            )
            if a > b:
                raise PremoError(f"--config-box: {name}: LO {a} exceeds HI {b}")
            lo[k], hi[k] = a, b
        configs = Interval(lo[None, :], hi[None, :])
    joints = [j.strip() for j in args.joints.split(",")] if args.joints else None
    weights = None
    if args.weights:
        weights = {
            k: finite_float(v, "--weights") for k, v in pairs(args.weights, "--weights").items()
        }
    if args.workers is not None and args.workers < 1:
        raise PremoError(f"--workers: expected a positive number, got {args.workers}")
    result = synthesize_resolution(
        chain,
        accuracy,
        configs,
        joints,
        weights,
        workers=args.workers,
        scheduler=args.scheduler,
    )
    return _print_resolution(args, model, accuracy, result)


def _configs(args: argparse.Namespace, chain: Any) -> Any:
    return parse_configs(chain, args.config)


def _nearest_length(text: str, model: Any) -> float:
    from premo.units import parse_nearest

    return parse_nearest(text, "length", model.length_unit, model.angle_unit)


def _length(text: str, model: Any, option: str) -> float:
    """A required accuracy: the largest float not above the exact length written, so that
    a guarantee within it is a guarantee within what the user asked."""
    from premo.units import QuantityError, parse_exact

    try:
        value = parse_exact(text, "length", model.length_unit, model.angle_unit).enclose()[0]
    except QuantityError as exc:
        raise PremoError(f"{option}: expected {exc}") from None
    if not value > 0 or not np.isfinite(value):
        raise PremoError(f"{option}: expected a positive length, got {text!r}")
    return value


def run_tolerances(args: argparse.Namespace) -> int:
    """Run ``premo design tolerances``."""
    from premo.design.tolerances import allocate_tolerances
    from premo.kinematics.chain import load_model

    chain = load_model(args.model)
    model = chain.model
    target = _length(args.target, model, "--target")
    params = [p.strip() for p in args.parameters.split(",") if p.strip()]
    cost = (
        {k: finite_float(v, "--cost") for k, v in pairs(args.cost, "--cost").items()}
        if args.cost
        else None
    )
    weights = (
        {k: finite_float(v, "--weights") for k, v in pairs(args.weights, "--weights").items()}
        if args.weights
        else None
    )
    alloc = allocate_tolerances(chain, target, params, _configs(args, chain), cost, weights)
    report = tolerances_report(alloc, target)
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
    else:
        _print_tolerances(model, target, alloc)
    figure(args, "design", "plot_tolerances", alloc)
    return 0


def tolerances_report(alloc: Any, target: float) -> dict[str, Any]:
    """The ``--json`` object of ``premo design tolerances`` (also a part of ``premo report``)
    for an allocation within ``target`` (model length unit)."""
    return {
        # null where there is no number: unconstrained (any value) or infeasible
        "tolerances": {
            n: (float(t) if np.isfinite(t) else None)
            for n, t in zip(alloc.names, alloc.tolerances, strict=True)
        },
        "unit": dict(zip(alloc.names, alloc.units, strict=True)),
        "cost": alloc.cost if np.isfinite(alloc.cost) else None,
        "verified": alloc.verified,
        "feasible": alloc.feasible,
        "unconstrained": list(alloc.unconstrained),
        "committed_error": alloc.committed,
        "budget_used": _finite(_share(alloc.committed, target)),
    }


def _print_tolerances(model: Any, target: float, alloc: Any) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(
        title=f"{model.name}: guaranteed tolerances for +/- {target:g} "
        f"{model.length_unit} on each axis"
    )
    table.add_column("parameter")
    table.add_column("tolerance (+/-)", justify="right")
    table.add_column("unit")
    for n, t, u in zip(alloc.names, alloc.tolerances, alloc.units, strict=True):
        table.add_row(n, "any" if np.isinf(t) else ("-" if np.isnan(t) else f"{t:.5g}"), u)
    console = Console()
    console.print(table)
    unit = model.length_unit
    used = _share(alloc.committed, target)
    if not alloc.feasible:
        why = (
            f"the model's other tolerances alone already allow a position error of "
            f"{alloc.committed:.4g} {unit}, {_percent(used)} of the target"
            if used > 1
            else f"the model's other tolerances use {_percent(used, 6)} of the target, and no "
            "positive tolerance could be verified"
        )
        print(
            f"infeasible: with {', '.join(alloc.names)} exact, {why}; no tolerance of these "
            f"parameters meets +/- {target:g} {unit}"
        )
        return
    if alloc.unconstrained:
        print(
            f"unconstrained: {', '.join(alloc.unconstrained)} do not move the tool at these "
            "configurations (verified over a span of 1e6 times their size; no tolerance needed)"
        )
    grow = alloc.sampled_violation_scale
    sampled = (
        f"sampling first breaks the target at {grow:.4f} times this box"
        if np.isfinite(grow)
        else "sampling finds no violation up to 1024 times this box"
    )
    console.print(
        f"cost sum c_i/t_i = {alloc.cost:.6g}; verified in interval arithmetic; {sampled}"
    )


def _share(used: float, budget: float) -> float:
    """``used / budget``; inf where a subnormal budget makes the share overflow."""
    with np.errstate(over="ignore"):
        return float(np.float64(used) / np.float64(budget))


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None  # JSON has no inf


def _percent(share: float, digits: int = 4) -> str:
    return f"{100 * share:.{digits}g} %" if share < 1e300 else "far more than 100 %"


def _print_resolution(args: argparse.Namespace, model: Any, accuracy: float, result: Any) -> int:
    report = resolution_report(model, args.accuracy, accuracy, result)
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
    else:
        from rich.console import Console

        from premo.cli.tables import resolution_table

        table = resolution_table(model, accuracy, result)
        Console().print(table)
        for line in _resolution_notes(model, accuracy, result):
            print(line)
    figure(args, "design", "plot_resolution", result, units=model.units, title=model.name)
    return 0


def resolution_report(model: Any, text: str, accuracy: float, result: Any) -> dict[str, Any]:
    """The ``--json`` object of ``premo design resolution`` (also a part of ``premo report``):
    ``text`` is the accuracy as written, ``accuracy`` the float the guarantee is within."""
    from premo.interval import Interval

    tol = result.tolerance()
    up = result.sampled_tolerance()
    counts = result.counts_per_revolution()
    bits = result.bits()
    cfgs = (
        np.stack([result.configs.lo, result.configs.hi], axis=-1)
        if isinstance(result.configs, Interval)
        else result.configs
    )

    def per_joint(values: Any, k: int, kind: type = float) -> dict[str, Any]:
        # null where there is no number: unconstrained (any error), infeasible, prismatic
        return {
            j: (kind(values[k, i]) if np.isfinite(values[k, i]) else None)
            for i, j in enumerate(result.joints)
        }

    return {
        "model": model.name,
        "units": model.units,
        # as the user wrote it (the nearest float); the guarantee holds within the float
        # below it when the decimal is no binary number
        "accuracy": _nearest_length(text, model),
        "feasible": bool(np.all(result.feasible)),
        "results": [
            {
                "config": np.asarray(cfgs[k]).tolist(),
                "feasible": bool(result.feasible[k]),
                "tolerance": per_joint(tol, k),
                "unit": result.unit,
                "unconstrained": [
                    j for i, j in enumerate(result.joints) if result.unconstrained[k, i]
                ],
                "counts_per_revolution": per_joint(counts, k, int),
                "bits": per_joint(bits, k, int),
                "sampled_upper_bound": per_joint(up, k),
                "committed_error": float(result.committed[k]),
                "budget_used": _finite(_share(float(result.committed[k]), accuracy)),
            }
            for k in range(len(tol))
        ],
    }


def _resolution_notes(model: Any, accuracy: float, result: Any) -> list[str]:
    """Why a configuration has no tolerance, and which joints need no encoder."""
    lines = []
    unit = model.length_unit
    bad = np.flatnonzero(~result.feasible)
    if bad.size:
        k = int(bad[np.argmax(result.committed[bad])])
        used = _share(float(result.committed[k]), accuracy)
        which = ", ".join(str(i + 1) for i in bad)
        reason = (
            f"the model's other tolerances alone already allow a position error of "
            f"{result.committed[k]:.4g} {unit}, {_percent(used)} of the +/- {accuracy:g} "
            f"{unit} budget"
            if used > 1
            else f"the model's other tolerances use {_percent(used, 6)} of the +/- "
            f"{accuracy:g} {unit} budget, and no positive tolerance could be verified"
        )
        lines.append(
            f"infeasible at {bad.size} of {len(result.feasible)} configuration(s) ({which}): "
            f"with {', '.join(result.joints)} exact, {reason} (configuration {k + 1}); "
            "no encoder meets this accuracy"
        )
    free = [j for i, j in enumerate(result.joints) if result.unconstrained[:, i].all()]
    if free:
        lines.append(
            f"unconstrained: {', '.join(free)} do not move the tool at these configurations "
            "(any joint error keeps the accuracy; no encoder needed)"
        )
    return lines
