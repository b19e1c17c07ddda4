"""Vibration-driven micro-agents (thesis 7.7.1, appendix D).

* ``premo agent tracking LOG.csv``: velocity versus frequency from a camera log (what the
  LabView test program computed);
* ``premo agent vibration sweep``: the lumped locomotion model of
  :mod:`premo.microagent.vibration` over a frequency range, its legs' modes from
  :mod:`premo.actuator`'s modal analysis of a leg netlist (default: the serpentine stand-in),
  or, with ``--data LOG.csv``, the analysis of a measured sweep.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from premo.cli.options import figure
from premo.errors import PremoError

#: the sub-commands this module adds to ``premo agent``
SUBCOMMANDS = ("tracking", "vibration")


def register(sub: Any) -> None:
    """Add ``tracking`` to the sub-commands of ``premo agent``."""
    tr = sub.add_parser(
        "tracking",
        help="velocity vs frequency from a tracked-pose CSV (vibration-driven agent)",
        description="Fit translational and rotational velocity per frequency segment of a "
        "camera log (CSV columns 'time [unit]', 'x [unit]', 'y [unit]', 'theta [unit]', "
        "'frequency [unit]'), with t confidence intervals, and find their peaks.",
    )
    tr.add_argument("data", metavar="DATA.csv", help="CSV file of tracked poses")
    tr.add_argument("--level", type=float, default=0.95, help="confidence level (0.95)")
    tr.add_argument(
        "--min-frames",
        type=int,
        default=3,
        metavar="N",
        help="skip segments with fewer frames (3, the least a fit with an interval needs)",
    )
    tr.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    tr.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    tr.set_defaults(func=run_tracking)
    _register_vibration(sub)


def _register_vibration(sub: Any) -> None:
    vib = sub.add_parser(
        "vibration",
        help="vibration-driven agent: sweep",
        description="Vibration-driven micro-agents (thesis 7.7.1): sweep.",
    )
    vsub = vib.add_subparsers(dest="vibration_command", metavar="SUBCOMMAND", required=True)
    sw = vsub.add_parser(
        "sweep",
        help="drift velocity vs base-vibration frequency (lumped model) or of a camera log",
        description="Simulate the lumped vibration-driven agent over a frequency range: two "
        "legs (at y = +-radius, the second mirrored in x and its modes detuned by --mismatch) "
        "whose first modes come from the modal analysis of a leg netlist, under a square-wave "
        "base acceleration, with stick-slip friction; the drift is the mean of the body's "
        "periodic steady state. With --data, analyse a camera log instead (as 'premo agent "
        "tracking').",
    )
    add = sw.add_argument
    add("--data", metavar="LOG.csv", help="a camera log to analyse instead of simulating")
    add("--leg", metavar="NETLIST", help="leg netlist (default: the serpentine stand-in)")
    add("--foot", default="foot", help="the leg's foot node (foot)")
    add("--modes", type=int, default=2, metavar="K", help="leg modes kept (2)")
    add("--from", dest="low", default="1 kHz", metavar="F", help="lowest frequency (Hz if bare)")
    add("--to", dest="high", default="40 kHz", metavar="F", help="highest frequency (Hz if bare)")
    add("--num", type=int, default=157, metavar="N", help="frequencies, evenly spaced (157)")
    add(
        "--acceleration",
        default="200 m/s^2",
        metavar="A",
        help="square-wave base acceleration amplitude (m/s^2 if bare; 200)",
    )
    add("--damping", type=float, default=0.02, help="modal damping ratio (0.02)")
    add("--friction", type=float, default=0.3, help="foot friction coefficient (0.3)")
    add(
        "--coupling",
        type=float,
        default=1.0,
        help="modal participation of the base "
        "motion: foot deflection per base acceleration is coupling / omega_j^2 (1)",
    )
    add("--radius", default="100 um", help="legs' distance from the centre (m if bare; 100 um)")
    add("--mismatch", type=float, default=0.02, help="relative detuning of the second leg (0.02)")
    add("--level", type=float, default=0.95, help="with --data: confidence level (0.95)")
    add(
        "--log",
        metavar="FILE.csv",
        help="also write the pose a 60 fps camera would log during each dwell (a tracking CSV)",
    )
    add("--dwell", default="1 s", help="with --log: time at each frequency (s if bare; 1 s)")
    add("--json", action="store_true", help="print one JSON object (SI units)")
    add("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    sw.set_defaults(func=run_vibration_sweep, min_frames=3)


def _ci(e: Any, scale: float) -> str:
    return f"{e.value * scale:10.4g} [{e.low * scale:.4g}, {e.high * scale:.4g}]"


def tracking_lines(source: str, result: Any) -> list[str]:
    """The text report: one row per segment, then the peaks."""
    deg = 57.29577951308232
    pct = f"{result.level * 100:g} %"
    lines = [
        f"{source}: {len(result.segments)} frequency segments"
        + (f" ({result.skipped} too short, skipped)" if result.skipped else ""),
        f"{'frequency [Hz]':>14} {'frames':>6}  {'speed [um/s] (' + pct + ' CI)':<34}"
        f"omega [deg/s] ({pct} CI)",
    ]
    for s in result.segments:
        lines.append(
            f"{s.frequency:14.6g} {s.frames:6d}  {_ci(s.speed, 1e6):<34}{_ci(s.omega, deg)}"
        )
    for name, peaks, scale, unit in (
        ("speed", result.speed_peaks, 1e6, "um/s"),
        ("|omega|", result.rotation_peaks, deg, "deg/s"),
    ):
        shown = [p for p in peaks if p.distinct]
        text = ", ".join(
            f"{p.frequency:.6g} Hz ({p.value.value * scale:.4g} [{p.value.low * scale:.4g}, "
            f"{p.value.high * scale:.4g}] {unit})"
            for p in shown
        )
        rest = len(peaks) - len(shown)
        tail = f"; {rest} local maxima within the noise" if rest else ""
        lines.append(f"{name} peaks: {text or 'none resolved'}{tail}")
    return lines


def run_tracking(args: argparse.Namespace) -> int:
    """``premo agent tracking``."""
    import json

    from premo.microagent.vibration_log import analyse_log, read_tracking_csv

    if not 0 < args.level < 1:
        raise PremoError(f"--level: expected a confidence level in (0, 1), got {args.level}")
    if args.min_frames < 3:
        raise PremoError(f"--min-frames: expected an integer of at least 3, got {args.min_frames}")
    log = read_tracking_csv(args.data)
    result = analyse_log(log, args.level, args.min_frames)
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print("\n".join(tracking_lines(args.data, result)))
    figure(args, "vibration", "plot_tracking", result, title=args.data)
    return 0


def leg_modes(args: argparse.Namespace) -> tuple[list[float], list[tuple[float, float]]]:
    """Frequencies (Hz) and foot translations (largest translation of the mode = 1) of the
    leg's first ``--modes`` modes, from :func:`premo.actuator.modes.modes`."""
    from premo.actuator.generators import serpentine
    from premo.actuator.modes import modes
    from premo.actuator.netlist import load_netlist

    netlist = load_netlist(args.leg if args.leg else serpentine())
    if args.modes < 1:
        raise PremoError(f"--modes: expected at least 1, got {args.modes}")
    result = modes(netlist, count=args.modes)
    shapes = result.node_shapes()
    if args.foot not in shapes:
        raise PremoError(
            f"--foot: expected a node of {args.leg or 'the serpentine leg'}, got {args.foot!r}"
        )
    feet = [(float(u[0]), float(u[1])) for u in shapes[args.foot]]
    return [float(f) for f in result.frequencies], feet


