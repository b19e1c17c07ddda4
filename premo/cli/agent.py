"""``premo agent ...``: simulate laser-driven thermal micro-agents (thesis sections 7.4-7.5).

Sub-commands (AGENT is an agent YAML file; without it the bundled default agent is used):

* ``simulate [AGENT] --frequency F --duty D --irradiance G --duration T``: time series;
* ``sweep [AGENT] --param frequency|duty|irradiance --from A --to B --num N``: steady-state
  forward and angular velocity over a drive parameter, with a progress bar;
* ``crossover [AGENT]``: the frequency where the angular velocity changes sign;
* ``peak [AGENT]``: the frequency of the largest forward velocity;
* ``trajectory [AGENT] --frequency F [F ...]``: steady-state paths on the plane;
* ``fit-tau DATA.csv``: first-order time constant from deflection vs laser on-time;
* ``tracking LOG.csv``: velocity vs vibration frequency from tracked poses (7.7.1, app. D).

Values take units (``"1.1 kHz"``, ``"0.4 W/mm^2"``, ``"20 ms"``); a bare number is read in the
unit that ``--help`` states. Every command has ``--json`` and ``--plot FILE``; warnings
(temperature limit, Biot number) go to stderr.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from premo.cli import agent_vibration
from premo.cli.agent_course import register_address, register_course
from premo.cli.agent_magnetic import register_magnetic
from premo.cli.agent_options import agent_of, drive_line, emit, plot, run_with_warnings, si
from premo.cli.agent_robustness import register_robustness
from premo.errors import PremoError

#: the sub-commands of ``premo agent``, as its help lists them
SUBCOMMANDS = (
    *("simulate", "sweep", "crossover", "peak", "trajectory", "fit-tau", "magnetic"),
    "robustness",
    *agent_vibration.SUBCOMMANDS,
    *("course", "address"),
)


def _add_common(p: argparse.ArgumentParser, agent: bool = True, drive: bool = True) -> None:
    if agent:
        p.add_argument(
            "agent",
            nargs="?",
            metavar="AGENT",
            help="agent YAML file (default: the bundled default agent)",
        )
        p.add_argument(
            "--symmetric",
            action="store_true",
            help="use the symmetric design: the left side mirrored (beams, air gaps), no gold, "
            "h_scale 1",
        )
    if drive:
        p.add_argument("--frequency", metavar="F", help="pulse frequency (Hz if bare)")
        p.add_argument("--duty", metavar="D", help="duty cycle, a fraction in (0, 1)")
        p.add_argument("--irradiance", metavar="G", help="laser irradiance (W/mm^2 if bare)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")


def _search_range(p: argparse.ArgumentParser, low: str, high: str) -> None:
    """``--from`` / ``--to`` of a frequency search, defaults in Hz."""
    p.add_argument(
        "--from",
        dest="start",
        default=low,
        metavar="A",
        help=f"lower end of the search (Hz if bare; default {low})",
    )
    p.add_argument(
        "--to",
        dest="stop",
        default=high,
        metavar="B",
        help=f"upper end of the search (Hz if bare; default {high})",
    )


def register(subparsers: Any) -> None:
    """Add the ``agent`` command and its sub-commands."""
    parser = subparsers.add_parser(
        "agent",
        help=f"micro-agents (laser, magnetic, vibration): {', '.join(SUBCOMMANDS)}",
        description="Mobility analysis and control of micro-agents: laser-driven thermal "
        "agents (thesis 7.4-7.5), magnet- and vibration-driven agents (7.7): "
        f"{', '.join(SUBCOMMANDS)}.",
    )
    sub = parser.add_subparsers(dest="agent_command", metavar="SUBCOMMAND", required=True)

    sim = sub.add_parser(
        "simulate",
        help="time series of temperatures, forces and pose",
        description="Simulate the agent under a pulsed laser.",
    )
    _add_common(sim)
    sim.add_argument(
        "--duration", metavar="T", default="10 ms", help="simulated time (s if bare; default 10 ms)"
    )
    sim.add_argument(
        "--model",
        choices=("quasi-static", "dynamic"),
        default="quasi-static",
        help="mechanical model (default quasi-static)",
    )
    sim.add_argument(
        "--start",
        choices=("ambient", "periodic"),
        default="ambient",
        help="initial temperatures (default: substrate temperature)",
    )
    sim.set_defaults(func=run_simulate)

    sw = sub.add_parser(
        "sweep",
        help="steady-state velocities over a drive parameter",
        description="Sweep frequency, duty or irradiance.",
    )
    _add_common(sw)
    sw.add_argument(
        "--param",
        choices=("frequency", "duty", "irradiance"),
        default="frequency",
        help="parameter to sweep (default frequency)",
    )
    sw.add_argument(
        "--from",
        dest="start",
        metavar="A",
        help="first value (bare: Hz, a fraction or W/mm^2 as --param; defaults "
        "100 Hz, 0.05, 0.05 W/mm^2)",
    )
    sw.add_argument(
        "--to", dest="stop", metavar="B", help="last value (defaults 3000 Hz, 0.95, 2 W/mm^2)"
    )
    sw.add_argument("--num", type=int, default=50, metavar="N", help="points (default 50)")
    sw.add_argument("--log", action="store_true", help="geometric spacing")
    sw.add_argument(
        "--model",
        choices=("quasi-static", "dynamic"),
        default="quasi-static",
        help="mechanical model (default quasi-static; dynamic is ~1 s per point)",
    )
    sw.set_defaults(func=run_sweep)

    cr = sub.add_parser(
        "crossover",
        help="frequency where the turning direction changes",
        description="Root of the angular velocity versus pulse frequency.",
    )
    _add_common(cr)
    _search_range(cr, "200", "5000")
    cr.set_defaults(func=run_crossover)

    pk = sub.add_parser(
        "peak",
        help="pulse frequency of the largest forward velocity",
        description="Frequency of the forward-velocity peak (grid bracket "
        "refined by Brent's method).",
    )
    _add_common(pk)
    _search_range(pk, "100", "5000")
    pk.set_defaults(func=run_peak)

    tr = sub.add_parser(
        "trajectory",
        help="steady-state paths on the plane",
        description="Paths of the agent for several pulse frequencies.",
    )
    _add_common(tr, drive=False)
    tr.add_argument(
        "--frequency",
        metavar="F",
        nargs="+",
        required=True,
        help="one or more pulse frequencies (Hz if bare)",
    )
    tr.add_argument("--duty", metavar="D", help="duty cycle, a fraction in (0, 1)")
    tr.add_argument("--irradiance", metavar="G", help="laser irradiance (W/mm^2 if bare)")
    tr.add_argument(
        "--duration",
        metavar="T",
        default="300 s",
        help="time along each path (s if bare; default 300 s)",
    )
    tr.set_defaults(func=run_trajectory)

    ft = sub.add_parser(
        "fit-tau",
        help="thermal time constant from deflection vs on-time",
        description="Fit a first-order time constant to peak tip deflection "
        "measured at several laser on-times (CSV with columns "
        "'on_time [unit]' and 'deflection [unit]').",
    )
    ft.add_argument("data", metavar="DATA.csv", help="CSV file")
    ft.add_argument(
        "--period",
        metavar="P",
        default=None,
        help="pulse period (s if bare; default: full cooling between pulses)",
    )
    ft.add_argument("--level", type=float, default=0.95, help="confidence level (0.95)")
    _add_common(ft, agent=False, drive=False)
    ft.set_defaults(func=run_fit_tau)
    register_magnetic(sub)
    register_robustness(sub)
    agent_vibration.register(sub)
    register_course(sub)
    register_address(sub)


# ------------------------------------------------------------------------------ commands
def run_simulate(args: argparse.Namespace) -> int:
    """``premo agent simulate``."""

    def work() -> int:
        agent = agent_of(args)
        duration = si(args.duration, "time", "--duration")
        if not duration > 0:
            raise PremoError(f"--duration: expected a positive time, got {args.duration!r}")
        periods = duration * agent.model.drive.frequency
        if periods > 20_000:
            raise PremoError(
                f"--duration: {periods:.0f} laser periods is too many for a time "
                "series (at most 20000); use 'premo agent sweep' for steady state"
            )
        sim = agent.simulate(duration, model=args.model, start=args.start)
        x, y, psi = sim.pose[-1]
        v_mean, w_mean = sim.mean_forward_velocity, sim.mean_angular_velocity
        v_ss, w_ss = sim.steady_state
        lines = [
            drive_line(agent),
            f"simulated {sim.times[-1] * 1e3:.4g} ms ({args.model}, start {args.start}), "
            f"{len(sim.events)} stick-slip events",
            f"peak temperature      {sim.temperatures.max():10.4f} K",
            f"mean forward velocity {v_mean * 1e6:10.4f} um/s, angular {w_mean * 1e3:.4f} "
            "mrad/s (time-series average, start-up included)",
            f"periodic steady state {v_ss * 1e6:10.4f} um/s, angular {w_ss * 1e3:.4f} "
            "mrad/s (a whole period after the transient)",
            f"final pose            x {x * 1e9:.4f} nm, y {y * 1e9:.4f} nm, heading {psi:.4g} rad",
        ]
        report = sim.to_dict()
        emit(args, report, lines)
        plot(args, "plot_simulation", sim, agent.model)
        return 0

    return run_with_warnings(work)


_SWEEP_DEFAULTS = {
    "frequency": ("100", "3000"),
    "duty": ("0.05", "0.95"),
    "irradiance": ("0.05", "2"),
}


def run_sweep(args: argparse.Namespace) -> int:
    """``premo agent sweep``."""
    from rich.progress import Progress

    from premo.microagent.agent import sweep

    def work() -> int:
        agent = agent_of(args)
        kind = args.param
        lo_text = args.start if args.start is not None else _SWEEP_DEFAULTS[kind][0]
        hi_text = args.stop if args.stop is not None else _SWEEP_DEFAULTS[kind][1]
        lo, hi = si(lo_text, kind, "--from"), si(hi_text, kind, "--to")
        if args.num < 2:
            raise PremoError(f"--num: expected at least 2 points, got {args.num}")
        if kind == "duty" and not (0 < lo < 1 and 0 < hi < 1):
            raise PremoError("--from/--to: duty cycles must lie in (0, 1)")
        if not (lo > 0 and hi > lo):
            raise PremoError(f"--from/--to: expected 0 < A < B, got {lo_text!r} and {hi_text!r}")
        values = np.geomspace(lo, hi, args.num) if args.log else np.linspace(lo, hi, args.num)
        with Progress(transient=True, disable=not sys.stderr.isatty()) as bar:
            task = bar.add_task(f"sweeping {kind}", total=args.num)
            result = sweep(
                agent, kind, values, model=args.model, progress=lambda k: bar.advance(task, k)
            )
        unit, shown = result.reported_unit, result.reported_values
        i = int(np.argmax(result.forward_velocity))
        label = f"{kind} [{unit}]" if unit else kind
        lines = [
            drive_line(agent, swept=kind),
            f"{label:>20} {'forward [um/s]':>15} {'angular [mrad/s]':>17}  (periodic steady state)",
        ]
        for val, v, w in zip(shown, result.forward_velocity, result.angular_velocity, strict=True):
            lines.append(f"{val:20.6g} {v * 1e6:15.5f} {w * 1e3:17.5f}")
        lines.append(
            f"largest forward velocity {result.forward_velocity[i] * 1e6:.5f} um/s "
            f"at {kind} {shown[i]:.6g} {unit}".rstrip()
        )
        emit(args, result.to_dict(), lines)
        plot(args, "plot_sweep", result, drive=agent.model.drive, name=agent.model.name)
        return 0

    return run_with_warnings(work)


def _frequency_range(args: argparse.Namespace) -> tuple[float, float]:
    """``--from`` / ``--to`` as a frequency range in Hz, ``0 < A < B``."""
    lo = si(args.start, "frequency", "--from")
    hi = si(args.stop, "frequency", "--to")
    if not 0 < lo < hi:
        raise PremoError(f"--from/--to: expected 0 < A < B, got {args.start!r} and {args.stop!r}")
    return lo, hi


def run_crossover(args: argparse.Namespace) -> int:
    """``premo agent crossover``."""
    from premo.microagent.agent import crossover_frequency, sweep

    def work() -> int:
        agent = agent_of(args)
        lo, hi = _frequency_range(args)
        try:
            fc = crossover_frequency(agent, lo, hi)
        except PremoError as exc:  # no sign change within the range the options give
            raise PremoError(f"--from/--to: {exc}") from None
        emit(
            args,
            {"crossover_frequency": fc, "unit": "Hz"},
            [
                drive_line(agent),
                f"crossover frequency {fc:.6g} Hz (angular velocity changes sign)",
            ],
        )
        if args.plot:
            curve = sweep(agent, "frequency", np.geomspace(lo, hi, 80))
            plot(
                args,
                "plot_angular_velocity",
                curve,
                fc,
                drive=agent.model.drive,
                name=agent.model.name,
            )
        return 0

    return run_with_warnings(work)


def run_peak(args: argparse.Namespace) -> int:
    """``premo agent peak``."""
    from premo.microagent.agent import peak_frequency, sweep

    def work() -> int:
        agent = agent_of(args)
        lo, hi = _frequency_range(args)
        try:
            f_peak = peak_frequency(agent, lo, hi)
        except PremoError as exc:  # no interior peak within the range the options give
            raise PremoError(f"--from/--to: {exc}") from None
        v, w = agent.with_drive(frequency=f_peak).steady_velocity()
        emit(
            args,
            {
                "peak_frequency": f_peak,
                "unit": "Hz",
                "forward_velocity": v,
                "angular_velocity": w,
                "velocity_unit": "m/s",
                "angular_velocity_unit": "rad/s",
            },
            [
                drive_line(agent),
                f"peak frequency {f_peak:.6g} Hz: forward velocity "
                f"{v * 1e6:.5g} um/s, angular velocity {w * 1e3:.5g} mrad/s",
            ],
        )
        if args.plot:
            plot(
                args,
                "plot_sweep",
                sweep(agent, "frequency", np.geomspace(lo, hi, 80)),
                drive=agent.model.drive,
                name=agent.model.name,
                peak=(f_peak, v),
            )
        return 0

    return run_with_warnings(work)


def run_trajectory(args: argparse.Namespace) -> int:
    """``premo agent trajectory``."""
    from premo.microagent.agent import trajectories

    def work() -> int:
        agent = agent_of(args)
        freqs = [si(f, "frequency", "--frequency") for f in args.frequency]
        if any(not f > 0 for f in freqs):
            raise PremoError("--frequency: expected positive frequencies")
        duration = si(args.duration, "time", "--duration")
        if not duration > 0:
            raise PremoError(f"--duration: expected a positive time, got {args.duration!r}")
        paths = trajectories(agent, freqs, duration)
        payload = {
            "duration": duration,
            "time_unit": "s",
            "length_unit": "m",
            "angle_unit": "rad",
            "velocity_unit": "m/s",
            "angular_velocity_unit": "rad/s",
            "trajectories": [p.to_dict() for p in paths],
        }
        lines = [
            drive_line(agent),
            f"{'frequency [Hz]':>15} {'forward [um/s]':>15} {'angular [mrad/s]':>17} "
            f"{'end x [um]':>11} {'end y [um]':>11}",
        ]
        for p in paths:
            lines.append(
                f"{p.frequency:15.6g} {p.forward_velocity * 1e6:15.5f} "
                f"{p.angular_velocity * 1e3:17.5f} {p.poses[-1, 0] * 1e6:11.3f} "
                f"{p.poses[-1, 1] * 1e6:11.3f}"
            )
        emit(args, payload, lines)
        plot(args, "plot_trajectories", paths, drive=agent.model.drive, name=agent.model.name)
        return 0

    return run_with_warnings(work)


def run_fit_tau(args: argparse.Namespace) -> int:
    """``premo agent fit-tau``."""
    from premo.microagent.fit import fit_time_constant, read_deflection_csv

    def work() -> int:
        if not 0 < args.level < 1:
            raise PremoError(f"--level: expected a confidence level in (0, 1), got {args.level}")
        on_times, deflections = read_deflection_csv(args.data)
        period = math.inf if args.period is None else si(args.period, "time", "--period")
        if not period > 0:
            raise PremoError(f"--period: expected a positive time, got {args.period!r}")
        longest = float(np.max(on_times)) if on_times.size else 0.0
        if period < longest:
            # the laser cannot stay on longer than one pulse period
            raise PremoError(
                f"--period: expected at least the longest on-time in {args.data} "
                f"({longest * 1e3:.6g} ms), got {args.period!r}"
            )
        fit = fit_time_constant(on_times, deflections, period, args.level)
        pct = f"{fit.level * 100:g} %"
        lines = [
            f"{args.data}: {on_times.size} points",
            f"time constant tau   {fit.tau * 1e3:.4g} ms  ({pct} CI "
            f"{fit.tau_interval[0] * 1e3:.4g} .. {fit.tau_interval[1] * 1e3:.4g} ms)",
            f"saturated deflection {fit.max_deflection * 1e6:.4g} um  ({pct} CI "
            f"{fit.max_deflection_interval[0] * 1e6:.4g} .. "
            f"{fit.max_deflection_interval[1] * 1e6:.4g} um)",
            f"99 % of saturation after {fit.settling_time * 1e3:.4g} ms on-time; "
            f"residual rms {fit.residual_rms * 1e6:.3g} um",
        ]
        emit(args, fit.to_dict(), lines)
        plot(args, "plot_fit", on_times, deflections, fit, period)
        return 0

    return run_with_warnings(work)
