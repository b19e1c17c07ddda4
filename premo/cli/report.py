"""``premo report``: one self-contained HTML page of a model's precision analysis.

::

    premo report [MODEL] -o report.html [--config V1,V2,...]... [--method METHOD] [--mc N]
                 [--split K] [--resolution ACCURACY] [--tolerances TARGET]
                 [--parameters P1,P2,...] [--json]

The page holds the model's parameter table, the guaranteed bounds per configuration next to
the Monte Carlo hull, interactive plots (plotly, its script inlined: the page needs no
network) of the boxes, the sample clouds and the orientation error, the sensitivity ranking
and, when asked, the encoder (``--resolution``) and tolerance (``--tolerances``) synthesis.
``--json`` prints the numbers the page shows, as one JSON object.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from premo.errors import PremoError

#: sample positions and orientation errors per configuration the page draws
CLOUD_POINTS = 600


def register(subparsers: Any) -> None:
    """Add the ``report`` command."""
    from premo.analysis.methods import METHODS

    parser = subparsers.add_parser(
        "report",
        help="a self-contained HTML report: model, bounds, Monte Carlo, sensitivity, design",
        description="Write one HTML file (viewable without network) with the model table, "
        "the guaranteed pose bounds per configuration next to Monte Carlo, interactive plots "
        "of the boxes, sample clouds and orientation errors, the sensitivity ranking and, "
        "when asked, the design results. Without MODEL, the bundled XY-theta stage.",
    )
    parser.add_argument("model", nargs="?", metavar="MODEL", help="model file (YAML)")
    parser.add_argument(
        "-o", "--output", required=True, metavar="FILE.html", help="the HTML file to write"
    )
    parser.add_argument(
        "--config",
        action="append",
        default=None,
        metavar="V1,V2,...",
        help="a configuration in the model's units; repeat for several; default: the model's",
    )
    parser.add_argument(
        "--method", default="auto", metavar="METHOD", help=f"one of {', '.join(METHODS)}"
    )
    parser.add_argument(
        "--mc", default="2000", metavar="N", help="Monte Carlo samples (default 2000)"
    )
    parser.add_argument(
        "--split", default="3", metavar="K", help="parts per parameter for the ranking (0: none)"
    )
    parser.add_argument(
        "--resolution",
        default=None,
        metavar="ACCURACY",
        help='add the coarsest joint encoders for this accuracy, e.g. "100 um"',
    )
    parser.add_argument(
        "--tolerances",
        default=None,
        metavar="TARGET",
        help='add the largest tolerances for this deviation per axis, e.g. "30 um"',
    )
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="P1,P2,...",
        help="the parameters --tolerances sizes (default: every joint's value)",
    )
    parser.add_argument("--json", action="store_true", help="print the page's numbers as JSON")
    parser.set_defaults(func=run_report)


def _check_output(path: str) -> None:
    from premo.cli.plotfile import check_writable

    if not path.strip() or not path.lower().endswith((".html", ".htm")):
        raise PremoError(f"-o {path!r}: expected a file name ending in .html")
    check_writable(path, "-o")


def run_report(args: argparse.Namespace) -> int:
    """Analyse, optionally design, and write the page; print its JSON with ``--json``."""
    import premo
    from premo.cli.analyze import _positive_int, parse_configs
    from premo.kinematics.model import bundled_model_path

    _check_output(args.output)
    samples = _positive_int(args.mc, "--mc N")
    split = _positive_int(args.split, "--split K", allow_zero=True)
    if args.parameters is not None and args.tolerances is None:
        raise PremoError("--parameters: only with --tolerances TARGET")
    path = args.model if args.model is not None else str(bundled_model_path())
    chain = premo.load_model(path)
    configs = parse_configs(chain, args.config)
    data, clouds = report_data(chain, configs, args.method, samples, split)
    data.update(_design(args, chain, configs))
    from premo.viz.report import report_html

    page = report_html(data, clouds)
    try:
        with open(args.output, "w", encoding="utf-8") as out:
            out.write(page)
    except OSError as exc:
        raise PremoError(f"-o {args.output!r}: cannot write: {exc.strerror}") from None
    if args.json:
        json.dump(data, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        print(f"report written to {args.output}")
    return 0


def report_data(
    chain: Any, configs: Any, method: str, samples: int, split: int
) -> tuple[dict[str, Any], dict[str, Any]]:
    """The page's numbers (its ``--json``) and the sample clouds it draws.

    Returns
    -------
    data : dict
        ``model`` (as ``premo model check --json``), ``analysis`` (as ``premo analyze
        --json``, with ``monte_carlo.orientation_hull`` added, rad) and ``sensitivity``.
    clouds : dict
        ``positions`` and ``orientation_errors``, arrays of shape (N, S, 3), S at most
        :data:`CLOUD_POINTS` (model length unit, rad).

    The Monte Carlo check runs in batches (with a progress bar on stderr beyond one batch),
    as ``premo analyze --mc``.
    """
    from premo.analysis.bounds import METHODS, bounds
    from premo.cli.analyze import _run_monte_carlo, analysis_report
    from premo.cli.model import model_report

    if method not in METHODS:
        raise PremoError(f"--method: unknown method {method!r}; choose one of {', '.join(METHODS)}")
    b = bounds(chain, configs, method=method)
    check = _run_monte_carlo(chain, b, samples)
    # check_bounds always fills the orientation fields (they are optional for other makers)
    assert check.orientation_lo is not None and check.orientation_hi is not None
    assert check.orientation_points is not None
    analysis = analysis_report(chain, b, check)
    for i, entry in enumerate(analysis["results"]):
        entry["monte_carlo"]["orientation_hull"] = {
            "lo": check.orientation_lo[i].tolist(),
            "hi": check.orientation_hi[i].tolist(),
            "unit": "rad",
        }
    data: dict[str, Any] = {
        "model": model_report(chain.model),
        "analysis": analysis,
        "sensitivity": _sensitivity(chain, b.configs, split),
    }
    clouds = {
        "positions": check.points[:, :CLOUD_POINTS],
        "orientation_errors": check.orientation_points[:, :CLOUD_POINTS],
    }
    return data, clouds


def _sensitivity(chain: Any, configs: Any, split: int) -> dict[str, Any] | None:
    if split == 0:
        return None
    from premo.analysis.sensitivity import sensitivity

    sens = sensitivity(chain, configs, k=split)
    return {
        "k": sens.k,
        "size": sens.size_label,
        "unit": chain.model.length_unit,
        "sources": [
            {
                "name": s.name,
                "parameters": len(s.parameters),
                "reduction": float(s.mean_reduction) if np.isfinite(s.mean_reduction) else None,
                "first_order": float(s.mean_first_order),
            }
            for s in sens.sources
        ],
    }


def _design(args: argparse.Namespace, chain: Any, given: Any) -> dict[str, Any]:
    """``resolution`` and ``tolerances`` (``premo design ... --json``) where asked, on the
    analysed configurations with their exact enclosures (not their printed floats)."""
    from premo.cli.design import _length, resolution_report, tolerances_report

    model = chain.model
    configs = chain.configurations(given)
    out: dict[str, Any] = {"resolution": None, "tolerances": None}
    if args.resolution is not None:
        from premo.design.resolution import synthesize_resolution

        if not model.joints:
            raise PremoError("--resolution: the model has no joints, so no encoders to size")
        accuracy = _length(args.resolution, model, "--resolution")
        result = synthesize_resolution(chain, accuracy, configs)
        out["resolution"] = resolution_report(model, args.resolution, accuracy, result)
    if args.tolerances is not None:
        from premo.design.tolerances import allocate_tolerances

        target = _length(args.tolerances, model, "--tolerances")
        if args.parameters is not None:
            names = [p.strip() for p in args.parameters.split(",") if p.strip()]
        else:
            names = [f"{j}.value" for j in model.joint_names]
        if not names:
            raise PremoError("--parameters: expected parameter names, e.g. x.value,y.value")
        alloc = allocate_tolerances(chain, target, names, configs)
        out["tolerances"] = tolerances_report(alloc, target) | {"target": target}
    return out
