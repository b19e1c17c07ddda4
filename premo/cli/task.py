"""``premo task check`` and ``premo task tolerances``: will a micro-assembly task succeed?

The task file format is ``docs/task-format.md``; the answers are
:func:`premo.design.taskcheck.check_task`'s, printed as tables or as its ``to_dict()``.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from premo.errors import PremoError

__all__ = ["register"]


def register(sub: Any) -> None:
    """Add ``task`` and its sub-commands."""
    task = sub.add_parser(
        "task",
        help="micro-assembly task check: guaranteed success, control mode, tolerances, yield",
        description="Check a micro-assembly task (pick, place, insert) on a model: the "
        "guaranteed error of each step's relative pose against its capture tolerance, the "
        "control mode it needs (open loop, calibrated, closed loop or infeasible), the "
        "capture tolerances it needs, a Monte Carlo yield and the dominant error source.",
    )
    tsub = task.add_subparsers(dest="task_command", metavar="SUBCOMMAND", required=True)
    check = tsub.add_parser("check", help="check every step of a task file")
    check.add_argument("task", metavar="TASK.yaml", help="task file (docs/task-format.md)")
    check.add_argument("--json", action="store_true", help="print one JSON object")
    check.add_argument("--plot", metavar="FILE", help="write a figure (PNG, PDF, SVG)")
    check.add_argument("--mc", metavar="N", help="Monte Carlo samples per step (the file's)")
    check.add_argument("--seed", metavar="N", help="seed of the samples (the file's)")
    check.set_defaults(func=run_check)
    tol = tsub.add_parser("tolerances", help="the capture tolerances each step needs")
    tol.add_argument("task", metavar="TASK.yaml", help="task file (docs/task-format.md)")
    tol.add_argument("--json", action="store_true", help="print one JSON object")
    tol.set_defaults(func=run_tolerances, plot=None)


def _count(text: str | None, option: str, least: int) -> int | None:
    if text is None:
        return None
    try:
        value = int(text)
    except ValueError:
        raise PremoError(f"{option}: expected an integer >= {least}, got {text!r}") from None
    if value < least:
        raise PremoError(f"{option}: expected an integer >= {least}, got {text!r}")
    return value


def _check(args: argparse.Namespace, samples: int | None, seed: int | None) -> Any:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress

    from premo.design.taskcheck import check_task
    from premo.design.taskfile import load_task

    task = load_task(args.task)
    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        console=Console(file=sys.stderr),
        transient=True,
        disable=args.json,
    ) as bar:
        job = bar.add_task("task steps", total=len(task.steps))
        return check_task(task, samples, seed, lambda k, n: bar.update(job, completed=k))


def run_check(args: argparse.Namespace) -> int:
    """``premo task check``."""
    samples = _count(args.mc, "--mc", 1)
    seed = _count(args.seed, "--seed", 0)
    result = _check(args, samples, seed)
    out = result.to_dict()
    if args.json:
        print(json.dumps(out, allow_nan=False, default=_none))
    else:
        _print_check(out)
    if args.plot:
        from premo.cli.options import figure

        figure(args, "task", "plot_task", result)
    return 0


def run_tolerances(args: argparse.Namespace) -> int:
    """``premo task tolerances``."""
    result = _check(args, 1, None)
    out = result.to_dict()
    rows = [
        {k: s[k] for k in ("name", "operation", "needed_tolerance", "sampled_tolerance")}
        | {"capture": s["capture"]}
        for s in out["steps"]
    ]
    if args.json:
        print(json.dumps({"steps": rows, "units": out["units"]}, allow_nan=False))
        return 0
    from rich.console import Console
    from rich.table import Table

    length = out["units"]["length"]
    table = Table(title=f"Capture tolerances needed (full widths; {length}, mrad)")
    for col in ("step", "bound", "x", "y", "z", "about x", "about y", "about z", "radius"):
        table.add_column(col, justify="left" if col in ("step", "bound") else "right")
    for r in rows:
        for label, key in (("guaranteed", "needed_tolerance"), ("sampled", "sampled_tolerance")):
            values = r[key]
            cells = [
                "-" if values.get(c) is None else f"{values[c]:.4g}"
                for c in ("x", "y", "z", "rx", "ry", "rz", "radius")
            ]
            table.add_row(r["name"] if label == "guaranteed" else "", label, *cells)
    _console(Console).print(table)
    print("guaranteed: sufficient for every admissible error; sampled: twice the largest error")
    print("seen on corners and samples (no smaller capture survives them)")
    return 0


def _console(console_type: Any) -> Any:
    # rich falls back to 80 columns when stdout is not a terminal, which truncates the
    # step and source names of a pipe or a log file
    return console_type(width=max(130, console_type().width))


def _none(x: Any) -> Any:
    raise TypeError(f"not JSON: {x!r}")


def _print_check(out: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.table import Table

    length = out["units"]["length"]
    table = Table(title=f"{out['task']} ({length}, mrad)")
    for col in ("step", "operation", "guaranteed", "mode", "smallest margin", "yield"):
        table.add_column(col)
    table.add_column("dominant source")
    for s in out["steps"]:
        margin = "-" if not s["margin"] else min(s["margin"].items(), key=lambda kv: kv[1])
        m = margin if margin == "-" else f"{margin[0]}: {margin[1]:.4g}"
        y = "-" if s["yield"] is None else f"{100 * s['yield']:.1f} %"
        d = s["dominant_source"]
        dom = "-" if d is None else f"{d['name']} ({100 * d['share']:.0f} % of {d['component']})"
        if d is not None and d["tighter_by"] is not None:
            dom += f", {d['tighter_by']:.3g}x tighter to pass open loop"
        ok = "yes" if s["guaranteed"] else "no"
        table.add_row(s["name"], s["operation"], ok, s["mode"] or "-", m, y, dom)
    console = _console(Console)
    console.print(table)
    for s in out["steps"]:
        console.print(f"{s['name']}: {s['reason']}", highlight=False)
