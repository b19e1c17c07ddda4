"""``premo agent tracking``: velocity versus frequency from a camera log of a vibration-driven
micro-agent (thesis 7.7.1, appendix D: what the LabView test program computed)."""

from __future__ import annotations

import argparse
from typing import Any

from premo.cli.options import figure
from premo.errors import PremoError

#: the sub-commands this module adds to ``premo agent``
SUBCOMMANDS = ("tracking",)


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
