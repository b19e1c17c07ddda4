"""``premo actuator solve|force|modes|sweep|new``: thermal micro-actuators (thesis 7.3).

JSON output is in SI units (m, rad, N, N/m, K, Hz, W). A structure past its linear buckling
load is a result with a warning (on stderr, and in the JSON's ``warnings``), not an error.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
from collections.abc import Callable, Iterator
from typing import Any

from premo.errors import PremoError

#: the options of ``premo actuator new``: default (thesis table 7.3, lengths in um) and help
_NEW_OPTIONS: dict[str, dict[str, tuple[str, str]]] = {
    "bimorph": {
        "w-anchor": ("20", "anchor width"),
        "l-short": ("100", "short (cold) beam length"),
        "l-thick": ("140", "thick (cold) beam length"),
        "w-thick": ("11", "thick beam width"),
        "l-leg": ("260", "leg (thin, hot beam) length"),
        "w-thin": ("4", "thin beam width"),
        "w-gap": ("2", "gap between the hot and cold arms"),
        "w-short": ("4", "short beam width (SUGAR netlist)"),
        "thickness": ("2 um", "structural layer thickness"),
        "t-high": ("600 K", "hot beam temperature rise"),
        "t-low": ("T_high/4", "cold beam temperature rise (the thesis's assumption)"),
        "elements": ("8", "elements per beam"),
    },
    "chevron": {
        "beams": ("1", "number of beam pairs"),
        "w-anchor": ("20", "anchor width"),
        "angle": ("1 deg", "initial angle of the beams"),
        "l-beam": ("140", "beam length"),
        "w-beam": ("2.5", "beam width (table A.4)"),
        "w-gap": ("2.5", "gap between beams"),
        "w-center": ("5", "shuttle width (table A.4)"),
        "thickness": ("2 um", "structural layer thickness"),
        "temperature": ("600 K", "beam temperature rise"),
        "elements": ("8", "elements per beam"),
    },
}


def register(subparsers: Any) -> None:
    """Add ``premo actuator`` and its sub-commands."""
    parser = subparsers.add_parser(
        "actuator",
        help="thermal micro-actuators: beam netlists, deflection, forces, modes, sweeps",
        description="Thermal micro-actuators as 2-D Euler-Bernoulli frames with thermal "
        "strain, temperatures from a 1-D heat model (thesis 7.3, 7.7.1, app. A).",
    )
    sub = parser.add_subparsers(dest="actuator_command", metavar="COMMAND")
    parser.set_defaults(func=lambda args: parser.print_help() or 0)

    solve = sub.add_parser("solve", help="displacements, rotations, reactions, temperatures")
    _common(solve, "the deformed shape over the undeformed one, coloured by temperature")
    solve.set_defaults(func=run_solve)

    force = sub.add_parser("force", help="blocked, heating and cooling force and stiffness")
    _common(force, "heating and cooling forces versus temperature")
    force.add_argument("--node", required=True, help="a free node of the netlist")
    force.add_argument("--direction", metavar="X,Y", help="default: the node's free deflection")
    force.set_defaults(func=run_force)

    md = sub.add_parser("modes", help="natural frequencies and mode shapes")
    md.add_argument("file", help="netlist file (YAML)")
    md.add_argument("--count", type=int, default=6, help="number of modes (default 6)")
    md.add_argument(
        "--prestress", action="store_true", help="include the thermal axial forces' stiffness"
    )
    md.add_argument("--json", action="store_true", help="one JSON object on stdout")
    md.add_argument("--plot", metavar="FILE", help="the mode shapes")
    md.set_defaults(func=run_modes)

    sw = sub.add_parser("sweep", help="outputs versus any netlist parameter")
    _common(sw, "the sweep curves with units")
    sw.add_argument("--param", required=True, help="a name of the netlist's parameters")
    sw.add_argument("--from", dest="start", required=True, help="first value (its unit)")
    sw.add_argument("--to", dest="stop", required=True, help="last value")
    sw.add_argument("--num", type=int, default=26, help="number of values (default 26)")
    sw.add_argument(
        "--output",
        action="append",
        required=True,
        help="KIND:ARG, e.g. deflection:apex, blocked_force:apex, frequency:1 (repeatable)",
    )
    sw.add_argument("--direction", metavar="X,Y", help="for deflections and forces")
    group = sw.add_mutually_exclusive_group()
    group.add_argument("--workers", type=int, metavar="N", help="a local Dask cluster")
    group.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask cluster")
    sw.set_defaults(func=run_sweep)

    new = sub.add_parser("new", help="write a thesis design as a netlist (table 7.3)")
    kinds = new.add_subparsers(dest="design", metavar="DESIGN")
    for design, options in _NEW_OPTIONS.items():
        p = kinds.add_parser(design, help=f"the {design} actuator of thesis table 7.3")
        for name, (default, what) in options.items():
            p.add_argument(f"--{name}", default=default, help=f"{what} (default {default})")
        p.add_argument("--laser-power", help="heat by a laser spot of this power instead")
        p.add_argument("--laser-radius", default="3 um", help="its 1/e^2 radius (default 3 um)")
        p.add_argument("--gap", default="2 um", help="air gap to the substrate (default 2 um)")
        p.add_argument("-o", "--output", metavar="FILE", help="write here (default: stdout)")
        p.set_defaults(func=run_new, design=design)
    new.set_defaults(func=lambda args: new.print_help() or 0)


def _common(p: argparse.ArgumentParser, plot: str) -> None:
    p.add_argument("file", help="netlist file (YAML)")
    p.add_argument(
        "--temperature-rise",
        metavar="RISE",
        help="scale the temperatures so that the hottest element has this rise, e.g. '300 K'",
    )
    p.add_argument("--second-order", action="store_true", help="include the geometric stiffness")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout (SI units)")
    p.add_argument("--plot", metavar="FILE", help=plot)


@contextlib.contextmanager
def _progress(label: str, enabled: bool) -> Iterator[Callable[[int, int], None] | None]:
    """A rich progress bar on stderr, advanced by the callback it yields."""
    if not enabled:
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    columns = (BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(label, *columns, console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(label, total=None)

        def advance(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        yield advance


def _finite(x: Any) -> Any:
    """JSON has no NaN or infinity: they become null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_finite(v) for v in x]
    return x


