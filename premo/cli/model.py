"""``premo model check [FILE] [--json]``: validate a model file and print its parameters.

Without FILE the bundled default model (the thesis's XY-theta stage with its fixture stack-up)
is checked. The table lists every parameter interval in the model's units; ``--json`` prints
the same as one JSON object. A bad file raises :class:`premo.errors.ModelError` (one line on
stderr, exit status 2, printed by :mod:`premo.cli.main`).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from premo.kinematics.model import Model


def register(subparsers: Any) -> None:
    """Add the ``model`` command and its ``check`` sub-command."""
    parser = subparsers.add_parser(
        "model",
        help="model files: validate and list parameters, URDF in and out",
        description="Work with manipulator model files.",
    )
    sub = parser.add_subparsers(dest="model_command", metavar="SUBCOMMAND", required=True)
    check = sub.add_parser(
        "check",
        help="validate a model file and print its parameter table",
        description="Validate a model file and print every parameter interval in the model's "
        "units. Without FILE, the bundled XY-theta stage model is checked.",
    )
    check.add_argument("file", nargs="?", metavar="FILE", help="model file (YAML)")
    check.add_argument("--json", action="store_true", help="print a JSON object")
    check.set_defaults(func=run_check)
    from premo.cli.model_urdf import register as register_urdf

    register_urdf(sub)


def model_report(model: Model) -> dict[str, Any]:
    """The JSON form of ``premo model check``: units, joints, tool, fixtures, parameters.

    Values are in the model's units (``units``); ``parameters`` holds the rows of
    :meth:`premo.kinematics.model.Model.parameter_table` (``expression``: the text of a
    field written over the shared parameters, else null).
    """
    from premo.units import unit_label

    scale = model.angle_scale()
    fixtures = [
        {
            "name": f.name,
            "at": f.at,
            "hole_diameter": f.hole_diameter,
            "screw_diameter": f.screw_diameter,
            "thread_tol": f.thread_tol,
            "span": f.span,
            "center": f.center.tolist(),
            "d_max": f.d_max,
            "theta_max": f.theta_max / scale,
        }
        for f in model.fixtures
    ]
    return {
        "model": model.name,
        "source": model.source,
        "valid": True,
        "units": {
            **model.units,
            "pitch": unit_label("pitch", model.length_unit, model.angle_unit),
        },
        "joints": [
            {"name": j.name, "type": j.type, "limits": _limits(j, scale)} for j in model.joints
        ],
        "tool": {"rotation": model.tool.rotation.tolist()},
        "fixtures": fixtures,
        "configs": model.configs.tolist(),
        "parameters": [
            {
                "name": r.name,
                "type": r.type,
                "field": r.field,
                "nominal": r.nominal,
                "lo": r.lo,
                "hi": r.hi,
                "tol": r.tol,
                "unit": r.unit,
                "expression": r.expression or None,
            }
            for r in model.parameter_table()
        ],
    }


def _limits(joint: Any, scale: float) -> list[float] | None:
    """A joint's limits in the model's units (nearest floats, for display), or None."""
    if joint.limits is None:
        return None
    factor = scale if joint.is_angular else 1.0
    return [joint.limits[0] / factor, joint.limits[1] / factor]


def run_check(args: argparse.Namespace) -> int:
    """Validate ``args.file`` (or the bundled model) and print its parameter table."""
    from premo.kinematics.model import bundled_model_path, load_model_spec

    path = args.file if args.file is not None else str(bundled_model_path())
    model = load_model_spec(path)
    report = model_report(model)
    if args.json:
        json.dump(report, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    _print_table(model, report)
    return 0


def _fmt(value: float) -> str:
    return f"{value:.6g}"


def _print_table(model: Model, report: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    units = report["units"]
    table = Table(
        title=f"{model.name}",
        caption=(
            f"units: length {units['length']}, angle {units['angle']}, pitch {units['pitch']}; "
            f"{model.n_joints} joints, {len(model.fixtures)} fixtures, "
            f"{len(model.configs)} configurations"
        ),
    )
    for column in ("name", "type", "field"):
        table.add_column(column, overflow="fold")
    for column in ("nominal", "lo", "hi", "tol"):
        table.add_column(column, justify="right", overflow="fold")
    table.add_column("unit", overflow="fold")
    for row in report["parameters"]:
        field = row["field"] if not row["expression"] else f"{row['field']} = {row['expression']}"
        table.add_row(
            escape(row["name"]),
            row["type"],
            escape(field),
            _fmt(row["nominal"]),
            _fmt(row["lo"]),
            _fmt(row["hi"]),
            _fmt(row["tol"]),
            row["unit"],
        )
    console = Console(file=sys.stdout, width=max(100, Console(file=sys.stdout).width))
    console.print(f"{model.source}: valid model")
    console.print(table)
    limited = [j for j in report["joints"] if j["limits"] is not None]
    if limited:
        ranges = ", ".join(
            f"{j['name']} [{_fmt(j['limits'][0])}, {_fmt(j['limits'][1])}]" for j in limited
        )
        console.print(f"joint limits (model units): {ranges}")
