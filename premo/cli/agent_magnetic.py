"""``premo agent magnetic``: drive a magnetic micro-agent with a magnet on an xy-theta stage.

Thesis 7.7.2: forces from magpylib, the equilibria of the vertical or horizontal pole
arrangement, a quasi-static drive along a path with stiction (tracking error, snaps, the
time the agent is lost), the largest speed at which it still follows, and the agent
position error that the stage model's own tolerances guarantee.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from premo.cli.agent_options import emit
from premo.cli.options import figure
from premo.errors import PremoError

__all__ = ["register_magnetic", "run_magnetic"]


def register_magnetic(sub: Any) -> None:
    """Add ``magnetic`` to the ``premo agent`` sub-commands."""
    p = sub.add_parser(
        "magnetic",
        help="magnet-driven agent: equilibria, drive along a path, stage precision",
        description="A magnetic micro-agent pulled by a driver magnet on an xy-theta stage "
        "(thesis 7.7.2).",
    )
    p.add_argument(
        "agent", nargs="?", metavar="AGENT", help="magnetic agent YAML file (default: built in)"
    )
    p.add_argument(
        "--arrangement",
        choices=("vertical", "horizontal"),
        help="pole arrangement (default: the file's, else vertical)",
    )
    p.add_argument(
        "--path",
        default="figure8",
        metavar="FILE|figure8",
        help="CSV of way points 'x [unit]','y [unit]'[,'theta [unit]'], or figure8 (default)",
    )
    p.add_argument("--speed", default="1", metavar="V", help="driver speed (mm/s if bare; 1)")
    p.add_argument(
        "--stage", metavar="MODEL", help="stage model file (default: the bundled xy-theta stage)"
    )
    p.add_argument(
        "--grid",
        type=int,
        default=41,
        metavar="N",
        help="force map points per side (41; fewer is faster and coarser)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    p.set_defaults(func=run_magnetic)


def _setup(args: argparse.Namespace) -> Any:
    from premo.microagent.magnetic import MagneticSetup
    from premo.microagent.magnetic_file import load_magnetic

    setup = load_magnetic(args.agent) if args.agent else MagneticSetup()
    return setup.with_arrangement(args.arrangement) if args.arrangement else setup


def _path(args: argparse.Namespace, arena: float) -> tuple[np.ndarray, np.ndarray]:
    from premo.microagent.magnetic_drive import figure8
    from premo.microagent.magnetic_file import read_path_csv

    if args.path == "figure8":
        points = figure8()
        if np.abs(points).max() > arena / 2:
            raise PremoError(f"--path figure8: the 10 mm figure-8 leaves the {arena:g} m arena")
        return points, np.zeros(len(points))
    return read_path_csv(args.path, arena)


def _report(result: dict[str, Any]) -> list[str]:
    from premo.microagent.magnetic_drive import SPEED_RANGE

    d, eq = result["drive"], result["equilibria"]
    lines = [
        f"{result['arrangement']} poles, path {result['path']}, {result['speed_m_s'] * 1e3:g} mm/s"
    ]
    for e in eq:
        lines.append(
            f"equilibrium at ({e['x_m'] * 1e3:+.3f}, {e['y_m'] * 1e3:+.3f}) mm from the axis"
            + ("" if e["box_m"] else " (force map only, not proven by magpylib's force)")
            + f", pull {e['pull_N'] * 1e3:.3g} mN, friction limit {e['friction_N'] * 1e3:.3g} mN"
        )
    if not eq:
        lines.append("no stable equilibrium: the driver's field holds the agent nowhere")
    lines.append(
        "followed to the end"
        if d["followed"]
        else f"lost at t = {d['lost_at_s']:.4g} s (of {d['duration_s']:.4g} s)"
    )
    lines.append(
        f"tracking error: max {d['max_error_m'] * 1e6:.4g} um, rms {d['rms_error_m'] * 1e6:.4g} um"
    )
    for j in d["jumps"]:
        lines.append(
            f"snap at t = {j['t_s']:.4g} s: minimum {j['from']} -> {j['to']}, "
            f"agent travel {j['travel_m'] * 1e6:.4g} um"
        )
    v, (low, high) = result["largest_speed_m_s"], SPEED_RANGE
    if v is None:
        lines.append(f"lost even at {low * 1e3:g} mm/s, the lowest speed tried")
    elif v >= high:
        lines.append(f"follows even at {high * 1e3:g} mm/s, the highest speed tried")
    else:
        lines.append(f"largest speed it still follows: {v * 1e3:.4g} mm/s")
    s = result["stage_error"]
    if s is None:
        lines.append("stage precision: no proven equilibrium over the stage's z error, so no bound")
        return lines
    lines.append(
        f"stage precision ({s['stage']}, {s['configurations']} configuration(s)): agent error "
        f"x [{s['x_m'][0] * 1e6:.4g}, {s['x_m'][1] * 1e6:.4g}] um, "
        f"y [{s['y_m'][0] * 1e6:.4g}, {s['y_m'][1] * 1e6:.4g}] um, "
        f"at most {s['radius_m'] * 1e6:.4g} um (bounded relative to magpylib's meshed force; "
        "with the gap change of the "
        f"tool's z error [{s['z_m'][0] * 1e6:.4g}, {s['z_m'][1] * 1e6:.4g}] um)"
    )
    return lines


def _equilibrium(setup: Any, approx: np.ndarray, box: Any, pull: float) -> dict[str, Any]:
    """One minimum in the JSON: magpylib's (the box's centre) where it is proven, else the
    force map's, with ``box_m`` null."""
    centre = approx if box is None else (box[0] + box[1]) / 2
    return {
        "x_m": float(centre[0]),
        "y_m": float(centre[1]),
        "box_m": None if box is None else [box[0].tolist(), box[1].tolist()],
        "pull_N": pull,
        "friction_N": float(setup.friction_static * max(pull, 0.0)),
    }