def vibration_agent(args: argparse.Namespace, freqs: list[float], feet: list[Any]) -> Any:
    """The two-legged lumped agent of ``premo agent vibration sweep``."""
    from premo.microagent.vibration import Leg, LegMode, VibrationAgent
    from premo.units import parse_si

    radius = parse_si(args.radius, "m", "--radius")
    accel = parse_si(args.acceleration, "m/s^2", "--acceleration")
    if not radius > 0:
        raise PremoError(f"--radius: expected a positive length, got {args.radius!r}")
    if not -0.5 < args.mismatch < 0.5:
        raise PremoError(f"--mismatch: expected a fraction in (-0.5, 0.5), got {args.mismatch}")
    if not accel > 0:
        raise PremoError(f"--acceleration: expected a positive value, got {args.acceleration!r}")
    for option, ok, wanted in (
        ("--damping", 0 < args.damping < 1, "a ratio in (0, 1)"),
        ("--friction", 0 < args.friction < math.inf, "a positive finite number"),
        ("--coupling", 0 <= args.coupling < math.inf, "a finite number >= 0"),
    ):
        if not ok:
            raise PremoError(f"{option}: expected {wanted}, got {getattr(args, option[2:])}")

    def leg(y: float, sign: float, detune: float) -> Any:
        return Leg(
            (0.0, y),
            tuple(
                LegMode(
                    f * detune,
                    args.damping,
                    (sign * u[0], u[1]) if math.hypot(*u) > 0 else (1.0, 0.0),
                    args.coupling * math.hypot(*u) / (2 * math.pi * f * detune) ** 2,
                )
                for f, u in zip(freqs, feet, strict=True)
            ),
        )

    return VibrationAgent(
        legs=(leg(radius, 1.0, 1.0), leg(-radius, -1.0, 1.0 + args.mismatch)),
        friction=args.friction,
        acceleration=accel,
    )


