"""``premo analyze``: guaranteed pose bounds, their Monte Carlo check and the error ranking.

::

    premo analyze [MODEL] [--config V1,V2,...]... [--method METHOD] [--subdivide NAME=K]...
                  [--mc N] [--split K] [--json] [--plot FILE]
    premo analyze MODEL --grid a=LO:HI:N[,b=LO:HI:N] [--accuracy Q] ...   (precision map)
    premo analyze MODEL --gaussian [--config ...]... [--mc N]    (Gaussian comparison)

Without MODEL the bundled XY-theta stage with its fixture stack-up (thesis section 5.5) is
analysed. Configurations are in the model's units (``--config 10,10,90`` or with units,
``--config "10 mm,1 cm,pi/2 rad"``); without ``--config`` the model's own configurations.
The human output prints the bounds with their units, the Monte Carlo check (``--mc``) and
the sensitivity ranking; ``--json`` prints one JSON object (the contract in the README) and
nothing else on stdout. Bad input raises :class:`premo.errors.PremoError` (one line on
stderr, exit status 2).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from premo.errors import PremoError

if TYPE_CHECKING:
    from premo.analysis.montecarlo import BoundsCheck
    from premo.analysis.truehull import NearHull

#: parameter vectors per Monte Carlo batch above which a progress bar is shown
MC_CHUNK = 20_000


def register(subparsers: Any) -> None:
    """Add the ``analyze`` command."""
    from premo.analysis.methods import DEPRECATED_METHODS, METHODS

    parser = subparsers.add_parser(
        "analyze",
        help="guaranteed end-effector pose bounds of a model, with Monte Carlo check",
        description="Guaranteed (interval) bounds on the end-effector pose of a manipulator "
        "whose parameters are known to within tolerances, a Monte Carlo check of the bounds "
        "and a ranking of the error sources. Without MODEL, the bundled XY-theta stage with "
        "its fixture stack-up is analysed.",
    )
    parser.add_argument("model", nargs="?", metavar="MODEL", help="model file (YAML)")
    parser.add_argument(
        "--config",
        action="append",
        default=None,
        metavar="V1,V2,...",
        help="a configuration, one value per joint in the model's units (quantities with "
        "units such as '90 deg' allowed); repeat for several; default: the model's own",
    )
    parser.add_argument(
        "--method",
        default="auto",
        metavar="METHOD",
        help=f"bounding method: {', '.join(METHODS)} (default auto; the old names "
        f"{', '.join(DEPRECATED_METHODS)} still work)",
    )
    parser.add_argument(
        "--subdivide",
        action="append",
        default=None,
        metavar="NAME=K",
        help="split parameter NAME (or every parameter under a prefix such as 'theta.axis') "
        "into K parts before bounding; repeatable",
    )
    parser.add_argument(
        "--mc",
        default=None,
        metavar="N",
        help="check the bounds with N uniform Monte Carlo samples plus the box corners",
    )
    parser.add_argument(
        "--split",
        default="3",
        metavar="K",
        help="parts per parameter for the sensitivity ranking (default 3; 0 skips it)",
    )
    parser.add_argument(
        "--target-overestimation",
        default=None,
        metavar="X",
        help="with --method auto: refine until each coordinate's bound is within X (> 1) "
        "times the near-true hull's width (default 1.005)",
    )
    parser.add_argument(
        "--budget",
        default=None,
        metavar="TIME",
        help="with --method auto: also stop refining after TIME per configuration (such as "
        "'50 ms'; a bare number is seconds); the bound then depends on machine load, while "
        "the default work budget is deterministic",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", default=None, metavar="FILE", help="write a figure (PNG, ...)")
    from premo.cli.analyze_map import add_options

    add_options(parser)
    parser.set_defaults(func=run_analyze)


# ----------------------------------------------------------------------------- parsing
def parse_configs(chain: Any, texts: list[str] | None) -> Any:
    """``--config`` strings to configurations (``None``: none given); see
    :func:`premo.cli.configs.parse_configs`."""
    from premo.cli.configs import parse_configs as parse

    return parse(chain, texts)


def parse_subdivide(texts: list[str] | None) -> dict[str, int] | None:
    """``--subdivide NAME=K`` strings to a mapping (names are checked by the chain)."""
    if not texts:
        return None
    out: dict[str, int] = {}
    for text in texts:
        name, sep, k = text.partition("=")
        if not sep or not name.strip():
            raise PremoError(f"--subdivide {text!r}: expected NAME=K, e.g. theta.value=3")
        out[name.strip()] = _positive_int(k, f"--subdivide {text!r}: K")
    return out


def _positive_int(text: str, what: str, allow_zero: bool = False) -> int:
    try:
        value = int(str(text).strip())
    except ValueError:
        raise PremoError(f"{what} must be a whole number, got {text!r}") from None
    if value < (0 if allow_zero else 1):
        raise PremoError(f"{what} must be {'>= 0' if allow_zero else '>= 1'}, got {value}")
    return value


def _refine_options(args: argparse.Namespace, method: str) -> dict[str, tuple[float, str]]:
    """``--target-overestimation`` and ``--budget`` as keywords of
    :func:`premo.analysis.bounds.bounds` (``target``, ``time_budget``), each with its
    option's name; refused with another method than ``auto``."""
    out: dict[str, tuple[float, str]] = {}
    if args.target_overestimation is not None:
        text = args.target_overestimation
        try:
            target = float(str(text).strip())
        except ValueError:
            target = math.nan
        if not (math.isfinite(target) and target > 1.0):
            raise PremoError(f"--target-overestimation: expected a number > 1, got {text!r}")
        out["target"] = (target, "--target-overestimation")
    if args.budget is not None:
        from premo.units.physics import parse_si

        seconds = parse_si(str(args.budget), "s", "--budget")
        if not seconds > 0:
            raise PremoError(f"--budget: expected a time > 0, got {args.budget!r}")
        out["time_budget"] = (seconds, "--budget")
    for _, option in out.values():
        if method != "auto":
            raise PremoError(f"{option}: only with --method auto, not {method}")
    return out