def _over_gap(setup: Any, boxes: list[Any], reach: float) -> Any:
    """The stage composition's ``offsets``: the proven minima over the driver's rise."""
    from premo.microagent.magnetic import gap_box

    def offsets(low: float, high: float) -> list[Any]:
        if any(b is None for b in boxes):
            return []  # an equilibrium the agent may sit in is unproven: nothing is
        proven = list(boxes)
        if low == high == 0.0:
            return [(b, b) for b in proven]
        moved = [gap_box(setup, (b[0] + b[1]) / 2, reach, (low, high)) for b in proven]
        # a minimum that cannot be followed over the gaps leaves nothing proven
        return [] if any(m is None for m in moved) else list(zip(proven, moved, strict=True))

    return offsets


def run_magnetic(args: argparse.Namespace) -> int:
    """Run ``premo agent magnetic``."""
    from premo.cli.magnetic_stage import stage_error
    from premo.kinematics.model import bundled_model_path
    from premo.microagent.magnetic import ForceMap, equilibrium_box
    from premo.microagent.magnetic_drive import largest_speed, simulate, timed
    from premo.units import parse_si

    setup = _setup(args)
    speed = parse_si(args.speed, "mm/s", "--speed")
    if not speed > 0.0:
        raise PremoError(f"--speed: expected a positive speed, got {args.speed!r}")
    if args.grid < 5:
        raise PremoError(f"--grid: expected at least 5 points per side, got {args.grid}")
    points, theta = _path(args, setup.arena_size)
    times = timed(points, speed)
    fmap = ForceMap.build(setup, num=args.grid)
    minima = fmap.minima
    boxes = [equilibrium_box(setup, q, fmap.cell) for q in minima]
    drive = simulate(fmap, times, points, theta)
    result = {
        "arrangement": setup.arrangement,
        "path": args.path,
        "speed_m_s": speed,
        "equilibria": [
            _equilibrium(setup, q, box, float(n))
            for q, box, n in zip(minima, boxes, fmap.normal(minima), strict=True)
        ],
        "drive": drive.to_dict(),
        "largest_speed_m_s": largest_speed(fmap, points, theta),
        "stage_error": stage_error(
            args.stage or bundled_model_path(),
            _over_gap(setup, boxes, fmap.cell),
            setup.agent_height,
        ),
    }
    emit(args, result, _report(result))
    title = f"{setup.arrangement} poles, driver at {speed * 1e3:g} mm/s"
    figure(args, "magnetic", "plot_drive", drive, title=title)
    return 0
