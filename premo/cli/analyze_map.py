"""``premo analyze --grid`` (a precision map of the workspace) and ``premo analyze
--gaussian`` (the first-order Gaussian box beside the guarantee and Monte Carlo).

::

    premo analyze MODEL --grid a=LO:HI:N[,b=LO:HI:N] [--config BASE] [--accuracy "50 um"]
                  [--orientation] [--axes xy] [--workers N | --scheduler ADDR]
                  [--plot map.png] [--json]
    premo analyze MODEL --gaussian [--config ...]... [--mc N] [--json]

Grid ends are in the model's units or quantities (``theta2=-90 deg:90 deg:100``); joints
not swept stay at ``--config`` (one configuration) or 0. The maths is
:mod:`premo.analysis.grid` and :mod:`premo.analysis.gaussian`, the figure
:mod:`premo.viz.precision_map`.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any, Literal

import numpy as np

from premo.cli.options import cluster_options, joint_limits, quantity
from premo.errors import PremoError

#: Monte Carlo samples of ``--gaussian`` when ``--mc`` is not given
GAUSSIAN_MC = 10_000


def add_options(parser: argparse.ArgumentParser) -> None:
    """The options of the map and of the Gaussian comparison on ``premo analyze``."""
    parser.add_argument(
        "--grid",
        default=None,
        metavar="a=LO:HI:N,...",
        help="precision map: sweep one or two joints over N values each (model units or "
        "quantities; a=limits:N sweeps the joint's limits), the others at --config or 0",
    )
    parser.add_argument(
        "--accuracy",
        default=None,
        metavar="Q",
        help="with --grid: the required accuracy (a length such as '50 um', or an angle with "
        "--orientation); the configurations where it is guaranteed are marked",
    )
    parser.add_argument(
        "--orientation",
        action="store_true",
        help="with --grid: map the orientation-error angle instead of the position error",
    )
    parser.add_argument(
        "--axes",
        default=None,
        metavar="PLANE",
        help="with --grid --plot: the workspace plane, xy, xz or yz (default: the two axes "
        "the nominal tool positions spread over most)",
    )
    cluster_options(parser)
    parser.add_argument(
        "--gaussian",
        action="store_true",
        help="first-order Gaussian box (each tolerance as +/- 3 sigma) next to the guaranteed "
        f"box and the Monte Carlo hull (--mc, default {GAUSSIAN_MC})",
    )


def wants(args: argparse.Namespace) -> bool:
    """Whether the command is a map or a Gaussian comparison; options that belong to them
    given without them are refused (nothing is silently ignored)."""
    if args.grid is not None and args.gaussian:
        raise PremoError("give either --grid or --gaussian, not both")
    if args.grid is None:
        for option, given in (
            ("--accuracy", args.accuracy is not None),
            ("--orientation", args.orientation),
            ("--axes", args.axes is not None),
            ("--workers", args.workers is not None),
            ("--scheduler", args.scheduler is not None),
        ):
            if given:
                raise PremoError(f"{option}: only with --grid")
    if args.gaussian and args.plot:
        raise PremoError("--plot: not with --gaussian (the comparison is a table)")
    return bool(args.grid is not None or args.gaussian)


def run(
    args: argparse.Namespace,
    chain: Any,
    method: str,
    configs: Any,
    subdivide: Any,
    samples: int | None,
) -> int:
    """``premo analyze --grid`` or ``--gaussian``, after the common options are read."""
    from premo.analysis.bounds import bounds

    if args.grid is not None:
        if subdivide:
            raise PremoError("--subdivide: not with --grid")
        if samples is not None:
            raise PremoError("--mc: not with --grid")
        if configs is not None and len(configs.model) != 1:
            raise PremoError(
                f"--config: with --grid, at most one (the values of the joints not swept); "
                f"got {len(configs.model)}"
            )
        base = None if configs is None else configs.model[0]
        return run_grid(args, chain, method, base)
    b = bounds(chain, configs, method=method, subdivide=subdivide)
    return run_gaussian(args, chain, b, samples)


def _axes(text: str, chain: Any) -> list[Any]:
    from premo.analysis.grid import GridAxis

    model = chain.model
    out = []
    for item in text.split(","):
        name, sep, spec = item.partition("=")
        name = name.strip()
        parts = spec.split(":")
        if parts[0].strip() == "limits" and len(parts) == 2:
            parts = ["limits", "", parts[1]]
        if not sep or len(parts) != 3:
            raise PremoError(
                f"--grid: expected NAME=LO:HI:N or NAME=limits:N items, got {item.strip()!r}"
            )
        if name not in model.joint_names:
            raise PremoError(
                f"--grid: unknown joint {name!r}; joints are: {', '.join(model.joint_names)}"
            )
        kind = "angle" if model.joints[model.joint_names.index(name)].is_angular else "length"
        if parts[0] == "limits":
            lo, hi = joint_limits(model, name, "--grid")
        else:
            lo = quantity(parts[0], kind, model, f"--grid {name} LO")
            hi = quantity(parts[1], kind, model, f"--grid {name} HI")
        if lo > hi:
            raise PremoError(f"--grid {name}: LO {lo:g} exceeds HI {hi:g}")
        try:
            n = int(parts[2].strip())
        except ValueError:
            raise PremoError(f"--grid {name}: N must be a whole number, got {parts[2]!r}") from None
        if n < 1 or (n == 1) != (lo == hi):
            raise PremoError(f"--grid {name}: N must be >= 2 (1 only when LO = HI), got {n}")
        out.append(GridAxis(name, lo, hi, n))
    if not 1 <= len(out) <= 2:
        raise PremoError(f"--grid: one or two joints, got {len(out)}")
    return out


def _plane(text: str | None, nominal: np.ndarray) -> str:
    from premo.viz.precision_map import AXES

    if text is None:
        spread = np.ptp(nominal, axis=0)
        i, j = sorted(np.argsort(-spread, kind="stable")[:2])
        return "xyz"[i] + "xyz"[j]
    if text not in AXES:
        raise PremoError(f"--axes: expected one of {', '.join(AXES)}, got {text!r}")
    return text


def _mapper(args: argparse.Namespace) -> Any:
    if args.workers is None and args.scheduler is None:
        return None
    if args.workers is not None and args.workers < 1:
        raise PremoError(f"--workers: expected a positive number, got {args.workers}")
    from premo.design.distributed import map_distributed

    def mapper(func: Any, items: list[Any]) -> list[Any]:
        return map_distributed(func, items, workers=args.workers, scheduler=args.scheduler)

    return mapper


def run_grid(args: argparse.Namespace, chain: Any, method: str, base: Any) -> int:
    """Compute, print and plot the precision map."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from premo.analysis.grid import precision_map
    from premo.units import parse_exact

    model = chain.model
    axes = _axes(args.grid, chain)
    quantity_name = "orientation" if args.orientation else "position"
    accuracy = None
    if args.accuracy is not None:
        kind: Literal["angle", "length"] = "angle" if args.orientation else "length"
        quantity(args.accuracy, kind, model, "--accuracy")  # the option's one-line errors
        # exact, in internal units (rad), rounded down: a bound marked guaranteed is then
        # within what was written
        exact = parse_exact(args.accuracy.strip(), kind, model.length_unit, model.angle_unit)
        accuracy = exact.enclose()[0]
        if not accuracy > 0:
            raise PremoError(f"--accuracy: expected a value > 0, got {args.accuracy!r}")
    if args.axes is not None:
        _plane(args.axes, np.zeros((1, 3)))
    mapper = _mapper(args)
    total = int(np.prod([a.n for a in axes]))
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=Console(file=sys.stderr),
        transient=True,
        disable=args.json or total <= 2000,
    ) as bar:
        task = bar.add_task("precision map", total=total)
        pmap = precision_map(
            chain,
            axes,
            base,
            quantity=quantity_name,
            accuracy=accuracy,
            method=method,
            mapper=mapper,
            progress=lambda done, _n: bar.update(task, completed=done),
        )
    units = dict(model.units)
    if args.json:
        out = {"model": model.name, "units": units, "map": pmap.to_dict(model.length_unit)}
        json.dump(out, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        _print_map(model, pmap)
    if args.plot:
        from premo.cli.options import figure

        plane = _plane(args.axes, pmap.nominal)
        for j in model.joints:
            units[f"joint:{j.name}"] = model.angle_unit if j.is_angular else model.length_unit
        figure(args, "precision_map", "plot_precision_map", pmap, units, plane, model.name)
    return 0


def _print_map(model: Any, pmap: Any) -> None:
    from premo.viz.scale import angle_unit, length_unit

    unit = model.length_unit if pmap.quantity == "position" else "rad"
    largest = float(pmap.bound.max())
    pick = length_unit if pmap.quantity == "position" else angle_unit
    f, shown = pick(largest, unit)
    grid = " x ".join(f"{a.name} {a.lo:g}..{a.hi:g} ({a.n})" for a in pmap.axes)
    print(f"{model.name}: precision map over {grid}, method {pmap.method}")
    print(
        f"guaranteed {pmap.quantity} error bound ({shown}): min {f * pmap.bound.min():.4g}, "
        f"max {f * pmap.bound.max():.4g} over {pmap.bound.size} configurations "
        f"({pmap.seconds:.2f} s)"
    )
    if pmap.accuracy is not None:
        good = int(pmap.guaranteed.sum())
        print(
            f"accuracy {f * pmap.accuracy:.4g} {shown} guaranteed at {good} of "
            f"{pmap.bound.size} configurations ({100.0 * good / pmap.bound.size:.1f} %)"
        )


def run_gaussian(args: argparse.Namespace, chain: Any, b: Any, samples: int | None) -> int:
    """The Gaussian box next to the guaranteed box and the Monte Carlo hull."""
    from premo.analysis.gaussian import SIGMAS, gaussian_position
    from premo.analysis.montecarlo import check_bounds

    g = gaussian_position(chain, b.configs)
    # every sample kept: each is checked against the Gaussian box
    mc = check_bounds(chain, b, samples or GAUSSIAN_MC, 0, keep=2**62)
    missed = g.outside(mc.points)
    model = chain.model
    rows = []
    for i in range(len(b.configs)):
        rows.append(
            {
                "config": b.configs[i].tolist(),
                "guaranteed": {"lo": b.position.lo[i].tolist(), "hi": b.position.hi[i].tolist()},
                "monte_carlo": {
                    "samples": int(mc.samples),
                    "outside_guaranteed": int(mc.outside[i]),
                    "hull": {"lo": mc.hull_lo[i].tolist(), "hi": mc.hull_hi[i].tolist()},
                    "outside_gaussian": int(missed[i]),
                },
                "gaussian": g.to_dict()[i],
            }
        )
    if args.json:
        out = {"model": model.name, "units": dict(model.units), "sigmas": SIGMAS, "results": rows}
        json.dump(out, sys.stdout, indent=1)
        sys.stdout.write("\n")
        return 0
    _print_gaussian(model, rows)
    return 0


def _print_gaussian(model: Any, rows: list[dict[str, Any]]) -> None:
    from rich.console import Console
    from rich.table import Table

    from premo.viz.scale import length_unit

    console = Console(file=sys.stdout, width=max(110, Console(file=sys.stdout).width))
    for row in rows:
        config = ", ".join(f"{v:.6g}" for v in row["config"]) or "(no joints)"
        mc = row["monte_carlo"]
        centre = np.asarray(row["gaussian"]["mean"])
        boxes = [
            np.array([box["lo"], box["hi"]]) - centre
            for box in (row["guaranteed"], mc["hull"], row["gaussian"]["box"])
        ]
        f, shown = length_unit(float(np.max(np.abs(boxes[0]))), model.length_unit)
        table = Table(
            title=f"{model.name} at ({config}): tool point minus the Gaussian mean ({shown})",
            caption=f"3-sigma box: first-order Gaussian, each tolerance as +/- 3 sigma "
            f"(thesis eq. 3.8); {mc['outside_gaussian']} of {mc['samples']} Monte Carlo "
            f"samples (corners included) lie outside it, {mc['outside_guaranteed']} outside "
            "the guaranteed box",
        )
        table.add_column("axis")
        table.add_column(f"mean ({model.length_unit})", justify="right")
        for col in ("guaranteed", "Monte Carlo hull", "3-sigma box", "3-sigma / hull"):
            table.add_column(col, justify="right")
        for k, axis in enumerate("xyz"):
            cells = [f"[{f * b[0, k]:.4g}, {f * b[1, k]:.4g}]" for b in boxes]
            hull, gauss = boxes[1][:, k], boxes[2][:, k]
            ratio = f"{np.ptp(gauss) / np.ptp(hull):.3f}" if np.ptp(hull) > 0 else "-"
            table.add_row(axis, f"{centre[k]:.8g}", *cells, ratio)
        console.print(table)
