"""The interactive figures of ``premo report`` (plotly; the page inlines plotly.js once).

Every figure is drawn from the report's numbers (the ``--json`` object of ``premo report``)
and its sample clouds. Positions are drawn as deviations from the nominal tool point, in a
unit in which they read as 1 to 999 (:mod:`premo.viz.scale`), so that a 20 um box at 400 mm
fills its panel; the tables next to the figures give the absolute values.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from premo.viz.scale import angle_unit, length_unit, pretty

#: the three projections of a position box: (horizontal axis, vertical axis)
PLANES: tuple[tuple[int, int], ...] = ((0, 1), (0, 2), (1, 2))
AXES = "xyz"
BOUND_COLOUR = "#1f4e9c"
HULL_COLOUR = "#d0641c"
SAMPLE_COLOUR = "rgba(90, 90, 90, 0.35)"


def _rectangle(lo: Any, hi: Any, a: int, b: int) -> tuple[list[float], list[float]]:
    """The closed outline of a box's projection on axes ``a``, ``b``."""
    xs = [lo[a], hi[a], hi[a], lo[a], lo[a]]
    ys = [lo[b], lo[b], hi[b], hi[b], lo[b]]
    return [float(v) for v in xs], [float(v) for v in ys]


def _scale(entries: list[dict[str, Any]], unit: str) -> tuple[float, str]:
    """Display factor and label for the position deviations of every configuration."""
    widest = 0.0
    for e in entries:
        nominal = np.asarray(e["nominal"]["transform"])[:3, 3]
        box = e["bounds"]["position"]
        dev = np.abs(np.r_[np.asarray(box["lo"]) - nominal, np.asarray(box["hi"]) - nominal])
        widest = max(widest, float(dev.max(initial=0.0)))
    factor, label = length_unit(widest, unit)
    return factor, pretty(label)


