"""``premo agent course`` and ``premo agent address``: laser agents under feedback.

``course`` steers one agent through a course file's gates from camera frames (thesis
7.5.5, app. E): the averaged (v, omega) model of the agent, a drive table by curvature, an
arc-straight-arc plan and pure pursuit with camera noise, latency and the laser's switching
delay. ``address`` takes several agents under one beam: which pulse frequency moves each
while the others stay slow, and a time-multiplexed plan that advances each by its distance.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from premo.cli.agent_options import agent_of, emit, run_with_warnings, si
from premo.cli.options import figure
from premo.errors import PremoError

__all__ = ["register_address", "register_course", "run_address", "run_course_command"]


def register_course(sub: Any) -> None:
    """Add ``course`` to the ``premo agent`` sub-commands."""
    p = sub.add_parser(
        "course",
        help="steer the agent through a course's gates from camera frames",
        description="Closed-loop steering of a laser-driven agent through the gates of a "
        "course file (thesis 7.5.5, app. E): averaged (v, omega) model, pure pursuit, camera "
        "noise, latency and laser switching delay.",
    )
    p.add_argument(
        "agent", nargs="?", metavar="AGENT", help="agent YAML file (default: the bundled agent)"
    )
    p.add_argument(
        "--symmetric",
        action="store_true",
        help="use the symmetric design: equal air gaps, no gold, h_scale 1",
    )
    p.add_argument("--course", required=True, metavar="FILE", help="course YAML file")
    p.add_argument("--camera-fps", default="60", metavar="F", help="camera frame rate (Hz; 60)")
    p.add_argument(
        "--pose-noise", default="2 um", metavar="S", help="pose noise per coordinate (m if bare)"
    )
    p.add_argument("--latency", default="20 ms", metavar="T", help="camera latency (s if bare)")
    p.add_argument(
        "--switching-delay", default="1 ms", metavar="T", help="laser switching delay (s if bare)"
    )
    p.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the pose noise (0)")
    p.add_argument(
        "--time-limit",
        metavar="T",
        help="give up after this agent time (s if bare; default: the course's, else three "
        "times the planned time and a minute)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    p.add_argument("--animate", metavar="FILE", help="write an animation (.gif; .mp4 needs ffmpeg)")
    p.set_defaults(func=run_course_command)


def check_animation_path(path: str) -> None:
    """Refuse an ``--animate`` file that cannot be written, before any work."""
    from matplotlib import animation

    from premo.cli.plotfile import check_writable

    suffix = Path(path).suffix.lower()
    if suffix not in (".gif", ".mp4"):
        got = f"extension {suffix!r}" if suffix else "no extension"
        raise PremoError(
            f"--animate {path!r}: expected a file name ending in .gif or .mp4; got {got}"
        )
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise PremoError(
            f"--animate {path!r}: writing .mp4 needs ffmpeg, which is not installed here; "
            "write a .gif instead"
        )
    check_writable(path, "--animate")


def _camera(args: argparse.Namespace) -> Any:
    from premo.microagent.control import Camera

    fps = si(args.camera_fps, "frequency", "--camera-fps")
    if not fps > 0:
        raise PremoError(f"--camera-fps: expected a positive frame rate, got {args.camera_fps!r}")
    values = {}
    for option, name, kind in (
        ("--pose-noise", "pose_noise", "length"),
        ("--latency", "latency", "time"),
        ("--switching-delay", "switching_delay", "time"),
    ):
        text = getattr(args, name)
        value = _si(text, kind, option)
        if not value >= 0:
            raise PremoError(f"{option}: expected a value of at least 0, got {text!r}")
        values[name] = value
    return Camera(fps=fps, **values)


def _si(text: str, kind: str, option: str) -> float:
    from premo.units import parse_si

    return parse_si(text, "m", option) if kind == "length" else si(text, kind, option)


def run_course_command(args: argparse.Namespace) -> int:
    """``premo agent course``."""
    from premo.microagent.course import load_course

    if args.animate:
        check_animation_path(args.animate)
    camera = _camera(args)
    limit = None
    if args.time_limit is not None:
        limit = si(args.time_limit, "time", "--time-limit")
        if not limit > 0:
            raise PremoError(f"--time-limit: expected a positive time, got {args.time_limit!r}")
    course = load_course(args.course)

    def work() -> int:
        from premo.microagent.course_run import check_gates

        agent = agent_of(args)
        check_gates(course, agent.model.track)
        run = _drive(agent, course, camera, args.seed, limit, args.json)
        emit(args, run.to_dict(), _report(run, agent))
        figure(args, "course", "plot_course", run, name=agent.model.name)
        if args.animate and run.plan is not None:
            from premo.cli.plotting import use_backend
            from premo.viz.course import animate_course

            use_backend()
            animate_course(run, args.animate, name=agent.model.name)
            if not args.json:
                print(f"animation written to {args.animate}")
        return 0

    return run_with_warnings(work)


def _drive(agent: Any, course: Any, camera: Any, seed: int, limit: Any, quiet: bool) -> Any:
    """Build the averaged model and the drive table, then run the course (progress bar)."""
    from rich.progress import Progress

    from premo.microagent.averaged import AveragedModel, default_grid
    from premo.microagent.control import DriveTable
    from premo.microagent.course_run import run_course

    axes = default_grid(agent)
    total = axes[0].size * axes[1].size * axes[2].size
    with Progress(transient=True, disable=quiet or not sys.stderr.isatty()) as bar:
        task = bar.add_task("averaged model", total=total)
        model = AveragedModel.build(agent, progress=lambda k: bar.advance(task, k))
        bar.update(task, description="drive table", completed=total)
        table = DriveTable.build(model, agent)

        def tick(t: float, end: float) -> None:
            bar.update(task, description="course (agent time)", completed=t, total=end)

        return run_course(model, course, camera, agent.model.track, seed, limit, table, tick)


def _report(run: Any, agent: Any) -> list[str]:
    head = f"{agent.model.name} on course {run.course.name} ({run.course.source})"
    if run.completed:
        lines = [f"{head}: completed in {run.time:.5g} s"]
    else:
        lines = [f"{head}: not completed: {run.reason}"]
    for name, t in run.gates:
        lines.append(f"gate {name:>6} passed at {t:10.5g} s")
    if run.plan is not None:
        d = run.to_dict()["drive"]
        lines += [
            f"path length {run.path_length * 1e3:.4g} mm (planned {run.plan.length * 1e3:.4g} mm), "
            f"largest cross-track error {run.max_cross_track_error * 1e6:.3g} um",
            f"drive: {d['frequency'][0]:.4g}-{d['frequency'][1]:.4g} Hz, duty "
            f"{d['duty'][0]:.3g}-{d['duty'][1]:.3g}, {d['irradiance'][0]:.3g}-"
            f"{d['irradiance'][1]:.3g} W/mm^2, {d['changes']} changes",
        ]
    return lines


def register_address(sub: Any) -> None:
    """Add ``address`` to the ``premo agent`` sub-commands."""
    p = sub.add_parser(
        "address",
        help="several agents under one beam: selective frequencies, time-multiplexed plan",
        description="Addressing several laser-driven agents by pulse frequency (thesis 7.5.5): "
        "the frequency that moves each while the others stay slow, and a sequence of "
        "frequencies that advances every agent by the goal distance.",
    )
    p.add_argument("agents", nargs="+", metavar="AGENT", help="two or more agent YAML files")
    p.add_argument(
        "--fraction",
        default="0.2",
        metavar="R",
        help="largest speed of the other agents, as a share of the addressed one's (0.2)",
    )
    p.add_argument(
        "--distance", default="1 mm", metavar="D", help="goal distance of every agent (m if bare)"
    )
    p.add_argument("--from", dest="start", default="100", metavar="A", help="lowest frequency (Hz)")
    p.add_argument("--to", dest="stop", default="10000", metavar="B", help="highest frequency (Hz)")
    p.add_argument("--num", type=int, default=80, metavar="N", help="frequencies (geometric; 80)")
    p.add_argument("--duty", metavar="D", help="the beam's duty cycle (default: the first file's)")
    p.add_argument("--irradiance", metavar="G", help="the beam's irradiance (W/mm^2 if bare)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    p.set_defaults(func=run_address)


def _beam(args: argparse.Namespace) -> list[Any]:
    """The agents of the files, all under the first file's (or the options') duty and
    irradiance."""
    if len(args.agents) < 2:
        raise PremoError("AGENT: expected at least two agent files")
    first = agent_of(
        argparse.Namespace(
            agent=args.agents[0], symmetric=False, duty=args.duty, irradiance=args.irradiance
        )
    )
    drive = first.model.drive
    agents = [first]
    for path in args.agents[1:]:
        one = agent_of(argparse.Namespace(agent=path, symmetric=False))
        agents.append(one.with_drive(irradiance=drive.irradiance, duty=drive.duty))
    return agents


def run_address(args: argparse.Namespace) -> int:
    """``premo agent address``."""
    import numpy as np

    from premo.microagent.address import address
    from premo.units import parse_si

    fraction = si(args.fraction, "duty", "--fraction")
    if not 0 < fraction < 1:
        raise PremoError(f"--fraction: expected a share in (0, 1), got {args.fraction!r}")
    distance = parse_si(args.distance, "m", "--distance")
    if not distance > 0:
        raise PremoError(f"--distance: expected a positive length, got {args.distance!r}")
    lo, hi = si(args.start, "frequency", "--from"), si(args.stop, "frequency", "--to")
    if not 0 < lo < hi:
        raise PremoError(f"--from/--to: expected 0 < A < B, got {args.start!r} and {args.stop!r}")
    if args.num < 2:
        raise PremoError(f"--num: expected at least 2 frequencies, got {args.num}")

    def work() -> int:
        agents = _beam(args)
        result = address(agents, np.geomspace(lo, hi, args.num), [distance] * len(agents), fraction)
        emit(args, result.to_dict(), _address_report(result))
        figure(args, "course", "plot_address", result)
        return 0

    return run_with_warnings(work)


def _address_report(result: Any) -> list[str]:
    lines = [f"{'agent':>16} {'best [Hz]':>10} {'speed [um/s]':>13} {'others (share)':>15}"]
    for i, name in enumerate(result.names):
        share = result.others(i)
        worst = max(float(v) for j, v in enumerate(share) if j != i)
        flag = "" if result.selective[i] else "  not selective"
        lines.append(
            f"{name:>16} {result.frequencies[result.best[i]]:10.5g} "
            f"{result.forward[i, result.best[i]] * 1e6:13.4g} {worst:15.3g}{flag}"
        )
    total = sum(t for _, t in result.steps)
    lines.append(
        f"plan ({total:.5g} s): " + ", ".join(f"{f:.5g} Hz for {t:.4g} s" for f, t in result.steps)
    )
    for name, a, g, ok in zip(
        result.names, result.advance, result.goals, result.reached, strict=True
    ):
        lines.append(
            f"{name:>16} advances {a * 1e3:.4g} mm of {g * 1e3:.4g} mm"
            + ("" if ok else "  (goal not reached: the others' speeds leave no exact plan)")
        )
    return lines