def _emit(args: argparse.Namespace, payload: dict[str, Any], lines: list[str]) -> None:
    warns = payload.get("warnings", [])
    shown = warns if len(warns) <= 4 else [*warns[:3], f"... and {len(warns) - 3} more"]
    for w in shown:
        print(f"premo: warning: {w}", file=sys.stderr)
    if args.json:
        print(json.dumps(_finite(payload)))
    else:
        print("\n".join(lines))


def _plot(args: argparse.Namespace, figure: str, *data: Any, **options: Any) -> None:
    if args.plot:
        from premo.cli.plotfile import write_plot
        from premo.cli.plotting import use_backend

        sys.stdout.flush()
        use_backend()
        from premo.viz import actuator as viz

        write_plot(args.plot, getattr(viz, figure), *data, **options)
        if not args.json:
            print(f"figure written to {args.plot}")


def _model(args: argparse.Namespace) -> Any:
    from premo.actuator import load_netlist
    from premo.actuator.forces import scaled_model
    from premo.actuator.statics import FrameModel
    from premo.actuator.units import QuantityError, quantity_si

    model = FrameModel(load_netlist(args.file))
    if args.temperature_rise is not None:
        try:
            rise = quantity_si(args.temperature_rise, "temperature", 1.0)
        except QuantityError as exc:
            raise PremoError(f"--temperature-rise: expected {exc}") from None
        model = scaled_model(model, rise)
    return model