def position_figure(data: dict[str, Any], positions: npt.NDArray[np.float64], i: int) -> Any:
    """Configuration ``i``: the guaranteed box, the sample hull and the samples, projected
    on the xy, xz and yz planes (three panels); ``positions`` has shape (N, S, 3)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    entries = data["analysis"]["results"]
    entry = entries[i]
    factor, label = _scale(entries, data["analysis"]["units"]["length"])
    nominal = np.asarray(entry["nominal"]["transform"])[:3, 3]
    lo = (np.asarray(entry["bounds"]["position"]["lo"]) - nominal) * factor
    hi = (np.asarray(entry["bounds"]["position"]["hi"]) - nominal) * factor
    mc = entry["monte_carlo"]
    hlo = (np.asarray(mc["hull"]["lo"]) - nominal) * factor
    hhi = (np.asarray(mc["hull"]["hi"]) - nominal) * factor
    pts = (positions[i] - nominal) * factor
    fig = make_subplots(
        rows=1,
        cols=3,
        subplot_titles=[f"{AXES[a]}{AXES[b]} plane" for a, b in PLANES],
        horizontal_spacing=0.09,
    )
    for col, (a, b) in enumerate(PLANES, start=1):
        first = col == 1
        fig.add_trace(
            go.Scatter(
                x=pts[:, a],
                y=pts[:, b],
                mode="markers",
                marker={"size": 3, "color": SAMPLE_COLOUR},
                name=f"Monte Carlo samples ({pts.shape[0]} shown)",
                legendgroup="samples",
                showlegend=first,
            ),
            row=1,
            col=col,
        )
        for name, (bl, bh), colour, dash in (
            ("guaranteed bound", (lo, hi), BOUND_COLOUR, "solid"),
            ("Monte Carlo hull", (hlo, hhi), HULL_COLOUR, "dash"),
        ):
            xs, ys = _rectangle(bl, bh, a, b)
            fig.add_trace(
                go.Scatter(
                    x=xs,
                    y=ys,
                    mode="lines",
                    line={"color": colour, "dash": dash, "width": 2},
                    name=name,
                    legendgroup=name,
                    showlegend=first,
                ),
                row=1,
                col=col,
            )
        fig.update_xaxes(title_text=f"{AXES[a]} - nominal ({label})", row=1, col=col)
        fig.update_yaxes(title_text=f"{AXES[b]} - nominal ({label})", row=1, col=col)
    config = ", ".join(f"{v:g}" for v in entry["config"])
    # plotly's SI suffixes would write 2e-5 um as "20µ": plain exponents instead
    fig.update_xaxes(exponentformat="e")
    fig.update_yaxes(exponentformat="e")
    fig.update_layout(
        title=f"Position error at configuration ({config})",
        height=420,
        margin={"t": 80, "b": 50, "l": 60, "r": 20},
        legend={"orientation": "h", "y": -0.25},
    )
    return fig


def orientation_figure(data: dict[str, Any], errors: npt.NDArray[np.float64]) -> Any:
    """The orientation error about x, y and z per configuration: the guaranteed interval
    (bar), the sample range (inner bar) and the samples; ``errors`` has shape (N, S, 3),
    rad."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    entries = data["analysis"]["results"]
    widest = max(
        max(abs(v) for v in e["bounds"]["orientation_error"][k])
        for e in entries
        for k in "lo hi".split()
    )
    factor, label = angle_unit(widest, "rad")
    label = pretty(label)
    fig = make_subplots(rows=1, cols=3, subplot_titles=[f"about {a}" for a in AXES])
    names = [f"{i + 1}" for i in range(len(entries))]
    for k in range(3):
        first = k == 0
        for key, colour, width, name in (
            ("bound", BOUND_COLOUR, 16, "guaranteed bound"),
            ("hull", HULL_COLOUR, 6, "Monte Carlo range"),
        ):
            if key == "bound":
                lo = [e["bounds"]["orientation_error"]["lo"][k] for e in entries]
                hi = [e["bounds"]["orientation_error"]["hi"][k] for e in entries]
            else:
                lo = [e["monte_carlo"]["orientation_hull"]["lo"][k] for e in entries]
                hi = [e["monte_carlo"]["orientation_hull"]["hi"][k] for e in entries]
            xs: list[Any] = []
            ys: list[Any] = []
            for n, a, b in zip(names, lo, hi, strict=True):
                xs += [n, n, None]
                ys += [a * factor, b * factor, None]
            fig.add_trace(
                go.Scatter(
                    x=xs,
                    y=ys,
                    mode="lines",
                    line={"color": colour, "width": width},
                    name=name,
                    legendgroup=key,
                    showlegend=first,
                ),
                row=1,
                col=k + 1,
            )
        fig.add_trace(
            go.Scatter(
                x=np.repeat(names, errors.shape[1]),
                y=(errors[:, :, k] * factor).ravel(),
                mode="markers",
                marker={"size": 3, "color": SAMPLE_COLOUR},
                name="Monte Carlo samples",
                legendgroup="samples",
                showlegend=first,
            ),
            row=1,
            col=k + 1,
        )
        fig.update_xaxes(title_text="configuration", type="category", row=1, col=k + 1)
        fig.update_yaxes(title_text=f"rotation vector ({label})", row=1, col=k + 1)
    fig.update_yaxes(exponentformat="e")
    fig.update_layout(
        title="Orientation error (rotation vector of R R_nominal^T)",
        height=420,
        margin={"t": 80, "b": 50, "l": 70, "r": 20},
        legend={"orientation": "h", "y": -0.25},
    )
    return fig


def sensitivity_figure(data: dict[str, Any]) -> Any:
    """The ranked error sources: each one's first-order share of the position bound."""
    import plotly.graph_objects as go

    sens = data["sensitivity"]
    sources = sens["sources"][::-1]  # plotly draws the first bar at the bottom
    factor, label = length_unit(max(s["first_order"] for s in sources), sens["unit"])
    fig = go.Figure(
        go.Bar(
            x=[s["first_order"] * factor for s in sources],
            y=[s["name"] for s in sources],
            orientation="h",
            marker={"color": BOUND_COLOUR},
            hovertext=[
                "split reduction "
                + ("-" if s["reduction"] is None else f"{100 * s['reduction']:.1f} %")
                for s in sources
            ],
        )
    )
    fig.update_layout(
        title="Error sources, ranked (first-order contribution, sum over x, y, z)",
        xaxis_title=f"first-order contribution ({pretty(label)})",
        height=max(260, 40 + 26 * len(sources)),
        margin={"t": 60, "b": 50, "l": 160, "r": 20},
    )
    return fig