# ----------------------------------------------------------------------------- the command
def run_analyze(args: argparse.Namespace) -> int:
    """Bound, check and rank; print a report or JSON; optionally plot."""
    import premo
    from premo.analysis.bounds import DEPRECATED_METHODS, METHODS, bounds
    from premo.kinematics.model import bundled_model_path

    method = args.method
    if method in DEPRECATED_METHODS:
        method = DEPRECATED_METHODS[method]
        print(f"premo: note: --method {args.method} is deprecated, use {method}", file=sys.stderr)
    elif method not in METHODS:
        raise PremoError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    mc_samples = _positive_int(args.mc, "--mc N") if args.mc is not None else None
    refine = _refine_options(args, method)
    split = _positive_int(args.split, "--split K", allow_zero=True)
    path = args.model if args.model is not None else str(bundled_model_path())
    chain = premo.load_model(path)
    configs = parse_configs(chain, args.config)
    subdivide = parse_subdivide(args.subdivide)
    if subdivide:
        chain.select(list(subdivide))  # unknown names: a PremoError naming the parameters
    from premo.cli import analyze_map

    if analyze_map.wants(args):
        if refine:
            raise PremoError(f"{next(iter(refine.values()))[1]}: not with --grid or --gaussian")
        return analyze_map.run(args, chain, method, configs, subdivide, mc_samples)
    target, budget = (refine[k][0] if k in refine else None for k in ("target", "time_budget"))
    b = bounds(
        chain, configs, method=method, subdivide=subdivide, target=target, time_budget=budget
    )
    mc = near = None
    if mc_samples is not None:
        from premo.analysis.truehull import near_hull

        mc = _run_monte_carlo(chain, b, mc_samples)
        near = near_hull(chain, b.configs)
    sens = None
    if split > 0 and (not args.json or args.plot):
        from premo.analysis.sensitivity import sensitivity

        sens = sensitivity(chain, b.configs, k=split)
    if args.json:
        json.dump(analysis_report(chain, b, mc, near), sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        _print_report(chain, path, b, mc, sens, near)
    if args.plot:
        # after the report: a figure that cannot be written must not take the report along
        from premo.cli.plotfile import write_plot
        from premo.cli.plotting import use_backend

        sys.stdout.flush()
        use_backend()
        from premo.viz.forward import plot_analysis

        points = None if mc is None else mc.points
        units, title = chain.model.units, chain.model.name
        write_plot(args.plot, plot_analysis, b, points, sens, units=units, title=title)
        if not args.json:
            print(f"figure written to {args.plot}")
    return 0


def _run_monte_carlo(chain: Any, b: Any, samples: int) -> BoundsCheck:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    from premo.analysis.montecarlo import check_bounds

    console = Console(file=sys.stderr)
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=True,
        disable=samples <= MC_CHUNK,
    ) as bar:
        task = bar.add_task("Monte Carlo", total=samples)
        return check_bounds(chain, b, samples, 0, lambda k: bar.advance(task, k), MC_CHUNK)


