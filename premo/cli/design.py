"""``premo design ...``: precision design (thesis chapter 6).

``premo design resolution MODEL --accuracy "100 um" [--config V1,V2,...]... [--joints a,b]
[--weights a=1,b=2] [--config-box "a=LO:HI,..."] [--json] [--plot FILE]``: the coarsest joint
sensors that guarantee the accuracy at each configuration (or over a box of them).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from premo.cli.configs import parse_configs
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
        help="verify over a box of configurations; joints not named stay at 0",
    )
    res.add_argument("--joints", metavar="a,b,c", help="joints to synthesize (default: all)")
    res.add_argument("--weights", metavar="a=1,b=2", help="relative tolerances per joint")
    _cluster_options(res)
    res.add_argument("--json", action="store_true", help="print a JSON object")
    res.add_argument("--plot", metavar="FILE", help="bar chart of the tolerances (PNG, PDF...)")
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

    inv = sub.add_parser(
        "inverse",
        help="set-valued inverse kinematics: pave the unknowns for a target box",
        description="Pave the unknowns (joint values and/or model parameters) into inner "
        "boxes (every point reaches the target for every admissible nuisance value), "
        "boundary boxes and discarded ones (SIVIA, thesis 6.2).",
    )
    inv.add_argument("model", metavar="MODEL", help="model file (YAML)")
    inv.add_argument(
        "--unknowns",
        required=True,
        metavar="a=LO:HI,b=LO:HI",
        help="search ranges, model units (or quantities: theta1=0 deg:90 deg)",
    )
    inv.add_argument(
        "--target",
        required=True,
        metavar="x=LO:HI,y=LO:HI[,z=LO:HI]",
        help="target position box, model length unit (or quantities)",
    )
    inv.add_argument(
        "--eps",
        required=True,
        help='smallest box width, one quantity for all unknowns ("0.1 deg") or '
        'per unknown ("theta1=0.1 deg,l1=1 um")',
    )
    inv.add_argument(
        "--mode",
        choices=("plain", "contract", "centered"),
        default="plain",
        help="inclusion test: natural form, forward-backward contractor, or mean-value form",
    )
    inv.add_argument("--max-boxes", type=int, metavar="N", help="budget of evaluated boxes")
    inv.add_argument(
        "--config",
        metavar="V1,V2,...",
        help="values of the joints that are not unknowns (model units)",
    )
    _cluster_options(inv)
    inv.add_argument("--json", action="store_true", help="print a JSON object")
    inv.add_argument(
        "--plot",
        metavar="FILE",
        help="2-D paving of the first two unknowns with Monte Carlo solutions",
    )
    inv.set_defaults(func=run_inverse)


def _cluster_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--workers", type=int, metavar="N", help="run on a local Dask cluster of N worker processes"
    )
    group.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on an existing Dask cluster (tcp://host:8786)"
    )


def _floats(text: str, what: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise PremoError(f"{what}: expected comma-separated numbers, got {text!r}") from None


def _pairs(text: str, what: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        if "=" not in item:
            raise PremoError(f"{what}: expected NAME=VALUE items, got {item!r}")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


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
        for name, rng in _pairs(args.config_box, "--config-box").items():
            if name not in model.joint_names:
                raise PremoError(
                    f"--config-box: unknown joint {name!r}; joints are: "
                    f"{', '.join(model.joint_names)}"
                )
            parts = rng.split(":")
            if len(parts) != 2:
                raise PremoError(f"--config-box: expected {name}=LO:HI, got {name}={rng}")
            a, b = _floats(",".join(parts), "--config-box")
            if a > b:
                raise PremoError(f"--config-box: {name}: LO {a} exceeds HI {b}")
            k = model.joint_names.index(name)
            lo[k], hi[k] = a, b
        configs = Interval(lo[None, :], hi[None, :])
    joints = [j.strip() for j in args.joints.split(",")] if args.joints else None
    weights = None
    if args.weights:
        weights = {k: _float(v, "--weights") for k, v in _pairs(args.weights, "--weights").items()}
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


def _length(text: str, model: Any, option: str) -> float:
    from premo.kinematics.units import QuantityError, parse_quantity

    try:
        value = parse_quantity(text, "length", model.length_unit, model.angle_unit)
    except QuantityError as exc:
        raise PremoError(f"{option}: expected {exc}") from None
    if not value > 0:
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
        {k: _float(v, "--cost") for k, v in _pairs(args.cost, "--cost").items()}
        if args.cost
        else None
    )
    weights = (
        {k: _float(v, "--weights") for k, v in _pairs(args.weights, "--weights").items()}
        if args.weights
        else None
    )
    alloc = allocate_tolerances(chain, target, params, _configs(args, chain), cost, weights)
    report = {
        "tolerances": {n: float(t) for n, t in zip(alloc.names, alloc.tolerances, strict=True)},
        "unit": dict(zip(alloc.names, alloc.units, strict=True)),
        "cost": alloc.cost,
        "verified": alloc.verified,
    }
    if args.plot:
        from premo.cli.plotting import use_backend

        use_backend()
        from premo.viz.design import plot_tolerances

        plot_tolerances(alloc, args.plot)
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
        return 0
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
        table.add_row(n, f"{t:.5g}", u)
    console = Console()
    console.print(table)
    console.print(
        f"cost sum c_i/t_i = {alloc.cost:.6g}; verified in interval arithmetic; "
        f"sampling first breaks the target at {alloc.sampled_violation_scale:.4f} "
        "times this box"
    )
    return 0


def _float(text: str, option: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise PremoError(f"{option}: expected a number, got {text!r}") from None


def _print_resolution(args: argparse.Namespace, model: Any, accuracy: float, result: Any) -> int:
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
    report: dict[str, Any] = {
        "model": model.name,
        "units": model.units,
        "accuracy": accuracy,
        "results": [
            {
                "config": np.asarray(cfgs[k]).tolist(),
                "tolerance": {j: float(tol[k, i]) for i, j in enumerate(result.joints)},
                "unit": result.unit,
                "counts_per_revolution": {
                    j: (None if np.isnan(counts[k, i]) else int(counts[k, i]))
                    for i, j in enumerate(result.joints)
                },
                "bits": {
                    j: (None if np.isnan(bits[k, i]) else int(bits[k, i]))
                    for i, j in enumerate(result.joints)
                },
                "sampled_upper_bound": {
                    j: (None if not np.isfinite(up[k, i]) else float(up[k, i]))
                    for i, j in enumerate(result.joints)
                },
            }
            for k in range(len(tol))
        ],
    }
    if args.plot:
        from premo.cli.plotting import use_backend

        use_backend()
        from premo.viz.design import plot_resolution

        plot_resolution(result, args.plot, units=model.units, title=model.name)
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
        return 0
    from rich.console import Console

    from premo.cli.tables import resolution_table

    table = resolution_table(model, accuracy, result)
    Console().print(table)
    return 0


def _quantity(text: str, kind: str, model: Any, option: str) -> float:
    from premo.kinematics.units import QuantityError, parse_quantity

    try:
        return parse_quantity(text, kind, model.length_unit, model.angle_unit)  # type: ignore[arg-type]
    except QuantityError as exc:
        raise PremoError(f"{option}: expected {exc}") from None


def _ranges(text: str, option: str, kind_of: Any, model: Any) -> dict[str, tuple[float, float]]:
    out: dict[str, tuple[float, float]] = {}
    for name, rng in _pairs(text, option).items():
        parts = rng.split(":")
        if len(parts) != 2:
            raise PremoError(f"{option}: expected {name}=LO:HI, got {name}={rng}")
        kind = kind_of(name)
        lo, hi = (_quantity(p.strip(), kind, model, f"{option} {name}") for p in parts)
        if lo > hi:
            raise PremoError(f"{option}: {name}: LO {lo:g} exceeds HI {hi:g}")
        out[name] = (lo, hi)
    return out


def run_inverse(args: argparse.Namespace) -> int:
    """Run ``premo design inverse``."""
    from premo.design.inverse import solve_inverse
    from premo.kinematics.chain import load_model

    chain = load_model(args.model)
    model = chain.model

    def kind_of(name: str) -> str:
        if name in model.joint_names:
            return "angle" if model.joints[model.joint_names.index(name)].is_angular else "length"
        if name in chain.names:
            k = chain.parameters[chain.names.index(name)].kind
            return k if k in ("length", "angle") else "number"
        raise PremoError(
            f"--unknowns: unknown {name!r}: not a joint "
            f"({', '.join(model.joint_names)}) nor a parameter of the model"
        )

    unknowns = _ranges(args.unknowns, "--unknowns", kind_of, model)
    target = _ranges(args.target, "--target", lambda _n: "length", model)
    names = list(unknowns)
    if "=" in args.eps:
        per = _pairs(args.eps, "--eps")
        missing = [n for n in names if n not in per]
        if missing or set(per) - set(names):
            raise PremoError(f"--eps: give one value per unknown ({', '.join(names)})")
        eps = [_quantity(per[n], kind_of(n), model, f"--eps {n}") for n in names]
    else:
        kinds = {kind_of(n) for n in names}
        if len(kinds) > 1:
            raise PremoError(
                "--eps: unknowns of different kinds need one value each "
                f"({', '.join(f'{n}=...' for n in names)})"
            )
        eps = [_quantity(args.eps, kinds.pop(), model, "--eps")] * len(names)
    config = parse_configs(chain, [args.config]) if args.config else None
    if args.workers is not None and args.workers < 1:
        raise PremoError(f"--workers: expected a positive number, got {args.workers}")
    paving = solve_inverse(
        chain,
        unknowns,
        target,
        eps,
        mode=args.mode,
        max_boxes=args.max_boxes,
        config=config,
        progress=not args.json,
        workers=args.workers,
        scheduler=args.scheduler,
    )
    if args.plot:
        from premo.cli.plotting import use_backend
        from premo.design.inverse import setup_inverse

        use_backend()
        from premo.viz.design import plot_paving

        setup = setup_inverse(chain, unknowns, target, config)
        points = setup.sample(200_000, np.random.default_rng(0))
        plot_paving(paving, names, args.plot, points, units=setup.units)
    report = paving.to_dict()
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
        return 0
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{model.name}: paving of {', '.join(names)} ({args.mode})")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("boxes evaluated", str(paving.evaluated))
    table.add_row(
        "inner / boundary / outer", f"{paving.n_inner} / {paving.n_boundary} / {paving.outer}"
    )
    table.add_row("inner volume", f"{paving.inner_volume:.6g}")
    table.add_row("boundary volume", f"{paving.boundary_volume:.6g}")
    big = paving.largest_inner_box()
    if big is not None:
        for i, n in enumerate(names):
            table.add_row(f"largest inner box: {n}", f"[{big.lo[i]:.6g}, {big.hi[i]:.6g}]")
            table.add_row(f"  resolution rule side/4: {n}", f"{(big.hi[i] - big.lo[i]) / 4:.4g}")
    table.add_row("seconds", f"{paving.seconds:.3f}")
    Console().print(table)
    if paving.interrupted or paving.budget_exhausted:
        Console(stderr=True).print("stopped early: unprocessed boxes are kept as boundary")
    return 0
