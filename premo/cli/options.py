"""Option values and outputs that several commands share: NAME=VALUE lists, finite numbers,
quantities in a model's units, the Dask options and the ``--plot`` figure."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from premo.errors import PremoError

__all__ = ["cluster_options", "figure", "finite_float", "joint_limits", "pairs", "quantity"]


def cluster_options(parser: argparse.ArgumentParser) -> None:
    """``--workers N`` or ``--scheduler ADDRESS``: where a command runs on Dask."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--workers", type=int, metavar="N", help="run on a local Dask cluster of N worker processes"
    )
    group.add_argument(
        "--scheduler", metavar="ADDRESS", help="run on an existing Dask cluster (tcp://host:8786)"
    )


def pairs(text: str, what: str) -> dict[str, str]:
    """``a=1,b=2`` as ``{"a": "1", "b": "2"}``; empty items are skipped."""
    out: dict[str, str] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        if "=" not in item:
            raise PremoError(f"{what}: expected NAME=VALUE items, got {item!r}")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def finite_float(text: str, option: str) -> float:
    """A finite number, or a PremoError naming ``option``."""
    try:
        value = float(text)
    except ValueError:
        raise PremoError(f"{option}: expected a number, got {text!r}") from None
    if not math.isfinite(value):  # 1e400 reads as inf; nan compares false everywhere
        raise PremoError(f"{option}: expected a finite number, got {text!r}")
    return value


def quantity(text: str, kind: str, model: Any, option: str) -> float:
    """A length, angle or number in the model's units (the nearest float), or a PremoError
    naming ``option``."""
    from premo.units import QuantityError, parse_nearest

    try:
        return parse_nearest(text, kind, model.length_unit, model.angle_unit)  # type: ignore[arg-type]
    except QuantityError as exc:
        raise PremoError(f"{option}: expected {exc}") from None


def exact_range(
    lo_text: str, hi_text: str, kind: str, model: Any, option: str, inward: bool
) -> tuple[float, float]:
    """``LO:HI`` in the model's units, read exactly and rounded once: outward for a search
    box (it then holds every solution), inward for a target (a box proven inside it is then
    inside what was written)."""
    from premo.units import QuantityError, angle_factor, parse_exact

    ends = []
    for text in (lo_text, hi_text):
        try:
            value = parse_exact(text.strip(), kind, model.length_unit, model.angle_unit)  # type: ignore[arg-type]
        except QuantityError as exc:
            raise PremoError(f"{option}: expected {exc}") from None
        ends.append(value / angle_factor(model.angle_unit) if kind == "angle" else value)
    lo_pair, hi_pair = ends[0].enclose(), ends[1].enclose()
    lo, hi = (lo_pair[1], hi_pair[0]) if inward else (lo_pair[0], hi_pair[1])
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise PremoError(f"{option}: expected finite values, got {lo_text}:{hi_text}")
    return lo, hi


def joint_limits(model: Any, name: str, option: str) -> tuple[float, float]:
    """``NAME=limits``: joint ``name``'s ``limits`` from the model file, in model units
    (angles in the model's angle unit), rounded outward where converted from rad."""
    joint = model.joints[model.joint_names.index(name)]
    if joint.limits is None:
        raise PremoError(
            f"{option} {name}=limits: joint {name!r} has no limits in {model.source} "
            "(give LO:HI, or add limits: [lower, upper] to the joint)"
        )
    lo, hi = joint.limits
    if not joint.is_angular or model.angle_unit == "rad":
        return float(lo), float(hi)
    from premo.interval import Interval
    from premo.interval import arithmetic as ar
    from premo.units import angle_factor

    # rad to the model's unit in interval arithmetic: the range holds the limits written
    a, b = angle_factor(model.angle_unit).enclose()
    out = ar.div(Interval(lo, hi), Interval(a, b))
    return float(out.lo), float(out.hi)


def figure(
    args: argparse.Namespace, module: str, figure_name: str, /, *data: Any, **options: Any
) -> None:
    """Write the ``--plot`` figure ``premo.viz.<module>.<figure_name>``, after the report: a figure
    that cannot be written then costs nothing that was printed."""
    if not args.plot:
        return
    import importlib

    from premo.cli.plotfile import write_plot
    from premo.cli.plotting import use_backend

    sys.stdout.flush()
    use_backend()
    viz = importlib.import_module(f"premo.viz.{module}")
    write_plot(args.plot, getattr(viz, figure_name), *data, **options)
    if not args.json:
        print(f"figure written to {args.plot}")
