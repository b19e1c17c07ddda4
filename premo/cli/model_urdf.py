"""``premo model from-urdf`` and ``premo model to-urdf``: URDF in and out.

::

    premo model from-urdf ROBOT.urdf --tip LINK [--base LINK] [--tolerances TOL.yaml]
                          [-o MODEL.yaml] [--json]
    premo model to-urdf MODEL.yaml [-o ROBOT.urdf] [--perturbed sample|corner] [--seed N]
                        [--json]

The conversion is :mod:`premo.kinematics.urdf` (in) and :mod:`premo.kinematics.urdf_write`
(out); the tolerance file format is :mod:`premo.kinematics.urdf_tolerances`. Without
``-o`` the file goes to stdout (and ``--json`` then carries it as text).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from premo.errors import PremoError


def register(sub: Any) -> None:
    """Add ``from-urdf`` and ``to-urdf`` under ``premo model``."""
    frm = sub.add_parser(
        "from-urdf",
        help="convert a URDF robot's chain to a model file",
        description="Read the serial chain from the base link to the tip link of a URDF "
        "robot as product-of-exponentials screws at the zero configuration (fixed joints "
        "folded in, continuous joints revolute, joint limits kept), optionally with "
        "tolerances from a tolerance file, and write it as a premo model file (m, rad).",
    )
    frm.add_argument("urdf", metavar="ROBOT.urdf", help="URDF file")
    frm.add_argument("--tip", required=True, metavar="LINK", help="the tool link")
    frm.add_argument("--base", metavar="LINK", help="the base link (default: the root link)")
    frm.add_argument(
        "--tolerances", metavar="TOL.yaml", help="tolerances by joint name, type or glob"
    )
    frm.add_argument("-o", "--output", metavar="MODEL.yaml", help="write here (default: stdout)")
    frm.add_argument("--json", action="store_true", help="print one JSON object")
    frm.set_defaults(func=run_from_urdf)
    to = sub.add_parser(
        "to-urdf",
        help="write a model's chain as a URDF robot (nominal or one perturbed instance)",
        description="Write the nominal chain of a model file as URDF (metres), or one "
        "instance of its tolerance box: a uniform sample or the worst first-order corner.",
    )
    to.add_argument("model", metavar="MODEL.yaml", help="model file")
    to.add_argument("-o", "--output", metavar="ROBOT.urdf", help="write here (default: stdout)")
    to.add_argument(
        "--perturbed",
        metavar="HOW",
        help="sample (uniform in the tolerance box, --seed) or corner (the vertex that moves "
        "the tool farthest to first order, at --config)",
    )
    to.add_argument("--seed", default="0", metavar="N", help="seed of --perturbed sample (0)")
    to.add_argument(
        "--config",
        default=None,
        metavar="V1,V2,...",
        help="the configuration --perturbed corner is worst at (model units; default: the "
        "model's first configuration, or zero)",
    )
    to.add_argument("--json", action="store_true", help="print one JSON object")
    to.set_defaults(func=run_to_urdf)


def _write(path: str, text: str) -> None:
    """Write ``text``; a path that cannot be written is one line naming ``-o``."""
    try:
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(text)
    except OSError as exc:
        raise PremoError(f"-o {path!r}: expected a writable file ({exc.strerror or exc})") from None


def _emit(args: argparse.Namespace, text: str, report: dict[str, Any], what: str) -> None:
    if args.output:
        _write(args.output, text)
    if args.json:
        if not args.output:
            report[what] = text
        json.dump(report, sys.stdout, indent=1)
        sys.stdout.write("\n")
    elif args.output:
        print(f"{what} written to {args.output}")
    else:
        sys.stdout.write(text)


def run_from_urdf(args: argparse.Namespace) -> int:
    """Run ``premo model from-urdf``."""
    from premo.kinematics.model import load_model_spec
    from premo.kinematics.urdf import model_mapping, model_yaml, read_urdf
    from premo.kinematics.urdf_tolerances import read_tolerances

    tolerances = read_tolerances(args.tolerances) if args.tolerances else None
    chain = read_urdf(args.urdf, args.tip, args.base)
    if tolerances is not None:
        tolerances.check_used([(j.name, j.type) for j in chain.joints])
    mapping = model_mapping(chain, tolerances)
    # the model reader is the judge of what was written (units, tolerances, rotation)
    model = load_model_spec(mapping)
    header = (
        f"Converted by premo model from-urdf from {args.urdf}, {chain.base} to {chain.tip}.\n"
        "Screws at the zero configuration in the base frame; lengths m, angles rad."
    )
    text = model_yaml(mapping, header)
    report = {
        "urdf": args.urdf,
        "robot": chain.robot,
        "base": chain.base,
        "tip": chain.tip,
        "output": args.output,
        "units": {"length": "m", "angle": "rad"},
        "joints": [
            {
                "name": j.name,
                "type": j.type,
                "urdf_type": j.urdf_type,
                "limits": None if j.limits is None else list(j.limits),
            }
            for j in chain.joints
        ],
        "parameters": len(model.parameter_table()),
    }
    _emit(args, text, report, "model")
    return 0


def run_to_urdf(args: argparse.Namespace) -> int:
    """Run ``premo model to-urdf``."""
    import premo
    from premo.kinematics.urdf_write import PERTURBATIONS, perturbed_parameters, urdf_text

    try:
        seed = int(args.seed)
    except ValueError:
        raise PremoError(f"--seed: expected a whole number, got {args.seed!r}") from None
    if seed < 0:
        raise PremoError(f"--seed: expected a whole number >= 0, got {seed}")
    if args.perturbed is not None and args.perturbed not in PERTURBATIONS:
        raise PremoError(
            f"--perturbed: expected one of {', '.join(PERTURBATIONS)}, got {args.perturbed!r}"
        )
    chain = premo.load_model(args.model)
    if args.config is not None and args.perturbed != "corner":
        raise PremoError("--config: only with --perturbed corner")
    config = None
    if args.config is not None:
        from premo.cli.configs import parse_configs

        config = parse_configs(chain, [args.config]).model[0]
    P = None
    if args.perturbed is not None:
        P = perturbed_parameters(chain, args.perturbed, seed, config)
    text = urdf_text(chain, P)
    values = chain.nominal_parameters if P is None else P
    report = {
        "model": args.model,
        "output": args.output,
        "perturbed": args.perturbed,
        "seed": seed if args.perturbed == "sample" else None,
        "parameters": {
            p.name: {"value": float(v), "kind": p.kind}
            for p, v in zip(chain.parameters, values, strict=True)
        },
        "units": {"length": chain.model.length_unit, "angle": "rad"},
    }
    _emit(args, text, report, "urdf")
    return 0