def _direction(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = text.split(",")
    try:
        x, y = (float(p) for p in parts)
    except ValueError:
        raise PremoError(f"--direction: expected two numbers X,Y, got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)) or x == y == 0.0:
        raise PremoError(f"--direction: expected a non-zero finite direction, got {text!r}")
    return x, y


def run_solve(args: argparse.Namespace) -> int:
    """``premo actuator solve``."""
    import numpy as np

    model = _model(args)
    res = model.static(second_order=args.second_order)
    net, mesh = model.netlist, model.mesh
    rises = model.heat.point_rises
    names = sorted({b.name for b in net.beams if b.name})
    mean = {}
    for name in names:
        sel = np.array([net.beams[b].name == name for b in mesh.beam])
        mean[name] = float(
            np.sum(model.heat.element_rises[sel] * mesh.lengths[sel]) / np.sum(mesh.lengths[sel])
        )
    payload: dict[str, Any] = {
        "name": net.name,
        "displacements": {n: list(res.displacement(n)) for n in net.nodes},
        "rotations": {n: res.rotation(n) for n in net.nodes},
        "reactions": {a: list(r) for a, r in res.reactions.items()},
        "temperatures": {n: float(rises[mesh.node_index[n]]) for n in net.nodes},
        "max_rise": float(np.max(model.heat.element_rises)),
        "mean_rises": mean,
        "absorbed_power": model.heat.absorbed,
        "joule_power": model.heat.joule,
        "buckling_factor": res.buckling_factor,
        "second_order": res.second_order,
        "warnings": list(res.warnings),
        "units": {
            "displacements": "m",
            "rotations": "rad",
            "reactions": "N, N, N m",
            "temperatures": "K",
            "power": "W",
        },
    }
    lines = [
        f"{net.name}: {len(mesh.elements)} elements, hottest element {payload['max_rise']:.4g} K"
    ]
    lines.append(f"{'node':<14}{'ux (um)':>12}{'uy (um)':>12}{'rz (mrad)':>12}{'rise (K)':>10}")
    for n in net.nodes:
        ux, uy = res.displacement(n)
        lines.append(
            f"{n:<14}{ux * 1e6:>12.5g}{uy * 1e6:>12.5g}{res.rotation(n) * 1e3:>12.5g}"
            f"{payload['temperatures'][n]:>10.4g}"
        )
    for name, value in mean.items():
        lines.append(f"mean rise of {name}: {value:.4g} K")
    lam = res.buckling_factor
    lines.append("buckling factor: " + ("none (no compression)" if lam is None else f"{lam:.4g}"))
    _emit(args, payload, lines)
    _plot(args, "plot_deformed", res)
    return 0


def run_force(args: argparse.Namespace) -> int:
    """``premo actuator force``."""
    from premo.actuator.forces import forces

    model = _model(args)
    f = forces(
        model,
        args.node,
        _direction(args.direction),
        second_order=args.second_order,
        option="--node",
    )
    payload = {
        "node": f.node,
        "direction": list(f.direction),
        "free_deflection": f.free_deflection,
        "blocked_force": f.blocked_force,
        "heating_force": f.heating_force,
        "cooling_force": f.cooling_force,
        "stiffness": f.stiffness,
        "buckling_factor": f.buckling_factor,
        "second_order": f.second_order,
        "warnings": list(f.warnings),
        "units": {"free_deflection": "m", "forces": "N", "stiffness": "N/m"},
    }
    lines = [
        f"node {f.node} along ({f.direction[0]:.4g}, {f.direction[1]:.4g})",
        f"free deflection  {f.free_deflection * 1e6:.5g} um",
        f"blocked force    {f.blocked_force * 1e6:.5g} uN",
        f"heating force    {f.heating_force * 1e6:.5g} uN",
        f"cooling force    {f.cooling_force * 1e6:.5g} uN",
        f"stiffness        {f.stiffness:.5g} N/m",
    ]
    _emit(args, payload, lines)
    _plot(args, "plot_forces", model, f)
    return 0


def run_modes(args: argparse.Namespace) -> int:
    """``premo actuator modes``."""
    from premo.actuator import load_netlist
    from premo.actuator.modes import modes

    if args.count < 1:
        raise PremoError(f"--count: expected a positive number of modes, got {args.count}")
    m = modes(load_netlist(args.file), args.count, prestress=args.prestress)
    payload = {
        "frequencies": [float(x) for x in m.frequencies],
        "unit": "Hz",
        "shapes": m.node_shapes(),
        "prestress": args.prestress,
    }
    lines = [f"mode {i + 1}: {f:,.1f} Hz" for i, f in enumerate(m.frequencies)]
    _emit(args, payload, lines)
    _plot(args, "plot_modes", m)
    return 0


def run_sweep(args: argparse.Namespace) -> int:
    """``premo actuator sweep``."""
    import numpy as np

    from premo.actuator import load_netlist
    from premo.actuator.reader import written_value
    from premo.actuator.sweep import sweep

    netlist = load_netlist(args.file)
    if args.param not in netlist.parameters:
        known = ", ".join(netlist.parameters) or "none"
        raise PremoError(
            f"--param: expected a parameter of {args.file} ({known}); got {args.param!r}"
        )
    if not 1 <= args.num <= 100_000:
        raise PremoError(f"--num: expected a number of values from 1 to 100000, got {args.num}")
    if args.temperature_rise is not None:
        raise PremoError(
            "--temperature-rise: not available for sweeps (sweep the netlist's "
            "temperature parameter instead)"
        )
    start = written_value(netlist, args.param, args.start, "--from")
    stop = written_value(netlist, args.param, args.stop, "--to")
    outputs = [o for item in args.output for o in item.split(",") if o.strip()]
    mapper = None
    if args.workers is not None or args.scheduler is not None:
        if args.workers is not None and args.workers < 1:
            raise PremoError(f"--workers: expected a positive number, got {args.workers}")
        import functools

        from premo.design.distributed import map_distributed

        mapper = functools.partial(map_distributed, workers=args.workers, scheduler=args.scheduler)
    with _progress(f"sweep {args.param}", enabled=not args.json and mapper is None) as bar:
        res = sweep(
            netlist,
            args.param,
            np.linspace(start, stop, args.num),
            outputs,
            direction=_direction(args.direction),
            second_order=args.second_order,
            progress=bar,
            mapper=mapper,
        )
    payload = {
        "parameter": res.parameter,
        "unit": res.unit,
        "values": [float(v) for v in res.values],
        "outputs": {
            o: {"unit": u, "values": [float(x) for x in row]}
            for o, u, row in zip(res.outputs, res.units, res.table, strict=True)
        },
        "warnings": list(res.warnings),
    }
    head = f"{res.parameter + (f' ({res.unit})' if res.unit else ''):>16}" + "".join(
        f"{o + (f' ({u})' if u else ''):>26}" for o, u in zip(res.outputs, res.units, strict=True)
    )
    lines = [head] + [
        f"{v:>16.5g}" + "".join(f"{x:>26.6g}" for x in res.table[:, i])
        for i, v in enumerate(res.values)
    ]
    _emit(args, payload, lines)
    _plot(args, "plot_sweep", res)
    return 0


def run_new(args: argparse.Namespace) -> int:
    """``premo actuator new bimorph|chevron``."""
    from premo.actuator import generators as gen
    from premo.actuator import load_netlist
    from premo.errors import ModelError

    values = {name: getattr(args, name.replace("-", "_")) for name in _NEW_OPTIONS[args.design]}
    ints: dict[str, Any] = {}
    for name in ("elements", "beams"):
        if name in values:
            try:
                ints[name] = int(values.pop(name))
            except ValueError:
                got = getattr(args, name)
                raise PremoError(f"--{name}: expected a whole number, got {got!r}") from None
            if not 1 <= ints[name] <= 1000:
                raise PremoError(f"--{name}: expected a whole number from 1 to 1000")
    laser = None
    if args.laser_power is not None:
        laser = gen.Laser(args.laser_power, args.laser_radius, args.gap)
    rename = {"t-high": "T_high", "t-low": "T_low", "temperature": "T"}
    fields: dict[str, Any] = {rename.get(k, k.replace("-", "_")): v for k, v in values.items()}
    if args.design == "bimorph":
        doc = gen.bimorph(gen.BimorphSpec(**fields, **ints, laser=laser))
    else:
        doc = gen.chevron(gen.ChevronSpec(**fields, **ints, laser=laser))
    try:
        load_netlist(doc)
    except ModelError as exc:
        raise PremoError(f"{_option_of(exc.field)}: {exc.expected}") from None
    header = (
        f"premo netlist: {doc['name']}\n"
        f"written by: premo actuator new {args.design}\n"
        "lengths in um; bare temperature rises in K; see premo.actuator.generators"
    )
    text = gen.to_yaml(doc, header)
    if args.output:
        try:
            with open(args.output, "w", encoding="utf-8") as fh:
                fh.write(text)
        except OSError as exc:
            raise PremoError(f"-o {args.output!r}: cannot write ({exc.strerror})") from None
        print(f"netlist written to {args.output}")
    else:
        sys.stdout.write(text)
    return 0


def _option_of(field: str) -> str:
    """The ``new`` option behind a field of a generated netlist."""
    names = {"T_high": "t-high", "T_low": "t-low", "T": "temperature", "L": "l-beam"}
    if field.startswith("parameters."):
        key = field.split(".", 1)[1]
        return "--" + names.get(key, key.replace("_", "-"))
    if field.startswith("heat."):
        return "--laser-power/--laser-radius/--gap"
    if field.startswith("beams") or field.startswith("nodes"):
        return "(the geometry)"
    return "--" + field.split(".")[0].replace("_", "-")
