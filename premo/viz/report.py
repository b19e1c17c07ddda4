"""The HTML page of ``premo report``: tables and plotly figures, one file, no network.

:func:`report_html` turns the report's numbers (the ``--json`` object of ``premo report``)
and its sample clouds into one page. plotly.js is inlined once, the figures are plain
``<div>``\\ s drawn by it, and the style sheet is in the page, so that the file opens the same
anywhere, offline, and can be mailed. Every number in a table carries its place in the JSON
object (``data-key``, its keys joined by ``/``) and its full value (``data-value``): the
text shows six significant digits, and a program (or the browser test) can read the exact
value back.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from typing import Any

import numpy as np

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1200px; color: #222; }
h1 { font-size: 1.6em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.bad { color: #b00; font-weight: bold; } p.note { color: #555; font-size: 0.9em; }
.plot { margin: 1em 0; }
"""


def _lookup(data: Any, key: str) -> Any:
    for part in key.split("/"):
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data


def _num(data: dict[str, Any], key: str, css: str = "num") -> str:
    """A table cell showing the number at ``key`` of ``data`` (``-`` for null)."""
    value = _lookup(data, key)
    if value is None:
        return f'<td class="{css}" data-key="{key}" data-value="null">-</td>'
    text = f"{value:.6g}" if isinstance(value, float) else str(value)
    return f'<td class="{css}" data-key="{key}" data-value="{value!r}">{text}</td>'


def _text(value: Any) -> str:
    return f"<td>{html.escape(str(value))}</td>"


def _table(head: Sequence[str], rows: Sequence[Sequence[str]], caption: str = "") -> str:
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    th = "".join(f"<th>{html.escape(h)}</th>" for h in head)
    body = "".join("<tr>" + "".join(r) + "</tr>" for r in rows)
    return f"<table>{cap}<thead><tr>{th}</tr></thead><tbody>{body}</tbody></table>"


def _config_text(entry: dict[str, Any]) -> str:
    return ", ".join(f"{v:g}" for v in entry["config"]) or "(no joints)"


def model_section(data: dict[str, Any]) -> str:
    """The model's parameter table (as ``premo model check``)."""
    m = data["model"]
    rows = []
    for i, p in enumerate(m["parameters"]):
        field = p["field"] + (f" = {p['expression']}" if p["expression"] else "")
        key = f"model/parameters/{i}"
        rows.append(
            [_text(p["name"]), _text(p["type"]), _text(field)]
            + [_num(data, f"{key}/{c}") for c in ("nominal", "lo", "hi", "tol")]
            + [_text(p["unit"])]
        )
    u = m["units"]
    caption = f"units: length {u['length']}, angle {u['angle']}, pitch {u['pitch']}"
    head = ["name", "type", "field", "nominal", "lo", "hi", "tol (+/-)", "unit"]
    return "<h2>Model</h2>" + _table(head, rows, caption)


def bounds_section(data: dict[str, Any]) -> str:
    """Per configuration and axis: the guaranteed bound next to the Monte Carlo hull."""
    a = data["analysis"]
    unit = a["units"]["length"]
    pos_rows, ori_rows = [], []
    for i, e in enumerate(a["results"]):
        key = f"analysis/results/{i}"
        outside = e["monte_carlo"]["outside"]
        for k, axis in enumerate("xyz"):
            pos_rows.append(
                [_text(f"{i + 1}: ({_config_text(e)})"), _text(axis)]
                + [_num(data, f"{key}/bounds/position/{s}/{k}") for s in ("lo", "hi")]
                + [_num(data, f"{key}/monte_carlo/hull/{s}/{k}") for s in ("lo", "hi")]
                + [_num(data, f"{key}/monte_carlo/overestimation/{k}")]
                + [_num(data, f"{key}/monte_carlo/outside", "num" if outside == 0 else "bad")]
            )
            ori_rows.append(
                [_text(f"{i + 1}"), _text(f"about {axis}")]
                + [_num(data, f"{key}/bounds/orientation_error/{s}/{k}") for s in ("lo", "hi")]
                + [_num(data, f"{key}/monte_carlo/orientation_hull/{s}/{k}") for s in ("lo", "hi")]
            )
    samples = a["results"][0]["monte_carlo"]["samples"] if a["results"] else 0
    joints = ", ".join(j["name"] for j in data["model"]["joints"])
    pos = _table(
        [
            f"configuration ({joints})",
            "axis",
            f"bound lo ({unit})",
            f"bound hi ({unit})",
            f"MC min ({unit})",
            f"MC max ({unit})",
            "overestimation",
            "samples outside",
        ],
        pos_rows,
        f"method {a['results'][0]['method'] if a['results'] else '-'}; {samples} Monte Carlo "
        "samples per configuration (uniform draws and box corners); overestimation = bound "
        "width / sample-hull width, - where the hull is flat",
    )
    ori = _table(
        [
            "configuration",
            "axis",
            "bound lo (rad)",
            "bound hi (rad)",
            "MC min (rad)",
            "MC max (rad)",
        ],
        ori_rows,
        "orientation error: rotation vector of R R_nominal^T, space frame",
    )
    return "<h2>Guaranteed bounds and Monte Carlo</h2>" + pos + ori


