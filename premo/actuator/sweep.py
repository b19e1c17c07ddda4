"""Sweeps of a netlist parameter: any output of the frame model at every value.

Outputs are named ``KIND[:ARG]``:

===================  =====  ==============================================================
``deflection:NODE``  m      free deflection along ``direction`` (default: the node's own)
``ux:NODE``          m      free displacement along x (``uy`` along y)
``blocked_force:N``  N      blocked force at node N (also ``heating_force``,
                            ``cooling_force``)
``stiffness:NODE``   N/m    stiffness along the direction
``frequency:K``      Hz     the K-th natural frequency (1 = lowest)
``buckling_factor``         load factor at linear buckling (inf: no compression)
``max_rise``         K      hottest element's rise
``mean_rise:NAME``   K      mean rise of the beams named NAME
===================  =====  ==============================================================

Each point rebuilds the netlist from its parsed document with the parameter changed (no file
or pint parsing), assembles and solves it; 200 points of a chevron take about a second.
``mapper`` spreads chunks of points over workers (the CLI passes Dask's, as in ``premo
design``); the result is the same in any order of completion.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from premo.actuator.forces import default_direction, forces
from premo.actuator.mesh import FloatArray
from premo.actuator.modes import modes
from premo.actuator.netlist import Netlist
from premo.actuator.statics import FrameModel
from premo.errors import ModelError, PremoError

__all__ = ["OUTPUT_UNITS", "SweepResult", "evaluate", "parse_outputs", "sweep"]

#: every output kind, with its SI unit and whether it takes a node (n), an integer (i),
#: a beam name (b) or nothing ("")
OUTPUT_UNITS: dict[str, tuple[str, str]] = {
    "deflection": ("m", "n"),
    "ux": ("m", "n"),
    "uy": ("m", "n"),
    "blocked_force": ("N", "n"),
    "heating_force": ("N", "n"),
    "cooling_force": ("N", "n"),
    "stiffness": ("N/m", "n"),
    "frequency": ("Hz", "i"),
    "buckling_factor": ("", ""),
    "max_rise": ("K", ""),
    "mean_rise": ("K", "b"),
}

Output = tuple[str, str]


@dataclass(frozen=True)
class SweepResult:
    """Outputs of a sweep.

    Attributes
    ----------
    parameter : str
    unit : str
        The unit the parameter values are in (as the netlist wrote the parameter).
    values : ndarray, shape (p,)
    outputs : tuple of str
        As asked, e.g. ``"deflection:apex"``.
    units : tuple of str
        SI unit of each output.
    table : ndarray, shape (k, p)
        Output k at value p (NaN where the structure failed to solve).
    warnings : tuple of str
        One line per value that warned (``parameter=value: warning``).
    """

    parameter: str
    unit: str
    values: FloatArray
    outputs: tuple[str, ...]
    units: tuple[str, ...]
    table: FloatArray
    warnings: tuple[str, ...]


def parse_outputs(texts: Sequence[str], netlist: Netlist, option: str = "--output") -> list[Output]:
    """Check ``KIND[:ARG]`` outputs against the netlist.

    Raises
    ------
    premo.errors.PremoError
        An unknown kind, a missing or unknown node or beam name.
    """
    out: list[Output] = []
    names = {b.name for b in netlist.beams if b.name}
    for text in texts:
        kind, _, arg = text.partition(":")
        kind, arg = kind.strip(), arg.strip()
        if kind not in OUTPUT_UNITS:
            raise PremoError(f"{option}: expected one of {', '.join(OUTPUT_UNITS)} (got {kind!r})")
        need = OUTPUT_UNITS[kind][1]
        if need == "n" and (arg not in netlist.nodes or arg in netlist.anchors):
            free = [n for n in netlist.nodes if n not in netlist.anchors][:10]
            raise PremoError(f"{option}: {kind} needs a free node, {kind}:NODE ({', '.join(free)})")
        if need == "i" and not (arg.isdigit() and int(arg) >= 1):
            raise PremoError(f"{option}: {kind} needs a mode number, e.g. {kind}:1")
        if need == "b" and arg not in names:
            raise PremoError(f"{option}: {kind} needs a beam name ({', '.join(sorted(names))})")
        if not need and arg:
            raise PremoError(f"{option}: {kind} takes no argument (got {text!r})")
        out.append((kind, arg))
    return out


def evaluate(
    netlist: Netlist,
    outputs: Sequence[Output],
    direction: Sequence[float] | None = None,
    second_order: bool = False,
) -> tuple[list[float], list[str]]:
    """Every output for one netlist, and its warnings."""
    model = FrameModel(netlist)
    static = model.static(second_order=second_order)
    warns = list(static.warnings)
    values: list[float] = []
    cache: dict[str, Any] = {}
    for kind, arg in outputs:
        if kind in ("deflection", "ux", "uy"):
            d = {"ux": (1.0, 0.0), "uy": (0.0, 1.0)}.get(kind) or direction
            d = d if d is not None else default_direction(model, arg)
            values.append(static.along(arg, d))
        elif kind in ("blocked_force", "heating_force", "cooling_force", "stiffness"):
            if arg not in cache:
                cache[arg] = forces(model, arg, direction, second_order=second_order)
            values.append(float(getattr(cache[arg], kind)))
        elif kind == "frequency":
            k = int(arg)
            if "modes" not in cache or len(cache["modes"].frequencies) < k:
                cache["modes"] = modes(model, max(k, 6))
            freqs = cache["modes"].frequencies
            values.append(float(freqs[k - 1]) if k <= len(freqs) else math.nan)
        elif kind == "buckling_factor":
            values.append(math.inf if static.buckling_factor is None else static.buckling_factor)
        elif kind == "max_rise":
            values.append(float(np.max(model.heat.element_rises)))
        else:
            sel = np.array([netlist.beams[b].name == arg for b in model.mesh.beam])
            length = model.mesh.lengths[sel]
            rises = model.heat.element_rises[sel]
            values.append(float(np.sum(rises * length) / np.sum(length)))
    return values, warns


def _chunk(args: tuple[Any, ...]) -> list[tuple[list[float], list[str]]]:
    """One chunk of sweep points (a top-level function, so that Dask can pickle it)."""
    netlist, parameter, values, outputs, direction, second_order = args
    out = []
    for v in values:
        try:
            point = netlist.with_parameters({parameter: float(v)})
            out.append(evaluate(point, outputs, direction, second_order))
        except ModelError as exc:
            out.append(([math.nan] * len(outputs), [f"not solved: {exc}"]))
    return out


def sweep(
    netlist: Netlist,
    parameter: str,
    values: Sequence[float] | FloatArray,
    outputs: Sequence[str],
    *,
    direction: Sequence[float] | None = None,
    second_order: bool = False,
    progress: Callable[[int, int], None] | None = None,
    mapper: Callable[[Callable[..., Any], list[Any]], list[Any]] | None = None,
) -> SweepResult:
    """Every output at every value of a netlist parameter.

    Parameters
    ----------
    netlist : Netlist
        Read from a file or mapping (its document is re-evaluated at every value).
    parameter : str
        A name of its ``parameters:``.
    values : sequence of float
        In the unit the parameter was written in.
    outputs : sequence of str
        ``KIND[:ARG]`` (see the module text).
    direction : pair of float, optional
        For deflections, forces and stiffness (default: each node's own).
    second_order : bool
        Solve with the geometric stiffness.
    progress : callable, optional
        ``progress(done, total)`` after each point (the command line draws a bar with it).
    mapper : callable, optional
        ``mapper(func, items) -> [func(item) for item in items]`` on workers.

    Returns
    -------
    SweepResult
        A value where the netlist is invalid (a zero width) gives NaN and a warning.
    """
    if parameter not in netlist.parameters:
        known = ", ".join(netlist.parameters) or "none"
        raise PremoError(
            f"--param: expected a parameter of {netlist.source} ({known}; got {parameter!r})"
        )
    parsed = parse_outputs(outputs, netlist)
    vals = np.asarray(values, dtype=float)
    d = None if direction is None else tuple(direction)
    if mapper is not None:
        chunks = [c for c in np.array_split(vals, max(1, min(len(vals), 32))) if len(c)]
        items = [(netlist, parameter, c, parsed, d, second_order) for c in chunks]
        points = [p for part in mapper(_chunk, items) for p in part]
    else:
        points = []
        for k, v in enumerate(vals):
            points.extend(_chunk((netlist, parameter, [v], parsed, d, second_order)))
            if progress is not None:
                progress(k + 1, len(vals))
    table = np.array([p[0] for p in points], dtype=float).T.reshape(len(parsed), len(vals))
    warns = tuple(
        f"{parameter}={v:g}: {w}" for v, (_, ws) in zip(vals, points, strict=True) for w in ws
    )
    p = netlist.parameters[parameter]
    return SweepResult(
        parameter,
        p.unit,
        vals,
        tuple(outputs),
        tuple(OUTPUT_UNITS[k][0] for k, _ in parsed),
        table,
        warns,
    )