def run_vibration_sweep(args: argparse.Namespace) -> int:
    """``premo agent vibration sweep``."""
    import json

    import numpy as np

    from premo.microagent.vibration import sweep
    from premo.microagent.vibration_log import Estimate, find_peaks
    from premo.units import parse_si

    if args.data:
        return run_tracking(args)
    low, high = (parse_si(v, "Hz", o) for v, o in ((args.low, "--from"), (args.high, "--to")))
    if not 0 < low < high:
        raise PremoError(f"--from/--to: expected 0 < A < B, got {args.low!r} and {args.high!r}")
    if args.num < 2:
        raise PremoError(f"--num: expected at least 2 points, got {args.num}")
    freqs, feet = leg_modes(args)
    agent = vibration_agent(args, freqs, feet)
    res = sweep(agent, np.linspace(low, high, args.num))
    if args.log:
        _write_log(args, res)

    def peaks(values: Any) -> list[float]:
        found = find_peaks(res.frequencies, [Estimate(v, v, v) for v in values])
        return [p.frequency for p in found[:4]]

    speed_peaks, rot_peaks = peaks(res.speed), peaks(np.abs(res.omega))
    if args.json:
        out = res.to_dict()
        out.update(leg_modes=freqs, speed_peaks=speed_peaks, rotation_peaks=rot_peaks)
        print(json.dumps(out))
    else:
        lines = [
            "leg modes (premo.actuator): " + ", ".join(f"{f:.6g} Hz" for f in freqs),
            f"{'frequency [Hz]':>14} {'vx [um/s]':>11} {'vy [um/s]':>11} {'omega [deg/s]':>14}",
        ]
        for f, vx, vy, om in zip(res.frequencies, res.vx, res.vy, res.omega, strict=True):
            lines.append(f"{f:14.6g} {vx * 1e6:11.4g} {vy * 1e6:11.4g} {math.degrees(om):14.4g}")
        lines.append("speed peaks: " + ", ".join(f"{f:.6g} Hz" for f in speed_peaks))
        lines.append("|omega| peaks: " + ", ".join(f"{f:.6g} Hz" for f in rot_peaks))
        print("\n".join(lines))
    figure(args, "vibration", "plot_vibration_sweep", res, freqs)
    return 0


def _write_log(args: argparse.Namespace, res: Any) -> None:
    from premo.microagent.vibration import pose_log
    from premo.microagent.vibration_log import write_tracking_csv
    from premo.units import parse_si

    dwell = parse_si(args.dwell, "s", "--dwell")
    if not 3 / 60 <= dwell <= 600:
        raise PremoError(
            f"--dwell: expected 0.05 s to 600 s (3 frames or more), got {args.dwell!r}"
        )
    note = ("SIMULATED by 'premo agent vibration sweep' (lumped model), not a measurement",)
    try:
        write_tracking_csv(args.log, pose_log(res, dwell), note)
    except OSError as exc:
        raise PremoError(
            f"--log {args.log!r}: the log could not be written ({exc.strerror})"
        ) from None