def sensitivity_section(data: dict[str, Any]) -> str:
    """The ranked error sources."""
    s = data["sensitivity"]
    rows = [
        [_text(r + 1), _text(src["name"])]
        + [
            _num(data, f"sensitivity/sources/{r}/{c}")
            for c in ("parameters", "reduction", "first_order")
        ]
        for r, src in enumerate(s["sources"])
    ]
    caption = (
        f"reduction: of the position-bound {s['size']} with the source split alone into "
        f"{s['k']} parts (fraction); first order: sum |J| w over x, y, z ({s['unit']}); "
        "means over the configurations"
    )
    head = ["rank", "source", "parameters", "reduction", f"first order ({s['unit']})"]
    return "<h2>Sensitivity ranking</h2>" + _table(head, rows, caption)


def design_section(data: dict[str, Any]) -> str:
    """The encoder and tolerance synthesis, where the report asked for them."""
    out = ""
    res = data.get("resolution")
    if res is not None:
        rows = []
        for i, r in enumerate(res["results"]):
            for j in r["tolerance"]:
                key = f"resolution/results/{i}"
                rows.append(
                    [_text(f"{i + 1}"), _text(j)]
                    + [
                        _num(data, f"{key}/{c}/{j}")
                        for c in (
                            "tolerance",
                            "sampled_upper_bound",
                            "counts_per_revolution",
                            "bits",
                        )
                    ]
                )
        head = [
            "configuration",
            "joint",
            f"tolerance ({res['results'][0]['unit']})",
            "sampled upper bound",
            "counts per revolution",
            "bits",
        ]
        caption = (
            f"coarsest joint sensors guaranteeing +/- {res['accuracy']:g} "
            f"{res['units']['length']} on each axis"
        )
        out += "<h2>Design: encoder resolution</h2>" + _table(head, rows, caption)
    tol = data.get("tolerances")
    if tol is not None:
        rows = [
            [_text(n), _num(data, f"tolerances/tolerances/{n}"), _text(tol["unit"][n])]
            for n in tol["tolerances"]
        ]
        caption = (
            f"largest tolerances for +/- {tol['target']:g} "
            f"{data['model']['units']['length']} per axis; verified: {tol['verified']}"
        )
        out += "<h2>Design: tolerances</h2>" + _table(
            ["parameter", "tolerance (+/-)", "unit"], rows, caption
        )
        out += _table(["cost sum c_i/t_i"], [[_num(data, "tolerances/cost")]])
    return out


def _figure_div(fig: Any, name: str) -> str:
    body = fig.to_html(
        full_html=False,
        include_plotlyjs=False,
        include_mathjax=False,
        div_id=name,
        config={"displaylogo": False, "responsive": True},
    )
    return f'<div class="plot" data-plot="{name}">{body}</div>'


def figures_section(data: dict[str, Any], clouds: dict[str, Any]) -> str:
    """Every figure of the page, as ``<div>``\\ s for plotly.js."""
    from premo.viz.report_plots import orientation_figure, position_figure, sensitivity_figure

    positions = np.asarray(clouds["positions"])
    parts = ["<h2>Position error: boxes and sample clouds</h2>"]
    for i in range(len(data["analysis"]["results"])):
        parts.append(_figure_div(position_figure(data, positions, i), f"position-{i + 1}"))
    parts.append("<h2>Orientation error</h2>")
    errors = np.asarray(clouds["orientation_errors"])
    parts.append(_figure_div(orientation_figure(data, errors), "orientation"))
    if data.get("sensitivity") and data["sensitivity"]["sources"]:
        parts.append(_figure_div(sensitivity_figure(data), "sensitivity"))
    return "".join(parts)


def report_html(data: dict[str, Any], clouds: dict[str, Any]) -> str:
    """The whole page.

    Parameters
    ----------
    data : dict
        The ``--json`` object of ``premo report`` (``model``, ``analysis``, ``sensitivity``,
        ``resolution``, ``tolerances``).
    clouds : dict
        ``positions`` and ``orientation_errors``, arrays of shape (N, S, 3): the samples
        drawn (model length unit, rad).

    Returns
    -------
    str
        A complete HTML document with plotly.js inlined.
    """
    from importlib.metadata import version

    from plotly.offline import get_plotlyjs

    name = html.escape(data["model"]["model"])
    sections = [model_section(data), bounds_section(data), figures_section(data, clouds)]
    if data.get("sensitivity") and data["sensitivity"]["sources"]:
        sections.append(sensitivity_section(data))
    sections.append(design_section(data))
    payload = json.dumps(data).replace("</", "<\\/")
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>premo report: {name}</title><style>{STYLE}</style>"
        f"<script>{get_plotlyjs()}</script></head><body>"
        f"<h1>Precision report: {name}</h1>"
        f'<p class="note">premo {html.escape(version("premo"))}; source '
        f"{html.escape(str(data['model']['source']))}. Every pose the real machine can take "
        "lies inside the guaranteed bounds; the Monte Carlo samples show how tight they "
        "are.</p>"
        + "".join(sections)
        + f'<script type="application/json" id="premo-data">{payload}</script>'
        "</body></html>\n"
    )