def _nested(a: npt.NDArray[np.float64]) -> Any:
    return np.asarray(a, dtype=float).tolist()


def _ratios(ratio: npt.NDArray[np.float64]) -> list[list[float | None]]:
    return [[None if not math.isfinite(v) else float(v) for v in row] for row in ratio]


def _overestimation(mc: BoundsCheck, position: Any) -> list[list[float | None]]:
    """``bound width / hull width`` per configuration and axis; ``None`` where the hull is
    flat (:func:`premo.analysis.montecarlo.overestimation`)."""
    return _ratios(mc.overestimation(position))


def _near_entry(near: NearHull, b: Any, i: int) -> dict[str, Any]:
    """The ``near_hull`` object of configuration ``i``: the near-true hull and the bound's
    overestimation against it (``null`` where the hull is flat)."""
    over = _ratios(near.overestimation(b)[i : i + 1])[0]
    return {
        "position": {"lo": _nested(near.position.lo[i]), "hi": _nested(near.position.hi[i])},
        "orientation_error": {
            "lo": _nested(near.orientation_error.lo[i]),
            "hi": _nested(near.orientation_error.hi[i]),
        },
        "overestimation": {"position": over[:3], "orientation_error": over[3:]},
    }


def analysis_report(
    chain: Any, b: Any, mc: BoundsCheck | None, near: NearHull | None = None
) -> dict[str, Any]:
    """The ``--json`` object: ``{"model", "units", "results": [...]}`` (see the README).

    Lengths in the model's length unit; orientation errors in rad; ``volume`` in length
    unit cubed; ``overestimation`` entries ``null`` where the sample hull is flat.
    ``near_hull`` (with ``--mc``, else ``null``): the near-true hull
    (:func:`premo.analysis.truehull.near_hull`) and the bound's overestimation against it,
    per coordinate of the position and the orientation error.
    """
    over = _overestimation(mc, b.position) if mc is not None else None
    results = []
    for i in range(b.configs.shape[0]):
        entry: dict[str, Any] = {
            "config": _nested(b.configs[i]),
            "method": b.method,
            "nominal": {"transform": _nested(b.nominal[i])},
            "bounds": {
                "transform": {
                    "lo": _nested(b.transform.lo[i]),
                    "hi": _nested(b.transform.hi[i]),
                },
                "position": {"lo": _nested(b.position.lo[i]), "hi": _nested(b.position.hi[i])},
                "orientation_error": {
                    "lo": _nested(b.orientation_error.lo[i]),
                    "hi": _nested(b.orientation_error.hi[i]),
                    "unit": "rad",
                },
                "volume": float(b.volume[i]),
            },
            "monte_carlo": None,
        }
        if mc is not None and over is not None:
            entry["monte_carlo"] = {
                "samples": int(mc.samples),
                "outside": int(mc.outside[i]),
                "hull": {"lo": _nested(mc.hull_lo[i]), "hi": _nested(mc.hull_hi[i])},
                "overestimation": over[i],
            }
        if near is not None:
            entry["near_hull"] = _near_entry(near, b, i)
        results.append(entry)
    return {"model": chain.model.name, "units": dict(chain.model.units), "results": results}


# ----------------------------------------------------------------------------- human output
def _g(x: float) -> str:
    return f"{x:.6g}"


def _iv(lo: float, hi: float) -> str:
    return f"[{_g(lo)}, {_g(hi)}]"


