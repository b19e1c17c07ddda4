"""``premo design inverse MODEL --unknowns "a=LO:HI,..." --target "x=LO:HI,..." --eps E``:
set-valued inverse kinematics (SIVIA, thesis 6.2) of a model file.

The paving runs with a progress line on stderr (not with ``--json``); Ctrl-C stops it after
the chunks in flight and reports the partial paving (:mod:`premo.cli.live`).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from premo.cli.configs import parse_configs
from premo.cli.live import PavingMonitor
from premo.cli.options import (
    cluster_options,
    exact_range,
    figure,
    joint_limits,
    pairs,
    quantity,
)
from premo.errors import PremoError

__all__ = ["register_inverse", "run_inverse"]


def register_inverse(sub: Any) -> None:
    """Add ``inverse`` to the sub-commands of ``premo design``."""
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
        help="search ranges, model units (or quantities: theta1=0 deg:90 deg; "
        "theta1=limits: the joint's limits in the model)",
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
    cluster_options(inv)
    inv.add_argument("--json", action="store_true", help="print a JSON object")
    inv.add_argument(
        "--plot",
        metavar="FILE",
        help="the paving zoomed to the solution set (first two unknowns; one unknown as "
        "intervals on a line) with sampled solutions",
    )
    inv.set_defaults(func=run_inverse)


def _kinds(chain: Any) -> Callable[[str], str]:
    """The kind (angle, length, number) of an unknown named on the command line."""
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

    return kind_of


def _ranges(
    text: str, option: str, kind_of: Any, model: Any, inward: bool = False
) -> dict[str, tuple[float, float]]:
    out: dict[str, tuple[float, float]] = {}
    for name, rng in pairs(text, option).items():
        parts = rng.split(":")
        if rng == "limits" and not inward and name in model.joint_names:
            out[name] = joint_limits(model, name, option)
            continue
        if len(parts) != 2:
            raise PremoError(f"{option}: expected {name}=LO:HI, got {name}={rng}")
        kind = kind_of(name)
        lo, hi = exact_range(parts[0], parts[1], kind, model, f"{option} {name}", inward)
        if lo > hi:
            raise PremoError(f"{option}: {name}: LO {lo:g} exceeds HI {hi:g}")
        out[name] = (lo, hi)
    return out


def _eps(text: str, names: list[str], kind_of: Callable[[str], str], model: Any) -> list[float]:
    """``--eps``: one width for unknowns of one kind, or one per unknown (``a=...,b=...``)."""
    if "=" in text:
        per = pairs(text, "--eps")
        missing = [n for n in names if n not in per]
        if missing or set(per) - set(names):
            raise PremoError(f"--eps: give one value per unknown ({', '.join(names)})")
        return [quantity(per[n], kind_of(n), model, f"--eps {n}") for n in names]
    kinds = {kind_of(n) for n in names}
    if len(kinds) > 1:
        raise PremoError(
            "--eps: unknowns of different kinds need one value each "
            f"({', '.join(f'{n}=...' for n in names)})"
        )
    return [quantity(text, kinds.pop(), model, "--eps")] * len(names)


def run_inverse(args: argparse.Namespace) -> int:
    """Run ``premo design inverse``."""
    from premo.design.inverse import solve_inverse
    from premo.kinematics.chain import load_model

    chain = load_model(args.model)
    model = chain.model
    kind_of = _kinds(chain)
    unknowns = _ranges(args.unknowns, "--unknowns", kind_of, model)
    # the search box outward (it holds every solution), the target inward (a box proven
    # inside it is inside the target written)
    target = _ranges(args.target, "--target", lambda _n: "length", model, inward=True)
    names = list(unknowns)
    eps = _eps(args.eps, names, kind_of, model)
    config = parse_configs(chain, [args.config]) if args.config else None
    if args.workers is not None and args.workers < 1:
        raise PremoError(f"--workers: expected a positive number, got {args.workers}")
    with PavingMonitor(show=not args.json) as monitor:
        paving = solve_inverse(
            chain,
            unknowns,
            target,
            eps,
            mode=args.mode,
            max_boxes=args.max_boxes,
            config=config,
            progress=None if args.json else monitor.progress,
            stop=monitor.stop,
            workers=args.workers,
            scheduler=args.scheduler,
        )
    report = paving.to_dict()
    if args.json:
        json.dump(report, sys.stdout)
        sys.stdout.write("\n")
    else:
        _print_paving(model, names, args.mode, paving)
    if args.plot:
        from premo.design.inverse import setup_inverse

        setup = setup_inverse(chain, unknowns, target, config)
        points = setup.sample(200_000, np.random.default_rng(0))
        figure(args, "design", "plot_paving", paving, names, points=points, units=setup.units)
    return 0


def _print_paving(model: Any, names: list[str], mode: str, paving: Any) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{model.name}: paving of {', '.join(names)} ({mode})")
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
