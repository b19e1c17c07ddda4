"""What the ``premo agent`` commands share: option values in SI, the agent of the options,
warnings on stderr, the report (text or JSON) and the ``--plot`` figure."""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Callable
from typing import Any

from premo.cli.options import figure
from premo.errors import PremoError

#: the unit of a bare number, per kind of option value
CLI_UNITS = {"frequency": "Hz", "duty": "", "irradiance": "W/mm^2", "time": "s"}


def si(text: str, kind: str, option: str) -> float:
    """A command-line value in SI; a bare number is in the CLI unit of `kind`."""
    from premo.units import parse_si

    value = parse_si(text, CLI_UNITS[kind], option)
    # below ~1e-308 Hz the period 1/f is beyond the float range: no pulse to simulate
    if kind == "frequency" and value > 0 and not math.isfinite(1.0 / value):
        raise PremoError(f"{option}: expected a frequency whose period 1/f is finite, got {text!r}")
    return value


def agent_of(args: argparse.Namespace) -> Any:
    from premo.microagent.agent import Agent
    from premo.microagent.agentfile import load_agent

    model = load_agent(args.agent)
    if args.symmetric:
        model = model.symmetric()
    drive = {}
    if getattr(args, "frequency", None) is not None and not isinstance(args.frequency, list):
        drive["frequency"] = si(args.frequency, "frequency", "--frequency")
    if getattr(args, "duty", None) is not None:
        drive["duty"] = si(args.duty, "duty", "--duty")
    if getattr(args, "irradiance", None) is not None:
        drive["irradiance"] = si(args.irradiance, "irradiance", "--irradiance")
    if "frequency" in drive and not drive["frequency"] > 0:
        raise PremoError(f"--frequency: expected a positive frequency, got {args.frequency!r}")
    if "duty" in drive and not 0 < drive["duty"] < 1:
        raise PremoError(f"--duty: expected a fraction in (0, 1), got {args.duty!r}")
    if "irradiance" in drive and not drive["irradiance"] > 0:
        raise PremoError(f"--irradiance: expected a positive irradiance, got {args.irradiance!r}")
    return Agent(model.with_drive(**drive))


def run_with_warnings(work: Callable[[], int]) -> int:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        status = work()
    seen = set()
    for w in caught:
        text = str(w.message)
        if text not in seen:
            seen.add(text)
            print(f"premo: warning: {text}", file=sys.stderr)
    return status


def emit(args: argparse.Namespace, payload: dict[str, Any], lines: list[str]) -> None:
    if args.json:
        print(json.dumps(payload))
    else:
        print("\n".join(lines))


def plot(args: argparse.Namespace, figure_name: str, /, *data: Any, **options: Any) -> None:
    """Write the ``--plot`` figure ``premo.viz.agent.<figure_name>`` after the report."""
    figure(args, "agent", figure_name, *data, **options)


def drive_line(agent: Any, swept: str | None = None) -> str:
    """The drive and the agent, with ``swept`` (a drive parameter) shown as swept."""
    from premo.microagent.results import IRRADIANCE_SCALE

    d = agent.model.drive
    parts = {
        "frequency": f"{d.frequency:.6g} Hz",
        "duty": f"duty {d.duty:.3g}",
        "irradiance": f"{d.irradiance * IRRADIANCE_SCALE:.6g} W/mm^2",
    }
    if swept in parts:
        parts[swept] = f"{swept} swept"
    readings = agent.model.readings
    note = "" if readings == type(readings)() else f"; {readings.label()}"
    return f"drive: {', '.join(parts.values())} ({agent.model.name}{note})"