def _print_report(
    chain: Any,
    path: str,
    b: Any,
    mc: BoundsCheck | None,
    sens: Any,
    near: NearHull | None = None,
) -> None:
    from rich.console import Console

    model = chain.model
    length, angle = model.length_unit, model.angle_unit
    console = Console(file=sys.stdout, width=max(110, Console(file=sys.stdout).width))
    console.print(
        f"[bold]{model.name}[/bold] ({path}): method {b.method}, {b.configs.shape[0]} "
        f"configuration(s), {chain.n_parameters} parameters, {b.seconds * 1e3:.1f} ms"
    )
    joint_units = [angle if j.is_angular else length for j in model.joints]
    if joint_units:
        console.print(f"configurations in {', '.join(joint_units)}")
    head = f"config ({', '.join(model.joint_names)})" if model.joints else "config"
    # a model of fixtures alone has one configuration, the empty one
    rows = [", ".join(_g(v) for v in c) or "(no joints)" for c in b.configs]
    for table in _bound_tables(b, head, rows, length):
        console.print(table)
    if mc is not None:
        console.print(_check_table(mc, b, head, rows, near))
        if np.any(mc.outside > 0):
            console.print("[bold red]samples outside the bound: please report this[/bold red]")
    if sens is not None and sens.sources:
        console.print(_sources_table(sens, length))


def _bound_tables(b: Any, head: str, rows: list[str], length: str) -> list[Any]:
    """The position and the orientation-error bounds, one row per configuration."""
    from rich.table import Table

    pos = Table(title=f"Guaranteed position bounds ({length})")
    pos.add_column(head)
    for c in ("x", "y", "z"):
        pos.add_column(c, justify="right")
    pos.add_column(f"volume ({length}^3)", justify="right")
    p, o = b.position, b.orientation_error
    for i, row in enumerate(rows):
        pos.add_row(row, *(_iv(p.lo[i, k], p.hi[i, k]) for k in range(3)), _g(float(b.volume[i])))
    ori = Table(title="Guaranteed orientation error bounds (rad, rotation vector of R R_nom^T)")
    ori.add_column(head)
    for c in ("about x", "about y", "about z"):
        ori.add_column(c, justify="right")
    for i, row in enumerate(rows):
        ori.add_row(row, *(_iv(o.lo[i, k], o.hi[i, k]) for k in range(3)))
    return [pos, ori]


def _check_table(
    mc: BoundsCheck, b: Any, head: str, rows: list[str], near: NearHull | None = None
) -> Any:
    """The Monte Carlo check: samples outside and overestimation per configuration, against
    the sample hull and (``near``) against the near-true hull."""
    from rich.table import Table

    over = _overestimation(mc, b.position)
    near_over = _ratios(near.overestimation(b)) if near is not None else None
    caption = (
        "overestimation = bound width / sample-hull width (an upper estimate that flatters "
        "a loose bound: samples miss the extremes); - where the hull is flat"
    )
    if near_over is not None:
        caption += "; near: against the near-true hull (searched extremes; rx ry rz: orientation)"
    check = Table(
        title=f"Monte Carlo check ({mc.samples} samples per configuration, incl. corners)",
        caption=caption,
    )
    check.add_column(head)
    check.add_column("outside", justify="right")
    for c in ("x", "y", "z"):
        check.add_column(f"over. {c}", justify="right")
    if near_over is not None:
        for c in ("x", "y", "z", "rx", "ry", "rz"):
            check.add_column(f"near {c}", justify="right")
    for i, row in enumerate(rows):
        ok = "0" if mc.outside[i] == 0 else f"[bold red]{int(mc.outside[i])}[/bold red]"
        cells = [*over[i], *(near_over[i] if near_over is not None else [])]
        check.add_row(row, ok, *("-" if v is None else f"{v:.4f}" for v in cells))
    return check


def _sources_table(sens: Any, length: str) -> Any:
    """The error sources, ranked."""
    from rich.table import Table

    st = Table(
        title=f"Error sources, ranked (each split alone into {sens.k} parts, natural extension)",
        caption=f"reduction of the position-bound {sens.size_label}, mean over "
        f"configurations; first order = sum |J_j| w_j over x, y, z ({length})",
    )
    st.add_column("rank", justify="right")
    st.add_column("source")
    st.add_column("parameters", justify="right")
    st.add_column("reduction", justify="right")
    st.add_column(f"first order ({length})", justify="right")
    for r, s in enumerate(sens.sources, start=1):
        st.add_row(
            str(r),
            s.name,
            str(len(s.parameters)),
            f"{100 * s.mean_reduction:.1f} %",
            _g(s.mean_first_order),
        )
    return st
